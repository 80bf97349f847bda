"""Speed of the report figures (``make bench``; issue 12: figures well under 10 s).

* the 2x2 figure of every built-in episode, drawn to SVG one after the other
  (what the episode workers do, without the simulation: the traces are
  simulated once, outside the timing), and one of them alone;
* the five figures of Exercise 1 (rp-model's two, h-extrema's three) at the
  exam's parameters.

Where the time goes (cProfile of one episode figure): before issue 12 about a
third was matplotlib's tight_layout measuring every text, and another quarter
the second draw that ``bbox_inches="tight"`` makes; the figure now has a
fixed layout, and the rest is text layout of ticks and labels and the joint
lines.  Issue 12's last pass: matplotlib's mathtext cache was keyed on the parser,
which every SVG render makes anew, so every figure parsed its labels again (a
quarter of an episode figure; now one cache per process,
``analyses.core.result._share_mathtext_cache``); at most 5 round-step ticks an axis
(a fifth); and the Exercise 1 and threshold-roc figures have fixed layouts saved as
laid out (tight_layout and a tight box each measured every text once more).  Since:
the episode figures are drawn on one frame per process (axes, labels, ticks and legend
made once, ``analyses.arm6r.figures._Frame``), a quarter less per figure.
"""

from __future__ import annotations

_TRACES = None


def _traces():
    global _TRACES
    if _TRACES is None:
        from robocheck.analyses.arm6r.episodes import BUILTIN_DIR, load_episode
        from robocheck.analyses.arm6r.plant import Plant
        from robocheck.analyses.arm6r.robot import load_robot
        from robocheck.analyses.arm6r.simulator import simulate

        robot = load_robot()
        _TRACES = []
        for path in sorted(BUILTIN_DIR.glob("*.yaml")):
            ep = load_episode(path)
            _TRACES.append((ep, simulate(Plant.for_episode(robot, ep), ep, control_rate=1000.0,
                                         seed=2017)))
    return _TRACES


def episode_figures():
    from robocheck.analyses.collision_episodes.figures import episode_svg

    size = sum(len(episode_svg(ep, tr)) for ep, tr in _traces())
    return {"figures": len(_traces()), "SVG kB": size / 1000}


def one_episode_figure():
    from robocheck.analyses.collision_episodes.figures import episode_svg

    ep, tr = next((ep, tr) for ep, tr in _traces() if ep.name == "severe-ee-impact")
    return {"SVG kB": len(episode_svg(ep, tr)) / 1000}


_EX1 = None


def _exercise1():
    """The derived model's squared norm, lambdified, and its minimiser (outside the timing)."""
    global _EX1
    if _EX1 is None:
        import math

        from robocheck.analyses.core.symbols import BY_NAME
        from robocheck.analyses.rp.dynamics import lagrange_model, numeric

        p = {"I1": 0.2, "I2": 0.5 / 12, "m2": 1.0, "d_c2": 0.25, "L2": 0.5, "g0": 9.81,
             "alpha": math.pi / 6, "tau": 1.0, "F": 1.0}
        dyn = lagrange_model()
        q2_min = float(dyn.q2_min.subs({BY_NAME[k]: p[k]
                                        for k in ("d_c2", "L2", "m2", "I1", "I2")}))
        _EX1 = (p, numeric(dyn.pdd0_norm2), q2_min)
    return _EX1


def exercise1_figures():
    from robocheck.analyses.rp import h_figures as HF
    from robocheck.analyses.rp.figures import norm_along_q2, norm_over_configurations

    p, norm2, q2_min = _exercise1()
    common = dict(m2=1.0, L2=0.5, d_c2=0.25, I2=0.5**2 / 12)
    ratios = [50.0, 20.0, 10.0, 1.0, 0.1, 0.01]
    figs = [norm_over_configurations(norm2, p), norm_along_q2(norm2, p, q2_min),
            HF.h_profiles_figure(ratios, **common), HF.regime_map_figure(ratios, 23.0, **common),
            HF.dc2_family_figure(1.0, **common)]
    return {"figures": len(figs)}


BENCHMARKS = [
    ("episode figures: every built-in episode, serial", 6.0, episode_figures),
    ("one episode figure (severe-ee-impact, with inset)", 1.0, one_episode_figure),
    ("Exercise 1 figures: rp-model 2 + h-extrema 3", 3.0, exercise1_figures),
]
