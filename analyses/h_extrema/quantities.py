"""The h-extrema quantities: key, meaning, unit and rendered left-hand side.

One line per quantity; the values come from :func:`.compute.quantity_values`
(the same dict that :func:`analyses.h_extrema.reference` returns).
"""

from __future__ import annotations

from robocheck.analyses.core.result import Quantity

#: (key, meaning, unit, lhs) in report order
QUANTITIES = (
    ("h", "tangential gain of motor 1: ||pdd0||^2 = F^2/m2^2 + tau^2 h(q2)", "1/(kg^2 m^2)", r"h(q_2)"),
    ("h_rod", "h for the uniform thin rod (d_c2 = L2/2, I2 = m2 L2^2/12)", "1/(kg^2 m^2)", r"h_{\mathrm{rod}}(q_2)"),
    ("dh_dq2", "derivative of h: a linear times a quadratic factor", "1/(kg^2 m^3)", r"h'(q_2)"),
    ("stationary_points", "zeros of dh/dq2: -d_c2 (the minimum), then the two roots of the quadratic factor", "m", r"q_2^{\mathrm{stat}}"),
    ("q2_min", "minimiser of h: the end effector on the axis of joint 1", "m", r"q^*_{2,min}"),
    ("q2_max", "maximiser of h over [-L2, L2]: the upper root clipped to the stroke end", "m", r"q^*_{2,max}"),
    ("q2_max_rod", "q2_max for the uniform rod", "m", r"q^*_{2,max,\mathrm{rod}}"),
    ("h_max", "maximum of h over the stroke", "1/(kg^2 m^2)", r"h(q^*_{2,max})"),
    ("H", "maximum of ||pdd0||^2 under |tau| <= Tmax, |F| <= Fmax", "m^2/s^4", "H"),
    ("second_root_margin", "the lower root of the quadratic factor lies below -L2 exactly when this margin is > 0 (always for the uniform rod)", "kg m^2", r"\Delta_-"),
    ("crossover_ratio", "I1/I2 at which q2_max reaches L2 (general link 2)", "", r"\rho^*"),
    ("crossover_ratio_rod_inertia", "crossover ratio with I2 = m2 L2^2/12, d_c2 free", "", r"\rho^*(d_{c2})"),
    ("crossover_ratio_rod", "crossover ratio for the uniform rod (any m2, L2)", "", r"\rho^*_{\mathrm{rod}}"),
    ("crossover_ratio_value", "crossover ratio for this run's parameters", "", r"\rho^*"),
    ("q2_max_limit_I1_to_0", "limit of q2_max as I1 -> 0 (general link 2)", "m", r"q^*_{2,max}(I_1 = 0)"),
    ("q2_max_limit_I1_to_0_rod", "limit of q2_max as I1 -> 0 for the uniform rod", "m", r"q^*_{2,max,\mathrm{rod}}(I_1 = 0)"),
    ("q2_max_limit_I1_to_0_value", "limit of q2_max as I1 -> 0 for this run's parameters", "m", r"q^*_{2,max}(I_1 = 0)"),
    ("exam_taylor_estimate", "the exam's estimate for small I1: first-order Taylor expansion of sqrt(L2^2/4 + eps) about eps = 0, with I1/m2 dropped and eps = L2^2/12", "m", r"q^{\mathrm{Taylor}}_{2,max}"),
    ("exam_taylor_relative_error", "relative error of L2/12 against the exact limit L2 (1/sqrt(3) - 1/2)", "", r"\epsilon_{\mathrm{Taylor}}"),
    ("q2_max_series_in_I1_rod", "the correct first-order expansion of the rod's q2_max in I1 about 0", "m", r"q^{(1)}_{2,max,\mathrm{rod}}"),
    ("h_dc2_zero", "h with the centre of mass at the tip (d_c2 = 0)", "1/(kg^2 m^2)", r"h(q_2)|_{d_{c2}=0}"),
    ("q2_max_dc2_zero", "|q2_max| for d_c2 = 0: maxima at +-q2_max", "m", r"|q^*_{2,max}|_{d_{c2}=0}"),
)

#: the stable quantity keys (grading and CI refer to them)
KEYS = tuple(q[0] for q in QUANTITIES)


def quantities(values: dict) -> list[Quantity]:
    """The Quantity objects of a run, from the values keyed as in :data:`QUANTITIES`."""
    return [Quantity(key, values[key], meaning, unit, lhs)
            for key, meaning, unit, lhs in QUANTITIES]
