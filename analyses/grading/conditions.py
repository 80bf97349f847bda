"""Transition conditions: parsed, evaluated on arrays of ||r||, and judged on a grid.

A condition answer (``trans_AB`` ...) is a comparison, a chained comparison
or an ``and`` of them over ``norm_r r_low r_mild r_severe`` and plain
numbers (``+ - * /`` allowed in the operands, e.g. ``0.5*(r_low + r_mild)``);
``or`` is refused on purpose: no condition of the exam needs it, and a
refusal with a reason teaches more than a grid verdict on a tangle.  The
grammar has no ``not`` either; an answer's ``not`` before one comparison is
read as that comparison turned round, the same set of values
(:func:`~robocheck.analyses.grading.normalise.turn_not`), and refused before
anything else.

Judging compares the answer with the reference as *sets of ||r|| values*:
both are evaluated on a grid that straddles each threshold (the thresholds
themselves, values a relative 1e-6 below and above, midpoints, zero and
well above ``r_severe``) for several threshold triples ``r_low < r_mild <
r_severe``; the first point where they disagree is reported with what each
side says.  Recognised slips get their own feedback, in words that name the
error class: a *missing upper bound* or *missing lower bound* (naming the
bound), one that differs only *at a threshold itself* (``<`` for ``<=``,
against the reference or an accepted variant), a *wrong threshold* (one
threshold written for another, the rest right; between two states with rules
both ways, A <-> B, that is the *hysteresis on the wrong threshold*), and for
B -> A the variant ``norm_r < r_mild`` that the exam allows, accepted with a
note that it removes the hysteresis.  A slip is named only when it is the
answer's one difference: an answer with two errors gets the counterexample,
never a single cause.

An answer is read through :func:`~robocheck.analyses.grading.parse.parse_answer`
(text, LaTeX, the key's one grammar); the pack's references are trusted text
and are read with :func:`parse_condition` directly.

>>> judge_condition("trans_AB", "norm_r >= r_mild and norm_r < r_severe").verdict
<Verdict.CORRECT: 'correct'>
>>> j = judge_condition("trans_AB", "norm_r >= r_mild")
>>> j.verdict, j.evidence["recognised"]
(<Verdict.INCORRECT: 'incorrect'>, 'missing_upper_bound')
>>> judge_condition("trans_BA", "norm_r < r_mild").evidence["outcome"]
'accepted_variant'
"""

from __future__ import annotations

import ast
import difflib
import functools
from dataclasses import dataclass, replace
from fractions import Fraction
from typing import Mapping, Union

import numpy as np

from robocheck.analyses.grading.parse import (ParseError, literal_number, parse_answer, read_tree,
                                              refuse, refuse_node, refuse_operator)
from robocheck.analyses.grading.verdict import AnswerJudgement, Verdict

#: the names a condition may use
CONDITION_NAMES = ("norm_r", "r_low", "r_mild", "r_severe")


@dataclass(frozen=True)
class Var:
    """One of :data:`CONDITION_NAMES`."""

    name: str


@dataclass(frozen=True)
class Const:
    """A plain number."""

    value: Fraction


@dataclass(frozen=True)
class Arith:
    """``left op right`` with ``op`` one of ``+ - * /``."""

    op: str
    left: "Operand"
    right: "Operand"


@dataclass(frozen=True)
class Comparison:
    """``left op right`` with ``op`` one of ``< <= > >=``."""

    left: "Operand"
    op: str
    right: "Operand"


@dataclass(frozen=True)
class AllOf:
    """All of ``parts`` (an ``and``, or a chained comparison)."""

    parts: tuple


Operand = Union[Var, Const, Arith]
Condition = Union[Comparison, AllOf]

_COMPARE = {ast.Lt: "<", ast.LtE: "<=", ast.Gt: ">", ast.GtE: ">="}
_ARITH = {ast.Add: "+", ast.Sub: "-", ast.Mult: "*", ast.Div: "/"}


def parse_condition(text) -> Condition:
    """A condition answer as a :data:`Condition`; :class:`~robocheck.analyses.grading.parse.ParseError` if refused.

    >>> parse_condition("r_mild <= norm_r < r_severe")  # doctest: +NORMALIZE_WHITESPACE
    AllOf(parts=(Comparison(left=Var(name='r_mild'), op='<=', right=Var(name='norm_r')),
                 Comparison(left=Var(name='norm_r'), op='<', right=Var(name='r_severe'))))
    >>> parse_condition("not norm_r < r_low")
    Traceback (most recent call last):
    ...
    robocheck.analyses.grading.parse.ParseError: operator 'not' not allowed; use < <= > >= and 'and': "not norm_r < r_low"
    """
    node, source = read_tree(text)
    return _condition(node, source)


def _condition(node, source: str) -> Condition:
    if isinstance(node, ast.BoolOp):
        if not isinstance(node.op, ast.And):
            raise refuse_operator(node, node.op, source, "; only and")
        parts = []
        for value in node.values:
            part = _condition(value, source)
            parts.extend(part.parts if isinstance(part, AllOf) else (part,))
        return AllOf(tuple(parts))
    if isinstance(node, ast.Compare):
        parts, left = [], _operand(node.left, source)
        for op, right_node in zip(node.ops, node.comparators):
            if type(op) not in _COMPARE:
                raise refuse_operator(node, op, source, "; use < <= > >=")
            right = _operand(right_node, source)
            parts.append(Comparison(left, _COMPARE[type(op)], right))
            left = right
        return parts[0] if len(parts) == 1 else AllOf(tuple(parts))
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.Not):
        raise refuse_operator(node, node.op, source, "; use < <= > >= and 'and'")
    raise refuse(node, source, "a condition compares ||r|| with thresholds, e.g. norm_r < r_low")


def _operand(node, source: str) -> Operand:
    if isinstance(node, ast.Name):
        if node.id in CONDITION_NAMES:
            return Var(node.id)
        close = difflib.get_close_matches(node.id, CONDITION_NAMES, n=1)
        hint = f"; did you mean {close[0]}?" if close else ""
        raise refuse(node, source, f"unknown name (a condition uses {', '.join(CONDITION_NAMES)}){hint}")
    if isinstance(node, ast.Constant):
        return Const(literal_number(node, source))
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
        inner = _operand(node.operand, source)
        return Arith("-", Const(Fraction(0)), inner) if isinstance(node.op, ast.USub) else inner
    if isinstance(node, ast.BinOp):
        if type(node.op) not in _ARITH:
            raise refuse_operator(node, node.op, source)
        return Arith(_ARITH[type(node.op)], _operand(node.left, source), _operand(node.right, source))
    if isinstance(node, (ast.Compare, ast.BoolOp)):
        raise refuse(node, source, "a comparison inside a comparison")
    raise refuse_node(node, source)


def holds(condition: Condition, values: Mapping[str, np.ndarray]) -> np.ndarray:
    """Where ``condition`` holds, for arrays (or numbers) of the four names.

    >>> holds(parse_condition("r_mild <= norm_r < r_severe"),
    ...       {"norm_r": np.array([1.0, 2.0, 3.0]), "r_low": 1, "r_mild": 2, "r_severe": 3})
    array([False,  True, False])
    """
    if isinstance(condition, AllOf):
        out = np.ones(np.shape(values["norm_r"]), dtype=bool)
        for part in condition.parts:
            out &= holds(part, values)
        return out
    a, b = _value(condition.left, values), _value(condition.right, values)
    compare = {"<": np.less, "<=": np.less_equal, ">": np.greater, ">=": np.greater_equal}
    return np.broadcast_to(compare[condition.op](a, b), np.shape(values["norm_r"])).copy()


def _value(operand: Operand, values):
    if isinstance(operand, Var):
        return np.asarray(values[operand.name], dtype=float)
    if isinstance(operand, Const):
        return float(operand.value)
    a, b = _value(operand.left, values), _value(operand.right, values)
    with np.errstate(divide="ignore", invalid="ignore"):
        return {"+": np.add, "-": np.subtract, "*": np.multiply, "/": np.divide}[operand.op](a, b)


def condition_text(condition: Condition) -> str:
    """The condition as answer text.

    >>> condition_text(parse_condition("norm_r >= r_mild and norm_r < r_severe"))
    'norm_r >= r_mild and norm_r < r_severe'
    """
    if isinstance(condition, AllOf):
        return " and ".join(condition_text(p) for p in condition.parts)
    return f"{_operand_text(condition.left)} {condition.op} {_operand_text(condition.right)}"


def _operand_text(operand: Operand) -> str:
    if isinstance(operand, Var):
        return operand.name
    if isinstance(operand, Const):
        v = operand.value
        return str(v.numerator) if v.denominator == 1 else f"({v.numerator}/{v.denominator})"
    return f"({_operand_text(operand.left)} {operand.op} {_operand_text(operand.right)})"


# ---------------------------------------------------------------------------
# judging

def reference(key: str) -> str:
    """The reference condition of an answer key: the exam pack's declared rule (``method.yaml``).

    >>> reference("trans_AB")
    'r_mild <= norm_r < r_severe'
    """
    from robocheck.analyses.exams.method import method

    return method().reference(key)


#: the feedback on a variant the solution accepts besides the reference (the pack marks it)
VARIANT_FEEDBACK = ("accepted, as the exam allows; but returning to A below r_mild instead of "
                    "r_low removes the hysteresis: with ||r|| hovering around r_mild the robot "
                    "switches A <-> B again and again (compare the hover-hysteresis episode)")


def accepted_variants(key: str) -> list[str]:
    """The conditions the exam accepts for ``key`` besides its reference (the pack's
    ``accepted`` rules)."""
    from robocheck.analyses.exams.method import method

    return [t.text for t in method().variants(key)]


#: threshold triples (r_low, r_mild, r_severe) of the grid: close and far apart
THRESHOLDS = ((1.0, 2.0, 4.0), (0.1, 0.12, 0.5), (2.0, 5.0, 6.0), (0.5, 3.0, 100.0))
_STRADDLE = 1e-6


def grid(thresholds=THRESHOLDS) -> dict[str, np.ndarray]:
    """The grid: for each triple, ||r|| at 0, each threshold, just below/above it, midpoints, far above.

    Returns arrays ``norm_r r_low r_mild r_severe`` of one length, ordered
    by triple then ||r||; ``at_threshold`` marks the points equal to a threshold.

    >>> g = grid(((1.0, 2.0, 4.0),))
    >>> g["norm_r"][:5].tolist()
    [0.0, 0.5, 0.999999, 1.0, 1.000001]
    """
    columns = {k: [] for k in (*CONDITION_NAMES, "at_threshold")}
    for triple in thresholds:
        low, mild, severe = triple
        if not 0 < low < mild < severe:
            raise ValueError(f"thresholds must satisfy 0 < r_low < r_mild < r_severe, got {triple}")
        points = {0.0, low / 2, 2 * severe, 10 * severe, (low + mild) / 2, (mild + severe) / 2}
        for t in triple:
            points |= {t, t * (1 - _STRADDLE), t * (1 + _STRADDLE)}
        for p in sorted(points):
            for name, value in zip(CONDITION_NAMES, (p, low, mild, severe)):
                columns[name].append(value)
            columns["at_threshold"].append(p in triple)
    return {k: np.array(v) for k, v in columns.items()}


@dataclass(frozen=True)
class Disagreement:
    """A grid point where answer and reference differ, and what each says there."""

    norm_r: float
    r_low: float
    r_mild: float
    r_severe: float
    answer: bool
    reference: bool

    def describe(self) -> str:
        """One sentence naming the point and both values."""
        says = {True: "true", False: "false"}
        return (f"at ||r|| = {self.norm_r:g} (r_low = {self.r_low:g}, r_mild = {self.r_mild:g}, "
                f"r_severe = {self.r_severe:g}) your condition is {says[self.answer]}, "
                f"the reference is {says[self.reference]}")


@dataclass(frozen=True)
class ConditionComparison:
    """The outcome of comparing two conditions on the grid."""

    agree: bool
    points: int
    first: Disagreement | None = None
    #: every disagreement is at a threshold itself (< written for <=, or the reverse)
    at_thresholds_only: bool = False


def compare_conditions(answer: Condition, reference: Condition,
                       thresholds=THRESHOLDS) -> ConditionComparison:
    """Compare two conditions as sets of ||r|| values on :func:`grid`.

    >>> c = compare_conditions(parse_condition("norm_r > r_severe"), parse_condition("norm_r >= r_severe"))
    >>> c.agree, c.at_thresholds_only, c.first.norm_r
    (False, True, 4.0)
    """
    g = grid(thresholds)
    a, r = holds(answer, g), holds(reference, g)
    differ = np.flatnonzero(a != r)
    if differ.size == 0:
        return ConditionComparison(True, a.size)
    k = int(differ[0])
    first = Disagreement(*(float(g[n][k]) for n in CONDITION_NAMES), bool(a[k]), bool(r[k]))
    return ConditionComparison(False, a.size, first, bool(g["at_threshold"][differ].all()))


def _drop(condition: Condition, upper: bool) -> Condition | None:
    """``condition`` without the parts bounding ``norm_r`` from above (or below), if any."""
    parts = condition.parts if isinstance(condition, AllOf) else (condition,)

    def bounds(part):
        below = part.op in ("<", "<=")
        if part.left == Var("norm_r"):
            return below == upper
        return part.right == Var("norm_r") and below != upper

    kept = tuple(p for p in parts if not bounds(p))
    if len(kept) == len(parts) or not kept:
        return None
    return kept[0] if len(kept) == 1 else AllOf(kept)


def judge_condition(key: str, answer, max_score: float = 1.0) -> AnswerJudgement:
    """Judge a condition answer (raw text, a ``{latex: ...}`` answer, or a parsed
    :data:`Condition`) for ``key`` against its :func:`reference`.

    The verdict is ``correct`` (``evidence["outcome"]`` ``"correct"`` or
    ``"accepted_variant"``), ``incorrect`` (with the first disagreeing point
    in ``evidence["first_disagreement"]`` and, when recognised,
    ``evidence["recognised"]``: ``missing_upper_bound``,
    ``missing_lower_bound``, ``boundary``, ``wrong_threshold`` or
    ``hysteresis_wrong_threshold``), or ``unreadable`` (refused text).

    >>> j = judge_condition("trans_BA", "norm_r < r_severe")
    >>> j.evidence["recognised"], "hysteresis" in j.feedback
    ('hysteresis_wrong_threshold', True)
    """
    if isinstance(answer, (Comparison, AllOf)):
        condition = answer
    else:
        try:
            condition = parse_answer(key, answer)
        except ParseError as exc:
            return AnswerJudgement.unreadable(key, exc.reason, max_score)
        if not isinstance(condition, (Comparison, AllOf)):  # defensive: one grammar per key
            return AnswerJudgement.unreadable(key, "a condition compares ||r|| with thresholds, "
                                              "e.g. norm_r < r_low", max_score)
    text = reference(key)
    expected = parse_condition(text)
    result = compare_conditions(condition, expected)
    evidence = {"reference": text, "points": result.points}
    if result.agree:
        return AnswerJudgement(key, Verdict.CORRECT, max_score, max_score, "grid", "correct",
                               {**evidence, "outcome": "correct"})
    variants = accepted_variants(key)
    for variant in variants:
        if compare_conditions(condition, parse_condition(variant)).agree:
            return AnswerJudgement(key, Verdict.CORRECT, max_score, max_score, "grid",
                                   VARIANT_FEEDBACK, {**evidence, "outcome": "accepted_variant",
                                                      "variant": variant})
    first = result.first
    evidence.update(outcome="incorrect", first_disagreement=first.__dict__.copy())
    recognised, hint = _recognise(key, condition, expected, result, variants)
    if recognised:
        evidence["recognised"] = recognised
    feedback = f"{first.describe()}; the reference is {text}" + (f". {hint}" if hint else "")
    return AnswerJudgement(key, Verdict.INCORRECT, 0.0, max_score, "grid", feedback, evidence)


def _recognise(key: str, condition: Condition, reference: Condition, result: ConditionComparison,
               variants=()):
    """The answer's one recognised slip, as ``(name, feedback)``, or ``("", "")``: named only
    when correcting that slip alone makes the answer agree with the reference."""
    for upper, name in ((True, "missing_upper_bound"), (False, "missing_lower_bound")):
        loose = _drop(reference, upper)
        if loose is not None and compare_conditions(condition, loose).agree:
            which = "upper" if upper else "lower"
            bound = " and ".join(_operand_text(b) for b in _bounds(reference, upper))
            hint = (f"Missing {which} bound: the condition has no {which} bound {bound}")
            if upper:
                hint += ", so it also holds where a stronger reaction is required"
            return name, hint
    if result.at_thresholds_only or any(
            compare_conditions(condition, parse_condition(v)).at_thresholds_only for v in variants):
        return "boundary", "It differs only at a threshold itself: check < against <="
    swap = _threshold_swap(condition, reference)
    if swap:
        old, new = swap
        pair = _hysteresis_pair(key)
        if pair:
            return "hysteresis_wrong_threshold", (
                f"Hysteresis on the wrong threshold: {new} where the reference has {old}; "
                f"{pair}")
        return "wrong_threshold", f"Wrong threshold: {new} where the reference has {old}"
    return "", ""


def _bounds(condition: Condition, upper: bool) -> list:
    """The operands that bound ``norm_r`` from above (or below) in ``condition``."""
    out = []
    for part in condition.parts if isinstance(condition, AllOf) else (condition,):
        below = part.op in ("<", "<=")
        if part.left == Var("norm_r") and below == upper:
            out.append(part.right)
        elif part.right == Var("norm_r") and below != upper:
            out.append(part.left)
    return out


def _renamed(node, old: str, new: str):
    """``node`` (a condition or operand) with the threshold ``old`` written ``new``."""
    if isinstance(node, Var):
        return Var(new) if node.name == old else node
    if isinstance(node, Const):
        return node
    if isinstance(node, Arith):
        return Arith(node.op, _renamed(node.left, old, new), _renamed(node.right, old, new))
    if isinstance(node, Comparison):
        return Comparison(_renamed(node.left, old, new), node.op, _renamed(node.right, old, new))
    return AllOf(tuple(_renamed(p, old, new) for p in node.parts))


def _threshold_swap(condition: Condition, reference: Condition):
    """``(old, new)`` when ``condition`` is the reference with one threshold written for
    another (every other comparison right), else None."""
    used = [n for n in CONDITION_NAMES[1:] if f" {n}" in f" {condition_text(reference)}"]
    for old in used:
        for new in CONDITION_NAMES[1:]:
            if new != old and compare_conditions(condition, _renamed(reference, old, new)).agree:
                return old, new
    return None


def _hysteresis_pair(key: str) -> str:
    """For the rule of ``key`` between two states that have rules both ways (A <-> B in this
    exam), a sentence saying what the pair's hysteresis is; "" for any other rule."""
    from robocheck.analyses.exams.method import method

    m = method()
    mine = [t for t in m.transitions if t.key == key and not t.accepted]
    if not mine:
        return ""
    a, b = mine[0].source, mine[0].target
    back = [t for t in m.transitions if (t.source, t.target) == (b, a) and not t.accepted]
    if not back:
        return ""
    enter, leave = (mine[0], back[0]) if not mine[0].rule else (back[0], mine[0])
    return (f"{enter.source} -> {enter.target} when {enter.text} and {leave.source} -> "
            f"{leave.target} when {leave.text} are a hysteresis pair: the return fires below "
            f"the threshold that entered, so that ||r|| hovering near one threshold does not "
            f"switch back and forth")


# ---------------------------------------------------------------------------
# the hover episode behind the note on B -> A at r_mild

#: the built-in episode whose B -> A rule is ``norm_r < r_mild``
HOVER_EPISODE = "hover-no-hysteresis"


@functools.lru_cache(maxsize=1)
def hover_switches() -> tuple[int, float]:
    """``(switches, duration [s])`` of the built-in hover episode without hysteresis (B -> A at r_mild).

    A run of :data:`HOVER_EPISODE` exactly as the collision-episodes analysis
    plans it (same robot, rate and seed), unaudited; about a second, once per
    process.
    """
    from robocheck.analyses.arm6r.episodes import BUILTIN_DIR
    from robocheck.analyses.collision_episodes.plan import load_inputs, plan_jobs
    from robocheck.analyses.collision_episodes.worker import run_item
    from robocheck.analyses.core.registry import load, resolve_params

    path = BUILTIN_DIR / f"{HOVER_EPISODE}.yaml"
    params = resolve_params(load("collision-episodes"), options={"episodes": [str(path)]})
    _, episodes = load_inputs(params)
    job = plan_jobs(params, episodes, quantities_only=True).jobs[0]
    out = run_item(replace(job, audit=False))
    return len(out.trace.transitions), float(episodes[0].duration)


def judge_transition(key: str, answer, max_score: float = 1.0) -> AnswerJudgement:
    """:func:`judge_condition`, with the hover episode's switch count in the note on the accepted variant.

    ``evidence["recognised"]`` is a list of error ids, as from the other judges.

    >>> j = judge_transition("trans_BA", "norm_r < r_mild")
    >>> j.verdict.value, j.evidence["hover_switches"] == hover_switches()[0] > 3
    ('correct', True)
    """
    j = judge_condition(key, answer, max_score)
    if j.evidence.get("outcome") != "accepted_variant":
        # recognised slips as a list, as the other judges give them (the rubric reads that)
        found = j.evidence.get("recognised")
        return replace(j, evidence={**j.evidence, "recognised": [found] if found else []})
    n, duration = hover_switches()
    feedback = (f"{j.feedback}; in the built-in {HOVER_EPISODE} episode it switches {n} times "
                f"in {duration:g} s")
    return AnswerJudgement(j.key, j.verdict, j.score, j.max_score, j.method, feedback,
                           {**j.evidence, "hover_switches": n, "recognised": ["no_hysteresis"]})
