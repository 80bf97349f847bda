"""Audits and metrics of one simulated episode (pure functions of its trace).

* :func:`replay_audit` -- re-run the reference transition rules
  (:func:`~.statemachine.replay`) over the recorded ``||r||`` and compare
  with the recorded states sample by sample; check every recorded
  transition's condition at its sample.
* :func:`residual_audit` -- ``r`` against the first-order response of eq.
  (10), ``rdot = K (tau_c - r)``, driven by the true ``tau_c`` known in
  simulation.
* :func:`control_audit` -- tracking in A, bounded position error in B,
  null-space property of law B at every B sample, time to stop in C.
* :func:`episode_metrics` -- detection delay, transition times, peak force,
  false alarms, switches, noise floor.

Examples
--------
>>> import numpy as np
>>> first_order_response(np.ones((3, 1)), np.array([10.0]), 0.1).round(4).tolist()
[[0.0], [0.6667], [0.8889]]
"""

from __future__ import annotations

import numpy as np

from robocheck.analyses.arm6r.statemachine import condition_holds, matches_expected, replay, visited
from robocheck.analyses.arm6r.trace import STATE_NAMES  # noqa: F401  (re-exported)

#: the largest end-effector acceleration the null-space torque may cause [m/s^2]
NULL_SPACE_TOL = 1e-9


def states_of(trace) -> list[str]:
    """The state letter of every sample of a :class:`.trace.Trace`."""
    return trace.states()


def first_order_response(tau_c, K, dt) -> np.ndarray:
    """Eq. (10) discretised by the trapezoidal rule, from ``r(0) = 0``.

    ``r_k (1 + K dt/2) = r_{k-1} (1 - K dt/2) + K dt/2 (tau_c,k-1 + tau_c,k)``;
    ``tau_c`` (n, m) [N m], ``K`` (m,) [1/s], ``dt`` [s]; returns (n, m).
    """
    tau_c = np.asarray(tau_c, float)
    K = np.asarray(K, float)
    a = (1 - K * dt / 2) / (1 + K * dt / 2)
    b = (K * dt / 2) / (1 + K * dt / 2)
    r = np.zeros_like(tau_c)
    for k in range(1, len(tau_c)):
        r[k] = a * r[k - 1] + b * (tau_c[k - 1] + tau_c[k])
    return r


def replay_audit(trace, episode) -> dict:
    """Re-run :func:`.statemachine.replay` over the recorded ``||r||``: the same state
    at every sample, and every recorded transition's condition true at its sample."""
    th = episode.thresholds
    recorded = trace.states()
    replayed = replay(trace.norm_r, th, episode.b_to_a)
    bad = [k for k, (a, b) in enumerate(zip(recorded, replayed)) if a != b]
    failed_tr = []
    for tr in trace.transitions:
        k = tr.k
        before = recorded[k - 1] if k > 0 else "A"
        ok = (condition_holds(tr.condition, trace.norm_r[k], th)
              and before == tr.from_state and recorded[k] == tr.to_state)
        if not ok:
            failed_tr.append(tr.t)
    # every change of the recorded state is a recorded transition
    changes = sum(1 for k in range(1, len(recorded)) if recorded[k] != recorded[k - 1])
    return {
        "passed": not bad and not failed_tr and changes == len(trace.transitions),
        "samples": len(recorded),
        "mismatched_samples": len(bad),
        "first_mismatch_t": float(trace.t[bad[0]]) if bad else None,
        "transitions_checked": len(trace.transitions),
        "transitions_failed": failed_tr,
    }


def residual_audit(trace, episode) -> dict:
    """``r`` against :func:`first_order_response` of the true ``tau_c``, within the
    episode's tolerance; the reference response is returned as ``r_ref`` (n, 6)."""
    r_ref = first_order_response(trace.tau_c, trace.observer_gain, trace.dt)
    err = np.linalg.norm(trace.r - r_ref, axis=1)
    peak = float(np.linalg.norm(trace.tau_c, axis=1).max())
    tol = float(episode.audit.residual_tolerance) + float(
        episode.audit.residual_relative_tolerance) * peak
    k = int(np.argmax(err))
    return {
        "passed": bool(err.max() <= tol),
        "max_error": float(err.max()),
        "max_error_t": float(trace.t[k]),
        "rms_error": float(np.sqrt(np.mean(err ** 2))),
        "tolerance": tol,
        "peak_tau_c": peak,
        "r_ref": r_ref,
    }


def _contact_windows(episode, trace) -> list[tuple[float, float]]:
    return [(c.start, min(c.t_end, trace.t[-1] + 1.0)) for c in episode.contacts]


def quiet_mask(trace, episode) -> np.ndarray:
    """Samples with no contact acting now or within ``5 / min(K)`` before (residual settled), in A."""
    t = trace.t
    settle = 5.0 / float(np.min(trace.observer_gain))
    quiet = np.ones(len(t), bool)
    for a, b in _contact_windows(episode, trace):
        quiet &= ~((t > a) & (t < b + settle))
    quiet &= trace.force == 0
    quiet &= trace.state == 0
    return quiet


def control_audit(trace, episode) -> dict:
    """Tracking in A (away from contacts and recoveries), bounded position error
    in B, the null-space property at every B sample, a stop in C."""
    au = episode.audit
    t, st, e = trace.t, trace.state, trace.e
    ep = np.linalg.norm(e[:, :3], axis=1)
    eo = np.max(np.abs(e[:, 3:]), axis=1)
    # A: tracking away from contacts and from the recovery after B -> A
    inA = quiet_mask(trace, episode)
    for tr in trace.transitions:
        if tr.from_state == "B" and tr.to_state == "A":
            inA &= ~((t >= tr.t) & (t < tr.t + 1.0))
    inB = st == 1
    inC = st == 2
    res = {"tracking_samples_A": int(inA.sum())}
    res["max_position_error_A"] = float(ep[inA].max()) if inA.any() else None
    res["max_orientation_error_A"] = float(eo[inA].max()) if inA.any() else None
    okA = not inA.any() or (res["max_position_error_A"] <= au.tracking_tolerance
                            and res["max_orientation_error_A"] <= au.orientation_tolerance)
    res["max_position_error_B"] = float(ep[inB].max()) if inB.any() else None
    res["max_orientation_error_B"] = float(eo[inB].max()) if inB.any() else None
    okB = not inB.any() or res["max_position_error_B"] <= au.position_tolerance_b
    null = trace.null_space_accel[inB]
    res["null_space_max"] = float(null.max()) if inB.any() else None
    res["null_space_samples"] = int(inB.sum())
    okN = not inB.any() or res["null_space_max"] <= NULL_SPACE_TOL
    if inC.any():
        t_c = float(t[np.argmax(inC)])
        res["t_enter_C"] = t_c
        res["t_stop"] = trace.t_stop
        res["time_to_stop"] = None if trace.t_stop is None else trace.t_stop - t_c
        okC = trace.t_stop is not None
    else:
        okC = True
    res.update({"passed_A": bool(okA), "passed_B": bool(okB), "passed_null_space": bool(okN),
                "passed_C": bool(okC)})
    res["passed"] = bool(okA and okB and okN and okC)
    return res


def episode_metrics(trace, episode) -> dict:
    """Detection delay, transition times, switches, peak force, false alarms, noise floor."""
    th = episode.thresholds
    t, nr = trace.t, trace.norm_r
    wins = _contact_windows(episode, trace)
    m: dict = {}
    t0 = min((a for a, _ in wins), default=None)
    m["contact_start"] = t0
    if t0 is not None:
        hit = np.nonzero((t >= t0) & (nr >= th.r_low))[0]
        m["t_detect"] = float(t[hit[0]]) if hit.size else None
        m["detection_delay"] = float(t[hit[0]] - t0) if hit.size else None
    else:
        m["t_detect"] = m["detection_delay"] = None
    m["transition_times"] = [tr.t for tr in trace.transitions]
    m["switches"] = len(trace.transitions)
    m["peak_force"] = float(trace.force.max())
    quiet = quiet_mask(trace, episode)
    above = quiet & (nr >= th.r_low)
    m["false_alarms"] = int(np.sum(above[1:] & ~above[:-1]) + (1 if above[0] else 0))
    m["noise_floor"] = float(nr[quiet].max()) if quiet.any() else None
    m["noise_floor_rms"] = float(np.sqrt(np.mean(nr[quiet] ** 2))) if quiet.any() else None
    m["noise_floor_over_r_low"] = (m["noise_floor"] / th.r_low) if quiet.any() else None
    m["t_stop"] = trace.t_stop
    m["duration"] = float(t[-1])
    m["integration_error"] = trace.integration_error
    m["integration_probes"] = trace.integration_probes
    return m


def audit_episode(trace, episode, resid=None) -> dict:
    """All audits of one episode; ``passed`` only if each passes and the states match.

    ``resid`` is :func:`residual_audit`'s result if the caller already has it.
    """
    seq = visited(trace.states())
    expected_ok = matches_expected(seq, episode.expected_states)
    rep = replay_audit(trace, episode)
    resid = resid if resid is not None else residual_audit(trace, episode)
    ctrl = control_audit(trace, episode)
    return {
        "passed": bool(expected_ok and rep["passed"] and resid["passed"] and ctrl["passed"]),
        "expected_states_matched": bool(expected_ok),
        "replay": rep,
        "residual": {k: v for k, v in resid.items() if k != "r_ref"},
        "control": ctrl,
    }


def model_crosscheck(robot, qs, vs, h: float = 1e-6) -> dict:
    """Cross-check the kernels at given states (e.g. samples of a trace).

    * the analytic Jacobian against central differences of ``(f_p, f_phi)``;
    * ``Jdot qdot`` against central differences of ``J`` along ``qdot``;
    * ``M qdd + C qd + g`` against Pinocchio's RNEA, for a random ``qdd``;
    * ``Mdot = C + C^T`` (the property the residual's ``C^T qdot`` rests on),
      ``Mdot`` from central differences of ``M`` along ``qdot``.

    Returns the largest absolute error of each, relative to the size of the
    quantity (``max |a - b| / max(1, max |b|)``).
    """
    import pinocchio as pin

    from robocheck.analyses.arm6r.robot import coriolis_matrix, gravity_torques, inertia_matrix
    from robocheck.analyses.arm6r.task import analytic_jacobian, jdot_qdot, task_pose

    data = robot.new_data()
    rng = np.random.default_rng(0)
    err_j = err_jd = err_dyn = err_skew = 0.0
    for q, v in zip(qs, vs):
        q, v = np.asarray(q, float), np.asarray(v, float)
        J = analytic_jacobian(robot, data, q)
        Jfd = np.empty((6, 6))
        for i in range(6):
            e = np.zeros(6)
            e[i] = h
            d = task_pose(robot, data, q + e) - task_pose(robot, data, q - e)
            d[3:] = (d[3:] + np.pi) % (2 * np.pi) - np.pi
            Jfd[:, i] = d / (2 * h)
        err_j = max(err_j, float(np.max(np.abs(J - Jfd)) / max(1.0, np.max(np.abs(Jfd)))))
        Jd = (analytic_jacobian(robot, data, q + h * v) - analytic_jacobian(robot, data, q - h * v)) / (2 * h)
        ref = Jd @ v
        err_jd = max(err_jd, float(np.max(np.abs(jdot_qdot(robot, data, q, v) - ref))
                                   / max(1.0, np.max(np.abs(ref)))))
        a = rng.normal(size=6)
        lhs = (inertia_matrix(robot, data, q) @ a + coriolis_matrix(robot, data, q, v) @ v
               + gravity_torques(robot, data, q))
        rhs = pin.rnea(robot.model, robot.new_data(), q, v, a)
        err_dyn = max(err_dyn, float(np.max(np.abs(lhs - rhs)) / max(1.0, np.max(np.abs(rhs)))))
        Mdot = (inertia_matrix(robot, data, q + h * v) - inertia_matrix(robot, data, q - h * v)) / (2 * h)
        C = coriolis_matrix(robot, data, q, v)
        err_skew = max(err_skew, float(np.max(np.abs(Mdot - C - C.T))
                                       / max(1.0, np.max(np.abs(Mdot)))))
    return {"jacobian_fd": err_j, "jdot_qdot_fd": err_jd, "dynamics_rnea": err_dyn,
            "mdot_c_ct_fd": err_skew, "samples": len(qs)}
