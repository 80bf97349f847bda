"""The work a collision-episodes run asks for, estimated before any of it is done.

A run integrates the plant ``ceil(duration x control_rate) x substeps`` times
per simulated episode (the suite, its extra runs and the studies).  A 60 s
episode at ``control_rate=20000 substeps=32`` alone is 38 million RK4 steps,
over an hour on one core: such a run is refused up front, in one line, unless
the caller allows long runs (``--allow-long``).

>>> from types import SimpleNamespace as NS
>>> ep = NS(duration=2.0)
>>> plan = NS(jobs=(NS(episode=ep, duration=None, control_rate=1000.0, substeps=1),),
...           studies=(NS(job=NS(episode=ep, duration=0.5, control_rate=1000.0, substeps=2)),))
>>> plant_steps(plan)
3000
>>> check_work(NS(jobs=plan.jobs * 3000, studies=()), allow_long=False)
Traceback (most recent call last):
...
robocheck.analyses.core.errors.InputError: the run would integrate 6,000,000 plant steps ...
"""

from __future__ import annotations

import math

from robocheck.analyses.core.errors import InputError

#: most plant steps a run may take without ``--allow-long`` (the default suite with its
#: studies plans about 430,000; its jobs that simulate the same run share one simulation,
#: :func:`.plan.share_runs`, so about 336,000 are integrated; the limit counts the plan's)
MAX_PLANT_STEPS = 5_000_000
#: a plant step with its control, sensing and observer, on one core of this class of
#: machine [s] (``make bench`` measures it; used only to word the estimate)
SECONDS_PER_STEP = 1e-4


def job_steps(job) -> int:
    """Plant integrations of one job (its own duration, or its episode's)."""
    duration = job.duration if job.duration is not None else job.episode.duration
    return math.ceil(float(duration) * float(job.control_rate)) * int(job.substeps)


def plant_steps(plan) -> int:
    """Plant integrations of every job and study run of ``plan`` (a :class:`.plan.Plan`)."""
    return (sum(job_steps(j) for j in plan.jobs)
            + sum(job_steps(s.job) for s in getattr(plan, "studies", ())))


def describe(steps: int) -> str:
    """``"280,572 plant steps (about 28 s on one core)"``."""
    seconds = steps * SECONDS_PER_STEP
    when = f"{seconds:.0f} s" if seconds < 120 else f"{seconds / 60:.0f} min"
    return f"{steps:,} plant steps (about {when} on one core)"


def check_work(plan, allow_long: bool) -> int:
    """The plan's plant steps; InputError past :data:`MAX_PLANT_STEPS` unless ``allow_long``."""
    steps = plant_steps(plan)
    if steps > MAX_PLANT_STEPS and not allow_long:
        raise InputError(
            f"the run would integrate {describe(steps)}, over the limit of "
            f"{MAX_PLANT_STEPS:,}: shorten the episodes, lower control_rate or substeps, "
            "run fewer studies (-p studies=0), or pass --allow-long")
    return steps
