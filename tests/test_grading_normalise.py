"""One typing rule for every key: unicode, a leading name, norms, juxtaposition, prose.

Expected objects are built from the documented symbols by hand, or are the official
text answers read by the strict text parsers.
"""

import time

import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from robocheck.analyses.core.symbols import F, I1, I2, L2, alpha, d_c2, dq1, dq2, g0, m2, q1, q2, tau
from robocheck.analyses.grading.normalise import canonical_name, normalise_unicode, strip_leading_name
from robocheck.analyses.grading.parse import ParseError, parse_answer
from robocheck.analyses.grading.submission import Latex

M_REF = sp.Matrix([[I1 + I2 + m2 * q2**2, 0], [0, m2]])
G_REF = sp.Matrix([m2 * g0 * sp.sin(alpha) * q2 * sp.cos(q1), m2 * g0 * sp.sin(alpha) * sp.sin(q1)])

UNICODE = {
    "Greek": ("q2_min", "τ/α", tau / alpha),
    "Greek pi": ("q2_min", "π·L2", sp.pi * L2),
    "subscript digits": ("q2_min", "m₂ q₂", m2 * q2),
    "superscript digits": ("q2_min", "q₂² + q1³", q2**2 + q1**3),
    "superscript minus": ("q2_min", "m₂⁻¹", 1 / m2),
    "middle dot": ("q2_min", "m2·q2", m2 * q2),
    "dot operator": ("q2_min", "m2⋅q2", m2 * q2),
    "times sign": ("q2_min", "2×m2", 2 * m2),
    "minus sign": ("q2_min", "−d_c2", -d_c2),
    "en and em dashes": ("q2_min", "L2 – d_c2 — q1", L2 - d_c2 - q1),
    "fullwidth": ("q2_min", "ｑ１ ＋ ｑ2", q1 + q2),
    "mathematical bold": ("q2_min", "𝐪1 + 𝐦2", q1 + m2),
    "mathematical italic": ("q2_min", "𝑞1", q1),
    "mathematical bold Greek": ("q2_min", "𝛂", alpha),
    "no-break and thin spaces": ("q2_min", "m2\u00a0*\u2009q2\u202f+\u2003q1", m2 * q2 + q1),
    "zero-width space": ("q2_min", "q\u200b1", q1),
    "all at once, g": ("g", "m₂·g₀·sin(α)·[q₂·cos(q₁), sin(q₁)]", G_REF),
}


@pytest.mark.parametrize("key, text, expected", UNICODE.values(), ids=UNICODE.keys())
def test_each_unicode_class_reads_by_the_table(key, text, expected):
    assert parse_answer(key, text) == expected


def test_unicode_in_conditions_and_laws():
    assert parse_answer("trans_AC", "‖r‖ ≥ r_severe") == parse_answer("trans_AC", "norm_r >= r_severe")
    assert parse_answer("trans_AB", "r_mild ≤ ‖r‖ < r_severe") == \
        parse_answer("trans_AB", "r_mild <= norm_r < r_severe")
    assert parse_answer("trans_AB", "‖r‖ ⩾ r_mild ∧ ‖r‖ < r_severe") == \
        parse_answer("trans_AB", "norm_r >= r_mild and norm_r < r_severe")
    assert parse_answer("tau_B", "J_pᵀ Λ J_p") == parse_answer("tau_B", "J_p.T @ Lambda @ J_p")
    assert parse_answer("tau_C", "τ_C = g + K_r·r") == parse_answer("tau_C", "g + K_r @ r")


def test_unicode_in_latex_answers_follows_the_same_table():
    assert parse_answer("q2_min", Latex("\\frac{τ}{m₂}")) == tau / m2
    assert parse_answer("trans_BA", Latex("‖r‖ < r_{low}")) == parse_answer("trans_BA", "norm_r < r_low")
    assert parse_answer("trans_AC", Latex("\\|r\\| ≥ r_{severe}")) == parse_answer("trans_AC", "norm_r >= r_severe")


REFUSED_CHARS = {
    "not equal": ("trans_BA", "norm_r ≠ r_low", "not a condition of this exam: use < <= > >="),
    "or": ("trans_BA", "norm_r < r_low ∨ norm_r > r_severe", "'∨' (or) is not read"),
    "approximately": ("q2_min", "q2 ≈ 0", "write the exact value"),
    "an arrow": ("q2_min", "q1 → q2", "has no reading in an answer"),
    "a CJK character": ("q2_min", "q1 + 中", "has no reading in an answer"),
}


@pytest.mark.parametrize("key, text, message", REFUSED_CHARS.values(), ids=REFUSED_CHARS.keys())
def test_a_character_without_reading_is_refused_saying_why(key, text, message):
    with pytest.raises(ParseError, match=message.replace("(", r"\(").replace(")", r"\)")) as info:
        parse_answer(key, text)
    assert "\n" not in info.value.reason


def test_python_identifier_normalisation_is_not_the_rule():
    # before: fullwidth letters reached ast, which NFKC-normalised them silently, while
    # other characters were refused; now the table decides, before any parser
    assert normalise_unicode("ｑ1") == "q1"
    assert normalise_unicode("𝐪1") == "q1"
    assert normalise_unicode("α") == "alpha"
    assert normalise_unicode("q²") == "q^2"  # not NFKC's q2: a superscript is a power


# -- a leading name

ACCEPTED = {
    "M =": ("M", "M = [[I1 + I2 + m2*q2^2, 0], [0, m2]]", M_REF),
    "M(q) =": ("M", "M(q) = [[I1 + I2 + m2*q2^2, 0], [0, m2]]", M_REF),
    "M :=": ("M", "M := [[I1 + I2 + m2*q2^2, 0], [0, m2]]", M_REF),
    "c(q, dq) =": ("c", "c(q, dq) = [2*m2*q2*dq1*dq2, -m2*q2*dq1^2]",
                   sp.Matrix([2 * m2 * q2 * dq1 * dq2, -m2 * q2 * dq1**2])),
    "ddq(0) =": ("qdd0", "ddq(0) = [tau/(I1 + I2 + m2*q2^2), F/m2]", sp.Matrix([tau / (I1 + I2 + m2 * q2**2), F / m2])),
    "I1/I2 =": ("crossover_ratio", "I1/I2 = 23", sp.Integer(23)),
    "crossover_ratio =": ("crossover_ratio", "crossover_ratio = 23", sp.Integer(23)),
    "q2_min^* =": ("q2_min", "q2_min^* = -d_c2", -d_c2),
    "q2 =": ("q2_max", "q2 = L2", L2),
    "LaTeX q_2^* =": ("q2_min", Latex(r"q_2^* = -d_{c2}"), -d_c2),
    "unicode name": ("q2_min", "q₂,min = −d_c2", -d_c2),
    "LaTeX ddot q_0": ("qdd0", Latex(r"\ddot{q}_0 = \begin{pmatrix} \tau/(I_1 + I_2 + m_2 q_2^2) \\ F/m_2 \end{pmatrix}"),
                       sp.Matrix([tau / (I1 + I2 + m2 * q2**2), F / m2])),
    "LaTeX norm squared": ("pdd0_norm2", Latex(r"\|\ddot{p}_0\|^2 = \frac{F^2}{m_2^2}"), F**2 / m2**2),
    "LaTeX frac I1 I2": ("crossover_ratio", Latex(r"\frac{I_1}{I_2} = 23"), sp.Integer(23)),
    "LaTeX q^*_{2,min}": ("q2_min", Latex(r"q_{2,\min}^{*} = -d_{c2}"), -d_c2),
}


@pytest.mark.parametrize("key, raw, expected", ACCEPTED.values(), ids=ACCEPTED.keys())
def test_a_leading_name_of_the_asked_quantity_is_dropped(key, raw, expected):
    assert parse_answer(key, raw) == expected


def test_a_leading_name_on_laws_and_conditions():
    official = parse_answer("tau_C", "g + K_r @ r")
    for text in ("tau_C = g + K_r @ r", "tau = g + K_r @ r"):
        assert parse_answer("tau_C", text) == official
    for latex in (r"\tau_C = g + K_r r", r"\tau_{C} = g + K_r r", r"\tau = g(q) + K_r r"):
        assert parse_answer("tau_C", Latex(latex)) == official
    assert parse_answer("rdot", Latex(r"\dot{r} = K (\tau_c - r)")) == parse_answer("rdot", "K @ (tau_c - r)")
    assert parse_answer("rdot", "dr/dt = K @ (tau_c - r)") == parse_answer("rdot", "K @ (tau_c - r)")
    assert parse_answer("trans_AC", "trans_AC = norm_r >= r_severe") == parse_answer("trans_AC", "norm_r >= r_severe")


REFUSED_NAMES = {
    "another key's name": ("M", "c = [0, 0]", "the answer to M starts with \"c =\""),
    "tau_A on tau_C": ("tau_C", "tau_A = g + K_r @ r", "the answer to tau_C starts with \"tau_A =\""),
    "an equation": ("q2_min", "q2 + d_c2 = 0", "write the value alone, or q2_min = ..."),
    "LaTeX other name": ("tau_C", Latex(r"\tau_B = g"), "names accepted: tau_C, tau"),
    "nothing after": ("M", "M =", "nothing after"),
    "case matters": ("c", "C = [0, 0]", "the answer to c starts with"),
}


@pytest.mark.parametrize("key, raw, message", REFUSED_NAMES.values(), ids=REFUSED_NAMES.keys())
def test_a_leading_name_that_is_not_the_asked_quantity_is_refused_naming_the_expected(key, raw, message):
    with pytest.raises(ParseError, match=message.replace("(", r"\(").replace(")", r"\)").replace(".", r"\.")):
        parse_answer(key, raw)


def test_every_key_declares_its_names_once_in_the_pack_and_they_canonicalise_apart():
    from robocheck.analyses.grading.keys import KEYS

    seen = {}
    for key in KEYS.values():
        assert key.names and key.name in key.names, key.name
        for name in key.names:
            c = canonical_name(name)
            # one canonical name means one quantity (tau is shared by the three laws, q2
            # by its minimiser and maximiser, and nothing else)
            if c in seen and c not in ("tau", "q2"):
                assert seen[c] == key.name, (name, seen[c], key.name)
            seen[c] = key.name


def test_comparisons_are_kept_apart_from_a_leading_name():
    # <=, >=, == are never a leading "NAME ="
    assert strip_leading_name("norm_r >= r_mild", "trans_AB", ("trans_AB",)) == "norm_r >= r_mild"
    assert strip_leading_name("r_mild <= norm_r", "trans_AB", ("trans_AB",)) == "r_mild <= norm_r"


# -- norms

@pytest.mark.parametrize("text", ["norm(r) < r_low", "||r|| < r_low", "|r| < r_low", "‖r‖ < r_low",
                                  "norm_r < r_low", "‖ r ‖ < r_low", "norm( r ) < r_low"])
def test_every_spelling_of_the_norm_is_norm_r(text):
    assert parse_answer("trans_BA", text) == parse_answer("trans_BA", "norm_r < r_low")


# -- juxtaposition

JUXTAPOSED = {
    "numbers and names": ("q2_min", "2 m2 q2", "2*m2*q2"),
    "a power": ("q2_min", "m2 q2^2", "m2*q2**2"),
    "before parentheses": ("q2_min", "2(q2 + d_c2)", "2*(q2 + d_c2)"),
    "between parentheses": ("q2_min", "(q2 + d_c2)(q2 - d_c2)", "(q2 + d_c2)*(q2 - d_c2)"),
    "after a call": ("q2_min", "sin(q1) cos(q1)", "sin(q1)*cos(q1)"),
    "inside a vector": ("c", "[2 m2 q2 dq1 dq2, -m2 q2 dq1^2]", "[2*m2*q2*dq1*dq2, -m2*q2*dq1**2]"),
    "a law: the matrix product": ("tau_C", "g + K_r r", "g + K_r @ r"),
    "a law: a number scales": ("tau_C", "g + 2 K_r r", "g + 2*K_r @ r"),
    "a law: M(q) is M": ("tau_A", "M(q) inv(J) (ddx_d - Jdot dq) + C(q, dq) dq + g(q) + tau_f(dq)",
                         "M @ inv(J) @ (ddx_d - Jdot @ dq) + C @ dq + g + tau_f"),
    "a law: transposes": ("tau_B", "J_p.T Lambda J_p", "J_p.T @ Lambda @ J_p"),
    "a condition": ("trans_BA", "norm_r < 0.5 (r_low + r_mild)", "norm_r < 0.5*(r_low + r_mild)"),
    "a law: ^T and ^-1 as in LaTeX": ("tau_B", "(I - J_p^T Lambda J_p M^-1) tau_0",
                                      "(I - J_p.T @ Lambda @ J_p @ inv(M)) @ tau_0"),
    "a law: ^(-1) and ^{T}": ("tau_B", "J_p^{T} Lambda J_p M^(-1) tau_0", "J_p.T @ Lambda @ J_p @ inv(M) @ tau_0"),
    "a law: unicode transpose and inverse": ("tau_B", "J_pᵀ Λ J_p M⁻¹ τ_0", "J_p.T @ Lambda @ J_p @ inv(M) @ tau_0"),
    "a condition: &&": ("trans_AB", "||r|| >= r_mild && ||r|| < r_severe", "norm_r >= r_mild and norm_r < r_severe"),
}


@pytest.mark.parametrize("key, text, twin", JUXTAPOSED.values(), ids=JUXTAPOSED.keys())
def test_juxtaposition_is_a_product_on_every_key(key, text, twin):
    assert parse_answer(key, text) == parse_answer(key, twin)


def test_juxtaposition_has_limits_that_say_what_to_write():
    # a function before one plain atom takes it (sin q1 is sin(q1)); before a product of
    # atoms it is ambiguous and refused, saying what to write
    assert parse_answer("q2_min", "sin q1") == parse_answer("q2_min", "sin(q1)")
    with pytest.raises(ParseError, match=r"sin is a function: write sin\(q1\)"):
        parse_answer("q2_min", "sin q1 q2")
    # a forgotten comma between rows is not a product
    with pytest.raises(ParseError):
        parse_answer("M", "[[m2, 0] [0, m2]]")
    # keywords are never operands
    with pytest.raises(ParseError):
        parse_answer("q2_min", "q1 if q2 else q1")


# -- what is still refused says what to write instead

STILL_REFUSED = {
    "a comparison for a value": ("crossover_ratio", "I1 > 23*I2",
                                 "a comparison is not an answer to crossover_ratio: write its value alone, "
                                 "or I1/I2 = value"),
    "prose": ("M", "the mass matrix is diagonal", "this reads as prose"),
    "prose before a formula": ("q2_min", "the minimum is at q2 = -d_c2", "this reads as prose"),
    "prose in LaTeX": ("q2_min", Latex(r"\text{the minimum is } -d_{c2}"), "reads as prose"),
    "not before an and": ("trans_AB", "not (norm_r < r_mild or norm_r >= r_severe)",
                          "write the comparison the other way round"),
    "not before a chain": ("trans_AB", "not r_mild <= norm_r < r_severe", "write the comparison the other way round"),
    "not in LaTeX before a chain": ("trans_AB", Latex(r"\lnot r_{mild} \le \|r\| < r_{severe}"),
                                    "write the comparison the other way round"),
    "not on an Exercise 1 key": ("q2_min", "not q1 < 2", "not"),
    "a ratio the other way up": ("crossover_ratio", "I2 = I1/23", "or I1/I2 = ..."),
}


@pytest.mark.parametrize("key, raw, message", STILL_REFUSED.values(), ids=STILL_REFUSED.keys())
def test_what_is_still_refused_says_what_to_write(key, raw, message):
    with pytest.raises(ParseError) as info:
        parse_answer(key, raw)
    assert message in info.value.reason
    assert "\n" not in info.value.reason


NOT = {
    "text": ("trans_AC", "not norm_r < r_severe", "norm_r >= r_severe"),
    "text, parenthesised": ("trans_BA", "not (norm_r >= r_low)", "norm_r < r_low"),
    "text, inside an and": ("trans_AB", "norm_r >= r_mild and not norm_r >= r_severe",
                            "norm_r >= r_mild and norm_r < r_severe"),
    "unicode": ("trans_AC", "¬(‖r‖ < r_severe)", "norm_r >= r_severe"),
    "LaTeX lnot": ("trans_AC", Latex(r"\lnot (\|r\| < r_{severe})"), "norm_r >= r_severe"),
    "LaTeX neg": ("trans_BA", Latex(r"\neg \|r\| \ge r_{low}"), "norm_r < r_low"),
    "LaTeX text not": ("trans_BA", Latex(r"\text{not}\ \|r\| > r_{low}"), "norm_r <= r_low"),
}


@pytest.mark.parametrize("key, raw, turned", NOT.values(), ids=NOT.keys())
def test_not_before_one_comparison_is_that_comparison_turned_round(key, raw, turned):
    # the same set of ||r|| values (the reals are ordered): the examiner gives it full marks
    from robocheck.analyses.grading.conditions import parse_condition

    assert parse_answer(key, raw) == parse_condition(turned)


@pytest.mark.parametrize("raw", ["I1 = 23*I2", "I1 = 23 I2", Latex(r"I_1 = 23 I_2"), Latex(r"I_{1} = 23\,I_{2}")])
def test_a_ratio_stated_as_an_equation_is_its_value(raw):
    # the pack names the quantity I1/I2; "I1 = 23*I2" states it (the examiner: full marks)
    assert parse_answer("crossover_ratio", raw) == 23


def test_diag_is_read_as_a_diagonal_matrix():
    assert parse_answer("M", "M = diag(I1 + I2 + m2 q2^2, m2)") == M_REF
    assert parse_answer("M", Latex(r"\operatorname{diag}(I_1 + I_2 + m_2 q_2^2, m_2)")) == M_REF


# -- property: the rule never lets anything through that a parser would not build, and
#    never raises anything but ParseError, fast

_ALPHABET = st.sampled_from(list("q12 +-*/^()[],.=<>|_\\{}&αβτ₁²·×≤≥−ｑ𝐪‖ \u00a0") +
                            ["m2", "d_c2", "norm_r", "r_low", "\\frac", "\\sin", "\\|", "\\left(",
                             "\\right)", "\\begin{pmatrix}", "\\end{pmatrix}", "\\\\", "K_r", "M(q)",
                             "sin", "and", "not", "lambda", "__import__", "'os'"])


@settings(max_examples=300, deadline=None)
@given(st.lists(_ALPHABET, max_size=40).map("".join),
       st.sampled_from(["q2_min", "g", "M", "tau_C", "tau_B", "trans_AB", "trans_BA"]),
       st.booleans())
def test_any_typed_text_is_read_or_refused_with_one_line(text, key, latex):
    start = time.perf_counter()
    try:
        parse_answer(key, Latex(text) if latex else text)
    except ParseError as exc:
        assert exc.reason and "\n" not in exc.reason
        for name in ("Error:", "Exception", "Traceback"):
            assert name not in exc.reason
    assert time.perf_counter() - start < 1.0


CODE = {
    "numpy function": ("g", "[m2*g0*np.sin(alpha)*q2*np.cos(q1), m2*g0*np.sin(alpha)*np.sin(q1)]",
                       "[m2*g0*sin(alpha)*q2*cos(q1), m2*g0*sin(alpha)*sin(q1)]"),
    "math and sympy": ("q2_max", "-L2/2 + math.sqrt(L2**2/3 + I1/m2)", "-L2/2 + sqrt(L2**2/3 + I1/m2)"),
    "numpy.linalg in a law": ("tau_C", "g + K_r @ np.linalg.inv(M) @ M @ r", "g + K_r @ inv(M) @ M @ r"),
    "MATLAB matrix": ("M", "[I1 + I2 + m2*q2^2, 0; 0, m2]", "[[I1 + I2 + m2*q2^2, 0], [0, m2]]"),
    "MATLAB column": ("c", "[2*m2*q2*dq1*dq2; -m2*q2*dq1^2]", "[2*m2*q2*dq1*dq2, -m2*q2*dq1^2]"),
    "MATLAB rows of calls": ("g", "[m2*g0*sin(alpha)*q2*cos(q1); m2*g0*sin(alpha)*sin(q1)]",
                             "[m2*g0*sin(alpha)*q2*cos(q1), m2*g0*sin(alpha)*sin(q1)]"),
    "MATLAB rows with spaces": ("M", "[I1 + I2 + m2*q2^2 0; 0 m2]", "[[I1 + I2 + m2*q2^2, 0], [0, m2]]"),
    "MATLAB column, a sign against its entry": ("c", "[2*m2*q2*dq1*dq2; -m2*q2*dq1^2]",
                                                "[2*m2*q2*dq1*dq2, -m2*q2*dq1^2]"),
    "MATLAB transpose": ("tau_B", "J_p'*Lambda*(ddp_d - Jdot_p*dq) + (I - J_p'*Lambda*J_p*inv(M))*tau_0",
                         "J_p.T @ Lambda @ (ddp_d - Jdot_p @ dq) + (I - J_p.T @ Lambda @ J_p @ inv(M)) @ tau_0"),
}


@pytest.mark.parametrize("key, typed, plain", CODE.values(), ids=CODE.keys())
def test_code_spellings_read_as_the_text_syntax(key, typed, plain):
    """Rule 6: what students copy from a notebook or MATLAB is the same answer."""
    assert parse_answer(key, typed) == parse_answer(key, plain)


@pytest.mark.parametrize("key, typed", [
    ("M", "np.__import__('os')"), ("M", "np.linalg.inv(q1)"), ("tau_C", "np.system('true')"),
    ("M", "[q1, q2; q1]"), ("M", "[q1, q2; q1; ]"), ("trans_BA", "norm_r' < r_low"),
])
def test_code_spellings_open_no_door(key, typed):
    # the rewrite ends in the same whitelists: a module prefix before anything else, a
    # ragged MATLAB matrix, a quote outside a law are still refused, in one line
    with pytest.raises(ParseError) as info:
        parse_answer(key, typed)
    assert "\n" not in info.value.reason


def test_an_answer_of_another_shape_is_incorrect_and_on_the_review_list():
    """A row written MATLAB-style without ';' ([a -b]) reads as one entry: the shape differs
    from the question's, which may be a notation read otherwise -- 0 points, and the teacher
    is asked to look (needs_review, with the reason)."""
    from robocheck.analyses.grading.grade import judge_answer

    j = judge_answer("c", "[2*m2*q2*dq1*dq2 -m2*q2*dq1^2]", 2.0)
    assert j.verdict.value == "incorrect" and j.score == 0 and j.needs_review
    assert "shape 1x1" in j.evidence["review"]
    assert not judge_answer("c", "[2*m2*q2*dq1*dq2, -m2*q2*dq1^2]", 2.0).needs_review


INTERVALS = {
    "text": ("trans_AB", "||r|| in [r_mild, r_severe)", "r_mild <= norm_r < r_severe"),
    "unicode": ("trans_AB", "‖r‖ ∈ [r_mild, r_severe)", "r_mild <= norm_r < r_severe"),
    "open above": ("trans_AC", "norm_r in [r_severe, inf)", "r_severe <= norm_r"),
    "both open": ("trans_AB", "norm_r in (r_mild, r_severe)", "r_mild < norm_r < r_severe"),
    "closed above": ("trans_AB", "norm_r in (r_mild, r_severe]", "r_mild < norm_r <= r_severe"),
    "LaTeX": ("trans_AB", Latex(r"\|r\| \in [r_{mild}, r_{severe})"), "r_mild <= norm_r < r_severe"),
    "LaTeX, left right and infinity": ("trans_AC", Latex(r"\left\| r \right\| \in \left[ r_{severe}, \infty \right)"),
                                       "r_severe <= norm_r"),
}


@pytest.mark.parametrize("key, typed, plain", INTERVALS.values(), ids=INTERVALS.keys())
def test_a_condition_written_as_an_interval_is_its_comparisons(key, typed, plain):
    """||r|| in [a, b): a square bracket includes its end, a round one excludes it."""
    from robocheck.analyses.grading.conditions import parse_condition

    assert parse_answer(key, typed) == parse_condition(plain)


SPELLED = {
    "underscored indices": ("M", "[[I_1 + I_2 + m_2*q_2^2, 0], [0, m_2]]", "[[I1 + I2 + m2*q2^2, 0], [0, m2]]"),
    "dots written out": ("c", "[2*m2*q2*q1dot*q2_dot, -m2*q2*qdot1^2]", "[2*m2*q2*dq1*dq2, -m2*q2*dq1^2]"),
    "a combining dot": ("c", "[2 m2 q2 q\u03071 q\u03072, \u2212m2 q2 q\u03071\u00b2]", "[2*m2*q2*dq1*dq2, -m2*q2*dq1^2]"),
    "a subscript ends its name": ("pdd0_norm2", "F\u00b2/m\u2082\u00b2 + \u03c4\u00b2(q\u2082+d_c2)\u00b2/(I\u2081+I\u2082+m\u2082q\u2082\u00b2)\u00b2",
                                  "F**2/m2**2 + tau**2*(q2 + d_c2)**2/(I1 + I2 + m2*q2**2)**2"),
    "a function before one atom": ("g", "[m2*g0*sin(alpha)*q2*cos q1, m2*g0*sin(alpha)*sin q1]",
                                   "[m2*g0*sin(alpha)*q2*cos(q1), m2*g0*sin(alpha)*sin(q1)]"),
    "a factor before a bracket": ("g", "m2 g0 sin(alpha) [q2 cos(q1), sin(q1)]",
                                  "[m2*g0*sin(alpha)*q2*cos(q1), m2*g0*sin(alpha)*sin(q1)]"),
}


@pytest.mark.parametrize("key, typed, plain", SPELLED.values(), ids=SPELLED.keys())
def test_spellings_of_the_exam_s_names_are_the_names(key, typed, plain):
    assert parse_answer(key, typed) == parse_answer(key, plain)


def test_a_spelling_that_is_not_a_name_stays_unknown():
    # only a token whose alias is one of the key's names changes: q3dot, x_1 stay refused
    for typed in ("q3dot*q1", "x_1 + q1", "[m2 g0, 0] [0, 1]"):
        with pytest.raises(ParseError):
            parse_answer("q2_min", typed)
