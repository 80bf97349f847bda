"""The official solution's statements, each a function of the evidence returning a Claim.

The verdict is computed from the evidence; the finding is one or two
sentences built from the same numbers.
"""

from __future__ import annotations

import math

from robocheck.analyses.collision_episodes.narrative import truncated
from robocheck.analyses.collision_episodes.plan import (FREE_MOTION_FRACTION, POSITION_TOLERANCE_B,
                                                        RECOVERY_WINDOW)
from robocheck.analyses.core.result import Claim, Verdict


def all_claims(ev) -> list[Claim]:
    """Every claim that applies to this run, in report order."""
    claims = [projector(ev), *null_space_gravity(ev), initial_momentum(ev), first_order(ev),
              decay(ev), recovery(ev), detect_before_switch(ev), direct_severe(ev),
              hysteresis(ev), stop(ev)]
    # a builder that finds no evidence returns an undecided claim, never nothing
    missing = [c for c in claims if not isinstance(c, Claim)]
    if missing:
        raise TypeError(f"a claim builder returned {missing[0]!r} instead of a Claim")
    return claims


def _returns_to_a(ev) -> list[int]:
    """Indices of the episodes with a contact that go B -> A."""
    return [i for i, ep, rec, _ in ev.simulated() if ep.contacts
            and any(tr["from"] == "B" and tr["to"] == "A" for tr in rec["transitions"])]


def projector(ev) -> Claim:
    """Eq. (12)'s printed projector: a dimension check, and the 6x6 reading."""
    import numpy as np

    from robocheck.analyses.arm6r.control import printed_projector, solve
    from robocheck.analyses.arm6r.robot import inertia_matrix
    from robocheck.analyses.arm6r.task import task_terms

    q = np.asarray(ev.episodes[0].initial_q, float)
    data = ev.robot.new_data()
    M = inertia_matrix(ev.robot, data, q)
    _, J, _, _ = task_terms(ev.robot, data, q, np.zeros(6))
    Minv = solve(M, np.eye(6))
    Lambda3 = solve(J[:3] @ Minv @ J[:3].T, np.eye(3))
    defined, message, residual6 = printed_projector(J, Lambda3, Minv)
    nulls = [r["audit"]["control"]["null_space_max"] for r in ev.records
             if r.get("audit", {}).get("control", {}).get("null_space_samples")]
    n_samples = sum(r["audit"]["control"]["null_space_samples"] for r in ev.records
                    if r.get("audit", {}).get("control", {}).get("null_space_samples"))
    consistent = (f" With J_p in place of J (the dynamically consistent form, used here), "
                  f"J_p M^-1 N^T tau_0 stayed below {max(nulls):.1e} at all {n_samples} "
                  "samples in B." if nulls else "")
    return Claim(
        "eq12-projector", "eq. (12)",
        "the null-space torque is projected by I - J^T(q) Lambda(q) J(q) M^-1(q), with the "
        "6x6 analytic Jacobian J and the 3x3 task inertia Lambda = (J_p M^-1 J_p^T)^-1",
        Verdict.DOES_NOT_HOLD if not defined else Verdict.UNDECIDED,
        "dimension check of the printed product at the initial configuration",
        {"defined": defined, "numpy_error": message, "J_shape": [6, 6], "Lambda_shape": [3, 3],
         "norm_projector_with_6x6_Lambda": residual6,
         "max_null_space_accel_consistent": max(nulls) if nulls else None,
         "null_space_samples": n_samples},
        "As printed the projector is undefined: J^T is 6x6 and Lambda 3x3, a dimension "
        f"mismatch. With the 6x6 task inertia (J M^-1 J^T)^-1 instead, the projector is the "
        f"zero matrix (norm {residual6:.1e}): a square nonsingular J leaves no null space, so "
        f"tau_0 would be discarded.{consistent}")


def _b_runs(ev):
    """``(record, literal, undamped)`` of the B episode and its two re-runs, or None."""
    b = ev.b_episode
    if b is None:
        return None
    lit = ev.extra["literal12"]
    i = ev.episodes.index(b)
    if not lit.ok or not ev.outcomes[i].ok:
        return None
    return ev.records[i], lit, ev.extra["undamped12"]


def null_space_gravity(ev) -> list[Claim]:
    """Law (12) as printed against this tool's law B: the position task and the A-B-A cycle."""
    from robocheck.analyses.arm6r.statemachine import visited

    runs = _b_runs(ev)
    if runs is None:
        why = ("No episode of this run visits B." if ev.b_episode is None else
               f"The runs of {ev.b_episode.name} (as given or with the printed law) did not finish.")
        return [Claim(cid, "eq. (12)", statement, Verdict.UNDECIDED,
                      "needs an episode that visits B, re-run with the printed law", {}, why)
                for cid, statement in _B_STATEMENTS]
    rec, lit, und = runs
    b = ev.b_episode
    ca, la = rec["audit"]["control"], lit.audit["control"]
    if ca["max_position_error_B"] is None or la["max_position_error_B"] is None:
        return [Claim(
            "eq12-task-space-compensation", "eq. (12)",
            "in state B, law (12) keeps the 3-D position task while the orientation complies "
            "to tau_0 = K_r r", Verdict.UNDECIDED, "episode re-run with the literal law",
            {"episode": rec["name"]}, f"{rec['name']} did not visit B in both runs.")]
    lit_visited, und_visited = visited(lit.trace.states()), visited(und.trace.states())
    evidence = {
        "episode": rec["name"], "expected_states": list(b.expected_states),
        "max_position_error_B_m": ca["max_position_error_B"],
        "orientation_drift_B_compensated_rad": ca["max_orientation_error_B"],
        "orientation_drift_B_literal_rad": la["max_orientation_error_B"],
        "position_error_B_literal_m": la["max_position_error_B"],
        "states_literal": truncated(lit_visited), "switches_literal": max(len(lit_visited) - 1, 0),
        "states_without_null_damping": truncated(und_visited),
        "switches_without_null_damping": max(len(und_visited) - 1, 0),
        "null_damping_default": float(b.control.null_damping),
        "null_gravity_compensation_default": float(b.control.null_gravity_compensation),
        "position_tolerance_B_m": POSITION_TOLERANCE_B}
    return [_task_space_claim(rec, la, evidence),
            _reflex_cycle_claim(rec, b, lit_visited == list(b.expected_states), evidence)]


_B_STATEMENTS = (
    ("eq12-task-space-compensation",
     "in state B, law (12) keeps the 3-D position task (C qdot + g + tau_f compensated "
     "through J_p M^-1 (C qdot + g + tau_f)) while the orientation complies to tau_0 = K_r r"),
    ("eq12-reflex-cycle",
     "with law (12) and tau_0 = K_r r, a mild contact is accommodated in B and the robot "
     "returns to A once the contact is gone, switching once each way"))

_B_METHOD = ("episode re-run with the printed law (tau_0 = K_r r, no null-space "
             "compensation, no damping) and with this tool's law without its damping")


def _task_space_claim(rec, la, evidence) -> Claim:
    position_kept = la["max_position_error_B"] < POSITION_TOLERANCE_B
    return Claim(
        "eq12-task-space-compensation", "eq. (12)",
        "in state B, law (12) keeps the 3-D position task (C qdot + g + tau_f compensated "
        "through J_p M^-1 (C qdot + g + tau_f)) while the orientation complies to tau_0 = K_r r",
        Verdict.HOLDS if position_kept else Verdict.DOES_NOT_HOLD, _B_METHOD, evidence,
        "Read with the brackets balanced (the seed text has one closing parenthesis too "
        "many after J_p M^-1 (C qdot + g + tau_f), an extraction glitch). "
        f"The printed law keeps the position: in {rec['name']} its position error in B stays "
        f"below {1000 * la['max_position_error_B']:.2f} mm (tolerance "
        f"{1000 * POSITION_TOLERANCE_B:g} mm) while the orientation drifts "
        f"{la['max_orientation_error_B']:.2f} rad; gravity is compensated only in the task "
        "space and acts uncompensated in the dynamic null space.")


def _reflex_cycle_claim(rec, b, cycle_kept: bool, evidence) -> Claim:
    lit_states, und_states = evidence["states_literal"], evidence["states_without_null_damping"]
    expected = evidence["expected_states"]
    return Claim(
        "eq12-reflex-cycle", "eq. (12) and the B -> A condition",
        "with law (12) and tau_0 = K_r r, a mild contact is accommodated in B and the robot "
        "returns to A once the contact is gone, switching once each way",
        Verdict.HOLDS if cycle_kept else Verdict.DOES_NOT_HOLD, _B_METHOD, evidence,
        f"With the printed law, {rec['name']} (velocity from differentiated encoder "
        f"positions, low-pass {b.sensors.velocity_filter_hz:g} Hz; 0 = none) "
        f"visits {' '.join(lit_states)} (expected {' '.join(expected)}). This tool's law B departs from the printed one to "
        f"get the expected cycle: it also projects C qdot + g + tau_f into the null space "
        f"(factor {evidence['null_gravity_compensation_default']:g}) and adds a self-motion damping "
        f"-{evidence['null_damping_default']:g} M qdot to "
        f"tau_0; with both it visits {' '.join(rec['states'])}. Without the damping alone it "
        f"visits {' '.join(und_states)}: undamped self-motion couples with the filtered, "
        "differentiated velocity and makes ||r|| oscillate from one sample to the next. "
        "The A/B/C behaviour therefore rests on that departure, stated here.")


def initial_momentum(ev) -> Claim:
    """Eq. (9) without p(0), on an episode that starts in motion (its shadow residual)."""
    import numpy as np

    from robocheck.analyses.arm6r.statemachine import replay, visited

    statement = ("r(t) = K (M(q) qdot - int_0^t (tau + C^T qdot - g - tau_f + r) ds), "
                 "without the initial momentum M(q(0)) qdot(0), monitors collisions also "
                 "for a robot that starts in motion")
    idx = next((i for i, ep in enumerate(ev.episodes) if ep.trajectory.mode == "moving"), None)
    if idx is None or not ev.outcomes[idx].ok:
        return Claim("eq9-initial-momentum", "eq. (9)", statement, Verdict.UNDECIDED,
                     "needs an episode that starts in motion (trajectory.mode: moving)", {},
                     "No episode of this run starts in motion.")
    ep, tr = ev.episodes[idx], ev.outcomes[idx].trace
    th = ep.thresholds
    shadow = tr.norm_r_no_initial_momentum
    states = visited(["A"] + replay(shadow, th, ep.b_to_a))
    above = np.nonzero(shadow >= th.r_low)[0]
    t_above = float(tr.t[above[-1]]) if above.size else 0.0
    r0 = float(shadow[0])
    false_alarm = r0 >= th.r_low
    return Claim(
        "eq9-initial-momentum", "eq. (9)", statement,
        Verdict.DOES_NOT_HOLD if false_alarm else Verdict.HOLDS,
        "shadow residual without p(0), computed alongside the episode's residual",
        {"episode": ep.name, "norm_r0_without_p0": r0, "norm_r0_with_p0": float(tr.norm_r[0]),
         "r_severe": th.r_severe, "replayed_states_without_p0": truncated(states),
         "above_r_low_until_s": t_above, "states_with_p0": ev.records[idx]["states"]},
        ("Right for a start at rest (and eq. (10) holds from any start); the omission adds "
         "the transient K M(q0) qdot0 e^(-K t). " if false_alarm else
         "The omitted term stays below r_low here. ")
        + f"In {ep.name} (starting at speed) the printed "
        f"residual starts at ||K M(q0) qdot0|| = {r0:.1f} N m"
        + (f" >= r_severe = {th.r_severe:g}" if r0 >= th.r_severe else "")
        + f"; replaying the state machine on it gives {' -> '.join(truncated(states))} "
        f"at t = 0 (a false collision), and it stays above r_low until t = {t_above:.3f} s "
        f"(decay e^(-K t)). Subtracting M(q0) qdot0, ||r(0)|| = 0 and the episode stays in "
        f"{' '.join(ev.records[idx]['states'])}.")


def first_order(ev) -> Claim:
    """Eq. (10): r a first-order estimate of tau_c (residual audits, free-motion run)."""
    audited = [r for r in ev.records if "residual" in r.get("audit", {})]
    errs = [(r["name"], r["audit"]["residual"]["max_error"], r["audit"]["residual"]["peak_tau_c"],
             r["audit"]["residual"]["max_error_t"]) for r in audited]
    o = ev.order
    worst = max(errs, key=lambda e: e[1]) if errs else None
    ok = all(r["audit"]["residual"]["passed"] for r in audited)
    ok = ok and o.trapezoidal[0] <= FREE_MOTION_FRACTION * min(
        ep.thresholds.r_low for ep in ev.episodes)
    return Claim(
        "eq10-first-order", "eq. (10)",
        "the residual obeys rdot = K (tau_c - r): a first-order (low-pass) estimate of the "
        "collision torque, tau_c ~ r for large K",
        Verdict.HOLDS_APPROXIMATELY if ok else Verdict.DOES_NOT_HOLD,
        "residual audit against the true tau_c of every episode; free-motion run",
        {"free_motion_max_norm_r": o.trapezoidal[0], "order": o.order_trapezoidal,
         "episodes": [{"name": n, "max_error": e, "peak_tau_c": p, "at_t": t}
                      for n, e, p, t in errs]},
        f"In discrete time with exact signals the only departure is the discretisation error "
        f"({o.trapezoidal[0]:.1e} N m in free motion, order {o.order_trapezoidal:.2f} in "
        f"dt; {o.euler[0]:.1e} N m, order {o.order_euler:.2f}, with a forward-Euler sum). "
        "From encoders and differentiated velocities, r follows the first-order response "
        f"within each episode's tolerance; the largest gap is {worst[1]:.2f} N m in {worst[0]} "
        f"at t = {worst[3]:.3f} s (peak ||tau_c|| {worst[2]:.1f} N m): the differentiated "
        "velocity lags fast changes of torque." if worst else "No episode ran.")


def _end_of_contact(trace) -> int:
    """The first sample with tau_c = 0 after the last contact."""
    import numpy as np

    tc = np.linalg.norm(trace.tau_c, axis=1)
    return int(np.nonzero(tc > 1e-9)[0][-1]) + 1


def decay(ev) -> Claim:
    """Text after eq. (10): once tau_c is zero, r decays as e^(-K t)."""
    import numpy as np

    statement = ("if at some time t the collision torque tau_c returns to zero, each "
                 "component of r decays exponentially to zero (rate K, eq. (10))")

    def signal_to_floor(i):
        tr = ev.outcomes[i].trace
        r0 = float(tr.norm_r[min(_end_of_contact(tr), len(tr.t) - 1)])
        return r0 / max(ev.records[i]["metrics"].get("noise_floor") or 1e-12, 1e-12)

    # the decay is seen best where r is far above its noise floor when the contact ends
    candidates = _returns_to_a(ev)
    if not candidates:
        return Claim("eq10-decay", "text after eq. (10)", statement, Verdict.UNDECIDED,
                     "needs an episode whose contact ends", {}, "No such episode in this run.")
    i = max(candidates, key=signal_to_floor)
    tr, ep = ev.outcomes[i].trace, ev.episodes[i]
    K = float(np.min(ep.control.observer_gain))
    k_end = _end_of_contact(tr)
    lag = int(round(1.0 / (K * tr.dt)))  # one time constant
    if k_end + 3 * lag >= len(tr.t):
        return Claim("eq10-decay", "text after eq. (10)", statement, Verdict.UNDECIDED,
                     "the episode ends too soon after the contact", {"episode": ep.name},
                     "Too few samples after the contact to see the decay.")
    r0 = float(tr.norm_r[k_end])
    ratios = [float(tr.norm_r[k_end + m * lag]) / r0 for m in (1, 2, 3)]
    rates = [-math.log(x) / (m / K) for m, x in zip((1, 2, 3), ratios)]
    err = max(abs(rate - K) / K for rate in rates)
    verdict = (Verdict.HOLDS if err <= 0.01 else
               Verdict.HOLDS_APPROXIMATELY if err <= 0.3 else Verdict.DOES_NOT_HOLD)
    return Claim(
        "eq10-decay", "text after eq. (10)", statement, verdict,
        "||r|| one, two and three time constants 1/K after the contact ends, against "
        "e^(-K t); r from encoder signals only",
        {"episode": ep.name, "K": K, "t_contact_end": float(tr.t[k_end]),
         "norm_r_at_end": r0, "ratios": ratios, "expected": [math.exp(-m) for m in (1, 2, 3)],
         "decay_rates": rates, "max_relative_rate_error": err},
        f"In {ep.name} the contact ends at t = {tr.t[k_end]:.3f} s with ||r|| = "
        f"{r0:.2f} N m; after 1, 2, 3 time constants (1/K = {1000 / K:.0f} ms) ||r|| has "
        f"fallen to {ratios[0]:.3f}, {ratios[1]:.3f}, {ratios[2]:.3f} of that, against "
        f"e^-1, e^-2, e^-3 = 0.368, 0.135, 0.050: decay rates within {100 * err:.0f} % of K. "
        "The departure comes from the velocity differentiated from encoder positions.")


def recovery(ev) -> Claim:
    """Text after eq. (11): the PD action recovers the orientation after B -> A."""
    import numpy as np

    statement = ("the PD action of law (11) recovers exponentially the task error left "
                 "when the task is resumed (coming back to A from B)")
    candidates = _returns_to_a(ev)
    if not candidates:
        return Claim("eq11-recovery", "text after eq. (11)", statement, Verdict.UNDECIDED,
                     "needs an episode that returns from B to A", {},
                     "No such episode in this run.")
    i = candidates[0]
    tr, ep = ev.outcomes[i].trace, ev.episodes[i]
    k_ba = [x.k for x in tr.transitions if x.from_state == "B" and x.to_state == "A"][-1]
    window = int(round(RECOVERY_WINDOW / tr.dt))
    if k_ba + window >= len(tr.t) or np.any(tr.state[k_ba:k_ba + window] != 0):
        return Claim("eq11-recovery", "text after eq. (11)", statement, Verdict.UNDECIDED,
                     "needs the episode to stay in A after B -> A", {"episode": ep.name},
                     f"{ep.name} does not stay in A for {RECOVERY_WINDOW:g} s after B -> A.")
    e = np.linalg.norm(tr.e, axis=1)
    e0, e1 = float(e[k_ba]), float(e[k_ba + window])
    half = float(e[k_ba + window // 2])
    holds = e1 <= 0.1 * e0 and half <= e0
    return Claim(
        "eq11-recovery", "text after eq. (11)", statement,
        Verdict.HOLDS if holds else Verdict.DOES_NOT_HOLD,
        "task error norm (position [m] and ZYX angles [rad]) at B -> A and after it",
        {"episode": ep.name, "t_B_to_A": float(tr.t[k_ba]), "error_at_switch": e0,
         "error_half_window": half, "error_after_window": e1, "window_s": RECOVERY_WINDOW},
        f"In {ep.name} the task error is {e0:.3g} when the robot returns to A at t = "
        f"{tr.t[k_ba]:.3f} s (mostly the relaxed orientation), {half:.3g} "
        f"{RECOVERY_WINDOW / 2:g} s later and {e1:.3g} after {RECOVERY_WINDOW:g} s.")


def detect_before_switch(ev) -> Claim:
    """r_mild slightly above r_low: a contact is detected but the task goes on."""
    statement = ("with r_mild slightly above r_low, a contact can be detected (||r|| >= "
                 "r_low) without being treated as a collision, so the robot continues the "
                 "original task in A")
    rows = []
    for rec in ev.records:
        m = rec.get("metrics", {})
        if m.get("t_detect") is not None and m.get("transition_times"):
            rows.append((rec["name"], m["t_detect"], m["transition_times"][0]))
    if not rows:
        return Claim("detect-before-switch", "text on the thresholds", statement,
                     Verdict.UNDECIDED, "needs an episode with a detected contact", {},
                     "No episode detected a contact.")
    gaps = [(n, td, tt, tt - td) for n, td, tt in rows]
    best = max(gaps, key=lambda g: g[3])
    return Claim(
        "detect-before-switch", "text on the thresholds", statement,
        Verdict.HOLDS if best[3] > 0 else Verdict.DOES_NOT_HOLD,
        "detection time (||r|| >= r_low) against the first transition, per episode",
        {"episodes": [{"name": n, "t_detect": td, "t_first_transition": tt, "in_A_for_s": g}
                      for n, td, tt, g in gaps]},
        f"In {best[0]} the contact is detected at t = {best[1]:.3f} s and the robot stays "
        f"in A, on its task, until t = {best[2]:.3f} s ({1000 * best[3]:.0f} ms).")


def direct_severe(ev) -> Claim:
    """A -> C needs ||r|| to jump the band [r_mild, r_severe) within one period."""
    import numpy as np

    statement = ("when a severe collision occurs during normal operation the robot goes "
                 "from A directly to C (condition ||r|| >= r_severe)")
    for i, ep, _, out in ev.simulated():
        if not ep.contacts:
            continue
        tr = out.trace
        k = next((x.k for x in tr.transitions if x.from_state == "A" and x.to_state == "C"), None)
        if k is None:
            continue
        K = float(np.min(ep.control.observer_gain))
        th = ep.thresholds
        band = th.r_severe - th.r_mild
        needed = band / (K * tr.dt)
        before = float(tr.norm_r[k - 1]) if k > 0 else 0.0
        return Claim(
            "direct-severe", "condition A => C", statement, Verdict.HOLDS,
            "episode with a severe impact; the residual's rise over one control period",
            {"episode": ep.name, "t": float(tr.t[k]), "norm_r_before": before,
             "norm_r_at_switch": float(tr.norm_r[k]), "band_N_m": band,
             "tau_c_needed_for_one_period_jump_N_m": needed,
             "peak_tau_c_N_m": float(np.linalg.norm(tr.tau_c, axis=1).max())},
            f"In {ep.name}, ||r|| goes from {before:.2f} to {tr.norm_r[k]:.2f} N m in "
            f"one control period and the robot goes A -> C at t = {tr.t[k]:.3f} s. Since "
            f"r follows rdot = K (tau_c - r), a continuous rise crosses [r_mild, r_severe) "
            f"and triggers A -> B first unless it jumps the band ({band:g} N m) within one "
            f"period: that needs ||tau_c|| of about (r_severe - r_mild)/(K dt) = "
            f"{needed:.0f} N m or more. Slower severe collisions go A -> B -> C, which the "
            "B -> C condition still catches.")
    return Claim("direct-severe", "condition A => C", statement, Verdict.UNDECIDED,
                 "needs an episode that goes A -> C", {}, "No episode of this run goes A -> C.")


def _same_but_b_to_a(a, b) -> bool:
    """Whether two episodes differ at most in name, description, expectations and b_to_a."""
    keys = ("duration", "thresholds", "initial_q", "trajectory", "contacts", "sensors", "mismatch",
            "friction", "control")
    return all(getattr(a, k) == getattr(b, k) for k in keys)


def _hysteresis_pair(ev, i, j) -> dict:
    from robocheck.analyses.arm6r.statemachine import replay

    ri, rj = ev.records[i], ev.records[j]
    same_trace = replay(ev.outcomes[i].trace.norm_r, ev.episodes[i].thresholds, "r_mild")
    n_same = sum(1 for k in range(1, len(same_trace)) if same_trace[k] != same_trace[k - 1])
    # switches that follow the previous one within 3 control periods are chatter of
    # the sampled, differentiated signal, not the slow oscillation the text means
    t_sw = [tr["t"] for tr in rj["transitions"]]
    period = 1.0 / float(ev.params["control_rate"])
    fast = sum(1 for a_, b_ in zip(t_sw, t_sw[1:]) if b_ - a_ <= 3.5 * period)
    return {"with_hysteresis": ri["name"], "switches_r_low": ri["metrics"]["switches"],
            "without": rj["name"], "switches_r_mild": rj["metrics"]["switches"],
            "switches_r_mild_replayed_on_hysteresis_trace": n_same,
            "switches_within_3_periods_of_previous": fast}


def hysteresis(ev) -> Claim:
    """B -> A at r_low rather than r_mild: fewer switches, on paired episodes."""
    statement = ("using r_low for B -> A (rather than r_mild) introduces hysteresis, so the "
                 "robot avoids switching several times between A and B when ||r|| oscillates "
                 "around r_mild")
    eps = ev.episodes
    pairs = [(i, j) for i, a in enumerate(eps) for j, b in enumerate(eps)
             if a.b_to_a == "r_low" and b.b_to_a == "r_mild" and _same_but_b_to_a(a, b)]
    if not pairs:
        return Claim("hysteresis", "text after the switching conditions", statement,
                     Verdict.UNDECIDED, "needs two episodes that differ only in b_to_a", {},
                     "No such pair of episodes in this run.")
    found = [_hysteresis_pair(ev, i, j) for i, j in pairs if ev.outcomes[i].ok and ev.outcomes[j].ok]
    if not found:
        return Claim("hysteresis", "text after the switching conditions", statement,
                     Verdict.UNDECIDED, "paired episodes differing only in b_to_a",
                     {"pairs": [[ev.episodes[i].name, ev.episodes[j].name] for i, j in pairs]},
                     "The paired episodes did not simulate to their end.")
    holds = all(e["switches_r_mild"] > e["switches_r_low"] for e in found)
    e = found[0]
    return Claim(
        "hysteresis", "text after the switching conditions", statement,
        Verdict.HOLDS if holds else Verdict.DOES_NOT_HOLD,
        "paired episodes differing only in the B -> A threshold; replay of the r_mild rule "
        "on the hysteresis episode's own ||r|| trace",
        {"pairs": found},
        f"{e['with_hysteresis']}: {e['switches_r_low']} switches with B -> A at r_low; "
        f"{e['without']}: {e['switches_r_mild']} switches at r_mild. Replaying the r_mild "
        f"rule on the first episode's own ||r|| trace gives "
        f"{e['switches_r_mild_replayed_on_hysteresis_trace']} switches. Of the "
        f"{e['switches_r_mild']} switches without hysteresis, "
        f"{e['switches_within_3_periods_of_previous']} follow the previous one within 3 "
        "control periods: most are sample-to-sample chatter of the residual computed from "
        "differentiated encoder positions, which hysteresis suppresses as well as the slow "
        "oscillation around r_mild the text describes.")


def _without_friction(ev):
    """``(evidence, stopped)`` of the re-run without friction (``({}, None)`` if none)."""
    import numpy as np

    nf = ev.extra.get("nofriction")
    if nf is None:
        return {}, None
    if not nf.ok:
        return {"episode": nf.name, "error": nf.error}, False
    tr = nf.trace
    speed = np.linalg.norm(tr.qdot, axis=1)
    inC = np.nonzero(tr.state == 2)[0]
    k_after = min(len(speed) - 1, int(inC[0] + round(0.05 / tr.dt))) if inC.size else 0
    stopped = tr.t_stop is not None
    return ({"episode": nf.name, "stopped": stopped,
             "joint_speed_50ms_into_C": float(speed[k_after]),
             "final_joint_speed": float(speed[-1]), "max_joint_speed": float(speed.max())}, stopped)


def stop(ev) -> Claim:
    """Text after eq. (13): in C the arm stops thanks to friction (and not without it)."""
    statement = ("in state C, with tau = g + K_r r, once the contact is lost r goes to zero "
                 "and, thanks to friction, the robot comes to a stop in zero gravity")
    cs = [rec for _, _, rec, _ in ev.simulated() if "C" in rec["states"]]
    if not cs:
        return Claim("eq13-stop", "text after eq. (13)", statement, Verdict.UNDECIDED,
                     "needs an episode reaching C", {}, "No episode of this run reached C.")
    stops = [{"name": r["name"], "t_enter_C": r["audit"]["control"].get("t_enter_C"),
              "time_to_stop": r["audit"]["control"].get("time_to_stop")} for r in cs]
    all_stop = all(s["time_to_stop"] is not None for s in stops)
    nf_ev, nf_stopped = _without_friction(ev)
    verdict = Verdict.HOLDS if all_stop and nf_stopped is False else (
        Verdict.HOLDS_APPROXIMATELY if all_stop else Verdict.DOES_NOT_HOLD)
    ctrl = ev.c_episode.control if ev.c_episode else None
    text_nf = ""
    if nf_ev.get("error"):
        text_nf = f" Without friction the simulation of {nf_ev['episode']} diverged."
    elif nf_ev:
        grew = nf_ev["max_joint_speed"] > 1.5 * nf_ev["joint_speed_50ms_into_C"]
        text_nf = (f" The same episode without friction does not stop: ||qdot|| is "
                   f"{nf_ev['joint_speed_50ms_into_C']:.3g} rad/s 50 ms into C and still "
                   f"{nf_ev['final_joint_speed']:.3g} rad/s at the end"
                   + (f" (up to {nf_ev['max_joint_speed']:.3g} rad/s: with nothing to "
                      "dissipate energy, the residual's small errors fed back through K_r r "
                      "add to it)." if grew else "."))
    return Claim(
        "eq13-stop", "text after eq. (13)", statement, verdict,
        f"episodes reaching C (joint damping d = {ctrl.damping if ctrl else 0:g} 1/s), "
        f"stop when ||qdot|| < {ctrl.stop_speed if ctrl else 0:g} rad/s for "
        f"{ctrl.stop_hold if ctrl else 0:g} s; and a re-run without friction",
        {"episodes": stops, "without_friction": nf_ev},
        "; ".join(f"{s['name']} stops {s['time_to_stop']:.2f} s after entering C"
                  if s["time_to_stop"] is not None else f"{s['name']} does not stop"
                  for s in stops) + "." + text_nf)
