"""Everything the h-extrema analysis computes, into one :class:`StudyEvidence`.

The closed forms at the run's ratios, the symbolic identities and the
numeric counterparts the checks rest on, the exam's numerical example, and
the comparisons of the printed formulas with the derived ones
(:func:`analyses.core.compare.equivalent`).  No Check, Claim or prose here.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Any, Mapping

import numpy as np
import sympy as sp

from robocheck.analyses.core.compare import equivalent
from robocheck.analyses.core.symbols import F, I1, I2, L2, d_c2, m2, q1, q2, tau
from robocheck.analyses.h_extrema import EXAM, EXAM_RATIOS, H_GRID_RATIOS, TOL
from robocheck.analyses.h_extrema.quantities import KEYS
from robocheck.analyses.rp import h_kernels as K
from robocheck.analyses.rp.domain import exam_domain
from robocheck.analyses.rp.h_kernels import ROD

#: progress steps of a run
STEPS = 6


@dataclass(frozen=True)
class Numbers:
    """The closed forms at the run's parameters and ratios (numpy arrays over ratios)."""

    m: float
    ell: float
    d: float
    i2: float
    ratios: np.ndarray
    i1: np.ndarray
    q_max: np.ndarray
    q_plus: np.ndarray
    h_max: np.ndarray
    stroke_end: np.ndarray
    crossover: float
    h_radial: float
    h_tangential: np.ndarray
    is_rod: bool


@dataclass(frozen=True)
class StudyEvidence:
    """One run of h-extrema: every number and expression its Result reports."""

    params: Mapping[str, Any]
    numbers: Numbers
    values: dict       # the quantities, by key
    symbolic: dict     # check id -> what its symbolic identity produced
    numeric: dict      # check id -> what its numeric counterpart produced
    exam: dict         # the exam's numerical example and the printed formulas compared


def numbers(params) -> Numbers:
    """The closed forms of q2_max, h_max and the crossover at the run's ratios."""
    m, ell, d, i2 = params["m2"], params["L2"], params["d_c2"], params["I2"]
    ratios = np.asarray(params["ratios"], dtype=float)
    i1 = ratios * i2
    q_max = K.q2_max_values(i1, i2, m, d, ell)
    q_plus = K.q2_plus_values(i1, i2, m, d)
    h_max = K.h_values(q_max, i1, i2, m, d)
    return Numbers(
        m=m, ell=ell, d=d, i2=i2, ratios=ratios, i1=i1, q_max=q_max, q_plus=q_plus,
        h_max=h_max, stroke_end=q_plus >= ell,
        crossover=K.crossover_ratio_value(m, ell, d, i2),
        h_radial=params["Fmax"] ** 2 / m**2, h_tangential=params["Tmax"] ** 2 * h_max,
        is_rod=(math.isclose(d, ell / 2, rel_tol=1e-12)
                and math.isclose(i2, m * ell**2 / 12, rel_tol=1e-12)))


def compute(params, ctx) -> StudyEvidence:
    """The whole study; reports progress through ``ctx``."""
    ctx.progress("symbolic derivation", 0, STEPS)
    n = numbers(params)
    values = quantity_values(params, n)
    ctx.progress("symbolic checks", 1, STEPS)
    symbolic = symbolic_identities()
    ctx.progress("numeric checks (scipy, Pinocchio, grids)", 2, STEPS)
    numeric = numeric_counterparts(params, n)
    ctx.progress("claims of the official solution", 3, STEPS)
    exam = exam_evidence(n, params["seed"])
    return StudyEvidence(params=params, numbers=n, values=values, symbolic=symbolic,
                         numeric=numeric, exam=exam)


# ---------------------------------------------------------------------------
# the quantities


@lru_cache(maxsize=1)
def _symbolic_values() -> tuple:
    """The parameter-free quantities (cached: the symbolic work is the same every run)."""
    g = K.TangentialGain()
    limit_rod = g.q2_max_limit_I1_to_0_rod
    rel = sp.expand(sp.radsimp(sp.Rational(1, 12) / sp.simplify(limit_rod / L2) - 1))
    keys = ("h", "h_rod", "dh_dq2", "q2_min", "q2_max", "q2_max_rod", "h_max", "H",
            "second_root_margin", "crossover_ratio", "crossover_ratio_rod_inertia",
            "crossover_ratio_rod", "q2_max_limit_I1_to_0", "q2_max_limit_I1_to_0_rod",
            "exam_taylor_estimate", "q2_max_series_in_I1_rod", "h_dc2_zero",
            "q2_max_dc2_zero")
    out = {k: getattr(g, k) for k in keys}
    out["q2_plus_rod"] = g.q2_plus.subs(ROD)  # before q2_max_rod clips it to the stroke
    out["stationary_points"] = sp.ImmutableMatrix(g.stationary_points)
    out["exam_taylor_relative_error"] = rel
    return tuple(out.items())


def quantity_values(params, n: Numbers | None = None) -> dict:
    """The quantities by key: the cached symbolic ones and this run's numbers.

    A fresh dict on every call, with a fresh (mutable) Matrix of the
    stationary points, so a caller cannot corrupt the cache.
    """
    n = numbers(params) if n is None else n
    out = dict(_symbolic_values())
    out["stationary_points"] = sp.Matrix(out["stationary_points"])
    out["crossover_ratio_value"] = n.crossover
    out["q2_max_limit_I1_to_0_value"] = float(K.q2_max_values(0.0, n.i2, n.m, n.d, n.ell))
    return {k: out[k] for k in KEYS}


# ---------------------------------------------------------------------------
# symbolic identities (parameter-free, cached)


def _zero_or_simplified(expr):
    """``sp.simplify(expr)``, unless an exact normal form much cheaper to reach shows
    ``expr`` is 0 first: the expansion with ``sin(x)^2 = 1 - cos(x)^2``, over one common
    denominator (its numerator expanded), else cancelled.  The identities below are zero
    residuals, and ``simplify`` spends most of its time on rewrites (trigonometric,
    power, combinatorial) these never need: eq. (8)'s residual takes 0.9 s there, 0.02 s
    here; the one at h's interior maximum (square roots) 0.2 s cancelled, 0.07 s over
    the common denominator.  Exact either way: a residual that is not 0 is the one
    ``simplify`` returns.

    >>> _zero_or_simplified((q2 + 1) ** 2 - q2 ** 2 - 2 * q2 - 1), _zero_or_simplified(q2 / q2 + 1)
    (0, 2)
    >>> _zero_or_simplified(sp.sin(q1) ** 4 - sp.cos(q1) ** 4 + sp.cos(2 * q1))  # not rational
    0
    """
    e = sp.expand(expr)
    pythagoras = {sp.sin(s.args[0]) ** 2: 1 - sp.cos(s.args[0]) ** 2 for s in e.atoms(sp.sin)}
    if pythagoras:
        e = sp.expand(e.subs(pythagoras))
    if sp.expand(sp.numer(sp.together(e))) == 0 or sp.cancel(e) == 0:
        return sp.S.Zero
    return sp.simplify(expr)


@lru_cache(maxsize=1)
def _symbolic_identities() -> tuple:
    g = K.TangentialGain()
    out = {}
    # eq. (8) from the dynamics: pdd0 = J(q) M(q)^-1 (tau, F) at rest
    M = sp.diag(g.inertia_seen_by_motor1, m2)
    p = (q2 + d_c2) * sp.Matrix([sp.cos(q1), sp.sin(q1)])
    J = p.jacobian(sp.Matrix([q1, q2]))
    acc = J * M.inv() * sp.Matrix([tau, F])
    out["eq8-symbolic"] = {
        "residual": _zero_or_simplified((acc.T * acc)[0] - (F**2 / m2**2 + tau**2 * g.h))}
    out["derivative-factorisation"] = {"residual": _zero_or_simplified(sp.diff(g.h, q2) - g.dh_dq2)}
    solved = sp.solve(sp.numer(sp.together(sp.diff(g.h, q2))), q2)
    expected = list(g.stationary_points)
    out["stationary-points"] = {
        "solved": solved, "expected": expected,
        "matched": all(any(_zero_or_simplified(e - s) == 0 for s in solved) for e in expected)}
    out["h-at-interior-max"] = {
        "residual": _zero_or_simplified(g.h.subs(q2, g.q2_plus) - g.h_at_interior_max)}
    out["crossover-exact"] = _crossover_identity(g)
    out["second-root-symbolic"] = _second_root_identity(g)
    h_at_min = sp.simplify(g.h.subs(q2, g.q2_min))
    out["q2-min-symbolic"] = {"h_at_q2_min": h_at_min,
                              "free_symbols": sorted(s.name for s in g.q2_min.free_symbols),
                              "h_nonnegative": bool(g.h.is_nonnegative)}
    out["limit-I1-to-0-symbolic"] = _limit_identity(g)
    out["dc2-zero-symbolic"] = _tip_identity(g)
    return tuple(out.items())


def symbolic_identities() -> dict:
    """Check id -> the residuals and solutions of its symbolic identity (fresh dicts)."""
    return {k: dict(v) for k, v in _symbolic_identities()}


def _crossover_identity(g) -> dict:
    # q2_plus <= L2  <=>  I1 + I2 <= m2 L2 (L2 + 2 d_c2): both sides of
    # sqrt(d^2 + A/m) <= L2 + d are >= 0, so squaring keeps the order
    dn = sp.Symbol("d_c2", nonnegative=True)  # local: 0 <= d_c2 for the proofs
    lhs = sp.expand(((L2 + d_c2) ** 2 - g.root_offset**2) * m2)
    rhs = sp.expand(m2 * L2 * (L2 + 2 * d_c2) - (I1 + I2))
    at_ratio = g.root_offset.subs(I1, g.crossover_ratio * I2).subs(d_c2, dn)
    rad = sp.factor(sp.expand(at_ratio**2))
    return {"difference": _zero_or_simplified(lhs - rhs),
            "at_crossover": _zero_or_simplified(-dn + sp.sqrt(rad) - L2),
            "crossover_ratio_rod": g.crossover_ratio_rod}


def _second_root_identity(g) -> dict:
    # the second root: q2_minus < -L2  <=>  sqrt(d^2 + A/m) > L2 - d  (L2 - d >= 0)
    margin_rod = sp.expand((g.root_offset**2 - (L2 - d_c2) ** 2).subs(ROD))
    margin_gen = sp.expand((g.root_offset**2 - (L2 - d_c2) ** 2) * m2)
    return {"margin_rod": margin_rod, "margin_general_times_m2": margin_gen,
            "general_matches": _zero_or_simplified(margin_gen - g.second_root_margin) == 0}


def _limit_identity(g) -> dict:
    lim = sp.limit(g.q2_plus.subs(ROD), I1, 0)
    target = L2 * (1 / sp.sqrt(3) - sp.Rational(1, 2))
    lim_gen = sp.limit(g.q2_plus, I1, 0)
    # the reported quantity against the hand-derived target, not against itself
    ok = (_zero_or_simplified(lim - target) == 0
          and _zero_or_simplified(g.q2_max_limit_I1_to_0_rod - target) == 0
          and _zero_or_simplified(lim_gen - g.q2_plus.subs(I1, 0)) == 0)
    return {"limit_rod": lim, "limit_general": lim_gen, "matches": ok}


def _tip_identity(g) -> dict:
    h0 = g.h_dc2_zero
    sym = _zero_or_simplified(h0.subs(q2, -q2) - h0)
    stat0 = sp.solve(sp.numer(sp.together(sp.diff(h0, q2))), q2)
    want0 = [sp.Integer(0), sp.sqrt((I1 + I2) / m2), -sp.sqrt((I1 + I2) / m2)]
    matched = len(stat0) == 3 and all(any(_zero_or_simplified(w - s) == 0 for s in stat0)
                                      for w in want0)
    return {"symmetry_residual": sym, "stationary_points": stat0, "matched": matched}


# ---------------------------------------------------------------------------
# numeric counterparts


def numeric_counterparts(params, n: Numbers) -> dict:
    """Check id -> what the numeric maximisations, grids and Pinocchio gave."""
    tol = TOL
    out = {}
    num = [K.scipy_maximum(i1, n.i2, n.m, n.d, n.ell) for i1 in n.i1]
    qn = np.array([x[0] for x in num])
    hn = np.array([x[1] for x in num])
    out["closed-form-vs-scipy-ratios"] = {
        "cmp": K.compare_maxima(n.q_max, n.h_max, qn, hn, n.ell, n.d, tol=tol), "qn": qn}
    samples, seed = params["samples"], params["seed"]
    rs = K.random_parameter_sets(samples, seed)
    out["closed-form-vs-scipy-random"] = _random_sets(rs, samples, tol)
    out["second-root-sampled"] = _second_root_sampled(rs, n)
    out["q2-min-numeric"] = _minimum_numeric(rs, n)
    out["H-vs-brute-force"] = _brute_force_H(params, n)
    out["eq8-pinocchio"] = {"max_relative_error": _eq8_pinocchio(params, n)}
    out["crossover-numeric"] = _crossover_numeric(n, tol)
    i2r = n.m * n.ell**2 / 12
    out["limit-I1-to-0-numeric"] = {
        "numeric": K.scipy_maximum(1e-12 * i2r, i2r, n.m, n.ell / 2, n.ell)[0],
        "closed_form_limit": n.ell * (1 / math.sqrt(3) - 0.5), "L2_over_12": n.ell / 12}
    out["dc2-zero-numeric"] = _tip_numeric(n)
    return out


def _random_sets(rs, samples, tol) -> dict:
    args = [rs[k] for k in ("I1", "I2", "m2", "d_c2", "L2")]
    qc = K.q2_max_values(*args)
    hc = K.h_values(qc, *args[:4])
    num = [K.scipy_maximum(*(a[i] for a in args)) for i in range(samples)]
    cmp = K.compare_maxima(qc, hc, [x[0] for x in num], [x[1] for x in num],
                           rs["L2"], rs["d_c2"], tol=tol)
    qg, hg = K.grid_maximum(*args)
    cmpg = K.compare_maxima(qc, hc, qg, hg, rs["L2"], rs["d_c2"], tol=tol)
    return {"cmp": cmp, "cmp_grid": cmpg,
            "stroke_end_cases": int((K.q2_plus_values(*args[:4]) >= rs["L2"]).sum())}


def _second_root_sampled(rs, n: Numbers) -> dict:
    # the second root, sampled: the derived condition predicts when it is below -L2
    q_minus = -rs["d_c2"] - np.sqrt(rs["d_c2"] ** 2 + (rs["I1"] + rs["I2"]) / rs["m2"])
    rod_l = rs["L2"]
    rod_i2 = rs["m2"] * rod_l**2 / 12
    rod_minus = -rod_l / 2 - np.sqrt(rod_l**2 / 4 + (rs["ratio"] * rod_i2 + rod_i2) / rs["m2"])
    own = -n.d - np.sqrt(n.d**2 + (n.i1 + n.i2) / n.m)
    return {"below": q_minus < -rs["L2"],
            "predicted": rs["I1"] + rs["I2"] > rs["m2"] * rs["L2"] * (rs["L2"] - 2 * rs["d_c2"]),
            "rod_inside": rod_minus >= -rod_l, "own_below": own < -n.ell}


def _minimum_numeric(rs, n: Numbers) -> dict:
    # q2_min = -d_c2 whatever I1, I2, m2
    args = [rs[k] for k in ("I1", "I2", "m2", "d_c2", "L2")]
    qmin, hmin = K.grid_minimum(*args)
    qmin_own, _ = K.grid_minimum(n.i1, n.i2, n.m, n.d, n.ell)
    return {"err": np.abs(qmin + rs["d_c2"]) / rs["L2"],
            "err_own": np.abs(qmin_own + n.d) / n.ell, "h_min": hmin}


def _brute_force_H(params, n: Numbers) -> dict:
    # H against brute force over q2, q1, tau and F, from the dynamics (not via h)
    H = n.h_radial + n.h_tangential
    pick = np.unique(np.linspace(0, len(n.ratios) - 1,
                                 min(len(n.ratios), H_GRID_RATIOS)).round().astype(int))
    brute = np.array([K.brute_force_H(n.i1[k], n.i2, n.m, n.d, n.ell, params["Tmax"],
                                      params["Fmax"]) for k in pick])
    return {"pick": pick, "gap": (H[pick] - brute) / H[pick]}


def _eq8_pinocchio(params, n: Numbers) -> float:
    """Worst relative gap of eq. (8) against Pinocchio at seeded random states."""
    from robocheck.analyses.rp.pinocchio_check import build_model

    rng = np.random.default_rng(params["seed"])
    worst = 0.0
    for k in range(min(len(n.ratios), 3)):
        robot = build_model(I1=n.i1[k], I2=n.i2, m2=n.m, d_c2=n.d, g0=9.81, alpha=0.0)
        for _ in range(8):
            q1v, q2v = rng.uniform(-math.pi, math.pi), rng.uniform(-n.ell, n.ell)
            tv, fv = rng.uniform(-1, 1) * params["Tmax"], rng.uniform(-1, 1) * params["Fmax"]
            ref = K.accel_norm_sq_pinocchio(robot, q1v, q2v, tv, fv)
            via_h = fv**2 / n.m**2 + tv**2 * float(K.h_values(q2v, n.i1[k], n.i2, n.m, n.d))
            worst = max(worst, abs(ref - via_h) / max(ref, 1e-300))
    return worst


def _crossover_numeric(n: Numbers, tol: float) -> dict:
    # crossover: the regime flips there
    if n.crossover > 0:
        r = n.crossover * np.array([1 - 1e-6, 1 + 1e-6])
        qn2 = np.array([K.scipy_maximum(x * n.i2, n.i2, n.m, n.d, n.ell)[0] for x in r])
        # with d_c2 = 0 the maxima +-q* tie, so compare |q|
        below_end = (n.ell - (np.abs(qn2) if n.d == 0 else qn2)) / n.ell
        return {"ok": below_end[0] > 1e-9 and below_end[1] <= 1e-9,
                "evidence": {"crossover_ratio": n.crossover,
                             "numeric_q2_max_just_below": float(qn2[0]),
                             "numeric_q2_max_just_above": float(qn2[1])}}
    qn2 = K.scipy_maximum(1e-9 * n.i2, n.i2, n.m, n.d, n.ell)[0]
    return {"ok": abs(abs(qn2) - n.ell) <= tol * n.ell,
            "evidence": {"crossover_ratio": n.crossover, "numeric_q2_max_at_tiny_ratio": qn2}}


def _tip_numeric(n: Numbers) -> dict:
    # d_c2 = 0: maxima at +-q*, clipped to +-L2
    qs = np.minimum(np.sqrt((n.i1 + n.i2) / n.m), n.ell)
    errs = []
    for i1, qstar in zip(n.i1, qs):
        qn0, hn0 = K.scipy_maximum(i1, n.i2, n.m, 0.0, n.ell)
        h_mirror = float(K.h_values(-qn0, i1, n.i2, n.m, 0.0))
        errs.append(max(abs(abs(qn0) - qstar) / n.ell, abs(h_mirror - hn0) / hn0))
    return {"errors": errs, "q_star": qs}


# ---------------------------------------------------------------------------
# the exam's numerical example and printed formulas


def exam_numbers():
    """q2_max at the exam's numerical example (independent of this run's params)."""
    r = np.asarray(EXAM_RATIOS)
    e = EXAM
    q = K.q2_max_values(r * e["I2"], e["I2"], e["m2"], e["d_c2"], e["L2"])
    qp = K.q2_plus_values(r * e["I2"], e["I2"], e["m2"], e["d_c2"])
    return r, q, qp >= e["L2"]


def printed(*ids: str):
    """The exam pack's statements ``ids``, as printed (the pack in use)."""
    from robocheck.analyses.exams import stated

    return tuple(stated("h-extrema", ids).values())


def printed_dh_lines():
    """The two printed lines of dh/dq2 for the rod (the pack's dh-line1, dh-line2)."""
    return printed("dh-line1", "dh-line2")


def uniform_rod() -> dict:
    """``d_c2`` and ``I2`` of a uniform thin rod of mass m2 and length L2, by integration
    along the rod (s from the joint-side end, density m2/L2): the centre of mass, the tip
    beyond it (the end effector), and the inertia about the centre of mass.

    >>> uniform_rod() == {d_c2: L2 / 2, I2: m2 * L2**2 / 12}
    True
    """
    s = sp.Symbol("s", nonnegative=True)
    density = m2 / L2
    com = sp.integrate(s * density, (s, 0, L2)) / m2
    return {d_c2: sp.simplify(L2 - com),
            I2: sp.simplify(sp.integrate(density * (s - com) ** 2, (s, 0, L2)))}


def printed_h():
    """The exam's two forms of h(q2): the general one and the one for the rod (the pack's
    h-general, h-rod)."""
    return printed("h-general", "h-rod")


def h_rod_evidence(seed: int) -> dict:
    """The printed h against the tau^2 coefficient of the derived ||pdd0||^2 at alpha = 0
    (Lagrange model), generally and with the rod's d_c2, I2 obtained by integration."""
    from robocheck.analyses.core.symbols import alpha
    from robocheck.analyses.rp.dynamics import lagrange_model

    flat = lagrange_model().pdd0_norm2.subs(alpha, 0)
    derived = sp.diff(flat, tau, 2) / 2
    rod = uniform_rod()
    general, printed_rod = printed_h()
    return {"derived_h": sp.factor(derived), "rod_from_integrals": rod,
            "rod_matches_substitution": rod == ROD,
            "general": equivalent(derived, general, exam_domain(), seed=seed),
            "rod": equivalent(derived.subs(rod), printed_rod, exam_domain(), seed=seed)}


def exam_evidence(n: Numbers, seed: int) -> dict:
    """The exam's numbers, and the printed formulas against the derived ones."""
    g = K.TangentialGain()
    rx, qx, endx = exam_numbers()
    (printed_q2max,) = printed("q2max-formula")
    line1, line2 = printed_dh_lines()
    true_dh = sp.diff(g.h_rod, q2)
    return {
        "ratios": rx, "q2_max": qx, "stroke_end": endx,
        "crossover_ratio_rod": int(g.crossover_ratio_rod),
        "q2max_formula": equivalent(printed_q2max, g.q2_plus.subs(ROD), exam_domain(), seed=seed),
        "q2_plus": g.q2_plus, "q2_min": g.q2_min,
        "margin_rod": sp.expand((g.root_offset**2 - (L2 - d_c2) ** 2).subs(ROD)),
        "second_root_condition": g.second_root_condition,
        "own_second_root_below": bool((-n.d - np.sqrt(n.d**2 + (n.i1 + n.i2) / n.m)
                                       < -n.ell).all()),
        "crossover_ratio": g.crossover_ratio,
        "limit_over_L2": float(sp.simplify(g.q2_max_limit_I1_to_0_rod / L2)),
        "estimate_over_L2": float(sp.simplify(g.exam_taylor_estimate / L2)),
        "limit_rod": g.q2_max_limit_I1_to_0_rod, "taylor_estimate": g.exam_taylor_estimate,
        "series_rod": g.q2_max_series_in_I1_rod, "q2_max_dc2_zero": g.q2_max_dc2_zero,
        "q2_plus_positive": bool(sp.expand(g.root_offset**2 - d_c2**2).is_positive),
        "dh_line1": equivalent(line1, true_dh, exam_domain(), seed=seed),
        "dh_line2_over_dh": sp.simplify(line2 / true_dh), "H": g.H,
        "h_rod": h_rod_evidence(seed),
    }
