"""The ``rp-model`` analysis: the dynamic model of the planar RP robot (Exercise 1).

The model is derived symbolically by Lagrange from the kinematics
(:mod:`analyses.rp_dynamics`), derived a second time by Kane's method
(:mod:`analyses.rp_mechanics`), cross-checked numerically against Pinocchio
(:mod:`analyses.rp_pinocchio`), tested for its structural properties and for
the energy balance along an integrated motion, and used to verify the
official solution's claims.  The numeric parameters feed only the figures and
the numeric checks: the quantities are symbolic whatever their values.

Importing this module is cheap; sympy, Pinocchio, scipy and matplotlib are
imported by :func:`run`.

>>> NAME, [s.name for s in PARAMS][:4]
('rp-model', ['m2', 'L2', 'd_c2', 'I1'])
"""

from __future__ import annotations

import math
from typing import Any, Mapping

from robocheck.analyses.core.params import integer, real
from robocheck.analyses.rp.params import D_C2, I2, L2, M2, ROBOT_PARAMS, validate_link2
from robocheck.analyses.core.result import Check, Claim, Quantity, Result, Section, Table, Verdict

NAME = "rp-model"
SUMMARY = ("Dynamic model of the planar RP robot (Exercise 1): Lagrange derivation, "
           "Kane and Pinocchio cross-checks, claims of eqs. (3)-(8)")

PARAMS = (
    M2, L2, D_C2,
    real("I1", 0.1, "kg m^2", "inertia of link 1 about the joint-1 axis", gt=0),
    I2,
    real("g0", 9.81, "m/s^2", "gravity acceleration", ge=0),
    real("alpha", math.pi / 6, "rad",
         "tilt of the plane (x0, y0) about x0, for the tilted-plane figure and checks",
         ge=0, le=math.pi / 2, default_text="pi/6"),
    real("tau", 1.0, "N m", "sample torque of motor 1 (figures, energy balance)"),
    real("F", 1.0, "N", "sample force of motor 2 (figures, energy balance)"),
    integer("seed", 2017, "", "seed of the random draws of the numeric cross-checks", ge=0),
    integer("samples", 24, "", "random states and parameter sets for the Pinocchio "
            "cross-check and the minimisation check", ge=20, le=2000),
)

#: the stable quantity keys (grading and CI refer to them)
QUANTITY_KEYS = ("T", "U", "M", "christoffel", "C", "c", "g", "qdd0", "p", "pdot",
                 "pdd0", "pdd0_norm2", "q2_min")
#: relative tolerance of the Pinocchio cross-check
PINOCCHIO_RTOL = 1e-9
#: relative tolerance of the energy balance
ENERGY_RTOL = 1e-8


#: relations between parameters: 0 <= d_c2 <= L2 (the end effector lies on the link)
validate = validate_link2


# ---------------------------------------------------------------------------
# the run


def run(params: Mapping[str, Any], ctx=None) -> Result:
    """Derive, verify and claim-check the RP robot's dynamic model."""
    from robocheck.analyses.rp import dynamics as rd
    from robocheck.analyses.core.registry import RunContext

    ctx = ctx or RunContext()
    progress = ctx.progress
    progress("deriving the model by Lagrange", 0, 6)
    dyn = rd.lagrange_model()
    p = dict(params)

    checks: list[Check] = []
    progress("deriving the model by Kane's method", 1, 6)
    checks.append(check_lagrange_vs_mechanics(dyn))
    progress("cross-checking with Pinocchio", 2, 6)
    cross_check, cross_table = check_pinocchio(dyn, p)
    checks.append(cross_check)
    progress("structural properties", 3, 6)
    checks += [check_mass_matrix_spd(dyn), check_skew_symmetry(dyn),
               check_factorisation(dyn), check_gravity_from_potential(dyn)]
    progress("energy balance", 4, 6)
    checks.append(check_energy_balance(dyn, p))
    checks += [check_norm_q1_independence(dyn, p), check_norm_minimum(dyn, p)]
    claims = exam_claims(dyn)
    progress("figures", 5, 6)
    figures = make_figures(dyn, p)
    progress("done", 6, 6)

    result = Result(
        analysis=NAME,
        title="Exercise 1: dynamic model of the planar RP robot",
        summary=SUMMARY,
        params=params.records(),
        quantities=quantities(dyn),
        checks=checks,
        claims=claims,
        figures=figures,
        tables=[cross_table],
    )
    result.sections = narrative(result, p)
    return result


def quantities(dyn) -> list[Quantity]:
    """The derived quantities, under the stable keys of :data:`QUANTITY_KEYS`."""
    from robocheck.analyses.core.symbols import Norm, dq_display, named, q_display
    return [
        Quantity("T", dyn.T, "kinetic energy T = T1 + T2", "J", named("T")),
        Quantity("U", dyn.U, "potential energy of gravity in the plane tilted by alpha "
                 "(zero at the origin)", "J", named("U")),
        Quantity("M", dyn.M, "inertia matrix M(q)", "kg m^2 (M11), kg (M22)", named("M", q_display)),
        Quantity("christoffel", dyn.christoffel,
                 "Christoffel symbols c[k][i][j] (nested list k, i, j, shape 2x2x2): "
                 "c_k = sum_ij c[k][i][j] dq_i dq_j", "kg m", named("c_k,i,j")),
        Quantity("C", dyn.C, "factorisation C(q, dq) from the Christoffel symbols, "
                 "c = C dq, dM/dt - 2C skew-symmetric", "kg m^2/s, kg m/s",
                 named("C", q_display, dq_display)),
        Quantity("c", dyn.c, "Coriolis and centrifugal vector", "N m, N",
                 named("c", q_display, dq_display)),
        Quantity("g", dyn.g, "gravity vector (dU/dq)^T", "N m, N", named("g", q_display)),
        Quantity("qdd0", dyn.qdd0, "joint acceleration from rest, M^-1 ((tau, F) - g)",
                 "rad/s^2, m/s^2", named("ddq_0")),
        Quantity("p", dyn.p, "end-effector position in the plane", "m", named("p")),
        Quantity("pdot", dyn.pdot, "end-effector velocity", "m/s", named("dp")),
        Quantity("pdd0", dyn.pdd0, "end-effector acceleration from rest (dq = 0, "
                 "ddq = qdd0)", "m/s^2", named("ddp_0")),
        Quantity("pdd0_norm2", dyn.pdd0_norm2, "squared norm of pdd0 for general alpha "
                 "(reduces to eq. (8) at alpha = 0)", "m^2/s^4", Norm(named("ddp_0"))**2),
        Quantity("q2_min", dyn.q2_min, "q2 minimising ||pdd0||^2 at alpha = 0 (tau != 0)",
                 "m", named("q_2,min^*")),
    ]


# ---------------------------------------------------------------------------
# checks: each computed, each able to fail


def _nonzero(matrix) -> list[str]:
    """Text of the nonzero entries of a residual matrix."""
    import sympy as sp

    return [f"[{i}]: {e}" for i, e in enumerate(sp.Matrix(matrix)) if e != 0]


def check_lagrange_vs_mechanics(dyn, kane=None) -> Check:
    """Lagrange (ours) against Kane's method (sympy.physics.mechanics)."""
    from robocheck.analyses.rp.kane import kane_model, symbolic_differences

    kane = kane_model() if kane is None else kane
    diffs = symbolic_differences(dyn, kane)
    bad = {k: _nonzero(v) for k, v in diffs.items() if _nonzero(v)}
    return Check(
        "lagrange-vs-mechanics",
        "The Lagrange derivation and an independent derivation with "
        "sympy.physics.mechanics.KanesMethod give the same M, c, g and input map",
        passed=not bad,
        method="symbolic identity (Lagrange minus Kane reduced to 0)",
        evidence={"compared": list(diffs), "nonzero_differences": bad,
                  "kane_M": kane.M, "kane_c": kane.c, "kane_g": kane.g})


def check_pinocchio(dyn, p, *, build=None) -> tuple[Check, Table]:
    """M, c, g, qdd0 and the EE acceleration at rest against Pinocchio."""
    from robocheck.analyses.rp import pinocchio_check as rpp

    samples = rpp.draw_samples(p["seed"], p["samples"])
    own = rpp.draw_samples(p["seed"] + 1, 4, params=p)  # the run's own robot too
    kwargs = {} if build is None else {"build": build}
    report = rpp.crosscheck(rpp.symbolic_evaluator(dyn), samples + own,
                            rtol=PINOCCHIO_RTOL, **kwargs)
    functions = {"M": "crba", "c": "nonLinearEffects - computeGeneralizedGravity",
                 "g": "computeGeneralizedGravity", "qdd0": "aba at dq = 0",
                 "pdd0": "getFrameClassicalAcceleration (LOCAL_WORLD_ALIGNED)"}
    check = Check(
        "pinocchio-crosscheck",
        f"M, c, g, qdd0 and the end-effector acceleration at rest agree with Pinocchio "
        f"at {report.count} seeded random states and parameter sets "
        f"(relative tolerance {PINOCCHIO_RTOL:g})",
        passed=bool(report.passed),
        method="numeric cross-check against Pinocchio " + _pin_version(),
        evidence={"rtol": PINOCCHIO_RTOL, "seed": p["seed"], "samples": report.count,
                  "random_parameter_sets": len(samples), "run_parameter_states": len(own),
                  "worst_relative_residual": report.worst,
                  "worst_sample": report.worst_sample,
                  "worst_values": report.worst_values,
                  "max_abs_pdd0_z": report.max_abs_pdd0_z,
                  "failed": report.failures()})
    table = Table(
        "pinocchio-residuals", "Pinocchio cross-check: worst relative residual per quantity",
        [("quantity", "quantity"), ("pinocchio", "Pinocchio algorithm"),
         ("worst", "worst relative residual"), ("sample", "worst sample"),
         ("rtol", "tolerance"), ("ok", "within tolerance")],
        [{"quantity": k, "pinocchio": functions[k], "worst": report.worst[k],
          "sample": report.worst_sample[k], "rtol": PINOCCHIO_RTOL,
          "ok": report.worst[k] <= PINOCCHIO_RTOL} for k in rpp.QUANTITIES],
        caption=f"{report.count} samples, seed {p['seed']}; residual = max|a - b| / "
                f"max(max|a|, max|b|).")
    return check, table


def _pin_version() -> str:
    import pinocchio

    return pinocchio.__version__


def check_mass_matrix_spd(dyn) -> Check:
    """M = M^T and Sylvester's criterion with the parameters positive."""
    from robocheck.analyses.rp.dynamics import mass_matrix_leading_minors, normal_form

    M = dyn.M
    symmetric = all(normal_form(e) == 0 for e in (M - M.T))
    minors = mass_matrix_leading_minors(M)
    signs = [m.is_positive for m in minors]
    return Check(
        "mass-matrix-spd",
        "M(q) is symmetric positive definite for positive I1, I2, m2 and every q",
        passed=symmetric and all(s is True for s in signs),
        method="symbolic: M - M^T = 0 and leading principal minors > 0 (Sylvester)",
        evidence={"symmetric": symmetric, "leading_minors": minors,
                  "minor_positive": signs})


def check_skew_symmetry(dyn) -> Check:
    from robocheck.analyses.rp.dynamics import skew_symmetry_residual

    residual = skew_symmetry_residual(dyn.M, dyn.C)
    return Check(
        "skew-symmetry", "dM/dt - 2C is skew-symmetric (N + N^T = 0)",
        passed=not _nonzero(residual),
        method="symbolic identity",
        evidence={"N_plus_NT": residual, "nonzero": _nonzero(residual)})


def check_factorisation(dyn) -> Check:
    from robocheck.analyses.rp.dynamics import factorisation_residual

    residual = factorisation_residual(dyn.c, dyn.C)
    return Check(
        "c-equals-C-dq",
        "The Christoffel factorisation reproduces the Coriolis/centrifugal vector of "
        "the Lagrange equations: c = C dq",
        passed=not _nonzero(residual),
        method="symbolic identity (c from the Lagrange equations, C from the "
               "Christoffel symbols of M)",
        evidence={"c_minus_C_dq": residual})


def check_gravity_from_potential(dyn) -> Check:
    import sympy as sp

    from robocheck.analyses.rp.dynamics import normal_form

    residual = (dyn.g - dyn.g_from_U).applyfunc(normal_form)
    return Check(
        "gravity-from-potential",
        "The gravity term of the Lagrange equations equals (dU/dq)^T",
        passed=bool(residual == sp.zeros(2, 1)),
        method="symbolic identity",
        evidence={"g_minus_dUdq": residual})


def check_energy_balance(dyn, p, **model) -> Check:
    """d(T+U)/dt = dq . (tau, F) along a motion integrated with scipy."""
    from robocheck.analyses.rp.dynamics import energy_balance

    robot = {k: p[k] for k in ROBOT_PARAMS}
    ev = energy_balance(dyn, robot, amplitudes=(p["tau"], p["F"]), **model)
    return Check(
        "energy-balance",
        f"Along a motion integrated with scipy under time-varying inputs, "
        f"d(T+U)/dt = dq^T (tau, F) within relative {ENERGY_RTOL:g}",
        passed=bool(ev["integral"] < ENERGY_RTOL and ev["pointwise"] < ENERGY_RTOL),
        method="numeric: scipy.integrate.solve_ivp (DOP853, rtol = atol = 1e-12) with "
               "the input work as an extra state",
        evidence={**ev, "rtol": ENERGY_RTOL, "alpha": p["alpha"]})


def check_norm_q1_independence(dyn, p) -> Check:
    """d||pdd0||^2/dq1 is identically 0 at alpha = 0 and not at alpha > 0."""
    import numpy as np

    from robocheck.analyses.rp.dynamics import NUMERIC_ARGS, numeric, q1_derivative
    from robocheck.analyses.rp.pinocchio_check import draw_samples

    flat = q1_derivative(dyn.pdd0_norm2, 0)
    tilted = numeric(q1_derivative(dyn.pdd0_norm2, reduce=False))
    worst = 0.0
    for s in draw_samples(p["seed"] + 2, 8):
        pars = dict(s["params"], g0=max(s["params"]["g0"], 1.0),
                    alpha=max(s["params"]["alpha"], 0.1))
        values = dict(q1=s["q"][0], q2=s["q"][1], dq1=0.0, dq2=0.0, tau=s["u"][0],
                      F=s["u"][1], **{k: pars[k] for k in ROBOT_PARAMS})
        worst = max(worst, abs(float(tilted(*[values[n] for n in NUMERIC_ARGS]))))
    depends_when_tilted = bool(np.isfinite(worst) and worst > 1e-6)
    return Check(
        "pdd0-norm-independent-of-q1",
        "||pdd0||^2 does not depend on q1 when alpha = 0, and does when alpha > 0",
        passed=bool(flat == 0 and depends_when_tilted),
        method="symbolic d/dq1 at alpha = 0; numeric d/dq1 at 8 seeded tilted samples "
               "(alpha >= 0.1 rad, g0 >= 1 m/s^2)",
        evidence={"d_dq1_at_alpha_0": flat, "max_abs_d_dq1_tilted": worst,
                  "seed": p["seed"] + 2})


def check_norm_minimum(dyn, p, *, norm2=None) -> Check:
    """Numeric minimisation over q2 at alpha = 0: argmin = -d_c2 whatever m2, I1, I2."""
    import numpy as np
    from scipy.optimize import minimize_scalar

    from robocheck.analyses.rp.dynamics import numeric

    f = numeric(dyn.pdd0_norm2 if norm2 is None else norm2)
    rng = np.random.default_rng(p["seed"] + 3)
    worst, worst_case, cases = 0.0, {}, []
    for _ in range(p["samples"]):
        m2 = 10 ** rng.uniform(-1, 1)
        L2 = rng.uniform(0.2, 1.0)
        I2 = rng.uniform(0.2, 2.0) * m2 * L2**2 / 12
        I1 = I2 * 10 ** rng.uniform(-2, 2)  # the exam's ratios I1/I2 from 0.01 to 50
        d_c2 = rng.uniform(0, L2)
        tau = rng.choice([-1, 1]) * 10 ** rng.uniform(-1, 1)
        F, q1 = rng.uniform(-5, 5), rng.uniform(-math.pi, math.pi)

        def h(x):
            return float(f(q1, x, 0, 0, tau, F, I1, I2, m2, d_c2, 0.0, 0.0))

        grid = np.linspace(-L2, L2, 2001)
        values = np.broadcast_to(f(q1, grid, 0, 0, tau, F, I1, I2, m2, d_c2, 0.0, 0.0),
                                 grid.shape)
        k = int(np.argmin(values))
        lo, hi = grid[max(k - 1, 0)], grid[min(k + 1, len(grid) - 1)]
        best = minimize_scalar(h, bounds=(lo, hi), method="bounded",
                               options={"xatol": 1e-12 * L2}).x
        best = float(best)
        error = abs(best + d_c2) / L2
        cases.append(error)
        if error >= worst:
            worst = error
            worst_case = dict(m2=m2, L2=L2, I1=I1, I2=I2, d_c2=d_c2, tau=tau, F=F, q1=q1,
                              argmin=best)
    tol = 1e-6
    return Check(
        "pdd0-norm-min-at-minus-dc2",
        "At alpha = 0 and tau != 0, the minimum of ||pdd0||^2 over q2 in [-L2, L2] is at "
        "q2 = -d_c2, for parameters spanning I1/I2 in [0.01, 100] and m2 in [0.1, 10] kg",
        passed=bool(worst <= tol),
        method="numeric minimisation (grid of 2001 points, then scipy "
               "minimize_scalar 'bounded') at seeded random parameters",
        evidence={"samples": len(cases), "seed": p["seed"] + 3,
                  "worst_abs_error_over_L2": worst, "tolerance_over_L2": tol,
                  "worst_case": worst_case})


# ---------------------------------------------------------------------------
# claims of the official solution


def _difference(ours, exam):
    """Entries of ours - exam in normal form (a list; all 0 when equal)."""
    import sympy as sp

    from robocheck.analyses.rp.dynamics import normal_form

    if isinstance(ours, sp.MatrixBase) or isinstance(exam, sp.MatrixBase):
        return [normal_form(e) for e in (sp.Matrix(ours) - sp.Matrix(exam))]
    return [normal_form(ours - exam)]


def _claim(id, source, statement, ours, exam, *, holds_finding, fails_finding,
           extra=None) -> Claim:
    diff = _difference(ours, exam)
    holds = all(d == 0 for d in diff)
    # the derived side is in the quantities; the evidence keeps the printed side
    evidence = {"exam": exam, "difference": diff if len(diff) > 1 else diff[0]}
    evidence.update(extra or {})
    return Claim(id, source, statement, Verdict.HOLDS if holds else Verdict.DOES_NOT_HOLD,
                 method="symbolic: derived minus printed, over a common denominator, "
                        "numerator reduced modulo sin(q1)^2 + cos(q1)^2 - 1",
                 evidence=evidence, finding=holds_finding if holds else fails_finding)


def exam_claims(dyn) -> list[Claim]:
    """The official solution's statements, typed as printed, against the derivation."""
    import sympy as sp

    from robocheck.analyses.rp.dynamics import ee_position, minimiser_over_q2, normal_form
    from robocheck.analyses.core.symbols import F, I1, I2, alpha, d_c2, dq1, dq2, g0, m2, q1, q2, tau

    s1, c1, sa = sp.sin(q1), sp.cos(q1), sp.sin(alpha)
    M11 = I1 + I2 + m2 * q2**2
    claims = []

    exam_T = (I1 * dq1**2 / 2) + (I2 + m2 * q2**2) * dq1**2 / 2 + m2 * dq2**2 / 2
    claims.append(_claim(
        "T", "text before eq. (3)", "T = T1 + T2 with T1 = I1 dq1^2/2, "
        "T2 = (I2 + m2 q2^2) dq1^2/2 + m2 dq2^2/2", dyn.T, exam_T,
        holds_finding="Holds: link 2 translates with its centre of mass and spins at dq1.",
        fails_finding="Does not hold: the derived kinetic energy differs."))

    exam_M = sp.Matrix([[M11, 0], [0, m2]])
    claims.append(_claim(
        "eq-3", "eq. (3)", "M(q) = [[I1 + I2 + m2 q2^2, 0], [0, m2]] (diagonal)",
        dyn.M, exam_M, holds_finding="Holds: the derived inertia matrix is the printed one.",
        fails_finding="Does not hold: the derived inertia matrix differs."))

    exam_c = sp.Matrix([2 * m2 * q2 * dq1 * dq2, -m2 * q2 * dq1**2])
    claims.append(_claim(
        "c", "text after eq. (3)", "c(q, dq) = (2 m2 q2 dq1 dq2, -m2 q2 dq1^2)",
        dyn.c, exam_c, holds_finding="Holds: Coriolis (joint 1) and centrifugal (joint 2) "
                                     "terms as printed.",
        fails_finding="Does not hold: the derived Coriolis/centrifugal vector differs."))

    exam_U = m2 * g0 * sa * q2 * s1
    claims.append(_claim(
        "U2", "text before eq. (4)", "U1 = 0, U2 = m2 (g0 sin alpha) q2 sin q1 "
        "(up to a constant)", dyn.U, exam_U,
        holds_finding="Holds: only the in-plane gravity component g0 sin(alpha) acts, on "
                      "the height q2 sin q1 of link 2's centre of mass.",
        fails_finding="Does not hold: the derived potential energy differs."))

    # The seed text shows an underbrace labelling (g0 sin alpha) with "q2 sin q1", the factor
    # that follows it: most likely the PDF-to-text extraction misplaced the label. A label is
    # no mathematical statement, so the verdict stays undecided; the product is claim U2.
    label = _difference(g0 * sa, q2 * s1)[0]
    claims.append(Claim(
        "eq-4-underbrace", "underbrace before eq. (4)",
        "the factor (g0 sin alpha) is labelled, by an underbrace, as q2 sin q1",
        Verdict.HOLDS if label == 0 else Verdict.UNDECIDED,
        method="symbolic: labelled factor minus label",
        evidence={"labelled": g0 * sa, "label": q2 * s1, "difference": label},
        finding=("Undecided: most likely a text-extraction artefact. Read literally the label "
                 "is wrong (g0 sin(alpha), an acceleration, is not q2 sin q1, a length), but "
                 "q2 sin q1 is the factor that follows the brace, the height of link 2's centre "
                 "of mass, and the product U2 = m2 g0 sin(alpha) q2 sin q1 is right (claim U2).")
        if label != 0 else "Holds."))

    exam_g = m2 * g0 * sa * sp.Matrix([q2 * c1, s1])
    claims.append(_claim(
        "eq-4", "eq. (4)", "g(q) = m2 g0 sin(alpha) (q2 cos q1, sin q1)", dyn.g, exam_g,
        holds_finding="Holds for every alpha in [0, pi/2]; g vanishes at alpha = 0.",
        fails_finding="Does not hold: the derived gravity vector differs."))

    exam_qdd0 = sp.Matrix([(tau - m2 * g0 * sa * q2 * c1) / M11,
                           (F - m2 * g0 * sa * s1) / m2])
    claims.append(_claim(
        "eq-5", "eq. (5)", "qdd0 = ((tau - m2 g0 sin(alpha) q2 cos q1) / (I1 + I2 + m2 q2^2), "
        "(F - m2 g0 sin(alpha) sin q1) / m2)", dyn.qdd0, exam_qdd0,
        holds_finding="Holds: M is diagonal, so each joint acceleration from rest is its "
                      "net generalized force over its own inertia.",
        fails_finding="Does not hold: the derived joint acceleration from rest differs."))

    radial, tangential = sp.Matrix([c1, s1]), sp.Matrix([-s1, c1])
    exam_pdd0 = exam_qdd0[1] * radial + (q2 + d_c2) * exam_qdd0[0] * tangential
    claims.append(_claim(
        "eq-6", "eq. (6) (first line; the rest is garbled in the text)",
        "pdd0 = qdd2 (cos q1, sin q1) + (q2 + d_c2) qdd1 (-sin q1, cos q1) "
        "= R(q1) (qdd2, (q2 + d_c2) qdd1)", dyn.pdd0, exam_pdd0,
        holds_finding="Holds with qdd from eq. (5): a radial part driven by qdd2 and a "
                      "tangential part driven by qdd1, rotated by R(q1).",
        fails_finding="Does not hold: the derived end-effector acceleration differs."))

    exam_7 = (q2 + d_c2) ** 2 * exam_qdd0[0] ** 2 + exam_qdd0[1] ** 2
    claims.append(_claim(
        "eq-7", "eq. (7)", "||pdd0||^2 = (q2 + d_c2)^2 qdd1^2 + qdd2^2", dyn.pdd0_norm2,
        exam_7,
        holds_finding="Holds for every alpha (R(q1) preserves norms), with qdd from eq. (5).",
        fails_finding="Does not hold: the derived squared norm differs."))

    exam_8 = F**2 / m2**2 + (q2 + d_c2) ** 2 / M11**2 * tau**2
    general_gap = _difference(dyn.pdd0_norm2, exam_8)[0]
    claim8 = _claim(
        "eq-8", "eq. (8)", "at alpha = 0: ||pdd0||^2 = F^2/m2^2 + (q2 + d_c2)^2 tau^2 / "
        "(I1 + I2 + m2 q2^2)^2", dyn.pdd0_norm2.subs(alpha, 0), exam_8,
        holds_finding=("Holds at alpha = 0, the condition under which it is stated. It does "
                       "not hold on a tilted plane: for alpha > 0 gravity adds q1-dependent "
                       "terms (see the quantity pdd0_norm2)."
                       if general_gap != 0 else "Holds, even for alpha > 0."),
        fails_finding="Does not hold at alpha = 0: the derived squared norm differs.",
        extra={"general_alpha_minus_eq_8": general_gap})
    claims.append(claim8)

    # "the first [addend] is a radial contribution due to F ... the second the
    # tangential contribution due to tau": pdd0 in the link frame, R(q1)^T pdd0
    rotated = sp.Matrix([(dyn.pdd0.T * radial)[0], (dyn.pdd0.T * tangential)[0]])
    claims.append(_claim(
        "eq-8-addends", "text after eq. (8)",
        "at alpha = 0 the two addends of eq. (8) are a radial acceleration F/m2 and a "
        "tangential one (q2 + d_c2) tau / (I1 + I2 + m2 q2^2), each driven by one motor",
        rotated.subs(alpha, 0), sp.Matrix([F / m2, (q2 + d_c2) * tau / M11]),
        holds_finding="Holds at alpha = 0: in link axes pdd0 = (F/m2, (q2 + d_c2) tau/M11), "
                      "the radial part set by F alone and independent of q, the tangential "
                      "part by tau alone.",
        fails_finding="Does not hold: the radial and tangential components differ."))

    flat = dyn.pdd0_norm2.subs(alpha, 0)
    d1 = normal_form(sp.diff(flat, q1))
    d2 = normal_form(sp.diff(flat, q2))
    # on a tilted plane: d/dq1 at one exact point (nonzero there => not identically 0)
    point = {q1: sp.pi / 3, q2: sp.Rational(1, 10), alpha: sp.pi / 6, d_c2: sp.Rational(1, 4),
             I1: 1, I2: 1, m2: 1, g0: 10, tau: 1, F: 1}
    d1_tilted = float(sp.diff(dyn.pdd0_norm2, q1).subs(point))
    only_q2 = d1 == 0 and d2 != 0
    claims.append(Claim(
        "eq-8-q2-only", "text after eq. (8)",
        "||pdd0||^2 shows an actual dependence only on the prismatic variable q2",
        Verdict.HOLDS if only_q2 else Verdict.DOES_NOT_HOLD,
        method="symbolic partial derivatives of the derived squared norm",
        evidence={"d_dq1_alpha_0": d1, "d_dq2_alpha_0": d2,
                  "d_dq1_tilted_at_sample_point": d1_tilted,
                  "sample_point": {str(k): v for k, v in point.items()}},
        finding=("Holds at alpha = 0 (the setting of eq. (8)): d/dq1 = 0, d/dq2 != 0. "
                 "On a tilted plane (alpha > 0) the squared norm also depends on q1."
                 if only_q2 else "Does not hold: the derived squared norm depends on q1 "
                 "at alpha = 0, or not on q2.")))

    derived_min = minimiser_over_q2(flat)
    exam_min = -d_c2
    same = normal_form(derived_min - exam_min) == 0
    free_of = sorted(s.name for s in (m2, I1, I2) if s in derived_min.free_symbols)
    p_at_min = sp.Matrix(ee_position(q1, exam_min, d_c2)[:2, :]).applyfunc(normal_form)
    at_origin = p_at_min == sp.zeros(2, 1)
    # on a tilted plane the radial part of pdd0 does not depend on q2, so the
    # squared norm exceeds its value at -d_c2 by the tangential part squared
    tangential_part = normal_form((dyn.pdd0.T * tangential)[0])
    tilted_roots = sorted(sp.roots(sp.Poly(sp.fraction(tangential_part)[0], q2)),
                          key=sp.default_sort_key)
    holds = same and not free_of and at_origin
    claims.append(Claim(
        "q2-min", "text after eq. (8)",
        "the minimum of ||pdd0||^2 is at q2 = -d_c2 (arbitrary q1), where the end "
        "effector is at the origin; this value is independent of m2, I1 and I2",
        Verdict.HOLDS if holds else Verdict.DOES_NOT_HOLD,
        method="symbolic: the tau-term of eq. (8) is (q2 + d_c2)^2 tau^2 / M11^2 >= 0; "
               "its zero in q2 is derived (polynomial roots) and compared with -d_c2",
        evidence={"derived_minimiser": derived_min, "depends_on": free_of,
                  "ee_position_at_minimiser": p_at_min,
                  "tangential_component_of_pdd0": tangential_part,
                  "zeros_in_q2_general_alpha": tilted_roots},
        finding=("Holds at alpha = 0 with caveats: it needs tau != 0 (with tau = 0 the "
                 "squared norm is F^2/m2^2 for every q2, so every q2 is a minimiser), and "
                 "-d_c2 lies in the stroke [-L2, L2] because 0 <= d_c2 <= L2. On a tilted "
                 "plane q1 is no longer arbitrary, and for fixed q1 the squared norm "
                 "reaches the same minimum also where tau = m2 g0 sin(alpha) q2 cos q1."
                 if holds else "Does not hold: the derived minimiser differs from -d_c2 "
                 "or depends on m2, I1, I2.")))
    return claims


# ---------------------------------------------------------------------------
# figures and narrative


def make_figures(dyn, p) -> list:
    """The two figures of ||pdd0||^2 for the parameters ``p``."""
    from robocheck.analyses.rp.dynamics import numeric
    from robocheck.analyses.rp.figures import norm_along_q2, norm_over_configurations
    from robocheck.analyses.core.symbols import BY_NAME

    norm2 = numeric(dyn.pdd0_norm2)
    q2_min = float(dyn.q2_min.subs({BY_NAME[k]: p[k] for k in ("d_c2", "L2", "m2", "I1", "I2")}))
    return [norm_over_configurations(norm2, p), norm_along_q2(norm2, p, q2_min)]


def narrative(result: Result, p) -> list[Section]:
    checks = result.checks
    passed = sum(1 for c in checks if c.passed)
    cross = result.check("pinocchio-crosscheck").evidence
    energy = result.check("energy-balance").evidence
    worst = max(cross["worst_relative_residual"].values())
    holding = [c.id for c in result.claims if c.verdict is Verdict.HOLDS]
    failing = [c.id for c in result.claims if c.verdict is Verdict.DOES_NOT_HOLD]
    undecided = [c.id for c in result.claims if c.verdict is Verdict.UNDECIDED]
    return [
        Section("derivation", "Derivation", [
            "The model is derived by Lagrange from the kinematics: the position of link "
            "2's centre of mass q2 (cos q1, sin q1), the end effector d_c2 beyond it, and "
            "gravity g0 (0, -sin alpha, -cos alpha) in base coordinates for the plane "
            "tilted by alpha about x0. M is the Hessian of T in the joint velocities, the "
            "Christoffel symbols of M give the factorisation C, and g = (dU/dq)^T.",
            "The derivation is symbolic; the numeric parameters (m2 = "
            f"{p['m2']:g} kg, L2 = {p['L2']:g} m, d_c2 = {p['d_c2']:g} m, I1 = {p['I1']:g} "
            f"kg m^2, I2 = {p['I2']:.4g} kg m^2, alpha = {p['alpha']:.4g} rad) feed only "
            "the figures and the numeric checks."]),
        Section("verification", "Verification", [
            f"{passed} of {len(checks)} checks pass. A second derivation with Kane's "
            "method (sympy.physics.mechanics) agrees symbolically. Pinocchio agrees at "
            f"{cross['samples']} states and parameter sets (seed {cross['seed']}) with a "
            f"worst relative residual of {worst:.2g} (tolerance {cross['rtol']:g}).",
            "Along a motion integrated with scipy under time-varying inputs, the energy "
            f"balance holds to a relative {max(energy['integral'], energy['pointwise']):.2g} "
            f"(tolerance {energy['rtol']:g})."]),
        Section("findings", "Findings on the official solution", [
            f"Hold: {', '.join(holding) or 'none'}. "
            f"Do not hold: {', '.join(failing) or 'none'}."
            + (f" Undecided: {', '.join(undecided)}." if undecided else ""),
            "Eq. (8) and the statement that the squared norm depends only on q2 are made "
            "for alpha = 0 and hold there; on a tilted plane gravity adds q1-dependent "
            "terms. The minimiser q2 = -d_c2 needs tau != 0.",
            *[f"{c.id} ({c.source}): {c.finding}" for c in result.claims
              if c.verdict in (Verdict.DOES_NOT_HOLD, Verdict.UNDECIDED)]]),
    ]
