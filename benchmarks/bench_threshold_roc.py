"""Speed of the lockstep batch against the per-episode step and the Pinocchio floor
(``make bench``, issue 14).

Side by side, in one run:

* the floor: the Pinocchio calls of one step alone, per episode -- the calls the run
  itself makes, counted on a run of their own and replayed (:mod:`pinocchio_floor`): the
  controller side's (``crba``, ``computeCoriolisMatrix``, gravity, the end-effector frame
  terms), the ABA of RK4 (``pin.abaInParallel`` over the N episodes; ``pin.aba`` one at a
  time in the per-episode simulator) and the contact Jacobians;
* today's per-episode step (``analyses.arm6r.simulator.simulate``);
* the batched episode-step (``analyses.arm6r.simulator.simulate_batch``), free motion (state A) and
  a mixed A/B/C batch (the suite's contact episodes: A -> B -> A, A -> C, free),
  at N = 32 and N = 128, each with its ratio to the floor.

Target (issue 14): >= 40x real time per core at 1 kHz for the batched mixed
path at N >= 32, i.e. <= 25 us per episode-step, printed met / not met in the
notes with the ratio to the floor of the same run measured right after it
(on a shared machine the load changes between rows; a ratio taken at one moment
is the steadier figure); issue 22's targets: <= 2x the floor for the per-episode step,
<= 1.5x for the mixed batch at N = 32.  The campaign's rows are in ``bench_campaign.py``.

Also, without a target: the N = 32 mixed batch with every record (the claim studies'
runs), and small mixed batches (N = 2, 5, 20: the studies'
groups of sweep values and of seeds) against the per-episode simulator measured right
after each (``x simulate`` < 1: the batch is the cheaper way).
"""

from __future__ import annotations

import math
import time
from dataclasses import replace

import pinocchio_floor
from robocheck.analyses.arm6r.simulator import simulate_batch
from robocheck.analyses.arm6r.episodes import BUILTIN_DIR, load_episode, parse_episode
from robocheck.analyses.arm6r.plant import Plant
from robocheck.analyses.arm6r.robot import load_robot
from robocheck.analyses.arm6r.simulator import simulate

_ROBOT = load_robot()
N = 32
N_LARGE = 128
DURATION = 0.5
STEPS = int(DURATION * 1000) + 1
TARGET_RT = 40.0
TARGET_US = 1e3 / TARGET_RT  # per episode-step at 1 kHz
_FREE = parse_episode({"name": "free", "duration": DURATION, "expected_states": ["A"],
                       "thresholds": {"r_low": 1e8, "r_mild": 2e8, "r_severe": 3e8},
                       "sensors": {"noise_std": 5e-7, "velocity_filter_hz": 100}}, "free")
# A-B(-A) and A-C: the suite's contact episodes, shifted so the contacts fall inside DURATION
_MIXED = [replace(load_episode(BUILTIN_DIR / f), duration=DURATION)
          for f in ("mild-forearm-contact.yaml", "severe-ee-impact.yaml", "free-motion-noise.yaml")]
_MIXED = [replace(ep, contacts=tuple(replace(c, start=0.1) for c in ep.contacts)) for ep in _MIXED]
#: timed runs of a row, each followed by its floor's replay: the fastest of each counts (a
#: shared machine's load changes within seconds; the minimum of interleaved pairs is the
#: steadier ratio)
PAIRS = 3
#: (so run.py times each row once: the pairs are its repeats)
REPEATS = 1


def _with_floor(run, n, ratio_target=None):
    """Time ``run()`` (a run of ``n`` episodes) and its floor: its Pinocchio calls counted on
    a run of their own, then :data:`PAIRS` times a timed run followed by a replay of those
    calls (:mod:`pinocchio_floor`), the fastest of each; the figures per episode-step,
    with ``ratio_target``, issue 22's bound on the ratio to the floor."""
    calls = pinocchio_floor.count(run)
    wall, floor_us = math.inf, math.inf
    for _ in range(PAIRS):
        t0 = time.perf_counter()
        out = run()
        wall = min(wall, time.perf_counter() - t0)
        floor_us = min(floor_us, pinocchio_floor.replay(calls) / n)
    us = 1e6 * wall / (n * STEPS)
    res = {"us/episode-step": us, "real-time factor per core": 1e6 / 1000 / us,
           "floor (same moment) [us]": floor_us, "x floor": us / floor_us,
           "Pinocchio calls per episode-step": sum(calls.counts.values()) / (n * calls.steps)}
    if ratio_target is not None:
        res[f"target <= {ratio_target:g}x floor"] = "met" if us <= ratio_target * floor_us else "not met"
    return res, out


def _batch(eps, **kw):
    return lambda: simulate_batch(_ROBOT, eps, list(range(len(eps))), aba="pool", **kw)


def _per_step(run, n=N, ratio_target=None, rt_target=True):
    """:func:`_with_floor`'s figures, with issue 14's target of 25 us per episode-step."""
    res, out = _with_floor(run, n, ratio_target)
    if rt_target:
        res[f"target <= {TARGET_US:g} us"] = "met" if res["us/episode-step"] <= TARGET_US else "not met"
    return res, out


def floor():
    """The Pinocchio calls of one step of N free episodes (the state-A batch's, counted and
    replayed), and the per-episode simulator's."""
    batch = pinocchio_floor.count(_batch([_FREE] * N, record=()))
    plant = Plant.for_episode(_ROBOT, _FREE)
    single = pinocchio_floor.count(lambda: simulate(plant, _FREE, seed=0, watch_every=0))
    batch_us = min(pinocchio_floor.replay(batch) for _ in range(PAIRS)) / N
    return {"us/episode-step": batch_us, "real-time factor per core": 1e3 / batch_us,
            "calls per step": ", ".join(f"{k} {v:.3g}" for k, v in batch.per_step().items()),
            "the per-episode simulator's calls [us/episode-step]":
                min(pinocchio_floor.replay(single) for _ in range(PAIRS))}


def per_episode():
    plant = Plant.for_episode(_ROBOT, _FREE)
    res, _ = _with_floor(lambda: simulate(plant, _FREE, seed=0, watch_every=0), 1, ratio_target=2)
    return res


def batched_free():
    return _per_step(_batch([_FREE] * N, record=()))[0]


def _mixed(n):
    eps = [_MIXED[i % len(_MIXED)] for i in range(n)]
    res, out = _per_step(_batch(eps, record=()), n, ratio_target=1.5 if n == N else None)
    res["episodes visiting B, C"] = (f"{sum(1 in o.state for o in out)}, "
                                     f"{sum(2 in o.state for o in out)}")
    return res


def batched_mixed():
    return _mixed(N)


def _simulate_us(eps):
    """The per-episode simulator's step on ``eps`` [us], one run each (what a small batch
    competes with)."""
    plants = [Plant.for_episode(_ROBOT, ep) for ep in eps]
    t0 = time.perf_counter()
    for plant, ep in zip(plants, eps):
        simulate(plant, ep, seed=0, watch_every=0, null_space_audit=False)
    return 1e6 * (time.perf_counter() - t0) / (len(eps) * STEPS)


def _small(n):
    """A small mixed batch (the claim studies' groups: 2 to 7 sweep values, 20 seeds), every
    record kept (what a study reads), against the per-episode simulator at the same
    moment; no target (the 25 us target is for N >= 32)."""
    eps = [_MIXED[i % len(_MIXED)] for i in range(n)]
    us, ref = math.inf, math.inf
    for _ in range(PAIRS):  # interleaved, the fastest of each
        t0 = time.perf_counter()
        simulate_batch(_ROBOT, eps, list(range(n)), aba="pool")
        us = min(us, 1e6 * (time.perf_counter() - t0) / (n * STEPS))
        ref = min(ref, _simulate_us(_MIXED))
    return {"us/episode-step": us, "per-episode simulate (same moment) [us]": ref,
            "x simulate": us / ref}


def batched_small_2():
    return _small(2)


def batched_small_5():
    return _small(5)


def batched_small_20():
    return _small(20)


def batched_mixed_recorded():
    """The N = 32 mixed batch with every record (the studies' runs)."""
    eps = [_MIXED[i % len(_MIXED)] for i in range(N)]
    return _per_step(_batch(eps), rt_target=False)[0]  # (issue 14's target is unrecorded)


def batched_mixed_large():
    return _mixed(N_LARGE)


# the targets are per episode-step, judged in the notes: a row's wall time also holds the
# floor measured right after it (for a ratio taken at the same load)
BENCHMARKS = [
    (f"Pinocchio calls of one step alone (floor), {N} episodes x {DURATION:g} s", None, floor),
    (f"per-episode step (simulate), 1 episode x {DURATION:g} s", None, per_episode),
    (f"lockstep batch, state A, N = {N} x {DURATION:g} s", None, batched_free),
    (f"lockstep batch, mixed A/B/C, N = {N} x {DURATION:g} s", None, batched_mixed),
    (f"lockstep batch, mixed A/B/C, N = {N_LARGE} x {DURATION:g} s", None, batched_mixed_large),
    (f"lockstep batch, mixed A/B/C, N = {N} x {DURATION:g} s, every record", None,
     batched_mixed_recorded),
    (f"lockstep batch, small, mixed, N = 2 x {DURATION:g} s, every record", None, batched_small_2),
    (f"lockstep batch, small, mixed, N = 5 x {DURATION:g} s, every record", None, batched_small_5),
    (f"lockstep batch, small, mixed, N = 20 x {DURATION:g} s, every record", None,
     batched_small_20),
]
