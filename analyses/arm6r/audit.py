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

from robocheck.analyses.arm6r.statemachine import Thresholds, condition_holds, matches_expected, replay, visited

STATE_NAMES = "ABC"


#: the largest end-effector acceleration the null-space torque may cause [m/s^2]
NULL_SPACE_TOL = 1e-9


def states_of(out) -> list[str]:
    """The state letter of every sample of a trace (``out["state"]`` holds 0, 1, 2)."""
    return [STATE_NAMES[s] for s in out["state"]]


def first_order_response(tau_c, K, dt) -> np.ndarray:
    """Eq. (10) discretised by the trapezoidal rule, from ``r(0) = 0``.

    ``r_k (1 + K dt/2) = r_{k-1} (1 - K dt/2) + K dt/2 (tau_c,k-1 + tau_c,k)``.
    """
    tau_c = np.asarray(tau_c, float)
    K = np.asarray(K, float)
    a = (1 - K * dt / 2) / (1 + K * dt / 2)
    b = (K * dt / 2) / (1 + K * dt / 2)
    r = np.zeros_like(tau_c)
    for k in range(1, len(tau_c)):
        r[k] = a * r[k - 1] + b * (tau_c[k - 1] + tau_c[k])
    return r


def replay_audit(out, spec) -> dict:
    th = Thresholds(**spec["thresholds"])
    recorded = states_of(out)
    replayed = replay(out["norm_r"], th, spec["b_to_a"])
    bad = [k for k, (a, b) in enumerate(zip(recorded, replayed)) if a != b]
    failed_tr = []
    for tr in out["transitions"]:
        k = tr["k"]
        before = recorded[k - 1] if k > 0 else "A"
        ok = (condition_holds(tr["condition"], out["norm_r"][k], th)
              and before == tr["from"] and recorded[k] == tr["to"])
        if not ok:
            failed_tr.append(tr["t"])
    # every change of the recorded state is a recorded transition
    changes = sum(1 for k in range(1, len(recorded)) if recorded[k] != recorded[k - 1])
    return {
        "passed": not bad and not failed_tr and changes == len(out["transitions"]),
        "samples": len(recorded),
        "mismatched_samples": len(bad),
        "first_mismatch_t": float(out["t"][bad[0]]) if bad else None,
        "transitions_checked": len(out["transitions"]),
        "transitions_failed": failed_tr,
    }


def residual_audit(out, spec) -> dict:
    r_ref = first_order_response(out["tau_c"], out["observer_gain"], out["dt"])
    err = np.linalg.norm(out["r"] - r_ref, axis=1)
    peak = float(np.linalg.norm(out["tau_c"], axis=1).max())
    tol = float(spec["audit"]["residual_tolerance"]) + float(
        spec["audit"]["residual_relative_tolerance"]) * peak
    k = int(np.argmax(err))
    return {
        "passed": bool(err.max() <= tol),
        "max_error": float(err.max()),
        "max_error_t": float(out["t"][k]),
        "rms_error": float(np.sqrt(np.mean(err ** 2))),
        "tolerance": tol,
        "peak_tau_c": peak,
        "r_ref": r_ref,
    }


def _contact_windows(spec, out) -> list[tuple[float, float]]:
    wins = []
    for c in spec["contacts"]:
        if c["profile"] == "ramp":
            end = c["start"] + c["rise"] + c["hold"] + c["fall"]
        elif c["profile"] == "pulse":
            end = c["start"] + c["width"]
        else:
            end = c["end"]
        wins.append((c["start"], min(end, out["t"][-1] + 1.0)))
    return wins


def quiet_mask(out, spec) -> np.ndarray:
    """Samples with no contact acting now or within ``5 / min(K)`` before (residual settled), in A."""
    t = out["t"]
    settle = 5.0 / float(np.min(out["observer_gain"]))
    quiet = np.ones(len(t), bool)
    for a, b in _contact_windows(spec, out):
        quiet &= ~((t > a) & (t < b + settle))
    quiet &= out["force"] == 0
    quiet &= out["state"] == 0
    return quiet


def control_audit(out, spec) -> dict:
    au = spec["audit"]
    t, st, e = out["t"], out["state"], out["e"]
    ep = np.linalg.norm(e[:, :3], axis=1)
    eo = np.max(np.abs(e[:, 3:]), axis=1)
    # A: tracking away from contacts and from the recovery after B -> A
    inA = quiet_mask(out, spec)
    for tr in out["transitions"]:
        if tr["from"] == "B" and tr["to"] == "A":
            inA &= ~((t >= tr["t"]) & (t < tr["t"] + 1.0))
    inB = st == 1
    inC = st == 2
    res = {"tracking_samples_A": int(inA.sum())}
    res["max_position_error_A"] = float(ep[inA].max()) if inA.any() else None
    res["max_orientation_error_A"] = float(eo[inA].max()) if inA.any() else None
    okA = not inA.any() or (res["max_position_error_A"] <= au["tracking_tolerance"]
                            and res["max_orientation_error_A"] <= au["orientation_tolerance"])
    res["max_position_error_B"] = float(ep[inB].max()) if inB.any() else None
    res["max_orientation_error_B"] = float(eo[inB].max()) if inB.any() else None
    okB = not inB.any() or res["max_position_error_B"] <= au["position_tolerance_b"]
    null = out["null_space_accel"][inB]
    res["null_space_max"] = float(null.max()) if inB.any() else None
    res["null_space_samples"] = int(inB.sum())
    okN = not inB.any() or res["null_space_max"] <= NULL_SPACE_TOL
    if inC.any():
        t_c = float(t[np.argmax(inC)])
        res["t_enter_C"] = t_c
        res["t_stop"] = out["t_stop"]
        res["time_to_stop"] = None if out["t_stop"] is None else out["t_stop"] - t_c
        okC = out["t_stop"] is not None
    else:
        okC = True
    res.update({"passed_A": bool(okA), "passed_B": bool(okB), "passed_null_space": bool(okN),
                "passed_C": bool(okC)})
    res["passed"] = bool(okA and okB and okN and okC)
    return res


def episode_metrics(out, spec) -> dict:
    th = spec["thresholds"]
    t, nr = out["t"], out["norm_r"]
    wins = _contact_windows(spec, out)
    m: dict = {}
    t0 = min((a for a, _ in wins), default=None)
    m["contact_start"] = t0
    if t0 is not None:
        hit = np.nonzero((t >= t0) & (nr >= th["r_low"]))[0]
        m["t_detect"] = float(t[hit[0]]) if hit.size else None
        m["detection_delay"] = float(t[hit[0]] - t0) if hit.size else None
    else:
        m["t_detect"] = m["detection_delay"] = None
    m["transition_times"] = [tr["t"] for tr in out["transitions"]]
    m["switches"] = len(out["transitions"])
    m["peak_force"] = float(out["force"].max())
    quiet = quiet_mask(out, spec)
    above = quiet & (nr >= th["r_low"])
    m["false_alarms"] = int(np.sum(above[1:] & ~above[:-1]) + (1 if above[0] else 0))
    m["noise_floor"] = float(nr[quiet].max()) if quiet.any() else None
    m["noise_floor_rms"] = float(np.sqrt(np.mean(nr[quiet] ** 2))) if quiet.any() else None
    m["noise_floor_over_r_low"] = (m["noise_floor"] / th["r_low"]) if quiet.any() else None
    m["t_stop"] = out["t_stop"]
    m["duration"] = float(t[-1])
    m["integration_error"] = out.get("integration_error")
    m["integration_probes"] = out.get("integration_probes")
    return m


def audit_episode(out, spec, resid=None) -> dict:
    """All audits of one episode; ``passed`` only if each passes and the states match.

    ``resid`` is :func:`residual_audit`'s result if the caller already has it.
    """
    seq = visited(states_of(out))
    expected_ok = matches_expected(seq, spec["expected_states"])
    rep = replay_audit(out, spec)
    resid = resid if resid is not None else residual_audit(out, spec)
    ctrl = control_audit(out, spec)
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
