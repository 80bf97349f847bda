"""The expression comparator (analyses/core/compare.py): its three layers, the
domain, shapes, Piecewise/Min, determinism and the budget."""

import json

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from robocheck.analyses.core.compare import (Domain, Outcome, equivalent, log_uniform,
                                             trig_normal_form)
from robocheck.analyses.core.result import plain
from robocheck.analyses.core.symbols import L2, d_c2, m2, q1, q2
from robocheck.analyses.rp.domain import EXAM_DOMAIN

x, y = sp.symbols("x y", real=True)
BOX = Domain({x: (-2, 2), y: (-2, 2)})


# -- expressions for the property tests ------------------------------------------------

leaves = st.sampled_from([x, y, sp.Integer(2), sp.Rational(1, 3), sp.Integer(-1)])


def _extend(children):
    return st.one_of(
        st.tuples(children, children).map(lambda t: t[0] + t[1]),
        st.tuples(children, children).map(lambda t: t[0] * t[1]),
        children.map(sp.sin), children.map(sp.cos), children.map(lambda e: e**2))


expressions = st.recursive(leaves, _extend, max_leaves=6)


@settings(max_examples=40, deadline=None)
@given(expressions)
def test_an_expression_equals_itself(e):
    ev = equivalent(e, e, BOX)
    assert ev.verdict is Outcome.EQUAL and ev.layer == "structural" and ev.equivalent


@settings(max_examples=40, deadline=None)
@given(expressions)
def test_a_tiny_perturbation_is_caught(e):
    # relative size >= 2e-6 wherever e is finite, and never 0
    ev = equivalent(e, e + sp.Rational(1, 10**6) * (1 + e**2), BOX, seed=5)
    assert ev.verdict is Outcome.NOT_EQUIVALENT and ev.layer == "numeric"
    cx = ev.counterexample
    assert abs(cx["a"] - cx["b"]) > 1e-9 * max(abs(cx["a"]), abs(cx["b"]))
    assert -2 <= cx["point"].get("x", 0) <= 2 and -2 <= cx["point"].get("y", 0) <= 2


@settings(max_examples=30, deadline=None)
@given(expressions, expressions)
def test_the_square_of_a_sum_is_proved(e1, e2):
    ev = equivalent((e1 + e2) ** 2, e1**2 + 2 * e1 * e2 + e2**2, BOX)
    assert ev.equivalent is True, ev


# -- the three layers ------------------------------------------------------------------


@pytest.mark.parametrize("a, b", [
    (sp.sin(x) ** 2 + sp.cos(x) ** 2, 1),
    (sp.sin(x) ** 4 - sp.cos(x) ** 4, sp.sin(x) ** 2 - sp.cos(x) ** 2),
    (sp.sin(x) ** 2 * sp.cos(y) ** 2 + sp.cos(x) ** 2 * sp.cos(y) ** 2, 1 - sp.sin(y) ** 2),
    (sp.sin(x) ** 2 / (1 - sp.cos(x) ** 2), 1),
    (sp.sin(2 * x), 2 * sp.sin(x) * sp.cos(x)),      # needs simplify
    (sp.tan(x) * sp.cos(x), sp.sin(x)),
])
def test_trig_identities_are_proved(a, b):
    ev = equivalent(a, b, BOX)
    assert ev.verdict is Outcome.PROVED and ev.layer == "symbolic", ev
    assert ev.points_tested > 0 and ev.residual == 0


def test_a_false_identity_true_at_the_special_points_is_caught():
    # zero at x = -1, 0, 1 (and sin(pi x) at every integer): a spot check there would pass
    for a, b in ((x * (x - 1) * (x + 1), 0), (sp.sin(sp.pi * x), 0)):
        assert all(a.subs(x, v) == 0 for v in (-1, 0, 1))
        ev = equivalent(a, b, BOX, seed=0)
        assert ev.verdict is Outcome.NOT_EQUIVALENT
        assert ev.counterexample["point"]["x"] not in (-1.0, 0.0, 1.0)


def test_trig_normal_form_is_zero_exactly_for_identities():
    assert trig_normal_form(sp.sin(q1) ** 3 + sp.sin(q1) * sp.cos(q1) ** 2 - sp.sin(q1)) == 0
    assert trig_normal_form(sp.sin(q1) ** 2 - sp.cos(q1) ** 2) != 0


def test_numeric_only_when_the_budget_is_zero():
    ev = equivalent(sp.sin(x) ** 2 + sp.cos(x) ** 2, 1, BOX, budget=0)
    assert ev.verdict is Outcome.NUMERIC_ONLY and ev.equivalent is None
    assert ev.points_tested == 32 and "budget" in ev.reason


def test_hard_limit_runs_the_proof_in_a_child_process():
    ev = equivalent(sp.sin(2 * x), 2 * sp.sin(x) * sp.cos(x), BOX, hard_limit=True)
    assert ev.verdict is Outcome.PROVED and ev.proof == "simplify"


def test_the_budget_is_enforced_by_the_hard_limit():
    # an identity that only simplify proves, and takes it a good fraction of a second
    b = (sp.sin(3 * x + y) + sp.cos(2 * x - y)) ** 3
    a = sp.expand_trig(b)
    equivalent(a, b, BOX, budget=0)  # warm the numeric layer (lambdify)
    quick = equivalent(a, b, BOX, budget=0.05, hard_limit=True)
    assert quick.verdict is Outcome.NUMERIC_ONLY and quick.points_tested == 32
    assert "hard limit" in quick.reason and quick.residual is None
    assert quick.elapsed < 0.5  # the numbers, then a child killed at the deadline
    assert equivalent(a, b, BOX, budget=30, hard_limit=True).verdict is Outcome.PROVED


def test_a_zero_budget_stops_before_any_stage():
    b = (sp.sin(3 * x + y) + sp.cos(2 * x - y)) ** 3
    ev = equivalent(sp.expand_trig(b), b, BOX, budget=0)
    assert ev.verdict is Outcome.NUMERIC_ONLY and ev.residual is not None


# -- Piecewise, Min, Max ---------------------------------------------------------------


def test_min_and_its_piecewise_form_are_equivalent():
    ev = equivalent(sp.Min(x, y), sp.Piecewise((x, x <= y), (y, True)), BOX)
    assert ev.equivalent is True


def test_piecewise_with_a_wrong_branch_is_caught():
    right = sp.Piecewise((x**2, x < 1), (2 * x - 1, True))
    wrong = sp.Piecewise((x**2, x < 1), (2 * x, True))
    assert equivalent(right, wrong, BOX, seed=3).verdict is Outcome.NOT_EQUIVALENT
    assert equivalent(sp.Max(x, y), sp.Min(x, y), BOX).verdict is Outcome.NOT_EQUIVALENT


def test_clipping_by_min_numerically():
    # min(sqrt(x^2 + 1), 2) against a Piecewise of the same clip: the numeric layer decides
    a = sp.Min(sp.sqrt(x**2 + 1), 2)
    b = sp.Piecewise((2, x**2 + 1 >= 4), (sp.sqrt(x**2 + 1), True))
    ev = equivalent(a, b, BOX)
    assert ev.equivalent is not False and ev.points_tested == 32


# -- shapes ----------------------------------------------------------------------------


def test_matrices_are_compared_entry_by_entry():
    a = sp.Matrix([[sp.sin(x) ** 2 + sp.cos(x) ** 2, 0], [0, y]])
    assert equivalent(a, sp.Matrix([[1, 0], [0, y]]), BOX).equivalent is True
    ev = equivalent(a, sp.Matrix([[1, 0], [0, -y]]), BOX)
    assert ev.verdict is Outcome.NOT_EQUIVALENT and ev.counterexample["entry"] == 3


@pytest.mark.parametrize("a, b", [
    (sp.Matrix([x, y]), sp.Matrix([[x, y]])),
    (sp.Matrix([x, y]), x),
    (sp.eye(2), sp.eye(3)),
])
def test_a_shape_mismatch_is_not_equivalent(a, b):
    ev = equivalent(a, b, BOX)
    assert ev.verdict is Outcome.NOT_EQUIVALENT and ev.layer == "shape"
    assert "shape" in ev.reason and ev.points_tested == 0


def test_lists_and_arrays_compare_like_matrices():
    assert equivalent([x, 2 * y], sp.Matrix([x, 2 * y]).T.tolist()[0], BOX).equivalent
    assert equivalent(sp.Array([[x, y]]), sp.Matrix([[x, y]]), BOX).equivalent


# -- the domain ------------------------------------------------------------------------


def test_the_domain_decides_sqrt_of_a_square():
    half = Domain({q2: (0, L2), L2: (0.2, 1)})
    whole = Domain({q2: (-L2, L2), L2: (0.2, 1)})
    ev = equivalent(sp.sqrt(q2**2), q2, half)
    assert ev.verdict is Outcome.PROVED
    ev = equivalent(sp.sqrt(q2**2), q2, whole, seed=1)
    assert ev.verdict is Outcome.NOT_EQUIVALENT and ev.counterexample["point"]["q2"] < 0
    assert abs(ev.counterexample["point"]["q2"]) <= ev.counterexample["point"]["L2"]


def test_dependent_bounds_and_conditions_are_respected():
    dom = Domain({d_c2: (0, L2), L2: log_uniform(0.2, 1)}, conditions=(d_c2 > L2 / 2,))
    pts = dom.sample([d_c2], 200, seed=9)
    assert set(pts) == {d_c2, L2}
    assert (pts[d_c2] > pts[L2] / 2).all() and (pts[d_c2] <= pts[L2]).all()
    assert (pts[L2] >= 0.2).all() and (pts[L2] <= 1).all()


def test_cyclic_bounds_are_an_error():
    with pytest.raises(ValueError, match="depend on each other"):
        Domain({x: (0, y), y: (0, x)}).sample([x], 3)


def test_undeclared_symbols_are_drawn_from_their_assumptions_and_listed():
    z = sp.Symbol("z", positive=True)
    ev = equivalent(sp.sqrt(z**2), -z, BOX)
    assert ev.verdict is Outcome.NOT_EQUIVALENT and ev.counterexample["point"]["z"] > 0
    assert ev.defaulted_symbols == ("z",)


def test_points_where_a_side_is_undefined_are_skipped_and_counted():
    a, b = sp.sqrt(x - 1) * sp.sqrt(x + 1), sp.sqrt(x**2 - 1)
    ev = equivalent(a, b, Domain({x: (0, 2)}), seed=2)
    assert ev.points_skipped > 0 and ev.points_tested > 0
    assert ev.points_skipped + ev.points_tested == 32
    assert ev.equivalent is not False
    none = equivalent(sp.sqrt(x - 5) * sp.sqrt(x + 5), sp.sqrt(x**2 - 25), Domain({x: (0, 1)}))
    assert none.points_tested == 0 and none.points_skipped == 32
    assert none.verdict in (Outcome.UNDECIDED, Outcome.PROVED)


def test_the_exam_domain_keeps_the_end_effector_on_the_link():
    pts = EXAM_DOMAIN.sample([q2, d_c2, m2], 500, seed=0)
    assert (pts[d_c2] >= 0).all() and (pts[d_c2] <= pts[L2]).all()
    assert (np.abs(pts[q2]) <= pts[L2]).all() and (pts[m2] > 0).all()


# -- the evidence ----------------------------------------------------------------------


def test_a_symbol_named_like_a_side_keeps_its_value():
    a_, b_ = sp.symbols("a b", positive=True)
    ev = equivalent(a_ + b_, a_ - b_, seed=4)
    cx = ev.counterexample
    assert cx["a"] == pytest.approx(cx["point"]["a"] + cx["point"]["b"])
    assert cx["b"] == pytest.approx(cx["point"]["a"] - cx["point"]["b"])


def test_same_seed_same_evidence_and_plain_json():
    a, b = x**3 - x, x**3 + x
    one, two = equivalent(a, b, BOX, seed=11), equivalent(a, b, BOX, seed=11)
    assert one.as_dict() == two.as_dict()
    assert equivalent(a, b, BOX, seed=12).counterexample != one.counterexample
    text = json.dumps(plain(one.as_dict()))
    assert '"seed": 11' in text and "elapsed" not in text
    assert one.elapsed > 0


def test_float_rounding_is_not_a_counterexample():
    # (1 + x)^9 expanded loses its digits near x = -1 in float64; 30 digits settle it
    a = sp.expand((1 + x) ** 9) / (1 + x)
    b = (1 + x) ** 8
    assert sp.expand(a) != sp.expand(b)
    ev = equivalent(a, b, Domain({x: (-1.01, -0.99)}), budget=0, atol=0)
    assert ev.verdict is Outcome.UNDECIDED and ev.points_skipped == 32  # none is trustworthy
    ev = equivalent(a, b, Domain({x: (-1.3, -0.7)}), budget=0, atol=0)
    assert ev.verdict is Outcome.NUMERIC_ONLY and 0 < ev.points_skipped < 32


def test_a_proof_attempt_that_ran_to_its_end_is_made_once_per_process(monkeypatch):
    """The proof does not depend on the test points: a second comparison of the same
    expressions with another seed (a class of answers that parse alike) reuses the first
    attempt's outcome, proved or not; one cut short by the budget is tried again, and a
    budget of 0 still skips the proof."""
    from robocheck.analyses.core import compare

    calls = []
    real = compare._symbolic_layer
    monkeypatch.setattr(compare, "_symbolic_layer",
                        lambda *args: calls.append(args[:2]) or real(*args))
    monkeypatch.setattr(compare, "_PROVED", type(compare._PROVED)())
    a = sp.sin(x) ** 2 * sp.cos(y) + sp.cos(x) ** 2 * sp.cos(y)
    first, second = equivalent(a, sp.cos(y), BOX, seed=1), equivalent(a, sp.cos(y), BOX, seed=2)
    assert first.proved and second.proved and first.proof == second.proof and len(calls) == 1
    # not provable by the stages (Min against a different Piecewise): the attempt is kept too
    m, p = sp.Min(x, y) + 0 * x, sp.Piecewise((x, x < y), (y, True))
    for seed in (1, 2, 3):
        ev = equivalent(sp.Abs(x) ** 2 + m, x ** 2 + p, BOX, seed=seed)
    assert len(calls) == 2 and ev.equivalent is not False
    # cut by the budget: not kept, tried again with time to finish
    b = sp.sin(2 * x) - 2 * sp.sin(x) * sp.cos(x) + sp.cosh(y) ** 2 - sp.sinh(y) ** 2
    cut = equivalent(b, sp.Integer(1), BOX, seed=1, budget=1e-9)
    assert not cut.proved and len(calls) == 3
    assert equivalent(b, sp.Integer(1), BOX, seed=1).proved and len(calls) == 4
    assert equivalent(b, sp.Integer(1), BOX, seed=5).proved and len(calls) == 4
    assert not equivalent(b, sp.Integer(1), BOX, seed=5, budget=0).proved
