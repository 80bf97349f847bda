"""``-p budget=SECONDS``: the campaign size that fits a time budget.

A pilot -- the first ``chunk`` touch runs, which are the first chunk of
every campaign of at least ``chunk / 10`` units (the draws start with the
touch runs, whatever the size) -- is simulated and timed in this process,
and its records are reused when it is the chosen campaign's first chunk; the cost of one simulated second on this machine, divided by
the executor's ``workers`` and multiplied by the simulated seconds of a
campaign of each size, says how large a campaign fits in what is left of
the budget after the pilot, with a margin (:data:`MARGIN`) for the grid
replay and the closed-loop re-runs.  The chosen size is then an ordinary
parameter: the campaign is exactly ``-p size=N`` (the pilot's timing only
chooses N), and the result's parameters show it with source ``budget``.

>>> from robocheck.analyses.threshold_roc.scenarios import CONTACT_DURATION, FREE_DURATION
>>> simulated_seconds(1) == 30 * CONTACT_DURATION + 8 * FREE_DURATION
True
>>> size_for(100.0, 2.0, 1), size_for(100.0, 2.0, 2)   # 2 s a unit, 80 % of 100 s
(40, 80)
>>> size_for(1.0, 1.0, 2), size_for(1e9, 1.0, 2)
(1, 500)
"""

from __future__ import annotations

import time

from robocheck.analyses.threshold_roc.scenarios import (CLASSES, CONTACT_DURATION,
                                                        CONTACTS_PER_CLASS, FREE_DURATION,
                                                        FREE_PER_SIZE, draw_campaign)

#: the share of the budget planned for the runs (the rest: grid replay, re-runs, jitter)
MARGIN = 0.8
MAX_SIZE = 500


def simulated_seconds(size: int) -> float:
    """Simulated time of a campaign of ``size`` [s]."""
    return size * (len(CLASSES) * CONTACTS_PER_CLASS * CONTACT_DURATION + FREE_PER_SIZE * FREE_DURATION)


def size_for(seconds: float, cost_per_unit: float, workers: int) -> int:
    """The largest size whose runs take at most ``MARGIN * seconds`` at ``cost_per_unit``
    seconds of wall time per size unit on one worker, spread over ``workers``."""
    fit = int(MARGIN * seconds * max(1, workers) / cost_per_unit) if cost_per_unit > 0 else MAX_SIZE
    return max(1, min(MAX_SIZE, fit))


def fit_budget(params, ctx):
    """``(params with the chosen size, evidence of the choice, (pilot chunk, its records))``."""
    from robocheck.analyses.core.params import Params
    from robocheck.analyses.threshold_roc.compute import chunks
    from robocheck.analyses.threshold_roc.runs import robot, run_chunk

    t_start = time.perf_counter()
    rate, stride = float(params["control_rate"]), int(params["stride"])
    units = -(-int(params["chunk"]) // CONTACTS_PER_CLASS)
    pilot = chunks(draw_campaign(units, int(params["seed"])), int(params["chunk"]), rate, stride,
                   bool(params["batch"]))[0]
    robot()  # loading the arm is not part of a run's cost
    t0 = time.perf_counter()
    records = run_chunk(pilot)
    pilot_s = time.perf_counter() - t0
    per_sim_s = pilot_s / sum(s.duration for s in pilot.scenarios)
    left = float(params["budget"]) - (time.perf_counter() - t_start)
    workers = max(1, int(getattr(ctx, "workers", 1) or 1))
    size = size_for(left, per_sim_s * simulated_seconds(1), workers)
    values = dict(params.values, size=size)
    sources = dict(params.sources, size="budget")
    evidence = {"budget_s": float(params["budget"]), "pilot_runs": len(pilot.scenarios),
                "pilot_s": pilot_s, "wall_per_simulated_s": per_sim_s, "workers": workers,
                "size": size, "estimated_s": per_sim_s * simulated_seconds(size) / workers}
    return Params(params.specs, values, sources), evidence, (pilot, records)
