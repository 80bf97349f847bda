"""The arm's simulator: N contact episodes in lockstep, one control period at a time.

One step serves every run: :func:`simulate` is one episode (N = 1), :func:`simulate_batch`
many (a study's seeds and sweep values, a campaign); both return :class:`.trace.Trace` s,
and the audits read them whatever N was.  Every control period ``dt = 1 / control_rate``,
on ``(N, 6)`` arrays:

1. the sensors are read (quantised encoders, optional noise, the differentiated and
   filtered velocity; :class:`.sensors.Sensors`' formulas) -- measured signals only
   (``ideal_sensors``: the true ``q, qdot``);
2. ``M, C, g`` and the task terms are evaluated at the measured state with each
   episode's *controller* model (optionally mismatched: scaled masses, scaled friction),
   once, and shared by the observer and the laws: Pinocchio per episode (``crba``,
   ``computeCoriolisMatrix``, which also leaves the joint placements, Jacobians and
   their time variation in the workspace, ``computeGeneralizedGravity``, the end
   effector's placement, frame Jacobian and its time variation; not the task terms of
   an episode in C, whose law needs ``M, C, g`` only);
3. the residual ``r_k`` of eq. (9) is updated (trapezoidal, with ``p(0)``; optionally a
   forward-Euler shadow), the state machine reads ``||r_k||`` (the declared rules as the
   band of ``||r||`` that keeps each state, :func:`~analyses.exams.method.keep_band`;
   :func:`.statemachine.next_state` names the condition of a change), and laws A, B, C
   (eqs. 11-13, :mod:`.control`'s stacked kernels over the episodes in each state; a
   controller that is not :class:`.control.ToolController`'s gets its law from its own
   methods, per episode);
4. the torque is held over the period (zero-order hold) while the *true* plants ``M qdd
   + C qd + g = tau - tau_f + J_c^T F`` are integrated by classical RK4 (``substeps``
   steps per period; more while a contact faster than ``4 dt`` may act, up to 64), the
   accelerations by Pinocchio's ABA (world convention: ``pin.aba`` per episode and
   ``pin.abaInParallel`` over a ``ModelPool`` give the same bits), the contact torques
   ``J_c^T F`` per acting contact (:class:`.contact.ContactSet`).

The contact torque ``tau_c`` is thus known exactly at every sample, which the residual
audit uses.  Episodes of different durations share a batch: each leaves it after its own
last sample (a run is causal).  What the audits read besides the samples -- the
integration probe, the singularity watch, the null-space acceleration in B -- is computed
after the run from its records (:func:`audited`).  A diverged episode (a non-finite state,
a singular matrix of the laws) stops; :func:`simulate` raises
:class:`~analyses.core.errors.SimulationDiverged`, :func:`simulate_batch` gives its trace an
``error`` and goes on with the others.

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

import numpy as np
import pinocchio as pin

from robocheck.analyses.arm6r import control as ctl
from robocheck.analyses.arm6r.contact import ContactSet, contact_torque
from robocheck.analyses.arm6r.friction import friction_torque, net_torque
from robocheck.analyses.arm6r.observer import (observer_constants, observer_inputs_batch,
                                               observer_step_batch)
from robocheck.analyses.arm6r.plant import Plant
from robocheck.analyses.arm6r.robot import Robot, crba_fills_both_triangles, scaled_model, symmetrised
from robocheck.analyses.arm6r.sensors import Sensors, encoder_batch
from robocheck.analyses.arm6r.statemachine import next_state, table
from robocheck.analyses.arm6r.task import task_terms, task_terms_batch, wrap_batch
from robocheck.analyses.arm6r.trace import Trace, Transition
from robocheck.analyses.core.errors import SimulationDiverged
from robocheck.analyses.exams.method import keep_band

#: the per-sample (n, 6) records of a :class:`.trace.Trace`
RECORDS = ("r", "tau_c", "q", "qdot", "qdot_m", "e", "tau")
#: the records besides a Trace's kept for the null-space audit, each (n, 6): the measured
#: configuration and law B's null-space torque ``N^T tau_0`` (0 outside B)
AUDIT_RECORDS = ("q_m", "tau_null")

_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
_WORLD = pin.Convention.WORLD
_EYE6 = np.eye(6)
_EYE3 = np.eye(3)
_ZEROS66 = np.zeros((6, 6))


def simulate(plant, episode, *, control_rate: float = 1000.0, substeps: int = 1, seed: int = 0,
             ideal_sensors: bool = False, duration: float | None = None,
             euler_shadow: bool = False, probe_every: int = 0, controller=None,
             watch_every: int = 10, null_space_audit: bool = True) -> Trace:
    """Run one episode: :func:`simulate_batch` with N = 1.

    Parameters
    ----------
    plant : Plant
        The true robot, with the episode's friction and contact sites
        (:meth:`.plant.Plant.for_episode`); only read.
    episode : Episode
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
    duration : float, optional
        Simulated time [s] (default: the episode's).
    euler_shadow : bool
        Also run a forward-Euler residual (``norm_r_euler``), for the order comparison.
    probe_every : int
        Measure the integration error: every ``probe_every``-th period (and
        every period with a fast contact) is integrated again with twice the
        substeps from the same state, and the largest one-period difference
        is recorded (``integration_error``; 0 turns the probe off).
    controller : Controller, optional
        The laws (default: the one the episode's ``control.law_b`` names).
    watch_every : int
        Sample the smallest singular value of the geometric Jacobian along the
        actual motion every ``watch_every`` samples (0: not watched; the ZYX
        pitch is recorded at every sample either way).
    null_space_audit : bool
        Record ``null_space_accel`` in B (two more ABA per sample in B, after the run;
        False: NaN).

    Raises
    ------
    SimulationDiverged
        The state became non-finite, or a matrix of the laws was singular.
    """
    if plant.friction != episode.friction:
        raise ValueError(f"episode {episode.name}: the plant's friction is not the episode's "
                         "(build it with Plant.for_episode)")
    trace = simulate_batch(plant.robot, [episode], [seed], control_rate=control_rate,
                           substeps=substeps, ideal_sensors=ideal_sensors,
                           controllers=[controller], duration=duration,
                           euler_shadow=euler_shadow, probe_every=probe_every,
                           watch_every=watch_every, null_space_audit=null_space_audit,
                           plants=[plant])[0]
    if trace.error:
        raise SimulationDiverged(trace.error)
    return trace


def _per_episode(value, N: int, name: str, kind):
    """``value`` as a list of N (one value for all, or one per episode)."""
    if isinstance(value, (list, tuple, np.ndarray)):
        out = [kind(x) for x in value]
        if len(out) != N:
            raise ValueError(f"{name}: one per episode ({N}), not {len(out)}")
        return out
    return [kind(value)] * N


def simulate_batch(robot, episodes, seeds, *, control_rate: float = 1000.0, substeps: int = 1,
                   aba: str = "auto", record=RECORDS, ideal_sensors=False, controllers=None,
                   duration=None, euler_shadow=False, probe_every=0, watch_every=0,
                   null_space_audit=False, plants=None) -> list[Trace]:
    """Run ``episodes`` in lockstep; one :class:`.trace.Trace` each (see the module docstring).

    ``robot`` the arm (:func:`.robot.load_robot`); ``seeds`` the sensor-noise seed of each
    episode.  Each of ``ideal_sensors``, ``duration`` [s] (None: each episode's own),
    ``euler_shadow``, ``probe_every``, ``watch_every`` and ``null_space_audit`` is one value
    for every episode or a list of one per episode, with :func:`simulate`'s meaning;
    ``controllers`` None or a list with, per episode, None (the one its ``control.law_b``
    names) or a :class:`.control.Controller`; ``plants`` None (each episode's
    :meth:`.plant.Plant.for_episode`) or one plant per episode.  ``aba``: ``"auto"``
    (``pin.abaInParallel`` over a ``ModelPool`` from N = 2, ``pin.aba`` per episode
    below: the same bits), ``"loop"`` or ``"pool"``.  ``record``: the per-sample arrays of
    :data:`RECORDS` to keep (a campaign that reads ``||r||``, the states and the force only
    keeps none: the others are then None, and so is what is derived from them).

    The batch runs as long as its longest episode; a shorter one leaves it after its last
    sample, and its trace is the one its own run gives (a run is causal).  A diverged
    episode gets ``error`` and is left out of the remaining periods; the others go on.
    """
    episodes = list(episodes)
    N = len(episodes)
    if duration is None:
        durations = [ep.duration for ep in episodes]
    else:
        durations = _per_episode(duration, N, "duration", float)
    record = tuple(record)
    unknown = set(record) - set(RECORDS)
    if unknown:
        raise ValueError(f"record: unknown {sorted(unknown)} (known: {', '.join(RECORDS)})")
    ideal = _per_episode(ideal_sensors, N, "ideal_sensors", bool)
    if len(seeds) != N:
        raise ValueError(f"seeds: one per episode ({N}), not {len(seeds)}")
    opts = {"euler": _per_episode(euler_shadow, N, "euler_shadow", bool),
            "probe": _per_episode(probe_every, N, "probe_every", int),
            "watch": _per_episode(watch_every, N, "watch_every", int),
            "null": _per_episode(null_space_audit, N, "null_space_audit", bool)}
    if (any(opts["probe"]) or any(opts["null"])) and set(RECORDS) - set(record):
        raise ValueError("the integration probe and the null-space audit read every record")
    if any(opts["null"]):
        record = record + AUDIT_RECORDS
    if aba not in ("auto", "loop", "pool"):
        raise ValueError(f"aba: 'auto', 'loop' or 'pool', not {aba!r}")
    dt = 1.0 / control_rate
    lengths = [run_samples(d, control_rate) for d in durations]
    n = max(lengths, default=1)
    times = np.arange(n) * dt
    E = _Episodes(robot, episodes, seeds, dt, n, times, ideal, controllers, lengths, plants)
    loop = _Lockstep(E, dt, n, substeps, "pool" if aba == "pool" or (aba == "auto" and N > 1)
                     else "loop", record, any(opts["euler"]))
    loop.run(times)
    return loop.traces(times, substeps, opts)
def audited(trace: Trace, plant, episode, *, substeps: int = 1, probe_every: int = 0,
            watch_every: int = 0, in_b=None) -> Trace:
    """``trace`` (a run of ``episode`` on ``plant``, without them) with what the audits read,
    each computed after the run from its records, as :func:`simulate` computes them:

    * ``probe_every``: the integration probe -- every ``probe_every``-th period (and every
      period with a fast contact) integrated again from the recorded state with twice
      the sub-steps, the largest difference in ``q`` from the recorded next state
      (:func:`integration_probe`);
    * ``watch_every``: the singularity watch (the smallest singular value of the
      geometric Jacobian every ``watch_every`` samples of the true motion);
    * ``in_b``: ``(q_m, tau_null)`` (n, 6), the measured configuration and law B's
      null-space torque ``N^T tau_0`` at the samples in B: the null-space audit
      (:func:`null_space_accel`).
    """
    from dataclasses import replace

    changes = {}
    if probe_every:
        err, probed = integration_probe(plant, episode, trace.t, trace.q, trace.qdot, trace.tau,
                                        trace.tau_c, substeps, probe_every)
        changes.update(integration_error=err, integration_probes=probed)
    if watch_every:
        changes["watch"] = _watch(plant.robot, trace.q, trace.watch["pitch"], watch_every)
    if in_b is not None:
        changes["null_space_accel"] = null_space_accel(controller_robot(plant.robot, episode),
                                                       trace.state, in_b[0], trace.qdot_m,
                                                       trace.tau, in_b[1])
    return replace(trace, **changes) if changes else trace


def controller_robot(robot: Robot, episode) -> Robot:
    """The controller's arm: ``robot`` with the episode's mass mismatch."""
    cmodel = scaled_model(robot.model, episode.mismatch.mass_scale)
    return Robot(cmodel, robot.path, robot.ee_frame, robot.ee_id, robot.links)


def null_space_accel(crobot: Robot, state, q_m, qdot_m, tau, tau_null) -> np.ndarray:
    """The null-space audit of law B, (n,): at each sample in B (``state`` 1), the task
    acceleration of the null-space torque, ``|J_p M^-1 N^T tau_0|`` (~0), by another route
    than the law's own ``M^-1``: the difference of two forward dynamics (ABA) of the
    controller's model (``crobot``) at the measured state with and without ``N^T tau_0``;
    NaN elsewhere."""
    model = crobot.model
    data, adata = model.createData(), model.createData()
    out = np.full(len(state), np.nan)
    aba = pin.aba
    for k in np.flatnonzero(np.asarray(state) == 1).tolist():
        qm, vm = q_m[k], qdot_m[k]
        J = task_terms(crobot, data, qm, vm)[1]
        qdd_with = aba(model, adata, qm, vm, tau[k]).copy()
        qdd_without = aba(model, adata, qm, vm, tau[k] - tau_null[k])
        out[k] = np.abs(J[:3].dot(qdd_with - qdd_without)).max()
    return out


def integration_probe(plant, episode, t, q, v, tau, tau_c, substeps: int, probe_every: int):
    """``(largest one-period difference in q, periods probed)``: every ``probe_every``-th
    period of a run and every period with a fast contact integrated again by the step's own
    sub-stepped RK4 (:func:`_rk4_sub`, a lockstep of one) from the recorded ``(q, qdot)``
    and torque with twice the sub-steps, against the recorded next ``q`` (what the run's
    own sub-steps gave).  The contacts are the episode's (a spring's wall placed at the
    sample the run placed it, from the recorded ``q``); ``tau_c`` the recorded contact
    torques (the run's own at each sample)."""
    dt = float(t[1] - t[0]) if len(t) > 1 else 0.0
    if len(t) < 2:
        return 0.0, 0
    E = _Episodes(plant.robot, [episode], [0], dt, len(t), np.asarray(t), plants=[plant])
    L = _Lockstep(E, dt, len(t), substeps, "loop", record=())
    contacts = E.contacts[0]
    model, data = plant.model, E.pdata[0]
    springs = [c for c in contacts if c.profile == "spring"]
    fast = fast_contacts(contacts, dt, substeps)
    err, probed = 0.0, 0
    row = np.zeros(1, np.int64)
    for k, tk in enumerate(t.tolist()[:-1]):
        arm_springs(springs, tk, model, data, q[k])
        nsub = period_substeps(fast, tk, dt, substeps)
        if k % probe_every == 0 or nsub > substeps:
            L.contacts.period(tk, dt)
            acting = any(c.may_act(tk) for c in contacts)  # as the run's contact torque tells
            L.q[0], L.v[0] = q[k], v[k]
            _rk4_sub(L, tk, tau[k][None], tau_c[k][None] if acting else None,
                     True if acting else None, row, 2 * nsub)
            err = max(err, float(np.max(np.abs(L.q[0] - q[k + 1]))))
            probed += 1
    return err, probed


def arm_springs(springs, t: float, model, data, q) -> None:
    """Place the wall of each spring contact of ``springs`` whose start has come by ``t``
    and has none yet, at the configuration ``q`` of that sample (the run's rule, which
    the integration probe replays on the recorded ``q``)."""
    for c in springs:
        if c.wall is None and t >= c.start:
            c.arm_spring(model, data, q)


def fast_contacts(contacts, dt: float, substeps: int) -> list:
    """``[(contact, sub-steps)]``: the contacts whose profile changes faster than ``4 dt``,
    each with the RK4 steps per period it asks for while it may act (at least
    ``4 dt / time_scale``, at most 64)."""
    return [(c, min(64, max(substeps, math.ceil(4 * dt / c.time_scale()))))
            for c in contacts if c.time_scale() < 4 * dt]


def period_substeps(fast, t: float, dt: float, substeps: int) -> int:
    """The RK4 steps of the period from ``t``: ``substeps``, or more while a fast contact
    (:func:`fast_contacts`) may act."""
    nsub = substeps
    for c, nf in fast:
        if c.start - dt < t < c.t_end:
            nsub = max(nsub, nf)
    return nsub


def shorter_run(trace: Trace, episode, n: int, *, probe_every: int = 0, watch_every: int = 0,
                euler_shadow: bool = False, null_space_audit: bool = False) -> Trace:
    """The trace :func:`simulate` returns for the same run cut to its first ``n`` samples.

    A run is causal: the same episode, seed, sensing, controller, rate and sub-steps
    give the same samples whatever the duration (the sensor noise is drawn in order,
    the desired motion is sampled per time), so a shorter run is the longer one's
    first ``n`` samples -- except for what a run derives at its end, recomputed here
    as the shorter run would: the transitions after ``n``, the stop time (replayed
    on the recorded states and measured speeds, as :class:`_StopDetector` saw them),
    the last period mean of ``tau_c`` (never computed for a run's last sample), the
    singularity watch (its samples before ``n``; ``watch_every`` 0: not watched), the
    forward-Euler shadow (kept only with ``euler_shadow``), and the integration probe
    (``probe_every`` 0: none; otherwise ``n`` must be the whole run, as a probe's
    maximum is over every period), the null-space audit's record (NaN unless
    ``null_space_audit``).  ``trace`` itself must have been run with at least the
    shadows, watch and audit asked for here.

    >>> from robocheck.analyses.arm6r.episodes import parse_episode
    >>> from robocheck.analyses.arm6r.plant import Plant
    >>> from robocheck.analyses.arm6r.robot import load_robot
    >>> ep = parse_episode({"thresholds": {"r_low": 1, "r_mild": 2, "r_severe": 6},
    ...                     "expected_states": ["A"], "duration": 0.02}, "demo")
    >>> plant = Plant.for_episode(load_robot(), ep)
    >>> long, short = (simulate(plant, ep, duration=d, seed=3, watch_every=0) for d in (0.02, 0.01))
    >>> cut = shorter_run(long, ep, len(short.t))
    >>> bool((cut.q == short.q).all() and (cut.norm_r == short.norm_r).all())
    True
    """
    full = len(trace.t)
    if not 0 < n <= full:
        raise ValueError(f"a shorter run has 1 to {full} samples, not {n}")
    if probe_every and n != full:
        raise ValueError("an integration probe is over the whole run: it cannot be cut")
    if euler_shadow and trace.norm_r_euler is None:
        raise ValueError("the run had no forward-Euler shadow to keep")
    cut = slice(0, n)
    state = trace.state[cut]
    t_stop = stop_time(episode, trace.t, state, trace.qdot_m)
    tc_mean = None
    if trace.tau_c_mean is not None:
        tc_mean = trace.tau_c_mean[cut].copy()
        tc_mean[-1] = 0.0
    watch = trace.watch
    if watch is not None:
        if watch_every:
            ks = watch["k"]
            if len(ks) > 1 and ks[1] - ks[0] != watch_every:
                raise ValueError("the run's singularity watch has another period")
            keep = [i for i, k in enumerate(ks) if k < n]
            watch = {"k": [ks[i] for i in keep], "sigma_min": [watch["sigma_min"][i] for i in keep],
                     "pitch": watch["pitch"][cut]}
        else:
            watch = {"k": [], "sigma_min": [], "pitch": watch["pitch"][cut]}
    probe = (trace.integration_error, trace.integration_probes) if probe_every else (0.0, 0)
    return Trace(
        name=trace.name, dt=trace.dt, t=trace.t[cut], state=state, norm_r=trace.norm_r[cut],
        norm_r_no_initial_momentum=trace.norm_r_no_initial_momentum[cut],
        norm_r_euler=trace.norm_r_euler[cut] if euler_shadow else None, p0=trace.p0,
        force=trace.force[cut],
        null_space_accel=(trace.null_space_accel[cut] if null_space_audit
                          else np.full(n, np.nan)),
        transitions=tuple(x for x in trace.transitions if x.k < n), t_stop=t_stop,
        integration_error=probe[0], integration_probes=probe[1], observer_gain=trace.observer_gain,
        limits=trace.limits, tau_c_mean=tc_mean, watch=watch,
        **{key: getattr(trace, key)[cut] for key in RECORDS})


def norm_without_initial_momentum(r, K, dt: float, p0) -> np.ndarray:
    """``||r'_k||`` (n,) of the shadow residual of eq. (9) as printed (no ``p(0)``), in closed
    form from the residual ``r`` (n, 6), the gains ``K`` (6,), the period and ``p(0)``: the
    difference ``d = r' - r`` obeys the trapezoidal recursion ``d_k (1 + c dt/2) = d_{k-1}
    (1 - c dt/2)``, ``d_0 = K p(0)``, ``c`` the declared residual's feedback (``K``)."""
    from robocheck.analyses.exams.method import method, residual_feedback

    c = residual_feedback(method(), K)  # K d(integrand)/dr of the declared (9): K
    rho = (1.0 - c * dt / 2) / (1.0 + c * dt / 2)
    r_nop0 = r + (rho[None, :] ** np.arange(len(r))[:, None]) * (K * p0)[None, :]
    return np.sqrt(np.sum(r_nop0 ** 2, axis=1))


def stop_time(episode, t, state, qdot_m):
    """The stop time [s] (or None) of a run from its samples ``t``, state codes and measured
    speeds: :class:`_StopDetector` replayed over the samples in C, as the run's loop feeds it
    (the first sample after which the speed stayed below ``stop_speed`` for ``stop_hold``)."""
    stop = _StopDetector(float(episode.control.stop_speed), float(episode.control.stop_hold))
    for k in np.nonzero(np.asarray(state) == 2)[0].tolist():
        t_stop = stop.update(float(t[k]), qdot_m[k])
        if t_stop is not None:
            return t_stop
    return None


def run_samples(duration: float, control_rate: float) -> int:
    """The number of samples :func:`simulate` records over ``duration`` [s] at ``control_rate``."""
    return int(round(duration * control_rate)) + 1


def joint_limits(robot) -> dict:
    """The URDF's joint limits as plain lists (names, lower, upper [rad], velocity [rad/s],
    effort [N m])."""
    m = robot.model
    return {"names": list(m.names)[1:], "lower": m.lowerPositionLimit.tolist(),
            "upper": m.upperPositionLimit.tolist(), "velocity": m.velocityLimit.tolist(),
            "effort": m.effortLimit.tolist()}


def _watch(robot, q, pitch, every: int) -> dict:
    """The singularity watch of :class:`.trace.Trace` (``watch``)."""
    from robocheck.analyses.arm6r.task import smallest_singular_value

    ks = list(range(0, len(q), every)) if every else []
    data = robot.new_data()
    return {"k": ks, "sigma_min": [smallest_singular_value(robot, data, q[k]) for k in ks],
            "pitch": pitch}


#: sub-samples of the period mean of a fast contact's torque (midpoint rule)
MEAN_POINTS = 32


def _period_mean_torque(contacts, model, data, t, dt, q, m):
    """The mean of ``J_c(q)^T F(s)`` over ``s`` in ``[t, t + dt]`` (midpoint rule, ``m``
    points, the configuration held at the sample's ``q``) [N m], (6,)."""
    total = np.zeros(6)
    for i in range(m):
        tc, _ = contact_torque(contacts, model, data, t + (i + 0.5) * dt / m, q)
        if tc is not None:
            total += tc
    return total / m


class _StopDetector:
    """When ``||qdot||`` has stayed below ``speed`` [rad/s] for ``hold`` [s]: the stop time."""

    def __init__(self, speed: float, hold: float):
        self.speed, self.hold, self.slow_since = speed, hold, None

    def update(self, t: float, qdot):
        """The time the arm stopped [s] once it has, else None."""
        if math.sqrt(qdot.dot(qdot)) < self.speed:
            self.slow_since = t if self.slow_since is None else self.slow_since
            if t - self.slow_since >= self.hold:
                return float(self.slow_since)
        else:
            self.slow_since = None
        return None


class _Episodes:
    """The per-episode constants of a batch, stacked: plants, controller models, gains,
    friction, sensors, thresholds, desired motion."""

    def __init__(self, robot, episodes, seeds, dt: float, n: int, times, ideal=None,
                 controllers=None, lengths=None, plants=None):
        N = len(episodes)
        # the samples of each episode (``n``, the longest, for all by default)
        self.n_of = [n] * N if lengths is None else [int(x) for x in lengths]
        self.episodes, self.N = list(episodes), N
        # one plant per true friction and set of contact sites (a plant is only read; each
        # episode has its own workspace and contact state)
        if plants is not None:
            self.plants = list(plants)
            if len(self.plants) != N:
                raise ValueError(f"plants: one per episode ({N}), not {len(self.plants)}")
        else:
            made: dict = {}
            self.plants = [made.get(key) or made.setdefault(key, Plant.for_episode(robot, ep))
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
        # ideal sensing reads the true q, qdot (``ideal_sensors``)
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


def _model_terms(E, alive, qm, vm, in_c=None, pose_in_c=False):
    """``M`` (N, 6, 6), ``C``, ``g`` (N, 6) of each controller model at the measured state, and
    the raw task kinematics (rotation (N, 3, 3) and position (N, 3) of the end effector, frame
    Jacobian (N, 6, 6), classical acceleration (N, 6)) for :func:`task_terms_batch`: every
    Pinocchio call of the controller side in one loop over the episodes (``alive`` a bool
    mask or None: all; the others get neutral terms, identities and zeros).  ``in_c`` (a
    list of bools, or None): the episodes in state C, whose law (eq. 13) and observer need
    ``M``, ``C``, ``g`` only -- the task kinematics are not computed for them (an identity
    Jacobian and a zero acceleration stand in), except the end effector's pose with
    ``pose_in_c`` (for the task error ``e``, which a trace records in C too).

    ``computeCoriolisMatrix`` leaves in the workspace the joint placements, the joint
    Jacobians and their time variation (as ``computeJointJacobiansTimeVariation``, the same
    bits), so no kinematics pass follows it: the frame placement, the frame Jacobian and
    its time variation ``dJ`` are read from it, and the classical acceleration at
    ``qddot = 0`` -- the velocity-product term ``Jdot qdot`` of :func:`.task.task_terms`'s
    ``forwardKinematics(q, qdot, 0)`` -- is ``dJ qdot`` (one batched product; a test holds
    the task terms to ``task_terms``' to 1e-12).  What Pinocchio leaves in each episode's
    workspace (``M``, ``C``, ``g``, the frame placement) is read through views of it taken
    once (:attr:`_Episodes.views`) and stacked by one copy per term after the loop (:func:`_stack`);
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
    Mv, Cv, gv, Rv, pv = E.views
    M, C, g, R, p = _stack(Ms if not full else Mv), _stack(Cv), _stack(gv), _stack(Rv), _stack(pv)
    if ok is not None and not all(ok):
        dead = ~alive
        M[dead], C[dead], g[dead], R[dead], p[dead] = _EYE6, 0.0, 0.0, _EYE3, 0.0
    return M, C, g, (R, p, _stack(Js), ctl.matvec(_stack(dJs), vm))


def _stack(arrays) -> np.ndarray:
    """The equal-shaped ``arrays`` (a list) as one new (N, ...) array: ``np.array`` for one,
    else one ``np.concatenate`` along the first axis into a C-ordered array, reshaped (a
    copy either way, the same bits and layout; for 32 views of 6 x 6 matrices the
    concatenation costs about 1.2 us less)."""
    if len(arrays) == 1:
        return np.array(arrays)
    shape = arrays[0].shape  # (Pinocchio's matrices are column-major: the copy is C-ordered,
    # as np.array's, so every later product sums in the same order whatever N)
    out = np.empty((len(arrays) * shape[0], *shape[1:]))
    return np.concatenate(arrays, out=out).reshape(len(arrays), *shape)


class _ControllerSide:
    """The controller's side of a period of every episode, batched: the sensors, the
    observer, the state machine and laws A, B, C (a part of :class:`_Lockstep`, whose
    state it reads and writes)."""

    def read(self, k):
        """The measured ``(q_m, qdot_m)`` of every episode (:class:`.sensors.Sensors`, batched)."""
        noise, res, inv, quant, c_new, c_old = self.sens
        qm = encoder_batch(self.q, k, noise, res, inv, quant)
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
            if self.norm_e is not None:  # the forward-Euler shadow (ResidualObserver "euler")
                self.S_e, self.r_e = np.zeros_like(mom), self.r.copy()
        else:
            if self.norm_e is not None:
                self.S_e = self.S_e + dt * (self.tau_prev + self.beta + self.r_e)
                self.r_e = E.K * (mom - self.p0 - self.S_e)
            if self.obs_consts is None:
                self.obs_consts = observer_constants(E.K, dt)
            self.S, self.r = observer_step_batch(self.S, self.r, self.beta, beta, self.tau_prev,
                                                 mom, self.p0, E.K, dt, self.obs_consts)
            self.beta = beta
        if self.norm_e is not None:
            self.norm_e[k] = np.sqrt(np.einsum("ni,ni->n", self.r_e, self.r_e))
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
        nr = np.sqrt(np.einsum("ni,ni->n", r, r))
        self.transition(k, t, nr)
        X, J, jd, xdot = task_terms_batch(raw, vm)
        e = wrap_batch(E.xd[:, k] - X)
        edot = E.xd_dot[:, k] - xdot
        nvec = ctl.matvec(C, vm) + g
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
        tau = ctl.law_a_batch(M, nvec, tf, J, jd, e, edot, E.xd_ddot[:, k], E.kp, E.kd)
        if tau is None:
            a = E.xd_ddot[:, k] + E.kd * edot + E.kp * e - jd
            y = np.zeros_like(a)
            for i in np.flatnonzero(self.alive & (self.state_code == 0)).tolist():
                try:
                    y[i] = ctl.solve(J[i], a[i])
                except np.linalg.LinAlgError as exc:
                    self._kill(i, f"episode {E.episodes[i].name}: {exc}")
            tau = ctl.matvec(M, y) + nvec + tf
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
            tb = ctl.law_b_batch(take(M, b, 0), take(nvec, b, 0), take(tf, b, 0), take(J[:, :3], b, 0),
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
            tc = ctl.law_c_batch(g, r, E.lc_gain, E.damping * mom if E.damped else None)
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

    def __init__(self, E, dt, n, substeps, aba, record=RECORDS, euler=False):
        N = E.N
        self.norm_e = np.zeros((n, N)) if euler else None  # the forward-Euler shadow's ||r||
        self.obs_consts = None
        self.E, self.dt, self.n, self.substeps = E, dt, n, substeps
        self.pool = pin.ModelPool(E.plants[0].model, 1) if aba == "pool" else None
        self.aba_into = _aba_into(E, self.pool)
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
        # with tau_c: the period means of the contact torque (Trace.tau_c_mean), and the
        # periods that have a fast contact (their mean by quadrature)
        self.tc_mean = np.zeros((n, N, 6)) if "tau_c" in self.rec else None
        self.fast_k = np.zeros((n, N), bool) if "tau_c" in self.rec else None
        self.p0 = np.zeros((N, 6))
        self.ideal = E.ideal if E.ideal.any() else None
        self.ideal_col = None if self.ideal is None else E.ideal[:, None]
        self.norm = np.zeros((n, N))
        self.codes = np.zeros((n, N), np.int8)
        self.force = np.zeros((n, N))
        self.contacts = ContactSet(E.contacts, [p.model for p in E.plants], E.pdata, np.arange(n) * dt, dt)
        self.sens = E.sensor_arrays(dt)
        noise, res, inv, quant, _, _ = self.sens
        qm2 = encoder_batch(self.q - 2 * dt * self.v, 0, noise, res, inv, quant)
        self.qm1 = encoder_batch(self.q - dt * self.v, 0, noise, res, inv, quant)
        self.d_prev, self.vf = self.qm1 - qm2, self.v.copy()
        # the episodes with a fast contact: {episode: fast_contacts(...)}, and when any may act
        self.fast = {i: f for i, cs in enumerate(E.contacts) if (f := fast_contacts(cs, dt, substeps))}
        every = [c for f in self.fast.values() for c, _ in f]
        self.fast_window = (min((c.start - dt for c in every), default=math.inf),
                            max((c.t_end for c in every), default=-math.inf))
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
        for name in ("S", "r", "beta", "tau_prev", "S_e", "r_e"):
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
                vv = np.einsum("ni,ni->n", self.v, self.v)
                for i in np.flatnonzero(self.alive & ~np.isfinite(vv)).tolist():
                    self._kill(i, f"episode {E.episodes[i].name}: the simulation diverged at t = {t:.4f} s")

    def step_plant(self, k, t, tau, tc, has):
        """One period of the true plants: batched RK4, one step, or ``nsub`` steps for the
        episodes whose fast contact (or ``substeps``) asks for them (batched per ``nsub``).
        With ``tau_c`` recorded, the period mean of a fast contact's torque first (at the
        sample's ``q``)."""
        E, dt = self.E, self.dt
        nsub = {}
        if self.fast_window[0] < t < self.fast_window[1]:
            for i, fast in self.fast.items():
                ns = period_substeps(fast, t, dt, self.substeps)
                if ns > self.substeps:
                    nsub[i] = ns
            if self.tc_mean is not None:
                for i in nsub:  # (each asks for more than the run's sub-steps)
                    if self.alive[i]:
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
            _rk4_all(self, t, tau, tc, has)
            return
        single = self.alive.copy()
        if nsub:
            single[list(nsub)] = False
        if single.any():
            _rk4_batch(self, t, tau, tc, has, single, single.all())

    def traces(self, times, substeps, opts):
        """One :class:`.trace.Trace` per episode, each cut to its own samples, with what the
        audits read besides the samples (``opts``: per episode, ``euler``, ``probe``,
        ``watch``, ``null``; see :func:`simulate`) computed from its records
        (:func:`audited`)."""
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
            if "e" in got:  # the measured ZYX pitch of every sample (the watch's)
                pitch = E.xd[i, :m, 4] - got["e"][:, 4]
            mean = None
            if tc_mean is not None:
                mean = tc_mean[:m, i].copy()
                mean[-1] = 0.0  # (a run's last period is never integrated)
            K = E.K[i].copy()
            p0 = self.p0[i].copy()
            state = self.codes[:m, i].copy()
            trace = Trace(
                name=ep.name, dt=self.dt, t=times[:m], state=state, norm_r=self.norm[:m, i].copy(),
                norm_r_no_initial_momentum=(None if "r" not in got else
                                            norm_without_initial_momentum(got["r"], K, self.dt, p0)),
                norm_r_euler=self.norm_e[:m, i].copy() if opts["euler"][i] else None,
                p0=p0, force=self.force[:m, i].copy(), null_space_accel=np.full(m, np.nan),
                transitions=tuple(x for x in self.transitions[i] if x.k < m),
                t_stop=(None if "qdot_m" not in got else
                        stop_time(ep, times[:m], state, got["qdot_m"])),
                integration_error=0.0, integration_probes=0, observer_gain=K,
                limits=joint_limits(E.plants[i].robot), tau_c_mean=mean,
                watch={"k": [], "sigma_min": [], "pitch": pitch}, error=self.errors[i],
                **{key: got.get(key) for key in RECORDS})
            if not trace.error:
                trace = audited(trace, E.plants[i], ep, substeps=substeps,
                                probe_every=opts["probe"][i], watch_every=opts["watch"][i],
                                in_b=(got["q_m"], got["tau_null"]) if opts["null"][i] else None)
            out.append(trace)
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
    for i in rows.tolist():  # (the world convention: abaInParallel's bits)
        out[i] = aba(E.plants[i].model, E.pdata[i], q[i], v[i], tt[i], convention=_WORLD)
    return out


def _aba_into(E, pool):
    """``into(q, v, tau, out)``: the plants' ABA of every episode (N, 6) written into ``out``
    -- ``pin.abaInParallel`` over ``pool`` (its (6, N) Fortran arrays are the transposes of
    C-ordered (N, 6) ones), or ``pin.aba`` per episode in the world convention (the same
    bits)."""
    if pool is not None:
        par = pin.abaInParallel

        def into(q, v, tt, out):
            par(1, pool, q.T, v.T, tt.T, out.T)

        return into
    aba, world = pin.aba, _WORLD
    rows = [(p.model, d) for p, d in zip(E.plants, E.pdata)]
    if len(rows) == 1:
        (m, d), = rows

        def into(q, v, tt, out):
            out[0] = aba(m, d, q[0], v[0], tt[0], convention=world)

        return into

    def into(q, v, tt, out):
        for i, (m, d) in enumerate(rows):
            out[i] = aba(m, d, q[i], v[i], tt[i], convention=world)

    return into


def _rk4_all(L, t, tau, tc, has):
    """:func:`_rk4_batch` of every episode (the common period), the friction and the ABA
    calls inlined, each ABA writing into a preallocated (N, 6) array (:func:`_aba_into`),
    the stage states and torques into preallocated arrays, the step's constants as (N, 6)
    arrays (a Python-float operand costs NumPy a scalar conversion per call), the new
    state written into ``L.q``, ``L.v``: the same operations as :func:`_rk4_batch`, the
    same bits, less glue."""
    E, contacts = L.E, L.contacts
    fv, fc, inv = E.fv, E.fc, E.inv_vs
    aba = L.aba_into
    q, v = L.q, L.v
    if L.stage_buffers is None:  # reused every period
        h = L.dt
        L.stage_buffers = ([np.empty(q.shape) for _ in range(10)],
                           [np.full(q.shape, c) for c in (h / 2, h, h / 6, h * h / 6)])
    (a1, a2, a3, a4, qs, v2, v3, tmp, tt, ft), (H2, H, H6, HH6) = L.stage_buffers
    h = L.dt
    mul, add = np.multiply, np.add
    net_torque(tau, fv, fc, inv, v, tt, ft)
    if has is not None:
        tt += tc
    aba(q, v, tt, a1)
    with_contacts = bool(contacts.candidates)

    def stage(ts, qs, vs, out):
        """The accelerations at a later stage (its contacts evaluated there) into ``out``."""
        net_torque(tau, fv, fc, inv, vs, tt, ft)
        if with_contacts:
            act = contacts.acting(ts)
            if act:
                contacts.torques(ts, qs, act, tt=tt)
        aba(qs, vs, tt, out)

    t2 = t + h / 2
    add(v, mul(H2, a1, out=tmp), out=v2)  # v + h/2 a1
    add(q, mul(H2, v, out=tmp), out=qs)  # q + h/2 v
    stage(t2, qs, v2, a2)
    add(v, mul(H2, a2, out=tmp), out=v3)  # v + h/2 a2
    add(q, mul(H2, v2, out=tmp), out=qs)  # q + h/2 v2
    stage(t2, qs, v3, a3)
    add(q, mul(H, v3, out=tmp), out=qs)  # q + h v3
    add(v, mul(H, a3, out=tmp), out=v2)  # v + h a3
    stage(t + h, qs, v2, a4)
    # q + h v + h^2/6 (a1 + a2 + a3);  v + h/6 ((a1 + a4) + 2 (a2 + a3)), 2 x as x + x (exact)
    add(add(a1, a2, out=v2), a3, out=v2)
    add(q, mul(H, v, out=tmp), out=qs)
    add(qs, mul(HH6, v2, out=tmp), out=q)
    add(a2, a3, out=v3)
    add(add(a1, a4, out=a4), add(v3, v3, out=v3), out=v3)
    add(v, mul(H6, v3, out=tmp), out=v)


def _rk4_batch(L, t, tau, tc, has, mask, full):
    """One classical RK4 step over the period for the episodes of ``mask``; the others keep
    their state."""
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
    array), batched (the contacts at every stage, the one at ``(t, q)`` known: ``tc``
    (N, 6) where ``has``, else none acts then); the others keep their state."""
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
