"""The sympy-to-Typst printer: hand-written expected strings, structure, and
(independent check) that every printed form compiles with the typst package."""

import pytest
import sympy as sp

from robocheck.analyses.core.symbols import (F, I1, I2, L2, Tmax, alpha, d_c2, ddq1, ddq2, dq1, dq2, g0,
                              m2, q1, q2, t, tau)
from robocheck.reports.typst_printer import TypstPrinter, typst, typst_string

# -- hand-written expectations -------------------------------------------------
EXPECTED = [
    (q1 ** 2, "q_1^2"),
    (sp.sin(q1), "sin(q_1)"),
    (sp.cos(q1) ** 2, "cos^2(q_1)"),
    (dq1, "dot(q)_1"),
    (ddq2, "dot.double(q)_2"),
    (d_c2, "d_(c 2)"),
    (I1, "I_1"),
    (alpha, "alpha"),
    (tau, "tau"),
    (Tmax, 'T_"max"'),
    (g0, "g_0"),
    (1 / q1, "1/(q_1)"),
    (q1 ** -2, "1/(q_1^2)"),
    (sp.sqrt(q1), "sqrt(q_1)"),
    (1 / sp.sqrt(L2), "1/sqrt(L_2)"),
    (q1 ** sp.Rational(1, 3), "root(3, q_1)"),
    (q1 ** sp.Rational(3, 2), "q_1^(3/2)"),
    (-q1, "-q_1"),
    (q1 - 2 * q2, "q_1 - 2 q_2"),
    (-q1 - q2, "-q_1 - q_2"),
    ((q1 + q2) ** 2, "(q_1 + q_2)^2"),
    (sp.Pow(q1 ** 2, q2, evaluate=False), "(q_1^2)^(q_2)"),
    (q1 * (q2 + 1), "q_1 (q_2 + 1)"),
    (tau / (I1 + I2), "tau/(I_1 + I_2)"),
    (-m2 * g0 / 2, "-(g_0 m_2)/2"),
    (sp.Rational(-1, 2), "-1/2"),
    (sp.Rational(7, 3), "7/3"),
    (sp.Integer(-4), "-4"),
    (sp.exp(-alpha * t), "e^(-alpha t)"),
    (sp.Abs(tau), "abs(tau)"),
    (sp.Eq(tau, F), "tau = F"),
    (sp.Le(q1, q2), "q_1 <= q_2"),
    (sp.Lt(q1, q2), "q_1 < q_2"),
    (sp.Ge(q1, q2), "q_1 >= q_2"),
    (sp.Ne(q1, q2), "q_1 != q_2"),
    (sp.Tuple(q1, q2), "(q_1, q_2)"),
    (sp.Min(q1, q2), "min(q_1, q_2)"),
    (sp.Max(q1, q2), "max(q_1, q_2)"),
    (sp.oo, "oo"),
    (-sp.oo, "-oo"),
    (sp.nan, '"NaN"'),
    (sp.pi, "pi"),
    (sp.E, "e"),
    (sp.I, "i"),
    (sp.true, '"true"'),
    (sp.false, '"false"'),
    (sp.Matrix([[1, q1], [0, q2]]), 'mat(delim: "(", 1, q_1; 0, q_2)'),
    (sp.ImmutableMatrix([dq1, dq2]), 'mat(delim: "(", dot(q)_1; dot(q)_2)'),
    (sp.Piecewise((q1, q1 < 0), (0, True)), 'cases(q_1 & "if" q_1 < 0, 0 & "otherwise")'),
    (sp.Limit(sp.sin(q1) / q1, q1, 0), "lim_(q_1 -> 0^+) ((sin(q_1))/(q_1))"),
    (sp.Derivative(q1 ** 2, q1), "(dif)/(dif q_1) q_1^2"),
    (sp.Derivative(q1 * q2, q1, q2), "(partial^2)/(partial q_2 partial q_1) q_1 q_2"),
    (sp.Mul(2, 3, evaluate=False), "2 dot 3"),
    (sp.Float(0.25), "0.25"),
    (sp.atan2(q2, q1), 'op("atan2")(q_2, q_1)'),
    (sp.Function("f")(t), "f(t)"),
    (sp.Function("q1")(t), "q_1 (t)"),
]


@pytest.mark.parametrize("expr, expected", EXPECTED, ids=[e for _, e in EXPECTED])
def test_hand_written_forms(expr, expected):
    assert typst(expr) == expected


def test_float_digits_and_exponent_form():
    assert typst(sp.Float(1.5e-20)) == "1.5 times 10^(-20)"
    assert typst(sp.Float(2 / 3), float_digits=3) == "0.667"
    assert typst(sp.Float(6.02e23), float_digits=3) == "6.02 times 10^23"
    assert typst(float("inf")) == "oo"


def test_rank3_array_is_a_row_of_matrices():
    arr = sp.Array([[[1, 2], [3, 4]], [[q1, 0], [0, q2]]])
    assert typst(arr) == ('mat(delim: "[", display(mat(delim: "[", 1, 2; 3, 4)), '
                          'display(mat(delim: "[", q_1, 0; 0, q_2)))')


def test_fraction_cells_are_display_style():
    assert typst(sp.Matrix([q1 / 2, q2])) == 'mat(delim: "(", display((q_1)/2); q_2)'


def test_precedence_structure():
    # a sum inside a product, a product inside a power, a power of a sum
    e = sp.Mul(q1 + q2, m2, evaluate=False)
    assert "(q_1 + q_2)" in typst(e)
    assert typst((m2 * q1) ** alpha) == "(m_2 q_1)^alpha"
    assert typst(sp.Pow(-2, q1, evaluate=False)) == "(-2)^(q_1)"
    # numerator and denominator get exactly one pair of parentheses (Typst drops it)
    assert typst((q1 + 1) / (q2 - 1)) == "(q_1 + 1)/(q_2 - 1)"
    # a negative term is a subtraction, never "+ -"
    assert "+ -" not in typst(q1 - m2 * q2 - sp.sin(q1))


def test_settings_are_closed_and_validated():
    with pytest.raises(TypeError, match="valid settings: .*mat_delim"):
        typst(q1, colour="red")
    with pytest.raises(ValueError, match="mat_delim"):
        typst(sp.eye(2), mat_delim="<")
    with pytest.raises(ValueError, match="float_digits"):
        typst(q1, float_digits=0)
    assert typst(sp.eye(2), mat_delim="[") == 'mat(delim: "[", 1, 0; 0, 1)'
    assert typst(sp.eye(1), mat_delim="") == "mat(delim: #none, 1)"
    assert typst(q1, symbol_names={q1: "theta"}) == "theta"
    assert typst(q1 / 2, fold_short_frac=True) == "q_1 slash 2"


def test_unknown_types_become_escaped_text():
    class Weird(sp.Basic):
        def __str__(self):
            return 'weird "$ #x" \\'

    out = TypstPrinter().doprint(Weird())
    assert out == '"weird \\"$ #x\\" \\\\"'


def test_multiletter_names_are_quoted_never_identifiers():
    # a bare multi-letter word in Typst math is a variable look-up: must be text
    assert typst(sp.Symbol("speed")) == '"speed"'
    assert typst(sp.Function("foo")(q1)) == 'op("foo") (q_1)'
    assert typst(sp.Symbol('x"#')) == '"x\\"#"'


def test_typst_string_escapes():
    assert typst_string('a"b\\c') == '"a\\"b\\\\c"'
    assert typst_string("x\ny\x00z") == '"x yz"'


# -- independent check: everything printed compiles -----------------------------
def _exam_expressions():
    c2 = m2 * q2 * dq1 ** 2
    M = sp.Matrix([[I1 + I2 + m2 * q2 ** 2, 0], [0, m2]])
    return [e for e, _ in EXPECTED] + [
        M, M.inv(), sp.Matrix([2 * m2 * q2 * dq1 * dq2, -c2]),
        sp.Matrix([m2 * g0 * sp.sin(alpha) * q2 * sp.cos(q1), m2 * g0 * sp.sin(alpha) * sp.sin(q1)]),
        sp.Array([[[0, m2 * q2], [m2 * q2, 0]], [[-m2 * q2, 0], [0, 0]]]),
        sp.Matrix(0, 0, []), sp.Array([q1, q2, 3]),
        sp.Matrix([[sp.Min(q1, q2), sp.Function("f")(q1, q2)], [sp.atan2(q1, q2), 1]]),
        sp.Integral(q1 ** 2, (q1, 0, L2)), sp.Sum(q1 ** t, (t, 0, 5)),
        sp.Subs(q1 ** 2, q1, 1), sp.Derivative(sp.Function("q1")(t), t, 2),
        sp.Function("x_i")(t), sp.Symbol("x_ab2"), sp.Symbol("x\ny"),
        sp.And(q1 < 1, q2 > 0), sp.Or(q1 < 1, sp.Not(q2 > 0)), sp.zoo,
        sp.Piecewise((sp.Matrix([1, 2]), q1 < 0), (sp.Matrix([0, 0]), True)),
        ddq1 * (I1 + m2 * q2 ** 2) + 2 * m2 * q2 * dq1 * dq2 - tau,
        (tau * (m2 * d_c2) + F * L2) / (I1 * m2 + I2 * m2 + m2 ** 2 * q2 ** 2),
        sp.Float(-3.25e-9) * q1, sp.sign(q1), sp.floor(q1), sp.ceiling(q2), sp.log(q1),
        sp.asin(q1), sp.tanh(q2) ** 3, sp.sqrt(sp.sin(q1) ** 2 + 1) ** 3,
    ]


def test_every_printed_form_compiles():
    """One document with every form; typst raises on the first invalid one."""
    import typst as typst_pkg

    exprs = _exam_expressions()
    body = "\n".join(f"$ {typst(e)} $" for e in exprs)
    doc = f'#set page(width: 20cm, height: auto)\n{body}\n'
    pdf = typst_pkg.compile(doc.encode(), ignore_system_fonts=True)
    assert pdf.startswith(b"%PDF")


@pytest.mark.parametrize("i", range(0, 8))
def test_forms_compile_one_by_one_for_a_clear_message(i):
    # a few of them alone, so a failure names the form (the full set runs above)
    import typst as typst_pkg

    e = _exam_expressions()[-8:][i]
    typst_pkg.compile(f"$ {typst(e)} $".encode(), ignore_system_fonts=True)


def test_a_power_of_numbers_is_printed_as_written():
    """A power tower of numbers is never evaluated by the printer (negating the product
    to print its sign once computed 5**(3**40), an integer of 10^19 bits)."""
    import typst as typst_pkg

    tower = sp.Pow(5, sp.Pow(3, 40, evaluate=False), evaluate=False)
    for e in (sp.Mul(-2, tower, q1, evaluate=False), sp.Mul(q1, tower, evaluate=False),
              sp.Eq(sp.Mul(-1, tower, q2, evaluate=False), q1, evaluate=False)):
        text = typst(e)
        assert len(text) < 200 and "40" in text, text
        typst_pkg.compile(f"$ {text} $".encode(), ignore_system_fonts=True)


# -- property: any expression tree over the exam's symbols prints to valid Typst ----
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

_LEAVES = st.one_of(
    st.sampled_from([q1, q2, dq1, dq2, ddq1, ddq2, I1, I2, m2, d_c2, L2, g0, alpha, tau, F,
                     Tmax, t, sp.pi, sp.E, sp.I, sp.oo]),
    st.integers(-5, 5).map(sp.Integer),
    st.fractions(max_denominator=7).map(lambda f: sp.Rational(f.numerator, f.denominator)),
    st.floats(-1e6, 1e6, allow_nan=False).map(sp.Float),
    st.text(min_size=1, max_size=6).map(sp.Symbol),  # arbitrary, possibly hostile, names
)

# unevaluated trees: sympy does no work (fast), and the printer meets every
# shape (a number in the middle of a product, a sum inside a sum, x**-1 ...)
_UNARY = [lambda x: sp.sin(x, evaluate=False), lambda x: sp.cos(x, evaluate=False),
          lambda x: sp.exp(x, evaluate=False), lambda x: sp.Abs(x, evaluate=False),
          lambda x: sp.log(x, evaluate=False), lambda x: sp.Mul(-1, x, evaluate=False),
          lambda x: sp.Pow(x, -1, evaluate=False), lambda x: sp.Pow(x, 2, evaluate=False),
          lambda x: sp.Pow(x, sp.Rational(1, 2), evaluate=False),
          lambda x: sp.Pow(x, sp.Rational(-3, 2), evaluate=False),
          lambda x: sp.Derivative(x, q1, evaluate=False)]
_BINARY = [lambda a, b: sp.Add(a, b, evaluate=False), lambda a, b: sp.Mul(a, b, evaluate=False),
           lambda a, b: sp.Add(a, sp.Mul(-1, b, evaluate=False), evaluate=False),
           lambda a, b: sp.Mul(a, sp.Pow(b, -1, evaluate=False), evaluate=False),
           lambda a, b: sp.Min(a, b, evaluate=False), lambda a, b: sp.Max(a, b, evaluate=False),
           lambda a, b: sp.Pow(a, b, evaluate=False), lambda a, b: sp.atan2(a, b, evaluate=False)]


def _combine(children):
    unary = st.tuples(st.sampled_from(_UNARY), children).map(lambda p: p[0](p[1]))
    binary = st.tuples(st.sampled_from(_BINARY), children, children).map(lambda p: p[0](p[1], p[2]))
    return st.one_of(unary, binary)


_SCALARS = st.recursive(_LEAVES, _combine, max_leaves=8)
_EXPRS = st.one_of(
    _SCALARS,
    st.tuples(_SCALARS, _SCALARS).map(lambda p: sp.Matrix([[p[0], p[1]], [p[1], p[0]]])),
    st.tuples(_SCALARS, _SCALARS).map(lambda p: sp.Tuple(*p)),
    st.tuples(_SCALARS, _SCALARS).map(lambda p: sp.Eq(p[0], p[1], evaluate=False)),
    st.tuples(_SCALARS, _SCALARS).map(
        lambda p: sp.Piecewise((p[0], sp.Lt(p[0], p[1], evaluate=False)), (p[1], True),
                               evaluate=False)),
)


# derandomized, so the suite's run is one run (--hypothesis-seed=N draws others: seeds
# 1 to 20 pass); seed 9 found the printer evaluating a power tower into an integer of
# billions of bits (23 GB), fixed: test_a_power_of_numbers_is_printed_as_written
@settings(max_examples=8, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow,
                                                                HealthCheck.filter_too_much])
@given(st.lists(_EXPRS, min_size=15, max_size=15))
def test_random_expressions_compile(exprs):
    import typst as typst_pkg

    body = "\n".join(f"$ {typst(e)} $" for e in exprs)
    try:
        typst_pkg.compile(f"#set page(width: 30cm, height: auto)\n{body}\n".encode(),
                          ignore_system_fonts=True)
    except typst_pkg.TypstError as err:  # name the offending form in the failure
        bad = []
        for e in exprs:
            try:
                typst_pkg.compile(f"$ {typst(e)} $".encode(), ignore_system_fonts=True)
            except typst_pkg.TypstError:
                bad.append((sp.srepr(e), typst(e)))
        raise AssertionError(f"{err}: {bad}") from err
