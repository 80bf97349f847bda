"""The threshold-roc figures: ROC curves and delays against the thresholds."""

from __future__ import annotations

import numpy as np

from robocheck.analyses.core.result import Figure, pyplot
from robocheck.analyses.threshold_roc.compute import RATIOS, rule_of_three

#: colour-blind safe on white (Okabe and Ito's palette; no yellow): touch, mild, impact
COLOURS = {"touch": "#555555", "mild": "#0072B2", "severe": "#D55E00"}
#: the r_low curves of the switch ROC, in order (Okabe-Ito, dark enough on white)
CURVE_COLOURS = ("#0072B2", "#D55E00", "#009E73", "#CC79A7", "#000000")
#: r_low curves drawn in the switch ROC
ROC_CURVES = len(CURVE_COLOURS)
#: the panels stacked, at a width that a phone shows near its own size (5 in, 360 pt, shown
#: at ~370 px on a 390 px screen) with text of 11.5 pt and more (over 11 px there)
WIDTH_IN, PANEL_IN = 5.0, 3.2
FONT_PT, SMALL_PT = 12.0, 11.5
# Fixed layouts (subplots_adjust: what tight_layout gave, with room for tick labels a few
# characters longer), saved as laid out (robocheck_bbox = None): tight_layout, then a
# tight box, would each measure every text once more before the SVG is drawn.


#: the id of the ROC figure (the answer's)
ROC = "roc"

def _figure(plt):
    """Two panels stacked, the text sizes of :data:`FONT_PT`."""
    fig, axes = plt.subplots(2, 1, figsize=(WIDTH_IN, 2 * PANEL_IN + 0.4))
    for ax in axes:
        ax.tick_params(labelsize=SMALL_PT)
    fig.subplots_adjust(left=0.15, right=0.97, bottom=0.085, top=0.955, hspace=0.42)
    fig.robocheck_bbox = None
    return fig, axes


def all_figures(ev) -> list[Figure]:
    """The ROC and the delay figures, each declaring its smallest text (:data:`SMALL_PT`)."""
    from robocheck.analyses.arm6r.figures import mark_type

    out = [roc_figure(ev), delay_figure(ev)]
    for f in out:
        f.svg = mark_type(f.svg, SMALL_PT)
    return out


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
    fig, (a1, a2) = _figure(plt)
    idx = _by_r_low(m)
    for (c, col), marker in zip(COLOURS.items(), "s^o"):
        if m.n.get(c):
            a1.plot(m.false_detections[idx], m.p_detect[c][idx], marker + "-", color=col, ms=4,
                    label=c)
    a1.set_xscale("symlog", linthresh=100.0)
    a1.set_xlabel("false detections per hour of free motion", fontsize=FONT_PT)
    a1.set_ylabel("detected", fontsize=FONT_PT)
    a1.set_title(r"detection at $r_{\mathrm{low}}$ (a point per $r_{\mathrm{low}}$)",
                 fontsize=FONT_PT)
    a1.legend(fontsize=SMALL_PT)
    ps = _switch_probability(m)
    values = np.unique(m.sets[:-1, 0])
    picks = values[np.linspace(0, len(values) - 1, min(ROC_CURVES, len(values))).astype(int)]
    for i, rl in enumerate(picks):
        rows = [int(np.nonzero((m.sets[:, 0] == rl) & np.isclose(m.sets[:, 1], q * rl))[0][-1])
                for q in RATIOS if np.any((m.sets[:, 0] == rl) & np.isclose(m.sets[:, 1], q * rl))]
        a2.plot(m.false_switches[rows], ps[rows], "os^Dv"[i] + "-", ms=4, color=CURVE_COLOURS[i],
                label=rf"$r_{{\mathrm{{low}}}}$ = {rl:.3g} N m")
    a2.set_xscale("symlog", linthresh=100.0)
    a2.set_xlabel("false switches per hour of free motion", fontsize=FONT_PT)
    a2.set_ylabel("mild or impact switched", fontsize=FONT_PT)
    a2.set_title(r"switch at $r_{\mathrm{mild}}$ (a point per $r_{\mathrm{mild}} / r_{\mathrm{low}}$)",
                 fontsize=FONT_PT)
    a2.legend(fontsize=SMALL_PT, ncol=2)
    from matplotlib.ticker import PercentFormatter

    for ax in (a1, a2):
        ax.grid(alpha=0.3)
        ax.set_ylim(-0.03, 1.03)
        ax.yaxis.set_major_formatter(PercentFormatter(1.0))
    return Figure.from_matplotlib(
        fig, ROC, "ROC curves of the thresholds",
        f"Top: the share of the contacts of each class detected within the contact's window "
        f"against the false detections (upcrossings of r_low) per hour of free motion, one point "
        f"per r_low; below the noise floor ‖r‖ stays above r_low and the upcrossings fall again, "
        f"so the curves fold back at the lowest r_low. Bottom: the share "
        f"that a mild contact or an impact switches the state against the false switches per "
        f"hour, one curve per r_low, one point per ratio r_mild / r_low ({', '.join(map(str, RATIOS))}). "
        f"Zero false alarms in {ev.metrics.free_time:.0f} s of free motion means fewer than "
        f"{rule_of_three(ev.metrics.free_time):.0f} per hour at 95 %.")


def delay_figure(ev) -> Figure:
    plt = pyplot()
    m = ev.metrics
    fig, (a1, a2) = _figure(plt)
    idx = _by_r_low(m)
    for c in ("mild", "severe"):
        if m.n.get(c):
            a1.plot(m.sets[idx, 0], 1e3 * m.detect_delay_median[c][idx], "o-", ms=4,
                    color=COLOURS[c], label=f"{c}: median")
            a1.plot(m.sets[idx, 0], 1e3 * m.detect_delay_p90[c][idx], "--", color=COLOURS[c],
                    label=f"{c}: 90th percentile")
    a1.set_xscale("log")
    a1.set_xlabel(r"$r_{\mathrm{low}}$ [N m]", fontsize=FONT_PT)
    a1.set_ylabel("detection delay [ms]", fontsize=FONT_PT)
    a1.set_title(r"$t_{\mathrm{detect}}$ $-$ contact start", fontsize=FONT_PT)
    _, first = np.unique(m.sets[:, 1], return_index=True)
    order = first[np.argsort(m.sets[first, 1])]
    for c in ("mild", "severe"):
        if m.n.get(c):
            a2.plot(m.sets[order, 1], 1e3 * m.switch_delay_median[c][order], "o" if c == "mild"
                    else "^", ms=4, color=COLOURS[c], label=f"{c}: median")
    a2.set_xscale("log")
    a2.set_xlabel(r"$r_{\mathrm{mild}}$ [N m]", fontsize=FONT_PT)
    a2.set_ylabel("first-switch delay [ms]", fontsize=FONT_PT)
    a2.set_title(r"first switch $-$ contact start", fontsize=FONT_PT)
    best = m.sets[ev.best]
    a1.axvline(best[0], color="k", lw=0.8, ls=":")
    a2.axvline(best[1], color="k", lw=0.8, ls=":")
    from matplotlib.ticker import NullFormatter

    for ax in (a1, a2):
        ax.xaxis.set_minor_formatter(NullFormatter())  # the log axis's minor labels overlap
        ax.grid(alpha=0.3)
        ax.legend(fontsize=SMALL_PT)
    fig_ = Figure.from_matplotlib(
        fig, "delays", "Detection and reaction delays against the thresholds",
        "Top: the delay from a contact's start to t_detect (first ‖r‖ >= r_low) per r_low, "
        "median and 90th percentile of the detected runs. Bottom: the median delay of the first "
        "switch (A → B or A → C, exact) per r_mild. Dotted: the recommended set.")
    fig_.appendix = True
    return fig_
