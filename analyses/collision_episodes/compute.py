"""The run's evidence: plan the jobs, run them through ``ctx.map``, derive the numbers.

:func:`compute` returns one :class:`Evidence`; the checks, claims, narrative
and figures are functions of it.  No Check, Claim or prose here.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from robocheck.analyses.collision_episodes.budget import check_work, describe
from robocheck.analyses.collision_episodes.plan import batch_runs, load_inputs, plan_jobs, share_runs
from robocheck.analyses.collision_episodes.worker import run_batch


@dataclass(frozen=True)
class ObserverOrder:
    """The free-motion residual at ``dt`` and ``2 dt`` (exact model and signals).

    ``trapezoidal`` and ``euler`` hold ``(max ||r|| at dt, at 2 dt)`` [N m];
    ``order_*`` their log2 ratio; ``max_joint_speed`` [rad/s]; ``dt`` [s].
    """

    trapezoidal: tuple
    euler: tuple
    order_trapezoidal: float
    order_euler: float
    max_joint_speed: float
    dt: float


@dataclass
class Evidence:
    """Everything the run found, by episode and in total.

    ``outcomes[i]`` (:class:`.worker.SimulatedEpisode` or
    :class:`.worker.FailedEpisode`) and ``records[i]`` (its JSON record)
    belong to ``episodes[i]``; ``extra`` holds the outcomes of the extra
    runs by key (:class:`.plan.Plan`).
    """

    params: Any
    robot: Any
    episodes: list
    outcomes: list
    records: list
    extra: dict
    b_episode: Any
    c_episode: Any
    spherical_distance: float
    order: ObserverOrder
    integration_error: float
    integration_episode: str
    integration_probes: dict = field(default_factory=dict)
    #: the study results by study (:func:`.worker.finish_study`), and each study's
    #: base episode name and duration
    studies: dict = field(default_factory=dict)
    study_bases: dict = field(default_factory=dict)
    #: the robot's :class:`~analyses.arm6r.profile.RobotProfile` (given or derived)
    profile: Any = None

    def simulated(self):
        """``(i, episode, record, outcome)`` of every episode that ran to its end."""
        return [(i, ep, rec, out) for i, (ep, rec, out) in
                enumerate(zip(self.episodes, self.records, self.outcomes)) if out.ok]


def compute(params, ctx, *, quantities_only: bool = False) -> Evidence:
    """Load the inputs, run every job of :func:`.plan.plan_jobs` through ``ctx.map``."""
    from robocheck.analyses.arm6r.robot import wrist_centre_distance
    from robocheck.analyses.collision_episodes.plan import robot_setup

    robot, episodes = load_inputs(params)
    profile = robot_setup(params)[1]
    plan = plan_jobs(params, episodes, quantities_only=quantities_only)
    check_work(plan, bool(params["allow_long"]))  # the plan's every run counted: an upper bound
    items = list(plan.jobs) + list(plan.studies)
    # one simulation for the items that simulate the same run (cut to each one's length);
    # the runs that record only samples in lockstep batches
    runs = share_runs(items)
    batches = batch_runs(runs)
    ctx.progress(f"planned {describe(sum(r.steps for r in runs))} in {len(runs)} runs "
                 f"({len(batches)} batches)", 0, len(items))
    labels = list(plan.labels) + [f"study {s.study}: {s.factor} = {s.value}" for s in plan.studies]
    allouts = [None] * len(items)
    names = [labels[b.runs[0].index[0]] + (f" and {len(b.runs) - 1} more runs" if len(b.runs) > 1
                                           else "") for b in batches]
    for batch, outs in zip(batches, ctx.map(run_batch, batches, names,
                                            weights=[b.items for b in batches])):
        for run, run_outs in zip(batch.runs, outs):
            for i, out in zip(run.index, run_outs):
                allouts[i] = out
    outs, study_results = allouts[: len(plan.jobs)], allouts[len(plan.jobs):]
    outcomes = outs[: plan.n_episodes]
    extra = {key: outs[i] for key, i in plan.extras.items()}
    records = [] if quantities_only else [episode_record(ep, out, int(params["csv_stride"]),
                                                         profile.not_applicable.get(ep.name, ""))
                                          for ep, out in zip(episodes, outcomes)]
    err, where, _ = integration_error(outcomes)
    return Evidence(
        params=params, robot=robot, episodes=episodes, outcomes=outcomes, records=records,
        extra=extra, b_episode=plan.b_episode, c_episode=plan.c_episode,
        spherical_distance=wrist_centre_distance(robot, episodes[0].initial_q),
        order=observer_order(extra["order_dt"], extra["order_2dt"], float(params["control_rate"])),
        integration_error=err, integration_episode=where,
        integration_probes={o.name: [o.trace.integration_error, o.trace.integration_probes]
                            for o in outcomes if o.ok},
        studies={st: [r for r in study_results if r["study"] == st] for st in plan.study_bases},
        study_bases={st: (None if ep is None else ep.name, d) for st, (ep, d) in plan.study_bases.items()},
        profile=profile)


def episode_record(episode, outcome, stride: int, not_applicable: str = "") -> dict:
    """The JSON record of one episode (the fields the issue asks for); ``not_applicable``:
    why the robot cannot meet the episode's premise (its profile says so), else empty."""
    from robocheck.analyses.arm6r.statemachine import visited

    name, th = episode.name, episode.thresholds
    rec = {"name": name, "source": episode.source, "description": episode.description,
           "expected_states": episode.expected_states,
           "r_low": th.r_low, "r_mild": th.r_mild, "r_severe": th.r_severe,
           "b_to_a": episode.b_to_a, "duration": episode.duration,
           "contacts_as_run": [c.describe() for c in episode.contacts],
           "trace": f"collision-episodes/{name}.csv", "trace_stride": stride}
    if not_applicable:
        rec["not_applicable"] = not_applicable
    if not outcome.ok:
        rec.update({"states": [], "transitions": [], "audit": {"passed": False, "error": outcome.error},
                    "metrics": {}})
        return rec
    tr = outcome.trace
    rec["states"] = visited(tr.states())
    rec["transitions"] = [{"t": x.t, "from": x.from_state, "to": x.to_state, "norm_r": x.norm_r,
                           "condition": x.condition} for x in tr.transitions]
    rec["audit"] = outcome.audit
    rec["metrics"] = outcome.metrics
    return rec


def observer_order(at_dt, at_2dt, control_rate: float) -> ObserverOrder:
    """The residual's free-motion error at ``dt`` and ``2 dt`` and its order in ``dt``."""
    import numpy as np

    if not (at_dt.ok and at_2dt.ok):
        nan = float("nan")
        return ObserverOrder((nan, nan), (nan, nan), nan, nan, nan, 1.0 / control_rate)
    e1, e2 = at_dt.trace, at_2dt.trace
    trap = (float(e1.norm_r.max()), float(e2.norm_r.max()))
    eul = (float(e1.norm_r_euler.max()), float(e2.norm_r_euler.max()))
    order_t = math.log2(trap[1] / trap[0]) if trap[0] > 0 else float("nan")
    order_e = math.log2(eul[1] / eul[0]) if eul[0] > 0 else float("nan")
    speed = float(np.max(np.linalg.norm(e1.qdot, axis=1)))
    return ObserverOrder(trap, eul, order_t, order_e, speed, e1.dt)


def integration_error(outcomes):
    """``(largest one-period RK4 error [rad], its episode, its probes)`` over the episodes."""
    errs = [(o.trace.integration_error, o.name, o.trace.integration_probes) for o in outcomes if o.ok]
    return max(errs) if errs else (float("nan"), "", 0)
