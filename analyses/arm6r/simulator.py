"""One contact episode: fixed-rate control, RK4 plant, sensors, residual, states.

Every control period ``dt = 1 / control_rate``:

1. the encoders are read (quantised, optional Gaussian noise) and the joint
   velocity is estimated by a second-order backward difference followed by
   an optional first-order low-pass filter -- measured signals only;
2. ``M, C, g`` and the task terms are evaluated at the measured state with
   the *controller's* model (optionally mismatched: scaled masses, scaled
   friction), once, and shared by the observer and the control law;
3. the residual ``r_k`` of eq. (9) is updated, then the state machine reads
   ``||r_k||`` and picks the law of the new state;
4. the torque is held over the period (zero-order hold) while the *true*
   plant ``M qdd + C qd + g = tau - tau_f + J_c^T F`` is integrated by RK4
   (``substeps`` steps per period), with Pinocchio's ABA.

The contact torque ``tau_c`` is thus known exactly at every sample, which the
residual audit uses.  Two shadow residuals are run alongside (passive, they
drive nothing): the one without the initial momentum (eq. (9) as printed),
exact in closed form, and optionally the forward-Euler sum.

:func:`simulate` returns plain data (NumPy arrays and lists), so it can run
in a worker process.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
from scipy.linalg.blas import daxpy

from robocheck.analyses.arm6r import control as ctl
from robocheck.analyses.arm6r.contact import Contact
from robocheck.analyses.arm6r.friction import Friction
from robocheck.analyses.arm6r.observer import ResidualObserver
from robocheck.analyses.arm6r.robot import Robot, symmetrised
from robocheck.analyses.arm6r.statemachine import COND_AB, COND_BA, COND_C, Thresholds
from robocheck.analyses.arm6r.task import task_terms


def scaled_model(model, mass_scale: float):
    """A copy of ``model`` with every link's mass and rotational inertia scaled."""
    m = pin.Model(model)
    if mass_scale != 1.0:
        for i in range(1, m.njoints):
            I = m.inertias[i]
            m.inertias[i] = pin.Inertia(I.mass * mass_scale, I.lever.copy(), I.inertia * mass_scale)
    return m


def simulate(robot: Robot, spec: dict, *, control_rate: float = 1000.0, substeps: int = 1,
             seed: int = 0, ideal_sensors: bool = False, duration: float | None = None,
             euler_shadow: bool = False, probe_every: int = 0) -> dict:
    """Run one episode; returns a dict of plain data (arrays, lists, floats).

    Parameters
    ----------
    robot : Robot
        The true plant (its model is copied, never modified).
    spec : dict
        A validated episode (see :mod:`.episodes`).
    control_rate : float
        Control frequency [Hz].
    substeps : int
        RK4 steps per control period.
    seed : int
        Seed of the sensor-noise generator.
    ideal_sensors : bool
        Read the true ``q, qdot`` (no quantisation, noise, differentiation):
        used to measure the observer's own discretisation error.
    euler_shadow : bool
        Also run a forward-Euler residual alongside (recorded as
        ``norm_r_euler``), for the order comparison.
    probe_every : int
        Measure the integration error: every ``probe_every``-th period (and
        every period with a fast contact) is integrated again with twice the
        substeps from the same state, and the largest one-period difference
        is recorded (``integration_error``; 0 turns the probe off).

    While a contact whose profile changes faster than ``4 dt`` may act, the
    period is split into at least ``4 dt / time_scale`` RK4 steps (up to 64),
    so short impacts are resolved.
    """
    dt = 1.0 / control_rate
    T = spec["duration"] if duration is None else duration
    n = int(round(T * control_rate)) + 1
    rng = np.random.default_rng(seed)
    th = Thresholds(**spec["thresholds"])
    b_to_a = spec["b_to_a"]
    release = th.release(b_to_a)
    ctrl = spec["control"]
    sens = spec["sensors"]
    mism = spec["mismatch"]

    # --- models: true plant (with contact frames) and the controller's
    plant = pin.Model(robot.model)
    contacts = [Contact(**c) for c in spec["contacts"]]
    for c in contacts:
        c.attach(plant)
    pdata = plant.createData()
    cmodel = scaled_model(robot.model, mism["mass_scale"])
    cdata = cmodel.createData()
    adata = cmodel.createData()  # for the null-space audit's forward dynamics
    crobot = Robot(cmodel, robot.path, robot.ee_frame, robot.ee_id, robot.links)
    fr = spec["friction"]
    true_friction = Friction(tuple(fr["viscous"]), tuple(fr["coulomb"]), fr["v_smooth"])
    model_friction = true_friction.scaled(mism["friction_scale"])
    fv_true, fc_true, vs_true = (np.asarray(true_friction.viscous), np.asarray(true_friction.coulomb),
                                 true_friction.v_smooth)
    fv_model, fc_model = np.asarray(model_friction.viscous), np.asarray(model_friction.coulomb)
    # 1 / v_smooth as a vector: a Python-float operand costs a scalar
    # conversion on every NumPy call (here and wherever constants multiply a
    # 6-vector in the loop below)
    inv_vs_model = np.full(6, 1.0 / model_friction.v_smooth)

    KP, KD = np.asarray(ctrl["kp"], float), np.asarray(ctrl["kd"], float)
    KPp, KDp = np.asarray(ctrl["kp_pos"], float), np.asarray(ctrl["kd_pos"], float)
    Kr, damping = float(ctrl["reaction_gain"]), float(ctrl["damping"])
    # tau_0 = K_r r - d_0 M qdot: the exam's tau_0 plus an optional damping
    # of the self-motion (d_0 [1/s] = 0 gives the exam's tau_0 exactly)
    null_damping = float(ctrl["null_damping"])
    compensate_null = bool(ctrl["null_gravity_compensation"])
    Kobs = np.asarray(ctrl["observer_gain"], float)
    stop_speed, stop_hold = float(ctrl["stop_speed"]), float(ctrl["stop_hold"])

    # --- initial state and desired trajectory
    q = np.asarray(spec["initial"]["q"], float).copy()
    x0, J0, _, _ = task_terms(crobot, cdata, q, np.zeros(6))
    traj = ctl.Trajectory(x0, np.asarray(spec["trajectory"]["amplitude"], float),
                          float(spec["trajectory"]["frequency"]), spec["trajectory"]["mode"])
    _, xd_dot0, _ = traj.at(0.0)
    v = ctl.solve(J0, xd_dot0) if traj.mode == "moving" else np.zeros(6)

    # --- sensors
    res = float(sens["encoder_resolution"])
    noise_std = float(sens["noise_std"])
    noise = rng.normal(0.0, noise_std, size=(n, 6)) if noise_std > 0 else None
    fc_hz = float(sens["velocity_filter_hz"])
    alpha = dt / (dt + 1.0 / (2 * math.pi * fc_hz)) if fc_hz > 0 else 1.0

    def encoder(qtrue, k):
        qm = np.round(qtrue / res) * res if res > 0 else qtrue.copy()
        if noise is not None:
            qm = qm + noise[k]
        return qm

    # the encoder history before t = 0: the motion at constant speed v0
    qm2, qm1 = encoder(q - 2 * dt * v, 0), encoder(q - dt * v, 0)
    vf = v.copy()

    # --- observer (the shadow without p(0) is exact in closed form, below)
    obs = ResidualObserver(Kobs, dt, "trapezoidal", True)
    obs_euler = ResidualObserver(Kobs, dt, "euler", True) if euler_shadow else None

    # --- records
    rec_t = np.arange(n) * dt
    XD, XD_DOT, XD_DDOT = traj.sampled(rec_t)
    rec_state = np.zeros(n, dtype=np.int8)
    rec = {key: np.zeros((n, 6)) for key in ("r", "tau_c", "q", "qdot", "qdot_m", "e", "tau")}
    rec_r, rec_tc, rec_q, rec_v, rec_vm, rec_e, rec_tau = (rec[key] for key in
                                                          ("r", "tau_c", "q", "qdot", "qdot_m", "e", "tau"))
    rec_norm = np.zeros(n)
    rec_norm_euler = np.zeros(n) if euler_shadow else None
    rec_force = np.zeros(n)
    rec_null = np.full(n, np.nan)
    transitions = []
    state = "A"
    tau_prev = np.zeros(6)
    t_stop = None
    slow_since = None
    springs = [c for c in contacts if c.profile == "spring"]
    th_mild, th_severe = th.r_mild, th.r_severe
    res_v = np.full(6, res)
    inv_res = np.full(6, 1.0 / res if res > 0 else 0.0)
    tanh = np.tanh
    # sample times as Python floats: NumPy scalars make every comparison and
    # every sum with them (contact windows, RK4 stage times) several times slower
    times = rec_t.tolist()

    rk4 = plant_rk4(plant, pdata, fv_true, fc_true, vs_true, contacts, dt)

    fast = [(c, min(64, max(substeps, math.ceil(4 * dt / c.time_scale()))))
            for c in contacts if c.time_scale() < 4 * dt]
    probe_err = 0.0
    probed = 0
    c_new, c_old, three = (np.full(6, c) for c in (alpha * 0.5 / dt, 1.0 - alpha, 3.0))
    d_prev = qm1 - qm2
    p0 = None
    for k in range(n):
        t = times[k]
        for c in springs:
            if c.wall is None and t >= c.start:
                c.arm_spring(plant, pdata, q)
        # 1. sensors
        if ideal_sensors:
            qm, vm = q, v
        else:
            qm = np.rint(q * inv_res) * res_v if res > 0 else q.copy()
            if noise is not None:
                qm += noise[k]
            # (3 q_k - 4 q_k-1 + q_k-2) / (2 dt) = (3 d_k - d_k-1) / (2 dt), d_k = q_k - q_k-1
            d = qm - qm1
            if alpha < 1.0:
                vf = c_old * vf + c_new * (three * d - d_prev)
            else:
                vf = c_new * (three * d - d_prev)
            vm = vf
            d_prev, qm1 = d, qm
        # 2. model terms at the measured state (controller's model)
        # (``ndarray.dot`` below rather than ``@``: the same BLAS product with
        # a third of the dispatch cost on 6-vectors)
        M = symmetrised(pin.crba(cmodel, cdata, qm))
        C = pin.computeCoriolisMatrix(cmodel, cdata, qm, vm)
        g = pin.computeGeneralizedGravity(cmodel, cdata, qm)
        tf = fv_model * vm + fc_model * tanh(vm * inv_vs_model)  # model_friction.torque(vm)
        mom = M.dot(vm)
        beta = vm.dot(C) - g - tf  # C^T qdot - g - tau_f
        # 3. residual
        if k == 0:
            p0 = mom.copy()
            r = obs.start(mom, beta)
            if obs_euler is not None:
                r_eu = obs_euler.start(mom, beta)
        else:
            r = obs.update(mom, beta, tau_prev)
            if obs_euler is not None:
                r_eu = obs_euler.update(mom, beta, tau_prev)
        nr = math.sqrt(r.dot(r))
        # state machine (the rules of statemachine.next_state, inlined for
        # speed; the replay audit re-runs the reference implementation)
        new = state
        if state == "A":
            if nr >= th_severe:
                new, cond = "C", COND_C
            elif nr >= th_mild:
                new, cond = "B", COND_AB
        elif state == "B":
            if nr >= th_severe:
                new, cond = "C", COND_C
            elif nr < release:
                new, cond = "A", COND_BA[b_to_a]
        if new != state:
            transitions.append({"k": k, "t": float(t), "from": state, "to": new,
                                "norm_r": float(nr), "condition": cond})
            state = new
        # 4. control law of the current state
        x, J, jdqd, xdot = task_terms(crobot, cdata, qm, vm)
        e = ctl.task_error(XD[k], x)
        if state == "A":
            nvec = C.dot(vm) + g
            tau = ctl.law_a(M, nvec, tf, J, jdqd, e, XD_DOT[k] - xdot, XD_DDOT[k], KP, KD)
            rec_state[k] = 0
        elif state == "B":
            nvec = C.dot(vm) + g
            lb = ctl.law_b(M, nvec, tf, J[:3], jdqd[:3], e[:3], XD_DOT[k, :3] - xdot[:3],
                           XD_DDOT[k, :3], KPp, KDp, Kr * r - null_damping * mom, compensate_null)
            tau = lb.tau
            # the task acceleration of the null-space torque, J_p M^-1 N^T tau_0 (~0), by
            # another route than the law's own M^-1: the difference of two forward
            # dynamics (ABA) of the controller's model with and without N^T tau_0
            qdd_with = pin.aba(cmodel, adata, qm, vm, tau).copy()
            qdd_without = pin.aba(cmodel, adata, qm, vm, tau - lb.tau_null)
            rec_null[k] = np.abs(J[:3].dot(qdd_with - qdd_without)).max()
            rec_state[k] = 1
        else:
            tau = ctl.law_c(g, r, Kr, vm, damping, M)
            rec_state[k] = 2
            if t_stop is None:
                if math.sqrt(vm.dot(vm)) < stop_speed:
                    slow_since = t if slow_since is None else slow_since
                    if t - slow_since >= stop_hold:
                        t_stop = float(slow_since)
                else:
                    slow_since = None
        # records (the true contact torque at the sample)
        fmag = 0.0
        tc = None
        for c in contacts:
            if c.may_act(t):
                tci, F = c.torque(plant, pdata, t, q)
                tc = tci if tc is None else tc + tci
                fmag += math.sqrt(F.dot(F))
        if tc is not None:
            rec_tc[k] = tc
        rec_norm[k] = nr
        if obs_euler is not None:
            rec_norm_euler[k] = math.sqrt(r_eu.dot(r_eu))
        rec_force[k] = fmag
        rec_r[k] = r
        rec_q[k] = q
        rec_v[k] = v
        rec_vm[k] = vm
        rec_e[k] = e
        rec_tau[k] = tau
        tau_prev = tau
        if k == n - 1:
            break
        # 5. plant over [t, t + dt] with tau held (RK4)
        nsub = substeps
        for c, nf in fast:
            if c.start - dt < t < c.t_end:
                nsub = max(nsub, nf)
        # the contact torque at (t_k, q_k) is the recorded one: reuse it
        tc0 = False if tc is None else tc
        qn, vn = rk4(t, q, v, tau, nsub, tc0)
        if probe_every and (k % probe_every == 0 or nsub > substeps):
            q2, v2 = rk4(t, q, v, tau, 2 * nsub, tc0)
            probe_err = max(probe_err, float(np.max(np.abs(q2 - qn))))
            probed += 1
        q, v = qn, vn
        if not math.isfinite(v.dot(v)):
            raise FloatingPointError(f"episode {spec['name']}: the simulation diverged at t = {t:.4f} s")

    # eq. (9) as printed (no p(0)): the difference d = r' - r obeys the
    # trapezoidal recursion d_k (1 + K dt/2) = d_{k-1} (1 - K dt/2), d_0 = K p(0)
    rho = (1.0 - Kobs * dt / 2) / (1.0 + Kobs * dt / 2)
    r_nop0 = rec_r + (rho[None, :] ** np.arange(n)[:, None]) * (Kobs * p0)[None, :]
    rec_norm_nop0 = np.sqrt(np.sum(r_nop0 ** 2, axis=1))

    out = {
        "name": spec["name"],
        "dt": dt,
        "t": rec_t,
        "state": rec_state,
        "norm_r": rec_norm,
        "norm_r_no_initial_momentum": rec_norm_nop0,
        "norm_r_euler": rec_norm_euler,
        "p0": p0,
        "force": rec_force,
        "null_space_accel": rec_null,
        "transitions": transitions,
        "t_stop": t_stop,
        "integration_error": probe_err,
        "integration_probes": probed,
        "observer_gain": Kobs,
    }
    out.update(rec)
    return out


def plant_rk4(plant, pdata, viscous, coulomb, v_smooth: float, contacts, dt: float):
    """The true plant over one control period, as ``rk4(t, q, v, tau, nsub, tc0=None)``.

    ``M qdd + C qd + g = tau - tau_f(qd) + sum J_c^T F`` with ``tau`` [N m],
    shape (6,), held over ``[t, t + dt]``, integrated by ``nsub`` classical
    RK4 steps on ``(q, qdot)`` (Pinocchio's ABA for ``qdd``); returns the new
    ``(q, qdot)``.  ``tc0`` is the contact torque at ``(t, q)`` if already
    known (``False``: none acts), which saves one Jacobian per period.

    ``viscous``, ``coulomb`` (6,) [N m s/rad], [N m] and ``v_smooth`` [rad/s]
    are the true friction (:class:`.friction.Friction`, inlined).  Written for
    speed -- the accelerations are evaluated four times per RK4 step, and each
    NumPy call on a 6-vector (~0.3 us) costs more than its arithmetic:

    * only the contacts whose window meets the period are tested at each
      stage (most periods have none);
    * ``1 / v_smooth`` is a 6-vector, so ``v * inv_vs`` is a vector product
      (a Python-float operand costs a scalar conversion on every call);
    * every ``y + c x`` of the stages is one BLAS ``daxpy`` call (``axpy(x,
      y, nv, c)`` overwrites and returns ``y``, hence the copies) instead of
      two NumPy operations: half the time, the same values up to rounding;
    * the q update is written ``q + h v + h^2/6 (a1 + a2 + a3)``, the same
      scheme as ``q + h/6 (v1 + 2 v2 + 2 v3 + v4)`` in fewer operations.
    """
    fv = np.asarray(viscous, float)
    fc = np.asarray(coulomb, float)
    nv = plant.nv
    inv_vs = np.full(nv, 1.0 / v_smooth)
    aba, tanh, axpy = pin.aba, np.tanh, daxpy

    def accel(t, q, v, tau, acting, tc):
        """``qdd`` at ``(t, q, v)``; ``tc`` the known contact torque, or None: sum ``acting``."""
        tt = tau - fv * v
        tt -= fc * tanh(v * inv_vs)
        if tc is None:
            for c in acting:
                if c.start < t < c.t_end:  # c.may_act(t)
                    tt += c.torque(plant, pdata, t, q)[0]
        elif tc is not False:
            tt += tc
        return aba(plant, pdata, q, v, tt)

    def rk4(t, q, v, tau, nsub, tc0=None):
        h = dt / nsub
        h2, h6, hh6 = h / 2, h / 6, h * h / 6
        # stage times stay within [t, t + dt]: a margin of dt either side is safe
        acting = [c for c in contacts if c.start < t + 2 * dt and c.t_end > t - dt] if contacts else ()
        for s_ in range(nsub):
            ts = t + s_ * h
            a1 = accel(ts, q, v, tau, acting, tc0 if s_ == 0 else None)
            v2 = axpy(a1, v.copy(), nv, h2)  # v + h/2 a1
            a2 = accel(ts + h2, axpy(v, q.copy(), nv, h2), v2, tau, acting, None)  # q + h/2 v
            v3 = axpy(a2, v.copy(), nv, h2)  # v + h/2 a2
            a3 = accel(ts + h2, axpy(v2, q.copy(), nv, h2), v3, tau, acting, None)  # q + h/2 v2
            v4 = axpy(a3, v.copy(), nv, h)  # v + h a3
            a4 = accel(ts + h, axpy(v3, q.copy(), nv, h), v4, tau, acting, None)  # q + h v3
            # q + h v + h^2/6 (a1 + a2 + a3);  v + h/6 ((a1 + a4) + 2 (a2 + a3))
            q = axpy(a1 + a2 + a3, axpy(v, q.copy(), nv, h), nv, hh6)
            v = axpy(axpy(a2 + a3, a1 + a4, nv, 2.0), v.copy(), nv, h6)
        return q, v

    return rk4


# ---------------------------------------------------------------------------
# the worker: plain data in, plain data out (runs in a process pool)

_ROBOTS: dict = {}


def _robot(path: str, ee_frame: str) -> Robot:
    from robocheck.analyses.arm6r.robot import load_robot

    key = (path, ee_frame)
    if key not in _ROBOTS:
        _ROBOTS[key] = load_robot(path or None, ee_frame or None)
    return _ROBOTS[key]


def run_job(job: dict) -> dict:
    """Simulate one job and audit it; picklable in and out.

    ``job`` holds ``spec`` (a validated episode), ``robot`` and ``ee_frame``
    (file and frame; empty for the built-in arm), ``control_rate``,
    ``substeps``, ``seed`` and optional ``ideal_sensors``, ``euler_shadow``,
    ``duration``, ``probe_every``, ``audit`` (run the audits, default True) and
    ``figure`` (also draw the episode's figure, as SVG text).  Returns
    ``{"job": ..., "trace": arrays, "audit": ..., "metrics": ...}`` or, if the
    simulation diverged, ``{"job": ..., "error": text}``.
    """
    from robocheck.analyses.arm6r.audit import audit_episode, episode_metrics, residual_audit

    robot = _robot(job.get("robot", ""), job.get("ee_frame", ""))
    spec = job["spec"]
    try:
        trace = simulate(robot, spec, control_rate=job["control_rate"], substeps=job["substeps"],
                         seed=job["seed"], ideal_sensors=job.get("ideal_sensors", False),
                         duration=job.get("duration"), euler_shadow=job.get("euler_shadow", False),
                         probe_every=job.get("probe_every", 0))
    except (FloatingPointError, np.linalg.LinAlgError) as exc:
        return {"job": {k: v for k, v in job.items() if k != "spec"}, "name": spec["name"],
                "error": str(exc)}
    out = {"job": {k: v for k, v in job.items() if k != "spec"}, "name": spec["name"],
           "trace": trace}
    if job.get("audit", True):
        resid = residual_audit(trace, spec)  # a loop over every sample: once
        out["audit"] = audit_episode(trace, spec, resid)
        out["metrics"] = episode_metrics(trace, spec)
        out["r_ref"] = resid["r_ref"]
        if job.get("figure", False):
            from robocheck.analyses.arm6r.figures import episode_svg

            out["figure_svg"] = episode_svg(spec, trace, out["r_ref"])
    return out
