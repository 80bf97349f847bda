"""The safe answer parser: hostile text refused fast with nothing run; the exam's answers read right."""

import time

import pytest
import sympy as sp
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from robocheck.analyses.core.symbols import (F, I1, I2, L2, Fmax, Tmax, alpha, d_c2, dq1, dq2, g0, m2,
                                             q1, q2, tau)
from robocheck.analyses.grading.parse import MAX_TEXT, ParseError, echo, parse_answer, parse_expression
from robocheck.analyses.grading.submission import Latex

HOSTILE = {
    "import": "__import__('os').system('touch /tmp/robocheck-pwned')",
    "dunder attribute": "().__class__.__bases__[0].__subclasses__()",
    "lambda": "lambda: 0",
    "comprehension": "[x for x in ()]",
    "generator": "sum(x for x in range(10**9))",
    "tower": "9**9**9",
    "caret power": "2^99999",
    "huge power": "2**99999",
    "power of power": "((2**64)**64)**64",
    "deep parentheses": "(" * 10_000 + "1" + ")" * 10_000,
    "deep parentheses under the length limit": "(" * 900 + "q1" + ")" * 900,
    "deep lists": "[" * 500 + "1" + "]" * 500,
    "deep calls": "sin(" * 200 + "q1" + ")" * 200,
    "deep unary": "-" * 1500 + "q1",
    "long text": "q1+" * 40_000 + "q1",
    "Rational by zero": "Rational(1, 0)",
    "sqrt without argument": "sqrt()",
    "atan2 one argument": "atan2(q1)",
    "unknown name": "x + y",
    "eval": "eval('1')",
    "string": "'q1'",
    "bytes": "b'q1'",
    "f-string": "f'{q1}'",
    "subscript": "q1[0]",
    "keyword": "sqrt(x=q1)",
    "starred": "Max(*[q1, q2])",
    "walrus": "(x := 1)",
    "if-expression": "q1 if q2 else q2",
    "dict": "{1: q1}",
    "set": "{q1}",
    "matmul in Ex. 1": "q1 @ q2",
    "transpose in Ex. 1": "q1.T",
    "symbolic exponent": "q1**q2",
    "giant literal": "1" * 40,
    "giant float exponent": "1e999999",
    "imaginary": "1j*q1",
    "boolean alone": "True",
    "comparison alone": "q1 < q2",
    "division by zero": "q1/0",
    "modulo": "q1 % 2",
    "or": "Piecewise((q1, q1 > 0 or q2 > 0), (q2, True))",
    "NUL byte": "q1\x00",
    "empty": "   ",
    "not text": 42,
    "matrix power": "[[q1, q2], [q2, q1]]**64",
    "ragged matrix": "[[q1, q2], [q1]]",
    "big matrix product": "[" + ",".join(["[" + ",".join(["q1"] * 20) + "]"] * 20) + "]" + "*[[q2]*20]*20" * 3,
}


@pytest.mark.parametrize("text", HOSTILE.values(), ids=HOSTILE.keys())
def test_hostile_text_is_refused_fast(text, tmp_path):
    start = time.perf_counter()
    with pytest.raises(ParseError) as info:
        parse_expression(text)
    assert time.perf_counter() - start < 1.0
    reason = info.value.reason
    assert reason and "\n" not in reason and len(reason) < 200


def test_nothing_is_executed(tmp_path):
    target = tmp_path / "pwned"
    with pytest.raises(ParseError):
        parse_expression(f"__import__('os').system('touch {target}')")
    with pytest.raises(ParseError):
        parse_expression(f"open('{target}', 'w')")
    assert not target.exists()


def test_messages_name_what_was_refused():
    with pytest.raises(ParseError, match="attribute access"):
        parse_expression("().__class__")
    with pytest.raises(ParseError, match="lambda"):
        parse_expression("lambda: 0")
    with pytest.raises(ParseError, match="did you mean q1"):
        parse_expression("q_1 + 1")
    with pytest.raises(ParseError, match="sqrt takes 1 argument, 0 given"):
        parse_expression("sqrt()")
    with pytest.raises(ParseError, match=f"longer than {MAX_TEXT}"):
        parse_expression("q1+" * 1000)
    with pytest.raises(ParseError, match="exponent 100 too large"):
        parse_expression("q1**100")


def test_echo_is_bounded_and_escaped():
    shown = echo("\x1b[31m" + "x" * 100)
    assert "\x1b" not in shown and len(shown) < 60 and shown.endswith('..."')


# -- the exam's printed answers (expected objects built from the symbols, not the parser)

EXAM_ANSWERS = {
    "M (3)": ("[[I1 + I2 + m2*q2**2, 0], [0, m2]]", sp.Matrix([[I1 + I2 + m2 * q2**2, 0], [0, m2]])),
    "c": ("[2*m2*q2*dq1*dq2, -m2*q2*dq1**2]", sp.Matrix([2 * m2 * q2 * dq1 * dq2, -m2 * q2 * dq1**2])),
    "g (4)": ("m2*g0*sin(alpha)*[q2*cos(q1), sin(q1)]",
              sp.Matrix([m2 * g0 * sp.sin(alpha) * q2 * sp.cos(q1), m2 * g0 * sp.sin(alpha) * sp.sin(q1)])),
    "qdd0 (5)": ("[(tau - m2*g0*sin(alpha)*q2*cos(q1))/(I1 + I2 + m2*q2^2), (F - m2*g0*sin(alpha)*sin(q1))/m2]",
                 sp.Matrix([(tau - m2 * g0 * sp.sin(alpha) * q2 * sp.cos(q1)) / (I1 + I2 + m2 * q2**2),
                            (F - m2 * g0 * sp.sin(alpha) * sp.sin(q1)) / m2])),
    "pdd0_norm2 (8)": ("F^2/m2^2 + (q2 + d_c2)^2/(I1 + I2 + m2*q2^2)^2*tau^2",
                       F**2 / m2**2 + (q2 + d_c2)**2 / (I1 + I2 + m2 * q2**2)**2 * tau**2),
    "q2_min": ("-d_c2", -d_c2),
    "q2_min rod": ("-L2/2", -L2 / 2),
    "q2_max": ("-L2/2 + sqrt((L2/2)**2 + I1/m2 + L2**2/12)",
               -L2 / 2 + sp.sqrt((L2 / 2)**2 + I1 / m2 + L2**2 / 12)),
    "q2_max clipped": ("Min(L2, -L2/2 + sqrt(L2^2/4 + I1/m2 + L2^2/12))",
                       sp.Min(L2, -L2 / 2 + sp.sqrt(L2**2 / 4 + I1 / m2 + L2**2 / 12))),
    "q2_max Piecewise": ("Piecewise((L2, I1 >= 23*I2), (-L2/2 + sqrt(L2**2/3 + I1/m2), True))",
                         sp.Piecewise((L2, I1 >= 23 * I2), (-L2 / 2 + sp.sqrt(L2**2 / 3 + I1 / m2), True))),
    "Taylor estimate": ("L2/12", L2 / 12),
    "crossover_ratio": ("23", sp.Integer(23)),
    "H": ("Fmax^2/m2^2 + Tmax^2*(q2 + d_c2)^2/(I1 + I2 + m2*q2^2)^2",
          Fmax**2 / m2**2 + Tmax**2 * (q2 + d_c2)**2 / (I1 + I2 + m2 * q2**2)**2),
    "decimal": ("0.5*L2 + 1e-3*m2", L2 / 2 + m2 / 1000),
    "Matrix call": ("Matrix([[m2, 0], [0, m2]])", sp.Matrix([[m2, 0], [0, m2]])),
    "Rational": ("Rational(1, 12)*m2*L2**2", sp.Rational(1, 12) * m2 * L2**2),
    "fractional exponent": ("(I1/m2)**(1/2)", sp.sqrt(I1 / m2)),
    "atan2 and tan": ("atan2(q2, q1) + tan(q1) + pi", sp.atan2(q2, q1) + sp.tan(q1) + sp.pi),
    "chained Piecewise condition": ("Piecewise((q2, (0 < q2 < L2) and I1 > I2), (0, True))",
                                    sp.Piecewise((q2, sp.And(0 < q2, q2 < L2, I1 > I2)), (0, True))),
}


@pytest.mark.parametrize("text, expected", EXAM_ANSWERS.values(), ids=EXAM_ANSWERS.keys())
def test_the_exam_answers_parse_to_the_expected_objects(text, expected):
    got = parse_expression(text)
    assert got == expected, f"{text!r} gave {got}, expected {expected}"


def test_caret_is_a_power_that_binds_like_double_star():
    # as Python's xor, ^ would bind looser than * and +: m2*q2^2 would be (m2*q2)**2
    assert parse_expression("I1 + m2*q2^2") == I1 + m2 * q2**2
    assert parse_expression("-q2^2") == -(q2**2)
    assert parse_expression("2*m2^2*q2") == 2 * m2**2 * q2


def test_vectors_are_columns_and_rows_are_rows():
    assert parse_expression("[q1, q2]").shape == (2, 1)
    assert parse_expression("[[q1, q2]]").shape == (1, 2)


def test_parse_answer_dispatches_on_the_key():
    from robocheck.analyses.grading.conditions import AllOf
    from robocheck.analyses.grading.laws import MatMul

    assert parse_answer("q2_min", "-d_c2") == -d_c2
    assert parse_answer("q2_min", Latex("-d_{c2}")) == -d_c2
    assert parse_answer("q2_min", "$-\\frac{L_2}{2}$") == -L2 / 2
    assert isinstance(parse_answer("tau_C", "K_r @ r"), MatMul)
    assert isinstance(parse_answer("trans_AB", "r_mild <= norm_r < r_severe"), AllOf)
    # issue 24: LaTeX is read on every key (it used to be refused on laws and conditions,
    # and a LaTeX condition crashed the judge); juxtaposition in a law is the matrix product
    assert parse_answer("tau_C", Latex("K_r r")) == parse_answer("tau_C", "K_r @ r")
    assert parse_answer("trans_AB", Latex(r"r_{mild} \le \|r\| < r_{severe}")) \
        == parse_answer("trans_AB", "r_mild <= norm_r < r_severe")


def test_diag_is_a_diagonal_matrix():
    assert parse_expression("diag(I1 + I2 + m2*q2**2, m2)") == sp.Matrix([[I1 + I2 + m2 * q2**2, 0], [0, m2]])
    with pytest.raises(ParseError, match="a matrix entry must be an expression"):
        parse_expression("diag([q1, q2], q1)")


def test_the_text_grammar_stays_strict_only_parse_answer_reads_juxtaposition():
    # parse_expression is the strict text grammar the pack and the translator use;
    # the typing rule (juxtaposition, unicode, a leading name) belongs to parse_answer
    with pytest.raises(ParseError):
        parse_expression("2 m2 q2")
    assert parse_answer("q2_min", "2 m2 q2") == 2 * m2 * q2


@pytest.mark.parametrize("text", list(HOSTILE.values())[:-1], ids=list(HOSTILE)[:-1])
def test_hostile_text_is_refused_by_parse_answer_too(text):
    # the typing rule (juxtaposition, unicode, names) must not open any door
    start = time.perf_counter()
    with pytest.raises(ParseError) as info:
        parse_answer("pdd0_norm2", text)
    assert time.perf_counter() - start < 1.0
    reason = info.value.reason
    assert reason and "\n" not in reason and len(reason) < 240


# -- property: whatever sympy prints from the whitelist, the parser reads back

SYMBOLS = [q1, q2, dq1, dq2, I1, I2, m2, d_c2, L2, g0, alpha, tau, F, Tmax, Fmax]
_leaves = st.one_of(st.sampled_from(SYMBOLS), st.integers(-50, 50).map(sp.Integer),
                    st.tuples(st.integers(-9, 9), st.integers(1, 9)).map(lambda t: sp.Rational(*t)),
                    st.just(sp.pi))


def _try(make):
    """sympy refuses some combinations (Min of a complex number): those become nan, then skipped."""
    def build(args):
        try:
            return make(args)
        except (ValueError, TypeError):
            return sp.nan
    return build


def _extend(children):
    return st.one_of(
        st.tuples(children, children).map(lambda t: t[0] + t[1]),
        st.tuples(children, children).map(lambda t: t[0] * t[1]),
        st.tuples(children, children).map(lambda t: t[0] - t[1]),
        st.tuples(children, st.sampled_from(SYMBOLS)).map(lambda t: t[0] / t[1]),
        st.tuples(children, st.integers(-4, 4)).map(lambda t: t[0] ** t[1]),
        st.tuples(children, st.sampled_from([sp.Rational(1, 2), sp.Rational(-3, 2)])).map(lambda t: t[0] ** t[1]),
        children.map(sp.sin), children.map(sp.cos), children.map(sp.tan), children.map(sp.sqrt),
        st.tuples(children, children).map(_try(lambda t: sp.atan2(t[0], t[1]))),
        st.tuples(children, children).map(_try(lambda t: sp.Min(t[0], t[1]))),
        st.tuples(children, children).map(_try(lambda t: sp.Max(t[0], t[1]))),
        st.tuples(children, children, st.sampled_from(SYMBOLS)).map(
            _try(lambda t: sp.Piecewise((t[0], t[2] > 1), (t[1], True)))),
    )


expressions = st.recursive(_leaves, _extend, max_leaves=6)
_WHITELIST = (sp.Symbol, sp.Rational, sp.Add, sp.Mul, sp.Pow, sp.sin, sp.cos, sp.tan, sp.atan2,
              sp.Min, sp.Max, sp.Piecewise, sp.functions.elementary.piecewise.ExprCondPair,
              sp.StrictGreaterThan, sp.logic.boolalg.BooleanTrue, type(sp.pi))


def _sympy_reading(text):
    """The test's oracle: sympy's own reading of the text its printer wrote.

    Not always ``expr`` itself: ``(q1 + q2)/(-q1)`` prints as ``-(q1 + q2)/q1``, which
    sympy (and Python's operators) read as ``(-q1 - q2)/q1``; the parser must read it so too.
    """
    return sp.parse_expr(text, local_dict={**{s.name: s for s in SYMBOLS}, "pi": sp.pi})


def _printable_by_the_whitelist(expr) -> bool:
    """sympy's evaluation may bring functions outside the grammar (Abs, atan, I): skip those."""
    for node in sp.preorder_traversal(expr):
        if not isinstance(node, _WHITELIST):
            return False
        if isinstance(node, sp.Pow):
            e = node.exp
            if not (e.is_Rational and abs(e.p) <= 64 and e.q <= 64):
                return False
    return not expr.has(sp.zoo, sp.nan, sp.oo, -sp.oo)


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
@given(expressions)
def test_printed_expressions_parse_back_to_the_same_object(expr):
    text = str(expr)
    assume(_printable_by_the_whitelist(expr) and len(text) <= MAX_TEXT)
    assert parse_expression(text) == _sympy_reading(text), text


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
@given(st.lists(st.lists(expressions, min_size=2, max_size=2), min_size=2, max_size=2))
def test_printed_matrices_parse_back(rows):
    m = sp.ImmutableMatrix(rows)
    assume(all(_printable_by_the_whitelist(e) for e in m) and len(str(m)) <= MAX_TEXT)
    assert parse_expression(str(m)) == _sympy_reading(str(m))
