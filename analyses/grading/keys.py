"""The answer keys of the exam and what kind of answer each one is.

One table, :data:`KEYS`, says for every key its exercise, its kind (how the
text is parsed and judged) and, for Exercise 1, the shape of the sympy
object expected.

>>> KEYS["c"].kind, KEYS["c"].shape
(<Kind.VECTOR: 'vector'>, (2, 1))
>>> [k.name for k in KEYS.values() if k.kind is Kind.CONDITION]
['trans_AB', 'trans_AC', 'trans_BC', 'trans_BA']
>>> answer_key("tau_D")
Traceback (most recent call last):
...
robocheck.analyses.core.errors.UnknownNameError: unknown answer key 'tau_D'; did you mean 'tau_C'? (valid: C, M, c, crossover_ratio, g, pdd0_norm2, q2_max, q2_min, qdd0, rdot, tau_A, tau_B, tau_C, trans_AB, trans_AC, trans_BA, trans_BC)
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

from robocheck.analyses.core.errors import UnknownNameError


class Kind(enum.Enum):
    """How an answer is parsed: Exercise 1 sympy objects, Exercise 2 laws, conditions."""

    EXPRESSION = "expression"
    VECTOR = "vector"
    MATRIX = "matrix"
    LAW = "law"
    CONDITION = "condition"

    @property
    def grammar(self) -> str:
        """``"ex1"`` (sympy expressions and matrices), ``"law"`` or ``"condition"``."""
        return {Kind.LAW: "law", Kind.CONDITION: "condition"}.get(self, "ex1")


@dataclass(frozen=True)
class AnswerKey:
    """One answer key: ``name``, ``exercise`` (1 or 2), ``kind``, ``shape`` (Ex. 1), ``meaning``."""

    name: str
    exercise: int
    kind: Kind
    meaning: str
    shape: tuple[int, int] | None = None


_TABLE = (
    AnswerKey("M", 1, Kind.MATRIX, "inertia matrix M(q)", (2, 2)),
    AnswerKey("c", 1, Kind.VECTOR, "Coriolis and centrifugal vector c(q, dq)", (2, 1)),
    AnswerKey("C", 1, Kind.MATRIX, "a factorisation C(q, dq) with C dq = c", (2, 2)),
    AnswerKey("g", 1, Kind.VECTOR, "gravity vector g(q) on the plane tilted by alpha", (2, 1)),
    AnswerKey("qdd0", 1, Kind.VECTOR, "joint acceleration from rest", (2, 1)),
    AnswerKey("pdd0_norm2", 1, Kind.EXPRESSION, "||pdd0||^2 from rest for alpha = 0"),
    AnswerKey("q2_min", 1, Kind.EXPRESSION, "minimiser q2* of ||pdd0||^2"),
    AnswerKey("q2_max", 1, Kind.EXPRESSION, "maximiser q2* of h(q2) for the uniform rod"),
    AnswerKey("crossover_ratio", 1, Kind.EXPRESSION, "I1/I2 at which the maximum reaches q2 = L2"),
    AnswerKey("rdot", 2, Kind.LAW, "residual dynamics (10)"),
    AnswerKey("tau_A", 2, Kind.LAW, "control law of state A (11)"),
    AnswerKey("tau_B", 2, Kind.LAW, "control law of state B (12)"),
    AnswerKey("tau_C", 2, Kind.LAW, "control law of state C (13)"),
    AnswerKey("trans_AB", 2, Kind.CONDITION, "transition A -> B"),
    AnswerKey("trans_AC", 2, Kind.CONDITION, "transition A -> C"),
    AnswerKey("trans_BC", 2, Kind.CONDITION, "transition B -> C"),
    AnswerKey("trans_BA", 2, Kind.CONDITION, "transition B -> A"),
)

#: key name -> AnswerKey, in the exam's order
KEYS: dict[str, AnswerKey] = {k.name: k for k in _TABLE}


def answer_key(name: str) -> AnswerKey:
    """The :class:`AnswerKey` called ``name``; :class:`UnknownNameError` naming close matches."""
    try:
        return KEYS[name]
    except KeyError:
        raise UnknownNameError("answer key", name, KEYS) from None
