"""The threshold-roc figures: ROC curves and delays against the thresholds."""

from __future__ import annotations

import numpy as np

from robocheck.analyses.core.result import Figure, pyplot
from robocheck.analyses.threshold_roc.compute import RATIOS, rule_of_three

COLOURS = {"touch": "#7f7f7f", "mild": "#1f77b4", "severe": "#d62728"}
#: r_low curves drawn in the switch ROC
ROC_CURVES = 5
# Fixed layouts (subplots_adjust: what tight_layout gave at the defaults, with room for
# tick labels a few characters longer), saved as laid out (robocheck_bbox = None):
# tight_layout, then a tight box, would each measure every text once more before the
# SVG is drawn.


def all_figures(ev) -> list[Figure]:
    return [roc_figure(ev), delay_figure(ev)]


def _by_r_low(m):
    """Indices of the first set of each r_low value (detection depends on r_low alone)."""
    _, first = np.unique(m.sets[:, 0], return_index=True)
    return first[np.argsort(m.sets[first, 0])]


def _switch_probability(m):
    n = {c: m.n[c] for c in ("mild", "severe") if m.n[c]}
    tot = sum(n.values()) or 1
    return sum(m.p_switch[c] * v for c, v in n.items()) / tot


def roc_figure(ev) -> Figure:
    plt = pyplot()
    m = ev.metrics
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4))
    idx = _by_r_low(m)
    for c, col in COLOURS.items():
        if m.n.get(c):
            a1.plot(m.false_detections[idx], m.p_detect[c][idx], "o-", color=col, ms=3, label=c)
    a1.set_xscale("symlog", linthresh=100.0)
    a1.set_xlabel("false detections per hour of free motion")
    a1.set_ylabel("detection probability")
    a1.set_title("detection at r_low (points: r_low values)")
    a1.legend(fontsize=8)
    ps = _switch_probability(m)
    values = np.unique(m.sets[:-1, 0])
    picks = values[np.linspace(0, len(values) - 1, min(ROC_CURVES, len(values))).astype(int)]
    cmap = plt.get_cmap("viridis")
    for i, rl in enumerate(picks):
        rows = [int(np.nonzero((m.sets[:, 0] == rl) & np.isclose(m.sets[:, 1], q * rl))[0][-1])
                for q in RATIOS if np.any((m.sets[:, 0] == rl) & np.isclose(m.sets[:, 1], q * rl))]
        a2.plot(m.false_switches[rows], ps[rows], "o-", ms=3, color=cmap(i / max(1, len(picks) - 1)),
                label=f"r_low = {rl:.3g}")
    a2.set_xscale("symlog", linthresh=100.0)
    a2.set_xlabel("false switches per hour of free motion")
    a2.set_ylabel("P(switch | mild or impact)")
    a2.set_title("switch at r_mild (points: r_mild / r_low)")
    a2.legend(fontsize=7)
    for ax in (a1, a2):
        ax.grid(alpha=0.3)
        ax.set_ylim(-0.03, 1.03)
    fig.subplots_adjust(left=0.08, right=0.985, bottom=0.152, top=0.909, wspace=0.18)
    fig.robocheck_bbox = None
    return Figure.from_matplotlib(
        fig, "roc", "ROC curves of the thresholds",
        f"Left: the detection probability within the contact's window per class against the "
        f"false detections (upcrossings of r_low) per hour of free motion, one point per r_low; "
        f"below the noise floor ||r|| stays above r_low and the upcrossings fall again, so the "
        f"curves fold back at the lowest r_low. Right: the probability "
        f"that a mild contact or an impact switches the state against the false switches per "
        f"hour, one curve per r_low, one point per ratio r_mild / r_low ({', '.join(map(str, RATIOS))}). "
        f"Zero false alarms in {ev.metrics.free_time:.0f} s of free motion means fewer than "
        f"{rule_of_three(ev.metrics.free_time):.0f} per hour at 95 %.")


def delay_figure(ev) -> Figure:
    plt = pyplot()
    m = ev.metrics
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4))
    idx = _by_r_low(m)
    for c in ("mild", "severe"):
        if m.n.get(c):
            a1.plot(m.sets[idx, 0], 1e3 * m.detect_delay_median[c][idx], "o-", ms=3,
                    color=COLOURS[c], label=f"{c}: median")
            a1.plot(m.sets[idx, 0], 1e3 * m.detect_delay_p90[c][idx], "--", color=COLOURS[c],
                    label=f"{c}: 90th percentile")
    a1.set_xscale("log")
    a1.set_xlabel("r_low [N m]")
    a1.set_ylabel("detection delay [ms]")
    a1.set_title("t_detect - contact start")
    _, first = np.unique(m.sets[:, 1], return_index=True)
    order = first[np.argsort(m.sets[first, 1])]
    for c in ("mild", "severe"):
        if m.n.get(c):
            a2.plot(m.sets[order, 1], 1e3 * m.switch_delay_median[c][order], ".", ms=4,
                    color=COLOURS[c], label=f"{c}: median")
    a2.set_xscale("log")
    a2.set_xlabel("r_mild [N m]")
    a2.set_ylabel("first-switch delay [ms]")
    a2.set_title("first switch - contact start")
    best = m.sets[ev.best]
    a1.axvline(best[0], color="k", lw=0.8, ls=":")
    a2.axvline(best[1], color="k", lw=0.8, ls=":")
    from matplotlib.ticker import NullFormatter

    for ax in (a1, a2):
        ax.xaxis.set_minor_formatter(NullFormatter())  # the log axis's minor labels overlap
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.subplots_adjust(left=0.085, right=0.985, bottom=0.152, top=0.909, wspace=0.19)
    fig.robocheck_bbox = None
    return Figure.from_matplotlib(
        fig, "delays", "Detection and reaction delays against the thresholds",
        "Left: the delay from a contact's start to t_detect (first ||r|| >= r_low) per r_low, "
        "median and 90th percentile of the detected runs. Right: the median delay of the first "
        "switch (A -> B or C, exact) per r_mild. Dotted: the recommended set.")
