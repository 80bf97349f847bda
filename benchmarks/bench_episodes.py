"""Speed of the collision-episodes simulation (``make bench``).

* one episode on one core: control steps per second and the real-time factor
  at 1 kHz (target: at least 10x faster than real time, aim 25x) -- free
  motion (law A), a contact A-B-A, and the slowest path: mostly law B under
  a rippling contact (sub-stepped RK4, a contact Jacobian per stage);
* the whole claim suite (the built-in episodes, their audits, figures and CSV,
  and every claim's study: ideal sensing, 20 noise seeds, the one-factor
  sweeps) with one job and with two, through a process pool as the CLI hands
  it in (issue 10: "the time of the whole claim suite with 1 and 2 jobs").
"""

from __future__ import annotations

import time
from concurrent.futures import ProcessPoolExecutor

from robocheck.analyses import collision_episodes as ce
from robocheck.analyses.arm6r.episodes import BUILTIN_DIR, load_episode
from robocheck.analyses.arm6r.robot import load_robot
from robocheck.analyses.arm6r.plant import Plant
from robocheck.analyses.arm6r.simulator import simulate
from robocheck.analyses.core.registry import RunContext, resolve_params

_ROBOT = load_robot()
_FREE = load_episode(BUILTIN_DIR / "free-motion-noise.yaml")
_CONTACT = load_episode(BUILTIN_DIR / "mild-forearm-contact.yaml")
_HOVER = load_episode(BUILTIN_DIR / "hover-hysteresis.yaml")
TARGET_RT = 10.0  # x real time


def _one(spec):
    steps = int(round(spec.duration * 1000)) + 1
    plant = Plant.for_episode(_ROBOT, spec)  # built once per set-up, outside the timing
    t0, c0 = time.perf_counter(), time.process_time()
    simulate(plant, spec, control_rate=1000.0)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    return {"steps/s": steps / wall, "real-time factor": spec.duration / wall,
            "real-time factor (CPU time)": spec.duration / cpu, "us/step": 1e6 * wall / steps}


def free_episode():
    return _one(_FREE)


def contact_episode():
    return _one(_CONTACT)


def hover_episode():
    return _one(_HOVER)


def _suite(jobs: int):
    params = resolve_params(ce)
    if jobs == 1:
        res = ce.run(params, RunContext())
    else:
        with ProcessPoolExecutor(jobs) as pool:
            res = ce.run(params, RunContext(executor=pool))
    simulated = sum(e["duration"] for e in res.data["episodes"])
    runs = sum(len(c.evidence.get("seeds", [])) and c.evidence.get("runs", 0) or 0
               for c in res.claims if c.id in ("eq12-reflex-cycle", "eq10-decay", "eq9-initial-momentum",
                                               "direct-severe", "eq11-recovery"))
    return {"episodes": len(res.data["episodes"]), "episode s": simulated, "study runs": runs,
            "claims": len(res.claims), "jobs": jobs}


def suite_one_job():
    return _suite(1)


def suite_two_jobs():
    return _suite(2)


BENCHMARKS = [
    (f"episode {_FREE.name}, 1 core, 1 kHz", _FREE.duration / TARGET_RT, free_episode),
    (f"episode {_CONTACT.name} (A-B-A), 1 core, 1 kHz", _CONTACT.duration / TARGET_RT,
     contact_episode),
    # no target (yet): the heaviest path, shown so that its speed is tracked
    (f"episode {_HOVER.name} (mostly B), 1 core, 1 kHz", None, hover_episode),
    ("collision-episodes claim suite (episodes + studies, 20 seeds), 1 job", None, suite_one_job),
    ("collision-episodes claim suite (episodes + studies, 20 seeds), 2 jobs", 120.0,
     suite_two_jobs),
]
