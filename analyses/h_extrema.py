"""``h-extrema``: where the end-effector acceleration of the RP robot peaks.

Exercise 1, point b of the exam of 21 Sep 2017.  At rest with ``alpha = 0``,
``||pdd0||^2 = F^2/m2^2 + tau^2 h(q2)`` with
``h(q2) = ((q2 + d_c2)/(I1 + I2 + m2 q2^2))^2``.  The analysis derives the
extrema of ``h`` over the stroke ``[-L2, L2]`` in closed form for a general
link 2 (the exam's formula covers the uniform rod only), the exact inertia
ratio I1/I2 at which the maximum reaches the stroke end, the limit for
I1 -> 0, and ``H``, the largest squared acceleration the bounded motors can
give; checks each closed form against scipy, Pinocchio and brute-force
grids; and gives a verdict on each statement of the official solution.

Importing this module is cheap: sympy, numpy, scipy, Pinocchio and
matplotlib load inside :func:`run`.

Examples
--------
>>> from robocheck.analyses.core.params import resolve
>>> p = resolve(PARAMS, options={"ratios": "50,0.01"}, validate=validate)
>>> p["d_c2"], round(p["I2"], 6), p["ratios"]
(0.25, 0.020833, (50.0, 0.01))
>>> resolve(PARAMS, options={"d_c2": "0.7"}, validate=validate)
Traceback (most recent call last):
...
robocheck.analyses.core.errors.ParamError: parameter d_c2: must be in [0, L2] = [0, 0.5] m, got 0.7
"""

from __future__ import annotations

import math

from robocheck.analyses.core.params import integer, real, real_list
from robocheck.analyses.rp.params import D_C2, I2, L2, M2, validate_link2
from robocheck.analyses.core.result import Verdict

NAME = "h-extrema"
SUMMARY = "Extrema of h(q2) = ((q2+d_c2)/(I1+I2+m2 q2^2))^2: q2_min, q2_max, H, regimes (Ex. 1b)"

#: the exam's numerical example (Fig. 3): uniform rod, m2 = 1 kg, L2 = 0.5 m
EXAM_RATIOS = (50.0, 20.0, 10.0, 1.0, 0.1, 0.01)
EXAM = {"m2": 1.0, "L2": 0.5, "d_c2": 0.25, "I2": 0.5**2 / 12}
#: relative error up to which an approximate statement "holds approximately"
APPROX_TOL = 0.10
#: agreement required between a closed form and its numeric counterpart
TOL = 1e-6
#: at most this many ratios get the brute-force H grid
H_GRID_RATIOS = 50

PARAMS = (
    M2, L2, D_C2, I2,
    real_list("ratios", EXAM_RATIOS, "", "inertia ratios I1/I2 to study", gt=0,
              max_count=1000),
    real("Tmax", 1.0, "N m", "torque bound of motor 1, |tau| <= Tmax", gt=0),
    real("Fmax", 1.0, "N", "force bound of motor 2, |F| <= Fmax", gt=0),
    real("family_ratio", 1.0, "", "I1/I2 of the d_c2-family figure", gt=0),
    integer("samples", 200, "", "random parameter sets checked against scipy",
            ge=200, le=20000),
    integer("seed", 0, "", "seed of the random parameter sets", ge=0),
)


_VERDICT_LEAD = {
    Verdict.HOLDS: "Holds", Verdict.HOLDS_APPROXIMATELY: "Holds only approximately",
    Verdict.DOES_NOT_HOLD: "Does not hold",
    Verdict.UNDECIDED: "Undecided (a check it rests on failed)",
}


#: relations between parameters: 0 <= d_c2 <= L2 (the end effector lies on the link)
validate = validate_link2


# ---------------------------------------------------------------------------


def run(params, ctx=None):
    """Derive, check and report the extrema of ``h``; returns a Result."""
    from robocheck.analyses.core.registry import RunContext
    from robocheck.analyses.core.result import Result

    ctx = ctx if ctx is not None else RunContext()
    study = _Study(params, ctx)
    result = Result(
        analysis=NAME,
        title="Extrema of the end-effector acceleration (Exercise 1, point b)",
        summary=("Closed-form minimiser and maximiser of h(q2) over the stroke, the exact "
                 "inertia ratio at which the maximum reaches the stroke end, H, and the "
                 "official solution's statements checked against them."),
        params=params.records(),
    )
    study.fill(result)
    return result


class _Study:
    """One run: the symbolic model, the numbers, then checks, claims, figures."""

    STEPS = 6

    def __init__(self, params, ctx):
        import numpy as np

        from robocheck.analyses.rp import h_kernels as K

        self.np, self.K, self.ctx = np, K, ctx
        self.p = params
        self.m, self.ell, self.d, self.i2 = (params["m2"], params["L2"], params["d_c2"],
                                             params["I2"])
        self.ratios = np.asarray(params["ratios"], dtype=float)
        self.i1 = self.ratios * self.i2
        self.g = K.TangentialGain()
        self.q_max = K.q2_max_values(self.i1, self.i2, self.m, self.d, self.ell)
        self.q_plus = K.q2_plus_values(self.i1, self.i2, self.m, self.d)
        self.h_max = K.h_values(self.q_max, self.i1, self.i2, self.m, self.d)
        self.stroke_end = self.q_plus >= self.ell
        self.crossover = K.crossover_ratio_value(self.m, self.ell, self.d, self.i2)
        self.h_radial = params["Fmax"] ** 2 / self.m**2
        self.h_tangential = params["Tmax"] ** 2 * self.h_max
        self.is_rod = (math.isclose(self.d, self.ell / 2, rel_tol=1e-12)
                       and math.isclose(self.i2, self.m * self.ell**2 / 12, rel_tol=1e-12))

    def step(self, message: str, done: int) -> None:
        self.ctx.progress(message, done, self.STEPS)

    # -----------------------------------------------------------------
    def fill(self, result) -> None:
        self.step("symbolic derivation", 0)
        result.quantities.extend(self.quantities())
        self.step("symbolic checks", 1)
        result.checks.extend(self.symbolic_checks())
        self.step("numeric checks (scipy, Pinocchio, grids)", 2)
        result.checks.extend(self.numeric_checks())
        self.step("claims of the official solution", 3)
        result.claims.extend(self.claims({c.id: c.passed for c in result.checks}))
        self.step("table and narrative", 4)
        table = self.table()
        result.tables.append(table)
        result.data["rows"] = [dict(r) for r in table.rows]
        result.data["crossover_ratio"] = self.crossover
        result.sections.extend(self.sections())
        self.step("figures", 5)
        result.figures.extend(self.figures())
        self.step("done", 6)

    # -----------------------------------------------------------------
    def quantities(self):
        import sympy as sp

        from robocheck.analyses.core.result import Quantity
        from robocheck.analyses.core.symbols import I1, L2, d_c2, named, q2

        g = self.g
        limit_rod = g.q2_max_limit_I1_to_0_rod
        rel = sp.expand(sp.radsimp(sp.Rational(1, 12) / sp.simplify(limit_rod / L2) - 1))
        Q = Quantity
        return [
            Q("h", g.h, "tangential gain of motor 1: ||pdd0||^2 = F^2/m2^2 + tau^2 h(q2)",
              "1/(kg^2 m^2)", named("h", q2)),
            Q("h_rod", g.h_rod, "h for the uniform thin rod (d_c2 = L2/2, I2 = m2 L2^2/12)",
              "1/(kg^2 m^2)", named("h_rod", q2)),
            Q("dh_dq2", g.dh_dq2, "derivative of h: a linear times a quadratic factor",
              "1/(kg^2 m^3)", sp.Derivative(named("h", q2), q2)),
            Q("stationary_points", sp.Matrix(g.stationary_points),
              "zeros of dh/dq2: -d_c2 (the minimum), then the two roots of the quadratic "
              "factor", "m", named("q_2^stat")),
            Q("q2_min", g.q2_min, "minimiser of h: the end effector on the axis of joint 1",
              "m", named("q_2,min^*")),
            Q("q2_max", g.q2_max, "maximiser of h over [-L2, L2]: the upper root clipped "
              "to the stroke end", "m", named("q_2,max^*")),
            Q("q2_max_rod", g.q2_max_rod, "q2_max for the uniform rod", "m",
              named("q_2,max,rod^*")),
            Q("h_max", g.h_max, "maximum of h over the stroke", "1/(kg^2 m^2)",
              named("h", named("q_2,max^*"))),
            Q("H", g.H, "maximum of ||pdd0||^2 under |tau| <= Tmax, |F| <= Fmax",
              "m^2/s^4", named("H")),
            Q("second_root_margin", g.second_root_margin,
              "the lower root of the quadratic factor lies below -L2 exactly when this "
              "margin is > 0 (always for the uniform rod)", "kg m^2", named("Delta_-")),
            Q("crossover_ratio", g.crossover_ratio,
              "I1/I2 at which q2_max reaches L2 (general link 2)", "", named("rho^*")),
            Q("crossover_ratio_rod_inertia", g.crossover_ratio_rod_inertia,
              "crossover ratio with I2 = m2 L2^2/12, d_c2 free", "",
              named("rho^*", d_c2)),
            Q("crossover_ratio_rod", g.crossover_ratio_rod,
              "crossover ratio for the uniform rod (any m2, L2)", "",
              named("rho_rod^*")),
            Q("crossover_ratio_value", self.crossover,
              "crossover ratio for this run's parameters", "", named("rho^*")),
            Q("q2_max_limit_I1_to_0", g.q2_max_limit_I1_to_0,
              "limit of q2_max as I1 -> 0 (general link 2)", "m",
              named("q_2,max^*", sp.Eq(I1, 0, evaluate=False))),
            Q("q2_max_limit_I1_to_0_rod", limit_rod,
              "limit of q2_max as I1 -> 0 for the uniform rod", "m",
              named("q_2,max,rod^*", sp.Eq(I1, 0, evaluate=False))),
            Q("q2_max_limit_I1_to_0_value",
              float(self.K.q2_max_values(0.0, self.i2, self.m, self.d, self.ell)),
              "limit of q2_max as I1 -> 0 for this run's parameters", "m",
              named("q_2,max^*", sp.Eq(I1, 0, evaluate=False))),
            Q("exam_taylor_estimate", g.exam_taylor_estimate,
              "the exam's estimate for small I1: first-order Taylor expansion of "
              "sqrt(L2^2/4 + eps) about eps = 0, with I1/m2 dropped and eps = L2^2/12",
              "m", named("q_2,max^Taylor")),
            Q("exam_taylor_relative_error", rel,
              "relative error of L2/12 against the exact limit L2 (1/sqrt(3) - 1/2)", "",
              named("epsilon_Taylor")),
            Q("q2_max_series_in_I1_rod", g.q2_max_series_in_I1_rod,
              "the correct first-order expansion of the rod's q2_max in I1 about 0", "m",
              named("q_2,max,rod^(1)")),
            Q("h_dc2_zero", g.h_dc2_zero, "h with the centre of mass at the tip (d_c2 = 0)",
              "1/(kg^2 m^2)", sp.Subs(named("h", q2), d_c2, 0)),
            Q("q2_max_dc2_zero", g.q2_max_dc2_zero,
              "|q2_max| for d_c2 = 0: maxima at +-q2_max", "m",
              sp.Abs(named("q_2,max^*", sp.Eq(d_c2, 0, evaluate=False)))),
        ]

    # -----------------------------------------------------------------
    def symbolic_checks(self):
        import sympy as sp

        from robocheck.analyses.core.result import Check
        from robocheck.analyses.core.symbols import F, I1, I2, L2, d_c2, m2, q1, q2, tau
        from robocheck.analyses.rp.h_kernels import ROD

        g = self.g
        dn = sp.Symbol("d_c2", nonnegative=True)  # local: 0 <= d_c2 for the proofs
        checks = []

        # eq. (8) from the dynamics: pdd0 = J(q) M(q)^-1 (tau, F) at rest
        M = sp.diag(g.inertia_seen_by_motor1, m2)
        p = (q2 + d_c2) * sp.Matrix([sp.cos(q1), sp.sin(q1)])
        J = p.jacobian(sp.Matrix([q1, q2]))
        acc = J * M.inv() * sp.Matrix([tau, F])
        resid = sp.simplify((acc.T * acc)[0] - (F**2 / m2**2 + tau**2 * g.h))
        checks.append(Check(
            "eq8-symbolic",
            "||J(q) M(q)^-1 (tau, F)||^2 = F^2/m2^2 + tau^2 h(q2), independent of q1",
            resid == 0, "symbolic identity (sympy simplify of the difference)",
            {"residual": str(resid)}))

        resid = sp.simplify(sp.diff(g.h, q2) - g.dh_dq2)
        checks.append(Check(
            "derivative-factorisation",
            "dh/dq2 = 2 (q2 + d_c2)(I1 + I2 - m2 q2^2 - 2 m2 d_c2 q2)/(I1 + I2 + m2 q2^2)^3",
            resid == 0, "symbolic identity (sympy diff, then simplify of the difference)",
            {"residual": str(resid)}))

        solved = sp.solve(sp.numer(sp.together(sp.diff(g.h, q2))), q2)
        expected = list(g.stationary_points)
        matched = all(any(sp.simplify(e - s) == 0 for s in solved) for e in expected)
        checks.append(Check(
            "stationary-points",
            "the zeros of dh/dq2 are exactly -d_c2 and -d_c2 +- sqrt(d_c2^2 + (I1 + I2)/m2)",
            matched and len(solved) == len(expected),
            "sympy solve of the numerator of dh/dq2, compared term by term",
            {"solved": [str(s) for s in solved], "expected": [str(e) for e in expected]}))

        resid = sp.simplify(g.h.subs(q2, g.q2_plus) - g.h_at_interior_max)
        checks.append(Check(
            "h-at-interior-max",
            "h(q2_plus) = (d_c2 + sqrt(d_c2^2 + (I1 + I2)/m2))^2 / (4 (I1 + I2)^2)",
            resid == 0, "symbolic identity", {"residual": str(resid)}))

        # q2_plus <= L2  <=>  I1 + I2 <= m2 L2 (L2 + 2 d_c2): both sides of
        # sqrt(d^2 + A/m) <= L2 + d are >= 0, so squaring keeps the order
        lhs = sp.expand(((L2 + d_c2) ** 2 - g.root_offset**2) * m2)
        rhs = sp.expand(m2 * L2 * (L2 + 2 * d_c2) - (I1 + I2))
        cr = g.crossover_ratio
        rad = sp.factor(sp.expand(g.root_offset.subs(I1, cr * I2).subs(d_c2, dn) ** 2))
        at_cross = sp.simplify(-dn + sp.sqrt(rad) - L2)
        checks.append(Check(
            "crossover-exact",
            "q2_plus <= L2 exactly when I1 + I2 <= m2 L2 (L2 + 2 d_c2); at I1/I2 = "
            "m2 L2 (L2 + 2 d_c2)/I2 - 1 the upper root equals L2",
            sp.simplify(lhs - rhs) == 0 and at_cross == 0,
            "symbolic: m2 ((L2 + d_c2)^2 - (d_c2^2 + (I1+I2)/m2)) expanded against "
            "m2 L2 (L2 + 2 d_c2) - I1 - I2; q2_plus at the crossover simplified with d_c2 >= 0",
            {"difference": str(sp.simplify(lhs - rhs)), "q2_plus_minus_L2_at_crossover":
             str(at_cross), "crossover_ratio_rod": str(g.crossover_ratio_rod)}))

        # the second root: q2_minus < -L2  <=>  sqrt(d^2 + A/m) > L2 - d  (L2 - d >= 0)
        margin_rod = sp.expand((g.root_offset**2 - (L2 - d_c2) ** 2).subs(ROD))
        margin_gen = sp.expand((g.root_offset**2 - (L2 - d_c2) ** 2) * m2)
        cond_gen = g.second_root_margin
        checks.append(Check(
            "second-root-symbolic",
            "for the uniform rod the lower root -L2/2 - sqrt(L2^2/3 + I1/m2) is below -L2 "
            "for all positive m2, L2, I1; for a general link 2 exactly when "
            "I1 + I2 > m2 L2 (L2 - 2 d_c2)",
            bool(margin_rod.is_positive) and sp.simplify(margin_gen - cond_gen) == 0,
            "symbolic: (d_c2^2 + (I1+I2)/m2) - (L2 - d_c2)^2 for the rod is "
            f"{margin_rod}, positive by sympy's assumptions (positive symbols); both sides "
            "of the squared inequality are >= 0 since d_c2 <= L2",
            {"margin_rod": str(margin_rod), "margin_general_times_m2": str(margin_gen)}))

        free = sorted(s.name for s in g.q2_min.free_symbols)
        h_at_min = sp.simplify(g.h.subs(q2, g.q2_min))
        checks.append(Check(
            "q2-min-symbolic",
            "h(-d_c2) = 0 <= h(q2) for all q2, and -d_c2 involves neither m2, I1 nor I2",
            h_at_min == 0 and free == ["d_c2"] and bool(g.h.is_nonnegative),
            "symbolic: substitution, free symbols, sympy's sign of a square",
            {"h_at_q2_min": str(h_at_min), "free_symbols": free}))

        lim = sp.limit(g.q2_plus.subs(ROD), I1, 0)
        target = L2 * (1 / sp.sqrt(3) - sp.Rational(1, 2))
        lim_gen = sp.limit(g.q2_plus, I1, 0)
        # the reported quantity against the hand-derived target, not against itself
        ok = (sp.simplify(lim - target) == 0
              and sp.simplify(g.q2_max_limit_I1_to_0_rod - target) == 0
              and sp.simplify(lim_gen - g.q2_plus.subs(I1, 0)) == 0)
        checks.append(Check(
            "limit-I1-to-0-symbolic",
            "lim_{I1->0} q2_max (rod) = L2 (1/sqrt(3) - 1/2); in general the limit is "
            "q2_plus at I1 = 0",
            ok, "sympy.limit compared with L2 (1/sqrt(3) - 1/2) and with substitution",
            {"limit_rod": str(lim), "limit_general": str(lim_gen)}))

        h0 = g.h_dc2_zero
        sym = sp.simplify(h0.subs(q2, -q2) - h0)
        stat0 = sp.solve(sp.numer(sp.together(sp.diff(h0, q2))), q2)
        want0 = [sp.Integer(0), sp.sqrt((I1 + I2) / m2), -sp.sqrt((I1 + I2) / m2)]
        ok0 = sym == 0 and len(stat0) == 3 and all(
            any(sp.simplify(w - s) == 0 for s in stat0) for w in want0)
        checks.append(Check(
            "dc2-zero-symbolic",
            "with d_c2 = 0, h(-q2) = h(q2) and the stationary points are 0 and "
            "+-sqrt((I1 + I2)/m2)",
            ok0, "symbolic: sympy simplify of h(-q2) - h(q2), sympy solve of dh/dq2",
            {"symmetry_residual": str(sym), "stationary_points": [str(s) for s in stat0]}))
        return checks

    # -----------------------------------------------------------------
    def numeric_checks(self):
        from robocheck.analyses.core.result import Check
        from robocheck.analyses.rp.pinocchio_check import build_model

        np, K = self.np, self.K
        checks = []

        # closed form against scipy, for each listed ratio
        num = [K.scipy_maximum(i1, self.i2, self.m, self.d, self.ell) for i1 in self.i1]
        qn = np.array([x[0] for x in num])
        hn = np.array([x[1] for x in num])
        cmp = K.compare_maxima(self.q_max, self.h_max, qn, hn, self.ell, self.d, tol=TOL)
        worst = int(np.argmax(cmp["position_error"]))
        checks.append(Check(
            "closed-form-vs-scipy-ratios",
            f"for each of the {len(self.ratios)} ratios, the clipped closed form q2_max and "
            f"h(q2_max) agree with a numeric maximisation within {TOL:g}",
            bool(cmp["ok"].all()),
            "dense grid (4001 points on [-L2, L2]), a 201-point local grid around every grid "
            "peak, then scipy.optimize.minimize_scalar (bounded) there; position error in "
            "units of L2, value error relative",
            {"tolerance": TOL, "max_position_error": float(cmp["position_error"].max()),
             "max_value_error": float(cmp["value_error"].max()),
             "worst_ratio": float(self.ratios[worst]),
             "worst_closed_form": float(self.q_max[worst]), "worst_numeric": float(qn[worst]),
             "failing_ratios": [float(r) for r, ok in zip(self.ratios, cmp["ok"]) if not ok]}))

        # ... and for random parameter sets
        n, seed = self.p["samples"], self.p["seed"]
        rs = K.random_parameter_sets(n, seed)
        args = [rs[k] for k in ("I1", "I2", "m2", "d_c2", "L2")]
        qc = K.q2_max_values(*args)
        hc = K.h_values(qc, *args[:4])
        num = [K.scipy_maximum(*(a[i] for a in args)) for i in range(n)]
        cmp = K.compare_maxima(qc, hc, [x[0] for x in num], [x[1] for x in num],
                               rs["L2"], rs["d_c2"], tol=TOL)
        qg, hg = K.grid_maximum(*args)
        cmpg = K.compare_maxima(qc, hc, qg, hg, rs["L2"], rs["d_c2"], tol=TOL)
        checks.append(Check(
            "closed-form-vs-scipy-random",
            f"for {n} seeded random parameter sets (m2, L2, d_c2, I2, I1/I2 over several "
            f"decades) the closed form agrees with numeric maximisation within {TOL:g}",
            bool(cmp["ok"].all() and cmpg["ok"].all()),
            "scipy bounded scalar optimisation on a dense grid, and the vectorised "
            "grid maximiser (dense grid, zoomed local grids, golden section)",
            {"seed": seed, "samples": n, "tolerance": TOL,
             "stroke_end_cases": int((K.q2_plus_values(*args[:4]) >= rs["L2"]).sum()),
             "max_position_error_scipy": float(cmp["position_error"].max()),
             "max_value_error_scipy": float(cmp["value_error"].max()),
             "max_position_error_grid": float(cmpg["position_error"].max()),
             "failures": int((~cmp["ok"]).sum() + (~cmpg["ok"]).sum())}))

        # the second root, sampled: the derived condition predicts when it is below -L2
        q_minus = -rs["d_c2"] - np.sqrt(rs["d_c2"] ** 2 + (rs["I1"] + rs["I2"]) / rs["m2"])
        below = q_minus < -rs["L2"]
        predicted = rs["I1"] + rs["I2"] > rs["m2"] * rs["L2"] * (rs["L2"] - 2 * rs["d_c2"])
        rod_l = rs["L2"]
        rod_i2 = rs["m2"] * rod_l**2 / 12
        rod_minus = -rod_l / 2 - np.sqrt(rod_l**2 / 4 + (rs["ratio"] * rod_i2 + rod_i2) / rs["m2"])
        own = -self.d - np.sqrt(self.d**2 + (self.i1 + self.i2) / self.m)
        checks.append(Check(
            "second-root-sampled",
            "the lower root of the quadratic factor lies below -L2 exactly where "
            "I1 + I2 > m2 L2 (L2 - 2 d_c2), and always for the uniform rod",
            bool(np.array_equal(below, predicted) and (rod_minus < -rod_l).all()),
            "sampled (the general family has no sign-definite answer): the roots computed "
            f"numerically for the {n} random sets, and the rod's for the same m2, L2, I1/I2",
            {"seed": seed, "samples": n, "inside_stroke_general": int((~below).sum()),
             "inside_stroke_rod": int((rod_minus >= -rod_l).sum()),
             "mismatches": int((below != predicted).sum()),
             "this_run_below_stroke": [bool(x) for x in own < -self.ell]}))

        # q2_min = -d_c2 whatever I1, I2, m2
        qmin, hmin = K.grid_minimum(*args)
        qmin_own, _ = K.grid_minimum(self.i1, self.i2, self.m, self.d, self.ell)
        err = np.abs(qmin + rs["d_c2"]) / rs["L2"]
        err_own = np.abs(qmin_own + self.d) / self.ell
        checks.append(Check(
            "q2-min-numeric",
            "a numeric minimisation of h over [-L2, L2] lands on -d_c2 for every ratio of "
            "this run and every random parameter set",
            bool((err <= TOL).all() and (err_own <= TOL).all()),
            "dense grid, zoomed local grids, then golden section (vectorised); error in "
            "units of L2",
            {"seed": seed, "samples": n, "tolerance": TOL, "max_error_random": float(err.max()),
             "max_error_ratios": float(err_own.max()), "max_h_min": float(hmin.max())}))

        # H against brute force over q2, q1, tau and F, from the dynamics (not via h)
        H = self.h_radial + self.h_tangential
        pick = np.unique(np.linspace(0, len(self.ratios) - 1,
                                     min(len(self.ratios), H_GRID_RATIOS)).round().astype(int))
        brute = np.array([K.brute_force_H(self.i1[k], self.i2, self.m, self.d, self.ell,
                                          self.p["Tmax"], self.p["Fmax"]) for k in pick])
        gap = (H[pick] - brute) / H[pick]
        checks.append(Check(
            "H-vs-brute-force",
            "H = Fmax^2/m2^2 + Tmax^2 max h bounds ||pdd0||^2 on a brute-force grid over q2, "
            "q1, tau and F, and the grid comes within 1e-5 of it",
            bool((gap >= -1e-12).all() and (gap <= 1e-5).all()),
            "||J(q) M(q)^-1 (tau, F)||^2 on 10001 q2 x 2 q1 x 5 tau x 5 F samples, then "
            "3 zooms of 201 q2 samples around the best, per ratio"
            + (f" ({len(pick)} of {len(self.ratios)} ratios, evenly spread)"
               if len(pick) < len(self.ratios) else ""),
            {"ratios": [float(self.ratios[k]) for k in pick],
             "max_relative_gap": float(gap.max()), "min_relative_gap": float(gap.min())}))

        # eq. (8) against Pinocchio at seeded random states
        rng = np.random.default_rng(seed)
        worst = 0.0
        for k in range(min(len(self.ratios), 3)):
            robot = build_model(I1=self.i1[k], I2=self.i2, m2=self.m, d_c2=self.d,
                                g0=9.81, alpha=0.0)
            for _ in range(8):
                q1v, q2v = rng.uniform(-math.pi, math.pi), rng.uniform(-self.ell, self.ell)
                tv, fv = rng.uniform(-1, 1) * self.p["Tmax"], rng.uniform(-1, 1) * self.p["Fmax"]
                ref = K.accel_norm_sq_pinocchio(robot, q1v, q2v, tv, fv)
                via_h = fv**2 / self.m**2 + tv**2 * float(
                    K.h_values(q2v, self.i1[k], self.i2, self.m, self.d))
                worst = max(worst, abs(ref - via_h) / max(ref, 1e-300))
        checks.append(Check(
            "eq8-pinocchio",
            "F^2/m2^2 + tau^2 h(q2) equals ||pdd0||^2 from Pinocchio's forward dynamics (ABA) "
            "and frame acceleration at rest, within 1e-9",
            worst <= 1e-9,
            "Pinocchio model: revolute z joint (I1), prismatic x joint whose coordinate is the "
            "CoM of link 2 (m2, I2), end-effector frame at d_c2; 8 random states per ratio "
            "for the first 3 ratios",
            {"seed": seed, "max_relative_error": worst}))

        # crossover: the regime flips there
        if self.crossover > 0:
            r = self.crossover * np.array([1 - 1e-6, 1 + 1e-6])
            qn2 = np.array([K.scipy_maximum(x * self.i2, self.i2, self.m, self.d, self.ell)[0]
                            for x in r])
            # with d_c2 = 0 the maxima +-q* tie, so compare |q|
            below_end = (self.ell - (np.abs(qn2) if self.d == 0 else qn2)) / self.ell
            ok = below_end[0] > 1e-9 and below_end[1] <= 1e-9
            ev = {"crossover_ratio": self.crossover,
                  "numeric_q2_max_just_below": float(qn2[0]),
                  "numeric_q2_max_just_above": float(qn2[1])}
        else:
            qn2 = K.scipy_maximum(1e-9 * self.i2, self.i2, self.m, self.d, self.ell)[0]
            ok = abs(abs(qn2) - self.ell) <= TOL * self.ell
            ev = {"crossover_ratio": self.crossover, "numeric_q2_max_at_tiny_ratio": qn2}
        checks.append(Check(
            "crossover-numeric",
            "a numeric maximisation puts the maximum inside the stroke just below the "
            "crossover ratio and at the stroke end just above it (relative step 1e-6)",
            bool(ok), "scipy maximisation at ratio (1 -+ 1e-6) times the crossover", ev))

        # the I1 -> 0 limit, numerically, for the rod of this run's L2
        i2r = self.m * self.ell**2 / 12
        q0 = K.scipy_maximum(1e-12 * i2r, i2r, self.m, self.ell / 2, self.ell)[0]
        exact = self.ell * (1 / math.sqrt(3) - 0.5)
        checks.append(Check(
            "limit-I1-to-0-numeric",
            "for a uniform rod with I1/I2 = 1e-12 the numeric maximiser is "
            "L2 (1/sqrt(3) - 1/2) within 1e-6 L2",
            abs(q0 - exact) <= TOL * self.ell, "scipy maximisation",
            {"numeric": q0, "closed_form_limit": exact, "L2_over_12": self.ell / 12}))

        # d_c2 = 0: maxima at +-q*, clipped to +-L2
        qs = np.minimum(np.sqrt((self.i1 + self.i2) / self.m), self.ell)
        errs = []
        for i1, qstar in zip(self.i1, qs):
            qn0, hn0 = K.scipy_maximum(i1, self.i2, self.m, 0.0, self.ell)
            h_mirror = float(K.h_values(-qn0, i1, self.i2, self.m, 0.0))
            errs.append(max(abs(abs(qn0) - qstar) / self.ell, abs(h_mirror - hn0) / hn0))
        checks.append(Check(
            "dc2-zero-numeric",
            "with d_c2 = 0 (this run's m2, L2, I2, ratios) the numeric maximiser is "
            "+-min(sqrt((I1 + I2)/m2), L2) and h is symmetric there",
            max(errs) <= TOL, "scipy maximisation; |q| and the mirror value compared",
            {"tolerance": TOL, "max_error": max(errs),
             "q_star": [float(x) for x in qs]}))
        return checks

    # -----------------------------------------------------------------
    def exam_numbers(self):
        """q2_max at the exam's numerical example (independent of this run's params)."""
        K, np = self.K, self.np
        r = np.asarray(EXAM_RATIOS)
        e = EXAM
        q = K.q2_max_values(r * e["I2"], e["I2"], e["m2"], e["d_c2"], e["L2"])
        qp = K.q2_plus_values(r * e["I2"], e["I2"], e["m2"], e["d_c2"])
        return r, q, qp >= e["L2"]

    def claims(self, passed: dict):
        """Verdicts on the official solution; a verdict resting on a failed check of
        ours is UNDECIDED, since the tool cannot then vouch for it."""
        import sympy as sp

        from robocheck.analyses.core.result import Claim, Verdict
        from robocheck.analyses.rp.h_kernels import ROD
        from robocheck.analyses.core.symbols import I1, L2, d_c2, m2

        g = self.g
        e = EXAM
        out = []

        def backed(verdict, *check_ids):
            return verdict if all(passed.get(c) for c in check_ids) else Verdict.UNDECIDED

        rx, qx, endx = self.exam_numbers()
        cross_rod = int(g.crossover_ratio_rod)

        exam_formula = -L2 / 2 + sp.sqrt((L2 / 2) ** 2 + I1 / m2 + L2**2 / 12)
        diff = sp.simplify(exam_formula - g.q2_plus.subs(ROD))
        out.append(Claim(
            "q2max-formula", "text after eq. (8), q*_2,max",
            "q*_2,max = -L2/2 + sqrt((L2/2)^2 + I1/m2 + L2^2/12), a maximum only if in "
            "[-L2, L2]",
            Verdict.HOLDS if diff == 0 else Verdict.DOES_NOT_HOLD,
            "symbolic: the exam's formula minus the upper root of the quadratic factor for "
            "the uniform rod",
            {"difference": str(diff), "general_form": str(g.q2_plus)},
            "The formula is right for the uniform rod. For a general link 2 the upper root "
            "is -d_c2 + sqrt(d_c2^2 + (I1 + I2)/m2); it is the maximiser when it lies in the "
            "stroke, and never falls below 0, so only the upper clip at L2 can act."))

        out.append(Claim(
            "q2min-independent", "text after eq. (8)",
            "The minimum of ||pdd0||^2 is at q*_2,min = -d_c2 (end effector on the axis of "
            "joint 1), independent of m2, I1 and I2",
            backed(Verdict.HOLDS, "q2-min-symbolic", "q2-min-numeric"),
            "symbolic (h(-d_c2) = 0 <= h) and numeric minimisation "
            "(checks q2-min-symbolic, q2-min-numeric)",
            {"q2_min": str(g.q2_min)},
            "Holds: h is a square that vanishes only at q2 = -d_c2, which lies in the stroke "
            "since 0 <= d_c2 <= L2; m2, I1 and I2 do not enter."))

        margin = sp.expand((g.root_offset**2 - (L2 - d_c2) ** 2).subs(ROD))
        own_ok = bool((-self.d - self.np.sqrt(self.d**2 + (self.i1 + self.i2) / self.m)
                       < -self.ell).all())
        note = ("" if self.is_rod else
                (" For this run's link 2 (not the uniform rod) it holds for every listed ratio."
                 if own_ok else
                 " For this run's link 2 (not the uniform rod) it fails for some listed "
                 "ratios: the lower root is then a second local maximum inside the stroke "
                 "(lower than the first, or equal to it when d_c2 = 0)."))
        out.append(Claim(
            "second-root-below-stroke", "footnote 1",
            "The second root of the quadratic factor is always strictly lower than -L2",
            backed(Verdict.HOLDS, "second-root-symbolic", "second-root-sampled"),
            "symbolic for the uniform rod (checks second-root-symbolic, second-root-sampled)",
            {"margin_rod": str(margin),
             "general_condition": str(g.second_root_condition)},
            "Holds for the uniform rod assumed there: the margin d_c2^2 + (I1+I2)/m2 - "
            "(L2 - d_c2)^2 is I1/m2 + L2^2/12 > 0. It is not true for every link 2: in "
            "general it needs I1 + I2 > m2 L2 (L2 - 2 d_c2), which fails e.g. for d_c2 = 0 "
            "when I1 + I2 < m2 L2^2." + note))

        holds_at = [float(r) for r, end in zip(rx, endx) if end]
        interior_high = [(float(r), float(q) / e["L2"]) for r, q, end in zip(rx, qx, endx)
                         if not end and r >= 10]
        out.append(Claim(
            "large-ratio-stroke-end", "text after eq. (8); Fig. 3 (left)",
            "For very large I1/I2 the maximum is at the upper limit q2 = L2",
            backed(Verdict.HOLDS, "crossover-exact", "crossover-numeric"),
            "exact crossover ratio (sympy), then the exam's ratios classified with the closed "
            "form and a scipy maximisation",
            {"crossover_ratio_rod": cross_rod,
             "crossover_ratio_general": str(g.crossover_ratio),
             "high_ratios_at_stroke_end": holds_at,
             "high_ratios_interior_q2max_over_L2": interior_high},
            f"Holds, with the exact threshold I1/I2 > {cross_rod} for the uniform rod (any "
            "m2, L2; in general I1/I2 > m2 L2 (L2 + 2 d_c2)/I2 - 1). Of the exam's 'high "
            "ratios' 50, 20, 10 only 50 puts the maximum at L2; "
            + ", ".join(f"{r:g} gives q2_max = {x:.3f} L2" for r, x in interior_high)
            + ", inside the stroke."))

        q50 = float(qx[list(rx).index(50.0)])
        out.append(Claim(
            "ratio-50-stroke-end", "text before Fig. 3",
            "When I1/I2 = 50 (m2 = 1 kg, L2 = 0.5 m) the maximum is at q*_2,max = L2 = 0.5",
            Verdict.HOLDS if abs(q50 - e["L2"]) <= TOL * e["L2"] else Verdict.DOES_NOT_HOLD,
            "closed form at the exam's numbers", {"q2_max": q50, "crossover_ratio": cross_rod},
            f"Holds: 50 > {cross_rod}, so the maximum is at the stroke end q2 = {q50:g} m."))

        lim_over = float(sp.simplify(g.q2_max_limit_I1_to_0_rod / L2))
        est_over = float(sp.simplify(g.exam_taylor_estimate / L2))
        limit = e["L2"] * lim_over
        rel = est_over / lim_over - 1
        verdict = backed(Verdict.HOLDS_APPROXIMATELY if abs(rel) <= APPROX_TOL
                         else Verdict.DOES_NOT_HOLD,
                         "limit-I1-to-0-symbolic", "limit-I1-to-0-numeric")
        out.append(Claim(
            "small-ratio-taylor", "text after eq. (8)",
            "For very small I1/m2, neglecting this term and using a Taylor expansion yields "
            "q*_2,max ~ L2/12",
            verdict,
            "sympy.limit of the rod's q2_max as I1 -> 0, and sympy.series of "
            "sqrt(L2^2/4 + eps) to reproduce the exam's estimate",
            {"exact_limit": str(g.q2_max_limit_I1_to_0_rod),
             "exact_limit_over_L2": lim_over, "estimate_over_L2": est_over,
             "relative_error": rel, "exam_expansion": str(g.exam_taylor_estimate),
             "correct_first_order": str(g.q2_max_series_in_I1_rod)},
            f"{_VERDICT_LEAD[verdict]}: the exact limit is L2 (1/sqrt(3) - 1/2) = "
            f"{lim_over:.5f} L2, while L2/12 = {est_over:.5f} L2 is "
            f"{100 * rel:.2f}% too large ({APPROX_TOL:.0%} or less counts as approximate). L2/12 comes from a first-order Taylor expansion of "
            "sqrt(L2^2/4 + eps) about eps = 0 with eps = L2^2/12 (I1/m2 dropped); but "
            "eps/(L2^2/4) = 1/3 is not small. Expanding in I1 instead gives "
            "L2 (1/sqrt(3) - 1/2) + sqrt(3) I1/(2 m2 L2)."))

        q001 = float(qx[list(rx).index(0.01)])
        rel12 = (e["L2"] / 12) / q001 - 1
        rel004 = 0.04 / q001 - 1
        verdict = backed(Verdict.HOLDS_APPROXIMATELY if max(abs(rel12), abs(rel004))
                         <= APPROX_TOL else Verdict.DOES_NOT_HOLD,
                         "closed-form-vs-scipy-random")
        out.append(Claim(
            "ratio-0.01-value", "text before Fig. 3",
            "When I1/I2 = 0.01 the maximum is at q*_2,max ~ L2/12 = 0.04 m",
            verdict,
            "closed form at the exam's numbers (m2 = 1 kg, L2 = 0.5 m, uniform rod), "
            "confirmed by scipy (check closed-form-vs-scipy-ratios for the default run)",
            {"q2_max": q001, "L2_over_12": e["L2"] / 12, "relative_error_L2_over_12": rel12,
             "relative_error_0.04": rel004, "limit_I1_to_0": limit},
            f"{_VERDICT_LEAD[verdict]}: the maximum is at {q001:.6f} m; L2/12 = "
            f"{e['L2'] / 12:.6f} m is {100 * rel12:.2f}% too large and the rounded 0.04 m is "
            f"{100 * rel004:.2f}% too large (and L2/12 is 0.0417 m, not 0.04 m). The limit "
            f"I1 -> 0 is {limit:.6f} m."))

        cross0 = e["m2"] * e["L2"] ** 2 / e["I2"] - 1
        out.append(Claim(
            "dc2-zero", "final remark of Exercise 1",
            "With d_c2 = 0 the qualitative behaviour is the same, but the plots become "
            "symmetric w.r.t. q2 = 0, with the single minimum at q*_2,min = 0 and two maxima "
            "at +-|q*_2,max| in [-L2, L2]",
            backed(Verdict.HOLDS, "dc2-zero-symbolic", "dc2-zero-numeric"),
            "symbolic (check dc2-zero-symbolic) and numeric (check dc2-zero-numeric)",
            {"q2_max_dc2_zero": str(g.q2_max_dc2_zero),
             "crossover_ratio_exam_I2": cross0},
            "Holds: h(-q2) = h(q2), the only zero of h is q2 = 0, and the maxima are at "
            "+-sqrt((I1 + I2)/m2), clipped to +-L2 when (I1 + I2)/m2 > L2^2; with the rod's "
            f"I2 = m2 L2^2/12 the maxima reach the stroke ends for I1/I2 > {cross0:g} "
            f"(instead of {cross_rod} for d_c2 = L2/2)."))

        positive = bool(sp.expand(g.root_offset**2 - d_c2**2).is_positive)  # q2_plus > 0
        between = positive and 0 < lim_over < 1
        out.append(Claim(
            "peak-between", "physical explanation after Fig. 3",
            "When the first link inertia is negligible the peak lies somewhere between "
            "q2 = 0 and q2 = L2",
            Verdict.HOLDS if between else Verdict.DOES_NOT_HOLD,
            "symbolic: q2_plus > 0 since (q2_plus + d_c2)^2 - d_c2^2 = (I1 + I2)/m2 > 0 "
            "(sympy's assumptions); its limit as I1 -> 0",
            {"q2_plus_positive": positive, "limit_over_L2_rod": lim_over},
            f"Holds: the upper root is always positive, and as I1 -> 0 it tends to "
            f"{lim_over:.4f} L2 for the uniform rod (in general to -d_c2 + sqrt(d_c2^2 + "
            "I2/m2), below L2 unless I2 > m2 L2 (L2 + 2 d_c2))."))
        # the two printed lines of dh/dq2 for the rod, typed from the exam's text
        from robocheck.analyses.core.symbols import q2

        D = I1 + m2 * (L2**2 / 12 + q2**2)
        u = (q2 + L2 / 2) / D
        exam_line1 = 2 * u * (D - 2 * m2 * q2 * (q2 + L2 / 2)) / D**2
        exam_line2 = (q2 + L2 / 2) * (m2 * q2**2 + m2 * L2 * q2 - (I1 + m2 * L2**2 / 12)) / D**3
        true_dh = sp.diff(g.h_rod, q2)
        line1_ok = sp.simplify(exam_line1 - true_dh) == 0
        factor = sp.simplify(exam_line2 / true_dh)
        out.append(Claim(
            "dh-printed", "derivative of h after eq. (8)",
            "dh/dq2 = 2 (q2 + L2/2)/D * (D - 2 m2 q2 (q2 + L2/2))/D^2 = 0  <=>  (q2 + L2/2) "
            "(m2 q2^2 + m2 L2 q2 - (I1 + m2 L2^2/12)) / D^3 = 0, D = I1 + m2 (L2^2/12 + q2^2)",
            Verdict.HOLDS if line1_ok and factor.is_number and factor != 0
            else Verdict.DOES_NOT_HOLD,
            "symbolic: both printed lines against the derivative of h for the rod",
            {"line1_minus_dh": str(sp.simplify(exam_line1 - true_dh)),
             "line2_over_dh": str(factor)},
            f"Holds as a condition: the first line is dh/dq2 exactly; the second is "
            f"{factor} times dh/dq2 (not dh/dq2 itself), which has the same zeros, so the "
            "'<=> ... = 0' is right while the expression alone is not the derivative."))

        out.append(Claim(
            "H-max", "text after eq. (8)",
            "H = Fmax^2/m2^2 + max over q2 in [-L2, L2] of (q2 + d_c2)^2/(I1 + I2 + m2 q2^2)^2 "
            "Tmax^2 is the largest ||pdd0||^2 under the input bounds",
            backed(Verdict.HOLDS, "H-vs-brute-force"),
            "numeric: brute-force grid over q2, q1 and the input bounds (check H-vs-brute-force)",
            {"H": str(g.H)},
            "Holds: the two addends are driven by separate inputs, each squared term is largest "
            "at its bound, and the grid over q1, q2, tau and F never exceeds H."))

        for c in out:
            if c.verdict is Verdict.UNDECIDED and not c.finding.startswith("Undecided"):
                c.finding = ("Undecided: a check this verdict rests on failed, so the "
                             "computation cannot vouch for it. It found: " + c.finding)
        return out

    # -----------------------------------------------------------------
    def table(self):
        from robocheck.analyses.core.result import Table

        rows = []
        for r, i1, q, qp, hm, end, ht in zip(self.ratios, self.i1, self.q_max, self.q_plus,
                                             self.h_max, self.stroke_end, self.h_tangential):
            rows.append({
                "ratio": float(r), "I1": float(i1), "q2_min": -self.d, "q2_max": float(q),
                "q2_max_over_L2": float(q) / self.ell, "q2_plus": float(qp),
                "h_max": float(hm), "regime": "stroke end" if end else "interior",
                "H_tangential": float(ht), "H_radial": self.h_radial,
                "H": float(ht) + self.h_radial,
            })
        cols = [("ratio", "I1/I2"), ("I1", "I1 [kg m^2]"), ("q2_min", "q2_min [m]"),
                ("q2_max", "q2_max [m]"), ("q2_max_over_L2", "q2_max/L2"),
                ("h_max", "h(q2_max) [1/(kg^2 m^2)]"), ("regime", "maximum"),
                ("H_tangential", "Tmax^2 h_max [m^2/s^4]"),
                ("H_radial", "Fmax^2/m2^2 [m^2/s^4]"), ("H", "H [m^2/s^4]")]
        return Table("ratios", "Extrema of h for each inertia ratio", cols, rows,
                     caption=(f"m2 = {self.m:g} kg, L2 = {self.ell:g} m, d_c2 = {self.d:g} m, "
                              f"I2 = {self.i2:.6g} kg m^2, Tmax = {self.p['Tmax']:g} N m, "
                              f"Fmax = {self.p['Fmax']:g} N; the maximum is at the stroke "
                              f"end for I1/I2 >= {self.crossover:.6g}."))

    # -----------------------------------------------------------------
    def sections(self):
        from robocheck.analyses.core.result import Section

        m, ell, d, i2 = self.m, self.ell, self.d, self.i2
        budget = m * ell * (ell + 2 * d)
        paras = [
            "h(q2) is the squared tangential acceleration of the end effector per unit "
            "torque of motor 1. Its logarithmic derivative is 1/(q2 + d_c2) - "
            "2 m2 q2/(I1 + I2 + m2 q2^2): the relative growth of the lever arm minus the "
            "relative growth of the inertia seen by motor 1. The maximum sits where the two "
            "balance, q2 = -d_c2 + sqrt(d_c2^2 + (I1 + I2)/m2), unless the stroke ends first.",
            f"For this link 2 (m2 = {m:g} kg, L2 = {ell:g} m, d_c2 = {d:g} m, "
            f"I2 = {i2:.4g} kg m^2) the balance point reaches the stroke end when the constant "
            f"inertia I1 + I2 equals m2 L2 (L2 + 2 d_c2) = {budget:.4g} kg m^2, i.e. at "
            f"I1/I2 = {self.crossover:.6g}"
            + (" (exactly 23 for any uniform rod)." if self.is_rod else "."),
        ]
        items = list(zip(self.ratios, self.i1, self.q_max, self.stroke_end))
        if len(items) > 12:
            n_end = int(self.stroke_end.sum())
            paras.append(
                f"Of the {len(items)} ratios from {self.ratios.min():.4g} to "
                f"{self.ratios.max():.4g}, {n_end} put the maximum at the stroke end and "
                f"{len(items) - n_end} inside the stroke"
                + (f" (interior maxima from {self.q_max[~self.stroke_end].min():.4g} m to "
                   f"{self.q_max[~self.stroke_end].max():.4g} m)" if n_end < len(items) else "")
                + "; a sample of them follows.")
            items = items[:: max(1, len(items) // 6)][:6]
        for r, i1, q, end in items:
            A = i1 + i2
            if end:
                lever = 1 / (ell + d)
                inert = 2 * m * ell / (A + m * ell**2)
                paras.append(
                    f"I1/I2 = {r:g} (I1 = {i1:.4g} kg m^2): stroke-end regime. The constant "
                    f"inertia I1 + I2 = {A:.4g} kg m^2 is {A / (m * ell**2):.3g} times the "
                    f"m2 L2^2 = {m * ell**2:.4g} kg m^2 that extending link 2 adds, so it "
                    f"dominates the effort of motor 1: even at the stroke end the lever arm "
                    f"still grows faster (1/(L2 + d_c2) = {lever:.4g} 1/m) than the inertia "
                    f"(2 m2 L2/(I1 + I2 + m2 L2^2) = {inert:.4g} 1/m), h is still increasing, "
                    f"and the maximum is the fully stretched link, q2 = L2 = {ell:g} m.")
            else:
                share = m * q**2 / (A + m * q**2)
                paras.append(
                    f"I1/I2 = {r:g} (I1 = {i1:.4g} kg m^2): interior regime, q2_max = "
                    f"{q:.4g} m = {q / ell:.3f} L2. Here the trade-off decides: extending link "
                    f"2 lengthens the lever arm q2 + d_c2 but adds m2 q2^2 to the inertia seen "
                    f"by motor 1, {100 * share:.1f}% of it at the peak; beyond q2_max the "
                    f"inertia grows faster than the lever arm and the tangential acceleration "
                    f"falls.")
        rx, qx, endx = self.exam_numbers()
        interior_high = [f"{r:g} ({q / EXAM['L2']:.3f} L2)" for r, q, e in zip(rx, qx, endx)
                         if not e and r >= 10]
        paras.append(
            "The minimum is at q2 = -d_c2 for every ratio: there the end effector is on the "
            "axis of joint 1 and motor 1 cannot accelerate it at all, whatever I1, I2, m2.")
        paras.append(
            "Against the exam's grouping (uniform rod, m2 = 1 kg, L2 = 0.5 m): only ratios "
            "above 23 are 'large' in the sense that matters; of 50, 20, 10 only 50 gives the "
            "stretched link, " + " and ".join(interior_high) + " peak inside the stroke, "
            "close to its end. For small ratios the peak does not go to L2/12 but to "
            f"L2 (1/sqrt(3) - 1/2) = {1 / math.sqrt(3) - 0.5:.4f} L2.")
        cross0 = m * ell**2 / i2 - 1
        paras.append(
            "With the centre of mass at the tip (d_c2 = 0) h becomes even in q2: the minimum "
            "moves to q2 = 0 and the maximum splits into two equal maxima at "
            "+-sqrt((I1 + I2)/m2), clipped to +-L2 once (I1 + I2)/m2 > L2^2"
            + (f", i.e. for I1/I2 > {cross0:.6g} with this I2." if cross0 > 0 else
               ", which with this I2 is the case for every ratio.")
            + " The two regimes and their explanation are unchanged.")
        return [Section("point-b", "Point b: how q2_min and q2_max move with I1/I2", paras)]

    # -----------------------------------------------------------------
    def figures(self):
        from robocheck.analyses.rp import h_figures as HF

        common = dict(m2=self.m, L2=self.ell, d_c2=self.d, I2=self.i2)
        return [
            HF.h_profiles_figure(self.ratios, **common),
            HF.regime_map_figure(self.ratios, self.crossover, **common),
            HF.dc2_family_figure(self.p["family_ratio"], **common),
        ]
