"""Real-time factor of the collision-episodes simulation per robot (``make bench``).

The built-in suite's mild forearm contact (A -> B -> A, 2 s at 1 kHz), read for
each robot's profile, on one core: lwr6r (the built-in arm), UR3, UR5, UR10 and
the Kinova Jaco2 (example-robot-data; three continuous joints) -- every built-in
robot name (:data:`.robot.BUILTIN_ROBOTS`).  Target: at least
10x faster than real time, as for the built-in arm (benchmarks/bench_episodes.py).
"""

from __future__ import annotations

import time

from robocheck.analyses.arm6r.episodes import BUILTIN_DIR, load_episode
from robocheck.analyses.arm6r.plant import Plant
from robocheck.analyses.arm6r.profile import load_profile_for
from robocheck.analyses.arm6r.robot import BUILTIN_ROBOTS
from robocheck.analyses.arm6r.simulator import simulate

TARGET_RT = 10.0  # x real time
ROBOTS = tuple(BUILTIN_ROBOTS)  # lwr6r, ur3, ur5, ur10, jaco


def _case(name):
    profile = load_profile_for(name)
    spec = load_episode(BUILTIN_DIR / "mild-forearm-contact.yaml", profile)
    plant = Plant.for_episode(profile.robot, spec)  # built once, outside the timing

    def run():
        t0 = time.perf_counter()
        trace = simulate(plant, spec, control_rate=1000.0)
        wall = time.perf_counter() - t0
        states = "".join(["A"] + [t.to_state for t in trace.transitions])
        return {"real-time factor": spec.duration / wall, "states": states}

    return run


BENCHMARKS = [(f"mild contact 2 s at 1 kHz, {name}", 2.0 / TARGET_RT, _case(name)) for name in ROBOTS]
