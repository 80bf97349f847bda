"""The threshold-roc prose, tables and plain data: built from the numbers."""

from __future__ import annotations

import math

import numpy as np

from robocheck.analyses.core.result import Section, Table
from robocheck.analyses.threshold_roc import metrics as mt
from robocheck.analyses.threshold_roc.compute import SLIGHTLY, rule_of_three, suite_set
from robocheck.analyses.threshold_roc.scenarios import CLASSES, MILD_FORCE, SEVERE_FORCE

APPROXIMATION = (
    "The thresholds act on the control law only after a switch: until the first transition the "
    "arm runs law A whatever the thresholds, so the open-loop trace is the closed-loop one up to "
    "the first switch. Detection (the first ||r|| >= r_low, the exam's t_detect), the first "
    "transition, its time and its target (B or C), the false alarms of free motion up to the "
    "first one, and every delay in this report are therefore exact. After the first switch law B "
    "or C would move the arm differently; the residual estimates J_c(q)^T F whatever the law, so "
    "for a prescribed force (ramp, pulse) later transitions change only through J_c(q) and the "
    "noise, while a spring's force depends on the motion itself. The worst state reached (hence "
    "the error rate, mild -> C and impact kept in B) and the A -> B switches per contact are "
    "estimates on that basis; the first transition is checked against closed-loop re-runs.")
#: the Pareto table shows at most this many sets (the JSON data holds all)
PARETO_ROWS = 20
COLUMNS = [("r_low", "r_low [N m]"), ("r_mild", "r_mild [N m]"), ("r_severe", "r_severe [N m]"),
           ("ratio", "r_mild / r_low"), ("false_detections", "false detections [1/h]"),
           ("false_switches", "false switches [1/h]"), ("error", "error rate"),
           ("mild_to_c", "mild -> C"), ("severe_in_b", "impact kept in B"),
           ("detect_mild", "P detect (mild)"), ("detect_severe", "P detect (impact)"),
           ("reaction_delay_ms", "reaction delay [ms]")]


def _num(x, digits=4):
    x = float(x)
    return x if math.isnan(x) or math.isinf(x) else round(x, digits)


def set_row(m, g, label: str = "") -> dict:
    """One table row of set ``g``."""
    rl, rm, rs = m.sets[g]
    delay = mt.reaction_delay(m)[g]
    row = {"r_low": _num(rl), "r_mild": _num(rm), "r_severe": _num(rs), "ratio": _num(rm / rl, 3),
           "false_detections": _num(m.false_detections[g], 1),
           "false_switches": _num(m.false_switches[g], 1), "error": _num(m.error[g], 3),
           "mild_to_c": _num(m.mild_to_c[g], 3), "severe_in_b": _num(m.severe_in_b[g], 3),
           "detect_mild": _num(m.p_detect["mild"][g], 3), "detect_severe": _num(m.p_detect["severe"][g], 3),
           "reaction_delay_ms": _num(1e3 * delay, 2)}
    if label:
        row = {"set": label, **row}
    return row


def pareto_rows(ev) -> list[dict]:
    """The Pareto-optimal sets, fewest false detections, then lowest error, first."""
    m = ev.metrics
    idx = np.nonzero(ev.pareto)[0]
    order = np.lexsort((mt.reaction_delay(m)[idx], m.error[idx], m.false_detections[idx]))
    return [{**set_row(m, int(g)), "recommended": bool(g == ev.best)} for g in idx[order]]


def tables(ev) -> list[Table]:
    m = ev.metrics
    cmp_rows = [set_row(m, ev.best, "recommended")]
    if ev.best_slight is not None and ev.best_slight != ev.best:
        cmp_rows.append(set_row(m, ev.best_slight, f"best with r_mild <= {SLIGHTLY} r_low"))
    cmp_rows.append(set_row(m, ev.suite, "the episode suite's"))
    out = [
        Table("compare", "Recommended set against the alternatives", [("set", "set")] + COLUMNS,
              cmp_rows, "Error rate: mean over touch, mild, impact of the runs whose worst state "
              "is not the desired one (A, B, C); after the first switch an open-loop estimate."),
        Table("pareto", "Pareto-optimal threshold sets", COLUMNS + [("recommended", "recommended")],
              pareto_rows(ev)[:PARETO_ROWS],
              f"Not dominated in (false detections, false switches, error rate, reaction delay); "
              f"{int(ev.pareto.sum())} of {len(m.sets)} sets, at most {PARETO_ROWS} shown."),
        Table("classes", "Per class, recommended set",
              [("class", "class"), ("runs", "runs"), ("p_detect", "P detect"),
               ("delay_median_ms", "detection delay median [ms]"),
               ("delay_p90_ms", "detection delay p90 [ms]"), ("p_switch", "P switch"),
               ("first_correct", "first switch as desired"), ("correct", "worst state as desired"),
               ("switches", "A -> B switches per contact")],
              [class_row(m, c, ev.best) for c in CLASSES],
              f"Classes by the peak force felt: touch < {MILD_FORCE:g} N <= mild < "
              f"{SEVERE_FORCE:g} N <= impact."),
        Table("noise", "Free-motion ||r|| by sensing and model",
              [("sensing", "sensing"), ("mismatch", "model mismatch"), ("max_norm_r", "max ||r|| [N m]")],
              [{"sensing": s, "mismatch": mm, "max_norm_r": _num(v)} for (s, mm), v in ev.noise.items()],
              "The floor r_low must clear: encoder noise differentiated into velocity, "
              "quantisation, and the controller's model errors."),
    ]
    return out


def class_row(m, c, g) -> dict:
    return {"class": c, "runs": m.n[c], "p_detect": _num(m.p_detect[c][g], 3),
            "delay_median_ms": _num(1e3 * m.detect_delay_median[c][g], 2),
            "delay_p90_ms": _num(1e3 * m.detect_delay_p90[c][g], 2),
            "p_switch": _num(m.p_switch[c][g], 3), "first_correct": _num(m.first_correct[c][g], 3),
            "correct": _num(m.correct[c][g], 3), "switches": _num(m.switches_per_contact[c][g], 3)}


def summary_line(ev) -> str:
    m, g = ev.metrics, ev.best
    rl, rm, rs = m.sets[g]
    return (f"{len(ev.contact)} contact and {len(ev.free)} free-motion runs, {len(m.sets)} threshold "
            f"sets: recommended (r_low, r_mild, r_severe) = ({rl:.3g}, {rm:.3g}, {rs:.3g}) N m, "
            f"error rate {m.error[g]:.1%}, {m.false_detections[g]:.0f} false detections/h")


def tradeoff(ev) -> str:
    """The recommended set's trade-off in words."""
    m, g = ev.metrics, ev.best
    rl, rm, rs = m.sets[g]
    peak = max(ev.noise.values()) if ev.noise else float("nan")
    fd = m.false_detections[g]
    alarms = (f"no false detection in {m.free_time:.0f} s of free motion (at 95 % fewer than "
              f"{rule_of_three(m.free_time):.0f} per hour: a longer campaign, size > 1, tightens it)"
              if fd == 0 else f"{fd:.0f} false detections per hour of free motion")
    delay = mt.reaction_delay(m)[g]
    return (f"r_low = {rl:.3g} N m sits {rl / peak:.2f} times above the largest free-motion "
            f"||r|| ({peak:.3g} N m): {alarms}. It detects {m.p_detect['mild'][g]:.0%} of mild "
            f"contacts (median delay {1e3 * m.detect_delay_median['mild'][g]:.0f} ms) and "
            f"{m.p_detect['severe'][g]:.0%} of impacts, and {m.p_detect['touch'][g]:.0%} of gentle "
            f"touches. r_mild = {rm:.3g} N m ({rm / rl:.2f} r_low) and r_severe = {rs:.3g} N m "
            f"send {m.mild_to_c[g]:.0%} of mild contacts to C and keep {m.severe_in_b[g]:.0%} of "
            f"impacts in B; an impact is reacted to after {1e3 * delay:.0f} ms (median). Raising "
            f"r_severe keeps more mild contacts out of C at the price of impacts kept in B; "
            f"lowering r_low below the noise floor buys earlier detection with false alarms.")


def sections(ev) -> list[Section]:
    m = ev.metrics
    return [
        Section("campaign", "The campaign", [
            f"{len(ev.contact)} contact runs ({', '.join(f'{m.n[c]} {c}' for c in CLASSES)} by the "
            f"peak force felt) at sites along the arm, in random directions, with ramp, pulse and "
            f"spring profiles, and {len(ev.free)} free-motion runs ({m.free_time:.0f} s), under "
            "sensing draws (encoder noise, resolution, velocity filter) and model-mismatch draws "
            "(mass and friction of the controller's model). Each run was simulated once, open "
            f"loop in state A, and its ||r|| replayed for {len(m.sets)} threshold sets."
            + (f" {len(ev.failed)} run(s) diverged and are left out." if ev.failed else "")]),
        Section("approximation", "What is exact and what is estimated", [APPROXIMATION]),
        Section("recommendation", "Recommended thresholds", [tradeoff(ev)]),
    ]


def data(ev) -> dict:
    m = ev.metrics
    return {"recommended": set_row(m, ev.best), "suite_set": list(suite_set()),
            "free_motion_s": m.free_time, "runs": {"contact": len(ev.contact), "free": len(ev.free),
                                                   "failed": [r.name for r in ev.failed]},
            "classes": {c: m.n[c] for c in CLASSES}, "pareto": pareto_rows(ev),
            "first_transition_reruns": ev.first_transition,
            **({"budget": ev.budget} if ev.budget else {})}
