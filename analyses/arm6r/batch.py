"""Lockstep batching: N episodes simulated at once, the NumPy glue over (N, 6) arrays.

The per-episode simulator (:mod:`.simulator`) is the reference; this module
runs the same episodes in lockstep -- one control period of every episode,
then the next -- so the arithmetic between the Pinocchio calls (sensors,
observer, task error, law A, the RK4 stages, friction) is done once per
period on ``(N, 6)`` arrays instead of N times on 6-vectors.  Pinocchio is
called per episode (each episode has its own controller model: the mass
mismatch) through the same public kernels the simulator uses; the plant's
ABA optionally goes through ``pin.abaInParallel`` over a ``ModelPool`` (the
true model is the same for every episode; ``aba="pool"``, which rounds
differently from ``pin.aba`` in the last bits).

What is batched and what falls back, per period and per episode:

* state A (law 11) is batched; an episode in B or C (a mask) gets its law
  from the episode's :class:`.control.Controller` one at a time, so the
  state machine (:func:`.statemachine.next_state`) and every threshold of the
  episode act exactly as in the reference;
* RK4 with one step per period is batched; an episode whose fast contact
  (a pulse or ramp shorter than ``4 dt``) asks for sub-steps is integrated by
  the plant's own integrator (:meth:`.plant.Plant.integrator`) for that period;
* contact torques are Pinocchio Jacobians per episode, only where a contact
  may act.

Not recorded (the reference's audit extras): the shadow residuals, the
null-space acceleration in B, the stop time, the integration probe, the
singularity watch.  A test runs the same episodes both ways and holds the
traces equal to 1e-9.

Examples
--------
>>> from robocheck.analyses.arm6r.episodes import parse_episode
>>> from robocheck.analyses.arm6r.robot import load_robot
>>> ep = parse_episode({"thresholds": {"r_low": 1, "r_mild": 2, "r_severe": 6},
...                     "expected_states": ["A"], "duration": 0.01}, "demo")
>>> out = simulate_batch(load_robot(), [ep, ep], seeds=[0, 1])
>>> [o.name for o in out], out[0].norm_r.shape
(['demo', 'demo'], (11,))
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from robocheck.analyses.arm6r import control as ctl
from robocheck.analyses.arm6r.contact import contact_torque
from robocheck.analyses.arm6r.plant import Plant
from robocheck.analyses.arm6r.robot import Robot, crba_fills_both_triangles, scaled_model, symmetrised
from robocheck.analyses.arm6r.sensors import Sensors
from robocheck.analyses.arm6r.statemachine import next_state
from robocheck.analyses.arm6r.task import task_terms
from robocheck.analyses.arm6r.trace import Transition

_PI = math.pi


@dataclass
class BatchTrace:
    """One episode of a batch: ``t`` (n,) [s], ``state`` (n,) codes 0/1/2, ``norm_r`` (n,)
    [N m], ``force`` (n,) [N], ``r``, ``q``, ``qdot``, ``tau`` (n, 6); ``error`` non-empty
    if the episode diverged (its arrays then stop being meaningful at that time)."""

    name: str
    t: np.ndarray = field(repr=False)
    state: np.ndarray = field(repr=False)
    norm_r: np.ndarray = field(repr=False)
    force: np.ndarray = field(repr=False)
    r: np.ndarray = field(repr=False)
    q: np.ndarray = field(repr=False)
    qdot: np.ndarray = field(repr=False)
    tau: np.ndarray = field(repr=False)
    transitions: tuple = ()
    error: str = ""


class _Episodes:
    """The per-episode constants of a batch, stacked: plants, controller models, gains,
    friction, sensors, desired motion."""

    def __init__(self, robot, episodes, seeds, dt: float, n: int, times):
        N = len(episodes)
        self.episodes, self.N = list(episodes), N
        self.plants = [Plant.for_episode(robot, ep) for ep in episodes]
        self.pdata = [p.workspace() for p in self.plants]
        self.contacts = [p.contacts(ep.contacts) for p, ep in zip(self.plants, episodes)]
        self.rk4 = [p.integrator(d, c, dt) for p, d, c in zip(self.plants, self.pdata, self.contacts)]
        self.cmodels = [scaled_model(robot.model, ep.mismatch.mass_scale) for ep in episodes]
        self.crobots = [Robot(m, robot.path, robot.ee_frame, robot.ee_id, robot.links)
                        for m in self.cmodels]
        self.cdata = [m.createData() for m in self.cmodels]
        self.ctl = [(m, d, r.ee_id) for m, d, r in zip(self.cmodels, self.cdata, self.crobots)]
        self.with_contacts = np.array([bool(c) for c in self.contacts])
        self.controllers = [ctl.controller_for(ep.control) for ep in episodes]
        self.kp = np.array([c.kp for c in self.controllers])
        self.kd = np.array([c.kd for c in self.controllers])
        cf = [ep.friction.scaled(ep.mismatch.friction_scale).vectors() for ep in episodes]
        self.cfv, self.cfc, self.cinv = (np.array([f[i] for f in cf]) for i in range(3))
        pf = [p.friction.vectors() for p in self.plants]
        self.fv, self.fc, self.inv_vs = (np.array([f[i] for f in pf]) for i in range(3))
        K = np.array([ep.control.observer_gain for ep in episodes], float)
        self.K, self.Kd = K, K / (1.0 + K * (dt / 2))
        self.sensors = [Sensors(ep.sensors, dt, n, seed) for ep, seed in zip(episodes, seeds)]
        self.r_mild = np.array([ep.thresholds.r_mild for ep in episodes])
        self._desired(times, dt)

    def _desired(self, times, dt):
        """``x_d, xdot_d, xddot_d`` (N, n, 6) and the start ``q0``, ``qdot0`` (N, 6)."""
        xd, xdd, xddd, q0, v0 = [], [], [], [], []
        for ep, rob, data in zip(self.episodes, self.crobots, self.cdata):
            q = np.asarray(ep.initial_q, float).copy()
            x0, J0, _, _ = task_terms(rob, data, q, np.zeros(6))
            tr = ep.trajectory
            traj = ctl.Trajectory(x0, np.asarray(tr.amplitude, float), float(tr.frequency), tr.mode)
            a, b, c = traj.sampled(times)
            xd.append(a), xdd.append(b), xddd.append(c), q0.append(q)
            v0.append(ctl.solve(J0, traj.at(0.0)[1]) if traj.mode == "moving" else np.zeros(6))
        self.xd, self.xd_dot, self.xd_ddot = np.array(xd), np.array(xdd), np.array(xddd)
        self.q0, self.v0 = np.array(q0), np.array(v0)

    def sensor_arrays(self, dt):
        """Noise (N, n, 6), resolution, 1 / resolution, quantised mask, c_new, c_old (N, 6)."""
        s = self.sensors
        rows = max((x.noise.shape[0] for x in s if x.noise is not None), default=1)
        noise = np.array([x.noise if x.noise is not None else np.zeros((rows, 6)) for x in s])
        res = np.array([[x.resolution] * 6 for x in s])
        inv = np.where(res > 0, 1.0 / np.where(res > 0, res, 1.0), 0.0)
        alpha = np.array([[x.alpha] * 6 for x in s])
        return noise, res, inv, res > 0, alpha * 0.5 / dt, 1.0 - alpha


def _encoder(q, k, noise, res, inv, quant):
    """The encoders of every episode (:meth:`.sensors.Sensors.encoder`, batched)."""
    qm = np.where(quant, np.rint(q * inv) * res, q)
    return qm + noise[:, min(k, noise.shape[1] - 1)]


def _wrap(e):
    """:func:`.control.task_error`'s wrapping of the orientation rows, batched (in place)."""
    o = e[:, 3:]
    bad = ~((-_PI < o) & (o <= _PI))
    if bad.any():
        o[bad] = (o[bad] + _PI) % (2 * _PI) - _PI
    return e


def _model_terms(E, alive, qm, vm):
    """``M`` (N, 6, 6), ``C``, ``g`` (N, 6) of each controller model at the measured state, and
    the raw task kinematics (placement (N, 4, 4), frame Jacobian (N, 6, 6), classical
    acceleration (N, 6)) for :func:`task_terms_batch`: every Pinocchio call of the controller
    side, in the reference's order, in one loop over the episodes."""
    N = E.N
    M, C, g = np.zeros((N, 6, 6)), np.zeros((N, 6, 6)), np.zeros((N, 6))
    H, J, acc = np.tile(np.eye(4), (N, 1, 1)), np.tile(np.eye(6), (N, 1, 1)), np.zeros((N, 6))
    full = crba_fills_both_triangles(E.cmodels[0])
    crba, cor, grav, fk, jac = (pin.crba, pin.computeCoriolisMatrix, pin.computeGeneralizedGravity,
                                pin.forwardKinematics, pin.computeJointJacobians)
    place, fjac, facc = pin.updateFramePlacement, pin.getFrameJacobian, pin.getFrameClassicalAcceleration
    for i in np.nonzero(alive)[0].tolist():
        m, d, fid = E.ctl[i]
        q, v = qm[i], vm[i]
        Mi = crba(m, d, q)
        M[i] = Mi if full else symmetrised(Mi)
        C[i] = cor(m, d, q, v)
        g[i] = grav(m, d, q)
        fk(m, d, q, v, _ZERO6)
        jac(m, d)
        H[i] = place(m, d, fid).homogeneous
        J[i] = fjac(m, d, fid, _LWA)
        acc[i] = facc(m, d, fid, _LWA).vector
    return M, C, g, (H, J, acc)


_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
_ZERO6 = np.zeros(6)


def task_terms_batch(E, alive, qm, vm, raw=None):
    """:func:`.task.task_terms` of every episode: ``x`` (N, 6), ``J`` (N, 6, 6), ``Jdot qdot``,
    ``xdot`` (N, 6).  Pinocchio's kinematics per episode (``raw`` from :func:`_model_terms`,
    else computed here), the ZYX-angle algebra batched (the same formulas, on arrays; a test
    holds it to task_terms)."""
    if raw is None:
        raw = _model_terms(E, alive, qm, vm)[3]
    H, J, acc = raw
    N = E.N
    r00, r10, r20, r21, r22 = H[:, 0, 0], H[:, 1, 0], H[:, 2, 0], H[:, 2, 1], H[:, 2, 2]
    yaw = np.arctan2(r10, r00)
    pitch = np.arctan2(-r20, np.hypot(r00, r10))
    roll = np.arctan2(r21, r22)
    ca, sa, cb, sb = np.cos(yaw), np.sin(yaw), np.cos(pitch), np.sin(pitch)
    k = 1.0 / cb
    zero, one = np.zeros(N), np.ones(N)
    Tinv = np.stack([ca * sb * k, sa * sb * k, one, -sa, ca, zero, ca * k, sa * k, zero],
                    axis=1).reshape(N, 3, 3)
    J[:, 3:] = np.einsum("nij,njk->nik", Tinv, J[:, 3:])
    xdot = np.einsum("nij,nj->ni", J, vm)
    da, db, dc = xdot[:, 3], xdot[:, 4], xdot[:, 5]
    w0 = acc[:, 3] - (-ca * da * db + (-sa * cb * da - ca * sb * db) * dc)
    w1 = acc[:, 4] - (-sa * da * db + (ca * cb * da - sa * sb * db) * dc)
    w2 = acc[:, 5] + cb * db * dc
    u = (ca * w0 + sa * w1) * k
    jdqd = np.column_stack([acc[:, 0], acc[:, 1], acc[:, 2], u * sb + w2, -sa * w0 + ca * w1, u])
    x = np.column_stack([H[:, 0, 3], H[:, 1, 3], H[:, 2, 3], yaw, pitch, roll])
    return x, J, jdqd, xdot


def _solve_batch(J, a):
    """``J^-1 a`` for each episode, (N, 6); None where singular."""
    try:
        return np.linalg.solve(J, a[..., None])[..., 0]
    except np.linalg.LinAlgError:
        return None


def simulate_batch(robot, episodes, seeds, *, control_rate: float = 1000.0, substeps: int = 1,
                   aba: str = "loop") -> list[BatchTrace]:
    """Run ``episodes`` (all of one duration) in lockstep; one :class:`BatchTrace` each.

    ``robot`` the arm (:func:`.robot.load_robot`); ``seeds`` the sensor-noise seed of each
    episode; ``aba`` ``"loop"`` (``pin.aba`` per episode, as the reference) or ``"pool"``
    (``pin.abaInParallel`` on one thread).  A diverged episode gets ``error`` and is left
    out of the remaining periods; the others go on.
    """
    episodes = list(episodes)
    durations = {ep.duration for ep in episodes}
    if len(durations) != 1:
        raise ValueError(f"a batch runs episodes of one duration, got {sorted(durations)}")
    dt = 1.0 / control_rate
    n = int(round(durations.pop() * control_rate)) + 1
    times = np.arange(n) * dt
    E = _Episodes(robot, episodes, seeds, dt, n, times)
    loop = _Lockstep(E, dt, n, substeps, aba)
    loop.run(times)
    return loop.traces(times)


class _Lockstep:
    """The state of a batch between periods, and one period of every episode."""

    def __init__(self, E, dt, n, substeps, aba):
        N = E.N
        self.E, self.dt, self.n, self.substeps = E, dt, n, substeps
        self.pool = pin.ModelPool(E.plants[0].model, 1) if aba == "pool" else None
        self.q, self.v = E.q0.copy(), E.v0.copy()
        self.alive = np.ones(N, bool)
        self.errors = [""] * N
        self.states = ["A"] * N
        self.state_code = np.zeros(N, np.int8)
        self.transitions = [[] for _ in range(N)]
        self.rec = {key: np.zeros((N, n, 6)) for key in ("r", "q", "qdot", "tau")}
        self.norm = np.zeros((N, n))
        self.codes = np.zeros((N, n), np.int8)
        self.force = np.zeros((N, n))
        self.sens = E.sensor_arrays(dt)
        noise, res, inv, quant, _, _ = self.sens
        qm2 = _encoder(self.q - 2 * dt * self.v, 0, noise, res, inv, quant)
        self.qm1 = _encoder(self.q - dt * self.v, 0, noise, res, inv, quant)
        self.d_prev, self.vf = self.qm1 - qm2, self.v.copy()
        self.fast = [[(c, min(64, max(substeps, math.ceil(4 * dt / c.time_scale()))))
                      for c in cs if c.time_scale() < 4 * dt] for cs in E.contacts]
        self.springs = [[c for c in cs if c.profile == "spring"] for cs in E.contacts]

    def read(self, k):
        """The measured ``(q_m, qdot_m)`` of every episode (:class:`.sensors.Sensors`, batched)."""
        noise, res, inv, quant, c_new, c_old = self.sens
        qm = _encoder(self.q, k, noise, res, inv, quant)
        d = qm - self.qm1
        self.vf = c_old * self.vf + c_new * (3.0 * d - self.d_prev)
        self.d_prev, self.qm1 = d, qm
        return qm, self.vf

    def observe(self, k, M, C, g, vm):
        """The residual ``r_k`` (N, 6) of eq. (9), trapezoidal (:class:`.observer.ResidualObserver`)."""
        E, dt = self.E, self.dt
        tf = E.cfv * vm + E.cfc * np.tanh(vm * E.cinv)
        mom = np.einsum("nij,nj->ni", M, vm)
        beta = np.einsum("ni,nij->nj", vm, C) - g - tf
        if k == 0:
            self.p0, self.S, self.beta = mom.copy(), np.zeros_like(mom), beta
            self.r = E.K * (mom - self.p0)
        else:
            S = (self.S + dt * self.tau_prev) + (dt / 2) * (self.beta + beta + self.r)
            self.r = E.Kd * (mom - self.p0 - S)
            self.S = S + (dt / 2) * self.r
            self.beta = beta
        return self.r, tf

    def control(self, k, t, qm, vm):
        """The torque of every episode at sample ``k``: law A batched, B and C per episode."""
        E = self.E
        M, C, g, raw = _model_terms(E, self.alive, qm, vm)
        r, tf = self.observe(k, M, C, g, vm)
        nr = np.sqrt(np.einsum("ni,ni->n", r, r))
        # the state machine where it may move: out of A only from r_mild up (r_mild < r_severe)
        for i in np.nonzero(self.alive & ((self.state_code != 0) | (nr >= E.r_mild)))[0]:
            ep, old = E.episodes[i], self.states[i]
            new, cond = next_state(old, float(nr[i]), ep.thresholds, ep.b_to_a)
            if new != old:
                self.transitions[i].append(Transition(k, float(t), old, new, float(nr[i]), cond))
                self.states[i], self.state_code[i] = new, "ABC".index(new)
        X, J, jd, xdot = task_terms_batch(E, self.alive, qm, vm, raw)
        e = _wrap(E.xd[:, k] - X)
        edot = E.xd_dot[:, k] - xdot
        nvec = np.einsum("nij,nj->ni", C, vm) + g
        a = E.xd_ddot[:, k] + E.kd * edot + E.kp * e - jd
        y = _solve_batch(J, a)
        if y is None:
            y = np.zeros_like(a)
            for i in np.nonzero(self.alive)[0]:
                try:
                    y[i] = ctl.solve(J[i], a[i])
                except np.linalg.LinAlgError as exc:
                    self._kill(i, f"episode {E.episodes[i].name}: {exc}")
        tau = np.einsum("nij,nj->ni", M, y) + nvec + tf
        for i in np.nonzero(self.alive & (self.state_code != 0))[0]:
            if self.states[i] == "B":
                c = E.controllers[i]
                tau[i] = c.law_b(M[i], nvec[i], tf[i], J[i, :3], jd[i, :3], e[i, :3], edot[i, :3],
                                 E.xd_ddot[i, k, :3], r[i], M[i].dot(vm[i])).tau
            else:
                tau[i] = E.controllers[i].law_c(g[i], r[i], vm[i], M[i])
        self.codes[:, k] = self.state_code
        self.norm[:, k] = nr
        self.rec["r"][:, k], self.rec["tau"][:, k] = r, tau
        self.tau_prev = tau
        return tau

    def _kill(self, i, message):
        self.alive[i] = False
        self.errors[i] = self.errors[i] or message
        self.q[i], self.v[i] = self.E.q0[i], np.zeros(6)

    def run(self, times):
        """Every period of every episode (see the module docstring)."""
        E, dt = self.E, self.dt
        for k, t in enumerate(times.tolist()):
            for i, springs in enumerate(self.springs):
                for c in springs:
                    if c.wall is None and t >= c.start:
                        c.arm_spring(E.plants[i].model, E.pdata[i], self.q[i])
            qm, vm = self.read(k)
            tau = self.control(k, t, qm, vm)
            tc = np.zeros((E.N, 6))
            has = np.zeros(E.N, bool)
            for i in np.nonzero(self.alive)[0]:
                if E.contacts[i]:
                    tci, fmag = contact_torque(E.contacts[i], E.plants[i].model, E.pdata[i], t, self.q[i])
                    self.force[i, k] = fmag
                    if tci is not None:
                        tc[i], has[i] = tci, True
            self.rec["q"][:, k], self.rec["qdot"][:, k] = self.q, self.v
            if k == self.n - 1:
                break
            self.step_plant(t, tau, tc, has)
            bad = self.alive & ~np.isfinite(np.einsum("ni,ni->n", self.v, self.v))
            for i in np.nonzero(bad)[0]:
                self._kill(i, f"episode {E.episodes[i].name}: the simulation diverged at t = {t:.4f} s")

    def step_plant(self, t, tau, tc, has):
        """One period of the true plants: batched RK4 (one step), sub-stepped ones per episode."""
        E, dt = self.E, self.dt
        nsub = np.full(E.N, self.substeps)
        for i, fast in enumerate(self.fast):
            for c, nf in fast:
                if c.start - dt < t < c.t_end:
                    nsub[i] = max(nsub[i], nf)
        single = self.alive & (nsub == 1)
        for i in np.nonzero(self.alive & ~single)[0]:
            self.q[i], self.v[i] = E.rk4[i](t, self.q[i], self.v[i], tau[i], int(nsub[i]),
                                            tc[i] if has[i] else False)
        if single.any():
            self.q, self.v = _rk4_batch(self, t, tau, tc, has, single)

    def traces(self, times):
        E = self.E
        return [BatchTrace(ep.name, times, self.codes[i], self.norm[i], self.force[i],
                           self.rec["r"][i], self.rec["q"][i], self.rec["qdot"][i], self.rec["tau"][i],
                           tuple(self.transitions[i]), self.errors[i])
                for i, ep in enumerate(E.episodes)]


def _accel(L, t, q, v, tau, rows, tc=None):
    """``qdd`` of the plants ``rows`` (index array) at ``(t, q, v)`` (N, 6): friction batched,
    contacts per episode (``tc``: known contact torques, (N, 6), or None: evaluate them)."""
    E = L.E
    tt = tau - E.fv * v
    tt -= E.fc * np.tanh(v * E.inv_vs)
    if tc is not None:
        tt += tc
    else:
        for i in rows[E.with_contacts[rows]].tolist():
            for c in E.contacts[i]:
                if c.start < t < c.t_end:
                    tt[i] += c.torque(E.plants[i].model, E.pdata[i], t, q[i])[0]
    if L.pool is not None:
        if len(rows) == E.N:  # (N, 6) C-ordered: its transpose is the (6, N) Fortran array pin wants
            f = np.asfortranarray  # a no-op on the transpose of a C-ordered array
            return pin.abaInParallel(1, L.pool, f(q.T), f(v.T), f(tt.T)).T
        out = np.zeros_like(q)
        out[rows] = pin.abaInParallel(1, L.pool, np.asfortranarray(q[rows].T),
                                      np.asfortranarray(v[rows].T), np.asfortranarray(tt[rows].T)).T
        return out
    out = np.zeros_like(q)
    for i in rows.tolist():
        out[i] = pin.aba(E.plants[i].model, E.pdata[i], q[i], v[i], tt[i])
    return out


def _rk4_batch(L, t, tau, tc, has, mask):
    """One classical RK4 step over the period for the episodes of ``mask`` (as
    :func:`.plant.plant_rk4` with one step); the others keep their state."""
    h = L.dt
    h2, h6, hh6 = h / 2, h / 6, h * h / 6
    rows = np.nonzero(mask)[0]
    q, v = L.q, L.v
    a1 = _accel(L, t, q, v, tau, rows, np.where(has[:, None], tc, 0.0))
    v2 = v + h2 * a1
    a2 = _accel(L, t + h2, q + h2 * v, v2, tau, rows)
    v3 = v + h2 * a2
    a3 = _accel(L, t + h2, q + h2 * v2, v3, tau, rows)
    v4 = v + h * a3
    a4 = _accel(L, t + h, q + h * v3, v4, tau, rows)
    qn = (q + h * v) + hh6 * (a1 + a2 + a3)
    vn = v + h6 * ((a1 + a4) + 2.0 * (a2 + a3))
    m = mask[:, None]
    return np.where(m, qn, q), np.where(m, vn, v)
