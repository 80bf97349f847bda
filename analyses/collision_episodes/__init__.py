"""``collision-episodes``: the 6R arm of Exercise 2 simulated through contact.

Exercise 2 is a design question; this analysis builds the design and runs
it: a lightweight 6R arm with a spherical wrist (a URDF loaded with
Pinocchio), the official solution's control laws (11), (12), (13), its
momentum residual (9) computed from encoder signals only, and its state
machine A/B/C, driven through scripted contact episodes (YAML files).
Every switch is audited: the transition rules are replayed over the recorded
``||r||``, the residual is compared with the first-order response (10) of
the true collision torque, the control laws' defining properties are
checked at every step, and the official solution's statements get a verdict.

The modules, in the order the data flows: :mod:`.plan` (inputs and jobs),
:mod:`.worker` (one job in a worker process: simulate, audit, draw),
:mod:`.compute` (the jobs through ``ctx.map``, one :class:`.compute.Evidence`),
then :mod:`.checks`, :mod:`.claims`, :mod:`.narrative` and :mod:`.figures`,
each a function of the evidence.

Importing this package is cheap: NumPy, Pinocchio and matplotlib load inside
:func:`run` (through :mod:`analyses.arm6r`).

Examples
--------
>>> from robocheck.analyses.core.params import resolve
>>> p = resolve(PARAMS, options={"control_rate": "500"})
>>> p["control_rate"], p["seed"], p["episodes"]
(500.0, 2017, ())
"""

from __future__ import annotations

from typing import Any

from robocheck.analyses.core.params import boolean, integer, path_list, real, text

NAME = "collision-episodes"
#: its episodes and studies go through ``ctx.map``: it runs where the executor is
FANS_OUT = True
SUMMARY = ("6R arm of Ex. 2 through contact: laws (11)-(13), residual (9), states A/B/C; "
           "every switch audited")

PARAMS = (
    path_list("episodes", (), "episode files, YAML (default: the exam pack's suite)"),
    text("robot", "", "URDF of a 6-DOF serial arm (default: the built-in arm, lwr6r)"),
    text("robot_profile", "", "robot profile, YAML (default: the one named after the URDF "
         "beside it, the built-in one of a named robot, or derived); overrides the one beside "
         "the URDF"),
    text("ee_frame", "tool0", "end-effector frame of the robot"),
    text("lock_joints", "", "joints locked out of the URDF, NAME[=VALUE],... (a gripper's; value "
         "[rad or m] within the joint's limits, default 0 or the middle of its range); "
         "overrides the profile's lock_joints"),
    real("control_rate", 1000.0, "Hz", "control and residual rate (zero-order hold)", ge=100, le=20000),
    integer("substeps", 1, "", "RK4 steps of the plant per control period", ge=1, le=32),
    integer("seed", 2017, "", "seed of the sensor noise (each episode: seed and its name)", ge=0,
            le=2**32 - 1),
    integer("csv_stride", 10, "", "CSV traces keep every n-th sample (plus every transition)",
            ge=1, le=1000),
    integer("study_seeds", 20, "", "noise seeds of each claim's study (plus its ideal-sensing "
            "run and one-factor sweeps)", ge=0, le=200),
    integer("studies", 1, "", "run the claims' studies (0: skip them; the studied claims are "
            "then undecided, with the reason)", ge=0, le=1),
    boolean("allow_long", False, "run even past the work limit (5 million plant steps; "
            "the estimate is checked before any simulation)"),
)


def validate(params) -> None:
    """Load the robot and the episode files, so bad input fails before any run."""
    from robocheck.analyses.collision_episodes.plan import load_inputs

    load_inputs(params)


def run(params, ctx=None):
    """Simulate and audit every episode; the :class:`~analyses.core.result.Result`."""
    from robocheck.analyses.collision_episodes import (checks, claims, figures, maths, narrative,
                                                       solution)
    from robocheck.analyses.collision_episodes.compute import compute
    from robocheck.analyses.core.registry import RunContext
    from robocheck.analyses.core.result import Result
    from robocheck.analyses import exams

    ctx = ctx or RunContext()
    # the state diagram depends on nothing the runs find: drawn while they run
    drawn: list = []
    ev = compute(params, _meanwhile(ctx, lambda: drawn.append(maths.state_diagram())))
    res = Result(analysis=NAME, title="Collision-aware control of a 6R arm: episodes",
                 summary=narrative.summary_line(ev), questions=exams.exam().answered_by(NAME))
    res.params = params.records()
    res.data = narrative.data(ev)
    res.quantities = narrative.quantities(ev)
    res.checks = narrative.not_applicable_checks(checks.all_checks(ev), ev)
    res.claims = claims.all_claims(ev)
    solution.lead_findings(res.claims)
    res.tables = [narrative.suite_table(ev), narrative.profile_table(ev), narrative.home_table(ev),
                  *claims.robustness_tables(ev)]
    res.figures = figures.episode_figures(ev)
    res.attachments = narrative.csv_attachments(ev)
    res.sections = narrative.sections(ev)
    formulas = maths.typeset_method(res, drawn[0] if drawn else None)  # and the state diagram
    res.answers = solution.answers(ev, res.claims, formulas)
    solution.mark_appendix(res)
    return res


def _meanwhile(ctx, work):
    """``ctx`` whose ``queued`` hook (called once the runs are handed to the executor,
    before the wait) also does ``work`` here, after the caller's own hook."""
    from dataclasses import replace

    inner = ctx.queued

    def queued():
        if inner is not None:
            inner()
        work()

    return replace(ctx, queued=queued)


def reference(params, ctx=None) -> dict[str, Any]:
    """The quantities of :func:`run` by their keys, as numbers; no checks, claims or figures.

    Runs only what the quantities need: every episode of the suite once
    (unaudited, no figure: the RK4 step-doubling probe gives
    ``integration_error``), the two free-motion runs of the observer at
    ``dt`` and ``2 dt`` (``free_motion_residual*``, ``observer_order*``),
    and the wrist geometry (``wrist_axes_distance``); not the variant re-runs
    of the claims.
    """
    from robocheck.analyses.collision_episodes import narrative
    from robocheck.analyses.collision_episodes.compute import compute
    from robocheck.analyses.core.registry import RunContext

    ev = compute(params, ctx or RunContext(), quantities_only=True)
    return {q.key: q.value for q in narrative.quantities(ev)}
