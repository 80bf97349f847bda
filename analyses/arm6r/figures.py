"""Per-episode figures: ||r|| with threshold bands and states shaded, tau_c
against r per joint, task errors, torques -- one compact 2x2 figure each.

Traces are decimated before plotting (SVG size): ``||r||`` keeps the
largest sample of every bucket so peaks and threshold crossings survive;
the other panels take every n-th sample, and their twelve or six lines are
rasterised inside the SVG (axes and text stay vector).
"""

from __future__ import annotations

import numpy as np

STATE_COLOURS = {0: "#ffffff", 1: "#fff1c1", 2: "#f7c9c9"}
MAX_POINTS_NORM = 800
MAX_POINTS = 300


def peak_decimate(t, y, n_max):
    """Indices of at most ~``n_max`` samples keeping each bucket's largest ``y``.

    >>> peak_decimate(np.arange(10), np.array([0, 5, 0, 0, 0, 0, 9, 0, 0, 0]), 3).tolist()
    [0, 1, 3, 6, 9]
    """
    n = len(y)
    if n <= n_max:
        return np.arange(n)
    edges = np.linspace(0, n, n_max + 1).astype(int)
    idx = [0]
    for a, b in zip(edges[:-1], edges[1:]):
        if b > a:
            idx.append(a + int(np.argmax(y[a:b])))
    idx.append(n - 1)
    return np.unique(np.array(idx))


def _shade_states(ax, t, state, bins: int = 400):
    """Shade the runs of B and C; on a chattering trace, per bin of ``len(t)/bins``
    samples (a bin showing the highest state visited in it)."""
    state = np.asarray(state)
    if len(state) > bins:
        edges = np.linspace(0, len(state), bins + 1).astype(int)
        st = np.array([state[a:b].max() for a, b in zip(edges[:-1], edges[1:])])
        tt = np.append(t[edges[:-1]], t[-1])
    else:
        st, tt = state, np.append(t, t[-1])
    changes = np.nonzero(np.diff(st))[0] + 1
    starts = np.concatenate([[0], changes])
    ends = np.concatenate([changes, [len(st)]])
    for a, b in zip(starts, ends):
        s = int(st[a])
        if s:
            ax.axvspan(tt[a], tt[b], color=STATE_COLOURS[s], linewidth=0, zorder=0)


def episode_figure(record: dict, trace):
    """The 2x2 figure of one episode (a matplotlib Figure).

    ``record`` holds the episode's ``name``, visited ``states`` and
    thresholds ``r_low``, ``r_mild``, ``r_severe`` [N m]; ``trace`` is its
    :class:`.trace.Trace`.
    """
    from robocheck.analyses.core.result import pyplot

    plt = pyplot()
    t = trace.t
    state = trace.state
    nr = trace.norm_r
    fig, axes = plt.subplots(2, 2, figsize=(9.0, 5.2), sharex=True)
    # (1) ||r|| with bands
    ax = axes[0, 0]
    _shade_states(ax, t, state)
    i = peak_decimate(t, nr, MAX_POINTS_NORM)
    ax.plot(t[i], nr[i], color="#1f4e9c", linewidth=0.9, label=r"$\|r\|$")
    for key, style in (("r_low", ":"), ("r_mild", "--"), ("r_severe", "-.")):
        ax.axhline(record[key], color="#555555", linestyle=style, linewidth=0.8, label=key)
    ax.set_ylabel(r"$\|r\|$ [N m]")
    top = max(float(nr.max()), record["r_severe"]) * 1.1
    ax.set_ylim(0, top)
    ax.legend(loc="center right", fontsize=7, frameon=False, ncol=2)
    ax.set_title("residual norm (B yellow, C red)", fontsize=9)
    # (2) tau_c vs r per joint
    ax = axes[0, 1]
    step = max(1, len(t) // MAX_POINTS)
    # every n-th sample, plus the peaks of ||tau_c||, ||r|| and ||tau|| (short impacts)
    j = np.unique(np.concatenate([
        np.arange(0, len(t), step),
        peak_decimate(t, np.linalg.norm(trace.tau_c, axis=1), MAX_POINTS // 2),
        peak_decimate(t, np.linalg.norm(trace.r, axis=1), MAX_POINTS // 2),
        peak_decimate(t, np.linalg.norm(trace.tau, axis=1), MAX_POINTS // 2)]))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for k in range(6):
        ax.plot(t[j], trace.tau_c[j, k], color=colours[k], linewidth=0.8, linestyle="--",
                rasterized=True)
        ax.plot(t[j], trace.r[j, k], color=colours[k], linewidth=0.8, label=f"{k + 1}",
                rasterized=True)
    ax.set_ylabel("[N m]")
    ax.set_title(r"$r$ (solid) and true $\tau_c$ (dashed) per joint", fontsize=9)
    ax.legend(loc="upper right", fontsize=6, frameon=False, ncol=6, title="joint",
              title_fontsize=6)
    # (3) task errors
    ax = axes[1, 0]
    e = trace.e
    ax.plot(t[j], 1000 * np.linalg.norm(e[j, :3], axis=1), color="#1f4e9c", linewidth=0.9,
            label=r"$\|e_p\|$ [mm]")
    ax2 = ax.twinx()
    ax2.plot(t[j], np.max(np.abs(e[j, 3:]), axis=1), color="#b3541e", linewidth=0.9,
             label=r"$\max|e_\phi|$ [rad]")
    ax.set_ylabel(r"$\|e_p\|$ [mm]", color="#1f4e9c")
    ax2.set_ylabel(r"$\max|e_\phi|$ [rad]", color="#b3541e")
    ax.set_xlabel("t [s]")
    ax.set_title("task errors (position, orientation)", fontsize=9)
    # (4) torques
    ax = axes[1, 1]
    for k in range(6):
        ax.plot(t[j], trace.tau[j, k], color=colours[k], linewidth=0.8, label=f"{k + 1}",
                rasterized=True)
    ax.set_ylabel(r"$\tau$ [N m]")
    ax.set_xlabel("t [s]")
    ax.set_title("joint torques", fontsize=9)
    ax.legend(loc="upper right", fontsize=6, frameon=False, ncol=6)
    for a in axes.flat:
        a.tick_params(labelsize=7)
        a.grid(True, linewidth=0.3, alpha=0.5)
    fig.suptitle(f"episode {record['name']}: states {' '.join(_short(record['states']))}",
                 fontsize=10)
    fig.tight_layout()
    return fig


def _short(states, n=9):
    return states if len(states) <= n else states[:n] + ["…"]
