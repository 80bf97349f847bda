"""The answer keys of the exam and what kind of answer each one is.

One table, :data:`KEYS`, says for every key its exercise, its kind (how the
text is parsed and judged) and, for Exercise 1, the shape of the sympy
object expected.  It is the built-in exam pack's (``analyses/exams``), where
each key is declared once with the question that asks for it: the judges are
written for these keys, and a pack in use must ask for the same
(:func:`check_judged`).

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

from robocheck.analyses.core.errors import InputError, UnknownNameError
from robocheck.analyses.exams import AnswerKey, Exam, Kind, builtin

__all__ = ["AnswerKey", "Kind", "KEYS", "answer_key", "check_judged"]

#: key name -> AnswerKey, in the exam's order: the answer keys the judges are written
#: for, the built-in pack's (a pack in use must ask for the same: :func:`check_judged`)
KEYS: dict[str, AnswerKey] = builtin().keys


def check_judged(pack: Exam) -> None:
    """Refuse a pack whose answer keys are not the ones robocheck's judges know (same
    names, kinds and shapes): its answers could not be graded.

    >>> check_judged(builtin())
    """
    mine = {k: (v.kind, v.shape) for k, v in pack.keys.items()}
    judged = {k: (v.kind, v.shape) for k, v in KEYS.items()}
    if mine != judged:
        odd = sorted(set(mine) ^ set(judged)) or sorted(k for k in mine if mine[k] != judged[k])
        raise InputError(f"{pack.folder / 'exam.yaml'}: answer keys {', '.join(odd)}: robocheck "
                         f"judges only the keys {', '.join(KEYS)} with their kinds and shapes")


def answer_key(name: str) -> AnswerKey:
    """The :class:`AnswerKey` called ``name``; :class:`UnknownNameError` naming close matches."""
    try:
        return KEYS[name]
    except KeyError:
        raise UnknownNameError("answer key", name, KEYS) from None
