"""The official solution's statements, each a function of the evidence returning a Claim.

The verdict is computed from the evidence; the finding is one or two
sentences built from the same numbers.
"""

from __future__ import annotations

import numpy as np


from robocheck.analyses.collision_episodes.maths import printed
from robocheck.analyses.collision_episodes.plan import FREE_MOTION_FRACTION, RECOVERY_WINDOW
from robocheck.analyses.collision_episodes.studies import DECAY_TOL, NOISE_SHARE, RECOVERY_TOL
from robocheck.analyses.core.result import Claim, Verdict, round_off
from robocheck.analyses.exams.method import declared_claims, method, said


#: the statements of the pack (``method.yaml`` ``statements``) this analysis decides, in
#: report order (a test holds it to the claims :func:`all_claims` builds)
STUDIED = ("spherical-wrist", "eq12-projector", "eq12-task-space-compensation",
           "eq12-reflex-cycle", "eq9-initial-momentum", "eq10-first-order", "eq10-decay",
           "eq11-recovery", "detect-before-switch", "direct-severe", "hysteresis", "eq13-stop",
           "c-moves-away", "jacobian-nonsingular", "severity-spread", "r-low-floor",
           "eq10-large-k", "eq11-linear", "b-redundancy", "b-to-c", "eq12-null-space",
           "r-law-independent", "eq13-gravity", "eq13-reaction", "eq13-damping")


def unstudied(m) -> list[str]:
    """The statements of the method ``m`` that no study of robocheck's decides (neither
    collision-episodes' nor threshold-roc's): the reports show them undecided."""
    from robocheck.analyses.threshold_roc.claims import STUDIED as ROC

    return [cid for cid in m.statements if cid not in STUDIED and cid not in ROC]


def all_claims(ev) -> list[Claim]:
    """Every claim that applies to this run, in report order, of the statements the exam
    pack declares (``method.yaml`` ``statements``: what each says, and where)."""
    from robocheck.analyses.collision_episodes.coverage_claims import coverage_claims

    claims = [spherical_wrist(ev), projector(ev), *null_space_gravity(ev), initial_momentum(ev), first_order(ev),
              decay(ev), recovery(ev), detect_before_switch(ev), direct_severe(ev),
              hysteresis(ev), stop(ev), moves_away(ev), *coverage_claims(ev)]
    # a builder that finds no evidence returns an undecided claim, never nothing
    missing = [c for c in claims if not isinstance(c, Claim)]
    if missing:
        raise TypeError(f"a claim builder returned {missing[0]!r} instead of a Claim")
    # the statements the pack declares: of them, those no study here or in threshold-roc
    # decides stand undecided
    return declared_claims(claims, unstudied(method()))


#: a wrist counts as spherical when its three axes pass within this of one point [m]
SPHERICAL_TOL = 1e-9


def spherical_wrist(ev) -> Claim:
    """The problem statement: a 6R arm with a spherical wrist (the axes of joints 4, 5, 6
    meet at one point), checked on the robot of this run."""
    source, statement = said("spherical-wrist")
    d = float(ev.spherical_distance)
    holds = d < SPHERICAL_TOL
    return Claim(
        "spherical-wrist", source, statement,
        Verdict.HOLDS if holds else Verdict.DOES_NOT_HOLD,
        "the least-squares common point of the three wrist axes (Pinocchio's joint placements at the "
        f"first episode's initial configuration) and its largest distance to an axis, against {SPHERICAL_TOL:g} m",
        {"wrist_axes_distance_m": d, "tolerance_m": SPHERICAL_TOL},
        f"The wrist axes meet within {d:.2g} m: " + (
            "a spherical wrist, as the exam states." if holds else
            "not a spherical wrist; nothing in the method needs one (the laws and the residual use the "
            "whole model), but a force through the wrist centre then loads the wrist joints."))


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
                  f"J_p M⁻¹ Nᵀ τ_0 stayed {round_off(max(nulls), 1e-11)} at all {n_samples} "
                  "samples in B." if nulls else "")
    return Claim(
        "eq12-projector", *said("eq12-projector"),
        Verdict.DOES_NOT_HOLD if not defined else Verdict.UNDECIDED,
        "dimension check of the printed product at the initial configuration",
        {"exam": printed("projector"),
         "defined": defined, "numpy_error": message, "J_shape": [6, 6], "Lambda_shape": [3, 3],
         "norm_projector_with_6x6_Lambda": residual6,
         "max_null_space_accel_consistent": max(nulls) if nulls else None,
         "null_space_samples": n_samples},
        "As printed the projector is undefined: Jᵀ is 6 × 6 and Λ 3 × 3, a dimension "
        f"mismatch. With the 6 × 6 task inertia (J M⁻¹ Jᵀ)⁻¹ instead, the projector is the "
        f"zero matrix (norm {round_off(residual6, 1e-10)}): a square nonsingular J leaves no null space, so "
        f"τ_0 would be discarded.{consistent}")


def _study(ev, study: str, claim: str):
    """``(rows, base name, duration, verdict, conditions)`` of one claim's study, or None."""
    from robocheck.analyses.collision_episodes.studies import decide, rows_of

    results = ev.studies.get(study) or []
    if not results:
        return None
    rows = rows_of(results, claim)
    if not any(r["holds"] is not None for r in rows):
        return None
    verdict, conditions, _ = decide(rows)
    name, duration = ev.study_bases.get(study, (None, None))
    return rows, name, duration, verdict, conditions


def _study_evidence(ev, study, rows, name, duration, conditions, metric) -> dict:
    """What a studied claim's evidence lists: its runs (seed, sensing, factor, value,
    outcome and the metric), the base episode, and the conditions."""
    from robocheck.analyses.collision_episodes.studies import SWEEPS

    return {"study": study, "base_episode": name, "duration_s": duration,
            "conditions": conditions,
            "ideal_sensing": next((r for r in rows if r["factor"] == "ideal"), None),
            "realistic": next((r for r in rows if r["factor"] == "realistic"), None),
            "seeds": [{"seed": r["seed"], "holds": r["holds"], metric: r.get(metric),
                       **_validity(r)} for r in rows if r["factor"] == "seed"],
            "sweeps": {f: [{"value": r["value"], "holds": r["holds"], metric: r.get(metric),
                            **_validity(r)} for r in rows if r["factor"] == f]
                       for f, _ in SWEEPS[study]},
            "runs": len(rows)}


def _validity(row) -> dict:
    """A run's ``valid`` and, when it is not, its ``violations`` and the outcome it would have
    had (``holds_if_valid``): what its row shows."""
    if row.get("valid") is not False:
        return {"valid": True}
    return {"valid": False, "violations": row.get("violations", []),
            "holds_if_valid": row.get("holds_if_valid")}


def _studied(ev, study, cid, source, statement, why, metric):
    """``(rows, base name, verdict, conditions, evidence)`` of a studied claim, or, without
    a study that decides anything, its undecided :class:`Claim` (``why`` the reason)."""
    st = _study(ev, study, cid)
    if st is None:
        return _no_study(cid, source, statement, why, ev)
    rows, name, duration, verdict, conditions = st
    return rows, name, verdict, conditions, _study_evidence(ev, study, rows, name, duration,
                                                            conditions, metric)


def _no_study(cid, source, statement, why, ev=None) -> Claim:
    if ev is not None and not int(ev.params["studies"]):
        why = "The studies were not run (parameter studies = 0)."
    elif ev is not None and ev.studies.get(_CLAIM_STUDY.get(cid, "")):
        why = "The study's runs decided nothing (every run failed or lacked the event)."
    return Claim(cid, source, statement, Verdict.UNDECIDED, "study", {}, why)


_CLAIM_STUDY = {"eq12-reflex-cycle": "eq12", "eq12-task-space-compensation": "eq12",
                "eq10-decay": "decay", "eq9-initial-momentum": "eq9", "direct-severe": "direct",
                "eq11-recovery": "recovery"}


def null_space_gravity(ev) -> list[Claim]:
    """Law (12) as printed: the position task and the A-B-A cycle, decided by the eq12 study."""
    claims = []
    for cid in _B_CLAIMS:
        source, statement = said(cid)
        st = _study(ev, "eq12", cid)
        if st is None:
            claims.append(_no_study(cid, source, statement,
                                    "No episode of this run visits B: nothing to study.", ev))
            continue
        rows, name, duration, verdict, conditions = st
        metric = "states" if cid == "eq12-reflex-cycle" else "orientation_drift_B_rad"
        if cid == "eq12-reflex-cycle":
            finding = _reflex_finding(rows, name, conditions)
        else:
            from robocheck.analyses.collision_episodes.coverage_claims import drift_finding

            if drift_finding(ev)[1] and verdict is Verdict.HOLDS:
                # the position part holds; the orientation does not comply to tau_0
                verdict = Verdict.HOLDS_APPROXIMATELY
                conditions += ("; the orientation drift in B is gravity sag in the null space, "
                               "not compliance to τ_0")
            finding, _ = _task_space_finding(ev, rows, name, conditions)
        evidence = _study_evidence(ev, "eq12", rows, name, duration, conditions, metric)
        claims.append(Claim(cid, source, statement, verdict, _B_METHOD, evidence, finding))
    return claims


_B_CLAIMS = ("eq12-task-space-compensation", "eq12-reflex-cycle")

_B_METHOD = ("study of the printed law (τ_0 = K_r r, no null-space compensation, no damping) "
             "on the B episode: ideal sensing, the episode's sensing, noise seeds, and one "
             "factor at a time: velocity filter, K, r_low, noise, and each of the tool's two "
             "departures (null damping, null-space gravity compensation) alone and together; "
             "and a drift study (ideal sensing) of law B's parts one at a time: τ_0 = K_r r or "
             "0, with or without null-space gravity compensation and null damping")


def _row(rows, factor, value=None):
    return next((r for r in rows if r["factor"] == factor and (value is None or r["value"] == value)),
                None)


def _reflex_finding(rows, name, conditions) -> str:
    ideal, real = _row(rows, "ideal"), _row(rows, "realistic")
    laws = [r for r in rows if r["factor"] == "law"]
    law_text = "; ".join(f"{r['value']}: {r.get('states', 'failed')}" for r in laws)
    return (f"On {name} with the printed law: ideal sensing visits {ideal.get('states', '?')}, "
            f"the episode's sensing {real.get('states', '?')}. Conditions: {conditions}. "
            f"The law's variants: {law_text}. "
            + ("The ideal-sensing run keeps the cycle, so where it breaks above it is the "
               "sensing or the margin swept there, not law (12) itself."
               if ideal.get("holds") else
               "The cycle breaks even with ideal sensing: law (12) itself, in this set-up."))


def _task_space_finding(ev, rows, name, conditions):
    """``(finding, sag_dominates)``: the position kept, and where the orientation drift
    comes from (the drift study of :mod:`.coverage_claims`)."""
    from robocheck.analyses.collision_episodes.coverage_claims import drift_finding

    ideal = _row(rows, "ideal")
    pos = None if ideal is None else ideal.get("position_error_B_m")
    text, sag = drift_finding(ev)
    return ("Read with the brackets balanced (the seed text has one closing parenthesis too "
            f"many after J_p M⁻¹ (C q̇ + g + τ_f), an extraction glitch). On {name} the "
            f"printed law's position error in B is {'n/a' if pos is None else format(1000 * pos, '.2f')} mm "
            f"with ideal sensing. Conditions: {conditions}." + (text or "")), sag


def initial_momentum(ev) -> Claim:
    """Eq. (9) without p(0), decided by the eq9 study (start speed and K swept)."""
    source, statement = said("eq9-initial-momentum")
    got = _studied(ev, "eq9", "eq9-initial-momentum", source, statement,
                   "No episode of this run starts in motion (trajectory.mode: moving).", "norm_r0_without_p0")
    if isinstance(got, Claim):
        return got
    rows, name, verdict, conditions, ev_ = got
    ideal = _row(rows, "ideal")
    rest = _row(rows, "speed_scale", 0.0)
    r0 = ideal.get("norm_r0_without_p0")
    th = next(e for e in ev.episodes if e.name == name).thresholds
    # the exam prints (9) for a start at rest (it never claims a start in motion): decide it
    # there, and say where it stops holding as a condition, not as a failure of (9)
    moving = [r for r in rows if r["factor"] == "speed_scale" and r["value"] > 0 and r["holds"] is not None]
    if rest is not None and rest["holds"] is not None:
        fails = [r["value"] for r in moving if r["holds"] is False]
        verdict = (Verdict.DOES_NOT_HOLD if rest["holds"] is False else
                   Verdict.HOLDS_APPROXIMATELY if fails else Verdict.HOLDS)
        conditions = ("holds for a start at rest, the exam's setting (start speed x 0)"
                      + (f"; from a start in motion, which the exam does not claim, it fails for "
                         f"start speed x {', '.join(f'{v:g}' for v in fails)}" if fails else "")
                      + f"; the study on {name} (its own start speed, swept): " + conditions)
        ev_ = dict(ev_, conditions=conditions)
    return Claim(
        "eq9-initial-momentum", source, statement, verdict,
        "study of the shadow residual without p(0) (exact in closed form alongside the "
        "residual): ideal sensing, seeds, start speed and K swept", {"exam": printed("residual"), **ev_},
        f"Exact for a start at rest (speed x 0: ‖r(0)‖ = "
        f"{rest.get('norm_r0_without_p0', float('nan')):.2g} N m) and eq. (10) holds from any "
        f"start; from a start in motion the omission adds the transient K M(q0) q̇0 e^(-K t): "
        f"on {name}, ‖K M(q0) q̇0‖ = {r0:.1f} N m"
        + (f" >= r_severe = {th.r_severe:g}" if r0 >= th.r_severe else "")
        + f", and the state machine on it gives {ideal.get('states_without_p0', '?')} at t = 0, "
        f"a false collision (with p(0) subtracted: {ideal.get('states_with_p0', '?')}). "
        f"Conditions: {conditions}. It holds exactly when the robot starts at rest, or more "
        "generally while ‖K M(q0) q̇0‖ < r_low.")


def first_order(ev) -> Claim:
    """Eq. (10): r a first-order estimate of tau_c (residual audits, free-motion run)."""
    # a residual audit that was not exercised (a mismatched model) decides nothing here
    audited = [r for r in ev.records if "residual" in r.get("audit", {})
               and r["audit"]["residual"]["passed"] is not None]
    errs = [(r["name"], r["audit"]["residual"]["max_error"], r["audit"]["residual"]["peak_tau_c"],
             r["audit"]["residual"]["max_error_t"]) for r in audited]
    o = ev.order
    worst = max(errs, key=lambda e: e[1]) if errs else None
    ok = all(r["audit"]["residual"]["passed"] for r in audited)
    ok = ok and o.trapezoidal[0] <= FREE_MOTION_FRACTION * min(
        ep.thresholds.r_low for ep in ev.episodes)
    return Claim(
        "eq10-first-order", *said("eq10-first-order"),
        Verdict.HOLDS_APPROXIMATELY if ok else Verdict.DOES_NOT_HOLD,
        "residual audit against the true τ_c of every episode; free-motion run",
        {"exam": printed("rdot"), "free_motion_max_norm_r": o.trapezoidal[0], "order": o.order_trapezoidal,
         "episodes": [{"name": n, "max_error": e, "peak_tau_c": p, "at_t": t}
                      for n, e, p, t in errs]},
        f"In discrete time with exact signals the only departure is the discretisation error "
        f"({o.trapezoidal[0]:.1e} N m in free motion, order {o.order_trapezoidal:.2f} in "
        f"dt; {o.euler[0]:.1e} N m, order {o.order_euler:.2f}, with a forward-Euler sum). "
        "From encoders and differentiated velocities, r follows the first-order response "
        f"within each episode's tolerance; the largest gap is {worst[1]:.2f} N m in {worst[0]} "
        f"at t = {worst[3]:.3f} s (peak ‖τ_c‖ {worst[2]:.1f} N m): the differentiated "
        "velocity lags fast changes of torque." if worst else "No episode ran.")


def decay(ev) -> Claim:
    """Text after eq. (10): once tau_c is zero, r decays as e^(-K t); the decay study."""
    source, statement = said("eq10-decay")
    got = _studied(ev, "decay", "eq10-decay", source, statement,
                   "No episode of this run has a contact that ends and returns to A.",
                   "max_relative_rate_error")
    if isinstance(got, Claim):
        return got
    rows, name, verdict, conditions, ev_ = got
    ideal, real = _row(rows, "ideal"), _row(rows, "realistic")

    def rate(r):
        r = r or {}
        if not r.get("decay_rates"):
            return "not measured" + (f" ({r['reason']})" if r.get("reason") else "")
        return (", ".join(f"{x:.2f}" for x in r["decay_rates"]) + " over "
                + ", ".join(str(m) for m in r["time_constants"])
                + (" time constant " if len(r["time_constants"]) == 1 else " time constants ")
                + f"(‖r‖ {r['norm_r_at_end']:.2g} N m at the contact's end, noise floor "
                f"{r['noise_floor']:.2g} N m)")

    return Claim(
        "eq10-decay", source, statement, verdict,
        "‖r‖ one, two and three time constants 1/K after the contact ends, against "
        f"e^(-K t) (within {100 * DECAY_TOL:g} % of K), each only where the run's noise floor (the "
        "95th percentile of ‖r‖ before the contact) can move the rate by at most "
        f"{100 * NOISE_SHARE * DECAY_TOL:g} %: ideal sensing, the episode's sensing, seeds, velocity "
        "filter, K and noise swept", ev_,
        f"On {name} (K = {ideal.get('K', float('nan')):g} 1/s) the decay rates are {rate(ideal)} "
        f"with ideal sensing, the exam's continuous-time setting, and {rate(real)} with the "
        f"episode's sensing. Conditions: {conditions}. (9) ⇒ (10) is exact in continuous time "
        "for any p(0); with sensing the decay can be measured only down to the floor the "
        "velocity estimated from encoder positions leaves.")


def recovery(ev) -> Claim:
    """Text after eq. (11): the recovery against the closed-form error dynamics; the study."""
    source, statement = said("eq11-recovery")
    got = _studied(ev, "recovery", "eq11-recovery", source, statement,
                   "No episode of this run returns from B to A.", "relative_deviation")
    if isinstance(got, Claim):
        return got
    rows, name, verdict, conditions, ev_ = got
    ideal, real = _row(rows, "ideal"), _row(rows, "realistic")

    def dev(r):
        d = (r or {}).get("relative_deviation")
        return "n/a" if d is None else f"{100 * d:.1f} %"

    return Claim(
        "eq11-recovery", source, statement, verdict,
        f"the task error over the {RECOVERY_WINDOW:g} s after B → A against the closed-form "
        "solution of ë + K_D ė + K_P e = 0 from the error and its rate at the switch "
        f"(largest gap, relative to the error at the switch, within {100 * RECOVERY_TOL:g} %); "
        "ideal sensing, the episode's sensing, seeds, velocity filter, noise and the gains swept",
        ev_,
        f"On {name} the task error is {ideal.get('error_at_switch', float('nan')):.3g} when the "
        f"robot returns to A (t = {ideal.get('t_B_to_A', float('nan')):.3f} s) and "
        f"{ideal.get('error_after_window', float('nan')):.3g} {RECOVERY_WINDOW:g} s later; the "
        f"recorded error departs from the closed form by at most {dev(ideal)} with ideal "
        f"sensing and {dev(real)} with the episode's sensing. Conditions: {conditions}.")


def detect_before_switch(ev) -> Claim:
    """r_mild slightly above r_low: a contact is detected but the task goes on."""
    source, statement = said("detect-before-switch")
    rows = []
    for rec in ev.records:
        m = rec.get("metrics", {})
        if m.get("t_detect") is not None and m.get("transition_times"):
            rows.append((rec["name"], m["t_detect"], m["transition_times"][0]))
    if not rows:
        return Claim("detect-before-switch", source, statement,
                     Verdict.UNDECIDED, "needs an episode with a detected contact", {},
                     "No episode detected a contact.")
    gaps = [(n, td, tt, tt - td) for n, td, tt in rows]
    best = max(gaps, key=lambda g: g[3])
    return Claim(
        "detect-before-switch", source, statement,
        Verdict.HOLDS if best[3] > 0 else Verdict.DOES_NOT_HOLD,
        "detection time (‖r‖ >= r_low) against the first transition, per episode",
        {"episodes": [{"name": n, "t_detect": td, "t_first_transition": tt, "in_A_for_s": g}
                      for n, td, tt, g in gaps]},
        f"In {best[0]} the contact is detected at t = {best[1]:.3f} s and the robot stays "
        f"in A, on its task, until t = {best[2]:.3f} s ({1000 * best[3]:.0f} ms).")


def direct_severe(ev) -> Claim:
    """A -> C needs ||r|| to jump the band [r_mild, r_severe) within one period; the study
    sweeps the impact force and K against that prediction."""
    source, statement = said("direct-severe")
    got = _studied(ev, "direct", "direct-severe", source, statement,
                   "No episode of this run is expected to go A → C.", "states")
    if isinstance(got, Claim):
        return got
    rows, name, verdict, conditions, ev_ = got
    decided = [r for r in rows if r["holds"] is not None and "predicted_direct" in r]
    agree = sum(1 for r in decided if r["predicted_direct"] == r["holds"])
    ev_["prediction_agrees"] = f"{agree} of {len(decided)}"
    ideal = _row(rows, "ideal")
    slow = [r for r in ev.records if "B" in r["states"] and "C" in r["states"]
            and r["states"].index("B") < r["states"].index("C")]
    needed = ideal.get("tau_c_needed_N_m", float("nan"))
    verdict = Verdict.HOLDS_APPROXIMATELY if verdict is Verdict.HOLDS and slow else verdict
    return Claim(
        "direct-severe", source, statement, verdict,
        "study of the severe impact: ideal sensing, the episode's sensing, seeds; impact force "
        "(x0.3 to x3) and K swept with ideal sensing; "
        "each run's first switch out of A against the prediction from the true contact torque: "
        "the state machine replayed on the first-order response (10) of each period's mean τ_c",
        {"exam": printed("A->C"), **ev_},
        "In continuous time ‖r‖ is continuous (it obeys (10)) and must pass through the band "
        "[r_mild, r_severe) on its way up, so an A → C arc exists only because the state machine "
        "reads ‖r‖ once per control period. "
        f"A severe collision goes A → C directly only if ‖r‖ rises across the band [r_mild, "
        f"r_severe) within one control period: a period-mean ‖τ_c‖ of at least "
        f"(r_severe - r_mild)/(K dt) = {needed:.0f} N m on {name}, and nearly r_severe/(K dt) from "
        f"rest; a weaker impact that still reaches r_severe goes A → B → C (the B → C condition "
        f"catches it) and one weaker still only A → B. The prediction matches {agree} of "
        f"{len(decided)} runs that reached C. Conditions: {conditions}."
        + (f" In the suite, {', '.join(r['name'] for r in slow)} "
           f"{'goes' if len(slow) == 1 else 'go'} A → B → C." if slow else ""))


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
    source, statement = said("hysteresis")
    eps = ev.episodes
    pairs = [(i, j) for i, a in enumerate(eps) for j, b in enumerate(eps)
             if a.b_to_a == "r_low" and b.b_to_a == "r_mild" and _same_but_b_to_a(a, b)]
    if not pairs:
        return Claim("hysteresis", source, statement,
                     Verdict.UNDECIDED, "needs two episodes that differ only in b_to_a", {},
                     "No such pair of episodes in this run.")
    found = [_hysteresis_pair(ev, i, j) for i, j in pairs if ev.outcomes[i].ok and ev.outcomes[j].ok]
    if not found:
        return Claim("hysteresis", source, statement,
                     Verdict.UNDECIDED, "paired episodes differing only in b_to_a",
                     {"pairs": [[ev.episodes[i].name, ev.episodes[j].name] for i, j in pairs]},
                     "The paired episodes did not simulate to their end.")
    holds = all(e["switches_r_mild"] > e["switches_r_low"] for e in found)
    e = found[0]
    return Claim(
        "hysteresis", source, statement,
        Verdict.HOLDS if holds else Verdict.DOES_NOT_HOLD,
        "paired episodes differing only in the B → A threshold; replay of the r_mild rule "
        "on the hysteresis episode's own ‖r‖ trace",
        {"pairs": found},
        f"{e['with_hysteresis']}: {e['switches_r_low']} switches with B → A at r_low; "
        f"{e['without']}: {e['switches_r_mild']} switches at r_mild. Replaying the r_mild "
        f"rule on the first episode's own ‖r‖ trace gives "
        f"{e['switches_r_mild_replayed_on_hysteresis_trace']} switches. Of the "
        f"{e['switches_r_mild']} switches without hysteresis, "
        f"{e['switches_within_3_periods_of_previous']} follow the previous one within 3 "
        "control periods: most are sample-to-sample chatter of the residual computed from "
        "differentiated encoder positions, which hysteresis suppresses as well as the slow "
        "oscillation around r_mild the text describes.")


#: kinetic energy counts as kept (no energy fed in) when it varies by less than this fraction
#: in C once the contact is lost: what remains is the sensing noise of r through K_r r
ENERGY_CONSERVED = 0.1
#: r counts as decayed this many time constants 1/K after the contact is lost
R_DECAYED = 5.0
#: every this many samples the kinetic energy of the frictionless re-run is evaluated
ENERGY_EVERY = 10


def kinetic_energies(robot, q, qdot) -> np.ndarray:
    """``0.5 qdot^T M(q) qdot`` [J] of each row, ``M`` from Pinocchio's CRBA."""
    from robocheck.analyses.arm6r.robot import inertia_matrix

    data = robot.new_data()
    return np.array([0.5 * float(v @ inertia_matrix(robot, data, qi) @ v) for qi, v in zip(q, qdot)])


def _without_friction(ev):
    """``(evidence, stopped)`` of the re-run without friction (``({}, None)`` if none): the
    joint speed and, once the contact is lost in C, the kinetic energy (conserved or not)."""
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
    out = {"episode": nf.name, "stopped": stopped,
           "joint_speed_50ms_into_C": float(speed[k_after]),
           "final_joint_speed": float(speed[-1]), "max_joint_speed": float(speed.max())}
    # in C, the contact lost for good, and r decayed (5 time constants 1/K: below 1 %)
    touching = np.nonzero(tr.force != 0.0)[0]
    k0 = max(int(inC[0]) if inC.size else len(speed), int(touching[-1]) + 1 if touching.size else 0)
    k0 += int(round(R_DECAYED / float(np.min(tr.observer_gain)) / tr.dt))
    free = np.arange(k0, len(speed))
    if inC.size and free.size >= 2:
        ks = free[::ENERGY_EVERY]
        E = kinetic_energies(ev.robot, tr.q[ks], tr.qdot[ks])
        out.update({"t_contact_lost_in_C": float(tr.t[free[0]]), "energy_samples": int(ks.size),
                    "kinetic_energy_J": [float(E.min()), float(E.max())],
                    "speed_after_contact_lost": [float(speed[free].min()), float(speed[free].max())],
                    "energy_conserved": bool(E.max() - E.min() <= ENERGY_CONSERVED * max(E.max(), 1e-12))})
    return out, stopped


def _friction_alone(ev):
    """The damping study's d = 0 run (friction alone dissipates), or None."""
    from robocheck.analyses.collision_episodes.studies import rows_of

    rows = rows_of(ev.studies.get("damping") or [], "metrics")
    return next((r for r in rows if r["factor"] == "damping" and r["value"] == 0.0), None)


def _nofriction_text(nf_ev) -> str:
    if nf_ev.get("error"):
        return f" Without friction the simulation of {nf_ev['episode']} diverged."
    if not nf_ev:
        return ""
    text = (f" The same episode without friction (and without the joint damping) does not stop: "
            f"‖q̇‖ is {nf_ev['joint_speed_50ms_into_C']:.3g} rad/s 50 ms into C and "
            f"{nf_ev['final_joint_speed']:.3g} rad/s at the end (up to {nf_ev['max_joint_speed']:.3g})")
    E = nf_ev.get("kinetic_energy_J")
    if E is None:
        return text + "."
    lo, hi = nf_ev["speed_after_contact_lost"]
    change = (E[1] - E[0]) / max(E[1], 1e-12)
    if nf_ev["energy_conserved"]:
        return text + (f"; once the contact is lost and r has decayed (t = "
                       f"{nf_ev['t_contact_lost_in_C']:.3f} s) the kinetic energy stays within "
                       f"{E[0]:.4g} to {E[1]:.4g} J ({100 * change:.1f} %, the residual's sensing "
                       f"noise through K_r r) while ‖q̇‖ ranges {lo:.3g} to {hi:.3g} rad/s: "
                       "nothing dissipates, and the speed changes because the energy moves between "
                       "joints of different inertia, not because energy is fed in.")
    return text + (f"; once the contact is lost and r has decayed (t = "
                   f"{nf_ev['t_contact_lost_in_C']:.3f} s) the kinetic energy goes from {E[0]:.4g} "
                   f"to {E[1]:.4g} J ({100 * change:.1f} %; ‖q̇‖ {lo:.3g} to {hi:.3g} rad/s): "
                   "K_r r, fed back from the residual's errors, changes it.")


def stop(ev) -> Claim:
    """Text after eq. (13): in C the arm stops thanks to friction (and not without it)."""
    source, statement = said("eq13-stop")
    cs = [(ep, rec) for _, ep, rec, _ in ev.simulated() if "C" in rec["states"]]
    if not cs:
        return Claim("eq13-stop", source, statement, Verdict.UNDECIDED,
                     "needs an episode reaching C", {}, "No episode of this run reached C.")
    stops = [{"name": r["name"], "damping": float(ep.control.damping),
              "t_enter_C": r["audit"]["control"].get("t_enter_C"),
              "time_to_stop": r["audit"]["control"].get("time_to_stop")} for ep, r in cs]
    all_stop = all(s["time_to_stop"] is not None for s in stops)
    nf_ev, nf_stopped = _without_friction(ev)
    alone = _friction_alone(ev)
    verdict = Verdict.HOLDS if all_stop and nf_stopped is False else (
        Verdict.HOLDS_APPROXIMATELY if all_stop else Verdict.DOES_NOT_HOLD)
    ctrl = ev.c_episode.control if ev.c_episode else None
    name, _ = ev.study_bases.get("damping", (None, None))
    text_alone = ("" if alone is None or alone.get("valid") is False
                  else f" Friction alone in the damping study (law (13) with d = 0, ideal sensing, on {name}): the arm "
                  + ("stops " f"{alone['time_to_stop']:.3f} s after entering C."
                     if alone.get("time_to_stop") is not None else "has not stopped when the run ends."))
    return Claim(
        "eq13-stop", source, statement, verdict,
        "episodes reaching C (each with its own joint damping d of law (13)), "
        f"stop when ‖q̇‖ < {ctrl.stop_speed if ctrl else 0:g} rad/s for "
        f"{ctrl.stop_hold if ctrl else 0:g} s; the damping study's run with d = 0 (friction alone); "
        "a re-run without friction, its kinetic energy 0.5 q̇ᵀ M(q) q̇ by Pinocchio's CRBA",
        {"episodes": stops, "friction_alone": None if alone is None else
         {"episode": name, "time_to_stop": alone.get("time_to_stop"), "valid": alone.get("valid")},
         "without_friction": nf_ev},
        "; ".join(
            f"{s['name']} (damping d = {s['damping']:g} 1/s"
            + (", friction alone" if s["damping"] == 0 else "") + ") "
            + (f"stops {s['time_to_stop']:.2f} s after entering C" if s["time_to_stop"] is not None
               else "does not stop")
            for s in stops) + "." + text_alone + _nofriction_text(nf_ev))


#: how long after entering C the contact point's retreat is read [s] (the reaction's window
#: is the first 0.1 s; this one covers the bounce, before friction has stopped the arm)
AWAY_WINDOW = 0.3


def site_positions(robot, q, link: str, point) -> np.ndarray:
    """World positions (n, 3) [m] of ``point`` (in ``link``'s frame) along the rows of ``q``."""
    import pinocchio as pin

    from robocheck.analyses.arm6r.robot import frame_id

    model, data = robot.model, robot.new_data()
    f = frame_id(model, link)
    out = np.empty((len(q), 3))
    for i, qi in enumerate(q):
        pin.framesForwardKinematics(model, data, np.asarray(qi, float))
        out[i] = data.oMf[f].act(np.asarray(point, float))
    return out


def away_direction(contact) -> np.ndarray:
    """The unit world direction "away from the collision area" of a contact: the direction
    the obstacle pushes the robot (a force profile's force, a spring wall's normal)."""
    d = np.asarray(contact.normal if contact.profile == "spring" else contact.force, float)
    return d / max(float(np.linalg.norm(d)), 1e-300)


def retreat(robot, trace, contact, every: int = 5) -> dict:
    """The contact point after entering C: its displacement along :func:`away_direction`
    [m] from where it was at the entry, at :data:`AWAY_WINDOW`, its largest, and at the end,
    and the sideways part at the window (None if the run never entered C)."""
    inC = np.flatnonzero(trace.state == 2)
    if not inC.size:
        return {}
    k0 = int(inC[0])
    ks = np.unique(np.append(np.arange(k0, len(trace.t), every), len(trace.t) - 1))
    p = site_positions(robot, trace.q[ks], contact.link, contact.point)
    u = away_direction(contact)
    d = (p - p[0]) @ u
    kw = min(len(ks) - 1, int(round(AWAY_WINDOW / (trace.dt * every))))
    side = np.linalg.norm((p[kw] - p[0]) - d[kw] * u)
    return {"t_enter_C": float(trace.t[k0]), "away_at_window_m": float(d[kw]), "max_away_m": float(d.max()),
            "away_at_end_m": float(d[-1]), "sideways_at_window_m": float(side),
            "min_away_m": float(d.min()), "window_s": float(trace.t[ks[kw]] - trace.t[k0])}


def _contact_at_entry(ep, t_c):
    """The contact that sent the arm to C: the last one to start before the entry."""
    started = [c for c in ep.contacts if c.start <= t_c + 1e-12]
    return max(started, key=lambda c: c.start) if started else None


def moves_away(ev) -> Claim:
    """The state diagram's C: the robot abandons the task by bouncing away from the
    collision area -- the contact point's distance from where it was, along the direction
    the obstacle pushed, after entering C."""
    source, statement = said("c-moves-away")
    rows = []
    for i, ep, rec, out in ev.simulated():
        if "C" not in rec["states"] or not ep.contacts:
            continue
        t_c = next(t["t"] for t in rec["transitions"] if t["to"] == "C")
        c = _contact_at_entry(ep, t_c)
        if c is None:
            continue
        got = retreat(ev.robot, out.trace, c)
        rows.append({"name": ep.name, "link": c.link, **{k: got[k] for k in (
            "t_enter_C", "away_at_window_m", "max_away_m", "away_at_end_m", "sideways_at_window_m",
            "window_s")}})
    if not rows:
        return Claim("c-moves-away", source, statement, Verdict.UNDECIDED,
                     "needs an episode with a contact reaching C", {},
                     "No episode of this run reached C from a contact.")
    ok = [r["away_at_window_m"] > 0 and r["away_at_end_m"] > 0 for r in rows]
    verdict = Verdict.HOLDS if all(ok) else Verdict.DOES_NOT_HOLD if not any(ok) else Verdict.HOLDS_APPROXIMATELY
    return Claim(
        "c-moves-away", source, statement, verdict,
        "on every episode reaching C from a contact: the contact point's position (Pinocchio's "
        "forward kinematics along the recorded motion) projected on the direction the obstacle "
        f"pushed (a force's direction, a wall's normal), from the entry into C: at {AWAY_WINDOW:g} s, "
        "its largest and at the end of the run",
        {"episodes": rows, "window_s": AWAY_WINDOW},
        "; ".join(f"{r['name']}: the contact point on {r['link']} is "
                  f"{1000 * r['away_at_window_m']:.1f} mm " + ("away from" if r["away_at_window_m"] > 0
                                                               else "towards")
                  + f" the collision area {r['window_s']:.2f} s after entering C (up to "
                  f"{1000 * r['max_away_m']:.1f} mm; {1000 * r['away_at_end_m']:.1f} mm when the run ends; "
                  f"{1000 * r['sideways_at_window_m']:.1f} mm sideways)" for r in rows) + ".")


#: the study metric each studied claim's robustness table shows
_TABLE_METRIC = {"eq12-reflex-cycle": ("eq12", "states", "visited states"),
                 "eq12-task-space-compensation": ("eq12", "orientation_drift_B_rad",
                                                  "orientation drift in B [rad]"),
                 "eq10-decay": ("decay", "max_relative_rate_error", "decay-rate error (rel.)"),
                 "eq9-initial-momentum": ("eq9", "norm_r0_without_p0", "‖r(0)‖ without p(0) [N m]"),
                 "direct-severe": ("direct", "states", "visited states"),
                 "eq11-recovery": ("recovery", "relative_deviation", "gap to the closed form (rel.)")}


def robustness_tables(ev) -> list:
    """One robustness table (parameters x outcome) per studied claim that has a study."""
    from robocheck.analyses.collision_episodes.studies import robustness_table, rows_of

    from robocheck.analyses.collision_episodes.coverage_claims import coverage_tables, drift_table

    out = []
    for cid, (study, metric, heading) in _TABLE_METRIC.items():
        results = ev.studies.get(study) or []
        if results:
            out.append(robustness_table(cid, rows_of(results, cid), metric, heading))
    drift = drift_table(ev)
    return out + ([drift] if drift is not None else []) + coverage_tables(ev)
