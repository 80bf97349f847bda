"""The prose and the table of an h-extrema Result, built from the numbers."""

from __future__ import annotations

import math

from robocheck.analyses.core.result import Answer, Section, Table
from robocheck.analyses.h_extrema import EXAM
from robocheck.analyses.rp.h_figures import H_PROFILES

#: columns of the ratios table: (key, heading)
#: (the rows keep every field; the minimiser -d_c2 and the radial term Fmax²/m2², the same
#: for every ratio, are said once in the caption rather than repeated in a column)
COLUMNS = [("ratio", "I1/I2"), ("I1", "I1 [kg m²]"),
           ("q2_max", "q2,max* [m]"), ("q2_max_over_L2", "q2,max*/L2"), ("regime", "maximum"),
           ("h_max", "h(q2,max*) [1/(kg² m²)]"), ("H", "H [m²/s⁴]")]


def table(ev) -> Table:
    """The extrema of h for each inertia ratio of the run."""
    nb, p = ev.numbers, ev.params
    rows = []
    for r, i1, q, qp, hm, end, ht in zip(nb.ratios, nb.i1, nb.q_max, nb.q_plus,
                                         nb.h_max, nb.stroke_end, nb.h_tangential):
        rows.append({
            "ratio": float(r), "I1": float(i1), "q2_min": -nb.d, "q2_max": float(q),
            "q2_max_over_L2": float(q) / nb.ell, "q2_plus": float(qp),
            "h_max": float(hm), "regime": "stroke end" if end else "interior",
            "H_tangential": float(ht), "H_radial": nb.h_radial,
            "H": float(ht) + nb.h_radial,
        })
    return Table("ratios", "Extrema of h for each inertia ratio", COLUMNS, rows,
                 caption=(f"m2 = {nb.m:g} kg, L2 = {nb.ell:g} m, d_c2 = {nb.d:g} m, "
                          f"I2 = {nb.i2:.4g} kg m², Tmax = {p['Tmax']:g} N m, "
                          f"Fmax = {p['Fmax']:g} N. For every ratio the minimiser is "
                          f"q2,min* = −d_c2 = {-nb.d:.4g} m and the radial term Fmax²/m2² = "
                          f"{nb.h_radial:.4g} m²/s⁴; the maximum is at the stroke "
                          f"end for I1/I2 ≥ {nb.crossover:.4g}."))


def sections(ev) -> list[Section]:
    """Each ratio of the run in words, in the appendix: the answer (:func:`answers`) holds
    the reasoning."""
    nb = ev.numbers
    paras = []
    items = list(zip(nb.ratios, nb.i1, nb.q_max, nb.stroke_end))
    if len(items) > 12:
        paras.append(_many_ratios(nb, len(items)))
        items = items[:: max(1, len(items) // 6)][:6]
    paras += _regimes(nb, items)
    paras += _against_the_exam(ev)[2:]
    return [Section("point-b", "The ratios of this run, one by one", paras, appendix=True)]


#: the official statements set beside the answer of question 1.3.b
ANSWER_CLAIMS = ("q2min-independent", "q2max-formula", "large-ratio-stroke-end",
                 "ratio-50-stroke-end", "small-ratio-taylor", "ratio-0.01-value", "peak-between")


def answers(ev, claims) -> list[Answer]:
    """Question 1.3.b: how the minimiser and the maximiser of h move with I1/I2, and why."""
    from robocheck.analyses.core.result import Verdict

    mine = [c for c in claims if c.id in ANSWER_CLAIMS]
    off = [c for c in mine if c.verdict is not Verdict.HOLDS]
    verdict = ("The official solution's minimiser −d_c2 and its stroke-end maximum for large "
               "I1/I2 hold; " + ("; ".join(f"{c.source} {c.verdict.value}" for c in off)
                                 if off else "every statement beside this answer holds")
               + ": as I1 → 0 the maximiser tends to L2 (1/√3 − 1/2) ≈ 0.077 L2 for the "
               "uniform rod, not to L2/12 ≈ 0.083 L2.")
    # the limit I1 -> 0 of the rod's maximiser is the line that decides the claim on L2/12
    return [Answer("1.3.b", ["q2_min", "q2_plus_rod", "q2_max_limit_I1_to_0_rod", "crossover_ratio_rod"],
                   _balance(ev.numbers) + _against_the_exam(ev)[:2],
                   check="closed-form-vs-scipy-ratios", claims=list(ANSWER_CLAIMS),
                   verdict=verdict, figures=[H_PROFILES])]


def _balance(nb) -> list[str]:
    budget = nb.m * nb.ell * (nb.ell + 2 * nb.d)
    return [
        "h(q2) is the squared tangential acceleration of the end effector per unit "
        "torque of motor 1. Its logarithmic derivative is 1/(q2 + d_c2) - "
        "2 m2 q2/(I1 + I2 + m2 q2^2): the relative growth of the lever arm minus the "
        "relative growth of the inertia seen by motor 1. The maximum sits where the two "
        "balance, q2 = -d_c2 + sqrt(d_c2^2 + (I1 + I2)/m2), unless the stroke ends first.",
        f"For this link 2 (m2 = {nb.m:g} kg, L2 = {nb.ell:g} m, d_c2 = {nb.d:g} m, "
        f"I2 = {nb.i2:.4g} kg m^2) the balance point reaches the stroke end when the constant "
        f"inertia I1 + I2 equals m2 L2 (L2 + 2 d_c2) = {budget:.4g} kg m^2, i.e. at "
        f"I1/I2 = {nb.crossover:.6g}"
        + (" (exactly 23 for any uniform rod)." if nb.is_rod else "."),
    ]


def _many_ratios(nb, count: int) -> str:
    n_end = int(nb.stroke_end.sum())
    return (
        f"Of the {count} ratios from {nb.ratios.min():.4g} to "
        f"{nb.ratios.max():.4g}, {n_end} put the maximum at the stroke end and "
        f"{count - n_end} inside the stroke"
        + (f" (interior maxima from {nb.q_max[~nb.stroke_end].min():.4g} m to "
           f"{nb.q_max[~nb.stroke_end].max():.4g} m)" if n_end < count else "")
        + "; a sample of them follows.")


def _regimes(nb, items) -> list[str]:
    """Each regime explained once, then one short line of numbers per ratio."""
    m, ell, d = nb.m, nb.ell, nb.d
    ends = [it for it in items if it[3]]
    inside = [it for it in items if not it[3]]
    out = []
    if ends:
        out.append(
            "Stroke-end regime: the constant inertia I1 + I2 dominates the effort of motor 1, "
            "so even at the stroke end the lever arm still grows faster (1/(L2 + d_c2)) than "
            "the inertia (2 m2 L2/(I1 + I2 + m2 L2^2)); h is still increasing there and the "
            f"maximum is the fully stretched link, q2 = L2 = {ell:g} m. "
            + "; ".join(
                f"I1/I2 = {r:g} (I1 = {i1:.4g} kg m^2): I1 + I2 is "
                f"{(i1 + nb.i2) / (m * ell**2):.3g} times m2 L2^2, lever-arm rate "
                f"{1 / (ell + d):.4g} 1/m against inertia rate "
                f"{2 * m * ell / (i1 + nb.i2 + m * ell**2):.4g} 1/m"
                for r, i1, _, _ in ends) + ".")
    if inside:
        out.append(
            "Interior regime: the trade-off decides. Extending link 2 lengthens the lever arm "
            "q2 + d_c2 but adds m2 q2^2 to the inertia seen by motor 1; beyond q2_max the "
            "inertia grows faster than the lever arm and the tangential acceleration falls. "
            + "; ".join(
                f"I1/I2 = {r:g} (I1 = {i1:.4g} kg m^2): q2_max = {q:.4g} m = "
                f"{q / ell:.3f} L2, m2 q2^2 is {100 * m * q**2 / (i1 + nb.i2 + m * q**2):.1f}% "
                "of the inertia at the peak"
                for r, i1, q, _ in inside) + ".")
    return out


def _against_the_exam(ev) -> list[str]:
    nb, e = ev.numbers, ev.exam
    interior_high = [f"{r:g} ({q / EXAM['L2']:.3f} L2)"
                     for r, q, end in zip(e["ratios"], e["q2_max"], e["stroke_end"])
                     if not end and r >= 10]
    cross0 = nb.m * nb.ell**2 / nb.i2 - 1
    return [
        "The minimum is at q2 = -d_c2 for every ratio: there the end effector is on the "
        "axis of joint 1 and motor 1 cannot accelerate it at all, whatever I1, I2, m2.",
        "Against the exam's grouping (uniform rod, m2 = 1 kg, L2 = 0.5 m): only ratios "
        "above 23 are 'large' in the sense that matters; of 50, 20, 10 only 50 gives the "
        "stretched link, " + " and ".join(interior_high) + " peak inside the stroke, "
        "close to its end. For small ratios the peak does not go to L2/12 but to "
        f"L2 (1/sqrt(3) - 1/2) = {1 / math.sqrt(3) - 0.5:.4f} L2.",
        "With the centre of mass at the tip (d_c2 = 0) h becomes even in q2: the minimum "
        "moves to q2 = 0 and the maximum splits into two equal maxima at "
        "+-sqrt((I1 + I2)/m2), clipped to +-L2 once (I1 + I2)/m2 > L2^2"
        + (f", i.e. for I1/I2 > {cross0:.6g} with this I2." if cross0 > 0 else
           ", which with this I2 is the case for every ratio.")
        + " The two regimes and their explanation are unchanged.",
    ]
