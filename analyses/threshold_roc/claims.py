"""The exam's statements on the thresholds, each judged by the campaign's numbers.

Source: the paragraph after ``0 < r_low < r_mild < r_severe`` in the official
solution.  Every verdict states its conditions: the campaign's sensing and
mismatch draws, its free-motion time, and the open-loop approximation of
:mod:`.grid` where it applies.
"""

from __future__ import annotations

import numpy as np

from robocheck.analyses.core.result import Claim, Verdict
from robocheck.analyses.exams.method import declared_claims, said
from robocheck.analyses.threshold_roc.compute import SLIGHTLY, rule_of_three
from robocheck.analyses.threshold_roc.solution import num, pct

#: the detection probability of mild contacts and impacts that counts as reliable
RELIABLE = 0.9
#: "few false positives": at most this many false detections per hour, shown by the
#: 95 % bound of the free-motion time (one per minute of operation)
FEW_PER_HOUR = 60.0


#: the statements of the pack (``method.yaml`` ``statements``) this analysis decides
STUDIED = ("r-low-above-noise", "r-mild-slightly-above", "hysteresis-r-low")


def all_claims(ev) -> list[Claim]:
    """The claims in report order, of the statements the pack declares."""
    return declared_claims([r_low_above_noise(ev), r_mild_slightly_above(ev), hysteresis(ev)])


def _set(m, g) -> str:
    return "(" + ", ".join(f"{num(x)}" for x in m.sets[g]) + ") N m"


def r_low_above_noise(ev) -> Claim:
    m = ev.metrics
    source, statement = said("r-low-above-noise")
    zero = np.nonzero(m.false_detections == 0)[0]
    peak = max(ev.noise.values()) if ev.noise else float("nan")
    worst = max(ev.noise, key=ev.noise.get) if ev.noise else ("", "")
    ev_ = {"noise_peak": peak, "noise_peak_draw": list(worst), "free_motion_s": m.free_time,
           "false_rate_bound_per_h": rule_of_three(m.free_time),
           "noise_by_draw": [{"sensing": s, "mismatch": mm, "max_norm_r": v}
                             for (s, mm), v in ev.noise.items()]}
    if not len(zero):
        return Claim("r-low-above-noise", source, statement, Verdict.DOES_NOT_HOLD,
                     "campaign: upcrossings of r_low in free motion", ev_,
                     f"Every r_low of the grid (up to {m.sets[:, 0].max():.3g} N m) is crossed in "
                     f"free motion: the noise and mismatch peak is {num(peak)} N m.")
    g = int(zero[np.argmin(m.sets[zero, 0])])
    rl = float(m.sets[g, 0])
    pd = {c: float(m.p_detect[c][g]) for c in ("mild", "severe")}
    ev_.update(smallest_r_low_without_false_detection=rl, p_detect=pd)
    reliable = all(v >= RELIABLE for v in pd.values())
    bound = rule_of_three(m.free_time)
    # zero false detections in a short time bounds the rate only loosely: "few" is shown
    # only when the 95 % bound is below FEW_PER_HOUR
    shown_few = bound <= FEW_PER_HOUR
    needed_s = 3.0 * 3600.0 / FEW_PER_HOUR
    verdict = Verdict.HOLDS if reliable and shown_few else Verdict.HOLDS_APPROXIMATELY
    lead = (f"From r_low = {num(rl)} N m no free-motion run raised a false detection"
            + ("" if reliable else f", but fewer than {pct(RELIABLE)} of the mild contacts or "
               "impacts are detected")
            + ("" if shown_few else f"; {num(m.free_time)} s of free motion are too short to show "
               "few false positives") + ". ")
    finding = lead + (f"The largest free-motion ‖r‖ is {num(peak)} N m (sensing '{worst[0]}', model "
               f"'{worst[1]}'); from r_low = {num(rl)} N m no false detection occurred in "
               f"{num(m.free_time)} s of free motion (95 % bound {num(bound)}/h), "
               f"and it detects {pct(pd['mild'])} of mild contacts and {pct(pd['severe'])} of impacts"
               + ("" if reliable else f", below the {pct(RELIABLE)} that counts as reliable: "
                  "the margin over the noise costs detections")
               + ("." if shown_few else
                  f". Few false positives is not shown: {num(m.free_time)} s without one bounds the "
                  f"rate only to {num(bound)}/h (95 %); a bound of {FEW_PER_HOUR:g}/h needs "
                  f"{num(needed_s)} s of free motion without a false detection."))
    ev_.update(few_per_hour=FEW_PER_HOUR, few_shown=shown_few)
    return Claim("r-low-above-noise", source, statement, verdict,
                 "campaign: upcrossings of r_low in free motion; detection within each contact's "
                 "window (exact: before any switch)", ev_, finding)


def r_mild_slightly_above(ev) -> Claim:
    m = ev.metrics
    source, statement = said("r-mild-slightly-above")
    b, s = ev.best, ev.best_slight
    one_run = 1.0 / (3 * max(1, min(v for v in m.n.values() if v) if any(m.n.values()) else 1))
    ratio = float(m.sets[b, 1] / m.sets[b, 0])
    evidence = {"best": m.sets[b].tolist(), "best_ratio": ratio, "best_error": float(m.error[b]),
                "slightly": SLIGHTLY, "one_run_of_error": one_run}
    if s is None:
        return Claim("r-mild-slightly-above", source, statement, Verdict.UNDECIDED,
                     "campaign", evidence, f"No set of the grid has r_mild <= {SLIGHTLY} r_low.")
    gap = float(m.error[s] - m.error[b])
    touch = {g: float(np.mean(m.p_detect["touch"][g])) for g in (b, s)} if "touch" in m.p_detect else {}
    evidence.update(best_slight=m.sets[s].tolist(), best_slight_error=float(m.error[s]),
                    error_gap=gap, touch_detected={"best": touch.get(b), "best_slight": touch.get(s)})
    holds = gap <= one_run + 1e-12
    band = float(m.sets[s, 1] - m.sets[s, 0])
    if not touch.get(s):
        # the statement is about the band [r_low, r_mild): a touch detected there lets the task
        # go on; with no gentle touch in it the band was never exercised
        return Claim("r-mild-slightly-above", source, statement, Verdict.UNDECIDED, "campaign",
                     dict(evidence, band_N_m=band, not_exercised="no gentle touch was detected: "
                          "the band between r_low and r_mild was never used"),
                     "Not exercised: no gentle touch was detected in the band between r_low "
                     f"and r_mild. Of the gentle touches {pct(touch.get(s, 0))} reached the "
                     f"{num(band)} N m band of the best set with r_mild <= {SLIGHTLY} r_low, "
                     f"{_set(m, s)}" + ("" if touch else " (the campaign has no "
                     "gentle touches)") + ", so the band's purpose, detecting a contact without "
                     "yet treating it as a collision, is untested; the error rates alone "
                     f"({pct(m.error[s])} against {pct(m.error[b])} for the best set) do not decide it.")
    verdict = Verdict.HOLDS if holds else Verdict.DOES_NOT_HOLD
    finding = (f"Best set overall {_set(m, b)} (r_mild = {num(ratio)} r_low, error {pct(m.error[b])}); "
               f"best with r_mild <= {SLIGHTLY} r_low {_set(m, s)} (error {pct(m.error[s])}). "
               + (f"{pct(touch.get(b, 0))} of the gentle touches were detected (the band between "
                  "r_low and r_mild is where a detected touch lets the task go on). " if touch else "")
               + ("A slight margin costs nothing measurable here (within one run per class)."
                  if holds else f"Keeping r_mild slightly above r_low costs {pct(gap)} of error: "
                  "a wider band between r_low and r_mild classifies better for this noise."))
    return Claim("r-mild-slightly-above", source, statement, verdict,
                 "campaign: error rate (worst state against the desired one; open-loop estimate "
                 "after the first switch) of the best set with and without the restriction",
                 evidence, finding)


def hysteresis(ev) -> Claim:
    m = ev.metrics
    source, statement = said("hysteresis-r-low")
    g = ev.best
    classes = [c for c in m.switches_per_contact if not np.isnan(m.switches_per_contact[c][g])]
    w = {c: m.n[c] for c in classes}
    tot = sum(w.values()) or 1
    with_h = sum(m.switches_per_contact[c][g] * w[c] for c in classes) / tot
    without = sum(m.switches_per_contact_no_hysteresis[c][g] * w[c] for c in classes) / tot
    grid_h = np.nanmean([m.switches_per_contact[c] for c in classes], axis=0)
    grid_nh = np.nanmean([m.switches_per_contact_no_hysteresis[c] for c in classes], axis=0)
    fewer = float(np.mean(grid_h < grid_nh - 1e-12))
    more = float(np.mean(grid_h > grid_nh + 1e-12))
    evidence = {"set": m.sets[g].tolist(), "switches_per_contact_r_low": float(with_h),
                "switches_per_contact_r_mild": float(without), "grid_fraction_fewer": fewer,
                "grid_fraction_more": more}
    method = ("campaign: A → B switches per contact, state machine replayed on the open-loop "
              "traces with B → A at r_low and at r_mild (an estimate after the first switch)")
    if with_h == without and fewer == 0:
        return Claim("hysteresis-r-low", source, statement, Verdict.UNDECIDED, method, evidence,
                     "No contact's ‖r‖ oscillated around r_mild in this campaign: the two "
                     "rules switched equally often.")
    gain = grid_nh - grid_h
    top = int(np.nanargmax(gain))
    evidence.update(largest_reduction=float(gain[top]), largest_reduction_set=m.sets[top].tolist())
    here = with_h < without - 1e-12  # exercised at the recommended set
    verdict = (Verdict.DOES_NOT_HOLD if more > 0 or with_h > without + 1e-12 else
               Verdict.HOLDS if here else Verdict.HOLDS_APPROXIMATELY)
    return Claim("hysteresis-r-low", source, statement, verdict, method, evidence,
                 f"At the recommended set a contact switches into B {num(with_h)} times on average "
                 f"with B → A at r_low against {num(without)} at r_mild"
                 + ("" if here else " (no contact's ‖r‖ oscillated around r_mild there: not "
                    "exercised at this set)")
                 + f"; over the grid the hysteresis switches less in {pct(fewer)} of the sets "
                 f"(at most {num(gain[top])} fewer per contact, at "
                 + "(" + ", ".join(f"{num(x)}" for x in m.sets[top]) + ") N m) and more in "
                 f"{pct(more)}." + ("" if here else " It holds where ‖r‖ does oscillate around "
                                   "r_mild, which the recommended set does not show."))
