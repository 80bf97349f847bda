"""The derived parts of a robot profile (see :mod:`.profile`): home pose, amplitudes,
friction and threshold scale, each from the URDF alone, seeded and of bounded cost.

Examples
--------
>>> from robocheck.analyses.arm6r.robot import load_robot
>>> lo, hi = interior_bounds(load_robot())
>>> [round(float(x), 2) for x in lo[:2]], [round(float(x), 2) for x in hi[:2]]
([-2.32, -1.6], [2.32, 1.6])
"""

from __future__ import annotations

import math

import numpy as np

from robocheck.analyses.core.errors import InputError

#: the part of each joint range kept off at either end when searching the home pose
LIMIT_MARGIN_FRACTION = 0.1
#: the home pose's ZYX pitch stays this far from +-pi/2 [rad]
HOME_PITCH_MARGIN = 0.5
#: and its end effector at least this high above the base frame [m]
HOME_MIN_HEIGHT = 0.1
#: the desired motion stays this far inside the limits [rad] and above this sigma_min of J
MOTION_LIMIT_MARGIN, MOTION_SIGMA_MIN = 0.05, 0.05
#: desired joint speeds at most this fraction of the velocity limits
MOTION_SPEED_FRACTION = 0.5
#: the free-motion run that measures the noise floor: duration [s], sensors of the suite
NOISE_RUN = {"duration": 1.0, "noise_std": 5.0e-7, "velocity_filter_hz": 100.0}
#: the same with the suite's least-filtered sensors (the hover and push episodes)
NOISE_RUN_FAST = {**NOISE_RUN, "velocity_filter_hz": 300.0}
#: and with the model's masses 1 % off (the suite's model-mismatch episode)
NOISE_RUN_MISMATCH = {**NOISE_RUN, "duration": 2.0, "mass_scale": 1.01, "friction_scale": 0.8}


def interior_bounds(robot):
    """``(lo, hi)`` (6,) [rad]: the joint limits less :data:`LIMIT_MARGIN_FRACTION` of the
    range at each end; a continuous joint (no limits) gets ``[-pi, pi]``."""
    m = robot.model
    lo, hi = m.lowerPositionLimit.copy(), m.upperPositionLimit.copy()
    free = ~(np.isfinite(lo) & np.isfinite(hi)) | (hi - lo > 1e6)
    lo[free], hi[free] = -math.pi, math.pi
    span = hi - lo
    return lo + LIMIT_MARGIN_FRACTION * span, hi - LIMIT_MARGIN_FRACTION * span


def _home_cost(robot, data, lo, hi):
    from robocheck.analyses.arm6r.task import smallest_singular_value, task_pose

    mid, half = (lo + hi) / 2, (hi - lo) / 2
    base_z = 0.0

    def cost(q):
        q = np.clip(q, lo, hi)
        sigma = smallest_singular_value(robot, data, q)
        x = task_pose(robot, data, q)
        pen = 10.0 * max(0.0, abs(x[4]) - (math.pi / 2 - HOME_PITCH_MARGIN))
        pen += 10.0 * max(0.0, HOME_MIN_HEIGHT - (x[2] - base_z))
        pen += 1e-3 * float(np.sum(((q - mid) / half) ** 2))  # a tie-break towards the middle
        return -sigma + pen

    return cost


def home_pose(robot, seed: int = 0, samples: int = 300, refine: int = 3):
    """``(home (6,) [rad], sigma_min)``: the configuration that maximises the smallest
    singular value of the geometric Jacobian inside :func:`interior_bounds`, its pitch
    within ``pi/2 - HOME_PITCH_MARGIN``, the tool ``HOME_MIN_HEIGHT`` above the base.

    ``samples`` seeded uniform draws, the best ``refine`` polished by Powell's
    method (bounded, at most 400 evaluations each).
    """
    from scipy.optimize import minimize

    from robocheck.analyses.arm6r.task import smallest_singular_value

    lo, hi = interior_bounds(robot)
    data = robot.new_data()
    cost = _home_cost(robot, data, lo, hi)
    rng = np.random.default_rng(seed)
    draws = rng.uniform(lo, hi, size=(samples, 6))
    scores = np.array([cost(q) for q in draws])
    best_q, best = None, math.inf
    for k in np.argsort(scores)[:refine]:
        res = minimize(cost, draws[k], method="Powell", bounds=list(zip(lo, hi)),
                       options={"maxfev": 400, "xtol": 1e-4, "ftol": 1e-6})
        q = np.clip(res.x, lo, hi)
        if cost(q) < best:
            best_q, best = q, cost(q)
    if best > 0:
        raise InputError(f"{robot.path}: no home pose found: every candidate has the ZYX pitch within "
                         f"{HOME_PITCH_MARGIN} rad of +-pi/2 or the tool below the base; give "
                         "home in the robot profile")
    home = tuple(round(float(x), 4) + 0.0 for x in best_q)
    return home, smallest_singular_value(robot, data, np.array(home))


def friction_from_efforts(robot, home):
    """Viscous ``VISCOUS_PER_EFFORT * effort`` and Coulomb ``COULOMB_PER_EFFORT * effort``
    per joint, each joint scaled down where ``(F_v + F_c / v_s) (M^-1)_jj`` at ``home`` would
    exceed :data:`.profile.MAX_FRICTION_RATE` (the plant's RK4 at 1 kHz)."""
    from robocheck.analyses.arm6r.friction import DEFAULT_V_SMOOTH, Friction
    from robocheck.analyses.arm6r.profile import (COULOMB_PER_EFFORT, MAX_FRICTION_RATE,
                                                  VISCOUS_PER_EFFORT)
    from robocheck.analyses.arm6r.robot import inertia_matrix

    effort = np.asarray(robot.model.effortLimit, float)
    effort = np.where(np.isfinite(effort) & (effort > 0), effort, 0.0)
    fv, fc = VISCOUS_PER_EFFORT * effort, COULOMB_PER_EFFORT * effort
    minv = np.diag(np.linalg.inv(inertia_matrix(robot, robot.new_data(), np.asarray(home, float))))
    rate = (fv + fc / DEFAULT_V_SMOOTH) * minv
    k = np.minimum(1.0, MAX_FRICTION_RATE / np.where(rate > 0, rate, np.inf))
    return Friction(tuple(round(float(x), 4) for x in fv * k), tuple(round(float(x), 4) for x in fc * k),
                    DEFAULT_V_SMOOTH)


def track_desired(robot, home, amplitude, frequency=0.5, duration=2.0, n=200):
    """The joint path of the desired motion ``x_d(t)`` from ``home`` by differential
    inverse kinematics (three Newton steps per sample): ``(t (n,), q (n, 6))``."""
    from robocheck.analyses.arm6r.control import Trajectory, solve, task_error
    from robocheck.analyses.arm6r.task import analytic_jacobian, task_pose

    data = robot.new_data()
    q = np.asarray(home, float).copy()
    traj = Trajectory(task_pose(robot, data, q), np.asarray(amplitude, float), frequency, "rest")
    t = np.linspace(0.0, duration, n)
    xd = traj.sampled(t)[0]
    path = np.zeros((n, 6))
    for k in range(n):
        for _ in range(3):
            q = q + solve(analytic_jacobian(robot, data, q), task_error(xd[k], task_pose(robot, data, q)))
        path[k] = q
    return t, path


def motion_problem(robot, home, amplitude) -> str:
    """What is wrong with the desired motion from ``home`` (empty: nothing): a joint
    past its limit less the margin, sigma_min below :data:`MOTION_SIGMA_MIN`, or a joint
    speed over :data:`MOTION_SPEED_FRACTION` of its limit."""
    from robocheck.analyses.arm6r.task import smallest_singular_value

    m = robot.model
    try:
        t, path = track_desired(robot, home, amplitude)
    except (np.linalg.LinAlgError, ValueError, ZeroDivisionError):
        return "the differential inverse kinematics failed"
    lo, hi = m.lowerPositionLimit + MOTION_LIMIT_MARGIN, m.upperPositionLimit - MOTION_LIMIT_MARGIN
    if np.any(path < lo) or np.any(path > hi):
        return "leaves the joint limits"
    data = robot.new_data()
    sig = min(smallest_singular_value(robot, data, q) for q in path[::10])
    if sig < MOTION_SIGMA_MIN:
        return f"comes to sigma_min {sig:.3g} of a singularity"
    speed = np.abs(np.diff(path, axis=0)) / (t[1] - t[0])
    if np.any(speed.max(axis=0) > MOTION_SPEED_FRACTION * m.velocityLimit):
        return "is too fast for the velocity limits"
    return ""


def amplitudes(robot, home):
    """``(amplitude (6,), note)``: :data:`.profile.DEFAULT_AMPLITUDE` halved until
    :func:`motion_problem` finds nothing (at most 6 halvings, else ``InputError``)."""
    from robocheck.analyses.arm6r.profile import DEFAULT_AMPLITUDE

    scale = 1.0
    for _ in range(7):
        amp = tuple(round(a * scale, 6) for a in DEFAULT_AMPLITUDE)
        problem = motion_problem(robot, home, amp)
        if not problem:
            return amp, f"the default amplitudes times {scale:g} (kept inside limits and margins)"
        scale /= 2
    raise InputError(f"{robot.path}: the desired motion from home {problem} even at 1/64 of the "
                     "default amplitudes; give home and trajectory_amplitude in the robot profile")


def reference_torque(robot, profile, role: str = "forearm", force=None) -> float:
    """``||J_c^T F||`` [N m] of a reference contact force ``F`` (world, [N]; default
    :data:`.profile.REFERENCE_FORCE`) at the ``role``'s site, at home."""
    import pinocchio as pin

    from robocheck.analyses.arm6r.plant import Plant
    from robocheck.analyses.arm6r.profile import REFERENCE_FORCE

    link, point = profile.sites[role]
    plant = Plant(robot, sites=[(link, point)])
    data = plant.workspace()
    J = pin.computeFrameJacobian(plant.model, data, np.asarray(profile.home, float),
                                 plant.frame_of(link, point), pin.LOCAL_WORLD_ALIGNED)
    F = np.asarray(REFERENCE_FORCE if force is None else force, float)
    return float(np.linalg.norm(J[:3].T @ F))


def noise_floor(robot, profile, run=None) -> float:
    """The largest ``||r||`` [N m] of free motion from home with the suite's encoder noise
    (``run``, default :data:`NOISE_RUN`), the profile's amplitudes and friction."""
    from dataclasses import replace

    from robocheck.analyses.arm6r.episodes import SensorSpec, TrajectorySpec, parse_episode
    from robocheck.analyses.arm6r.plant import Plant
    from robocheck.analyses.arm6r.simulator import simulate
    from robocheck.analyses.core.errors import SimulationDiverged

    run = run or NOISE_RUN
    ep = parse_episode({"name": "noise-floor", "duration": run["duration"], "expected_states": ["A"],
                        "thresholds": {"r_low": 1e6, "r_mild": 2e6, "r_severe": 6e6}}, "(noise floor)")
    if "mass_scale" in run:
        ep = replace(ep, mismatch=replace(ep.mismatch, mass_scale=run["mass_scale"],
                                          friction_scale=run.get("friction_scale", 1.0)))
    ep = replace(ep, initial_q=tuple(profile.home), friction=profile.friction,
                 trajectory=TrajectorySpec(amplitude=tuple(profile.trajectory_amplitude)),
                 sensors=SensorSpec(profile.encoder_resolution, run["noise_std"],
                                    run["velocity_filter_hz"]))
    try:
        trace = simulate(Plant.for_episode(robot, ep), ep, seed=0, watch_every=0)
    except SimulationDiverged as exc:
        raise InputError(f"{robot.path}: free motion from the home pose diverged ({exc})") from None
    return float(trace.norm_r.max())


def threshold_scale(robot, profile):
    """``(scale, note)``: the smallest ratio, over the reference contacts
    (:data:`.profile.REFERENCE_CONTACTS`), of the joint torque on this robot to the
    torque on the built-in arm -- so that no reference contact is weaker against the
    thresholds than on the arm the suite was written for -- raised to keep ``r_low``
    :data:`.profile.NOISE_MARGIN` noise floors up (3 significant digits)."""
    from robocheck.analyses.arm6r.profile import (BAND_NOISE_MARGIN, MISMATCH_MARGIN, NOISE_MARGIN,
                                                  REFERENCE_CONTACTS, SUITE_BAND, SUITE_R_LOW)

    ratios = {role: torque_ratio(robot, profile, role, force) for role, force in REFERENCE_CONTACTS}
    floor = noise_floor(robot, profile)
    # the suite's least-filtered sensors (300 Hz): the inertia-weighted noise the residual
    # audit meets, against half the narrowest band (its tolerance)
    floor_fast = noise_floor(robot, profile, NOISE_RUN_FAST)
    # the floor of a model 1 % too heavy with 20 % too little friction (model-mismatch)
    floor_model = noise_floor(robot, profile, NOISE_RUN_MISMATCH)
    scale = max(min(ratios.values()), NOISE_MARGIN * floor / SUITE_R_LOW,
                2 * BAND_NOISE_MARGIN * floor_fast / SUITE_BAND,
                MISMATCH_MARGIN * floor_model / SUITE_R_LOW)
    scale = float(f"{scale:.3g}")
    text = ", ".join(f"{role} {r:.3g}" for role, r in ratios.items())
    return scale, (f"reference contact torques / the built-in arm's: {text}; free-motion noise "
                   f"floor {floor:.3g} N m ({floor_fast:.3g} N m with the 300 Hz filter, "
                   f"{floor_model:.3g} N m with the mismatched model); scale {scale:g}")


def torque_ratio(robot, profile, role, force=None) -> float:
    """The joint torque of a reference contact at ``role`` on this robot over the torque on
    the built-in arm (both at home)."""
    from robocheck.analyses.arm6r.profile import load_profile_for
    from robocheck.analyses.arm6r.robot import load_robot

    builtin = load_profile_for(None)  # the default robot's
    return (reference_torque(robot, profile, role, force)
            / reference_torque(builtin.robot or load_robot(), builtin, role, force))


def force_scales(robot, profile) -> dict:
    """``{role: s}`` for forearm, wrist and upper arm: where the noise floor raised the
    threshold scale above the reference contacts' torque ratio (``base``, the smaller of
    :data:`.profile.REFERENCE_CONTACTS`'), forces are raised as much as the thresholds were
    -- ``s = scale / max(ratio(role), base)`` -- so a contact keeps the place among the
    thresholds it had before the raise (3 significant digits; roles with ``s <= 1`` left out)."""
    from robocheck.analyses.arm6r.profile import REFERENCE_CONTACTS

    base = min(torque_ratio(robot, profile, role, force) for role, force in REFERENCE_CONTACTS)
    out = {}
    for role in ("wrist", "forearm", "upper_arm"):
        ratio = max(torque_ratio(robot, profile, role), base)
        s = float(f"{profile.threshold_scale / ratio:.3g}")
        if s > 1.0:
            out[role] = s
    return out


#: where the limits leave room, the derived blow's residual is at most this many r_severe
#: (the built-in arm's blow: about 4)
IMPACT_MARGIN = 4.0
#: the suite's control period [s] (1 kHz); the derived blow lasts half of it, so it is over
#: before the period's middle and the velocity estimate at the next sample (a backward
#: difference of the encoders) already holds its whole momentum
SUITE_CONTROL_PERIOD = 1.0e-3
IMPACT_DURATION = SUITE_CONTROL_PERIOD / 2
#: the configurations the blow is judged at: the desired motion's within this time [s] of
#: the suite's blow (:data:`.profile.SUITE_IMPACT_START`), every other sample (10 ms)
IMPACT_TIME_SPAN = 0.1


def impact_window(robot, profile, directions):
    """The impulses [N s] an end-effector blow along each of ``directions`` (n, 3) may have.

    A blow of impulse ``I`` along ``u`` at the end effector changes the generalised momentum
    by ``I J^T u`` within the control period, so the exact residual at the next sample is
    ``K I ||J^T u|| / (1 + K dt/2)`` (eq. (10), trapezoidal), ``(1 - K dt/2) / (1 + K dt/2)``
    of that one sample later, and the joint speeds jump by
    ``I M^-1 J^T u``; the reaction of state C, ``K_r r``, adds about ``K_r`` times that
    momentum again while ``r`` decays.  Over the configurations of the desired motion where
    the suite's blow lands (within :data:`IMPACT_TIME_SPAN` of its start; home alone if the
    motion cannot be tracked) the weakest blow whose exact residual is still at the scaled
    ``r_severe`` at the second sample (the velocity estimate misreads a jump for two
    samples) is ``lo`` (n,), the strongest that keeps every joint within its velocity
    limit, less the speed the task already has there, is ``hi`` (n,).  Returns
    ``(lo, hi, reflected mass (n,) [kg] where the blow lands)``.
    """
    import pinocchio as pin

    from robocheck.analyses.arm6r.episodes import default_control, default_thresholds
    from robocheck.analyses.arm6r.plant import Plant
    from robocheck.analyses.arm6r.profile import SUITE_IMPACT_START
    from robocheck.analyses.arm6r.robot import inertia_matrix

    link, point = profile.sites["ee"]
    plant = Plant(robot, sites=[(link, point)])
    frame, pdata, data = plant.frame_of(link, point), plant.workspace(), robot.new_data()
    try:
        t, path = track_desired(robot, profile.home, profile.trajectory_amplitude)
        speed = np.abs(np.gradient(path, t, axis=0))
    except (np.linalg.LinAlgError, ValueError, ZeroDivisionError):
        t, path = np.array([SUITE_IMPACT_START]), np.array([profile.home], float)
        speed = np.zeros_like(path)
    vmax = np.asarray(robot.model.velocityLimit, float)
    vmax = np.where(np.isfinite(vmax) & (vmax > 0), vmax, np.inf)
    control = default_control()  # the exam pack's gains and thresholds
    K, dt = min(control.observer_gain), SUITE_CONTROL_PERIOD
    Kr = control.reaction_gain
    r_severe = default_thresholds()["r_severe"] * profile.threshold_scale  # the suite's, scaled
    U = np.asarray(directions, float)
    lo, hi = np.zeros(len(U)), np.full(len(U), np.inf)
    mass = None
    near = np.nonzero(np.abs(t - SUITE_IMPACT_START) <= IMPACT_TIME_SPAN + 1e-9)[0][::2]
    at = near[np.argmin(np.abs(t[near] - SUITE_IMPACT_START))]
    for i in near:
        q = path[i]
        J = pin.computeFrameJacobian(plant.model, pdata, q, frame, pin.LOCAL_WORLD_ALIGNED)[:3]
        Minv = np.linalg.inv(inertia_matrix(robot, data, q))
        tau = U @ J                                        # (n, 6): J^T u per direction
        # the exact residual at the second sample, (1 - K dt/2) / (1 + K dt/2) of the first,
        # at least r_severe: the velocity estimate (a backward difference over two periods)
        # misreads the jump for two samples, errors the residual audit judges below r_severe
        with np.errstate(divide="ignore"):  # a direction that moves no joint: lo = inf
            lo = np.maximum(lo, r_severe * (1 + K * dt / 2) ** 2
                            / ((1 - K * dt / 2) * K * np.linalg.norm(tau, axis=1)))
        room = np.maximum(vmax - speed[i], 0.0)            # what the task leaves of each limit
        per_impulse = (1 + Kr) * np.abs(tau @ Minv.T)      # joint speeds per N s
        with np.errstate(divide="ignore"):
            hi = np.minimum(hi, np.min(np.where(per_impulse > 0, room / per_impulse, np.inf), axis=1))
        if i == at:  # where the blow lands: the mass it meets, 1 / (u^T J M^-1 J^T u)
            mass = 1.0 / np.einsum("nj,jk,nk->n", U @ J, Minv, U @ J)
    return lo, hi, mass


def impact(robot, profile):
    """``((direction (3,), scale, duration), note, speed)``: the end-effector blow of the
    suite on this robot, and its largest joint speed as a fraction of the room the limits
    leave (above 1: no blow meets the premise, see :func:`not_applicable`).

    The suite's severe impact must lift ``||r||`` from below ``r_mild`` past ``r_severe``
    within one control period (A -> C) and leave every joint within its velocity limit.
    The blow lasts :data:`IMPACT_DURATION` (within a control period, so the residual sees
    its whole momentum at the next sample); its direction (5-degree grid, on the side of
    the built-in blow's: into the arm) is the one with the widest window
    ``hi / lo`` of :func:`impact_window` -- the best ratio of residual to joint speed, the
    arm's stiffest direction for its velocity limits; its impulse is the geometric mean of
    the window (the same factor from either edge), at most :data:`IMPACT_MARGIN` times
    ``lo`` (the built-in arm's margin); with no window, ``lo``.  ``scale`` is that impulse
    over the built-in blow's (:data:`.profile.SUITE_IMPULSE`).
    """
    from robocheck.analyses.arm6r.profile import SUITE_IMPACT, SUITE_IMPULSE

    th, ph = np.meshgrid(np.radians(np.arange(0, 181, 5)), np.radians(np.arange(0, 360, 5)))
    U = np.stack([np.sin(th) * np.cos(ph), np.sin(th) * np.sin(ph), np.cos(th)], -1).reshape(-1, 3)
    U = U[U @ np.asarray(SUITE_IMPACT) > 1e-9]   # into the arm (both signs: the same window)
    lo, hi, mass = impact_window(robot, profile, U)
    with np.errstate(invalid="ignore"):
        k = int(np.argmax(np.where(np.isfinite(lo), hi / lo, 0.0)))
    room = hi[k] / lo[k]
    impulse = lo[k] * (min(math.sqrt(room), IMPACT_MARGIN) if room >= 1 else 1.0)
    u = U[k]
    scale = float(f"{impulse / SUITE_IMPULSE:.3g}")
    impulse = scale * SUITE_IMPULSE
    speed = impulse / hi[k]
    note = (f"{impulse:.3g} N s in {IMPACT_DURATION * 1e3:g} ms ({impulse / IMPACT_DURATION:.0f} N on average) "
            f"along {np.round(u, 3).tolist()}, where the arm's reflected mass is {mass[k]:.3g} kg "
            f"(a {impulse / mass[k]:.2g} m/s jump of the tool): ||r|| {impulse / lo[k]:.3g} r_severe "
            f"two samples on, joint speeds with the reaction up to {speed:.2f} of the room "
            f"the limits leave the task (window {room:.3g})")
    return (tuple(round(float(x), 4) for x in u), scale, IMPACT_DURATION), note, float(speed)


def not_applicable(impact_speed: float, impact_note: str) -> dict:
    """``{episode: reason}``: the suite's episodes this robot cannot meet the premise of.

    The direct blow (``severe-ee-impact``: A -> C within a control period) is not
    applicable when its best direction (:func:`impact`) still drives a joint past its
    velocity limit: the blow itself, before any reaction, would leave the limits.
    """
    if impact_speed <= 1.0:
        return {}
    return {"severe-ee-impact": "no end-effector blow lifts ||r|| past r_severe within one "
            f"control period and keeps every joint within its velocity limit: the best ({impact_note})"}


def null_damping(robot):
    """``(d_0 [1/s], note)``: the damping of the self-motion in B, the episodes' default
    (20 1/s, written for the built-in arm's 1.9 rad/s joints) times the ratio of the
    built-in arm's slowest velocity limit to this robot's, when this robot's is lower.

    In B the contact torque drives the self-motion at about ``M^-1 tau / d_0``; on an arm
    with slower joints the same drift, and its correction once back in A, would pass the
    limits (the Jaco2's 0.63 rad/s joints reached 1.6 rad/s after hover-hysteresis).
    """
    from robocheck.analyses.arm6r.episodes import ControlSpec
    from robocheck.analyses.arm6r.robot import load_robot

    def slowest(r):
        v = np.asarray(r.model.velocityLimit, float)
        v = v[np.isfinite(v) & (v > 0)]
        return float(v.min()) if v.size else math.inf

    ratio = max(1.0, slowest(load_robot()) / slowest(robot))
    d0 = float(f"{ControlSpec.null_damping * ratio:.3g}")
    return d0, (f"{ControlSpec.null_damping:g} 1/s times {ratio:.3g} (the built-in arm's slowest "
                f"velocity limit over this robot's)")
