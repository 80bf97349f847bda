"""threshold-roc read as a worked solution of Exercise 2: the thresholds of the transition
conditions, chosen by the campaign, with what they cost said in the verdict.

Every number here is printed to :data:`DIGITS` significant digits, as in the tables
(:func:`sig`), so the text and the tables say the same number.
"""

from __future__ import annotations

from robocheck.analyses.core.numbers import printed, significant
from robocheck.analyses.core.result import Answer
from robocheck.analyses.exams.method import method
from robocheck.analyses.threshold_roc import metrics as mt
from robocheck.analyses.threshold_roc.compute import rule_of_three
from robocheck.analyses.threshold_roc.figures import ROC
from robocheck.analyses.threshold_roc.scenarios import MILD_FORCE, SEVERE_FORCE

#: significant digits of every number this report prints (text and tables alike)
DIGITS = 3
#: the exam question this analysis answers (with collision-episodes)
QUESTION = "2"
#: the quantities typeset as the answer: the conditions, then the thresholds' values
ANSWER = ["condition_A_to_B", "condition_A_to_C", "condition_B_to_C", "condition_B_to_A",
          "r_low", "r_mild", "r_severe"]
#: the independent check set beside the answer: a closed-loop re-run against the replay
CHECK = "first-transition-exact"


def sig(x, digits: int = DIGITS):
    """``x`` rounded to ``digits`` significant digits (:func:`~robocheck.analyses.core.numbers.significant`).

    >>> sig(1.7955), sig(12825.0), sig(0.23333), sig(float("nan")) != sig(float("nan"))
    (1.8, 12800, 0.233, True)
    """
    return significant(x, digits)


def num(x, digits: int = DIGITS) -> str:
    """``x`` as printed, to ``digits`` significant digits (:func:`~robocheck.analyses.core.numbers.printed`).

    >>> num(1.7955), num(12825.0), num(9.0684), num(16.0), num(-2e-5)
    ('1.8', '12800', '9.07', '16', '−2×10⁻⁵')
    """
    return printed(x, digits)


def pct(x) -> str:
    """A fraction as a percentage to :data:`DIGITS` significant digits (0 % and 100 % plain).

    >>> pct(0.23333), pct(0.0), pct(1.0), pct(0.9)
    ('23.3 %', '0 %', '100 %', '90 %')
    """
    return f"{num(100 * float(x))} %"


def thresholds(m, g) -> str:
    """The set ``g`` as ``(r_low, r_mild, r_severe) = (..) N m``."""
    return "(" + ", ".join(num(x) for x in m.sets[g]) + ") N m"


def costs(ev) -> dict:
    """The recommended set's shortcomings, each a number the verdict must say."""
    m, g = ev.metrics, ev.best
    return {"error": float(m.error[g]), "touch": float(m.p_detect["touch"][g]),
            "severe_first_c": float(m.first_correct["severe"][g]),
            "mild_to_c": float(m.mild_to_c[g]), "severe_in_b": float(m.severe_in_b[g]),
            "mild": float(m.p_detect["mild"][g]), "severe": float(m.p_detect["severe"][g])}


def shortcomings(ev) -> str:
    """What the recommended set gets wrong, in one clause."""
    c = costs(ev)
    return (f"it leaves {pct(c['error'])} of the contacts in the wrong state, detects "
            f"{pct(c['touch'])} of the gentle touches and sends {pct(c['severe_first_c'])} of "
            f"the impacts to C as the first switch")


def verdict(ev) -> str:
    """The verdict with its conditions, one sentence."""
    m, g = ev.metrics, ev.best
    fd = m.false_detections[g]
    alarms = (f"no false detection in {num(m.free_time)} s of free motion (fewer than "
              f"{num(rule_of_three(m.free_time))} per hour at 95 %)" if fd == 0 else
              f"{num(fd)} false detections per hour of free motion")
    return (f"The conditions of the exam's state diagram with (r_low, r_mild, r_severe) = "
            f"{thresholds(m, g)} give {alarms}, but {shortcomings(ev)}: a trade-off measured on {len(ev.contact)} contact "
            f"and {len(ev.free)} free-motion runs at {num(ev.params['control_rate'])} Hz, not the "
            f"reliable detection and classification the exam's wording promises.")


def derivation(ev) -> list[str]:
    """The thresholds derived in textbook order: the conditions, the floor, the grid, the cost."""
    m, g = ev.metrics, ev.best
    rl, rm, rs = (float(x) for x in m.sets[g])
    peak = max(ev.noise.values()) if ev.noise else float("nan")
    c = costs(ev)
    delay = float(mt.reaction_delay(m)[g])
    return [
        "The transitions of the exam's state diagram compare the norm of the momentum residual, "
        f"‖r‖, with three thresholds 0 < r_low < r_mild < r_severe: {method().rules_text()}. The exam fixes "
        "their order, not their values: r_low above the noise and the model uncertainty, "
        "r_mild only slightly above r_low, r_severe for severe collisions.",
        f"r_low: in free motion ‖r‖ is not zero but the noise of differentiated encoder "
        f"signals and the controller's model errors; over {len(ev.noise)} sensing and model "
        f"draws its largest value is {num(peak)} N m. The smallest r_low of the grid that no "
        f"free-motion run crossed is r_low = {num(rl)} N m ({num(rl / peak)} times that floor).",
        f"r_mild and r_severe: the state machine was replayed on the ‖r‖ traces of "
        f"{len(ev.contact)} contacts (touch below {MILD_FORCE:g} N, mild up to "
        f"{SEVERE_FORCE:g} N, impacts above) for {len(m.sets)} threshold sets; the set with the "
        f"fewest false alarms, then the fewest wrong final states, has r_mild = {num(rm)} N m "
        f"({num(rm / rl)} r_low) and r_severe = {num(rs)} N m.",
        f"What it costs: it detects {pct(c['mild'])} of the mild contacts and {pct(c['severe'])} "
        f"of the impacts but {pct(c['touch'])} of the gentle touches; it sends "
        f"{pct(c['mild_to_c'])} of the mild contacts to C and keeps {pct(c['severe_in_b'])} of "
        f"the impacts in B, {pct(c['error'])} of the contacts in all. No impact goes to C first "
        f"({pct(c['severe_first_c'])}): ‖r‖ follows the first-order filter (10), so on its way "
        f"up it crosses the band r_mild <= ‖r‖ < r_severe, and A → B fires first unless ‖r‖ "
        f"jumps over the band within one control period. An impact is reacted to after "
        f"{num(1e3 * delay)} ms (median).",
    ]


def answers(ev) -> list[Answer]:
    """The worked solution: one :class:`Answer`, question 2's thresholds."""
    return [Answer(QUESTION, list(ANSWER), derivation(ev), CHECK,
                   ["r-low-above-noise", "r-mild-slightly-above", "hysteresis-r-low"],
                   verdict(ev), figures=[ROC])]
