"""Every candidate threshold set judged offline on the recorded ``||r||`` traces.

The runs were simulated once, open loop in state A (:mod:`.scenarios`);
here the state machine of Fig. 2 (:mod:`analyses.arm6r.statemachine`) is
replayed on those traces for every set ``(r_low, r_mild, r_severe)`` of a
grid at once (:func:`replay_grid`, vectorised over sets and runs, sample by
sample with the same rules as :func:`~analyses.arm6r.statemachine.next_state`).

**The approximation.**  The thresholds act on the control law only after a
switch: until the first transition the arm runs law A whatever the
thresholds, so the open-loop trace *is* the closed-loop one up to the first
switch, and detection (the first ``||r|| >= r_low``, the exam's
``t_detect``), the first transition, its time and its target (B or C) are
exact.  After it, law B or C would move the arm differently; the residual
estimates ``J_c(q)^T F`` whatever the law, so for a prescribed force
(ramp, pulse) later transitions change only through ``J_c(q)`` and the
noise, while a spring's force depends on the motion itself.  The worst
state reached and the number of A -> B switches are therefore estimates
(labelled so in the report); the first transition is checked against
closed-loop re-runs (:mod:`.checks`).

Examples
--------
>>> y = np.array([[0.0, 1.2, 1.6, 1.2, 0.5, 1.6, 9.0]])
>>> th = np.array([[1.0, 1.5, 8.0]])
>>> r = replay_grid(y, th[:, 0], th[:, 1], th[:, 2])
>>> r.worst.tolist(), r.entries_b.tolist(), r.first_k.tolist(), r.first_state.tolist()
([[2]], [[2]], [[2]], [[1]])
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: how long after the contact's end its window stays open [s] (the residual lags by ~1/K)
RELEASE_WINDOW = 0.15


@dataclass
class Replay:
    """The replay of sets ``g`` on runs ``j``, each (G, R): ``worst`` state code reached
    (0 A, 1 B, 2 C), ``entries_b`` (A -> B switches), ``entries_c``, ``first_k`` (sample of
    the first transition, -1 none), ``first_state`` (its target code, 0 none)."""

    worst: np.ndarray
    entries_b: np.ndarray
    entries_c: np.ndarray
    first_k: np.ndarray
    first_state: np.ndarray


def replay_grid(Y, r_low, r_mild, r_severe, b_to_a: str = "r_low") -> Replay:
    """Replay the state machine (start in A) on every row of ``Y`` (R, T) [N m] for every
    set ``(r_low[g], r_mild[g], r_severe[g])`` (G,) at once; see :class:`Replay`.

    Padding a row with 0 (below every ``r_low``) adds no transition into B or C.

    Not sample by sample: the rules of :func:`~analyses.arm6r.statemachine.next_state`
    give every output in closed form, vectorised over the samples too (a test holds it to
    ``statemachine.replay``):

    * C is final and entered from A or B alike at ``y >= r_severe``: the entry into C is the
      first sample with ``y >= r_severe`` (:func:`first_crossing`);
    * the first move out of A is the first ``y >= r_mild`` (to C if ``y >= r_severe`` there);
    * before C, ``y < r_severe``, so A and B follow ``(release, r_mild)`` alone: B after
      sample ``k`` exactly when the last ``y >= r_mild`` up to ``k`` comes after the last
      ``y < release`` (with ``release = r_mild``: when ``y_k >= r_mild``).  The A -> B
      entries before C are counted per distinct ``(release, r_mild)`` pair, not per set.
    """
    Y = np.asarray(Y, float)
    R, T = Y.shape
    rl, rm, rs = (np.asarray(a, float).reshape(-1) for a in (r_low, r_mild, r_severe))
    release = rl if b_to_a == "r_low" else rm
    G = rl.shape[0]
    worst = np.zeros((G, R), np.int8)
    eb = np.zeros((G, R), np.int32)
    ec = np.zeros((G, R), np.int32)
    first_k = np.full((G, R), -1, np.int32)
    first_state = np.zeros((G, R), np.int8)
    if G == 0 or R == 0 or T == 0:
        return Replay(worst, eb, ec, first_k, first_state)
    rows = np.arange(R)[None, :]
    us, inv_s = np.unique(rs, return_inverse=True)
    to_c = first_crossing(Y, us)[inv_s]  # (G, R), -1: never
    um, inv_m = np.unique(rm, return_inverse=True)
    fm = first_crossing(Y, um)[inv_m]
    moved = fm >= 0
    first_k[:] = fm
    first_state[:] = np.where(moved, np.where(Y[rows, np.maximum(fm, 0)] >= rs[:, None], 2, 1), 0)
    worst[:] = np.where(to_c >= 0, 2, np.where(moved, 1, 0))
    ec[:] = to_c >= 0
    # A -> B entries strictly before the entry into C (all of them if none)
    upto = np.where(to_c < 0, T, to_c)  # samples 0 .. upto - 1 count
    pairs, inv_p = np.unique(np.column_stack([release, rm]), axis=0, return_inverse=True)
    inv_p = inv_p.reshape(-1)
    ks = np.arange(T, dtype=np.int16 if T < 2**15 else np.int32)
    peak = Y.max(axis=1)
    for p, (lo, hi) in enumerate(pairs.tolist()):
        gs = np.flatnonzero(inv_p == p)
        act = np.flatnonzero(peak >= hi)  # the other rows never reach r_mild: no entry
        if not len(act):
            continue
        Ya = Y[act]
        high = Ya >= hi
        if lo < hi:
            last_low = np.maximum.accumulate(np.where(Ya < lo, ks, -1), axis=1)
            in_b = np.maximum.accumulate(np.where(high, ks, -1), axis=1) > last_low
        else:
            in_b = high
        entry = in_b.copy()
        entry[:, 1:] &= ~in_b[:, :-1]
        count = np.zeros((len(act), T + 1), np.int32)
        np.cumsum(entry, axis=1, out=count[:, 1:])
        eb[gs[:, None], act[None, :]] = count[np.arange(len(act))[None, :], upto[gs][:, act]]
    return Replay(worst, eb, ec, first_k, first_state)


def replay_grid_by_samples(Y, r_low, r_mild, r_severe, b_to_a: str = "r_low") -> Replay:
    """:func:`replay_grid` the plain way, one sample at a time over the (G, R) states
    (kept for the tests: two routes to the same numbers)."""
    Y = np.asarray(Y, float)
    R, T = Y.shape
    rl, rm, rs = (np.asarray(a, float)[:, None] for a in (r_low, r_mild, r_severe))
    release = rl if b_to_a == "r_low" else rm
    G = rl.shape[0]
    S = np.zeros((G, R), np.int8)
    worst = np.zeros((G, R), np.int8)
    eb = np.zeros((G, R), np.int32)
    ec = np.zeros((G, R), np.int32)
    first_k = np.full((G, R), -1, np.int32)
    first_state = np.zeros((G, R), np.int8)
    for k in range(T):
        y = Y[:, k][None, :]
        in_a, in_b = S == 0, S == 1
        to_c = (in_a | in_b) & (y >= rs)
        to_b = in_a & (y >= rm) & ~to_c
        to_a = in_b & (y < release) & ~to_c
        fresh = in_a & (to_b | to_c) & (first_k < 0)
        first_k[fresh] = k
        first_state[fresh] = np.where(to_c, 2, 1)[fresh]
        eb += to_b
        ec += to_c
        S[to_c] = 2
        S[to_b] = 1
        S[to_a] = 0
        np.maximum(worst, S, out=worst)
    return Replay(worst, eb, ec, first_k, first_state)


def first_crossing(Y, levels):
    """``k[u, j]``: the first sample of row ``j`` of ``Y`` (R, T) with ``Y >= levels[u]``
    (-1 if none), for each level (U,).

    >>> first_crossing(np.array([[0.0, 2.0, 3.0], [0.0, 0.0, 0.0]]), [1.0, 2.5]).tolist()
    [[1, -1], [2, -1]]
    """
    Y = np.asarray(Y, float)
    out = np.full((len(levels), Y.shape[0]), -1, np.int64)
    for u, level in enumerate(levels):
        hit = Y >= level
        any_ = hit.any(axis=1)
        out[u, any_] = hit[any_].argmax(axis=1)
    return out


def upcrossings(Y, levels):
    """Total upcrossings of each level (U,) over the rows of ``Y`` (R, T): samples with
    ``Y >= level`` whose predecessor (or the row start) is below it.

    >>> upcrossings(np.array([[2.0, 0.0, 2.0, 2.0, 0.0]]), [1.0]).tolist()
    [2]
    """
    Y = np.asarray(Y, float)
    out = []
    for level in levels:
        hit = Y >= level
        up = hit[:, 1:] & ~hit[:, :-1]
        out.append(int(hit[:, 0].sum() + up.sum()))
    return np.array(out, np.int64)


def threshold_grid(r_low_values, ratios, r_severe_values):
    """Every ``(r_low, r_mild = ratio r_low, r_severe)`` of the grid with ``r_severe > r_mild``,
    as a (G, 3) array [N m], rows sorted by r_low, ratio, r_severe.

    >>> threshold_grid([1.0], [1.5, 4.0], [3.0, 5.0]).tolist()
    [[1.0, 1.5, 3.0], [1.0, 1.5, 5.0], [1.0, 4.0, 5.0]]
    """
    rows = [(rl, rl * q, rs) for rl in r_low_values for q in ratios for rs in r_severe_values
            if rs > rl * q]
    return np.array(rows, float).reshape(-1, 3)


def windows(records, starts):
    """The contact windows as padded matrices: ``(Y, T_rel)`` each (R, W): ``||r||`` from the
    contact's start to ``RELEASE_WINDOW`` after its end (0-padded) and the time since the
    start [s] (inf-padded)."""
    rows, times = [], []
    for rec, start in zip(records, starts):
        stop = rec.contact_end + RELEASE_WINDOW
        sel = (rec.t >= start) & (rec.t <= stop)
        rows.append(rec.norm_r[sel])
        times.append(rec.t[sel] - start)
    W = max([len(r) for r in rows] + [1])
    Y = np.zeros((len(rows), W))
    Tr = np.full((len(rows), W), np.inf)
    for j, (r, t) in enumerate(zip(rows, times)):
        Y[j, :len(r)], Tr[j, :len(t)] = r, t
    return Y, Tr


def padded(records):
    """The free-motion traces as one 0-padded (R, T) matrix and their total time [s]."""
    W = max([len(r.norm_r) for r in records] + [1])
    Y = np.zeros((len(records), W))
    for j, rec in enumerate(records):
        Y[j, :len(rec.norm_r)] = rec.norm_r
    total = float(sum(rec.t[-1] for rec in records if len(rec.t)))
    return Y, total


def pareto_mask(objectives) -> np.ndarray:
    """Rows of ``objectives`` (G, m), all to be minimised, that no other row dominates
    (no worse in every column, better in one).  NaN counts as +inf.

    >>> pareto_mask(np.array([[0, 1], [1, 0], [1, 1], [0, 1]])).tolist()
    [True, True, False, True]
    """
    X = np.where(np.isnan(objectives), np.inf, np.asarray(objectives, float))
    keep = np.ones(len(X), bool)
    for i in range(len(X)):
        le = np.all(X <= X[i], axis=1)
        lt = np.any(X < X[i], axis=1)
        if np.any(le & lt):
            keep[i] = False
    return keep
