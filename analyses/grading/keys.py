"""The answer keys of the exam and what kind of answer each one is.

One table, :data:`KEYS`, says for every key its exercise, its kind (how the
text is parsed and judged) and, for Exercise 1, the shape of the sympy
object expected.  It is the exam pack's (``analyses/exams``), where each key
is declared once with the question that asks for it.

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

from robocheck.analyses.core.errors import UnknownNameError
from robocheck.analyses.exams import AnswerKey, Kind, exam

__all__ = ["AnswerKey", "Kind", "KEYS", "answer_key"]

#: key name -> AnswerKey, in the exam's order: the exam pack's answer keys
KEYS: dict[str, AnswerKey] = exam().keys


def answer_key(name: str) -> AnswerKey:
    """The :class:`AnswerKey` called ``name``; :class:`UnknownNameError` naming close matches."""
    try:
        return KEYS[name]
    except KeyError:
        raise UnknownNameError("answer key", name, KEYS) from None
