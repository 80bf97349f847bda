"""Figures of the rp-model analysis: ||pdd0||^2 over the configurations.

Each function takes a numeric function of :data:`analyses.rp.params.NUMERIC_ARGS`
(the lambdified squared norm) and the run's parameters, and returns an
:class:`analyses.result.Figure` (SVG text).  matplotlib is imported inside
the functions, with the Agg backend.
"""

from __future__ import annotations

import math
from typing import Callable, Mapping

import numpy as np

from robocheck.analyses.core.result import Figure, pyplot
from robocheck.analyses.rp.params import numeric_args

FIGSIZE = (6.4, 3.5)
# Both figures have a fixed layout, with margins that hold their labels, and are saved
# as laid out (robocheck_bbox = None): a tight box would measure every text, and
# rasterise the maps, once more before the SVG is drawn (half the drawing time).


#: the ids of the two ‖p̈0‖² figures (question 1.3.a's answer)
NORM_MAP, NORM_ALONG_Q2 = "pdd0-norm-map", "pdd0-norm-along-q2"

def _evaluate(norm2: Callable, params: Mapping[str, float], q1, q2, alpha: float):
    """The squared norm on arrays q1, q2 (broadcast) at the given alpha."""
    value = norm2(*numeric_args(params, q1=q1, q2=q2, dq1=0.0, dq2=0.0, alpha=alpha))
    return np.broadcast_to(np.asarray(value, dtype=float), np.broadcast(q1, q2).shape)


def norm_over_configurations(norm2: Callable, params: Mapping[str, float], *,
                             n1: int = 121, n2: int = 81) -> Figure:
    """Heat maps of ||pdd0||^2 over (q1, q2) in [-pi, pi] x [-L2, L2].

    Left: the horizontal plane (alpha = 0), where the map has no q1
    dependence; right: the tilted plane at the run's ``alpha``.
    """
    plt = pyplot()
    L2 = params["L2"]
    q1 = np.linspace(-math.pi, math.pi, n1)
    q2 = np.linspace(-L2, L2, n2)
    Q1, Q2 = np.meshgrid(q1, q2)
    tilt = params["alpha"]
    fig, axes = plt.subplots(1, 2, figsize=FIGSIZE, sharey=True)
    fig.subplots_adjust(left=0.116, right=0.947, bottom=0.15, top=0.82, wspace=0.3)
    fig.robocheck_bbox = None  # see FIGSIZE
    # one colour scale for both panels (the same colour is the same value), one labelled bar
    Zs = [_evaluate(norm2, params, Q1, Q2, alpha) for alpha in (0.0, tilt)]
    # on a log scale: the flat plane's range (F^2/m2^2 up) and the tilted plane's (tens of
    # times more) both show their structure on the one scale
    from matplotlib.colors import LogNorm

    top = max(float(np.nanmax(Z)) for Z in Zs)
    low = max(min(float(np.nanmin(Z[Z > 0])) for Z in Zs), top * 1e-3)
    norm = LogNorm(vmin=low, vmax=top)
    for ax, alpha, Z in zip(axes, (0.0, tilt), Zs):
        mesh = ax.pcolormesh(Q1, Q2, np.clip(Z, low, None), shading="auto", cmap="viridis",
                             rasterized=True, norm=norm)
        ax.axhline(-params["d_c2"], color="white", lw=0.8, ls="--")
        ax.set_title(f"\u03b1 = {math.degrees(alpha):.4g}\u00b0", fontsize=10)
        ax.set_xlabel(r"$q_1$ [rad]")
        ax.set_xticks([-math.pi, 0, math.pi], ["\u2212\u03c0", "0", "\u03c0"])
    axes[0].set_ylabel(r"$q_2$ [m]")
    cbar = fig.colorbar(mesh, ax=list(axes), shrink=0.9, pad=0.03)
    cbar.ax.tick_params(labelsize=8)
    cbar.set_label(r"$\|\ddot{p}_0\|^2$ [m$^2$/s$^4$], log scale, both panels")
    fig.suptitle(f"Squared end-effector acceleration from rest, \u03c4 = {params['tau']:g} N m, "
                 f"F = {params['F']:g} N", fontsize=10)
    caption = (f"Squared norm of the end-effector acceleration from rest over "
               f"(q1, q2) in [-pi, pi] x [-L2, L2], L2 = {L2:g} m, for alpha = 0 "
               f"(left: no dependence on q1) and alpha = {tilt:.4g} rad (right). "
               f"The dashed line is q2 = -d_c2 = {-params['d_c2']:g} m. Both panels share "
               f"one logarithmic colour scale.")
    return Figure.from_matplotlib(fig, id=NORM_MAP,
                                  title="‖p̈0‖² over the configurations", caption=caption)


def norm_along_q2(norm2: Callable, params: Mapping[str, float], q2_min: float, *,
                  n2: int = 401) -> Figure:
    """||pdd0||^2 along q2 in [-L2, L2]: alpha = 0 (any q1), with q2 = -d_c2 marked,
    and the tilted plane at q1 = 0 and q1 = pi/2 for comparison."""
    plt = pyplot()
    L2 = params["L2"]
    q2 = np.linspace(-L2, L2, n2)
    tilt = params["alpha"]
    fig, ax = plt.subplots(figsize=FIGSIZE)
    fig.subplots_adjust(left=0.1, right=0.98, bottom=0.155, top=0.9)
    fig.robocheck_bbox = None  # see FIGSIZE
    flat = _evaluate(norm2, params, 0.0, q2, 0.0)
    ax.plot(q2, flat, color="C0", lw=1.6, label="\u03b1 = 0 (any q\u2081)")
    if tilt > 0:
        for q1, style in ((0.0, "--"), (math.pi / 2, ":")):
            ax.plot(q2, _evaluate(norm2, params, q1, q2, tilt), color="C1", ls=style, lw=1.2,
                    label=f"\u03b1 = {math.degrees(tilt):.4g}\u00b0, "
                          f"q\u2081 = {math.degrees(q1):.0f}\u00b0")
    at_min = float(_evaluate(norm2, params, 0.0, np.array([q2_min]), 0.0)[0])
    ax.axvline(q2_min, color="0.4", lw=0.8, ls="--")
    ax.plot([q2_min], [at_min], "o", color="C3", ms=6,
            label=f"minimum at q\u2082 = \u2212d_c2 = {q2_min:.4g} m")
    ax.set_xlabel(r"$q_2$ [m]")
    ax.set_ylabel(r"$\|\ddot{p}_0\|^2$ [m$^2$/s$^4$]")
    ax.set_xlim(-L2, L2)
    ax.set_title("Squared end-effector acceleration from rest along the stroke", fontsize=10)
    ax.legend(fontsize=8, loc="best")
    caption = (f"Squared norm of the end-effector acceleration from rest along "
               f"q2 in [-L2, L2] with tau = {params['tau']:g} N m, F = {params['F']:g} N, "
               f"I1 = {params['I1']:g} kg m^2, I2 = {params['I2']:.4g} kg m^2, "
               f"m2 = {params['m2']:g} kg. " + (
                   f"The minimum at alpha = 0 is at q2 = -d_c2 = {q2_min:.4g} m, where the "
                   f"end effector is on the axis of joint 1." if params["tau"] != 0 else
                   "With tau = 0 the alpha = 0 curve is flat (F^2/m2^2): every q2 is a "
                   "minimiser; q2 = -d_c2 is marked for reference."))
    return Figure.from_matplotlib(fig, id=NORM_ALONG_Q2,
                                  title="‖p̈0‖² along q2", caption=caption)
