"""The peer a user would pick instead: MuJoCo with a Python controller (``make bench``).

MuJoCo (PyPI ``mujoco``, the ``bench`` extra, never a runtime dependency) loads the
built-in URDF (``examples/robots/lwr6r.urdf``: the same masses and inertias Pinocchio
reads) and runs the free-motion episode's duration at 1 kHz with RK4, a Python loop
doing per control period what robocheck's step does in free motion: read the state,
the joint-space inertia and bias forces, a computed-torque law to a desired motion
around the home pose, and the momentum residual (9) by the same trapezoidal step
(``C^T qdot`` from ``Mdot qdot - C qdot``, ``Mdot`` by a difference over one period).

Each row also times robocheck's per-episode simulator on the same episode right after
it, for a ratio taken at the same load (machines and loads differ by 2x; ratios less).
Without MuJoCo installed the rows say so and time nothing.
"""

from __future__ import annotations

import time

import numpy as np

from robocheck.analyses.arm6r.episodes import BUILTIN_DIR, load_episode
from robocheck.analyses.arm6r.plant import Plant
from robocheck.analyses.arm6r.robot import DEFAULT_URDF, HOME, load_robot
from robocheck.analyses.arm6r.simulator import simulate

_ROBOT = load_robot()
_FREE = load_episode(BUILTIN_DIR / "free-motion-noise.yaml")
DT = 1e-3
STEPS = int(round(_FREE.duration / DT)) + 1


def _mujoco():
    try:
        import mujoco
    except ImportError:
        return None
    return mujoco


def _peer_run(mujoco) -> dict:
    """One free-motion run in MuJoCo with the Python controller; its figures."""
    m = mujoco.MjModel.from_xml_path(str(DEFAULT_URDF))
    m.opt.timestep = DT
    m.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
    d = mujoco.MjData(m)
    home = np.asarray(HOME, float)
    d.qpos[:] = home
    mujoco.mj_forward(m, d)
    kp, kd, K = np.full(6, 400.0), np.full(6, 40.0), np.full(6, 50.0)
    amp, w = np.array([0.2, 0.2, -0.2, 0.1, 0.2, 0.2]), 2 * np.pi * 0.5
    M, M_prev = np.zeros((6, 6)), None
    p0 = S = beta_prev = r = tau_prev = None
    err = r_max = 0.0
    t0 = time.perf_counter()
    for k in range(STEPS):
        t = k * DT
        q, v = d.qpos.copy(), d.qvel.copy()
        mujoco.mj_fullM(m, d, M)
        bias = d.qfrc_bias.copy()  # C qdot + g
        mdot_v = (M - M_prev) @ v / DT if M_prev is not None else np.zeros(6)
        M_prev = M.copy()
        mom, beta = M @ v, mdot_v - bias  # C^T qdot - g = Mdot qdot - (C qdot + g)
        if k == 0:
            p0, S, beta_prev, r = mom.copy(), np.zeros(6), beta, np.zeros(6)
        else:
            S = S + DT * tau_prev + DT / 2 * (beta_prev + beta + r)
            r = K / (1 + K * DT / 2) * (mom - p0 - S)
            S = S + DT / 2 * r
            beta_prev = beta
            r_max = max(r_max, float(np.sqrt(r @ r)))
        c, s = np.cos(w * t), np.sin(w * t)
        q_d, v_d, a_d = home + amp * (1 - c), amp * w * s, amp * w * w * c
        tau = M @ (a_d + kd * (v_d - v) + kp * (q_d - q)) + bias
        err = max(err, float(np.max(np.abs(q_d - q))))
        d.qfrc_applied[:] = tau
        tau_prev = tau
        mujoco.mj_step(m, d)
    us = 1e6 * (time.perf_counter() - t0) / STEPS
    return {"us/step": us, "max |q_d - q| [rad]": err, "max ||r|| [N m]": r_max}


def _robocheck_us() -> float:
    plant = Plant.for_episode(_ROBOT, _FREE)
    t0 = time.perf_counter()
    simulate(plant, _FREE, seed=0, watch_every=0)
    return 1e6 * (time.perf_counter() - t0) / STEPS


def _plant_only(mujoco) -> float:
    m = mujoco.MjModel.from_xml_path(str(DEFAULT_URDF))
    m.opt.timestep, m.opt.integrator = DT, mujoco.mjtIntegrator.mjINT_RK4
    d = mujoco.MjData(m)
    d.qpos[:] = HOME
    t0 = time.perf_counter()
    for _ in range(STEPS):
        mujoco.mj_step(m, d)
    return 1e6 * (time.perf_counter() - t0) / STEPS


def peer_with_controller():
    mujoco = _mujoco()
    if mujoco is None:
        return {"skipped": "mujoco is not installed (pip install -e '.[bench]')"}
    peer = _peer_run(mujoco)
    ours = _robocheck_us()
    return {**peer, "real-time factor": 1e3 / peer["us/step"],
            "robocheck per-episode (same moment) [us/step]": ours,
            "robocheck / MuJoCo + Python controller": ours / peer["us/step"]}


def peer_plant_only():
    mujoco = _mujoco()
    if mujoco is None:
        return {"skipped": "mujoco is not installed (pip install -e '.[bench]')"}
    us = _plant_only(mujoco)
    return {"us/step": us, "real-time factor": 1e3 / us, "mujoco": mujoco.__version__}


BENCHMARKS = [
    (f"peer: MuJoCo RK4 plant alone, lwr6r, {_FREE.duration:g} s at 1 kHz", None, peer_plant_only),
    (f"peer: MuJoCo RK4 + Python computed torque and residual, {_FREE.duration:g} s at 1 kHz",
     None, peer_with_controller),
]
