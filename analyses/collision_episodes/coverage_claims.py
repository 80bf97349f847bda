"""The claims of the Exercise 2 statements the first claims left uncovered (issue 10, item 2).

Each builder reads the rows of its study (:mod:`.coverage`) or computes with
Pinocchio, and returns a :class:`~analyses.core.result.Claim` (undecided,
with the reason, when its study did not run); :func:`coverage_tables` gives
each claim's robustness table.  The verdict rules are small pure functions
(``*_verdict``) so a planted defect can be shown to flip them.

>>> from robocheck.analyses.arm6r.statemachine import Thresholds
>>> th = Thresholds(1.0, 2.0, 6.0)
>>> severity_class(1.5, th), severity_class(7.0, th)
('detected only', 'severe (C)')
>>> str(severity_verdict([(3.0, "mild"), (9.0, "severe")], th)[0])
'holds'
"""

from __future__ import annotations

import math

import numpy as np

from robocheck.analyses.collision_episodes.maths import printed
from robocheck.analyses.collision_episodes.studies import rows_of, valid_rows, void_invalid
from robocheck.analyses.core.result import Claim, Table, Verdict
from robocheck.analyses.exams.method import said

#: the severe level of the spread: this many times the episode's (mild) force
SEVERE_FACTOR = 10.0
#: world directions of the spread
DIRECTIONS = {"+x": (1, 0, 0), "-x": (-1, 0, 0), "+y": (0, 1, 0), "-y": (0, -1, 0),
              "+z": (0, 0, 1), "-z": (0, 0, -1)}
#: points of each link (link frame) [m]
POINTS = ((0.0, 0.0, 0.0), (0.06, 0.0, 0.05), (0.06, 0.0, 0.15), (0.0, 0.06, 0.1))
#: without g in law (13) the reaction's joint travel must differ by this fraction to be "biased"
BIAS_MIN = 0.5
#: tau_c ~ r within this fraction of the peak ||tau_c|| (large K)
TRACK_TOL = 0.1
#: the recorded error of (11) within this fraction of the initial error of the closed form
LINEAR_TOL = 0.1
#: a singular value of N^T counts towards its rank above this (absolute: the nonzero singular
#: values of an idempotent matrix are all >= 1)
RANK_TOL = 1e-6


def _rows(ev, study: str, valid_only: bool = False) -> list[dict]:
    """The rows of a coverage study: factor, value, seed, holds (None), ``valid`` and
    ``violations``, and its numbers; ``valid_only``: the runs that stayed in the valid
    region (what a claim that does not go through ``decide`` may decide on)."""
    rows = rows_of(ev.studies.get(study) or [], "metrics")  # (invalid runs voided)
    return valid_rows(rows) if valid_only else rows


def _undecided(cid, source, statement, why, ev) -> Claim:
    if not int(ev.params["studies"]):
        why = "The studies were not run (parameter studies = 0)."
    return Claim(cid, source, statement, Verdict.UNDECIDED, "study", {}, why)


def _base(ev, study):
    return ev.study_bases.get(study, (None, None))


def _find(rows, factor, value=None):
    return next((r for r in rows if r["factor"] == factor and (value is None or r["value"] == value)), None)


def _f(x, fmt=".3g"):
    return "n/a" if x is None else format(x, fmt)


# -- mild and severe: the spread of ||J_c^T F|| ---------------------------------------------


def severity_class(norm_r: float, th) -> str:
    """The class the thresholds give a steady ``||r||``: the state the declared rules send
    the arm to from A (:func:`~robocheck.analyses.arm6r.statemachine.next_state`), and
    below them detected or not (the exam's detection: ``||r|| >= r_low``)."""
    from robocheck.analyses.arm6r.statemachine import next_state

    state = next_state("A", norm_r, th)[0]
    if state == "A":
        return "undetected" if norm_r < th.r_low else "detected only"
    return {"B": "mild (B)", "C": "severe (C)"}.get(state, state)


def severity_verdict(cases, th):
    """``(verdict, misclassified, overlap)`` of ``[(||r||, "mild" | "severe"), ...]``.

    The thresholds' job is one-sided: a mild contact must not be treated as a collision
    (reach C) and a severe one must be (reach C).  A mild contact that is detected only, or
    not detected, is not misclassified: below r_mild the exam detects and continues.  So a
    mild case is misclassified in C, a severe one anywhere else.  Does not hold when the
    detected ranges of the two levels overlap (no fixed threshold separates them); holds
    when none is misclassified.
    """
    from robocheck.analyses.arm6r.statemachine import next_state

    goes = {n: next_state("A", n, th)[0] for n, _ in cases}  # the declared rules, from A
    bad = [(n, lv) for n, lv in cases if (lv == "mild") == (goes[n] == "C")]
    mild = [n for n, lv in cases if lv == "mild" and n >= th.r_low]
    severe = [n for n, lv in cases if lv == "severe" and n >= th.r_low]
    overlap = bool(mild and severe and max(mild) >= min(severe))
    verdict = (Verdict.DOES_NOT_HOLD if overlap else Verdict.HOLDS if not bad
               else Verdict.HOLDS_APPROXIMATELY)
    return verdict, bad, overlap


def _class_counts(cases, level, th) -> dict:
    out: dict = {}
    for c in cases:
        if c[3] == level:
            k = severity_class(c[4], th)
            out[k] = out.get(k, 0) + 1
    return out


def _counts_text(counts: dict) -> str:
    return ", ".join(f"{v} {k}" for k, v in sorted(counts.items()))


def contact_torque_norm(robot, q, link: str, point, force) -> float:
    """``||J_c(q)^T F||`` [N m] of a world force [N] at ``point`` [m] of ``link``'s frame,
    by Pinocchio's joint Jacobian of the link's parent joint shifted to the point."""
    import pinocchio as pin

    from robocheck.analyses.arm6r.robot import frame_id

    model, data = robot.model, robot.new_data()
    q = np.asarray(q, float)
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    f = frame_id(model, link)
    frame = model.frames[f]
    j = frame.parentJoint if hasattr(frame, "parentJoint") else frame.parent
    p = data.oMf[f].act(np.asarray(point, float))
    J = pin.getJointJacobian(model, data, j, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
    d = p - data.oMi[j].translation
    skew = np.array([[0, -d[2], d[1]], [d[2], 0, -d[0]], [-d[1], d[0], 0]])
    Jp = J[:3] - skew @ J[3:]
    return float(np.linalg.norm(Jp.T @ np.asarray(force, float)))


def spread_cases(robot, q, F: float):
    """Every (link, point, direction, level, ||r||) of the spread at ``q``."""
    links = [name for name in robot.links if name not in (robot.links[0],)]
    out = []
    for link in links:
        for pt in POINTS:
            for dname, d in DIRECTIONS.items():
                for level, mag in (("mild", F), ("severe", SEVERE_FACTOR * F)):
                    out.append((link, pt, dname, level,
                                contact_torque_norm(robot, q, link, pt, mag * np.asarray(d, float))))
    return out


def severity_spread(ev) -> Claim:
    """Text on the thresholds: ||r|| small for mild collisions, large for severe ones."""
    source, statement = said("severity-spread")
    name, _ = _base(ev, "spread")
    ep = next((e for e in ev.episodes if e.name == name), None)
    if ep is None or not ep.contacts:
        return Claim("severity-spread", source, statement, Verdict.UNDECIDED, "spread of ‖J_cᵀ F‖",
                     {}, "No episode of this run has a mild contact to take the force from.")
    th, q = ep.thresholds, ep.initial_q
    F = float(np.linalg.norm(ep.contacts[0].force))
    cases = spread_cases(ev.robot, q, F)
    verdict, bad, overlap = severity_verdict([(c[4], c[3]) for c in cases], th)
    mild = [c[4] for c in cases if c[3] == "mild"]
    sev = [c[4] for c in cases if c[3] == "severe"]
    counts = _class_counts(cases, "mild", th)
    severe_counts = _class_counts(cases, "severe", th)
    mild_in_c = counts.get("severe (C)", 0)
    severe_short = sum(v for k, v in severe_counts.items() if k != "severe (C)")
    own = contact_torque_norm(ev.robot, q, ep.contacts[0].link, ep.contacts[0].point, ep.contacts[0].force)
    checks = []
    for r in _rows(ev, "spread", True):
        case = next((c for c in _sim_cases(ep) if c[0] == r["value"]), None)
        if case is None or r.get("norm_r_steady") is None:
            continue
        pred = contact_torque_norm(ev.robot, q, case[1], case[2], case[3])
        checks.append({"case": r["value"], "pinocchio_N_m": pred, "simulated_steady_r_N_m": r["norm_r_steady"],
                       "relative_gap": abs(r["norm_r_steady"] - pred) / max(pred, 1e-12)})
    sim = ("; simulated steady ‖r‖ (ideal sensing, arm held in A) against Pinocchio: "
           + ", ".join(f"{c['case']} {c['simulated_steady_r_N_m']:.3g} vs {c['pinocchio_N_m']:.3g} N m"
                       for c in checks) if checks else
           "; the simulated check was not run (studies = 0)" if not int(ev.params["studies"]) else "")
    n_mild, n_sev = len(mild), len(sev)
    evidence = {"configuration": list(q), "force_mild_N": F, "force_severe_N": SEVERE_FACTOR * F,
                "cases": len(cases), "links": sorted({c[0] for c in cases}),
                "directions": list(DIRECTIONS), "points": [list(p) for p in POINTS],
                "mild_range_N_m": [min(mild), max(mild)], "severe_range_N_m": [min(sev), max(sev)],
                "mild_classes": counts, "severe_classes": severe_counts,
                "mild_reaching_C": mild_in_c, "severe_not_reaching_C": severe_short,
                "misclassified": len(bad), "overlap": overlap,
                "misclassified_cases": [
                    {"link": c[0], "point": list(c[1]), "direction": c[2], "level": c[3],
                     "norm_r_N_m": c[4], "class": severity_class(c[4], th)}
                    for c in cases if (c[4], c[3]) in set(bad)],
                "episode_site_N_m": own, "simulated_check": checks,
                "conditions": (f"holds at the episode's own site ({own:.2f} N m, "
                               f"{severity_class(own, th)}); across the arm {mild_in_c} of {n_mild} "
                               f"mild cases reach C and {severe_short} of {n_sev} severe ones do not")}
    return Claim(
        "severity-spread", source, statement, verdict,
        f"‖J_cᵀ F‖ with Pinocchio at {name}'s initial configuration, for {F:g} N (the episode's "
        f"force, mild) and {SEVERE_FACTOR * F:g} N (severe) at {len(POINTS)} points of each link in "
        f"{len(DIRECTIONS)} world directions, classified by the thresholds{sim}", evidence,
        f"The same {F:g} N force gives ‖r‖ = ‖J_cᵀ F‖ from {min(mild):.2g} to {max(mild):.2g} N m "
        f"depending on where and in which direction it acts; {SEVERE_FACTOR * F:g} N gives {min(sev):.2g} "
        f"to {max(sev):.2g} N m. With the fixed thresholds ({th.r_low:g}, {th.r_mild:g}, "
        f"{th.r_severe:g} N m) the failure is one-sided: {mild_in_c} of {n_mild} mild cases reach C "
        f"(mild: {_counts_text(counts)}; detected only and undetected are the exam's "
        f"detect-and-continue band, no error), while {severe_short} of {n_sev} severe cases "
        f"({100 * severe_short / max(n_sev, 1):.0f} %) do not reach C (severe: "
        f"{_counts_text(severe_counts)})"
        + ("; the detected ranges of the two levels overlap, so no fixed threshold set separates "
           "them: ‖r‖ measures the joint torque of the contact, not its severity" if overlap else "")
        + f". At the episode's own site it is {own:.2f} N m ({severity_class(own, th)}).")


def _sim_cases(ep):
    from robocheck.analyses.collision_episodes.coverage import spread_cases as sim_cases

    return sim_cases(ep)


# -- law (13): gravity, the reaction, the damping ------------------------------------------------


def gravity_rows(ev) -> list[dict]:
    """Paired rows (same factor, value, seed) of law (13) with and without g: the joint
    travel ``BIAS_WINDOW`` after entering C, its relative change ``bias``."""
    with_g = _rows(ev, "eq13")
    without = {(r["factor"], r["value"]): r for r in _rows(ev, "eq13-nog")}
    out = []
    for r in with_g:
        o = without.get((r["factor"], r["value"]))
        if o is None or not r.get("entered_C") or not o.get("entered_C"):
            continue
        a, b = np.asarray(r["dq_bias"]), np.asarray(o["dq_bias"])
        bias = float(np.linalg.norm(b - a) / max(np.linalg.norm(a), 1e-12))
        out.append({"factor": r["factor"], "value": r["value"], "seed": r["seed"], "holds": bias > BIAS_MIN,
                    "valid": r.get("valid") is not False and o.get("valid") is not False,
                    "violations": r.get("violations", []) + o.get("violations", []),
                    "bias": bias, "travel_with_g": float(np.linalg.norm(a)),
                    "travel_without_g": float(np.linalg.norm(b)),
                    "stops_with_g": r.get("time_to_stop"), "stops_without_g": o.get("time_to_stop")})
    return void_invalid(out)


def gravity_cancelled(ev) -> Claim:
    from robocheck.analyses.collision_episodes.coverage import BIAS_WINDOW
    from robocheck.analyses.collision_episodes.studies import decide

    source, statement = said("eq13-gravity")
    rows = gravity_rows(ev)
    if not rows:
        return _undecided("eq13-gravity", source, statement,
                          "No episode of this run enters C: nothing to study.", ev)
    verdict, conditions, _ = decide(rows)
    ideal = _find(rows, "ideal")
    name, duration = _base(ev, "eq13")
    stop_w = "does not stop" if ideal["stops_without_g"] is None else f"stops after {ideal['stops_without_g']:.2f} s"
    return Claim(
        "eq13-gravity", source, statement, verdict,
        f"the C episode with law (13) as printed and with g left out (τ = K_r r - d M q̇), paired "
        f"runs (ideal sensing, the episode's sensing, seeds): the joint travel {BIAS_WINDOW:g} s after "
        f"entering C; biased if it changes by more than {100 * BIAS_MIN:g} %",
        {"exam": printed("C"), "study": "eq13 / eq13-nog", "base_episode": name, "duration_s": duration,
         "conditions": conditions, "ideal_sensing": ideal, "runs": rows},
        f"On {name} with ideal sensing the arm travels {ideal['travel_with_g']:.3f} rad in the "
        f"{BIAS_WINDOW:g} s after entering C with g cancelled and {ideal['travel_without_g']:.3f} rad "
        f"without (a change of {100 * ideal['bias']:.0f} %: it falls as it reacts); with g it stops "
        f"after {_f(ideal['stops_with_g'], '.2f')} s, without g it {stop_w}. Conditions: {conditions}.")


def reaction_scales(ev) -> Claim:
    """Law (13): the reaction stronger or weaker with the intensity (and direction) of r."""
    source, statement = said("eq13-reaction")
    rows = sorted([r for r in _rows(ev, "eq13", True) if r["factor"] == "force_scale"
                   and r.get("entered_C")], key=lambda r: r["value"])
    passive = {r["value"]: r for r in _rows(ev, "eq13", True) if r["factor"] == "force_scale-passive"
               and r.get("entered_C")}
    if len(rows) < 2:
        left = [r for r in _rows(ev, "eq13") if r["factor"] == "force_scale" and r.get("entered_C")
                and r.get("valid") is False]
        why = ("No episode of this run enters C: nothing to study." if not left else
               f"Only {len(rows)} of the {len(rows) + len(left)} impact-force runs that enter C stay "
               f"in the valid region; the others do not count (first: force x {left[0]['value']:g}: "
               f"{(left[0].get('violations') or ['?'])[0]}).")
        return _undecided("eq13-reaction", source, statement, why, ev)
    table = reaction_rows(rows, passive)
    travels = [t["reaction_travel"] for t in table]
    ok = None not in travels and all(b > a for a, b in zip(travels, travels[1:]))
    name, _ = _base(ev, "eq13")
    return _reaction_claim(statement, table, ok, name)


def reaction_rows(rows, passive) -> list[dict]:
    """The reaction of each impact scale (travel less the passive run's), each row
    holding if it exceeds the previous (smaller) impact's."""
    table = []
    for r in rows:
        p = passive.get(r["value"])
        own = None
        if p is not None:
            own = float(np.linalg.norm(np.asarray(r["dq_bias"]) - np.asarray(p["dq_bias"])))
        table.append({"factor": "force_scale", "value": r["value"], "seed": r["seed"],
                      "peak_norm_r": r["peak_norm_r"], "reaction_travel": own,
                      "direction_cosine": r["direction_cosine"], "holds": None})
    for a, b in zip(table, table[1:]):
        b["holds"] = None if None in (a["reaction_travel"], b["reaction_travel"]) else \
            b["reaction_travel"] > a["reaction_travel"]
    return table


def _reaction_claim(statement, table, ok, name) -> Claim:
    return Claim(
        "eq13-reaction", "text before eq. (13)", statement,
        Verdict.HOLDS if ok else Verdict.DOES_NOT_HOLD,
        "the C episode's impact scaled (the episode's sensing); the reaction is the joint travel "
        "of law (13) less that of the same run with K_r = 0 (the push of the impact itself); its "
        "direction against M⁻¹ K_r r at the entry into C",
        {"study": "eq13", "base_episode": name, "runs": table,
         "conditions": "reaction travel grows with ‖r‖" if ok else "reaction travel not monotone in ‖r‖"},
        f"On {name}, peak ‖r‖ of " + ", ".join(f"{t['peak_norm_r']:.0f}" for t in table)
        + " N m gives a reaction (joint travel beyond the impact's own push) of "
        + ", ".join(_f(t["reaction_travel"]) for t in table)
        + " rad; the joint travel over the first 0.1 s points along M⁻¹ K_r r with a cosine of "
        + ", ".join(f"{t['direction_cosine']:.2f}" for t in table)
        + " (the impact's own push and the damping account for the rest).")


def _stop_time(r):
    return math.inf if r is None or r.get("time_to_stop") is None else r["time_to_stop"]


def damping_rows(ev) -> list[dict]:
    """Each damped run against the undamped reference of the same sensing: stops sooner,
    reacts less (joint travel over the reaction window)."""
    rows = _rows(ev, "damping")
    ref_ideal = _find(rows, "damping", 0.0)
    refs = {("realistic", "as given"): _find(rows, "realistic-d0")}
    for r in rows:
        if r["factor"] == "seed-d0":
            refs[("seed", r["value"])] = r
    out = []
    for r in rows:
        if r["factor"] in ("realistic-d0", "seed-d0") or not r.get("entered_C"):
            continue
        if r["factor"] == "damping" and r["value"] == 0.0:
            continue
        ref = ref_ideal if r["factor"] in ("ideal", "damping") else refs.get((r["factor"], r["value"]))
        if ref is None:
            continue
        sooner = _stop_time(r) < _stop_time(ref)
        slower = r["reaction_travel_rad"] < ref["reaction_travel_rad"]
        out.append({"factor": r["factor"], "value": r["value"], "seed": r["seed"], "holds": sooner and slower,
                    "valid": r.get("valid") is not False and ref.get("valid") is not False,
                    "violations": r.get("violations", []) + ref.get("violations", []),
                    "time_to_stop": r.get("time_to_stop"), "time_to_stop_d0": ref.get("time_to_stop"),
                    "reaction_travel_rad": r["reaction_travel_rad"],
                    "reaction_travel_d0_rad": ref["reaction_travel_rad"]})
    return void_invalid(out)


def damping_tradeoff(ev) -> Claim:
    from robocheck.analyses.collision_episodes.coverage import REACTION_WINDOW
    from robocheck.analyses.collision_episodes.studies import decide

    source, statement = said("eq13-damping")
    rows = damping_rows(ev)
    if not rows:
        return _undecided("eq13-damping", source, statement,
                          "No episode of this run enters C: nothing to study.", ev)
    verdict, conditions, _ = decide(rows)
    sweep = [r for r in rows if r["factor"] == "damping"]
    d0 = _find(_rows(ev, "damping"), "damping", 0.0)
    name, duration = _base(ev, "damping")
    stop0 = _stop_text(d0)
    return Claim(
        "eq13-damping", source, statement, verdict,
        f"the damping d of law (13) swept with ideal sensing on the C episode, against d = 0; the "
        f"episode's sensing and seeds against d = 0 with the same sensing: time to stop and the joint "
        f"travel over the first {REACTION_WINDOW:g} s in C (the reaction)",
        {"study": "damping", "base_episode": name, "duration_s": duration, "conditions": conditions,
         "undamped": d0, "runs": rows},
        f"On {name} without damping the arm {stop0} and travels "
        f"{_f(None if d0 is None else d0.get('reaction_travel_rad'))} rad in the first {REACTION_WINDOW:g} s; "
        + "; ".join(f"d = {r['value']:g}: " + (f"stops after {r['time_to_stop']:.2f} s"
                                                  if r.get("time_to_stop") is not None else
                                                  "has not stopped when the run ends")
                    + f", travels {r['reaction_travel_rad']:.3f} rad" for r in sweep)
        + f". Conditions: {conditions}.")


def _stop_text(r) -> str:
    """How a run in C ended: the stop time, or -- the run cut off before the stop -- how long
    it was in C and its speed then (not a failure to stop: the window ended)."""
    if r is None:
        return "does not enter C"
    if r.get("time_to_stop") is not None:
        return f"stops {r['time_to_stop']:.2f} s after entering C"
    if r.get("time_in_C") is None:
        return "has not stopped when the run ends"
    return (f"has not stopped when the run ends, {r['time_in_C']:.2f} s after entering C "
            f"(still at {r['end_speed']:.2g} rad/s: the window ended, which is no failure to stop)")


# -- the residual: large K, the floor under r_low ----------------------------------------------


def large_k_verdict(ideal_errors, realistic_errors):
    """``(verdict, K_ok)`` from ``[(K, relative error)]`` with ideal sensing and with the
    episode's (only the K whose quiet ``||r||`` stays below r_low): holds if the ideal
    error falls monotonically with K to at most :data:`TRACK_TOL` (``K_ok`` the smallest K
    that reaches it) and some usable realistic K reaches it too; approximately if none
    does; does not hold if the ideal error does not fall or never reaches it."""
    ideal = sorted(ideal_errors)
    errs = [e for _, e in ideal]
    falls = all(b < a for a, b in zip(errs, errs[1:]))
    K_ok = next((K for K, e in ideal if e <= TRACK_TOL), None)
    if not falls or K_ok is None:
        return Verdict.DOES_NOT_HOLD, K_ok
    real_ok = any(e is not None and e <= TRACK_TOL for _, e in realistic_errors)
    return (Verdict.HOLDS if real_ok else Verdict.HOLDS_APPROXIMATELY), K_ok


def large_k(ev) -> Claim:
    source, statement = said("eq10-large-k")
    rows = _rows(ev, "large-k", True)
    ideal = [(r["value"], r["tracking_error"]) for r in rows if r["factor"] == "observer_gain"
             and r.get("tracking_error") is not None]
    real_rows = [r for r in rows if r["factor"] == "observer_gain-realistic"
                 and r.get("tracking_error") is not None]
    if len(ideal) < 2:
        return _undecided("eq10-large-k", source, statement,
                          "No episode of this run has a contact that ends: nothing to study.", ev)
    name, duration = _base(ev, "large-k")
    th = next(e for e in ev.episodes if e.name == name).thresholds
    real = [(r["value"], r["tracking_error"]) for r in real_rows]
    # with the episode's sensing a K counts only if the noise it passes stays under r_low
    usable = [(r["value"], r["tracking_error"]) for r in real_rows
              if r.get("quiet_floor") is not None and r["quiet_floor"] < th.r_low]
    verdict, K_ok = large_k_verdict(ideal, usable)
    floors = [(r["value"], r.get("quiet_floor")) for r in real_rows]
    good = [f"{K:g}" for K, e in usable if e <= TRACK_TOL]
    noisy = [f"{K:g}" for K, f in floors if f is not None and f >= th.r_low]
    cond = (f"τ_c ~ r within {100 * TRACK_TOL:g} % for K >= {K_ok:g} with ideal sensing"
            if K_ok is not None else f"never within {100 * TRACK_TOL:g} % in the sweep with ideal sensing")
    cond += (f"; with the episode's sensing for K = {', '.join(good)}" if good else
             "; never with the episode's sensing")
    cond += (f"; the quiet ‖r‖ reaches r_low for K = {', '.join(noisy)}" if noisy else "")
    best = min(real, key=lambda x: x[1]) if real else None
    return Claim(
        "eq10-large-k", source, statement, verdict,
        f"the observer gain K swept on the contact episode: the RMS of ‖r - τ_c‖ during the "
        f"contact relative to the RMS ‖τ_c‖ (within {100 * TRACK_TOL:g} %), with ideal and with "
        f"the episode's sensing; and the quiet ‖r‖ before the contact (the noise K passes), which "
        f"must stay below r_low", 
        {"study": "large-k", "base_episode": name, "duration_s": duration, "conditions": cond,
         "ideal_errors": ideal, "realistic_errors": real, "quiet_floor_realistic": floors,
         "runs": [r for r in rows if r["factor"] in ("ideal", "realistic", "seed")]},
        f"On {name} the RMS gap ‖r - τ_c‖ during the contact is "
        + ", ".join(f"{100 * e:.0f} %" for _, e in sorted(ideal)) + " of the RMS ‖τ_c‖ for K = "
        + ", ".join(f"{K:g}" for K, _ in sorted(ideal)) + " 1/s with ideal sensing"
        + (f"; with the episode's sensing it is smallest at K = {best[0]:g} ({100 * best[1]:.0f} %), "
           f"while the quiet ‖r‖ grows with K from {_f(floors[0][1])} to {_f(floors[-1][1])} N m "
           f"(r_low = {th.r_low:g} N m): a large K buys the proxy with noise." if best else ".")
        + f" Conditions: {cond}.")


def floor_rows(ev) -> list[dict]:
    """The floor runs of both episodes, each with ``holds`` = floor < its r_low."""
    out = []
    for study, label in (("floor", "free motion"), ("floor-mismatch", "model mismatch")):
        name, _ = _base(ev, study)
        ep = next((e for e in ev.episodes if e.name == name), None)
        for r in _rows(ev, study, True):
            if r.get("floor") is None or ep is None:
                continue
            out.append(dict(r, episode=label, r_low=ep.thresholds.r_low,
                            holds=r["floor"] < ep.thresholds.r_low))
    return out


def r_low_floor(ev) -> Claim:
    source, statement = said("r-low-floor")
    rows = floor_rows(ev)
    if not rows:
        return _undecided("r-low-floor", source, statement,
                          "No episode of this run is free of contact: nothing to study.", ev)
    from robocheck.analyses.collision_episodes.studies import FACTOR_NAMES

    parts, worst = [], {}
    for label in ("free motion", "model mismatch"):
        rs = [r for r in rows if r["episode"] == label]
        if not rs:
            continue
        seeds = [r for r in rs if r["factor"] == "seed"]
        ideal = _find(rs, "ideal")
        top = max(r["floor"] for r in rs if r["factor"] in ("ideal", "realistic", "seed"))
        worst[label] = top
        parts.append(f"{label}: floor {_f(ideal and ideal['floor'])} N m with ideal sensing, up to "
                     f"{top:.3g} N m over the episode's sensing and {len(seeds)} seeds "
                     f"({sum(1 for r in seeds if r['holds'])} of {len(seeds)} below r_low = {rs[0]['r_low']:g})")
        parts_ = [r for r in rs if r["factor"] == "mismatch_part"]
        if parts_ and ideal:
            parts.append(f"{label}, each part of the model error alone (ideal sensing): floor "
                         + ", ".join(f"{r['floor']:.3g} N m with the {r['value'].replace(' only', '')} "
                                     "wrong" for r in parts_)
                         + f" (both: {ideal['floor']:.3g})")
        for f in ("noise_std", "velocity_filter_hz"):
            sw = [r for r in rs if r["factor"] == f]
            if sw:
                bad = [f"{r['value']:g}" for r in sw if not r["holds"]]
                parts.append(f"{label}, {FACTOR_NAMES[f]}: floor "
                             + ", ".join(f"{r['floor']:.2g}" for r in sw) + " for "
                             + ", ".join(f"{r['value']:g}" for r in sw)
                             + (f" (above r_low for {', '.join(bad)})" if bad else ""))
    base = [r for r in rows if r["factor"] in ("ideal", "realistic", "seed")]
    verdict = (Verdict.HOLDS if all(r["holds"] for r in base) else
               Verdict.DOES_NOT_HOLD if not all(r["holds"] for r in base if r["factor"] in ("ideal", "realistic"))
               else Verdict.HOLDS_APPROXIMATELY)
    # the floor is measured on smooth motion; the linearisation study's pose steps are free
    # motion too (no contact), with the accelerations of a step: a false detection there
    # bounds the claim to smooth motion
    steps, false = _step_detections(ev)
    if false:
        parts.append("pose steps without contact (the eq11-linear runs): " + ", ".join(false)
                     + f"; {len(false)} of {len(steps)} detect a contact that is not there")
        if verdict is Verdict.HOLDS:
            verdict = Verdict.HOLDS_APPROXIMATELY
    elif steps:
        parts.append(f"pose steps without contact (the eq11-linear runs): peak ‖r‖ up to "
                     f"{max(r['peak_norm_r'] for r in steps):.2g} N m, below r_low in all {len(steps)}")
    conditions = "; ".join(parts)
    margin = min(r["r_low"] for r in rows) / max(worst.values())
    return Claim(
        "r-low-floor", source, statement, verdict,
        "the largest ‖r‖ without contact, on free motion and on the mismatched model, with ideal "
        "sensing (the model floor), the episode's sensing and seeds (noise + model), and the noise "
        "and velocity filter swept, against each episode's r_low; and the peak ‖r‖ of the "
        "linearisation study's pose steps (free motion with a step's accelerations)",
        {"study": "floor / floor-mismatch / linear", "conditions": conditions, "worst_floor_N_m": worst,
         "margin_r_low_over_floor": margin, "runs": rows, "pose_steps": steps},
        f"{conditions}. r_low sits {margin:.2g} times above the worst floor of smooth motion"
        + (", which holds for smooth motion only: a step of the desired pose raises ‖r‖ "
           "above r_low with no contact." if false else "."))


def _step_detections(ev):
    """``(runs, texts)``: the linearisation study's valid runs (no contact, a step of the
    desired pose) with their peak ||r||, and a text for each that reached r_low."""
    from robocheck.analyses.collision_episodes.studies import FACTOR_NAMES

    name, _ = _base(ev, "linear")
    ep = next((e for e in ev.episodes if e.name == name), None)
    if ep is None:
        return [], []
    r_low = ep.thresholds.r_low
    steps = [r for r in _rows(ev, "linear", True) if r.get("peak_norm_r") is not None]
    false = [f"{FACTOR_NAMES.get(r['factor'], r['factor'])} {r['value']}: ‖r‖ = "
             f"{r['peak_norm_r']:.3g} N m at t = {r['peak_norm_r_t']:.3f} s (states {r['states']})"
             for r in steps if r["peak_norm_r"] >= r_low]
    return steps, false


# -- law (11) exact; B => C; the redundancy of B ------------------------------------------------


def linear_rows(ev) -> list[dict]:
    rows = _rows(ev, "linear")
    for r in rows:
        if r.get("relative_deviation") is not None:
            r["holds"] = bool(r["stayed_in_A"]) and r["relative_deviation"] <= LINEAR_TOL
    return rows


def exact_linearisation(ev) -> Claim:
    from robocheck.analyses.collision_episodes.studies import decide

    source, statement = said("eq11-linear")
    rows = linear_rows(ev)
    if not any(r["holds"] is not None for r in rows):
        return _undecided("eq11-linear", source, statement,
                          "No contact-free episode in this run: nothing to study.", ev)
    verdict, conditions, _ = decide(rows)
    ideal, real = _find(rows, "ideal"), _find(rows, "realistic")
    rates = sorted((r["value"], r["relative_deviation"]) for r in rows if r["factor"] == "control_rate"
                   and r.get("relative_deviation"))
    order = (math.log(rates[0][1] / rates[-1][1]) / math.log(rates[-1][0] / rates[0][0])
             if len(rates) >= 2 and rates[-1][1] > 0 else None)
    name, duration = _base(ev, "linear")
    return Claim(
        "eq11-linear", source, statement, verdict,
        f"free motion after a step of the desired pose at t = 0 (1 cm, 0.02 rad per component): "
        f"the recorded e + delta in A against the closed form from e(0) + delta, e'(0) = 0, over "
        f"{_f(ideal and ideal.get('window_s'))} s (largest gap relative to the step, within "
        f"{100 * LINEAR_TOL:g} %); ideal sensing, the episode's sensing, seeds, step size, gains and "
        "(ideal sensing) the control rate swept", 
        {"study": "linear", "base_episode": name, "duration_s": duration, "conditions": conditions,
         "ideal_sensing": ideal, "realistic": real, "control_rate": rates, "order_in_dt": order,
         "runs": rows},
        f"On {name} the recorded error departs from the closed form by at most "
        f"{100 * ideal['relative_deviation']:.1f} % of the step with ideal sensing at the episode's "
        f"rate" + (", " + ", ".join(f"{100 * d:.1f} % at {k:g} Hz" for k, d in rates)
                   + (f": order {order:.2f} in dt, so the law linearises exactly and the gap is the "
                      "zero-order hold of the sampled law" if order and order > 0.7 else "") if rates else "")
        + f"; with the episode's sensing {100 * real['relative_deviation']:.1f} % (the velocity "
        f"estimate enters the law). Conditions: {conditions}.")


def b_to_c_rows(ev) -> list[dict]:
    rows = _rows(ev, "b-to-c")
    for r in rows:
        if r.get("visited_B"):
            if r["reached_C_from_B"]:  # a pass only if the contact caused the switch
                r["holds"] = bool(r.get("caused_by_contact", True))
            else:
                r["holds"] = False if r["grew_past_r_severe_in_B"] else None
    return void_invalid(rows)


def b_to_c(ev) -> Claim:
    from robocheck.analyses.collision_episodes.studies import decide

    source, statement = said("b-to-c")
    rows = b_to_c_rows(ev)
    if not any(r["holds"] is not None for r in rows):
        return _undecided("b-to-c", source, statement,
                          "No episode of this run is expected to go B → C.", ev)
    verdict, conditions, _ = decide(rows)
    ideal = _find(rows, "ideal")
    sweep = [r for r in rows if r["factor"] == "stiffness"]
    name, duration = _base(ev, "b-to-c")
    return Claim(
        "b-to-c", source, statement, verdict,
        "the growing contact (a wall pushed by the position task of B): ideal sensing, the episode's "
        "sensing, seeds and the wall stiffness swept; a run decides when it visits B and stays in "
        "the valid region (URDF limits, away from a kinematic singularity); it fails if the "
        "first-order response of the true τ_c passes r_severe in B without a switch to C, or if "
        "it switches while that response is below r_severe (a switch the contact did not cause)",
        {"study": "b-to-c", "base_episode": name, "duration_s": duration, "conditions": conditions,
         "ideal_sensing": ideal, "runs": rows},
        f"On {name} with ideal sensing the states are {ideal.get('states')}, B → C at t = "
        f"{_f(ideal.get('t_B_to_C'), '.3f')} s; with the wall's stiffness "
        + ", ".join(f"{r['value']:g} N/m: {r.get('states', 'failed')}"
                    + (f" (t = {r['t_B_to_C']:.3f} s, response of τ_c "
                       f"{_f(r.get('response_at_B_to_C'))} N m)" if r.get("t_B_to_C") else "")
                    + ("" if r.get("valid", True) else
                       f", invalid: {(r.get('violations') or ['?'])[0]}") for r in sweep)
        + f". Conditions: {conditions}.")


def consistent_projector(J, M):
    """``N^T = I - J_p^T Lambda J_p M^-1`` with ``Lambda = (J_p M^-1 J_p^T)^-1`` (6x6)."""
    Jp = J[:3]
    Minv = np.linalg.inv(M)
    Lam = np.linalg.inv(Jp @ Minv @ Jp.T)
    return np.eye(6) - Jp.T @ Lam @ Jp @ Minv


def projector_rank(N) -> int:
    return int(np.sum(np.linalg.svd(N, compute_uv=False) > RANK_TOL))


def redundancy(ev, projector=consistent_projector, every: int = 25) -> Claim:
    """State B leaves n - m = 3 degrees of redundancy: the rank of N^T along B episodes."""
    from robocheck.analyses.arm6r.robot import inertia_matrix
    from robocheck.analyses.arm6r.task import task_terms

    source, statement = said("b-redundancy")
    data = ev.robot.new_data()
    ranks, kernel, names, samples = [], [], [], 0
    for _, ep, rec, out in ev.simulated():
        inB = np.nonzero(out.trace.state == 1)[0][::every]
        if not inB.size:
            continue
        names.append(ep.name)
        for k in inB:
            q = out.trace.q[k]
            M = inertia_matrix(ev.robot, data, q)
            _, J, _, _ = task_terms(ev.robot, data, q, np.zeros(6))
            ranks.append(projector_rank(projector(J, M)))
            kernel.append(6 - int(np.linalg.matrix_rank(J[:3])))
            samples += 1
    if not samples:
        return Claim("b-redundancy", source, statement, Verdict.UNDECIDED,
                     "rank of the projector", {}, "No episode of this run visits B.")
    ok = all(r == 3 for r in ranks) and ranks == kernel
    return Claim(
        "b-redundancy", source, statement, Verdict.HOLDS if ok else Verdict.DOES_NOT_HOLD,
        f"the rank of Nᵀ = I - J_pᵀ Λ J_p M⁻¹ (singular values above {RANK_TOL:g}; a "
        f"projector's nonzero ones are >= 1) with Pinocchio's M and J at every {every}th sample in B, against the dimension "
        "of the kernel of J_p (6 - rank J_p)",
        {"episodes": names, "samples": samples, "ranks": sorted(set(ranks)),
         "kernel_dims": sorted(set(kernel))},
        f"At {samples} configurations in B ({', '.join(names)}) the projector has rank "
        f"{'/'.join(str(r) for r in sorted(set(ranks)))} and the kernel of J_p dimension "
        f"{'/'.join(str(r) for r in sorted(set(kernel)))}: "
        + ("n - m = 3 directions are left to τ_0." if ok else "not the n - m = 3 the text states."))


def coverage_claims(ev) -> list[Claim]:
    """The claims of this module, in report order."""
    return [jacobian_nonsingular(ev), severity_spread(ev), r_low_floor(ev), large_k(ev),
            exact_linearisation(ev),
            redundancy(ev), b_to_c(ev), null_space_behaviour(ev), law_independence(ev),
            gravity_cancelled(ev), reaction_scales(ev), damping_tradeoff(ev)]


def coverage_tables(ev) -> list[Table]:
    """A robustness table (parameters x outcome) per coverage claim with a study."""
    from robocheck.analyses.collision_episodes.studies import robustness_table

    out = []
    for cid, rows, metric, heading in (
            ("eq13-gravity", gravity_rows(ev), "bias", "change of the travel without g (rel.)"),
            ("eq13-damping", damping_rows(ev), "time_to_stop", "time to stop [s]"),
            ("eq11-linear", linear_rows(ev), "relative_deviation", "gap to the closed form (rel.)"),
            ("b-to-c", b_to_c_rows(ev), "states", "visited states"),
            ("eq13-reaction", _reaction_table_rows(ev), "reaction_travel", "reaction travel [rad]"),
            ("r-low-floor", [dict(r, factor=f"{r['episode']}: {r['factor']}") for r in floor_rows(ev)],
             "floor", "largest ‖r‖ without contact [N m]")):
        if rows:
            out.append(robustness_table(cid, rows, metric, heading))
    rows = _rows(ev, "large-k")
    if rows:
        by_k = {}
        for r in rows:
            if r["factor"].startswith("observer_gain"):
                by_k.setdefault(r["value"], {})[r["factor"]] = r
        trs = [{"factor": "K [1/s]", "value": f"{K:g}",
                "outcome": "holds" if (d.get("observer_gain") or {}).get("tracking_error", 1) <= TRACK_TOL
                else "fails",
                "metric": f"{_f((d.get('observer_gain') or {}).get('tracking_error'))} / "
                          f"{_f((d.get('observer_gain-realistic') or {}).get('tracking_error'))} / "
                          f"{_f((d.get('observer_gain-realistic') or {}).get('quiet_floor'))}"}
               for K, d in sorted(by_k.items())]
        out.append(Table("robustness-eq10-large-k", "Robustness of eq10-large-k",
                         [("factor", "factor"), ("value", "value"), ("outcome", "outcome (ideal)"),
                          ("metric", "gap ideal / gap realistic / quiet ‖r‖ [N m]")], trs,
                         "K swept; the gap: RMS ‖r - τ_c‖ / RMS ‖τ_c‖ during the contact."))
    sev = severity_table(ev)
    if sev is not None:
        out.append(sev)
    return out


def _reaction_table_rows(ev):
    rows = _rows(ev, "eq13")
    sweep = sorted([r for r in rows if r["factor"] == "force_scale" and r.get("entered_C")],
                   key=lambda r: r["value"])
    passive = {r["value"]: r for r in rows if r["factor"] == "force_scale-passive" and r.get("entered_C")}
    return reaction_rows(sweep, passive)


def severity_table(ev):
    """Per link: the range of ||r|| of the mild force and the cases misclassified."""
    name, _ = _base(ev, "spread")
    ep = next((e for e in ev.episodes if e.name == name), None)
    if ep is None or not ep.contacts:
        return None
    th = ep.thresholds
    F = float(np.linalg.norm(ep.contacts[0].force))
    cases = spread_cases(ev.robot, ep.initial_q, F)
    rows = []
    for link in dict.fromkeys(c[0] for c in cases):
        for level in ("mild", "severe"):
            cs = [c for c in cases if c[0] == link and c[3] == level]
            _, bad, _ = severity_verdict([(c[4], c[3]) for c in cs], th)
            rows.append({"factor": link, "value": f"{level}, {(1 if level == 'mild' else SEVERE_FACTOR) * F:g} N",
                         "outcome": f"{len(bad)} of {len(cs)} misclassified",
                         "metric": f"{min(c[4] for c in cs):.2g} .. {max(c[4] for c in cs):.2g}"})
    return Table("robustness-severity-spread", "Robustness of severity-spread",
                 [("factor", "link"), ("value", "force"), ("outcome", "outcome"),
                  ("metric", "‖J_cᵀ F‖ range [N m]")], rows,
                 f"{len(POINTS)} points x {len(DIRECTIONS)} directions per link, at {name}'s initial "
                 "configuration.")


# -- eq. (12): where the orientation drift in B comes from -----------------------------------------


def drift_rows(ev) -> list[dict]:
    """The drift study's runs (law B's parts one at a time, ideal sensing)."""
    return [r for r in _rows(ev, "drift") if r.get("visited_B")]


def drift_table(ev):
    from robocheck.analyses.collision_episodes.studies import robustness_table

    rows = drift_rows(ev)
    if not rows:
        return None
    for r in rows:
        r["holds"] = r["position_error_B_m"] < _position_tolerance()
        r["drift"] = (f"{r['orientation_drift_B_rad']:.3g} rad, elbow {r['elbow_travel_B_rad']:.3g} rad, "
                      f"peak {r['peak_speed_B']:.3g} rad/s ({r['states']})")
    t = robustness_table("eq12-drift", rows, "drift", "orientation drift, elbow travel, peak speed in B")
    t.caption = ("Law B's parts one at a time, ideal sensing, on the eq12 study's base episode; "
                 "outcome: the position task kept in B.")
    return t


def _position_tolerance():
    from robocheck.analyses.collision_episodes.plan import POSITION_TOLERANCE_B

    return POSITION_TOLERANCE_B


def drift_finding(ev):
    """``(text, sag_dominates)``: what the drift study shows of the orientation drift in B
    (None, None without the study)."""
    rows = {r["value"]: r for r in drift_rows(ev)}
    need = ("printed", "tau_0 = 0", "+ null gravity comp.", "+ null damping", "tool (both)",
            "tau_0 = 0, both")
    if not all(k in rows for k in need):
        return None, None

    def d(k):
        return rows[k]["orientation_drift_B_rad"]

    share = d("tau_0 = 0") / max(d("printed"), 1e-12)
    comp = rows["+ null gravity comp."]
    text = (f" Drift study (ideal sensing, law B's parts one at a time): the printed law drifts "
            f"{d('printed'):.2f} rad, and {d('tau_0 = 0'):.2f} rad with τ_0 = 0, so "
            f"{100 * share:.0f} % of it is gravity sag in the uncompensated null space, not "
            f"compliance to τ_0 (null damping alone: {d('+ null damping'):.2f} rad). Null-space "
            f"gravity compensation alone makes it worse ({d('+ null gravity comp.'):.2f} rad, "
            f"self-motion up to {comp['peak_speed_B']:.0f} rad/s, states {comp['states']}), since "
            f"nothing then damps the self-motion. With both departures it is "
            f"{d('tool (both)'):.2f} rad, {d('tau_0 = 0, both'):.2f} rad of it with τ_0 = 0: "
            f"compliance to τ_0 = K_r r accounts for "
            f"{d('tool (both)') - d('tau_0 = 0, both'):.2f} rad.")
    return text, share > 0.5


# -- eq. (12) as printed: what moves in the null space -----------------------------------------


def _at(curve, t):
    """The drift and peak speed so far of a drift curve at time ``t`` (the last point before)."""
    pts = [p for p in curve if p[0] <= t + 1e-12] or curve[:1]
    return pts[-1][1], pts[-1][2]


def _null_run(r) -> dict:
    """One drift-study run, read up to the moment it left the valid region (if it did, in B)."""
    t_inv, t_b = r.get("t_invalid"), r.get("t_enter_B")
    left_in_b = t_inv is not None and t_b is not None and t_inv >= t_b
    drift, speed = _at(r["drift_curve"], t_inv) if left_in_b else (
        r["orientation_drift_B_rad"], r["peak_speed_B"])
    return {"law": r["value"], "states": r["states"], "valid": r.get("valid") is not False,
            "whole_B_drift_rad": r["orientation_drift_B_rad"], "whole_B_peak_speed_rad_s": r["peak_speed_B"],
            "left_valid_region_in_B": left_in_b, "t_enter_B": t_b, "t_invalid": t_inv,
            "after_entering_B_s": None if not left_in_b else t_inv - t_b,
            "drift_rad": drift, "peak_speed_rad_s": speed, "violations": r.get("violations", [])}


def _null_row(n) -> dict:
    """A drift-study run as its evidence row: ``after_entering_B_s`` None if it stayed in the
    valid region through B; the drift and peak speed up to then, and over all of B; ``valid``
    and, in the order first left, the ``violations``."""
    return {"law": n["law"], "states": n["states"], "after_entering_B_s": n["after_entering_B_s"],
            "drift_rad": n["drift_rad"], "peak_speed_rad_s": n["peak_speed_rad_s"],
            "whole_B_drift_rad": n["whole_B_drift_rad"], "valid": n["valid"],
            "violations": n["violations"]}


def _null_text(n) -> str:
    where = (f"leaves the valid region {n['after_entering_B_s']:.2f} s after entering B "
             f"(first left: {(n['violations'] or ['?'])[0]}), having drifted {n['drift_rad']:.2f} rad at up to "
             f"{n['peak_speed_rad_s']:.2g} rad/s (the run goes on to {n['whole_B_drift_rad']:.2f} rad "
             f"at up to {n['whole_B_peak_speed_rad_s']:.2g} rad/s beyond it, not counted)"
             if n["left_valid_region_in_B"] else
             f"drifts {n['drift_rad']:.2f} rad at up to {n['peak_speed_rad_s']:.2g} rad/s"
             + ("" if n["valid"] else f" (invalid before B: {(n['violations'] or ['?'])[0]})"))
    return f"{n['law']}: {where}"


def null_space_behaviour(ev) -> Claim:
    """Law (12) as printed: is the null-space motion in B the reaction to tau_0 = K_r r?

    The drift study (ideal sensing) runs the printed law with tau_0 = K_r r and with
    tau_0 = 0: if the arm moves as far (or leaves its limits as soon) without tau_0, what
    moves it is gravity in the uncompensated null space, not a reaction to the contact.
    A run is read up to the moment it leaves the valid region: leaving it in B, under the
    law being judged, is the finding, and what follows is not counted."""
    source, statement = said("eq12-null-space")
    rows = {r["value"]: r for r in drift_rows(ev)}
    if "printed" not in rows or "tau_0 = 0" not in rows:
        return _undecided("eq12-null-space", source, statement,
                          "No episode of this run visits B under law (12): nothing to study.", ev)
    runs = {k: _null_run(r) for k, r in rows.items()}
    p, z = runs["printed"], runs["tau_0 = 0"]
    name, _ = _base(ev, "drift")
    evidence = {"study": "drift", "base_episode": name, "runs": [_null_row(n) for n in runs.values()]}
    if not p["valid"] and not p["left_valid_region_in_B"]:
        return Claim("eq12-null-space", source, statement, Verdict.UNDECIDED, "drift study", evidence,
                     f"The printed law's run left the valid region before B: {_null_text(p)}.")
    share = z["drift_rad"] / max(p["drift_rad"], 1e-12)
    sag = share > 0.5 or z["left_valid_region_in_B"]
    verdict = Verdict.DOES_NOT_HOLD if p["left_valid_region_in_B"] or sag else Verdict.HOLDS
    evidence.update(gravity_share=share, sag_dominates=sag)
    others = [runs[k] for k in ("+ null gravity comp.", "+ null damping", "tool (both)", "tau_0 = 0, both")
              if k in runs]
    both, both0 = runs.get("tool (both)"), runs.get("tau_0 = 0, both")
    comp = ("" if not (both and both0) or both["left_valid_region_in_B"] else
            f" With null-space gravity compensation and damping (the tool's law B) the null space "
            f"carries τ_0: {both['drift_rad']:.2f} rad, {both0['drift_rad']:.2f} rad of it with "
            f"τ_0 = 0, so {max(0.0, both['drift_rad'] - both0['drift_rad']):.2f} rad is the "
            "reaction to the contact.")
    return Claim(
        "eq12-null-space", source, statement, verdict,
        f"the drift study on {name} (ideal sensing): law (12) as printed with τ_0 = K_r r and with "
        "τ_0 = 0, and with null-space gravity compensation and/or damping added; orientation drift "
        "and peak joint speed in B, each run read up to the moment it leaves the valid region (URDF "
        "limits, singularity)", evidence,
        f"As printed the null space carries no gravity compensation. The drift runs: "
        f"{_null_text(p)}; "
        f"{_null_text(z)}"
        + (f". Without τ_0 the arm moves {100 * share:.0f} % as far: the self-motion is a gravity "
           "collapse, not a reaction to the contact" if sag else
           f". Without τ_0 it moves {100 * share:.0f} % as far: the self-motion is the reaction")
        + ". " + "; ".join(_null_text(n) for n in others) + "." + comp)


# -- r does not depend on the law that runs ------------------------------------------------------


def law_independence_rows(ev) -> list[dict]:
    """Each run of the same contact under another law (ideal sensing): the drift study's laws B
    (read up to the moment a run left the valid region) and the eq13 / eq13-nog pair of law
    (13) with and without g (valid runs only), with ``||r - r_ref||``'s largest value."""
    out = []
    for r in drift_rows(ev):
        t_inv = r.get("t_invalid")
        pts = [p for p in r["residual_gap_curve"] if t_inv is None or p[0] <= t_inv + 1e-12]
        if pts:
            out.append({"study": "drift", "law": f"law B {r['value']}", "states": r["states"],
                        "gap_N_m": pts[-1][1], "read_to_s": pts[-1][0], "peak_tau_c": r["peak_tau_c"],
                        "valid": r.get("valid") is not False, "violations": r.get("violations", [])})
    for study, law in (("eq13", "law (13)"), ("eq13-nog", "law (13) without g")):
        r = _find(_rows(ev, study, True), "ideal")
        if r is not None and r.get("residual_gap") is not None:
            out.append({"study": study, "law": law, "states": r["states"], "gap_N_m": r["residual_gap"],
                        "read_to_s": r.get("duration"), "peak_tau_c": r.get("peak_tau_c"), "valid": True})
    return out


def law_independence(ev) -> Claim:
    """Text after eq. (9): tau is the torque applied in any state, so r and (10) do not depend
    on the law: under every law the residual must stay on eq. (10)'s response to the true
    tau_c within the episode's residual tolerance."""
    source, statement = said("r-law-independent")
    rows = law_independence_rows(ev)
    if not rows:
        return _undecided("r-law-independent", source, statement,
                          "No study of this run runs one contact under several laws.", ev)
    bases = [_base(ev, "drift")[0], _base(ev, "eq13")[0]]
    tol = min(float(e.audit.residual_tolerance) for e in ev.episodes if e.name in bases)
    worst = max(rows, key=lambda r: r["gap_N_m"])
    verdict = Verdict.HOLDS if worst["gap_N_m"] <= tol else Verdict.DOES_NOT_HOLD
    return Claim(
        "r-law-independent", source, statement, verdict,
        "the same contact under each law, ideal sensing: the drift study's seven variants of law B "
        "(A B A) and law (13) with and without g (A C); ‖r - r_ref‖, r_ref eq. (10)'s trapezoidal "
        "response to the true τ_c, over each run (up to the moment it left the valid region), "
        f"against the episodes' residual tolerance {tol:g} N m",
        {"runs": rows, "tolerance_N_m": tol, "worst": worst},
        f"Under {len(rows)} laws the residual stays within {worst['gap_N_m']:.2g} N m of eq. (10)'s "
        f"response to the true τ_c (worst: {worst['law']}; peak ‖τ_c‖ up to "
        f"{max(r['peak_tau_c'] or 0 for r in rows):.3g} N m; tolerance {tol:g} N m): "
        + ", ".join(f"{r['law']} {r['gap_N_m']:.2g}" for r in rows)
        + (". The law changes the motion and so τ_c, not how r follows it." if verdict is Verdict.HOLDS
           else ". Under at least one law r leaves (10): the residual depends on the law."))


# -- J nonsingular in the region of interest --------------------------------------------------------


def _study_sigmas(ev) -> list[dict]:
    """Every study run's smallest singular values of J and J_p along its true motion."""
    out = []
    for study, results in ev.studies.items():
        for res in results:
            if res.get("min_sigma") is None:
                continue
            out.append({"study": study, "factor": res["factor"], "value": res["value"],
                        "min_sigma": res["min_sigma"], "min_sigma_p": res["min_sigma_p"]})
    return out


def jacobian_nonsingular(ev) -> Claim:
    """Eq. (2): the analytic Jacobian J is nonsingular in the region of interest.  The ZYX
    analytic J is singular where the geometric one is, or at pitch +-pi/2; law (11) inverts
    it and law (12) inverts J_p M^-1 J_p^T.  Audited along every episode (the singularity
    watch) and every study run (the validity audit)."""
    from robocheck.analyses.arm6r.audit import PITCH_MARGIN, SINGULAR_SIGMA

    source, statement = said("jacobian-nonsingular")
    eps = []
    for _, ep, rec, _ in ev.simulated():
        w = rec["audit"].get("singularity") or {}
        if w.get("watched") and w.get("min_sigma") is not None:
            eps.append({"name": ep.name, "min_sigma": w["min_sigma"], "min_sigma_t": w["min_sigma_t"],
                        "max_abs_pitch": w["max_abs_pitch"], "pitch_margin": w["pitch_margin_rad"]})
    if not eps:
        return Claim("jacobian-nonsingular", source, statement, Verdict.UNDECIDED,
                     "singularity watch", {}, "No episode of this run was watched for singularities.")
    runs = _study_sigmas(ev)
    near_ep = [e for e in eps if e["min_sigma"] < SINGULAR_SIGMA or e["pitch_margin"] < PITCH_MARGIN]
    near_runs = [r for r in runs if min(r["min_sigma"], r["min_sigma_p"]) < SINGULAR_SIGMA]
    verdict = (Verdict.DOES_NOT_HOLD if near_ep else Verdict.HOLDS_APPROXIMATELY if near_runs
               else Verdict.HOLDS)
    lo = min(eps, key=lambda e: e["min_sigma"])
    pitch = max(eps, key=lambda e: e["max_abs_pitch"])
    from robocheck.analyses.collision_episodes.studies import FACTOR_NAMES, _fmt

    by_study = {}
    for r in near_runs:
        by_study.setdefault(r["study"], []).append(r)
    runs_text = (f"; of {len(runs)} study runs, {len(near_runs)} came closer than {SINGULAR_SIGMA:g} "
                 "(the studies push the method beyond the suite's motions): "
                 + ", ".join(f"{st} {len(rs)} of {sum(1 for r in runs if r['study'] == st)} (smallest "
                             f"{min(min(r['min_sigma'], r['min_sigma_p']) for r in rs):.2g}, e.g. "
                             f"{FACTOR_NAMES.get(rs[0]['factor'], rs[0]['factor'])} {_fmt(rs[0]['value'])})"
                             for st, rs in by_study.items())
                 if near_runs else
                 f"; every one of {len(runs)} study runs stays above {SINGULAR_SIGMA:g} (smallest "
                 f"{min((min(r['min_sigma'], r['min_sigma_p']) for r in runs), default=float('nan')):.3g})"
                 if runs else "")
    return Claim(
        "jacobian-nonsingular", source, statement, verdict,
        "the smallest singular value of the geometric Jacobian (Pinocchio, sampled along the true "
        f"motion) against {SINGULAR_SIGMA:g}, and the ZYX pitch against +-pi/2 (within "
        f"{PITCH_MARGIN:g} rad), on every episode; the study runs' J and J_p from their validity audit",
        {"episodes": eps, "study_runs_near": near_runs, "study_runs": len(runs),
         "threshold": SINGULAR_SIGMA, "pitch_margin": PITCH_MARGIN},
        f"Along the {len(eps)} episodes the smallest singular value of J is {lo['min_sigma']:.3g} "
        f"({lo['name']}, t = {lo['min_sigma_t']:.3f} s) and |pitch| at most {pitch['max_abs_pitch']:.3g} "
        f"rad ({pitch['name']})"
        + (": " + ", ".join(e["name"] for e in near_ep) + " come near a singularity of J"
           if near_ep else ": the suite's region of interest is nonsingular") + runs_text + ".")
