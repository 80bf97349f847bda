"""Tests of analyses.h_kernels: closed forms against the exam, hand derivations,
scipy, Pinocchio and sympy computations written here, never against the code
under test itself."""

import math

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import minimize_scalar

from robocheck.analyses.rp import h_kernels as K
from robocheck.analyses.core.symbols import F, I1, I2, L2, d_c2, m2, q1, q2, tau

# the exam's numerical example: uniform rod, m2 = 1 kg, L2 = 0.5 m
M, L = 1.0, 0.5
D, J2 = L / 2, M * L**2 / 12


def reference_max(i1, i2, m, d, ell, points=20001):
    """Independent maximiser: brute grid, then scipy bounded search around the best point."""
    q = np.linspace(-ell, ell, points)
    h = ((q + d) / (i1 + i2 + m * q**2)) ** 2
    k = int(np.argmax(h))
    step = q[1] - q[0]
    a, b = max(q[k] - step, -ell), min(q[k] + step, ell)
    f = lambda x: -((x + d) / (i1 + i2 + m * x**2)) ** 2  # noqa: E731
    res = minimize_scalar(f, bounds=(a, b), method="bounded", options={"xatol": 1e-14})
    best = max([(res.x, -res.fun), (a, -f(a)), (b, -f(b))], key=lambda t: t[1])
    return float(best[0]), float(best[1])


# -- the exam's numbers ------------------------------------------------------


def test_ratio_50_is_at_stroke_end_as_the_exam_says():
    assert float(K.q2_max_values(50 * J2, J2, M, D, L)) == L


def test_ratio_001_is_near_004_as_the_exam_says():
    q = float(K.q2_max_values(0.01 * J2, J2, M, D, L))
    assert abs(q - 0.04) < 0.0015  # "about L2/12 = 0.04 m"
    # exam's formula, typed from the text: -L2/2 + sqrt((L2/2)^2 + I1/m2 + L2^2/12)
    assert q == pytest.approx(-L / 2 + math.sqrt((L / 2) ** 2 + 0.01 * J2 / M + L**2 / 12),
                              rel=1e-14)


def test_ratio_20_by_hand():
    # I1 + I2 = 21 L^2/12 = 0.4375; q+ = -0.25 + sqrt(0.0625 + 0.4375) = -0.25 + sqrt(0.5)
    assert float(K.q2_max_values(20 * J2, J2, M, D, L)) == pytest.approx(
        -0.25 + math.sqrt(0.5), rel=1e-14)


def test_crossover_is_23_for_the_rod_by_hand():
    # q+ = L  <=>  d^2 + (I1 + I2)/m = (L + d)^2  <=>  (1 + r) L^2/12 = L^2 + L^2  <=>  r = 23
    assert K.crossover_ratio_value(M, L, D, J2) == pytest.approx(23.0, rel=1e-14)
    assert float(K.q2_plus_values(23 * J2, J2, M, D)) == pytest.approx(L, rel=1e-14)
    assert float(K.q2_max_values(22.9 * J2, J2, M, D, L)) < L
    # for any rod, whatever m2 and L2
    for m, ell in [(3.0, 2.0), (0.2, 0.1)]:
        assert K.crossover_ratio_value(m, ell, ell / 2, m * ell**2 / 12) == pytest.approx(23.0)


@pytest.mark.parametrize("ratio", [50, 20, 10, 1, 0.1, 0.01])
def test_exam_ratios_against_scipy(ratio):
    i1 = ratio * J2
    q_ref, h_ref = reference_max(i1, J2, M, D, L)
    assert float(K.q2_max_values(i1, J2, M, D, L)) == pytest.approx(q_ref, abs=1e-6 * L)
    assert float(K.h_max_values(i1, J2, M, D, L)) == pytest.approx(h_ref, rel=1e-9)


def test_h_values_against_hand_value():
    # q2 = L: ((0.5 + 0.25)/(I1 + 1/48 + 0.25))^2 with I1 = 0
    assert float(K.h_values(0.5, 0.0, J2, M, D)) == pytest.approx((0.75 / (1 / 48 + 0.25)) ** 2)


# -- property test: closed form against an independent grid ------------------


@settings(max_examples=60, deadline=None)
@given(m=st.floats(0.05, 20), ell=st.floats(0.05, 3), frac=st.floats(0.0, 1.0),
       c=st.floats(1e-3, 1.0), log_ratio=st.floats(-3, 3))
def test_closed_form_matches_grid_for_random_parameters(m, ell, frac, c, log_ratio):
    d, i2 = frac * ell, c * m * ell**2
    i1 = 10**log_ratio * i2
    q = np.linspace(-ell, ell, 40001)
    h = ((q + d) / (i1 + i2 + m * q**2)) ** 2
    h_cf = float(K.h_max_values(i1, i2, m, d, ell))
    q_cf = float(K.q2_max_values(i1, i2, m, d, ell))
    # no grid point beats the closed-form maximum, and the grid gets close to it
    assert h.max() <= h_cf * (1 + 1e-12)
    assert h.max() >= h_cf * (1 - 1e-4)
    assert -ell <= q_cf <= ell
    if frac > 1e-3:  # away from the symmetric tie the maximiser is unique
        assert abs(q[np.argmax(h)] - q_cf) <= 2e-2 * ell


# -- comparisons must be able to fail ----------------------------------------


def test_compare_maxima_rejects_perturbed_closed_form():
    p = K.random_parameter_sets(200, seed=3)
    args = [p[k] for k in ("I1", "I2", "m2", "d_c2", "L2")]
    qn, hn = K.grid_maximum(*args)
    good = K.q2_max_values(*args)
    assert K.compare_maxima(good, K.h_values(good, *args[:4]), qn, hn, p["L2"],
                            p["d_c2"])["ok"].all()
    shifted = good - 1e-5 * p["L2"]  # a tiny error in the closed form
    r = K.compare_maxima(shifted, K.h_values(shifted, *args[:4]), qn, hn, p["L2"], p["d_c2"])
    assert not r["ok"].any()
    # a plausible wrong formula: forgetting I2 in the quadratic factor
    wrong = np.minimum(-p["d_c2"] + np.sqrt(p["d_c2"] ** 2 + p["I1"] / p["m2"]), p["L2"])
    r = K.compare_maxima(wrong, K.h_values(wrong, *args[:4]), qn, hn, p["L2"], p["d_c2"])
    assert not r["ok"].all()


def test_exam_taylor_value_fails_the_comparison():
    i1 = 0.01 * J2
    q_ref, h_ref = reference_max(i1, J2, M, D, L)
    r = K.compare_maxima(L / 12, K.h_values(L / 12, i1, J2, M, D), q_ref, h_ref, L, D)
    assert not r["ok"][0]


def test_compare_maxima_accepts_mirror_maximum_only_when_dc2_is_zero():
    assert K.compare_maxima(0.2, 1.0, -0.2, 1.0, 0.5, 0.0)["ok"][0]
    assert not K.compare_maxima(0.2, 1.0, -0.2, 1.0, 0.5, 0.01)["ok"][0]


# -- numeric maximisers ------------------------------------------------------


def test_grid_and_scipy_maximum_against_reference():
    p = K.random_parameter_sets(40, seed=11)
    qg, hg = K.grid_maximum(p["I1"], p["I2"], p["m2"], p["d_c2"], p["L2"])
    for i in range(40):
        args = (p["I1"][i], p["I2"][i], p["m2"][i], p["d_c2"][i], p["L2"][i])
        q_ref, h_ref = reference_max(*args)
        qs, hs = K.scipy_maximum(*args)
        assert hg[i] == pytest.approx(h_ref, rel=1e-9)
        assert hs == pytest.approx(h_ref, rel=1e-9)
        assert qs == pytest.approx(q_ref, abs=1e-6 * args[-1])


def test_grid_maximum_finds_both_sides_when_dc2_is_zero():
    q, h = K.grid_maximum(0.01, 0.01, 1.0, 0.0, 0.5)
    assert abs(abs(q[0]) - math.sqrt(0.02)) < 1e-7


def test_grid_minimum_is_at_minus_dc2():
    d = np.array([0.0, 0.1, 0.3, 0.5])
    q, h = K.grid_minimum(0.2, 0.03, 2.0, d, 0.5)
    assert np.allclose(q, -d, atol=1e-9)
    assert (h < 1e-15).all()


def test_sweep_flags_match_the_crossover():
    r = np.logspace(-3, 3, 2001)
    out = K.sweep(r, M, L, D, J2)
    assert out["passed"]
    assert np.array_equal(out["stroke_end"], r >= 23)
    assert out["max_position_error"] < 1e-6


def test_random_parameter_sets_are_reproducible():
    a, b = K.random_parameter_sets(5, seed=7), K.random_parameter_sets(5, seed=7)
    assert all(np.array_equal(a[k], b[k]) for k in a)
    assert not np.array_equal(a["m2"], K.random_parameter_sets(5, seed=8)["m2"])


# -- eq. (8): dynamics against Pinocchio -------------------------------------


def test_accel_norm_sq_matches_pinocchio_and_h():
    from robocheck.analyses.rp.pinocchio_check import build_model

    rng = np.random.default_rng(5)
    for i1, i2, m, d in [(0.3, 0.02, 1.0, 0.25), (0.01, 0.2, 2.5, 0.0), (2.0, 0.1, 0.4, 0.7)]:
        robot = build_model(I1=i1, I2=i2, m2=m, d_c2=d, g0=9.81, alpha=0.0)
        for _ in range(5):
            a, b = rng.uniform(-3, 3), rng.uniform(-0.8, 0.8)
            t, f = rng.uniform(-2, 2), rng.uniform(-2, 2)
            ref = K.accel_norm_sq_pinocchio(robot, a, b, t, f)
            assert float(K.accel_norm_sq(a, b, t, f, i1, i2, m, d)) == pytest.approx(ref, rel=1e-10)
            assert f**2 / m**2 + t**2 * float(K.h_values(b, i1, i2, m, d)) == pytest.approx(
                ref, rel=1e-10)


# -- symbolic ----------------------------------------------------------------


@pytest.fixture(scope="module")
def g():
    return K.TangentialGain()


def test_h_rod_matches_the_exam_text(g):
    exam = ((q2 + L2 / 2) / (I1 + m2 * (L2**2 / 12 + q2**2))) ** 2
    assert sp.simplify(g.h_rod - exam) == 0


def test_derivative_and_stationary_points(g):
    assert sp.simplify(sp.diff(g.h, q2) - g.dh_dq2) == 0
    for s in g.stationary_points:
        assert sp.simplify(sp.diff(g.h, q2).subs(q2, s)) == 0
    # the exam's quadratic factor for the rod: m2 q2^2 + m2 L2 q2 - (I1 + m2 L2^2/12)
    exam_quad = m2 * q2**2 + m2 * L2 * q2 - (I1 + m2 * L2**2 / 12)
    assert sp.simplify(g.quadratic_factor.subs(K.ROD) + exam_quad) == 0


def test_q2_max_piecewise_agrees_with_numbers(g):
    expr = g.q2_max
    for ratio in (50, 20, 0.01):
        val = float(expr.subs({I1: ratio * J2, I2: J2, m2: M, d_c2: D, L2: L}))
        assert val == pytest.approx(reference_max(ratio * J2, J2, M, D, L)[0], abs=1e-6)


def test_h_max_and_H(g):
    from robocheck.analyses.core.symbols import Fmax, Tmax

    vals = {I1: 0.1, I2: J2, m2: M, d_c2: D, L2: L, Tmax: 2.0, Fmax: 3.0}
    h_ref = reference_max(0.1, J2, M, D, L)[1]
    assert float(g.h_max.subs(vals)) == pytest.approx(h_ref, rel=1e-9)
    assert float(g.H.subs(vals)) == pytest.approx(9.0 + 4.0 * h_ref, rel=1e-9)


def test_crossover_expressions(g):
    assert g.crossover_ratio_rod == 23
    assert sp.simplify(g.crossover_ratio_rod_inertia - (11 + 24 * d_c2 / L2)) == 0


def test_limit_and_exam_taylor(g):
    exam = -L2 / 2 + sp.sqrt((L2 / 2) ** 2 + I1 / m2 + L2**2 / 12)
    assert sp.simplify(g.q2_max_limit_I1_to_0_rod - sp.limit(exam, I1, 0)) == 0
    assert float(g.q2_max_limit_I1_to_0_rod.subs(L2, 1)) == pytest.approx(
        1 / math.sqrt(3) - 0.5)
    # sqrt(a^2 + e) ~ a + e/(2a), a = L2/2, e = L2^2/12: L2/12
    assert sp.simplify(g.exam_taylor_estimate - L2 / 12) == 0


def test_second_root_condition_sampled(g):
    rng = np.random.default_rng(2)
    for _ in range(200):
        m, ell = rng.uniform(0.1, 5), rng.uniform(0.1, 2)
        d, i2, i1 = rng.uniform(0, ell), rng.uniform(0.001, 1), rng.uniform(0.0, 1)
        root = -d - math.sqrt(d * d + (i1 + i2) / m)
        cond = bool(g.second_root_condition.subs({I1: i1, I2: i2, m2: m, L2: ell, d_c2: d}))
        assert (root < -ell) == cond


def test_expressions_are_over_documented_symbols(g):
    from robocheck.analyses.core.symbols import BY_NAME

    for expr in (g.h, g.dh_dq2, g.q2_max, g.H, g.crossover_ratio, g.q2_max_limit_I1_to_0):
        assert {s.name for s in expr.free_symbols} <= set(BY_NAME)


def test_eq8_symbolic_independent():
    # independent: the Lagrangian M(q) of eq. (3), p of the text, at rest pdd = J qdd
    Mq = sp.diag(I1 + I2 + m2 * q2**2, m2)
    p = (q2 + d_c2) * sp.Matrix([sp.cos(q1), sp.sin(q1)])
    acc = p.jacobian([q1, q2]) * Mq.LUsolve(sp.Matrix([tau, F]))
    assert sp.simplify(acc.dot(acc) - F**2 / m2**2 - tau**2 * K.TangentialGain().h) == 0
