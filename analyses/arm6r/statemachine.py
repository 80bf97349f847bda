"""The state diagram of Fig. 2: thresholds and the transition function, as pure functions.

The states and the rules are the exam pack's (``method.yaml``, read by
:mod:`robocheck.analyses.exams.method`), declared there once; for the built-in exam:
``A`` (normal operation, eq. 11), ``B`` (position task kept, orientation relaxed,
eq. 12), ``C`` (task abandoned, eq. 13; final), thresholds ``0 < r_low < r_mild <
r_severe`` on ``||r||``, and

* A -> B when ``r_mild <= ||r|| < r_severe``;
* A -> C and B -> C when ``||r|| >= r_severe``;
* B -> A when ``||r|| < r_low`` (hysteresis), or ``||r|| < r_mild`` (the
  exam's alternative, ``b_to_a="r_mild"``).

:func:`next_state` runs the declared rules compiled to bands of ``||r||`` (the
simulator calls it every control period); :func:`condition_holds`, which the replay
audit asks, evaluates the declared condition itself.

Examples
--------
>>> th = Thresholds(1.0, 1.5, 8.0)
>>> next_state("A", 1.6, th)
('B', 'r_mild <= ||r|| < r_severe')
>>> next_state("B", 1.2, th)            # inside the hysteresis band: stay
('B', None)
>>> next_state("B", 1.2, th, b_to_a="r_mild")
('A', '||r|| < r_mild')
>>> next_state("C", 0.0, th)             # C is final
('C', None)
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np


@dataclass(frozen=True)
class Thresholds:
    """``0 < r_low < r_mild < r_severe`` [N m]; raises ``ValueError`` naming the field otherwise."""

    r_low: float
    r_mild: float
    r_severe: float

    def __post_init__(self):
        for name in ("r_low", "r_mild", "r_severe"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not np.isfinite(v):
                raise ValueError(f"{name}: expected a finite number, got {v!r}")
        if not self.r_low > 0:
            raise ValueError(f"r_low: must be > 0, got {self.r_low:g}")
        if not self.r_mild > self.r_low:
            raise ValueError(f"r_mild: must be > r_low ({self.r_low:g}), got {self.r_mild:g}")
        if not self.r_severe > self.r_mild:
            raise ValueError(f"r_severe: must be > r_mild ({self.r_mild:g}), got {self.r_severe:g}")


def _method():
    from robocheck.analyses.exams.method import method

    return method()


def states() -> tuple[str, ...]:
    """The states of the pack's diagram, the initial one first (``('A', 'B', 'C')``)."""
    return _method().states


def rules() -> tuple[str, ...]:
    """The names of the alternative rules (``b_to_a``), the default first (``('r_low', 'r_mild')``)."""
    return _method().rules


def table(th: Thresholds, b_to_a: str = "") -> dict:
    """state -> the rules leaving it, as bands of ``||r||``
    (:func:`~robocheck.analyses.exams.method.transition_table`)."""
    return _table(_method(), th, b_to_a)


def _table(m, th: Thresholds, b_to_a: str) -> dict:
    from robocheck.analyses.exams.method import transition_table  # (cached there)

    return transition_table(m, asdict(th), b_to_a)


def next_state(state: str, norm_r: float, th: Thresholds, b_to_a: str = ""):
    """The state after observing ``norm_r`` [N m] in ``state``, and the condition that fired (or None).

    The one transition function (:func:`transition_function` for a run, which the
    simulator calls every control period); ``b_to_a`` names the alternative rule ("" the
    default).
    """
    return transition_function(th, b_to_a)(state, norm_r)


def transition_function(th: Thresholds, b_to_a: str = ""):
    """:func:`next_state` for one run's thresholds and rule, the rules looked up once:
    ``f(state, norm_r) -> (state, condition or None)`` (the simulator calls it every
    control period; the look-up of the pack in use is a third of a call).

    >>> f = transition_function(Thresholds(1.0, 1.5, 8.0))
    >>> f("A", 1.6), f("B", 1.2)
    (('B', 'r_mild <= ||r|| < r_severe'), ('B', None))
    """
    table = _table(_method(), th, b_to_a)

    def transition(state: str, norm_r: float):
        rows = table.get(state)
        if rows is None:
            raise ValueError(f"unknown state {state!r}")
        for target, lo, lo_closed, hi, hi_closed, label in rows:
            if (norm_r >= lo if lo_closed else norm_r > lo) and \
                    (norm_r <= hi if hi_closed else norm_r < hi):
                return target, label
        return state, None

    return transition


def condition_holds(condition: str, norm_r: float, th: Thresholds) -> bool:
    """Whether a recorded transition condition (its label) is true of ``norm_r``: the
    declared condition evaluated as written, not through :func:`next_state`'s bands."""
    from robocheck.analyses.grading.conditions import holds

    for t in _method().transitions:
        if t.label == condition:
            return bool(holds(t.tree, {"norm_r": float(norm_r), **asdict(th)}))
    raise ValueError(f"unknown condition {condition!r}")


def replay(norms, th: Thresholds, b_to_a: str = "", initial: str = "") -> list[str]:
    """States sample by sample from a ``||r||`` trace, starting in ``initial``.

    Sample ``k`` gives the state after observing ``norms[k]``; ``initial`` "" is the
    diagram's initial state.

    >>> replay([0.0, 2.0, 1.2, 0.5, 9.0], Thresholds(1.0, 1.5, 8.0))
    ['A', 'B', 'B', 'A', 'C']
    """
    state = initial or states()[0]
    transition = transition_function(th, b_to_a)
    out = []
    for n in norms:
        state, _ = transition(state, float(n))
        out.append(state)
    return out


def visited(states) -> list[str]:
    """The sequence of states visited (runs collapsed).

    >>> visited("AABBBAC")
    ['A', 'B', 'A', 'C']
    """
    out: list[str] = []
    for s in states:
        if not out or out[-1] != s:
            out.append(s)
    return out


def matches_expected(seq, expected) -> bool:
    """Whether a visited sequence matches ``expected``.

    A trailing ``"..."`` in ``expected`` means the last two states may keep
    alternating (chattering) before the sequence ends in one of them.

    >>> matches_expected(list("ABABABA"), ["A", "B", "A", "..."])
    True
    >>> matches_expected(list("ABC"), ["A", "B", "A", "..."])
    False
    """
    seq, expected = list(seq), list(expected)
    if not expected or expected[-1] != "...":
        return seq == expected
    prefix = expected[:-1]
    if seq[: len(prefix)] != prefix:
        return False
    return all(seq[i] == seq[i - 2] for i in range(max(2, len(prefix)), len(seq)))
