"""Rubrics: points per answer key and partial-credit rules, read from YAML and validated.

A rubric file (the default is the exam pack's, ``analyses/exams/<pack>/rubric.yaml``)::

    name: default
    unreadable: 0           # the fraction of a key's points an unreadable answer earns
    keys:
      c:
        points: 2
        partial: entry          # or none (all or nothing); entry is the default
        rules:
          - {when: coriolis_factor_2, score: 0.5, feedback: "Half credit: ..."}

Every key of the exam except ``C`` must be listed (``c`` covers an answer
given as ``C``).  ``rules`` are tried in order; the first whose ``when``
names an error the judge recognised (``evidence["recognised"]``) applies:
the answer earns at least ``score`` (a fraction of ``points``) -- the larger
of that and the judged score (the fraction of right entries, say), so a rule
never lowers a score -- and its ``feedback`` is added: a potential response
tree of depth one, as in STACK, and no more, so a rubric stays easy to read.
A rule never applies to a correct answer.

``unreadable`` (top level, default 0) is the fraction of a key's points an
answer that could not be read (:attr:`Verdict.UNREADABLE`) earns: such
answers are listed for the teacher's review, and a rubric may give them a
floor of credit meanwhile; ``evidence["unreadable_credit"]`` records it.

>>> r = default_rubric()
>>> r.name, r.max_score
('default', 25.0)
>>> r.points("c"), r.keys["c"].rules[0].when
(2.0, 'coriolis_factor_2')
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

from robocheck.analyses.core.errors import InputError
from robocheck.analyses.grading.keys import KEYS, scored_keys
from robocheck.analyses.grading.verdict import AnswerJudgement, Verdict

#: the keys a rubric gives points to (``C`` is scored as ``c``)
SCORED_KEYS = tuple(k for k in KEYS if k != "C")
#: every error id the judges themselves may recognise; with the slips and errors the pack's
#: laws declare (:func:`recognised_ids`), the ids a rule's ``when`` may name
RECOGNISED_IDS = ("coriolis_factor_2", "coriolis_sign", "gravity_sign", "offdiagonal_M",
                  "I2_forgotten", "scalar_for_vector", "taylor_estimate", "boundary_case_ignored",
                  "projector_not_dynamically_consistent", "missing_term", "sign_error",
                  "missing_upper_bound", "missing_lower_bound", "boundary", "no_hysteresis",
                  "hysteresis_wrong_threshold", "wrong_threshold")


def recognised_ids() -> tuple:
    """The error ids a rubric rule may credit: the judges' own (:data:`RECOGNISED_IDS`) and the
    slips and errors the laws of the pack in use declare (``method.yaml``; none without one)."""
    from robocheck.analyses.exams import exam

    m = exam().method
    return RECOGNISED_IDS + (m.error_ids() if m is not None else ())
PARTIAL = ("entry", "none")
MAX_RULES = 10


@dataclass(frozen=True)
class Rule:
    """If the judge recognised ``when``, give ``score`` x points and add ``feedback``."""

    when: str
    score: float
    feedback: str = ""


@dataclass(frozen=True)
class KeyRubric:
    """The points of one key, how partial credit is given, and its rules."""

    points: float
    partial: str = "entry"
    rules: tuple[Rule, ...] = ()


@dataclass(frozen=True)
class Rubric:
    """A validated rubric: ``name``, ``keys`` (key -> :class:`KeyRubric`), ``source`` (file),
    ``unreadable`` (the fraction of the points an unreadable answer earns)."""

    name: str
    keys: dict
    source: str = ""
    unreadable: float = 0.0

    @property
    def max_score(self) -> float:
        """The points of a perfect submission."""
        return float(sum(k.points for k in self.keys.values()))

    def points(self, key: str) -> float:
        """The points of ``key`` (``C`` has those of ``c``)."""
        return self.keys["c" if key == "C" else key].points

    def apply(self, judgement: AnswerJudgement) -> AnswerJudgement:
        """``judgement`` scored by this rubric (partial credit, then the first matching rule).

        >>> from robocheck.analyses.grading.verdict import Verdict
        >>> j = AnswerJudgement("c", Verdict.INCORRECT, 1.0, 2.0, "numeric", "c[1] is wrong",
        ...                     {"recognised": ["coriolis_factor_2"]})
        >>> default_rubric().apply(j).score
        1.0
        >>> r = replace(default_rubric(), unreadable=0.25)
        >>> u = r.apply(AnswerJudgement.unreadable("g", "unknown name 'x'"))
        >>> u.score, u.max_score, u.evidence["unreadable_credit"]
        (0.5, 2.0, 0.25)
        """
        spec = self.keys["c" if judgement.key == "C" else judgement.key]
        j = judgement
        if j.max_score != spec.points:
            scale = spec.points / j.max_score if j.max_score else 0.0
            j = replace(j, score=j.score * scale, max_score=spec.points)
        if j.verdict is Verdict.CORRECT:
            return replace(j, score=spec.points)
        if j.verdict is Verdict.UNREADABLE:
            return replace(j, score=self.unreadable * spec.points,
                           evidence={**j.evidence, "unreadable_credit": self.unreadable})
        if spec.partial == "none":
            j = replace(j, score=0.0)
        recognised = j.evidence.get("recognised") or []
        for rule in spec.rules:
            if rule.when in recognised:
                score = max(j.score, rule.score * spec.points)
                feedback = f"{j.feedback}. {rule.feedback}" if rule.feedback else j.feedback
                return replace(j, score=score, feedback=feedback,
                               evidence={**j.evidence, "rule": rule.when})
        return j


def default_rubric() -> Rubric:
    """The exam pack's rubric (``rubric.yaml`` beside its ``exam.yaml``)."""
    from robocheck.analyses.exams import exam

    pack = exam()
    if pack.rubric is None:
        raise InputError(f"exam pack {pack.id} has no rubric: give one with --rubric FILE")
    return load_rubric(pack.rubric)


def load_rubric(path: str | Path) -> Rubric:
    """Read and validate a rubric file; :class:`InputError` (one line naming file and field) if bad.

    Its keys are those of the pack in use, or of the pack whose folder holds it."""
    from robocheck.analyses.core.data import display_path
    from robocheck.analyses.core.params import read_yaml

    from robocheck.analyses.exams import folder_in_use, using

    where = display_path(path)
    data, _ = read_yaml(path, "rubric file", where)
    folder = Path(path).resolve().parent
    if (folder / "exam.yaml").is_file() and folder != folder_in_use().resolve():
        with using(folder):  # a pack's own rubric scores that pack's keys
            return parse_rubric(data, where)
    return parse_rubric(data, where)


def parse_rubric(data, where: str = "rubric") -> Rubric:
    """A :class:`Rubric` from parsed YAML data; :class:`InputError` naming ``where`` and the field.

    >>> parse_rubric({"name": "x", "keys": {k: {"points": -1} for k in SCORED_KEYS}}, "r.yaml")
    Traceback (most recent call last):
    ...
    robocheck.analyses.core.errors.InputError: r.yaml: keys.M.points: must be a number >= 0, got -1
    """
    if not isinstance(data, dict):
        raise InputError(f"{where}: a rubric is a mapping with 'name' and 'keys'")
    unknown = sorted(set(map(str, data)) - {"name", "keys", "unreadable"})
    if unknown:
        raise InputError(f"{where}: unknown field {unknown[0][:40]!r} (valid: name, keys, unreadable)")
    name = data.get("name", "")
    if not isinstance(name, str) or not name.strip() or len(name) > 100:
        raise InputError(f"{where}: name: must be a nonempty text of at most 100 characters")
    keys = data.get("keys")
    if not isinstance(keys, dict):
        raise InputError(f"{where}: keys: must be a mapping of answer keys to their points")
    scored = scored_keys()
    for key in keys:
        if key not in scored:
            hint = " (C is scored as c)" if key == "C" else ""
            raise InputError(f"{where}: keys.{str(key)[:40]}: not an answer key{hint} "
                             f"(valid: {', '.join(scored)})")
    missing = [k for k in scored if k not in keys]
    if missing:
        raise InputError(f"{where}: keys: missing {', '.join(missing)}")
    parsed = {k: _key(keys[k], f"{where}: keys.{k}") for k in scored}
    unreadable = _fraction(data.get("unreadable", 0), f"{where}: unreadable")
    return Rubric(name.strip(), parsed, where, unreadable)


def _fraction(value, where: str) -> float:
    """``value`` as a fraction of the points in [0, 1]; :class:`InputError` naming ``where``."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not 0 <= value <= 1:
        raise InputError(f"{where}: must be a fraction of the points in [0, 1], got {str(value)[:20]}")
    return float(value)


def _mapping(spec, where: str, required: str, optional: tuple[str, ...]) -> None:
    """Check that ``spec`` is a mapping of the fields ``required`` and ``optional`` only."""
    if not isinstance(spec, dict):
        raise InputError(f"{where}: must be a mapping with {required} (and {', '.join(optional)})")
    valid = (*required.split(", "), *optional)
    unknown = sorted(set(map(str, spec)) - set(valid))
    if unknown:
        raise InputError(f"{where}: unknown field {unknown[0][:40]!r} (valid: {', '.join(valid)})")


def _key(spec, where: str) -> KeyRubric:
    _mapping(spec, where, "points", ("partial", "rules"))
    points = spec.get("points")
    if isinstance(points, bool) or not isinstance(points, (int, float)) or not 0 <= points <= 1000:
        raise InputError(f"{where}.points: must be a number >= 0, got {str(points)[:20]}")
    partial = spec.get("partial", "entry")
    if partial not in PARTIAL:
        raise InputError(f"{where}.partial: must be one of {', '.join(PARTIAL)}, got {str(partial)[:20]}")
    rules = spec.get("rules", [])
    if not isinstance(rules, list) or len(rules) > MAX_RULES:
        raise InputError(f"{where}.rules: must be a list of at most {MAX_RULES} rules")
    return KeyRubric(float(points), partial, tuple(_rule(r, f"{where}.rules[{i + 1}]")
                                                   for i, r in enumerate(rules)))


def _rule(spec, where: str) -> Rule:
    _mapping(spec, where, "when, score", ("feedback",))
    when = spec.get("when")
    valid = recognised_ids()
    if when not in valid:
        raise InputError(f"{where}.when: not a recognised error: {str(when)[:40]} "
                         f"(valid: {', '.join(valid)})")
    score = _fraction(spec.get("score"), f"{where}.score")
    feedback = spec.get("feedback", "")
    if not isinstance(feedback, str) or len(feedback) > 500:
        raise InputError(f"{where}.feedback: must be a text of at most 500 characters")
    return Rule(when, float(score), feedback)
