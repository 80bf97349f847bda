"""The verdict model: what judging one answer gives.

A verdict is one of five words; an :class:`AnswerJudgement` carries it with
the points, the layer (method) that decided, a feedback text for the student
and the evidence (a test point and both values, a grid point, a reason).

>>> j = AnswerJudgement("M", Verdict.CORRECT, 2.0, 2.0, method="structure")
>>> j.as_record()["verdict"]
'correct'
>>> AnswerJudgement.missing("c", 2.0).feedback
'no answer given'

An answer that could not be read or judged is never a silent zero: it
:attr:`~AnswerJudgement.needs_review`, and the batch lists it for the
teacher.  Judging that fails inside the tool (an exception of a judge, a
worker that stopped) is :meth:`AnswerJudgement.failed`: a neutral sentence
for the student, the exception in ``evidence["detail"]`` for the teacher only.

>>> f = AnswerJudgement.failed("tau_B", "AttributeError: 'Latex' object has no attribute 'left'")
>>> f.verdict.value, f.needs_review, exception_names(f.feedback)
('undecided', True, [])
>>> exception_names("judging failed: AttributeError: x; then KeyboardInterrupt")
['AttributeError', 'KeyboardInterrupt']
"""

from __future__ import annotations

import builtins
import enum
import re
from dataclasses import dataclass, field, replace
from typing import Any, Mapping


class Verdict(enum.Enum):
    """The outcome of judging one answer.

    ``unreadable``: the answer could not be read (refused by the parser, wrong
    type); ``undecided``: judging ran out of time or failed, listed for the
    teacher's review, never a silent zero; ``missing``: no answer given.
    """

    CORRECT = "correct"
    INCORRECT = "incorrect"
    UNREADABLE = "unreadable"
    UNDECIDED = "undecided"
    MISSING = "missing"


#: what the student reads when the tool failed to judge an answer (the detail is the teacher's)
NOT_JUDGED = "could not be judged automatically; listed for the teacher's review"

#: Python's own exception names (``KeyError``, ``StopIteration``, ``SystemExit`` ...)
_BUILTIN_EXCEPTIONS = frozenset(name for name, obj in vars(builtins).items()
                                if isinstance(obj, type) and issubclass(obj, BaseException))
#: a word that reads as an exception class: a builtin one, or CamelCase ending in Error/Exception,
#: qualified or not (``sympy.matrices.common.ShapeError``)
_EXCEPTION_WORD = re.compile(r"\b(?:[A-Za-z_]\w*\.)*([A-Z]\w*(?:Error|Exception|Warning)|"
                             + "|".join(sorted(_BUILTIN_EXCEPTIONS)) + r"|Traceback)\b")


def exception_names(text: str) -> list[str]:
    """The Python exception names (and ``Traceback``) that ``text`` mentions, in order."""
    return [m.group(1) for m in _EXCEPTION_WORD.finditer(text or "")]


@dataclass(frozen=True)
class AnswerJudgement:
    """One judged answer.

    Parameters
    ----------
    key : str
        The answer key (``M``, ``trans_BA``, ...).
    verdict : Verdict
    score, max_score : float
        Points given and possible, ``0 <= score <= max_score``.
    method : str
        The layer that decided (``"parse"``, ``"grid"``, ``"sandbox"``, ...).
    feedback : str
        One or a few sentences for the student.
    evidence : mapping
        What the verdict rests on (points, values, reasons), JSON-friendly.
    answer : str or None
        The submitted text, verbatim (untrusted: escape it wherever it is
        shown); None when the key is missing or its answer is not text.
    answer_format : str
        ``"text"``, or ``"latex"`` for a ``{latex: ...}`` answer.
    reference : str or None
        The reference answer in the submission format.
    answer_parsed, reference_parsed : object or None
        What the safe parser built from ``answer`` and ``reference`` (a
        sympy object, a law tree of :mod:`~robocheck.analyses.grading.laws`
        or a condition of :mod:`~robocheck.analyses.grading.conditions`),
        for typesetting; None when the text was not read (invalid, timed
        out, missing).  Not part of the JSON, not compared.
    """

    key: str
    verdict: Verdict
    score: float = 0.0
    max_score: float = 1.0
    method: str = ""
    feedback: str = ""
    evidence: Mapping[str, Any] = field(default_factory=dict)
    answer: str | None = None
    answer_format: str = "text"
    reference: str | None = None
    answer_parsed: Any = field(default=None, compare=False, repr=False)
    reference_parsed: Any = field(default=None, compare=False, repr=False)

    def __post_init__(self):
        if not isinstance(self.verdict, Verdict):
            raise TypeError(f"verdict must be a Verdict, got {self.verdict!r}")
        if not 0.0 <= self.score <= self.max_score:
            raise ValueError(f"score {self.score} outside [0, {self.max_score}]")

    @classmethod
    def missing(cls, key: str, max_score: float = 1.0) -> "AnswerJudgement":
        """The judgement of a key the submission does not answer."""
        return cls(key, Verdict.MISSING, 0.0, max_score, "submission", "no answer given")

    @classmethod
    def unreadable(cls, key: str, reason: str, max_score: float = 1.0,
                method: str = "parse") -> "AnswerJudgement":
        """An answer that could not be read, with the reason.

        >>> AnswerJudgement.unreadable("M", "unknown name 'x'").feedback
        "the answer could not be read: unknown name 'x'"
        """
        return cls(key, Verdict.UNREADABLE, 0.0, max_score, method,
                   f"the answer could not be read: {reason}", {"reason": reason})

    @classmethod
    def undecided(cls, key: str, reason: str, max_score: float = 1.0,
                  method: str = "sandbox") -> "AnswerJudgement":
        """An answer that could not be judged (time out): for the teacher's review.

        ``reason`` is shown to the student: a plain sentence, never an exception
        (that is :meth:`failed`)."""
        return cls(key, Verdict.UNDECIDED, 0.0, max_score, method,
                   f"not judged automatically ({reason}); listed for the teacher's review",
                   {"reason": reason})

    @classmethod
    def failed(cls, key: str, detail: str, max_score: float = 1.0,
               method: str = "sandbox") -> "AnswerJudgement":
        """Judging failed inside the tool: ``undecided``, listed for review.

        The student reads :data:`NOT_JUDGED`; ``detail`` (the exception's type and
        message, or how the worker stopped) is kept in ``evidence["detail"]``, which
        reaches the teacher's log and the review list of the JSON, never a student's page.
        """
        return cls(key, Verdict.UNDECIDED, 0.0, max_score, method, NOT_JUDGED,
                   {"reason": "judging failed inside the tool", "detail": detail})

    @property
    def needs_review(self) -> bool:
        """Whether the teacher must look at it: it could not be read, or not judged, or its
        judge asks for a look (``evidence["review"]``, the reason: e.g. an answer of another
        shape than the question asks, which may be a notation read otherwise).

        >>> AnswerJudgement("M", Verdict.INCORRECT, 0.0, 2.0, "shape", "shape 2x1",
        ...                 {"review": "another shape"}).needs_review
        True
        """
        return (self.verdict in (Verdict.UNREADABLE, Verdict.UNDECIDED)
                or bool(self.evidence.get("review")))

    def for_student(self, answer_text: str | None = None) -> "AnswerJudgement":
        """This judgement, or :meth:`failed` if its feedback names a Python exception.

        The last guard of "no exception name reaches a student": a judge that lets
        one slip into its feedback (``... AttributeError: ...``) gives the neutral
        text instead, with its feedback as the teacher's detail.  A name the answer
        itself contains (``answer_text``: the student typed ``KeyError``) is an echo of
        the student's own text, not a leak.

        >>> j = AnswerJudgement("M", Verdict.INCORRECT, 0.0, 2.0, "x", "ZeroDivisionError: x")
        >>> j.for_student().feedback == NOT_JUDGED, j.for_student().evidence["detail"]
        (True, 'ZeroDivisionError: x')
        >>> AnswerJudgement.unreadable("M", "unknown name 'KeyError'").for_student("KeyError").verdict.value
        'unreadable'
        """
        own = set(exception_names(answer_text or ""))
        leaked = [n for n in exception_names(self.feedback) if n not in own]
        if not leaked:
            return self
        failed = AnswerJudgement.failed(self.key, self.feedback, self.max_score, self.method)
        return replace(failed, answer=self.answer, answer_format=self.answer_format,
                       reference=self.reference, answer_parsed=self.answer_parsed,
                       reference_parsed=self.reference_parsed)

    def as_record(self) -> dict[str, Any]:
        """The JSON entry: the issue's ``key verdict score max_score method feedback``, then
        ``answer answer_format reference`` (text; the parsed objects stay out)."""
        return {"key": self.key, "verdict": self.verdict.value, "score": self.score,
                "max_score": self.max_score, "method": self.method, "feedback": self.feedback,
                "answer": self.answer, "answer_format": self.answer_format,
                "reference": self.reference}
