"""LaTeX answers: the exam's spellings map to the documented symbols; the same limits as text."""

import time

import pytest
import sympy as sp

from robocheck.analyses.core.symbols import F, I1, I2, L2, Fmax, Tmax, alpha, d_c2, ddq2, dq1, dq2, g0, m2, q1, q2, tau
from robocheck.analyses.grading.latex import parse_latex_answer
from robocheck.analyses.grading.parse import ParseError

READ = {
    "M as pmatrix": (r"\begin{pmatrix} I_1 + I_2 + m_2 q_2^2 & 0 \\ 0 & m_2 \end{pmatrix}",
                     sp.Matrix([[I1 + I2 + m2 * q2**2, 0], [0, m2]])),
    "Coriolis entry": (r"2 m_2 q_2 \dot{q}_1 \dot{q}_2", 2 * m2 * q2 * dq1 * dq2),
    "dots in other spellings": (r"\dot q_1 + \dot{q_2} + \ddot{q}_{2}", dq1 + dq2 + ddq2),
    "qdd0 second entry": (r"\frac{F - m_2 g_0 \sin\alpha \sin q_1}{m_2}",
                          (F - m2 * g0 * sp.sin(alpha) * sp.sin(q1)) / m2),
    "q2_min": (r"-d_{c2}", -d_c2),
    "q2_max root": (r"-\frac{L_2}{2} + \sqrt{\left(\frac{L_2}{2}\right)^2 + \frac{I_1}{m_2} + \frac{L_2^2}{12}}",
                    -L2 / 2 + sp.sqrt(L2**2 / 4 + I1 / m2 + L2**2 / 12)),
    "H with the bounds": (r"\frac{F_{max}^2}{m_2^2} + T_{\max}^2", Fmax**2 / m2**2 + Tmax**2),
    "trig squared": (r"\sin^2(q_1) + \cos^{2} q_1", sp.sin(q1)**2 + sp.cos(q1)**2),
    "a function call closed off": (r"\cos\left(q_1\right) \tau", sp.cos(q1) * tau),
    "pi and decimals": (r"0.5 \pi", sp.pi / 2),
}


@pytest.mark.parametrize("text, expected", READ.values(), ids=READ.keys())
def test_the_exam_spellings_read_to_the_documented_symbols(text, expected):
    assert parse_latex_answer(text) == expected


@pytest.fixture(scope="module", autouse=True)
def lark_grammar_built():
    # the Lark grammar is built on the first LaTeX answer of a process (about 0.8 s here, once);
    # the limits below are on reading an answer, so that one-time cost is paid first
    parse_latex_answer("q_1")


HOSTILE = {
    "tower": r"10^{10^{10}}",
    "big exponent": r"2^{100}",
    "integral": r"\int x dx",
    "input": r"\input{/etc/passwd}",
    "factorial": r"x!",
    "unknown name": r"x + y",
    "division by zero": r"\frac{1}{0}",
    "long": "q_1 + " * 500,
    "deep": "{" * 200 + "q_1" + "}" * 200,
    "giant number": "1" * 40,
    "comparison": r"q_1 \leq 2",
    "environment": r"\begin{verbatim} x \end{verbatim}",
    "not text": 3,
}


@pytest.mark.parametrize("text", HOSTILE.values(), ids=HOSTILE.keys())
def test_hostile_latex_is_refused_fast(text):
    start = time.perf_counter()
    with pytest.raises(ParseError):
        parse_latex_answer(text)
    assert time.perf_counter() - start < 1.0


def test_a_long_latex_answer_is_refused_before_the_slow_parser_runs():
    start = time.perf_counter()
    with pytest.raises(ParseError, match="LaTeX answer longer than 300 characters"):
        parse_latex_answer(r"\frac{q_1}{q_2} + " * 30)
    assert time.perf_counter() - start < 0.05


def test_an_ambiguous_reading_is_refused_with_a_hint():
    # the Lark grammar reads "\sin(\alpha) \cdot q_2" both as sin(alpha*q2) and sin(alpha)*q2
    with pytest.raises(ParseError, match="ambiguous"):
        parse_latex_answer(r"m_2 g_0 \sin(\alpha) \cdot q_2 \cos(q_1)")
