"""Figures of the ``h-extrema`` analysis (matplotlib, Agg backend).

Each function draws one figure from the kernels of :mod:`analyses.h_kernels`
and returns an :class:`~analyses.result.Figure` (SVG text); nothing is
written to disk.  matplotlib is imported inside the functions.
"""

from __future__ import annotations

import numpy as np

from robocheck.analyses.rp import h_kernels as K
from robocheck.analyses.core.result import Figure, pyplot

#: most curves drawn in one panel; more ratios are thinned evenly
MAX_CURVES = 8
SIZE = (6.4, 3.5)
# Each figure has a fixed layout (subplots_adjust: what tight_layout gave at the exam's
# parameters, with room for tick labels a few characters longer) and is saved as laid
# out (robocheck_bbox = None): tight_layout, then a tight box, would each measure every
# text once more before the SVG is drawn, two thirds of the drawing time.


#: the id of the h(q2) profiles figure (the answer of question 1.3.b's)
H_PROFILES = "h-profiles"

def _thin(values, limit: int = MAX_CURVES):
    """At most ``limit`` values, evenly spread, ends kept.

    >>> _thin(list(range(10)), 4)
    [0, 3, 6, 9]
    """
    values = list(values)
    if len(values) <= limit:
        return values
    idx = np.unique(np.linspace(0, len(values) - 1, limit).round().astype(int))
    return [values[i] for i in idx]


def h_profiles_figure(ratios, *, m2, L2, d_c2, I2) -> Figure:
    """Fig. 3 of the exam: ``h(q2)`` for high (> 1) and low (<= 1) ratios I1/I2.

    Each curve is labelled with its ratio, its maximum over the stroke is
    marked, and the stroke ends ``+-L2`` are drawn.
    """
    plt = pyplot()
    ratios = sorted(set(float(r) for r in ratios), reverse=True)
    groups = [("high ratios I1/I2 > 1", [r for r in ratios if r > 1]),
              ("low ratios I1/I2 <= 1", [r for r in ratios if r <= 1])]
    q = np.linspace(-L2, L2, 801)
    fig, axes = plt.subplots(1, 2, figsize=SIZE)
    thinned = False
    for ax, (title, group) in zip(axes, groups):
        shown = _thin(group)
        thinned |= len(shown) < len(group)
        colours = plt.cm.viridis(np.linspace(0.0, 0.85, max(len(shown), 1)))
        for r, c in zip(shown, colours):
            i1 = r * I2
            ax.plot(q, K.h_values(q, i1, I2, m2, d_c2), color=c, lw=1.4, label=f"{r:g}")
            qm = float(K.q2_max_values(i1, I2, m2, d_c2, L2))
            ax.plot([qm], [float(K.h_values(qm, i1, I2, m2, d_c2))], "o", color=c, ms=4.5,
                    mec="black", mew=0.6)
        for x in (-L2, L2):
            ax.axvline(x, color="0.35", ls="--", lw=0.8)
        ax.axvline(-d_c2, color="0.6", ls=":", lw=0.8)
        ax.set_xlim(-1.08 * L2, 1.08 * L2)
        ax.set_ylim(bottom=0)
        ax.set_title(title, fontsize=9)
        ax.set_xlabel(r"$q_2$ [m]")
        if shown:
            ax.legend(title=r"$I_1/I_2$", fontsize=7, title_fontsize=7, loc="upper left")
        else:
            ax.text(0.5, 0.5, "no ratio in this group", transform=ax.transAxes,
                    ha="center", va="center", fontsize=8, color="0.4")
        ax.tick_params(labelsize=7)
        ax.yaxis.get_offset_text().set_fontsize(7)
    axes[0].set_ylabel(r"$h(q_2)$ [1/(kg$^2$ m$^2$)]")
    fig.subplots_adjust(left=0.115, right=0.977, bottom=0.155, top=0.902, wspace=0.2)
    fig.robocheck_bbox = None
    caption = (f"h(q2) for m2 = {m2:g} kg, L2 = {L2:g} m, d_c2 = {d_c2:g} m, "
               f"I2 = {I2:.4g} kg m^2. Dots: the maximum over the stroke; dashed: the stroke "
               f"ends +-L2; dotted: the minimum at -d_c2."
               + (f" At most {MAX_CURVES} curves per panel, evenly chosen." if thinned else ""))
    return Figure.from_matplotlib(fig, H_PROFILES, "h(q2) for various ratios I1/I2 (Fig. 3)",
                                  caption)


def regime_map_figure(ratios, crossover, *, m2, L2, d_c2, I2) -> Figure:
    """``q2_max / L2`` against I1/I2 on a log axis: the two regimes and the crossover."""
    plt = pyplot()
    ratios = np.asarray(ratios, dtype=float)
    lo = min(ratios.min(), crossover if crossover > 0 else ratios.min(), 1e-3) / 3
    hi = max(ratios.max(), crossover, 1e2) * 3
    grid = np.logspace(np.log10(lo), np.log10(hi), 600)
    i1 = grid * I2
    fig, ax = plt.subplots(figsize=SIZE)
    plus = K.q2_plus_values(i1, I2, m2, d_c2) / L2
    # colour-blind-safe colours (Okabe-Ito), each line also told apart by its style
    blue, orange, green, vermillion = "#0072B2", "#E69F00", "#009E73", "#D55E00"
    ax.plot(grid, np.minimum(plus, 1.0), color=blue, lw=1.6, label=r"$q_{2,\max}^*/L_2$")
    ax.plot(grid[plus > 1], plus[plus > 1], color=blue, ls="--", lw=0.9,
            label="upper root (outside the stroke)")
    ax.axhline(1.0, color="0.35", ls="--", lw=0.8)
    limit = float(K.q2_max_values(0.0, I2, m2, d_c2, L2)) / L2
    ax.axhline(limit, color=green, ls="-", lw=1.0,
               label=rf"limit $I_1\to 0$: {limit:.4f} $L_2$")
    ax.axhline(1 / 12, color=vermillion, ls=(0, (4, 2)), lw=1.0,
               label=rf"exam's estimate $L_2/12$ = {1 / 12:.4f} $L_2$")
    if crossover > 0:
        ax.axvline(crossover, color=orange, lw=1.0)
        ax.annotate(f"crossover {crossover:.4g}", (crossover, 0.5), xytext=(4, 0),
                    textcoords="offset points", color="black", fontsize=7, rotation=90,
                    va="center")
    pts = K.q2_max_values(ratios * I2, I2, m2, d_c2, L2) / L2
    ax.plot(ratios, pts, "o", color="black", ms=4, label="studied ratios")
    if len(ratios) <= 12:
        for r, y in zip(ratios, pts):
            ax.annotate(f"{r:g}", (r, y), xytext=(3, -9), textcoords="offset points",
                        fontsize=6)
    ax.set_xscale("log")
    ax.set_xlim(lo, hi)
    ax.set_ylim(0, 1.3)
    ax.set_xlabel(r"$I_1/I_2$ [-]")
    ax.set_ylabel(r"$q_{2,\max}^*/L_2$ [-]")
    ax.legend(fontsize=7, loc="lower right")
    ax.tick_params(labelsize=7)
    _limit_inset(ax, grid, plus, limit, (blue, green, vermillion))
    fig.subplots_adjust(left=0.12, right=0.977, bottom=0.163, top=0.957)
    fig.robocheck_bbox = None
    caption = (f"Where the maximum of h lies, as a fraction of the stroke, for m2 = {m2:g} kg, "
               f"L2 = {L2:g} m, d_c2 = {d_c2:g} m, I2 = {I2:.4g} kg m^2. Left of the crossover "
               f"I1/I2 = {crossover:.6g} the maximum is interior, right of it at the stroke "
               f"end.")
    return Figure.from_matplotlib(fig, "regime-map", "Regime map: q2_max/L2 against I1/I2",
                                  caption)


def _limit_inset(ax, grid, plus, limit, colours) -> None:
    """An inset of small ratios, where the curve meets its limit as I1 -> 0: on the full
    axis the limit and the exam's L2/12 lie 0.006 L2 apart, one line on the other."""
    blue, green, vermillion = colours
    inset = ax.inset_axes([0.07, 0.52, 0.42, 0.4])
    small = grid <= 1.0
    inset.plot(grid[small], np.minimum(plus, 1.0)[small], color=blue, lw=1.4)
    inset.axhline(limit, color=green, ls="-", lw=1.0)
    inset.axhline(1 / 12, color=vermillion, ls=(0, (4, 2)), lw=1.0)
    top = max(1 / 12, limit) + 0.35 * abs(1 / 12 - limit) + 0.004
    inset.set_ylim(min(1 / 12, limit) - 0.6 * abs(1 / 12 - limit) - 0.002, top)
    inset.set_xscale("log")
    inset.set_xlim(grid[0], 1.0)
    inset.set_title(r"small $I_1/I_2$: the limit and $L_2/12$ apart", fontsize=7)
    inset.tick_params(labelsize=6)


def dc2_family_figure(ratio, *, m2, L2, d_c2, I2) -> Figure:
    """``h(q2)`` for ``d_c2 = 0, L2/4, L2/2`` (and this run's ``d_c2``) at one ratio."""
    plt = pyplot()
    values = sorted({0.0, L2 / 4, L2 / 2, float(d_c2)})
    q = np.linspace(-L2, L2, 801)
    i1 = ratio * I2
    fig, ax = plt.subplots(figsize=SIZE)
    colours = plt.cm.plasma(np.linspace(0.0, 0.8, len(values)))
    for d, c in zip(values, colours):
        ax.plot(q, K.h_values(q, i1, I2, m2, d), color=c, lw=1.4,
                label=rf"$d_{{c2}}$ = {d:g} m ({d / L2:.3g} $L_2$)")
        qm = float(K.q2_max_values(i1, I2, m2, d, L2))
        marks = [qm, -qm] if d == 0 else [qm]
        ax.plot(marks, K.h_values(np.array(marks), i1, I2, m2, d), "o", color=c, ms=4.5,
                mec="black", mew=0.6)
    for x in (-L2, L2):
        ax.axvline(x, color="0.35", ls="--", lw=0.8)
    ax.set_xlim(-1.08 * L2, 1.08 * L2)
    ax.set_ylim(bottom=0)
    ax.set_xlabel(r"$q_2$ [m]")
    ax.set_ylabel(r"$h(q_2)$ [1/(kg$^2$ m$^2$)]")
    ax.legend(fontsize=7, loc="upper left")
    ax.tick_params(labelsize=7)
    fig.subplots_adjust(left=0.115, right=0.977, bottom=0.155, top=0.957)
    fig.robocheck_bbox = None
    caption = (f"h(q2) as the centre of mass moves towards the tip, at I1/I2 = {ratio:g}, "
               f"m2 = {m2:g} kg, L2 = {L2:g} m, I2 = {I2:.4g} kg m^2 held fixed. With "
               f"d_c2 = 0 the curve is symmetric with two maxima at +-q*.")
    return Figure.from_matplotlib(fig, "dc2-family", "h(q2) for several d_c2", caption)
