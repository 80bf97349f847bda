"""Exercise 2 laws: parsed to a tree, evaluated against numpy by hand, shapes checked, printed back."""

from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robocheck.analyses.grading.laws import (Add, Inv, LawEvaluationError, MatMul, Name, Neg, Scale,
                                             Transpose, evaluate, law_text, parse_law)
from robocheck.analyses.grading.parse import ParseError


@pytest.fixture
def state():
    rng = np.random.default_rng(7)
    a = rng.standard_normal((6, 6))
    M = a @ a.T + 6 * np.eye(6)
    J = rng.standard_normal((6, 6)) + 3 * np.eye(6)
    v = {name: rng.standard_normal(6) for name in ("dq", "g", "tau_f", "r", "tau_0", "x_d", "dx_d",
                                                     "ddx_d", "f", "tau_c")}
    v.update(M=M, C=rng.standard_normal((6, 6)), J=J, Jdot=rng.standard_normal((6, 6)),
             J_p=J[:3], Jdot_p=rng.standard_normal((3, 6)), I=np.eye(6),
             K_P=np.diag(rng.uniform(1, 2, 6)), K_D=np.diag(rng.uniform(1, 2, 6)),
             K_Pp=np.diag(rng.uniform(1, 2, 3)), K_Dp=np.diag(rng.uniform(1, 2, 3)),
             K_r=np.diag(rng.uniform(1, 2, 6)), K=np.diag(rng.uniform(5, 9, 6)),
             p_d=rng.standard_normal(3), dp_d=rng.standard_normal(3), ddp_d=rng.standard_normal(3),
             f_p=rng.standard_normal(3))
    v["Lambda"] = np.linalg.inv(v["J_p"] @ np.linalg.inv(M) @ v["J_p"].T)
    return v


def test_a_task_space_term_matches_numpy(state):
    s = state
    law = parse_law("J.T @ Lambda @ (ddx_d - Jdot @ dq)".replace("Lambda", "inv(J @ inv(M) @ J.T)"))
    by_hand = s["J"].T @ np.linalg.inv(s["J"] @ np.linalg.inv(s["M"]) @ s["J"].T) @ (s["ddx_d"] - s["Jdot"] @ s["dq"])
    np.testing.assert_allclose(evaluate(law, s).ravel(), by_hand, rtol=1e-10)


def test_law_A_matches_numpy(state):
    s = state
    law = parse_law("M @ inv(J) @ (ddx_d + K_D @ (dx_d - J @ dq) + K_P @ (x_d - f) - Jdot @ dq)"
                    " + C @ dq + g + tau_f")
    by_hand = (s["M"] @ np.linalg.inv(s["J"]) @ (s["ddx_d"] + s["K_D"] @ (s["dx_d"] - s["J"] @ s["dq"])
                                                  + s["K_P"] @ (s["x_d"] - s["f"]) - s["Jdot"] @ s["dq"])
               + s["C"] @ s["dq"] + s["g"] + s["tau_f"])
    np.testing.assert_allclose(evaluate(law, s).ravel(), by_hand, rtol=1e-10)


def test_law_B_with_the_dynamically_consistent_projector_matches_numpy(state):
    s = state
    law = parse_law("J_p.T @ Lambda @ (ddp_d + K_Dp @ (dp_d - J_p @ dq) + K_Pp @ (p_d - f_p) - Jdot_p @ dq"
                    " + J_p @ inv(M) @ (C @ dq + g + tau_f)) + (I - J_p.T @ Lambda @ J_p @ inv(M)) @ tau_0")
    Mi = np.linalg.inv(s["M"])
    by_hand = (s["J_p"].T @ s["Lambda"] @ (s["ddp_d"] + s["K_Dp"] @ (s["dp_d"] - s["J_p"] @ s["dq"])
                                            + s["K_Pp"] @ (s["p_d"] - s["f_p"]) - s["Jdot_p"] @ s["dq"]
                                            + s["J_p"] @ Mi @ (s["C"] @ s["dq"] + s["g"] + s["tau_f"]))
               + (np.eye(6) - s["J_p"].T @ s["Lambda"] @ s["J_p"] @ Mi) @ s["tau_0"])
    np.testing.assert_allclose(evaluate(law, s).ravel(), by_hand, rtol=1e-9)


def test_scalars_negation_and_division(state):
    s = state
    np.testing.assert_allclose(evaluate(parse_law("-2*K @ r + r/4 - (-g)"), s).ravel(),
                               -2 * s["K"] @ s["r"] + s["r"] / 4 + s["g"])


def test_the_official_projector_with_the_6x6_J_is_a_shape_error_naming_both(state):
    # (12) as printed: Lambda is 3x3, J is 6x6
    law = parse_law("(I - J.T @ Lambda @ J @ inv(M)) @ tau_0")
    with pytest.raises(LawEvaluationError, match=r"J\.T @ Lambda: \(6, 6\) @ \(3, 3\)"):
        evaluate(law, state)


def test_other_evaluation_errors(state):
    with pytest.raises(LawEvaluationError, match=r"\(6, 1\) \+ \(3, 1\)"):
        evaluate(parse_law("r + p_d"), state)
    with pytest.raises(LawEvaluationError, match="inverse of a"):
        evaluate(parse_law("inv(J_p)"), state)
    with pytest.raises(LawEvaluationError, match="singular"):
        evaluate(parse_law("inv(K)"), {"K": np.zeros((2, 2))})
    with pytest.raises(LawEvaluationError, match="no value for tau_c"):
        evaluate(parse_law("tau_c"), {})


def test_the_tree_is_what_was_written():
    assert parse_law("g + K_r @ r") == Add((Name("g"), MatMul((Name("K_r"), Name("r")))))
    assert parse_law("K @ (tau_c - r)") == MatMul((Name("K"), Add((Name("tau_c"), Neg(Name("r"))))))
    assert parse_law("inv(M).T / 2") == Scale(Fraction(1, 2), Transpose(Inv(Name("M"))))


@pytest.mark.parametrize("text, reason", [
    ("M ** 2", "'**' not allowed"),
    ("M.I", "only X.T"),
    ("M.__class__", "only X.T"),
    ("pinv(J)", "calls only to inv"),
    ("__import__('os')", "calls only to inv"),
    ("M + 1", "a number cannot be added"),
    ("r / K", "/ only by a nonzero number"),
    ("r / 0", "/ only by a nonzero number"),
    ("q1 + r", "unknown name"),
    ("lambda: r", "lambda"),
    ("[r for r in ()]", "comprehensions"),
    ("r[0]", "indexing"),
    ("2", "not a number"),
    ("(" * 900 + "r" + ")" * 900, "not a formula"),
])
def test_refused_laws_name_the_reason(text, reason):
    with pytest.raises(ParseError, match=reason.replace("*", r"\*").replace("(", r"\(")):
        parse_law(text)


_names = st.sampled_from(["M", "C", "J", "Lambda", "r", "dq", "g", "K_r", "tau_0"])


def _extend(children):
    return st.one_of(
        st.lists(children, min_size=2, max_size=3).map(lambda xs: " + ".join(xs)),
        st.tuples(children, children).map(lambda t: f"{t[0]} - ({t[1]})"),
        st.lists(children, min_size=2, max_size=3).map(lambda xs: " @ ".join(f"({x})" for x in xs)),
        children.map(lambda x: f"inv({x})"), children.map(lambda x: f"({x}).T"),
        children.map(lambda x: f"-({x})"),
        st.tuples(st.integers(-5, 5), children).map(lambda t: f"{t[0]}*({t[1]})"),
        st.tuples(children, st.integers(1, 5)).map(lambda t: f"({t[0]})/{t[1]}"),
    )


@settings(max_examples=200, deadline=None)
@given(st.recursive(_names, _extend, max_leaves=8))
def test_printed_laws_parse_back_to_the_same_tree(text):
    law = parse_law(text)
    assert parse_law(law_text(law)) == law, law_text(law)


def test_a_star_between_matrices_is_their_product():
    """Students write K_r*r for K_r r; the laws have no elementwise product, so * between
    two matrices is the matrix product (a number times a matrix stays a scaling), and the
    shapes are checked as for @."""
    import numpy as np

    assert parse_law("g + K_r*r") == parse_law("g + K_r @ r")
    assert parse_law("2*K_r*r") == parse_law("2*K_r @ r")
    assert parse_law("M*inv(J)*(ddx_d - Jdot*dq)") == parse_law("M @ inv(J) @ (ddx_d - Jdot @ dq)")
    with pytest.raises(LawEvaluationError, match=r"\(6, 6\) @ \(3, 3\)"):
        evaluate(parse_law("J.T * Lambda"), {"J": np.eye(6), "Lambda": np.eye(3)})
