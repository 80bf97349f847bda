"""Speed of lockstep batching and of the threshold campaign (``make bench``, issue 14).

Side by side, in one run:

* the batched episode-step (``analyses.arm6r.batch``) at N = 32, free motion
  (state A) and a mixed A/B/C batch (the suite's contact episodes), per
  episode-step, against
* today's per-episode step (``analyses.arm6r.simulator.simulate``), and
* the floor: the Pinocchio calls of one step alone (controller model terms,
  task kinematics, four ABA of the RK4), per episode.

Target (issue 14): >= 40x real time per core at 1 kHz for the batched mixed
path at N >= 32, i.e. <= 25 us per episode-step.  Then the default
``threshold-roc`` campaign (batched) with one and two jobs, and its rate
projected to the issue's 10,000 two-second episodes.
"""

from __future__ import annotations

import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import replace

import numpy as np
import pinocchio as pin

from robocheck.analyses import threshold_roc
from robocheck.analyses.arm6r.batch import simulate_batch
from robocheck.analyses.arm6r.episodes import BUILTIN_DIR, load_episode, parse_episode
from robocheck.analyses.arm6r.plant import Plant
from robocheck.analyses.arm6r.robot import load_robot
from robocheck.analyses.arm6r.simulator import simulate
from robocheck.analyses.core.registry import RunContext, resolve_params

_ROBOT = load_robot()
N = 32
DURATION = 0.5
STEPS = int(DURATION * 1000) + 1
TARGET_RT = 40.0
_FREE = parse_episode({"name": "free", "duration": DURATION, "expected_states": ["A"],
                       "thresholds": {"r_low": 1e8, "r_mild": 2e8, "r_severe": 3e8},
                       "sensors": {"noise_std": 5e-7, "velocity_filter_hz": 100}}, "free")
# A-B(-A) and A-C: the suite's contact episodes, shifted so the contacts fall inside DURATION
_MIXED = [replace(load_episode(BUILTIN_DIR / f), duration=DURATION)
          for f in ("mild-forearm-contact.yaml", "severe-ee-impact.yaml", "free-motion-noise.yaml")]
_MIXED = [replace(ep, contacts=tuple(replace(c, start=0.1) for c in ep.contacts)) for ep in _MIXED]
_FLOOR: dict = {}


def _per_step(wall, n=N):
    us = 1e6 * wall / (n * STEPS)
    out = {"us/episode-step": us, "real-time factor per core": 1e6 / 1000 / us}
    if _FLOOR:
        out["x floor"] = us / _FLOOR["us"]
    return out


def floor():
    """The Pinocchio calls of one step of N episodes, nothing else."""
    model = _ROBOT.model
    datas = [model.createData() for _ in range(N)]
    rng = np.random.default_rng(0)
    Q, V, T = rng.uniform(-1, 1, (N, 6)), rng.normal(size=(N, 6)), rng.normal(size=(N, 6))
    lwa, z, fid = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED, np.zeros(6), _ROBOT.ee_id
    t0 = time.perf_counter()
    for _ in range(STEPS):
        for i in range(N):
            d, q, v = datas[i], Q[i], V[i]
            pin.crba(model, d, q), pin.computeCoriolisMatrix(model, d, q, v)
            pin.computeGeneralizedGravity(model, d, q)
            pin.forwardKinematics(model, d, q, v, z), pin.computeJointJacobians(model, d)
            pin.updateFramePlacement(model, d, fid), pin.getFrameJacobian(model, d, fid, lwa)
            pin.getFrameClassicalAcceleration(model, d, fid, lwa)
            for _ in range(4):
                pin.aba(model, d, q, v, T[i])
    wall = time.perf_counter() - t0
    us = 1e6 * wall / (N * STEPS)
    _FLOOR["us"] = min(us, _FLOOR.get("us", us))
    return {"us/episode-step": us, "real-time factor per core": 1e3 / us}


def per_episode():
    plant = Plant.for_episode(_ROBOT, _FREE)
    t0 = time.perf_counter()
    simulate(plant, _FREE, seed=0, watch_every=0)
    return _per_step(time.perf_counter() - t0, 1)


def batched_free():
    t0 = time.perf_counter()
    simulate_batch(_ROBOT, [_FREE] * N, list(range(N)), aba="pool")
    return _per_step(time.perf_counter() - t0)


def batched_mixed():
    eps = [_MIXED[i % len(_MIXED)] for i in range(N)]
    t0 = time.perf_counter()
    out = simulate_batch(_ROBOT, eps, list(range(N)), aba="pool")
    res = _per_step(time.perf_counter() - t0)
    res["episodes visiting B, C"] = (f"{sum(1 in o.state for o in out)}, "
                                     f"{sum(2 in o.state for o in out)}")
    return res


def _campaign(jobs):
    params = resolve_params(threshold_roc, options={"batch": "1"})
    t0 = time.perf_counter()
    if jobs == 1:
        res = threshold_roc.run(params, RunContext())
    else:
        with ProcessPoolExecutor(jobs) as pool:
            res = threshold_roc.run(params, RunContext(executor=pool))
    wall = time.perf_counter() - t0
    runs = res.data["runs"]["contact"] + res.data["runs"]["free"]
    simulated = sum(s.duration for s in __import__(
        "robocheck.analyses.threshold_roc.scenarios", fromlist=["x"]).draw_campaign(1, 2017))
    return {"runs": runs, "simulated s": simulated, "episodes/s": runs / wall,
            "projected 10,000 x 2 s episodes [min]": 10_000 * 2.0 / (simulated / wall) / 60}


def campaign_one_job():
    return _campaign(1)


def campaign_two_jobs():
    return _campaign(2)


_TARGET_STEP = N * DURATION / TARGET_RT
BENCHMARKS = [
    (f"Pinocchio calls of one step alone (floor), {N} episodes x {DURATION:g} s", None, floor),
    (f"per-episode step (simulate), 1 episode x {DURATION:g} s", None, per_episode),
    (f"lockstep batch, state A, N = {N} x {DURATION:g} s", _TARGET_STEP, batched_free),
    (f"lockstep batch, mixed A/B/C, N = {N} x {DURATION:g} s", _TARGET_STEP, batched_mixed),
    ("threshold-roc default campaign (batched), 1 job", None, campaign_one_job),
    ("threshold-roc default campaign (batched), 2 jobs", None, campaign_two_jobs),
]
