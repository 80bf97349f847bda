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

* the state machine is batched (the rules of :func:`.statemachine.next_state`
  on arrays of thresholds; ``next_state`` itself is asked only where a state
  changes, for the condition it records);
* laws A, B and C (eqs. 11-13) are batched over masks of the episodes in each
  state: law B's ``M^-1`` and ``Lambda`` by NumPy's ``inv`` on stacks (LAPACK's
  ``gesv`` on the identity, as the reference's ``solve(M, I)``),
  the products by ``matmul`` / ``einsum``, with the gains of each episode's
  :class:`.control.ToolController` or :class:`.control.PrintedController`
  as arrays; an episode with another controller gets its law from it, one at a
  time;
* RK4 with one step per period is batched; the episodes whose fast contact
  (a pulse or ramp shorter than ``4 dt``) asks for sub-steps (or all, with
  ``substeps > 1``) are integrated by ``nsub`` RK4 steps for that period,
  batched per ``nsub`` (the scheme of :func:`.plant.plant_rk4`, NumPy's
  arithmetic instead of its ``daxpy``: the same values to rounding);
* contact torques are Pinocchio Jacobians per contact, only where a contact
  may act (``J_c^T F`` as the reference computes it); the force of a ramp or a
  pulse depends on the time only and is tabulated once per run for the
  samples and RK4 stage times.

Pinocchio per episode and period: ``crba``, ``computeCoriolisMatrix`` (which
also leaves the joint placements, Jacobians and their time variation in the
workspace: no kinematics pass follows it), ``computeGeneralizedGravity``, the
end effector's placement, frame Jacobian and its time variation (not for an
episode in C: C is final and its law needs ``M``, ``C``, ``g`` only); the
plant's four ABA of RK4 go through ``pin.abaInParallel`` over a ``ModelPool``
with ``aba="pool"``.  An episode without mass mismatch runs its controller on
its plant's model (the contact-site frames change no dynamics) and the two
share one workspace.

Episodes of different durations share a batch: it runs as long as the longest,
and each episode leaves it after its own last sample (a run is causal).  A
small batch pays the NumPy glue of a period for few episodes (at N = 2 it is
slower than :func:`.simulator.simulate`; ``benchmarks/bench_threshold_roc.py``
has the rows): put many runs in one batch.

Recorded on request (``record``): every per-sample array of the reference's trace
(:data:`RECORDS`), the period means of the contact torque with ``tau_c``; the task error
``e`` in C too (then the end effector's pose is computed in C, nothing else of the task).
:func:`to_trace` makes a :class:`BatchTrace` the reference's :class:`.trace.Trace` of an
unaudited run (``watch_every=0, null_space_audit=False, probe_every=0,
euler_shadow=False``): the shadow residual without ``p(0)`` in closed form, the stop time
replayed (:func:`.simulator.stop_time`).  What the audits read besides the samples -- the
integration probe, the singularity watch's singular values, the null-space acceleration
in B (from the records of :data:`AUDIT_RECORDS`) -- :func:`.simulator.audited` adds after
the run, the reference's own function.  Not available: the forward-Euler shadow.  Tests
run the same episodes both ways and hold the traces (and the audits' inputs) equal to 1e-9.

Episodes may sense ideally (``ideal_sensors``) and bring their own controller
(``controllers``): a law that is not :class:`.control.ToolController`'s or
:class:`.control.PrintedController`'s is that controller's, called per episode.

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
from robocheck.analyses.arm6r.plant import Plant
from robocheck.analyses.arm6r.robot import Robot, crba_fills_both_triangles, scaled_model, symmetrised
from robocheck.analyses.arm6r.sensors import Sensors
# RECORDS: the records simulate_batch can keep per sample, each (n, 6): the reference's
from robocheck.analyses.arm6r.simulator import MEAN_POINTS, RECORDS, _period_mean_torque
from robocheck.analyses.arm6r.friction import friction_torque, net_torque
from robocheck.analyses.arm6r.observer import observer_inputs_batch, observer_step_batch
from robocheck.analyses.arm6r.statemachine import next_state, table
from robocheck.analyses.exams.method import keep_band
from robocheck.analyses.arm6r.task import task_terms
from robocheck.analyses.arm6r.trace import Transition

#: the records besides a Trace's that simulate_batch can keep for the audits, each (n, 6)
AUDIT_RECORDS = ("q_m", "tau_null")

# NumPy's public einsum (no private module): at N = 32 its wrapper costs no more than the
# kernel it calls (5.8 against 5.7 us a product, measured), and it is the same kernel
_einsum = np.einsum

_PI = math.pi
_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
_ZERO6 = np.zeros(6)
_EYE6 = np.eye(6)
_EYE3 = np.eye(3)
_ZEROS66 = np.zeros((6, 6))


@dataclass
class BatchTrace:
    """One episode of a batch: ``t`` (n,) [s], ``state`` (n,) codes 0/1/2, ``norm_r`` (n,)
    [N m], ``force`` (n,) [N], ``p0`` (6,) the observer's measured initial momentum
    [N m s]; the records of :data:`RECORDS` (n, 6), each None when not recorded:
    ``r``, ``tau_c`` (the true contact torque at ``(t_k, q_k)``, 0 where none acts),
    ``q``, ``qdot``, ``qdot_m`` (the measured velocity), ``e`` (the task error, in every
    state), ``tau``; with ``tau_c``, ``tau_c_mean`` (n, 6) (the reference's period means);
    with ``e``, ``pitch`` (n,) (the ZYX pitch of the measured pose, the reference's
    ``watch["pitch"]``); ``error`` non-empty if the episode diverged (its arrays then
    stop being meaningful at that time).  :func:`to_trace` makes it the reference's
    :class:`.trace.Trace`."""

    name: str
    t: np.ndarray = field(repr=False)
    state: np.ndarray = field(repr=False)
    norm_r: np.ndarray = field(repr=False)
    force: np.ndarray = field(repr=False)
    r: np.ndarray | None = field(repr=False)
    q: np.ndarray | None = field(repr=False)
    qdot: np.ndarray | None = field(repr=False)
    tau: np.ndarray | None = field(repr=False)
    transitions: tuple = ()
    error: str = ""
    tau_c: np.ndarray | None = field(default=None, repr=False)
    qdot_m: np.ndarray | None = field(default=None, repr=False)
    e: np.ndarray | None = field(default=None, repr=False)
    p0: np.ndarray | None = field(default=None, repr=False)
    tau_c_mean: np.ndarray | None = field(default=None, repr=False)
    pitch: np.ndarray | None = field(default=None, repr=False)
    #: with the records of :data:`AUDIT_RECORDS`: the measured configuration (every
    #: sample) and law B's null-space torque ``N^T tau_0`` (the samples in B, else 0),
    #: what the null-space audit reads (:func:`.simulator.audited`)
    q_m: np.ndarray | None = field(default=None, repr=False)
    tau_null: np.ndarray | None = field(default=None, repr=False)


class _Episodes:
    """The per-episode constants of a batch, stacked: plants, controller models, gains,
    friction, sensors, thresholds, desired motion."""

    def __init__(self, robot, episodes, seeds, dt: float, n: int, times, ideal=None,
                 controllers=None, lengths=None):
        N = len(episodes)
        # the samples of each episode (``n``, the longest, for all by default)
        self.n_of = [n] * N if lengths is None else [int(x) for x in lengths]
        self.episodes, self.N = list(episodes), N
        # one plant per true friction and set of contact sites (a plant is only read; each
        # episode has its own workspace and contact state)
        plants: dict = {}
        self.plants = [plants.get(key) or plants.setdefault(key, Plant.for_episode(robot, ep))
                       for ep, key in ((ep, (ep.friction, tuple((c.link, tuple(c.point))
                                                                for c in ep.contacts)))
                                       for ep in episodes)]
        self.contacts = [p.contacts(ep.contacts) for p, ep in zip(self.plants, episodes)]
        self.dt = dt
        # the controller's model: the episode's plant's where the masses are the true ones
        # (its contact-site frames change no dynamics: the same bits), then the plant and the
        # controller share one workspace -- the controller's calls, the contact Jacobians and
        # RK4 run one after the other in a period, and each call fills what it reads --
        # else one scaled model per mass mismatch with its own workspace (a model is only read)
        models: dict = {}
        self.cmodels, self.cdata, self.pdata = [], [], []
        for ep, plant in zip(episodes, self.plants):
            scale = float(ep.mismatch.mass_scale)
            pdata = plant.workspace()
            if scale == 1.0:
                self.cmodels.append(plant.model)
                self.cdata.append(pdata)
            else:
                if scale not in models:
                    models[scale] = scaled_model(robot.model, scale)
                self.cmodels.append(models[scale])
                self.cdata.append(models[scale].createData())
            self.pdata.append(pdata)
        self.crobots = [Robot(m, robot.path, robot.ee_frame, robot.ee_id, robot.links)
                        for m in self.cmodels]
        self.ctl = [(m, d, r.ee_id) for m, d, r in zip(self.cmodels, self.cdata, self.crobots)]
        # views of what Pinocchio leaves in each controller workspace: M, C, g, the end
        # effector's rotation and position (live: the workspace's own memory)
        placements = [d.oMf[fid] for _, d, fid in self.ctl]
        self.views = ([d.M for d in self.cdata], [d.C for d in self.cdata],
                      [d.g for d in self.cdata], [x.rotation for x in placements],
                      [x.translation for x in placements])
        self.with_contacts = np.array([bool(c) for c in self.contacts])
        controllers = [None] * N if controllers is None else list(controllers)
        if len(controllers) != N:
            raise ValueError(f"controllers: {len(controllers)} for {N} episodes")
        self.controllers = [ctl.controller_for(ep.control) if c is None else c
                            for ep, c in zip(episodes, controllers)]
        self._gains(self.controllers)
        cf = [ep.friction.scaled(ep.mismatch.friction_scale).vectors() for ep in episodes]
        self.cfv, self.cfc, self.cinv = (np.array([f[i] for f in cf]) for i in range(3))
        pf = [p.friction.vectors() for p in self.plants]
        self.fv, self.fc, self.inv_vs = (np.array([f[i] for f in pf]) for i in range(3))
        K = np.array([ep.control.observer_gain for ep in episodes], float)
        self.K = K
        ideal = [False] * N if ideal is None else [bool(x) for x in ideal]
        # ideal sensing reads the true q, qdot (the reference's ``ideal_sensors``)
        self.ideal = np.array(ideal, bool)
        self.sensors = [Sensors(ep.sensors, dt, m, seed, x)
                        for ep, seed, x, m in zip(episodes, seeds, ideal, self.n_of)]
        th = [ep.thresholds for ep in episodes]
        # the band of ||r|| that keeps each state, per episode (the declared rules: statemachine)
        self.keep = [{code: keep_band(rows.get(s, ())) for code, s in enumerate("ABC")}
                     for rows in (table(x, ep.b_to_a) for x, ep in zip(th, episodes))]
        self._desired(times, dt)

    def _gains(self, controllers):
        """Law A's gains (N, 6) where batched (``self.batched_a``: a controller whose
        ``law_a`` is :class:`.control.ToolController`'s), laws B and C's (positions (N, 3),
        the rest (N,)) where batched (``self.batched``: a :class:`.control.ToolController`
        whose ``law_b`` is described by its ``law_b_terms`` -- both defined by one class --
        and whose ``law_c`` is the tool's), and neutral values elsewhere (those episodes get
        their laws from their controller)."""
        tool = ctl.ToolController
        a_ok = [isinstance(c, tool) and type(c).law_a is tool.law_a for c in controllers]
        self.batched_a = np.array(a_ok, bool)
        self.kp = np.array([c.kp if o else np.zeros(6) for c, o in zip(controllers, a_ok)], float)
        self.kd = np.array([c.kd if o else np.zeros(6) for c, o in zip(controllers, a_ok)], float)
        ok = [isinstance(c, tool) and _defined_together(type(c), "law_b", "law_b_terms")
              and type(c).law_c is tool.law_c for c in controllers]
        self.batched = np.array(ok, bool)
        terms = [c.law_b_terms() if o else (0.0, 0.0, False) for c, o in zip(controllers, ok)]
        self.kp_pos = np.array([c.kp_pos if o else np.zeros(3) for c, o in zip(controllers, ok)])
        self.kd_pos = np.array([c.kd_pos if o else np.zeros(3) for c, o in zip(controllers, ok)])
        # tau_0 = k_r r - d_0 p, the null-space compensation on or off
        self.kr = np.array([[float(kr)] for kr, _, _ in terms])
        self.d0 = np.array([[float(d0)] for _, d0, _ in terms])
        self.compensate = np.array([[bool(comp)] for _, _, comp in terms])
        self.lc_gain = np.array([[c.reaction_gain if o else 0.0] for c, o in zip(controllers, ok)])
        self.damping = np.array([[c.damping if o else 0.0] for c, o in zip(controllers, ok)])
        self.damped = bool(self.damping.any())

    def _desired(self, times, dt):
        """``x_d, xdot_d, xddot_d`` (N, n, 6) and the start ``q0``, ``qdot0`` (N, 6)."""
        xd, xdd, xddd, q0, v0 = [], [], [], [], []
        made: dict = {}  # episodes of one model, start and trajectory share their samples
        for ep, rob, data in zip(self.episodes, self.crobots, self.cdata):
            q = np.asarray(ep.initial_q, float).copy()
            tr = ep.trajectory
            key = (id(rob.model), q.tobytes(), tuple(tr.amplitude), float(tr.frequency), tr.mode)
            if key not in made:
                x0, J0, _, _ = task_terms(rob, data, q, np.zeros(6))
                traj = ctl.Trajectory(x0, np.asarray(tr.amplitude, float), float(tr.frequency), tr.mode)
                made[key] = (traj.sampled(times),
                             ctl.solve(J0, traj.at(0.0)[1]) if traj.mode == "moving" else np.zeros(6))
            (a, b, c), v = made[key]
            xd.append(a), xdd.append(b), xddd.append(c), q0.append(q), v0.append(v)
        self.xd, self.xd_dot, self.xd_ddot = np.array(xd), np.array(xdd), np.array(xddd)
        self.q0, self.v0 = np.array(q0), np.array(v0)

    def sensor_arrays(self, dt):
        """Noise (n, N, 6) (None: no episode has noise), resolution, 1 / resolution,
        quantised mask (True / False when every / no episode quantises), c_new, c_old (N, 6)."""
        s = self.sensors
        rows = max((x.noise.shape[0] for x in s if x.noise is not None), default=0)
        noise = None
        if rows:
            noise = np.zeros((rows, self.N, 6))
            for i, x in enumerate(s):
                if x.noise is not None:  # (an episode shorter than the batch: its own samples)
                    noise[:len(x.noise), i] = x.noise
        res = np.array([[x.resolution] * 6 for x in s])
        inv = np.where(res > 0, 1.0 / np.where(res > 0, res, 1.0), 0.0)
        alpha = np.array([[x.alpha] * 6 for x in s])
        quant = res > 0
        quant = True if quant.all() else False if not quant.any() else quant  # (see _encoder)
        return noise, res, inv, quant, alpha * 0.5 / dt, 1.0 - alpha


def _defined_together(cls, *names) -> bool:
    """Whether one class of ``cls``'s MRO defines every attribute of ``names`` (a subclass
    that overrides one of them without the others does not count)."""
    owners = {next((k for k in cls.__mro__ if name in vars(k)), None) for name in names}
    return len(owners) == 1 and None not in owners


def _encoder(q, k, noise, res, inv, quant):
    """The encoders of every episode (:meth:`.sensors.Sensors.encoder`, batched)."""
    if quant is True:  # every episode quantises
        qm = np.rint(q * inv) * res
    elif quant is False:
        qm = q.copy()
    else:
        qm = np.where(quant, np.rint(q * inv) * res, q)
    if noise is not None:
        qm += noise[min(k, noise.shape[0] - 1)]
    return qm


def _wrap(e):
    """:func:`.control.task_error`'s wrapping of the orientation rows, batched (in place)."""
    o = e[:, 3:]
    if np.abs(o).max(initial=0.0) < _PI:  # all strictly inside: nothing to wrap (2 calls, not 5)
        return e
    bad = ~((-_PI < o) & (o <= _PI))
    if bad.any():
        o[bad] = (o[bad] + _PI) % (2 * _PI) - _PI
    return e


def _model_terms(E, alive, qm, vm, in_c=None, pose_in_c=False):
    """``M`` (N, 6, 6), ``C``, ``g`` (N, 6) of each controller model at the measured state, and
    the raw task kinematics (rotation (N, 3, 3) and position (N, 3) of the end effector, frame
    Jacobian (N, 6, 6), classical acceleration (N, 6)) for :func:`task_terms_batch`: every
    Pinocchio call of the controller side in one loop over the episodes (``alive`` a bool
    mask or None: all; the others get neutral terms, identities and zeros).  ``in_c`` (a
    list of bools, or None): the episodes in state C, whose law (eq. 13) and observer need
    ``M``, ``C``, ``g`` only -- the task kinematics are not computed for them (an identity
    Jacobian and a zero acceleration stand in), except the end effector's pose with
    ``pose_in_c`` (for the task error ``e``, which the reference records in C too).

    ``computeCoriolisMatrix`` leaves in the workspace the joint placements, the joint
    Jacobians and their time variation (as ``computeJointJacobiansTimeVariation``, the same
    bits), so no kinematics pass follows it: the frame placement, the frame Jacobian and
    its time variation ``dJ`` are read from it, and the classical acceleration at
    ``qddot = 0`` -- the velocity-product term ``Jdot qdot`` of the reference's
    ``forwardKinematics(q, qdot, 0)`` -- is ``dJ qdot`` (one batched product; a test holds
    the task terms to ``task_terms``' to 1e-12).  What Pinocchio leaves in each episode's
    workspace (``M``, ``C``, ``g``, the frame placement) is read through views of it taken
    once (:attr:`_Episodes.views`) and stacked by one ``np.array`` per term after the loop;
    the frame Jacobian and ``dJ``, which Pinocchio returns as new objects, are collected in
    lists.
    """
    full = crba_fills_both_triangles(E.cmodels[0])
    crba, cor, grav = pin.crba, pin.computeCoriolisMatrix, pin.computeGeneralizedGravity
    place, fjac, fjtv = pin.updateFramePlacement, pin.getFrameJacobian, pin.getFrameJacobianTimeVariation
    lwa = _LWA
    Js, dJs, Ms = [], [], []
    addJ, addD, addM = Js.append, dJs.append, Ms.append
    if alive is None and in_c is None and full:  # the common period: every episode, none in C
        for (m, d, fid), q, v in zip(E.ctl, qm, vm):
            crba(m, d, q)
            cor(m, d, q, v)
            grav(m, d, q)
            place(m, d, fid)
            addJ(fjac(m, d, fid, lwa))
            addD(fjtv(m, d, fid, lwa))
        ok = None
    else:
        ok = None if alive is None else alive.tolist()
        for i, ((m, d, fid), q, v) in enumerate(zip(E.ctl, qm, vm)):
            if ok is not None and not ok[i]:
                addJ(_EYE6), addD(_ZEROS66)
                if not full:
                    addM(_EYE6)
                continue
            if full:
                crba(m, d, q)
            else:
                addM(symmetrised(crba(m, d, q)))
            cor(m, d, q, v)
            grav(m, d, q)
            if in_c is not None and in_c[i]:  # C is final: no task terms from here on
                if pose_in_c:
                    place(m, d, fid)
                addJ(_EYE6), addD(_ZEROS66)
                continue
            place(m, d, fid)
            addJ(fjac(m, d, fid, lwa))
            addD(fjtv(m, d, fid, lwa))
    array, (Mv, Cv, gv, Rv, pv) = np.array, E.views
    M, C, g, R, p = array(Ms if not full else Mv), array(Cv), array(gv), array(Rv), array(pv)
    if ok is not None and not all(ok):
        dead = ~alive
        M[dead], C[dead], g[dead], R[dead], p[dead] = _EYE6, 0.0, 0.0, _EYE3, 0.0
    return M, C, g, (R, p, array(Js), _mv(array(dJs), vm))


def task_terms_batch(E, alive, qm, vm, raw=None):
    """:func:`.task.task_terms` of every episode: ``x`` (N, 6), ``J`` (N, 6, 6), ``Jdot qdot``,
    ``xdot`` (N, 6).  Pinocchio's kinematics per episode (``raw`` from :func:`_model_terms`,
    else computed here), the ZYX-angle algebra batched (the same formulas, on arrays; a test
    holds it to task_terms).  ``raw``'s Jacobian is transformed in place."""
    if raw is None:
        raw = _model_terms(E, alive, qm, vm)[3]
    R, p, J, acc = raw
    r00, r10, r20 = R[:, 0, 0], R[:, 1, 0], R[:, 2, 0]
    # x and Jdot qdot written in place (no stacking of columns afterwards)
    x, jdqd = np.empty((len(R), 6)), np.empty((len(R), 6))
    x[:, :3], jdqd[:, :3] = p, acc[:, :3]
    np.arctan2(r10, r00, out=x[:, 3])  # yaw
    np.arctan2(-r20, np.hypot(r00, r10), out=x[:, 4])  # pitch
    np.arctan2(R[:, 2, 1], R[:, 2, 2], out=x[:, 5])  # roll
    cos, sin = np.cos(x[:, 3:5]), np.sin(x[:, 3:5])  # yaw and pitch at once
    ca, cb, sa, sb = cos[:, 0], cos[:, 1], sin[:, 0], sin[:, 1]
    k = 1.0 / cb
    # T^-1 on the angular rows of J: row 5 = k (ca J3 + sa J4), row 3 = sb row 5 + J5,
    # row 4 = ca J4 - sa J3 (zyx_rate_matrix_inverse, its zeros written out)
    J3, J4, J5 = J[:, 3], J[:, 4], J[:, 5]
    ca_, sa_ = ca[:, None], sa[:, None]
    row5 = (ca * k)[:, None] * J3 + (sa * k)[:, None] * J4
    row4 = ca_ * J4 - sa_ * J3
    np.multiply(sb[:, None], row5, out=J3)
    J3 += J5
    J[:, 4], J[:, 5] = row4, row5
    xdot = _einsum("nij,nj->ni", J, vm)
    da, db, dc = xdot[:, 3], xdot[:, 4], xdot[:, 5]
    # w = alpha - Tdot phidot (zyx_rate_matrix_dot), then T^-1 w as above
    P, Q, S = da * db, cb * da, sb * db
    w0 = acc[:, 3] + ca * P + (sa * Q + ca * S) * dc
    w1 = acc[:, 4] + sa * P - (ca * Q - sa * S) * dc
    u = np.multiply(ca * w0 + sa * w1, k, out=jdqd[:, 5])
    np.add(u * sb, acc[:, 5] + cb * db * dc, out=jdqd[:, 3])
    np.subtract(ca * w1, sa * w0, out=jdqd[:, 4])
    return x, J, jdqd, xdot


def _solve_batch(J, a):
    """``J^-1 a`` for each episode, (N, 6); None where singular (or not finite).

    NumPy's own ``solve`` gufunc (LAPACK ``gesv`` per matrix, what ``np.linalg.solve``
    calls) without the wrapper's type checks and error-state set-up: a singular matrix
    gives NaN rows, told by the one sum's finiteness."""
    if _solve1 is None:
        try:
            return np.linalg.solve(J, a[..., None])[..., 0]
        except np.linalg.LinAlgError:
            return None
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        y = _solve1(J, a)
    return y if math.isfinite(y.sum()) else None


try:
    from numpy.linalg import _umath_linalg

    _solve1, _inv1 = _umath_linalg.solve1, _umath_linalg.inv
except (ImportError, AttributeError):  # (another NumPy: the public solve and inv)
    _solve1 = _inv1 = None


def _inv_or_none(A):
    """``A^-1`` of each matrix of the stack; None if one is singular (or not finite)
    (NumPy's ``inv`` gufunc without the wrapper, as :func:`_solve_batch`)."""
    if _inv1 is None:
        try:
            return np.linalg.inv(A)
        except np.linalg.LinAlgError:
            return None
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        X = _inv1(A)
    return X if math.isfinite(X.sum()) else None


def _mv(A, x):
    """``A_n x_n`` for each row, (n, i)."""
    return _einsum("nij,nj->ni", A, x)


def law_a_batch(M, nvec, tf, J, jdqd, e, edot, xd_ddot, kp, kd):
    """Eq. (11) (:func:`.control.law_a`) for a stack of episodes, (n, 6): ``M``, ``J``
    (n, 6, 6), the rest (n, 6), diagonal gains ``kp``, ``kd`` (n, 6); ``None`` if a ``J`` is
    singular."""
    y = _solve_batch(J, xd_ddot + kd * edot + kp * e - jdqd)
    return None if y is None else _mv(M, y) + nvec + tf


def law_c_batch(g, r, kr, damping_torque=None):
    """Eq. (13) (:func:`.control.law_c`) for a stack of episodes, (n, 6): ``g + K_r r``,
    ``kr`` (n, 1), minus the joint damping ``d M qdot`` (n, 6) when given."""
    tc = g + kr * r
    if damping_torque is not None:
        tc -= damping_torque
    return tc


def law_b_batch(M, nvec, tf, Jp, jpdqd, ep, epdot, pd_ddot, r, p, kp, kd, kr, d0, compensate,
                with_null: bool = False):
    """Eq. (12) (:func:`.control.law_b`) for a stack of episodes, (n, 6): ``M`` (n, 6, 6),
    ``Jp`` (n, 3, 6), ``nvec``, ``tf``, ``r``, ``p`` (n, 6), the position rows (n, 3); gains
    ``kp``, ``kd`` (n, 3), ``kr``, ``d0`` (n, 1) (``tau_0 = K_r r - d_0 p``) and
    ``compensate`` (n, 1) bool (the null-space compensation).  ``None`` if a matrix is singular.
    ``with_null``: ``(tau, N^T tau_0)``, as :class:`.control.LawB`'s ``tau`` and ``tau_null``.
    """
    # ``inv`` is LAPACK's gesv on the identity, as ``solve(M, I)``: the same bits, less glue
    Minv = _inv_or_none(M)
    if Minv is None:
        return None
    JMinv = Jp @ Minv
    JpT = np.swapaxes(Jp, 1, 2)
    Lam = _inv_or_none(JMinv @ JpT)
    if Lam is None:
        return None
    nf = nvec + tf
    a = pd_ddot + kd * epdot + kp * ep - jpdqd + _mv(JMinv, nf)
    JtL = JpT @ Lam
    tau0 = kr * r - d0 * p
    t0 = np.where(compensate, tau0 + nf, tau0)
    tau_null = t0 - _mv(JtL, _mv(JMinv, t0))
    tau = _mv(JtL, a) + tau_null
    return (tau, tau_null) if with_null else tau


def simulate_batch(robot, episodes, seeds, *, control_rate: float = 1000.0, substeps: int = 1,
                   aba: str = "loop", record=RECORDS, ideal_sensors=False, controllers=None,
                   duration=None) -> list[BatchTrace]:
    """Run ``episodes`` in lockstep; one :class:`BatchTrace` each.

    ``robot`` the arm (:func:`.robot.load_robot`); ``seeds`` the sensor-noise seed of each
    episode; ``aba`` ``"loop"`` (``pin.aba`` per episode, as the reference) or ``"pool"``
    (``pin.abaInParallel`` on one thread); ``record`` the per-sample arrays of
    :data:`RECORDS` to keep (``t``, ``state``, ``norm_r``, ``force``, ``p0`` always are);
    ``ideal_sensors`` one bool or one per episode (read the true ``q, qdot``, as
    :func:`.simulator.simulate`'s); ``controllers`` None or a list with, per episode, None
    (the one its ``control.law_b`` names) or a :class:`.control.Controller` (as
    ``simulate``'s ``controller=``); ``duration`` [s] the run length of every episode (as
    ``simulate``'s ``duration=``), or one per episode; default: each episode's own.  The
    batch runs as long as its longest episode; a shorter one leaves it after its last
    sample, and its trace is the one its own run gives (a run is causal: see
    :func:`.simulator.shorter_run`).  A diverged episode gets ``error`` and is left out of
    the remaining periods; the others go on.
    """
    from robocheck.analyses.arm6r.simulator import run_samples

    episodes = list(episodes)
    N = len(episodes)
    if duration is None:
        durations = [ep.duration for ep in episodes]
    elif isinstance(duration, (int, float)):
        durations = [float(duration)] * N
    else:
        durations = [float(x) for x in duration]
    unknown = set(record) - set(RECORDS) - set(AUDIT_RECORDS)
    if unknown:
        raise ValueError(f"record: unknown {sorted(unknown)} "
                         f"(known: {', '.join(RECORDS + AUDIT_RECORDS)})")
    if isinstance(ideal_sensors, (bool, np.bool_)):
        ideal_sensors = [bool(ideal_sensors)] * N
    if len(ideal_sensors) != N or len(seeds) != N or len(durations) != N:
        raise ValueError(f"seeds, ideal_sensors and durations: one per episode ({N})")
    dt = 1.0 / control_rate
    lengths = [run_samples(d, control_rate) for d in durations]
    n = max(lengths, default=1)
    times = np.arange(n) * dt
    E = _Episodes(robot, episodes, seeds, dt, n, times, ideal_sensors, controllers, lengths)
    loop = _Lockstep(E, dt, n, substeps, aba, tuple(record))
    loop.run(times)
    return loop.traces(times)


def to_trace(bt: BatchTrace, episode, robot, control_rate: float = 1000.0):
    """The :class:`.trace.Trace` :func:`.simulator.simulate` returns for the same run with
    ``watch_every=0, null_space_audit=False, probe_every=0, euler_shadow=False`` (``bt``
    recorded with every record of :data:`RECORDS`): the shadow residual without ``p(0)``
    from ``r``, ``K`` and ``p0``, the stop time replayed on the states and measured speeds,
    the watch's pitch only, no null-space audit (NaN), no probe, the joint limits of
    ``robot``.  A diverged episode raises
    :class:`~analyses.core.errors.SimulationDiverged` (with the batch's message), as the
    reference does."""
    from robocheck.analyses.arm6r import simulator as sim
    from robocheck.analyses.arm6r.trace import Trace
    from robocheck.analyses.core.errors import SimulationDiverged

    if bt.error:
        raise SimulationDiverged(bt.error)
    missing = [key for key in RECORDS if getattr(bt, key) is None]
    if missing:
        raise ValueError(f"to_trace needs every record; the batch did not keep {', '.join(missing)}")
    dt = 1.0 / control_rate
    n = len(bt.t)
    if n > 1 and bt.t[1] != dt:
        raise ValueError(f"the batch ran at a period of {bt.t[1]!r} s, not 1 / {control_rate!r}")
    K = np.asarray(episode.control.observer_gain, float)
    return Trace(
        name=bt.name, dt=dt, t=bt.t, state=bt.state, norm_r=bt.norm_r,
        norm_r_no_initial_momentum=sim.norm_without_initial_momentum(bt.r, K, dt, bt.p0),
        norm_r_euler=None, p0=bt.p0, force=bt.force, null_space_accel=np.full(n, np.nan),
        transitions=tuple(bt.transitions),
        t_stop=sim.stop_time(episode, bt.t, bt.state, bt.qdot_m),
        integration_error=0.0, integration_probes=0, observer_gain=K,
        limits=sim.joint_limits(robot), tau_c_mean=bt.tau_c_mean,
        watch={"k": [], "sigma_min": [], "pitch": bt.pitch},
        **{key: getattr(bt, key) for key in RECORDS})


def _smoothstep(s):
    """:func:`.contact.smoothstep` on an array (the same operations)."""
    return np.where(s <= 0.0, 0.0, np.where(s >= 1.0, 1.0, s * s * (3.0 - 2.0 * s)))


def _ramp_levels(t, start, rise, hold, fall, ripple, ripple_frequency):
    """:func:`.contact.ramp_level` at the times ``t`` (an array), the same operations."""
    u = t - start
    u1 = u - rise
    u2 = u1 - hold
    with np.errstate(divide="ignore", invalid="ignore"):
        up = _smoothstep(u / rise) if rise > 0 else np.zeros_like(u)
        down = 1.0 - _smoothstep(u2 / fall) if fall > 0 else np.zeros_like(u)
    held = 1.0 + ripple * np.sin(2 * math.pi * ripple_frequency * u1)
    return np.where(u <= 0.0, 0.0, np.where(u < rise, up, np.where(
        u1 <= hold, held, np.where(u2 < fall, down, 0.0))))


def _pulse_levels(t, start, width):
    """:func:`.contact.pulse_level` at the times ``t`` (an array), the same operations."""
    u = t - start
    with np.errstate(divide="ignore", invalid="ignore"):  # (a zero width is never inside)
        inside = np.sin(math.pi * u / width)
    return np.where((u <= 0.0) | (u >= width), 0.0, inside)


class _ContactSet:
    """Every contact of the batch, flat: which episode, its window, the plant it acts on.

    :meth:`torques` is :meth:`.contact.Contact.torque` for many contacts at once: the
    Jacobian per contact (Pinocchio), the force profile by the contact module's own
    functions, ``J_c^T F`` of all of them in one product.  The force of a ramp or a pulse
    depends on the time only: it is tabulated once for every time the batch asks (the
    samples ``t`` and the RK4 stages' ``t + dt/2``, ``t + dt``), a column per time.
    """

    def __init__(self, E, times=None, dt=None):
        self.items = [(i, c, E.plants[i].model, E.pdata[i]) for i, cs in enumerate(E.contacts)
                      for c in cs]
        K = len(self.items)
        self.episode = np.array([i for i, _, _, _ in self.items], np.int64)
        self.episodes = self.episode.tolist()
        self.start = np.array([c.start for _, c, _, _ in self.items], float)
        self.end = np.array([c.t_end for _, c, _, _ in self.items], float)
        self.F = np.array([c._F for _, c, _, _ in self.items], float).reshape(K, 3)
        self.first = float(self.start.min()) if K else math.inf
        self.last = float(self.end.max()) if K else -math.inf
        self.unique = len(set(self.episode.tolist())) == K  # at most one contact per episode
        self.J, self.level = np.zeros((K, 6, 6)), np.zeros(K)
        self.cfj = pin.computeFrameJacobian
        kinds = {"ramp": 0, "pulse": 1}
        self.rows = [(i, model, data, c.frame_id, kinds.get(c.profile, 2), c,
                      (c.start, c.rise, c.hold, c.fall, c.ripple, c.ripple_frequency)
                      if c.profile == "ramp" else (c.start, c.width))
                     for i, c, model, data in self.items]
        self.col, self.Ftab = {}, None
        self.candidates, self._acting, self._act, self._same = [], (None, []), {}, None
        self._every = (0.0, 0.0, [])
        if K and times is not None:
            asked = np.concatenate([times, times + dt / 2, times + dt])
            for x in asked.tolist():
                self.col.setdefault(x, len(self.col))
            tq = np.array(list(self.col), float)
            self.Ftab = np.zeros((len(tq), K, 3))
            for j, (_, _, _, _, kind, _, args) in enumerate(self.rows):
                if kind == 0:
                    self.Ftab[:, j] = _ramp_levels(tq, *args)[:, None] * self.F[j]
                elif kind == 1:
                    self.Ftab[:, j] = _pulse_levels(tq, *args)[:, None] * self.F[j]

    def period(self, t: float, dt: float, rows=None, version=0) -> None:
        """Narrow :meth:`acting` to the contacts whose window meets ``[t, t + dt]`` (every
        time it is asked in that period: the sample and the RK4 stages), of the
        episodes ``rows`` (a bool mask) if given, ``version`` telling a changed mask."""
        if not (self.first < t + dt and t < self.last):
            self.candidates, self._acting, self._every = [], (None, []), (0.0, 0.0, [])
            self._same = None
            return
        key = None if rows is None else version
        if (self._same is not None and key == self._same[2] and t + dt <= self._same[0]
                and t < self._same[1]):
            return  # no window has opened or closed since the set was made, the mask is the same
        started = self.start < t + dt
        cand = np.flatnonzero(started & (t < self.end))
        # the set holds while no other window opens and none of its own closes
        self._same = (float(self.start[~started].min(initial=math.inf)),
                      float(self.end[cand].min(initial=math.inf)), key)
        if rows is not None and len(cand):
            cand = cand[rows[self.episode[cand]]]
        self.candidates, self._acting = [(j, self.items[j][1]) for j in cand.tolist()], (None, [])
        # between the latest start and the earliest end of the candidates, all of them act
        cs = [c for _, c in self.candidates]
        self._every = (max((c.start for c in cs), default=0.0), min((c.t_end for c in cs), default=0.0),
                       [j for j, _ in self.candidates])

    def acting(self, t: float) -> list:
        """The contacts of the period's candidates (:meth:`period`) that may act at ``t``
        (``start < t < t_end``, :meth:`.contact.Contact.may_act`)."""
        lo, hi, every = self._every
        if lo < t < hi:
            return every
        if t != self._acting[0]:  # the RK4 stages 2 and 3 ask at the same time
            self._acting = (t, [j for j, c in self.candidates if c.start < t < c.t_end])
        return self._acting[1]

    def torques(self, t: float, q, act, tt=None, fmag=None):
        """``J_c(q)^T F`` of the contacts ``act`` at ``t``, summed per episode: added into
        ``tt`` (N, 6) if given, else returned as ``(tc (N, 6), True)``; their ``|F|`` summed
        into ``fmag`` (N,) if given."""
        cfj, lwa = self.cfj, _LWA
        col = self.col.get(t)
        key = tuple(act)
        made = self._act.get(key)
        if made is None:  # the index arrays, call arguments and forces of this set, made once
            made = self._act[key] = self._set_of(act)
        a, eps, calls, any_spring = made
        Js = [cfj(model, data, q[i], fid, lwa) for model, data, fid, i in calls]
        F = self.Ftab[col].take(a, 0) if col is not None else np.zeros((len(act), 3))
        if any_spring or col is None:
            rows = self.rows
            for n_, j in enumerate(act):
                _, _, data, fid, kind, c, _ = rows[j]
                if kind == 2:  # a spring reads the point's position, which computeFrameJacobian updated
                    F[n_] = c.force_at(t, data.oMf[fid].translation)
                elif col is None:  # a time not tabulated: the profile now
                    F[n_] = c.force_at(t, None)
        tc = _einsum("kj,kji->ki", F, np.array(Js)[:, :3])  # F J_p per contact: J_p^T F
        out = None
        if tt is None:
            tt = np.zeros((len(q), 6))
            out = (tt, True)
        add_at = np.add.at  # (on a few rows, cheaper than ``tt[eps] += tc``)
        add_at(tt, eps, tc)
        if fmag is not None:
            add_at(fmag, eps, np.sqrt(_einsum("kj,kj->k", F, F)))
        return out

    def _set_of(self, act):
        """What :meth:`torques` keeps of a set of acting contacts: their episodes, the
        Pinocchio call arguments, whether a spring is among them."""
        rows = self.rows
        a = np.array(act, np.int64)
        eps = self.episode[a]
        calls = [(rows[j][1], rows[j][2], rows[j][3], rows[j][0]) for j in act]
        return a, eps, calls, any(rows[j][4] == 2 for j in act)


class _ControllerSide:
    """The controller's side of a period of every episode, batched: the sensors, the
    observer, the state machine and laws A, B, C (a part of :class:`_Lockstep`, whose
    state it reads and writes)."""

    def read(self, k):
        """The measured ``(q_m, qdot_m)`` of every episode (:class:`.sensors.Sensors`, batched)."""
        noise, res, inv, quant, c_new, c_old = self.sens
        qm = _encoder(self.q, k, noise, res, inv, quant)
        d = qm - self.qm1
        self.vf = c_old * self.vf + c_new * (3.0 * d - self.d_prev)
        self.d_prev, self.qm1 = d, qm
        if self.ideal is not None:  # ideal sensing: the true state (the others' filters go on)
            return np.where(self.ideal_col, self.q, qm), np.where(self.ideal_col, self.v, self.vf)
        return qm, self.vf

    def observe(self, k, M, C, g, vm):
        """The residual ``r_k`` (N, 6) of eq. (9), trapezoidal (:class:`.observer.ResidualObserver`),
        the friction model's torque and the momentum ``M qdot_m``."""
        E, dt = self.E, self.dt
        tf = friction_torque(E.cfv, E.cfc, E.cinv, vm)
        mom, beta = observer_inputs_batch(M, C, g, tf, vm)
        if k == 0:
            self.p0, self.S, self.beta = mom.copy(), np.zeros_like(mom), beta
            self.r = E.K * (mom - self.p0)
        else:
            self.S, self.r = observer_step_batch(self.S, self.r, self.beta, beta, self.tau_prev,
                                                 mom, self.p0, E.K, dt)
            self.beta = beta
        return self.r, tf, mom

    def transition(self, k, t, nr):
        """The state machine of every episode (the rules of
        :func:`.statemachine.next_state` as bounds on ``||r||``: an episode changes state
        where ``||r||`` leaves ``[lo, hi)`` of its state); ``next_state`` gives the new
        state and names the condition of each change."""
        moved = (nr >= self.hi) | (nr < self.lo)
        if not moved.any():
            return
        E, old = self.E, self.state_code
        for i in np.flatnonzero(moved).tolist():
            ep, prev = E.episodes[i], self.states[i]
            state, cond = next_state(prev, float(nr[i]), ep.thresholds, ep.b_to_a)
            if state == prev:  # outside the band, yet no rule fired (the band is conservative)
                continue
            self.transitions[i].append(Transition(k, float(t), prev, state, float(nr[i]), cond))
            self.states[i], old[i] = state, "ABC".index(state)
            self._masks = None
            self._bounds(i)
            if state == "C":
                self.in_c[i] = self.any_c = True

    def _bounds(self, i):
        """The band ``[lo, hi)`` of ``||r||`` inside which episode ``i`` keeps its state
        (no declared rule can fire there: :func:`~robocheck.analyses.exams.method.keep_band`);
        always, for an episode no longer simulated."""
        if self.alive[i]:
            self.lo[i], self.hi[i] = self.E.keep[i][self.state_code[i]]
        else:
            self.lo[i], self.hi[i] = -np.inf, np.inf

    def control(self, k, t, qm, vm):
        """The torque of every episode at sample ``k``: laws A, B, C batched over masks."""
        E = self.E
        M, C, g, raw = _model_terms(E, None if self.all_alive else self.alive, qm, vm,
                                    self.in_c if self.any_c else None, self.pose_in_c)
        r, tf, mom = self.observe(k, M, C, g, vm)
        nr = np.sqrt(_einsum("ni,ni->n", r, r))
        self.transition(k, t, nr)
        X, J, jd, xdot = task_terms_batch(E, self.alive, qm, vm, raw)
        e = _wrap(E.xd[:, k] - X)
        edot = E.xd_dot[:, k] - xdot
        nvec = _einsum("nij,nj->ni", C, vm) + g
        code = self.state_code
        # law A for every episode (fewer operations than picking the rows in A), then B and C
        # over it where an episode is in those states
        tau = self._law_a(k, M, J, jd, e, edot, nvec, tf)
        if code.any() or not self.all_alive:
            if not self.all_alive:  # (the rows in B and C are all written by their laws)
                tau[~self.alive] = 0.0
            self._law_bc(k, tau, M, J, jd, e, edot, nvec, tf, g, r, vm, mom)
        self.codes[k] = code
        self.norm[k] = nr
        if "r" in self.rec:
            self.rec["r"][k] = r
        if "tau" in self.rec:
            self.rec["tau"][k] = tau
        if self.pose_in_c:
            self.rec["e"][k] = e
        if "qdot_m" in self.rec:
            self.rec["qdot_m"][k] = vm
        if "q_m" in self.rec:
            self.rec["q_m"][k] = qm
        self.tau_prev = tau
        return tau

    def _law_a(self, k, M, J, jd, e, edot, nvec, tf):
        """Eq. (11) for every episode (a singular ``J`` ends an episode in A; an episode in
        B or C does not use law A)."""
        E = self.E
        tau = law_a_batch(M, nvec, tf, J, jd, e, edot, E.xd_ddot[:, k], E.kp, E.kd)
        if tau is None:
            a = E.xd_ddot[:, k] + E.kd * edot + E.kp * e - jd
            y = np.zeros_like(a)
            for i in np.flatnonzero(self.alive & (self.state_code == 0)).tolist():
                try:
                    y[i] = ctl.solve(J[i], a[i])
                except np.linalg.LinAlgError as exc:
                    self._kill(i, f"episode {E.episodes[i].name}: {exc}")
            tau = _mv(M, y) + nvec + tf
        for i in self.custom_a:  # an episode's own law A (a singular matrix ends it)
            if self.alive[i] and self.state_code[i] == 0:
                try:
                    tau[i] = E.controllers[i].law_a(M[i], nvec[i], tf[i], J[i], jd[i], e[i],
                                                    edot[i], E.xd_ddot[i, k])
                except np.linalg.LinAlgError as exc:
                    self._kill(i, f"episode {E.episodes[i].name}: {exc}")
                    tau[i] = 0.0
        return tau

    def _law_bc(self, k, tau, M, J, jd, e, edot, nvec, tf, g, r, vm, mom):
        """Laws B (eq. 12) and C (eq. 13) into ``tau`` for the episodes in B and C."""
        E, code, alive = self.E, self.state_code, self.alive
        xdd = E.xd_ddot[:, k]
        if self._masks is None:  # the rows in B, in C (batched laws): new after a change only
            c = (code == 2) & self.ok
            self._masks = (np.flatnonzero((code == 1) & self.ok), c, bool(c.any()), c[:, None])
        b, c, any_c, c_col = self._masks
        if len(b):
            take = np.take  # ``take`` on axis 0: the rows of ``b``, with less indexing glue
            null = self.rec.get("tau_null")
            tb = law_b_batch(take(M, b, 0), take(nvec, b, 0), take(tf, b, 0), take(J[:, :3], b, 0),
                             take(jd[:, :3], b, 0), take(e[:, :3], b, 0), take(edot[:, :3], b, 0),
                             take(xdd[:, :3], b, 0), take(r, b, 0), take(mom, b, 0),
                             *self._gains_of(b), with_null=null is not None)
            if tb is None:
                for i in b.tolist():
                    self._custom_b(k, i, tau, M, J, jd, e, edot, nvec, tf, r, mom)
            elif null is not None:
                tau[b], null[k, b] = tb
            else:
                tau[b] = tb
        if any_c:  # law C on every row (fewer operations than gathering), kept where in C
            # - d M qdot (the observer's momentum) where damped; 0 where d = 0 (M qdot is finite)
            tc = law_c_batch(g, r, E.lc_gain, E.damping * mom if E.damped else None)
            np.copyto(tau, tc, where=c_col)
        for i in self.custom:
            if alive[i] and code[i] == 1:
                self._custom_b(k, i, tau, M, J, jd, e, edot, nvec, tf, r, mom)
            elif alive[i] and code[i] == 2:
                tau[i] = E.controllers[i].law_c(g[i], r[i], vm[i], M[i])

    def _gains_of(self, b):
        """Law B's gains of the rows ``b`` (kept while the same episodes are in B)."""
        key = b.tobytes()
        if key != self._b_key:
            E = self.E
            self._b_key = key
            self._b_gains = tuple(np.take(x, b, 0) for x in (E.kp_pos, E.kd_pos, E.kr, E.d0,
                                                              E.compensate))
        return self._b_gains

    def _custom_b(self, k, i, tau, M, J, jd, e, edot, nvec, tf, r, mom):
        """Law B of episode ``i`` from its own controller (a singular matrix ends it)."""
        E = self.E
        try:
            lb = E.controllers[i].law_b(M[i], nvec[i], tf[i], J[i, :3], jd[i, :3], e[i, :3],
                                        edot[i, :3], E.xd_ddot[i, k, :3], r[i], mom[i])
            tau[i] = lb.tau
            if "tau_null" in self.rec:
                self.rec["tau_null"][k, i] = lb.tau_null
        except np.linalg.LinAlgError as exc:
            self._kill(i, f"episode {E.episodes[i].name}: {exc}")
            tau[i] = 0.0


class _Lockstep(_ControllerSide):
    """The state of a batch between periods, and one period of every episode."""

    def __init__(self, E, dt, n, substeps, aba, record=RECORDS):
        N = E.N
        self.E, self.dt, self.n, self.substeps = E, dt, n, substeps
        self.pool = pin.ModelPool(E.plants[0].model, 1) if aba == "pool" else None
        self.stage_buffers = None
        self.q, self.v = E.q0.copy(), E.v0.copy()
        self.alive = np.ones(N, bool)
        self.over = np.zeros(N, bool)  # past its own last sample (a shorter episode)
        self.stops = 0
        self.all_alive = True
        self.errors = [""] * N
        self.states = ["A"] * N
        self.state_code = np.zeros(N, np.int8)
        self.transitions = [[] for _ in range(N)]
        self.rec = {key: np.zeros((n, N, 6)) for key in record}
        self.pose_in_c = "e" in self.rec  # the task error is recorded in C too
        # with tau_c: the period means of the contact torque (simulator._run's), and the
        # periods that have a fast contact (their mean by quadrature)
        self.tc_mean = np.zeros((n, N, 6)) if "tau_c" in self.rec else None
        self.fast_k = np.zeros((n, N), bool) if "tau_c" in self.rec else None
        self.p0 = np.zeros((N, 6))
        self.ideal = E.ideal if E.ideal.any() else None
        self.ideal_col = None if self.ideal is None else E.ideal[:, None]
        self.norm = np.zeros((n, N))
        self.codes = np.zeros((n, N), np.int8)
        self.force = np.zeros((n, N))
        self.contacts = _ContactSet(E, np.arange(n) * dt, dt)
        self.sens = E.sensor_arrays(dt)
        noise, res, inv, quant, _, _ = self.sens
        qm2 = _encoder(self.q - 2 * dt * self.v, 0, noise, res, inv, quant)
        self.qm1 = _encoder(self.q - dt * self.v, 0, noise, res, inv, quant)
        self.d_prev, self.vf = self.qm1 - qm2, self.v.copy()
        self.fast = [(i, c, min(64, max(substeps, math.ceil(4 * dt / c.time_scale()))))
                     for i, cs in enumerate(E.contacts) for c in cs if c.time_scale() < 4 * dt]
        self.fast_window = (min((c.start - dt for _, c, _ in self.fast), default=math.inf),
                            max((c.t_end for _, c, _ in self.fast), default=-math.inf))
        self.springs = [(i, c) for i, cs in enumerate(E.contacts) for c in cs if c.profile == "spring"]
        self.custom = np.flatnonzero(~E.batched).tolist()  # episodes whose laws B, C are their own
        self.custom_a = np.flatnonzero(~E.batched_a).tolist()  # ... whose law A is their own
        self._b_key, self._b_gains, self._masks = None, None, None
        self.ok = E.batched.copy()  # alive, with laws B and C batched
        self.in_c, self.any_c = [False] * N, False  # in state C (final): no task terms needed
        self.lo = np.array([k[0][0] for k in E.keep], float)  # every episode starts in A
        self.hi = np.array([k[0][1] for k in E.keep], float)

    def _kill(self, i, message):
        """Episode ``i`` diverged (``message``): no longer simulated (an episode past its
        own end gets no error: its run was over)."""
        if not self.over[i]:
            self.errors[i] = self.errors[i] or message
        self._stop(i)

    def _stop(self, i):
        """Episode ``i`` is no longer simulated (it diverged, or its run is over): left at
        rest at its start, out of every law and of RK4."""
        self.alive[i] = self.ok[i] = False
        self.all_alive = False
        self._masks = None
        self.stops += 1  # (the contact set's mask changed)
        self.q[i], self.v[i] = self.E.q0[i], np.zeros(6)
        # its sensor and observer history at rest too (finite: no warnings from a dead row)
        self.qm1[i], self.d_prev[i], self.vf[i] = self.E.q0[i], 0.0, 0.0
        for name in ("S", "r", "beta", "tau_prev"):
            if hasattr(self, name):
                getattr(self, name)[i] = 0.0
        self._bounds(i)

    def run(self, times):
        """Every period of every episode (see the module docstring)."""
        E, dt = self.E, self.dt
        springs, contacts = list(self.springs), self.contacts
        rec_q, rec_v, rec_tc = self.rec.get("q"), self.rec.get("qdot"), self.rec.get("tau_c")
        ends: dict = {}
        over: list = []
        for i, m in enumerate(E.n_of):
            if m < self.n:
                ends.setdefault(m - 1, []).append(i)
        for k, t in enumerate(times.tolist()):
            if springs:
                for i, c in [x for x in springs if t >= x[1].start]:
                    c.arm_spring(E.plants[i].model, E.pdata[i], self.q[i])
                    springs.remove((i, c))
            qm, vm = self.read(k)
            tau = self.control(k, t, qm, vm)
            contacts.period(t, dt, None if self.all_alive else self.alive, self.stops)
            act = contacts.acting(t)
            tc, has = contacts.torques(t, self.q, act, fmag=self.force[k]) if act else (None, None)
            if rec_tc is not None and tc is not None:
                rec_tc[k] = tc
            if rec_q is not None:
                rec_q[k] = self.q
            if rec_v is not None:
                rec_v[k] = self.v
            if k == self.n - 1:
                break
            if k in ends:  # the last sample of a shorter episode: its run is over
                over.extend(i for i in ends[k] if self.alive[i])
                self.over[over] = True
                # an episode past its end goes on (its samples are not kept) until enough
                # have ended to pay for the masked paths a stopped one costs the others
                if len(over) >= max(2, len(self.alive) // 8):
                    for i in over:
                        if self.alive[i]:
                            self._stop(i)
                    over = []
            self.step_plant(k, t, tau, tc, has)
            if not math.isfinite(self.v.sum()):  # one reduction; the rows only if it is not finite
                vv = _einsum("ni,ni->n", self.v, self.v)
                for i in np.flatnonzero(self.alive & ~np.isfinite(vv)).tolist():
                    self._kill(i, f"episode {E.episodes[i].name}: the simulation diverged at t = {t:.4f} s")

    def step_plant(self, k, t, tau, tc, has):
        """One period of the true plants: batched RK4, one step, or ``nsub`` steps for the
        episodes whose fast contact (or ``substeps``) asks for them (batched per ``nsub``).
        With ``tau_c`` recorded, the period mean of a fast contact's torque first (at the
        sample's ``q``, as :func:`.simulator._run`)."""
        E, dt = self.E, self.dt
        nsub = {}
        if self.fast_window[0] < t < self.fast_window[1]:
            for i, c, nf in self.fast:
                if c.start - dt < t < c.t_end:
                    nsub[i] = max(nsub.get(i, self.substeps), nf)
            if self.tc_mean is not None:
                for i, ns in nsub.items():
                    if ns > self.substeps and self.alive[i]:
                        self.fast_k[k, i] = True
                        self.tc_mean[k, i] = _period_mean_torque(
                            E.contacts[i], E.plants[i].model, E.pdata[i], t, dt, self.q[i],
                            MEAN_POINTS)
        if self.substeps > 1:
            nsub = {i: nsub.get(i, self.substeps) for i in range(E.N)}
        nsub = {i: ns for i, ns in nsub.items() if self.alive[i] and ns > 1}
        groups: dict = {}
        for i, ns in nsub.items():
            groups.setdefault(int(ns), []).append(i)
        for ns, rows in groups.items():  # the episodes of one sub-step count, batched
            _rk4_sub(self, t, tau, tc, has, np.array(rows), ns)
        if not nsub and self.all_alive:
            if self.pool is not None:
                _rk4_pool_all(self, t, tau, tc, has)
            else:
                _rk4_batch(self, t, tau, tc, has, None, True)
            return
        single = self.alive.copy()
        if nsub:
            single[list(nsub)] = False
        if single.any():
            _rk4_batch(self, t, tau, tc, has, single, single.all())

    def traces(self, times):
        """One :class:`BatchTrace` per episode, each cut to its own samples."""
        E, rec = self.E, self.rec
        tc_mean = self.tc_mean
        if tc_mean is not None:  # periods without a fast contact: the mean of the two samples
            tc = rec["tau_c"]
            slow = ~self.fast_k[:-1]
            tc_mean[:-1][slow] = 0.5 * (tc[:-1][slow] + tc[1:][slow])
        out = []
        for i, ep in enumerate(E.episodes):
            m = E.n_of[i]
            got = {key: rec[key][:m, i].copy() for key in rec}
            pitch = None
            if "e" in got:  # the measured ZYX pitch, as simulate's watch gets it
                pitch = E.xd[i, :m, 4] - got["e"][:, 4]
            mean = None
            if tc_mean is not None:
                mean = tc_mean[:m, i].copy()
                mean[-1] = 0.0  # (a run's last period is never integrated)
            out.append(BatchTrace(
                ep.name, times[:m], self.codes[:m, i].copy(), self.norm[:m, i].copy(),
                self.force[:m, i].copy(), got.get("r"), got.get("q"), got.get("qdot"),
                got.get("tau"), tuple(x for x in self.transitions[i] if x.k < m), self.errors[i],
                tau_c=got.get("tau_c"), qdot_m=got.get("qdot_m"), e=got.get("e"),
                p0=self.p0[i].copy(), tau_c_mean=mean, pitch=pitch,
                q_m=got.get("q_m"), tau_null=got.get("tau_null")))
        return out


def _accel(L, t, q, v, tau, rows, full, tc=None, only=None):
    """``qdd`` of the plants ``rows`` (index array; ``full``: every episode) at ``(t, q, v)``
    (N, 6): friction batched, contacts per contact (``tc``: known contact torques, (N, 6),
    or None: evaluate them, of the episodes ``only`` (a bool mask) if given)."""
    E = L.E
    tt = net_torque(tau, E.fv, E.fc, E.inv_vs, v)
    if tc is False:
        pass
    elif tc is not None:
        tt += tc
    else:
        act = L.contacts.acting(t)
        if only is not None:
            ep = L.contacts.episodes
            act = [j for j in act if only[ep[j]]]
        if act:
            L.contacts.torques(t, q, act, tt=tt)
    if L.pool is not None:
        if full:  # (N, 6) C-ordered: its transpose is the (6, N) Fortran array pin wants
            return pin.abaInParallel(1, L.pool, q.T, v.T, tt.T).T
        out = np.zeros_like(q)
        out[rows] = pin.abaInParallel(1, L.pool, np.asfortranarray(q[rows].T),
                                      np.asfortranarray(v[rows].T), np.asfortranarray(tt[rows].T)).T
        return out
    out = np.zeros_like(q)
    aba = pin.aba
    for i in rows.tolist():
        out[i] = aba(E.plants[i].model, E.pdata[i], q[i], v[i], tt[i])
    return out


def _rk4_pool_all(L, t, tau, tc, has):
    """:func:`_rk4_batch` of every episode through ``pin.abaInParallel`` (the common
    period), the friction and the ABA calls inlined, each ABA writing into a C-ordered
    (N, 6) array (its transpose is the (6, N) Fortran array pin fills): the same
    operations as :func:`_rk4_batch`, the same bits, less glue."""
    E, h, contacts = L.E, L.dt, L.contacts
    h2, h6, hh6 = h / 2, h / 6, h * h / 6
    fv, fc, inv = E.fv, E.fc, E.inv_vs
    aba, pool = pin.abaInParallel, L.pool
    q, v = L.q, L.v
    if L.stage_buffers is None:  # the four accelerations' arrays, reused every period
        L.stage_buffers = [np.empty(q.shape) for _ in range(4)]
    a1, a2, a3, a4 = L.stage_buffers
    tt = net_torque(tau, fv, fc, inv, v)
    if has is not None:
        tt += tc
    aba(1, pool, q.T, v.T, tt.T, a1.T)
    with_contacts = bool(contacts.candidates)

    def stage(ts, qs, vs, out):
        """The accelerations at a later stage (its contacts evaluated there) into ``out``."""
        tt = net_torque(tau, fv, fc, inv, vs)
        if with_contacts:
            act = contacts.acting(ts)
            if act:
                contacts.torques(ts, qs, act, tt=tt)
        aba(1, pool, qs.T, vs.T, tt.T, out.T)

    t2 = t + h2
    v2 = v + h2 * a1
    stage(t2, q + h2 * v, v2, a2)
    v3 = v + h2 * a2
    stage(t2, q + h2 * v2, v3, a3)
    stage(t + h, q + h * v3, v + h * a3, a4)
    L.q = (q + h * v) + hh6 * (a1 + a2 + a3)
    L.v = v + h6 * ((a1 + a4) + 2.0 * (a2 + a3))


def _rk4_batch(L, t, tau, tc, has, mask, full):
    """One classical RK4 step over the period for the episodes of ``mask`` (as
    :func:`.plant.plant_rk4` with one step); the others keep their state."""
    h = L.dt
    h2, h6, hh6 = h / 2, h / 6, h * h / 6
    rows = (np.arange(len(L.q)) if L.pool is None else None) if mask is None else np.flatnonzero(mask)
    q, v = L.q, L.v
    # tc is 0.0 in the rows without a contact (adding it changes no bits)
    a1 = _accel(L, t, q, v, tau, rows, full, False if has is None else tc)
    v2 = v + h2 * a1
    a2 = _accel(L, t + h2, q + h2 * v, v2, tau, rows, full)
    v3 = v + h2 * a2
    a3 = _accel(L, t + h2, q + h2 * v2, v3, tau, rows, full)
    v4 = v + h * a3
    a4 = _accel(L, t + h, q + h * v3, v4, tau, rows, full)
    qn = (q + h * v) + hh6 * (a1 + a2 + a3)
    vn = v + h6 * ((a1 + a4) + 2.0 * (a2 + a3))
    if full:
        L.q, L.v = qn, vn
    else:
        L.q[rows], L.v[rows] = qn[rows], vn[rows]


def _rk4_sub(L, t, tau, tc, has, rows, nsub):
    """``nsub`` classical RK4 steps over the period for the episodes ``rows`` (an index
    array), batched (as :func:`.plant.plant_rk4` with ``nsub`` steps: the contacts at every
    stage, the one at ``(t, q)`` known); the others keep their state."""
    h = L.dt / nsub
    h2, h6, hh6 = h / 2, h / 6, h * h / 6
    only = np.zeros(len(L.q), bool)
    only[rows] = True
    only = only.tolist()
    q, v = L.q.copy(), L.v.copy()
    for s_ in range(nsub):
        ts = t + s_ * h
        a1 = _accel(L, ts, q, v, tau, rows, False,
                    (False if has is None else tc) if s_ == 0 else None, only)
        v2 = v + h2 * a1
        a2 = _accel(L, ts + h2, q + h2 * v, v2, tau, rows, False, None, only)
        v3 = v + h2 * a2
        a3 = _accel(L, ts + h2, q + h2 * v2, v3, tau, rows, False, None, only)
        v4 = v + h * a3
        a4 = _accel(L, ts + h, q + h * v3, v4, tau, rows, False, None, only)
        q, v = (q + h * v) + hh6 * (a1 + a2 + a3), v + h6 * ((a1 + a4) + 2.0 * (a2 + a3))
    L.q[rows], L.v[rows] = q[rows], v[rows]
