"""The episode figures: drawn in the worker that ran the episode (SVG text),
captioned here from the episode's record."""

from __future__ import annotations

from robocheck.analyses.core.result import Figure


def episode_svg(episode, trace) -> str:
    """One episode's 2x2 figure (:func:`analyses.arm6r.figures.episode_figure`) as SVG text."""
    from robocheck.analyses.arm6r import figures
    from robocheck.analyses.arm6r.statemachine import visited

    th = episode.thresholds
    record = {"name": episode.name, "states": visited(trace.states()),
              "r_low": th.r_low, "r_mild": th.r_mild, "r_severe": th.r_severe}
    return figures.episode_svg(record, trace)


def episode_figures(ev) -> list[Figure]:
    """The figure of every episode that ran, with its caption."""
    return [Figure(
        f"episode-{rec['name']}", f"Episode {rec['name']}",
        f"{rec['description'] or rec['name']}" + _as_run(rec) + ". Top left: ||r|| with the thresholds "
        f"r_low = {rec['r_low']:g}, r_mild = {rec['r_mild']:g}, r_severe = "
        f"{rec['r_severe']:g} N m, time in B shaded yellow, in C red. Top right: r (solid) "
        "and the true collision torque tau_c (dashed) per joint" + _between_samples(out.trace)
        + ". Bottom: task errors (position, orientation) and joint torques.", out.figure_svg)
        for _, _, rec, out in ev.simulated()]


def _as_run(rec) -> str:
    """The contacts as they ran on this robot (the profile may have scaled, turned or
    compressed what the file wrote, which the description quotes)."""
    runs = rec.get("contacts_as_run") or []
    return ("; as run: " + "; ".join(runs)) if runs else ""


def _between_samples(trace) -> str:
    """The caption's word on a contact that acted only between two samples, if any
    (:func:`analyses.arm6r.figures.between_samples`)."""
    from robocheck.analyses.arm6r.figures import between_samples

    if not between_samples(trace).any():
        return ""
    return ("; a contact shorter than a control period that acted between two samples "
            "is drawn as its mean over that period, what the momentum saw of it")
