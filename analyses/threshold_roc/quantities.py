"""The threshold-roc quantities: the recommended set and what it costs, by key.

One row per quantity, ``(key, meaning, unit, lhs)`` (:func:`quantity_table`); the values come from the
evidence (:func:`quantity_values`, the dict :func:`analyses.threshold_roc.reference`
returns), every number to :data:`.solution.DIGITS` significant digits, as the text and the
tables print it (the grid's exact values are in the data).  The transition conditions of
Fig. 2 come first: with the thresholds' values they are the answer this analysis gives.
"""

from __future__ import annotations

import math

import sympy as sp

from robocheck.analyses.core.result import Quantity
from robocheck.analyses.exams.method import method
from robocheck.analyses.threshold_roc import metrics as mt

#: what this analysis itself reads each threshold as, besides the pack's rules naming it
_OWN_USE = {"r_low": "the detection threshold (t_detect is the first ‖r‖ >= r_low)"}


def _threshold_meaning(name: str) -> str:
    """``recommended <name>: `` its own use here, then the pack's rules that name it (the
    rules are declared once, in the pack: a pack whose B -> A waits for r_mild says so)."""
    said = [x for x in (_OWN_USE.get(name, ""), method().rules_naming(name)) if x]
    return f"recommended {name}: " + "; ".join(said)


#: the thresholds, whose meanings come from the pack in use (:func:`quantity_table`)
THRESHOLDS = ("r_low", "r_mild", "r_severe")
#: the other quantities, ``(key, meaning, unit, lhs)``
QUANTITIES = (
    ("mild_ratio", "r_mild / r_low of the recommended set", "", None),
    ("false_detections_per_hour", "upcrossings of r_low per hour of free motion (recommended set)", "1/h", None),
    ("false_switches_per_hour", "A → B or A → C switches per hour of free motion (recommended set)", "1/h", None),
    ("false_alarm_bound_per_hour", "95 % upper bound of a rate with no event in the campaign's free motion (rule of three)", "1/h", None),
    ("error_rate", "mean over the classes of the runs whose worst state is not the desired one (recommended set)", "", None),
    ("mild_to_c", "fraction of mild contacts sent to C (recommended set)", "", None),
    ("severe_in_b", "fraction of impacts kept in B (recommended set)", "", None),
    ("reaction_delay", "median delay of the first switch on an impact (recommended set)", "s", None),
    ("noise_peak", "largest ‖r‖ in free motion over every sensing and mismatch draw", "N m", None),
    ("free_motion_time", "free-motion time of the campaign", "s", None),
    ("contact_runs", "contact runs that finished", "", None),
    ("sets_evaluated", "threshold sets judged", "", None),
    ("pareto_sets", "Pareto-optimal sets (false detections, false switches, error rate, reaction delay)", "", None),
)


def quantity_values(ev) -> dict:
    """The value of every quantity of :func:`quantity_table`, by key."""
    m, g = ev.metrics, ev.best
    rl, rm, rs = (float(x) for x in m.sets[g])
    delay = float(mt.reaction_delay(m)[g])
    return {
        "r_low": rl, "r_mild": rm, "r_severe": rs, "mild_ratio": rm / rl,
        "false_detections_per_hour": float(m.false_detections[g]),
        "false_switches_per_hour": float(m.false_switches[g]),
        "false_alarm_bound_per_hour": 3.0 / m.free_time * 3600.0 if m.free_time else math.inf,
        "error_rate": float(m.error[g]), "mild_to_c": float(m.mild_to_c[g]),
        "severe_in_b": float(m.severe_in_b[g]), "reaction_delay": delay,
        "noise_peak": max(ev.noise.values()) if ev.noise else math.nan,
        "free_motion_time": float(m.free_time), "contact_runs": len(ev.contact),
        "sets_evaluated": len(m.sets), "pareto_sets": int(ev.pareto.sum()),
    }


def quantities(ev) -> list[Quantity]:
    """The run's quantities in report order: the conditions of Fig. 2, then the numbers."""
    from robocheck.analyses.collision_episodes.maths import conditions
    from robocheck.analyses.threshold_roc.solution import sig

    values = {k: sig(v) if isinstance(v, float) else v for k, v in quantity_values(ev).items()}
    return conditions() + Quantity.from_table(quantity_table(), values)


def quantity_table() -> tuple:
    """Every quantity's ``(key, meaning, unit, lhs)``, in report order: the thresholds (their
    meanings read from the pack in use when asked), then :data:`QUANTITIES`."""
    return tuple((k, _threshold_meaning(k), "N m", sp.Symbol(k)) for k in THRESHOLDS) + QUANTITIES
