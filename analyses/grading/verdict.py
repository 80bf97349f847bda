"""The verdict model: what judging one answer gives.

A verdict is one of five words; an :class:`AnswerJudgement` carries it with
the points, the layer (method) that decided, a feedback text for the student
and the evidence (a test point and both values, a grid point, a reason).

>>> j = AnswerJudgement("M", Verdict.CORRECT, 2.0, 2.0, method="structure")
>>> j.as_record()["verdict"]
'correct'
>>> AnswerJudgement.missing("c", 2.0).feedback
'no answer given'
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field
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
        """An answer that could not be judged (time out, crash): for the teacher's review."""
        return cls(key, Verdict.UNDECIDED, 0.0, max_score, method,
                   f"not judged automatically ({reason}); listed for the teacher's review",
                   {"reason": reason})

    def as_record(self) -> dict[str, Any]:
        """The JSON entry: the issue's ``key verdict score max_score method feedback``, then
        ``answer answer_format reference`` (text; the parsed objects stay out)."""
        return {"key": self.key, "verdict": self.verdict.value, "score": self.score,
                "max_score": self.max_score, "method": self.method, "feedback": self.feedback,
                "answer": self.answer, "answer_format": self.answer_format,
                "reference": self.reference}
