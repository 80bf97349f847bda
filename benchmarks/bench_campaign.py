"""Speed of a whole threshold-roc campaign on this machine (``make bench``, issue 14).

Side by side, in one run:

* the campaign (``robocheck run threshold-roc``'s own code path: chunks of
  ``chunk`` runs simulated in lockstep, through the executor the CLI builds for
  ``--scheduler local:2``) at two measured sizes, and its wall time projected
  to the issue's 10,000 episodes of 2 s at 1 kHz (20M episode-steps, the
  simulated time of ``-p size=500``) by a straight line through the two: the
  part that does not grow with the size (figures, closed-loop re-runs, pool
  start) counts once, the rest in proportion.  Target: under 10 minutes.
* with ``ROBOCHECK_BENCH_FULL=1``, the real ``-p size=500`` campaign once (about
  ten minutes on 2 cores; the repeats of the runner then reuse its figures).
* one campaign (``-p size=12 -p chunk=64``: eight chunks, so that two workers
  can share them evenly) on a Dask ``distributed.LocalCluster`` of 2
  single-threaded worker processes (``--scheduler tcp://...``) against the
  local pool of 2 processes, and their ratio (target: within 15 %).

The pools are started before the clock starts (and each worker has loaded the
arm): what is timed is the campaign, not the start-up of a cluster.
"""

from __future__ import annotations

import atexit
import os
import time
from dataclasses import replace

from robocheck.analyses import threshold_roc
from robocheck.analyses.core.registry import RunContext, resolve_params
from robocheck.analyses.threshold_roc.budget import simulated_seconds
from robocheck.analyses.threshold_roc.runs import Chunk, run_chunk
from robocheck.analyses.threshold_roc.scenarios import draw_campaign

WORKERS = 2
#: the measured sizes (runs: 38 per unit) and the projected one
SMALL, LARGE = 2, 8
TARGET_SIZE = 500  # 500 units x 40 simulated s = 20,000 s = 10,000 x 2 s
TARGET_S = 600.0
DASK_RATIO = 1.15
#: the scheduler comparison: 456 runs in chunks of 64 (8 chunks: enough for 2 workers to
#: share them evenly, so the ratio measures the schedulers rather than the chunking)
DASK_SIZE, DASK_CHUNK = 12, 64
_STATE: dict = {}


def _warm(executor):
    """Start every worker, import the simulator and load the arm there (a 10 ms run each):
    not part of a campaign's time."""
    if executor is not None:
        free = replace(draw_campaign(1, 0)[-1], duration=0.01)
        tiny = Chunk((free,), 1000.0, 1, True)
        list(executor.map(run_chunk, [tiny] * (4 * WORKERS)))


def _campaign(size: int, executor, workers: int, chunk: int | None = None) -> float:
    options = {"size": str(size), **({"chunk": str(chunk)} if chunk else {})}
    params = resolve_params(threshold_roc, options=options)
    t0 = time.perf_counter()
    threshold_roc.run(params, RunContext(executor=executor, workers=workers))
    return time.perf_counter() - t0


def _local():
    """The CLI's executor for ``--scheduler local:2``, started and warm (kept open)."""
    if "local" not in _STATE:
        from robocheck.cli.main import _executor

        box = _executor(None, scheduler=("local", WORKERS))
        pool = box.__enter__()
        _warm(pool)
        _STATE["local"] = (box, pool)
        atexit.register(_close)
    return _STATE["local"]


def _dask():
    """The CLI's executor for ``--scheduler tcp://`` on a 2-worker LocalCluster (kept open)."""
    if "dask" not in _STATE:
        import distributed

        from robocheck.cli.main import _executor

        cluster = distributed.LocalCluster(n_workers=WORKERS, threads_per_worker=1, processes=True,
                                           dashboard_address=None, silence_logs=50)
        box = _executor(None, scheduler=("tcp", cluster.scheduler_address))
        pool = box.__enter__()
        _warm(pool)
        _STATE["dask"] = (cluster, box, pool)
        atexit.register(_close)
    return _STATE["dask"][1:]


def _close():
    """Stop the pools this module started (registered after Dask's own exit handlers, so that
    it runs before them: the client goes first, then the cluster)."""
    import logging

    logging.getLogger("distributed").setLevel(logging.CRITICAL)
    if "local" in _STATE:
        box, _ = _STATE.pop("local")
        box.__exit__(None, None, None)
    if "dask" in _STATE:
        cluster, box, _ = _STATE.pop("dask")
        box.__exit__(None, None, None)
        cluster.close()


def _runs(size: int) -> int:
    return len(draw_campaign(size, 2017))


def projected():
    """Two sizes on the local pool; the straight line through them at TARGET_SIZE."""
    box, pool = _local()
    small = _campaign(SMALL, pool, box.workers)
    large = _campaign(LARGE, pool, box.workers)
    per_unit = (large - small) / (LARGE - SMALL)
    fixed = small - per_unit * SMALL
    proj = fixed + per_unit * TARGET_SIZE
    steps = simulated_seconds(LARGE) * 1000
    _STATE.setdefault("large_local", []).append(large)
    return {f"size {SMALL} [s]": small, f"size {LARGE} [s] ({_runs(LARGE)} runs)": large,
            "fixed part [s]": fixed,
            "us per episode-step (2 workers, wall)": 1e6 * (large - fixed) / steps,
            "projected 10,000 x 2 s [min]": proj / 60,
            "target 10 min": "met" if proj <= TARGET_S else "not met"}


def full():
    """The real -p size=500 campaign, once per bench run (only with ROBOCHECK_BENCH_FULL=1)."""
    if "full" not in _STATE:
        if not os.environ.get("ROBOCHECK_BENCH_FULL"):
            return {"skipped": "set ROBOCHECK_BENCH_FULL=1 to run it (about 10 min)"}
        box, pool = _local()
        load0 = os.getloadavg()[0]
        wall = _campaign(TARGET_SIZE, pool, box.workers)
        _STATE["full"] = {"runs": _runs(TARGET_SIZE), "wall [min]": wall / 60,
                          "episode-steps/s": simulated_seconds(TARGET_SIZE) * 1000 / wall,
                          "load average before, after": f"{load0:.2f}, {os.getloadavg()[0]:.2f}",
                          "target 10 min": "met" if wall <= TARGET_S else "not met"}
    return _STATE["full"]


def dask_against_local():
    """The same campaign on the LocalCluster and on the local pool, in turn."""
    lbox, lpool = _local()
    dbox, dpool = _dask()
    local = _campaign(DASK_SIZE, lpool, lbox.workers, DASK_CHUNK)
    dask = _campaign(DASK_SIZE, dpool, dbox.workers, DASK_CHUNK)
    ratio = dask / local
    return {"local pool [s]": local, "LocalCluster [s]": dask, "ratio": ratio,
            "target within 15 %": "met" if ratio <= DASK_RATIO else "not met"}


BENCHMARKS = [
    (f"threshold-roc campaign, 10,000 x 2 s episodes (20M episode-steps), local:{WORKERS}: "
     f"PROJECTED from sizes {SMALL} and {LARGE}", None, projected),
    (f"threshold-roc campaign -p size={TARGET_SIZE} (20M episode-steps), local:{WORKERS}, "
     "measured once (ROBOCHECK_BENCH_FULL=1)", None, full),
    (f"threshold-roc campaign size {DASK_SIZE} ({_runs(DASK_SIZE)} runs, chunk {DASK_CHUNK}): "
     f"{WORKERS}-worker Dask LocalCluster vs local:{WORKERS}", None, dask_against_local),
]
