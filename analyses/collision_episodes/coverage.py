"""Studies of the Exercise 2 statements no other claim covered (issue 10, item 2).

Each study is a set of :class:`.studies.StudyJob` runs through the same
``ctx.map`` as the episodes (planned by :func:`plan_coverage`); the worker
reduces each trace to a few numbers by :data:`OUTCOMES` (``fn(trace, job)``),
and :mod:`.coverage_claims` turns the rows into claims.  The studies:

* ``spread`` -- a static push held at a few contact sites (the arm kept in A):
  the simulated steady ``||r||`` against Pinocchio's ``||J_c^T F||``;
* ``eq13`` / ``eq13-nog`` -- the C episode with law (13) as printed and
  without ``g`` (ideal, realistic, seeds; ``eq13`` also sweeps the impact);
* ``damping`` -- law (13)'s joint damping swept (ideal sensing), the
  episode's sensing and seeds against ``d = 0``;
* ``large-k`` -- the observer gain K swept, ideal and realistic sensing;
* ``floor`` / ``floor-mismatch`` -- free motion and the mismatched model,
  ideal sensing, ``study_seeds`` seeds, noise and filter swept;
* ``linear`` -- free motion after a step ``delta`` of the desired pose:
  (11)'s closed loop against the closed form of ``e'' + K_D e' + K_P e = 0``;
* ``b-to-c`` -- the growing contact, its wall stiffness swept;
* ``drift`` -- law B's parts one at a time, ideal sensing: ``tau_0 = K_r r``
  or 0, with or without null-space gravity compensation and damping.

Studies other than ``floor`` run at most :data:`COVER_SEEDS` seeds
(``study_seeds`` caps it), so the whole set adds about 130 simulated seconds
(the existing studies: about 255).

A law is changed by a controller variant (:func:`make_controller`, named in
:attr:`.plan.Job.controller`), never by patching a module.

>>> delta_pose(1.0).round(3).tolist()
[0.01, -0.01, 0.01, 0.02, -0.02, 0.02]
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import ClassVar

import numpy as np

from robocheck.analyses.arm6r import control as ctl

#: the seeds of a coverage study (``study_seeds`` caps it); the floor study uses ``study_seeds``
COVER_SEEDS = 3
#: the sweeps: (study, factor, values)
SWEEPS = {
    "eq13": (("force_scale", (1.0, 1.5, 2.0, 3.0)),),
    "damping": (("damping", (0.0, 2.0, 5.0, 10.0, 20.0, 40.0)),),
    "large-k": (("observer_gain", (10.0, 20.0, 50.0, 100.0, 200.0, 500.0)),),
    "floor": (("noise_std", (0.0, 5e-7, 2e-6, 5e-6)), ("velocity_filter_hz", (0.0, 100.0, 300.0))),
    # each part of the model error alone, ideal sensing: what each leaves in (9)
    "floor-mismatch": (("mismatch_part", ("masses only", "friction only")),),
    "linear": (("step_scale", (0.3, 1.0, 3.0)), ("gain_scale", (0.5, 1.0, 2.0)),
               ("control_rate", (1000.0, 2000.0, 4000.0))),
    "b-to-c": (("stiffness", (100.0, 250.0, 500.0, 1000.0)),),
}
#: every this many samples of B the drift study keeps its drift and peak speed so far
DRIFT_EVERY = 10
#: law B's parts of the drift study: (tau_0 = K_r r?, null-space gravity compensation?, d_0 [1/s])
DRIFT_LAWS = {"printed": (True, False, 0.0), "tau_0 = 0": (False, False, 0.0),
              "+ null gravity comp.": (True, True, 0.0), "tau_0 = 0, + null gravity comp.": (False, True, 0.0),
              "+ null damping": (True, False, 20.0),
              "tool (both)": (True, True, 20.0), "tau_0 = 0, both": (False, True, 20.0)}
#: the desired-pose step of the linear study at scale 1 [m, m, m, rad, rad, rad]
DELTA = (0.01, -0.01, 0.01, 0.02, -0.02, 0.02)
#: how long the static pushes of the spread check are held [s], and the ramp
SPREAD_HOLD, SPREAD_RISE = 0.25, 0.05
#: the reaction window after entering C [s]
REACTION_WINDOW = 0.1
#: how long after entering C the gravity bias is measured [s]
BIAS_WINDOW = 0.3


def delta_pose(scale: float) -> np.ndarray:
    """The desired-pose step of the linear study, times ``scale``."""
    return scale * np.asarray(DELTA, float)


# -- controller variants --------------------------------------------------------------


class WithoutGravityInC(ctl.ToolController):
    """Law (13) without ``g``: ``tau = K_r r - d M qdot`` (the defect the text warns of)."""

    name = "no-g-in-c"

    def law_c(self, g, r, qdot, M):
        return ctl.law_c(np.zeros_like(g), r, self.reaction_gain, qdot, self.damping, M)


@dataclass(frozen=True, eq=False)
class LawBParts(ctl.ToolController):
    """Law B with each part chosen: ``tau_0 = K_r r`` or 0, null-space gravity
    compensation on or off, the self-motion damping ``d_0`` (see :data:`DRIFT_LAWS`)."""

    name: ClassVar[str] = "law-b-parts"
    reaction_in_b: bool = True

    def law_b(self, M, n, tau_f, Jp, jpdqd, ep, epdot, pd_ddot, r, p):
        tau0 = (self.reaction_gain * r if self.reaction_in_b else 0.0 * r) - self.null_damping * p
        return ctl.law_b(M, n, tau_f, Jp, jpdqd, ep, epdot, pd_ddot, self.kp_pos, self.kd_pos,
                         tau0, self.compensate_null)

    def law_b_terms(self) -> tuple[float, float, bool]:
        return (self.reaction_gain if self.reaction_in_b else 0.0, self.null_damping,
                self.compensate_null)


class DesiredStep:
    """The episode's controller with the desired pose shifted by ``delta`` from t = 0:
    law (11) sees ``e + delta``; its closed loop is ``e'' + K_D e' + K_P e = 0`` for
    that error."""

    def __init__(self, base, delta):
        self.base, self.delta = base, np.asarray(delta, float)
        self.name = f"{base.name} + step"

    def law_a(self, M, n, tau_f, J, jdqd, e, edot, xd_ddot):
        return self.base.law_a(M, n, tau_f, J, jdqd, e + self.delta, edot, xd_ddot)

    def law_b(self, M, n, tau_f, Jp, jpdqd, ep, epdot, pd_ddot, r, p):
        return self.base.law_b(M, n, tau_f, Jp, jpdqd, ep + self.delta[:3], epdot, pd_ddot, r, p)

    def law_c(self, g, r, qdot, M):
        return self.base.law_c(g, r, qdot, M)


def make_controller(spec: tuple, control):
    """The controller a job's ``controller`` spec names, built from the episode's gains:
    ``("no-g-in-c",)``, ``("law-b", reaction, compensate, d0)``, ``("step", delta...)``."""
    kind = spec[0]
    if kind == "no-g-in-c":
        return WithoutGravityInC.from_spec(control)
    if kind == "law-b":
        return replace(LawBParts.from_spec(replace(control, null_gravity_compensation=float(spec[2]),
                                                   null_damping=float(spec[3]))),
                       reaction_in_b=bool(spec[1]))
    if kind == "step":
        return DesiredStep(ctl.controller_for(control), spec[1:])
    raise ValueError(f"unknown controller variant {kind!r}")


# -- planning ------------------------------------------------------------------------


def coverage_bases(episodes, b_ep, ret) -> dict:
    """``{study: (base episode or None, duration or None)}`` of the coverage studies.

    ``b_ep`` the B episode (eq12's), ``ret`` the strongest contact that ends
    and goes B -> A (the decay study's).
    """
    from robocheck.analyses.collision_episodes.plan import exact_model

    direct = next((e for e in episodes if tuple(e.expected_states[:2]) == ("A", "C") and e.contacts),
                  None) or next((e for e in episodes if "C" in e.expected_states and e.contacts), None)
    free = [e for e in episodes if not e.contacts and e.trajectory.mode == "rest"]
    plain = next((e for e in free if exact_model(e)), None)
    mism = next((e for e in free if not exact_model(e)), None)
    seq_bc = next((e for e in episodes if any(a == "B" and b == "C" for a, b in
                                              zip(e.expected_states, e.expected_states[1:]))), None)

    def cut(ep, after):
        return None if ep is None else min(ep.duration, after)

    t_c = None if direct is None else min(c.start for c in direct.contacts)
    t_end = None if ret is None else max(c.t_end for c in ret.contacts)
    return {
        "spread": (ret or b_ep, None),
        "eq13": (direct, cut(direct, (t_c or 0) + 0.5)),
        "eq13-nog": (direct, cut(direct, (t_c or 0) + 0.5)),
        "damping": (direct, cut(direct, (t_c or 0) + 1.2)),
        "large-k": (ret, cut(ret, (t_end or 0) + 0.1)),
        "floor": (plain, cut(plain, 0.6)),
        "floor-mismatch": (mism, cut(mism, 0.9)),
        "linear": (plain, cut(plain, 0.5)),
        "b-to-c": (seq_bc, cut(seq_bc, 1.5)),
        "drift": (None if b_ep is None else replace(b_ep, control=replace(b_ep.control, law_b="printed")),
                  None),
    }


def cover_variant(ep, factor: str, value):
    """The episode with one factor of :data:`SWEEPS` changed (the others: :func:`.studies.variant`)."""
    from robocheck.analyses.collision_episodes.studies import variant

    if factor == "damping":
        return replace(ep, control=replace(ep.control, damping=float(value)))
    if factor == "stiffness":
        return replace(ep, contacts=tuple(replace(c, stiffness=float(value)) if c.profile == "spring"
                                          else c for c in ep.contacts))
    if factor in ("step_scale", "control_rate"):
        return ep
    if factor == "mismatch_part":  # one part of the episode's model error, the other exact
        m = ep.mismatch
        return replace(ep, mismatch=replace(m, friction_scale=1.0) if value == "masses only"
                       else replace(m, mass_scale=1.0))
    if factor == "force_scale-passive":  # the impact alone: no reaction (K_r = 0)
        ep = variant(ep, "force_scale", value)
        return replace(ep, control=replace(ep.control, reaction_gain=0.0))
    return variant(ep, factor, value)


def _controller(study: str, factor: str, value) -> tuple:
    if study == "eq13-nog":
        return ("no-g-in-c",)
    if study == "linear":
        return ("step", *delta_pose(value if factor == "step_scale" else 1.0).tolist())
    if study == "drift":
        return ("law-b", *DRIFT_LAWS[value])
    return ()


def spread_cases(ep) -> list[tuple]:
    """The sites of the simulated spread check: ``(label, link, point, force)``; the
    episode's own contact, and the same force magnitude at the link's origin along
    world +x and -y (links the episode names exist on any robot it runs on)."""
    c = ep.contacts[0]
    F = float(np.linalg.norm(c.force))
    return [("episode's site", c.link, tuple(c.point), tuple(c.force)),
            ("link origin, +x", c.link, (0.0, 0.0, 0.0), (F, 0.0, 0.0)),
            ("link origin, -y", c.link, (0.0, 0.0, 0.0), (0.0, -F, 0.0))]


def spread_episode(ep, link, point, force):
    """A static push on a held pose: no desired motion, thresholds out of reach (the
    arm stays in A at its configuration), one ramp held :data:`SPREAD_HOLD`."""
    from robocheck.analyses.arm6r.episodes import ContactSpec, TrajectorySpec
    from robocheck.analyses.arm6r.statemachine import Thresholds

    th = ep.thresholds
    push = ContactSpec(link=link, profile="ramp", point=point, force=force, start=0.05,
                       rise=SPREAD_RISE, hold=SPREAD_HOLD + 0.1, fall=SPREAD_RISE)
    return replace(ep, name=f"{ep.name}-push-{link}", duration=0.05 + SPREAD_RISE + SPREAD_HOLD,
                   contacts=(push,), trajectory=TrajectorySpec((0.0,) * 6, 0.5, "rest"),
                   thresholds=Thresholds(1e6 * th.r_low, 1e6 * th.r_mild, 1e6 * th.r_severe))


def plan_coverage(params, bases: dict, job_for) -> list:
    """The coverage study jobs (see the module docstring); ``job_for(ep, seed, ideal,
    duration, controller)`` makes the :class:`.plan.Job`."""
    from robocheck.analyses.collision_episodes.plan import episode_seed
    from robocheck.analyses.collision_episodes.studies import StudyJob, variant

    n_all = int(params["study_seeds"])
    out = []
    for study, (ep, duration) in bases.items():
        if ep is None or study not in OUTCOMES:
            continue
        seed0 = episode_seed(params["seed"], ep.name)
        if study == "spread":
            if ep.contacts:
                for label, link, point, force in spread_cases(ep):
                    out.append(StudyJob(study, "site", label, job_for(
                        spread_episode(ep, link, point, force), seed0, True, None, ())))
            continue
        if study == "drift":
            out += [StudyJob(study, "law", name, job_for(ep, seed0, True, duration,
                                                         _controller(study, "law", name)))
                    for name in DRIFT_LAWS]
            continue
        ctrl = _controller(study, "", None)
        n = n_all if study.startswith("floor") else min(n_all, COVER_SEEDS)
        out.append(StudyJob(study, "ideal", "exact", job_for(ep, seed0, True, duration, ctrl)))
        out.append(StudyJob(study, "realistic", "as given", job_for(ep, seed0, False, duration, ctrl)))
        for i in range(n):
            out.append(StudyJob(study, "seed", i, job_for(
                variant(ep, "seed", i), episode_seed(params["seed"] + 1 + i, ep.name), False,
                duration, ctrl)))
        if study == "damping":  # the reference d = 0 with the same sensing and seeds
            ref = cover_variant(ep, "damping", 0.0)
            out.append(StudyJob(study, "realistic-d0", "as given", job_for(ref, seed0, False, duration, ())))
            for i in range(n):
                out.append(StudyJob(study, "seed-d0", i, job_for(
                    variant(ref, "seed", i), episode_seed(params["seed"] + 1 + i, ep.name), False,
                    duration, ())))
        for factor, values in SWEEPS.get(study, ()):
            for v in values:
                ideal = study in ("damping", "large-k") or factor in ("stiffness", "control_rate",
                                                                       "mismatch_part")
                job = job_for(cover_variant(ep, factor, v), seed0, ideal, duration,
                              _controller(study, factor, v))
                if factor == "control_rate":
                    job = replace(job, control_rate=float(v))
                out.append(StudyJob(study, factor, v, job))
                # large K with the episode's sensing too (the chatter K buys); the impact
                # without reaction (what the impact alone does)
                extra = {"large-k": factor + "-realistic", "eq13": factor + "-passive"}.get(study)
                if extra:
                    out.append(StudyJob(study, extra, v, job_for(
                        cover_variant(ep, extra if study == "eq13" else factor, v), seed0,
                        False, duration, ())))
    return out


# -- outcomes: a trace reduced to numbers (in the worker) ----------------------------------


def _visited(trace) -> str:
    from robocheck.analyses.arm6r.statemachine import visited

    seq = visited(trace.states())
    return " ".join(seq[:8]) + (f" ... ({len(seq) - 1} switches)" if len(seq) > 8 else "")


def spread_outcome(trace, job) -> dict:
    """The steady ``||r||`` at the end of the held push, and ``||tau_c||`` there."""
    k = len(trace.t) - 1
    return {"metrics": {"norm_r_steady": float(trace.norm_r[k]),
                        "norm_tau_c_steady": float(np.linalg.norm(trace.tau_c[k])),
                        "q_end": trace.q[k].tolist(), "states": _visited(trace)}}


def _entry_C(trace):
    inC = np.nonzero(trace.state == 2)[0]
    return int(inC[0]) if inC.size else None


def reaction_outcome(trace, job) -> dict:
    """After entering C: the reaction (joint travel over :data:`REACTION_WINDOW`, peak
    speed), ``||r||`` at entry and its direction against the reaction's, the travel at
    :data:`BIAS_WINDOW` (for the gravity bias), the time to stop."""
    from robocheck.analyses.collision_episodes.worker import robot_for
    from robocheck.analyses.arm6r.robot import inertia_matrix

    k = _entry_C(trace)
    if k is None:
        return {"metrics": {"states": _visited(trace), "entered_C": False}}
    dt = trace.dt
    kw = min(len(trace.t) - 1, k + int(round(REACTION_WINDOW / dt)))
    kb = min(len(trace.t) - 1, k + int(round(BIAS_WINDOW / dt)))
    robot = robot_for(job.robot, job.ee_frame, job.locked)
    M = inertia_matrix(robot, robot.new_data(), trace.q[k])
    # the reaction law's own acceleration direction M^-1 K_r r (g cancelled), against the
    # joint travel it produced over the window
    a = ctl.solve(M, trace.r[k].copy())
    dq = trace.q[kw] - trace.q[k]
    cos = float(a.dot(dq) / (np.linalg.norm(a) * np.linalg.norm(dq) + 1e-300))
    speed = np.linalg.norm(trace.qdot[k:], axis=1)
    return {"metrics": {
        "states": _visited(trace), "entered_C": True, "t_enter_C": float(trace.t[k]),
        "norm_r_entry": float(trace.norm_r[k]), "peak_norm_r": float(trace.norm_r[k:].max()),
        "reaction_travel_rad": float(np.linalg.norm(dq)), "peak_speed_C": float(speed.max()),
        "direction_cosine": cos, "dq_bias": (trace.q[kb] - trace.q[k]).tolist(),
        "bias_window_s": float(trace.t[kb] - trace.t[k]),
        "time_to_stop": None if trace.t_stop is None else float(trace.t_stop - trace.t[k]),
        "time_in_C": float(trace.t[-1] - trace.t[k]), "end_speed": float(speed[-1]),
        "duration": float(trace.t[-1]), "residual_gap": residual_gap_curve(trace)[-1][1],
        "peak_tau_c": float(np.linalg.norm(trace.tau_c, axis=1).max())}}


def large_k_outcome(trace, job) -> dict:
    """The gap ``r - tau_c`` during the contact: its RMS relative to the RMS ``||tau_c||``
    (a jump of the force, where any finite K lags one sample, weighs only its 1/K
    transient) and its largest value; the quiet ``||r||`` floor before the contact (the
    chatter K buys); the states visited."""
    K = float(np.min(job.episode.control.observer_gain))
    tc = np.linalg.norm(trace.tau_c, axis=1)
    on = tc > 1e-9
    t0 = min(c.start for c in job.episode.contacts)
    quiet = trace.t < t0
    err = np.linalg.norm(trace.r - trace.tau_c, axis=1)
    rms = float(np.sqrt(np.mean(err[on] ** 2) / np.mean(tc[on] ** 2))) if on.any() else None
    return {"metrics": {"K": K, "peak_tau_c": float(tc.max()), "tracking_error": rms,
                        "max_gap_N_m": float(err[on].max()) if on.any() else None,
                        "quiet_floor": float(trace.norm_r[quiet].max()) if quiet.any() else None,
                        "switches": len(trace.transitions), "states": _visited(trace)}}


def floor_outcome(trace, job) -> dict:
    """The largest ``||r||`` of a run without contact (and when it occurs)."""
    k = int(np.argmax(trace.norm_r))
    return {"metrics": {"floor": float(trace.norm_r[k]), "at_t": float(trace.t[k]),
                        "states": _visited(trace)}}


def linear_outcome(trace, job) -> dict:
    """(11)'s closed loop after a step of the desired pose: the error ``e + delta`` in A
    against the closed form from ``e(0) + delta`` and ``e'(0)`` (relative to the largest
    initial component)."""
    from robocheck.analyses.collision_episodes.studies import closed_form_error

    delta = np.asarray(job.controller[1:], float)
    c = job.episode.control
    e = trace.e + delta
    inA = trace.state == 0
    last = int(np.argmin(inA)) if not inA.all() else len(inA)
    idx = np.arange(0, max(1, last), 5)
    edot0 = np.zeros(6)  # x_d and x start at rest: e'(0) = 0
    cf = closed_form_error(e[0], edot0, np.asarray(c.kp), np.asarray(c.kd), idx * trace.dt)
    scale = float(np.max(np.abs(e[0]))) or 1.0
    dev = np.abs(e[idx] - cf) / scale
    k = int(np.argmax(trace.norm_r))
    return {"metrics": {"relative_deviation": float(dev.max()), "stayed_in_A": bool(inA.all()),
                        "peak_norm_r": float(trace.norm_r[k]), "peak_norm_r_t": float(trace.t[k]),
                        "window_s": float(idx[-1] * trace.dt), "error_0": float(np.linalg.norm(e[0])),
                        "error_end": float(np.linalg.norm(e[idx[-1]])), "states": _visited(trace)}}


#: a switch B -> C is caused by the contact if the first-order response of the true tau_c
#: reached at least (1 - CAUSE_TOL) r_severe at the switch sample
CAUSE_TOL = 0.1


def b_to_c_outcome(trace, job) -> dict:
    """States visited, and whether the first-order response of the true ``tau_c`` passed
    r_severe while in B (a contact that grew far enough to ask for C)."""
    from robocheck.analyses.arm6r.audit import first_order_response

    th = job.episode.thresholds
    ref = np.linalg.norm(first_order_response(trace.tau_c, trace.observer_gain, trace.dt), axis=1)
    inB = trace.state == 1
    # the sample after each B sample too: the switch sample is already in C
    grew = bool(np.any(ref[inB | np.roll(inB, 1)] >= th.r_severe)) if inB.any() else False
    seq = _visited(trace).split()
    bc = any(a == "B" and b == "C" for a, b in zip(seq, seq[1:]))
    switch = next((x for x in trace.transitions if x.from_state == "B" and x.to_state == "C"), None)
    # the switch is the contact's doing if the first-order response of the true tau_c had
    # come up to r_severe by then (within CAUSE_TOL); else r crossed it for another reason
    # (a blow-up of the motion, a singularity): a spurious switch
    response = float(ref[switch.k]) if switch is not None else None
    caused = None if switch is None else bool(response >= (1 - CAUSE_TOL) * th.r_severe)
    return {"metrics": {"states": " ".join(seq), "visited_B": bool(inB.any()), "grew_past_r_severe_in_B": grew,
                        "reached_C_from_B": bc, "t_B_to_C": None if switch is None else switch.t,
                        "response_at_B_to_C": response, "norm_r_at_B_to_C":
                        None if switch is None else switch.norm_r, "caused_by_contact": caused,
                        "peak_tau_c": float(np.linalg.norm(trace.tau_c, axis=1).max())}}


def residual_gap_curve(trace, every: int = DRIFT_EVERY) -> list:
    """``[[t, largest ||r - r_ref|| so far]]`` every ``every`` samples: the residual against
    eq. (10)'s response to the true ``tau_c`` (:func:`~analyses.arm6r.audit.residual_reference`),
    whatever law produced the motion (r-law-independent)."""
    from robocheck.analyses.arm6r.audit import residual_reference

    ref = residual_reference(trace)
    gap = np.maximum.accumulate(np.linalg.norm(trace.r - ref, axis=1))
    ks = np.unique(np.append(np.arange(0, len(gap), every), len(gap) - 1))
    return np.column_stack([trace.t[ks], gap[ks]]).tolist()


def drift_outcome(trace, job) -> dict:
    """In B: position error, orientation drift, elbow travel, and the largest null-space
    joint speed (how fast the self-motion ran)."""
    inB = trace.state == 1
    if not inB.any():
        return {"metrics": {"states": _visited(trace), "visited_B": False}}
    ep_err = np.linalg.norm(trace.e[inB, :3], axis=1)
    eo = np.max(np.abs(trace.e[inB, 3:]), axis=1)
    kB = np.flatnonzero(inB)
    speed = np.linalg.norm(trace.qdot[kB], axis=1)
    # the drift and the peak speed so far, every DRIFT_EVERY samples of B: read at the moment
    # a run leaves the valid region (eq12-null-space)
    pick = np.arange(0, kB.size, DRIFT_EVERY)
    curve = np.column_stack([trace.t[kB[pick]], np.maximum.accumulate(eo)[pick],
                             np.maximum.accumulate(speed)[pick]])
    return {"metrics": {"states": _visited(trace), "visited_B": True, "t_enter_B": float(trace.t[kB[0]]),
                        "residual_gap_curve": residual_gap_curve(trace),
                        "peak_tau_c": float(np.linalg.norm(trace.tau_c, axis=1).max()),
                        "drift_curve": curve.tolist(),
                        "position_error_B_m": float(ep_err.max()), "orientation_drift_B_rad": float(eo.max()),
                        "elbow_travel_B_rad": float(np.ptp(trace.q[inB, 2])),
                        "peak_speed_B": float(np.linalg.norm(trace.qdot[inB], axis=1).max())}}


OUTCOMES = {"spread": spread_outcome, "eq13": reaction_outcome, "eq13-nog": reaction_outcome,
            "damping": reaction_outcome, "large-k": large_k_outcome, "floor": floor_outcome,
            "floor-mismatch": floor_outcome, "linear": linear_outcome, "b-to-c": b_to_c_outcome,
            "drift": drift_outcome}
