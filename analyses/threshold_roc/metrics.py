"""The campaign's numbers for every threshold set: false alarms, detection, delays, errors.

:func:`evaluate` turns the recorded runs and a threshold grid into one
:class:`Metrics` (arrays over the grid's sets); :func:`recommend` picks a
set.  Definitions (``t_detect`` is the exam's: the first ``||r|| >= r_low``):

* false detections per hour: upcrossings of ``r_low`` in free motion;
* false switches per hour: transitions A -> B or A -> C of the replayed
  state machine in free motion;
* per class (touch, mild, severe by the peak force felt): the detection
  probability within the contact's window, the detection delay
  (``t_detect`` minus the contact's start), the first transition and its
  delay (exact), the worst state reached and the A -> B switches (estimates,
  see :mod:`.grid`);
* the error rate: the mean over the three classes of the fraction of runs
  whose worst state is not the desired one (touch: A -- detected or not, the
  task goes on; mild: B; severe: C).  ``mild_to_c`` (a mild contact sent to
  C) and ``severe_in_b`` (an impact kept in B) are its two costly parts.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from robocheck.analyses.threshold_roc import grid as gr
from robocheck.analyses.threshold_roc.scenarios import CLASSES

DESIRED = {"touch": 0, "mild": 1, "severe": 2}
HOUR = 3600.0


@dataclass
class Metrics:
    """Arrays over the grid's G sets (``sets`` (G, 3) [N m]); per-class dicts keyed by class.

    Rates are fractions in [0, 1]; delays [s] (NaN where nothing was detected).
    """

    sets: np.ndarray
    free_time: float
    false_detections: np.ndarray  # per hour
    false_switches: np.ndarray  # per hour
    n: dict
    p_detect: dict = field(default_factory=dict)
    detect_delay_median: dict = field(default_factory=dict)
    detect_delay_p90: dict = field(default_factory=dict)
    p_switch: dict = field(default_factory=dict)
    switch_delay_median: dict = field(default_factory=dict)
    correct: dict = field(default_factory=dict)
    first_correct: dict = field(default_factory=dict)
    switches_per_contact: dict = field(default_factory=dict)
    switches_per_contact_no_hysteresis: dict = field(default_factory=dict)
    mild_to_c: np.ndarray | None = None
    severe_in_b: np.ndarray | None = None
    error: np.ndarray | None = None
    #: the detection delays [s] of every run (per class: (U, R) over the unique r_low values)
    r_low_values: np.ndarray | None = None
    detect_delays: dict = field(default_factory=dict)


def _delays(k, Trel):
    """Times since the start [s] of first-crossing samples ``k`` (U, R), NaN where -1."""
    rows = np.arange(k.shape[1])[None, :]
    d = Trel[rows, np.maximum(k, 0)]
    return np.where(k >= 0, d, np.nan)


def _nanstat(a, q):
    """``nanpercentile`` along the runs, NaN (quietly) where a set detected nothing."""
    out = np.full(a.shape[0], np.nan)
    ok = ~np.all(np.isnan(a), axis=1)
    if ok.any():
        out[ok] = np.nanpercentile(a[ok], q, axis=1)
    return out


def evaluate(sets, contact_records, classes, starts, free_records) -> Metrics:
    """The :class:`Metrics` of every set of ``sets`` (G, 3) (see the module docstring).

    ``contact_records`` with their ``classes`` and contact ``starts`` [s]; ``free_records``
    the free-motion runs.
    """
    sets = np.asarray(sets, float)
    rl, rm, rs = sets.T
    Yf, free_time = gr.padded(free_records)
    ul, inv_l = np.unique(rl, return_inverse=True)
    fd = gr.upcrossings(Yf, ul)[inv_l] / free_time * HOUR
    fr = gr.replay_grid(Yf, rl, rm, rs)
    fs = ((fr.entries_b + fr.entries_c).sum(axis=1)) / free_time * HOUR
    classes = np.asarray(classes)
    m = Metrics(sets, free_time, fd, fs, {c: int(np.sum(classes == c)) for c in CLASSES},
                r_low_values=ul)
    errors = []
    for c in CLASSES:
        sel = np.nonzero(classes == c)[0]
        recs = [contact_records[j] for j in sel]
        if not recs:
            for d in (m.p_detect, m.detect_delay_median, m.detect_delay_p90, m.p_switch,
                      m.switch_delay_median, m.correct, m.first_correct, m.switches_per_contact,
                      m.switches_per_contact_no_hysteresis):
                d[c] = np.full(len(sets), np.nan)
            continue
        Y, Trel = gr.windows(recs, [starts[j] for j in sel])
        dl = _delays(gr.first_crossing(Y, ul), Trel)  # (U, R)
        m.detect_delays[c] = dl
        m.p_detect[c] = np.mean(~np.isnan(dl), axis=1)[inv_l]
        m.detect_delay_median[c] = _nanstat(dl, 50)[inv_l]
        m.detect_delay_p90[c] = _nanstat(dl, 90)[inv_l]
        rp = gr.replay_grid(Y, rl, rm, rs)
        rp_nh = gr.replay_grid(Y, rl, rm, rs, b_to_a="r_mild")
        rows = np.arange(Y.shape[0])[None, :]
        sd = np.where(rp.first_k >= 0, Trel[rows, np.maximum(rp.first_k, 0)], np.nan)
        m.p_switch[c] = np.mean(rp.first_k >= 0, axis=1)
        m.switch_delay_median[c] = _nanstat(sd, 50)
        m.correct[c] = np.mean(rp.worst == DESIRED[c], axis=1)
        m.first_correct[c] = np.mean(rp.first_state == DESIRED[c], axis=1)
        m.switches_per_contact[c] = rp.entries_b.mean(axis=1)
        m.switches_per_contact_no_hysteresis[c] = rp_nh.entries_b.mean(axis=1)
        if c == "mild":
            m.mild_to_c = np.mean(rp.worst == 2, axis=1)
        if c == "severe":
            m.severe_in_b = np.mean(rp.worst == 1, axis=1)
        errors.append(1.0 - m.correct[c])
    m.mild_to_c = m.mild_to_c if m.mild_to_c is not None else np.full(len(sets), np.nan)
    m.severe_in_b = m.severe_in_b if m.severe_in_b is not None else np.full(len(sets), np.nan)
    m.error = np.mean(errors, axis=0) if errors else np.full(len(sets), np.nan)
    return m


def reaction_delay(m: Metrics) -> np.ndarray:
    """The median delay of the first switch of an impact [s] (of a mild contact where no
    impact was switched), per set; NaN where neither switched."""
    sev = m.switch_delay_median.get("severe")
    mild = m.switch_delay_median.get("mild")
    if sev is None:
        return mild
    return np.where(np.isnan(sev), mild, sev) if mild is not None else sev


def objectives(m: Metrics) -> np.ndarray:
    """(G, 4), all minimised: false detections/h, false switches/h, error rate, reaction delay."""
    return np.column_stack([m.false_detections, m.false_switches, m.error, reaction_delay(m)])


def recommend(m: Metrics) -> int:
    """The index of the recommended set: the fewest false detections (zero if any set has
    none), then the fewest false switches, the lowest error rate, the shortest reaction
    delay, the largest r_low (margin over the noise), in that order."""
    obj = objectives(m)
    delay = np.where(np.isnan(obj[:, 3]), np.inf, obj[:, 3])
    err = np.where(np.isnan(obj[:, 2]), np.inf, obj[:, 2])
    order = np.lexsort((-m.sets[:, 0], delay, err, obj[:, 1], obj[:, 0]))
    return int(order[0])


def best_within(m: Metrics, mask) -> int | None:
    """:func:`recommend` restricted to the sets of ``mask`` (None if it is empty)."""
    idx = np.nonzero(mask)[0]
    if not len(idx):
        return None
    sub = Metrics(m.sets[idx], m.free_time, m.false_detections[idx], m.false_switches[idx], m.n,
                  switch_delay_median={c: v[idx] for c, v in m.switch_delay_median.items()})
    sub.error = m.error[idx]
    return int(idx[recommend(sub)])
