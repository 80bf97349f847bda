"""The state diagram of Fig. 2: thresholds and transition rules, as pure functions.

States: ``A`` (normal operation, eq. 11), ``B`` (position task kept,
orientation relaxed, eq. 12), ``C`` (task abandoned, eq. 13; final).
Thresholds ``0 < r_low < r_mild < r_severe`` on ``||r||``:

* A -> B when ``r_mild <= ||r|| < r_severe``;
* A -> C and B -> C when ``||r|| >= r_severe``;
* B -> A when ``||r|| < r_low`` (hysteresis), or ``||r|| < r_mild`` (the
  exam's alternative, ``b_to_a="r_mild"``).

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

from dataclasses import dataclass

import numpy as np

STATES = ("A", "B", "C")
B_TO_A = ("r_low", "r_mild")
COND_AB = "r_mild <= ||r|| < r_severe"
COND_C = "||r|| >= r_severe"
COND_BA = {"r_low": "||r|| < r_low", "r_mild": "||r|| < r_mild"}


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

    def release(self, b_to_a: str) -> float:
        """The B -> A threshold for the chosen rule."""
        return self.r_low if b_to_a == "r_low" else self.r_mild


def next_state(state: str, norm_r: float, th: Thresholds, b_to_a: str = "r_low"):
    """The state after observing ``norm_r`` [N m] in ``state``, and the condition that fired (or None).

    The one implementation of the rules: the simulator calls it at every
    control period, the replay audit over a recorded trace.
    """
    if state == "A":
        if norm_r >= th.r_severe:
            return "C", COND_C
        if norm_r >= th.r_mild:
            return "B", COND_AB
        return "A", None
    if state == "B":
        if norm_r >= th.r_severe:
            return "C", COND_C
        # th.release(b_to_a), written out: the simulator calls this every period
        if norm_r < (th.r_low if b_to_a == "r_low" else th.r_mild):
            return "A", COND_BA[b_to_a]
        return "B", None
    if state == "C":
        return "C", None
    raise ValueError(f"unknown state {state!r}")


def condition_holds(condition: str, norm_r: float, th: Thresholds) -> bool:
    """Whether a recorded transition condition is true of ``norm_r``."""
    if condition == COND_AB:
        return th.r_mild <= norm_r < th.r_severe
    if condition == COND_C:
        return norm_r >= th.r_severe
    if condition == COND_BA["r_low"]:
        return norm_r < th.r_low
    if condition == COND_BA["r_mild"]:
        return norm_r < th.r_mild
    raise ValueError(f"unknown condition {condition!r}")


def replay(norms, th: Thresholds, b_to_a: str = "r_low", initial: str = "A") -> list[str]:
    """States sample by sample from a ``||r||`` trace, starting in ``initial``.

    Sample ``k`` gives the state after observing ``norms[k]``.

    >>> replay([0.0, 2.0, 1.2, 0.5, 9.0], Thresholds(1.0, 1.5, 8.0))
    ['A', 'B', 'B', 'A', 'C']
    """
    state = initial
    out = []
    for n in norms:
        state, _ = next_state(state, float(n), th, b_to_a)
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
