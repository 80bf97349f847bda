"""Exercise 1 judging: a fixture table of answers with the verdicts the exam gives them.

Expected answers are written here from the exam and its solution (eqs. (3)-(8),
the maxima of h(q2)), never taken from the code under test.
"""

import pytest
import sympy as sp
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from robocheck.analyses.grading.exercise1 import judge_exercise1
from robocheck.analyses.grading.parse import parse_expression
from robocheck.analyses.grading.submission import Latex

# the exam's answers, by hand
EXAM = {
    "M": "[[I1 + I2 + m2*q2**2, 0], [0, m2]]",
    "c": "[2*m2*q2*dq1*dq2, -m2*q2*dq1**2]",
    "g": "[m2*g0*sin(alpha)*q2*cos(q1), m2*g0*sin(alpha)*sin(q1)]",
    "qdd0": "[(tau - m2*g0*sin(alpha)*q2*cos(q1))/(I1 + I2 + m2*q2**2), (F - m2*g0*sin(alpha)*sin(q1))/m2]",
    "pdd0_norm2": "F**2/m2**2 + (q2 + d_c2)**2*tau**2/(I1 + I2 + m2*q2**2)**2",
    "q2_min": "-d_c2",
    "q2_max": "-L2/2 + sqrt(L2**2/3 + I1/m2)",
    "crossover_ratio": "23",
}
SCALARS = ("pdd0_norm2", "q2_min", "q2_max")

TABLE = [
    # key, answer, verdict, recognised errors
    ("M", "Matrix([[m2*q2^2 + I2 + I1, 0], [0, m2]])", "correct", []),
    ("M", "[[I1 + m2*q2**2, 0], [0, m2]]", "incorrect", ["I2_forgotten"]),
    ("M", "[[I1 + I2 + m2*q2**2, m2*q2], [m2*q2, m2]]", "incorrect", ["offdiagonal_M"]),
    ("c", "[m2*q2*dq1*dq2, -m2*q2*dq1**2]", "incorrect", ["coriolis_factor_2"]),
    ("c", "[2*m2*q2*dq1*dq2, -m2*q2*dq1**2]", "correct", []),
    ("C", "[[m2*q2*dq2, m2*q2*dq1], [-m2*q2*dq1, 0]]", "correct", []),
    ("C", "[[0, 2*m2*q2*dq1], [-m2*q2*dq1, 0]]", "correct", []),   # another factorisation
    ("C", "[[m2*q2*dq2, 0], [-m2*q2*dq1, 0]]", "incorrect", ["coriolis_factor_2"]),  # C dq loses the 2
    ("g", "[-m2*g0*sin(alpha)*q2*cos(q1), -m2*g0*sin(alpha)*sin(q1)]", "incorrect", ["gravity_sign"]),
    ("g", "[m2*g0*sin(alpha)*q2*cos(q1), m2*g0*sin(alpha)*sin(q1)]", "correct", []),
    ("qdd0", "(tau - m2*g0*sin(alpha)*q2*cos(q1))/(I1 + I2 + m2*q2**2)", "incorrect", ["scalar_for_vector"]),
    ("qdd0", "[(tau - m2*g0*sin(alpha)*q2*cos(q1))/(I1 + I2 + m2*q2**2), F/m2 - g0*sin(alpha)*sin(q1)]",
     "correct", []),
    ("pdd0_norm2", "(F/m2)**2 + tau**2*((q2 + d_c2)/(I1 + I2 + m2*q2**2))**2", "correct", []),
    ("pdd0_norm2", "F**2/m2**2 + (q2 + d_c2)**2*tau**2/(I1 + m2*q2**2)**2", "incorrect", ["I2_forgotten"]),
    # alpha = 0 is what the question fixes: the general-alpha form is also right there
    ("pdd0_norm2", "(q2 + d_c2)**2*(tau - g0*m2*q2*sin(alpha)*cos(q1))**2/(I1 + I2 + m2*q2**2)**2"
                   " + (F - g0*m2*sin(alpha)*sin(q1))**2/m2**2", "correct", []),
    ("q2_min", "-d_c2", "correct", []),
    ("q2_min", "d_c2", "incorrect", []),
    ("q2_max", "-L2/2 + sqrt((L2/2)**2 + I1/m2 + L2**2/12)", "correct", ["boundary_case_ignored"]),
    ("q2_max", "(sqrt(3*L2**2 + 9*I1/m2) - 3*L2/2)/3", "correct", ["boundary_case_ignored"]),
    ("q2_max", "-d_c2 + sqrt(d_c2**2 + (I1 + I2)/m2)", "correct", ["boundary_case_ignored"]),
    ("q2_max", "Min(L2, -L2/2 + sqrt(L2**2/3 + I1/m2))", "correct", []),
    ("q2_max", "Piecewise((-L2/2 + sqrt(L2**2/3 + I1/m2), I1 <= 23*m2*L2**2/12), (L2, True))", "correct", []),
    ("q2_max", "L2/12", "incorrect", ["taylor_estimate"]),
    ("q2_max", "L2", "incorrect", []),
    ("crossover_ratio", "23", "correct", []),
    ("crossover_ratio", "L2*m2*(L2 + 2*d_c2)/I2 - 1", "correct", []),
    ("crossover_ratio", "24", "incorrect", []),
    # decimals are exact: 0.5 is 1/2; a coefficient off by 1e-10 (under the test points'
    # tolerance) is still wrong, its nonzero rational residual disproves it
    ("pdd0_norm2", "(F/m2)**2 + 1.0*tau**2*(0.5*(2*q2 + 2*d_c2)/(I1 + I2 + m2*q2**2))**2", "correct", []),
    ("pdd0_norm2", "(F/m2)**2 + 0.9999999999*tau**2*((q2 + d_c2)/(I1 + I2 + m2*q2**2))**2",
     "incorrect", []),
    ("M", "[[I1 + I2 + 1.0000000001*m2*q2**2, 0], [0, m2]]", "incorrect", []),
]


@pytest.mark.parametrize("key, answer, verdict, recognised", TABLE)
def test_fixture_table(key, answer, verdict, recognised):
    j = judge_exercise1(key, answer, 2.0)
    assert j.verdict.value == verdict, j.feedback
    assert j.evidence.get("recognised", []) == recognised
    assert j.method in ("structural", "numeric", "symbolic", "shape")


def _variant(key, text, make):
    """Apply ``make`` to the scalar, or to the first entry of a vector or matrix."""
    value = parse_expression(text)
    if isinstance(value, sp.MatrixBase):
        value = sp.Matrix(value)
        value[0] = make(value[0])
        rows = value.tolist()
        inner = [", ".join(sp.sstr(e) for e in r) for r in rows]
        return ("[" + ", ".join(f"[{r}]" for r in inner) + "]") if value.cols > 1 else \
            "[" + ", ".join(sp.sstr(r[0]) for r in rows) + "]"
    return sp.sstr(make(value))


@pytest.mark.parametrize("key", sorted(EXAM))
def test_the_reference_and_its_automatic_variants(key):
    text = EXAM[key]
    assert judge_exercise1(key, text).verdict.value == "correct"
    assert judge_exercise1(key, f"({text}) + 0" if key in SCALARS + ("crossover_ratio",) else text).score == 1.0
    assert judge_exercise1(key, _variant(key, text, lambda e: sp.Mul(sp.cos(0), e, evaluate=False))).verdict.value == "correct"
    for wrong in (lambda e: e + 1, lambda e: 2 * e):
        j = judge_exercise1(key, _variant(key, text, wrong))
        assert j.verdict.value == "incorrect", (key, j.feedback)


def test_a_wrong_entry_is_named_with_the_point_and_both_values():
    j = judge_exercise1("g", "[m2*g0*sin(alpha)*q2*cos(q1), m2*g0*sin(alpha)*cos(q1)]", 2.0)
    assert j.verdict.value == "incorrect" and j.score == 1.0 and j.method == "numeric"
    assert "g[2] is wrong" in j.feedback and "your answer gives" in j.feedback and "the reference" in j.feedback
    assert "(1 of 2 entries right)" in j.feedback


def test_latex_answers_are_judged():
    j = judge_exercise1("pdd0_norm2", Latex("\\frac{F^2}{m_2^2} + \\frac{(q_2 + d_{c2})^2}"
                                            "{(I_1 + I_2 + m_2 q_2^2)^2} \\tau^2"))
    assert j.verdict.value == "correct"


def test_hostile_answers_are_invalid():
    for text in ("__import__('os').system('true')", "q1.__class__", "(lambda: 1)()", "q1**99999",
                 "(" * 500 + "q1" + ")" * 500, "q1+" * 2000):
        assert judge_exercise1("q2_min", text).verdict.value == "unreadable"


def test_a_regrade_gives_the_same_judgement():
    a = judge_exercise1("c", "[m2*q2*dq1*dq2, -m2*q2*dq1**2]")
    b = judge_exercise1("c", "[m2*q2*dq1*dq2, -m2*q2*dq1**2]")
    assert a == b and a.evidence["seed"] == b.evidence["seed"]


# ---------------------------------------------------------------------------
# property: rewrites of a correct answer stay correct; single-term mutations do not

REWRITES = (sp.expand, sp.factor, sp.together, sp.trigsimp, sp.expand_trig, sp.cancel)
PROPERTY_KEYS = ("pdd0_norm2", "q2_max", "qdd0", "g")


def _first(key):
    value = parse_expression(EXAM[key])
    return value[0] if isinstance(value, sp.MatrixBase) else value


def _with_first(key, expr):
    """The answer text of ``key`` with ``expr`` as its scalar or first entry (vectors only here)."""
    value = parse_expression(EXAM[key])
    if isinstance(value, sp.MatrixBase):
        return "[" + ", ".join([sp.sstr(expr)] + [sp.sstr(e) for e in list(value)[1:]]) + "]"
    return sp.sstr(expr)


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.sampled_from(PROPERTY_KEYS), st.lists(st.sampled_from(REWRITES), min_size=1, max_size=2))
def test_rewritten_references_are_correct(key, rewrites):
    expr = _first(key)
    for rewrite in rewrites:
        expr = rewrite(expr)
    text = _with_first(key, expr)
    assert judge_exercise1(key, text).verdict.value == "correct", text


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.sampled_from(PROPERTY_KEYS), st.integers(0, 10), st.sampled_from(("double", "drop", "negate")))
def test_single_term_mutations_are_not_correct(key, which, how):
    expr = sp.expand(_first(key))
    terms = sp.Add.make_args(expr)
    term = terms[which % len(terms)]
    mutated = {"double": expr + term, "drop": expr - term, "negate": expr - 2 * term}[how]
    if len(terms) == 1 and how == "drop":
        mutated = expr + 1
    text = _with_first(key, mutated)
    assert judge_exercise1(key, text).verdict.value != "correct", text


# --- question 1.3's fixed values, one mechanism; feedback words (issue 24) ---

@pytest.mark.parametrize("key, answer", [
    # exam text after (8): q2_min = -d_c2, and for the uniform rod of point ii) d_c2 = L2/2
    ("q2_min", "-L2/2"),
    ("q2_min", "-0.5*L2"),
    ("q2_max", "-L2/2 + sqrt(L2**2/3 + I1/m2)"),
    ("q2_max", "-d_c2 + sqrt(d_c2**2 + (I1 + I2)/m2)"),
    # (8) with the rod's d_c2 and I2 written out
    ("pdd0_norm2", "F**2/m2**2 + (q2 + L2/2)**2*tau**2/(I1 + m2*L2**2/12 + m2*q2**2)**2"),
    ("crossover_ratio", "L2*m2*(L2 + 2*d_c2)/I2 - 1"),
])
def test_the_rod_is_substituted_for_every_key_of_question_1_3(key, answer):
    j = judge_exercise1(key, answer)
    assert j.verdict.value == "correct", j.feedback


def test_the_substitution_is_read_from_the_pack_and_names_real_keys():
    from robocheck.analyses.exams import exam
    from robocheck.analyses.exams.exercise1 import setting

    fixed = setting().fixed
    assert set(fixed) <= set(exam().keys)
    # the rod of point ii (exam text): I2 = m2 L2^2/12; the centre of a uniform rod: L2/2
    from robocheck.analyses.core.symbols import L2, alpha, m2

    for key in ("q2_min", "q2_max", "crossover_ratio", "pdd0_norm2"):
        subs = {s.name: v for s, v in setting().substitution(key).items()}
        assert subs["d_c2"].subs(L2, 2) == 1                 # L2/2
        assert subs["I2"].subs({L2: 1, m2: 12}) == 1          # m2 L2^2/12
    assert setting().substitution("pdd0_norm2")[alpha] == 0
    assert setting().substitution("M") == {} and setting().substitution("qdd0") == {}
    # q2_min wrong stays wrong under the rod
    assert judge_exercise1("q2_min", "L2/2").verdict.value == "incorrect"
    assert judge_exercise1("q2_min", "-L2").verdict.value == "incorrect"


def test_a_sign_error_in_c_is_named():
    # c = (2 m2 q2 dq1 dq2, -m2 q2 dq1^2) (exam, text after (3)); both signs flipped
    j = judge_exercise1("c", "[-2*m2*q2*dq1*dq2, m2*q2*dq1**2]", 2.0)
    assert j.evidence["recognised"] == ["coriolis_sign"] and j.score == 0
    assert j.feedback.count("sign error") == 2 and "c[1]" in j.feedback and "c[2]" in j.feedback
    j = judge_exercise1("c", "[2*m2*q2*dq1*dq2, m2*q2*dq1**2]", 2.0)
    assert j.evidence["recognised"] == ["coriolis_sign"] and j.score == 1.0
    assert "c[2] is wrong: sign error" in j.feedback and "c[1]" not in j.feedback


def test_the_factor_and_the_sign_are_said_at_their_entry():
    j = judge_exercise1("c", "[m2*q2*dq1*dq2, -m2*q2*dq1**2]", 2.0)
    assert "c[1] is wrong: wrong factor" in j.feedback
    j = judge_exercise1("g", "[-m2*g0*sin(alpha)*q2*cos(q1), -m2*g0*sin(alpha)*sin(q1)]")
    assert j.feedback.count("sign error") == 2


def test_a_recognised_slip_beside_another_error_is_said_but_not_credited():
    from robocheck.analyses.grading.rubric import default_rubric

    # c[1] lost its factor 2, c[2] is wrong in another way (dq2 for dq1)
    j = judge_exercise1("c", "[m2*q2*dq1*dq2, -m2*q2*dq2**2]", 2.0)
    assert "wrong factor" in j.feedback and "c[2] is wrong (" in j.feedback
    assert j.evidence["recognised"] == [] and j.evidence["named"] == ["coriolis_factor_2"]
    assert default_rubric().apply(j).score == 0.0
    # alone, the rubric's half credit (rubric.yaml: coriolis_factor_2, 0.5 of 2 points)
    assert default_rubric().apply(judge_exercise1("c", "[m2*q2*dq1*dq2, -m2*q2*dq1**2]", 2.0)).score == 1.0
