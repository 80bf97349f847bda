"""Exercise 2 judging: laws evaluated at random states of the 6R arm, against the exam's laws."""

import time

import numpy as np
import pytest

from robocheck.analyses.grading.exercise2 import judge_exercise2, random_states

# the exam's laws (10)-(13), by hand; (12) with the 3x6 J_p in the projector
TAU_A = ("M @ inv(J) @ (ddx_d + K_D @ (dx_d - J @ dq) + K_P @ (x_d - f) - Jdot @ dq) "
         "+ C @ dq + g + tau_f")
TASK_B = "ddp_d + K_Dp @ (dp_d - J_p @ dq) + K_Pp @ (p_d - f_p) - Jdot_p @ dq"
TAU_B = (f"J_p.T @ Lambda @ ({TASK_B} + J_p @ inv(M) @ (C @ dq + g + tau_f)) "
         "+ (I - J_p.T @ Lambda @ J_p @ inv(M)) @ tau_0")

TABLE = [
    ("rdot", "K @ (tau_c - r)", "correct", []),
    ("rdot", "K @ tau_c - K @ r", "correct", []),
    ("rdot", "-K @ (r - tau_c) + 0*r", "correct", []),
    ("rdot", "K @ (r - tau_c)", "incorrect", ["sign_error_10"]),
    ("rdot", "2*K @ (tau_c - r)", "incorrect", []),
    ("tau_A", TAU_A, "correct", []),
    ("tau_A", "M @ inv(J) @ ddx_d + M @ inv(J) @ K_D @ (dx_d - J @ dq) + M @ inv(J) @ K_P @ (x_d - f)"
              " - M @ inv(J) @ Jdot @ dq + C @ dq + g + tau_f", "correct", []),
    ("tau_A", TAU_A.replace(" - Jdot @ dq", ""), "incorrect", ["missing_jdot_dq"]),
    ("tau_B", TAU_B, "correct", []),
    # the task and its velocity by their own names: x = f(q), dx = J dq, p = f_p(q), dp = J_p dq
    ("tau_A", TAU_A.replace("x_d - f", "x_d - x").replace("dx_d - J @ dq", "dx_d - dx"), "correct", []),
    ("tau_A", TAU_A.replace("x_d - f", "x - x_d"), "incorrect", ["sign_error"]),
    ("tau_B", TAU_B.replace("p_d - f_p", "p_d - p").replace("dp_d - J_p @ dq", "dp_d - dp"), "correct", []),
    ("tau_B", TAU_B.replace("dp_d - J_p @ dq", "dp_d - dx"), "incorrect", []),
    # tau_0 written as K_r r
    ("tau_B", TAU_B.replace("tau_0", "(K_r @ r)"), "correct", []),
    # the projector multiplied out
    ("tau_B", f"J_p.T @ Lambda @ ({TASK_B} + J_p @ inv(M) @ (C @ dq + g + tau_f)) + tau_0"
              " - J_p.T @ Lambda @ J_p @ inv(M) @ tau_0", "correct", []),
    # the tool's own law B: n + tau_f also compensated in the null space
    ("tau_B", f"J_p.T @ Lambda @ ({TASK_B}) + C @ dq + g + tau_f"
              " + (I - J_p.T @ Lambda @ J_p @ inv(M)) @ tau_0", "correct", []),
    # the printed (12): 6x6 J in the projector
    ("tau_B", TAU_B.replace("(I - J_p.T @ Lambda @ J_p", "(I - J.T @ Lambda @ J"), "incorrect",
     ["projector_full_J"]),
    ("tau_B", TAU_B.replace("(I - J_p.T @ Lambda @ J_p @ inv(M))", "(I - J_p.T @ inv(J_p @ J_p.T) @ J_p)"),
     "incorrect", ["projector_not_dynamically_consistent"]),
    ("tau_B", TAU_B.replace(" - Jdot_p @ dq", ""), "incorrect", ["missing_jdot_dq"]),
    ("tau_C", "g + K_r @ r", "correct", []),
    ("tau_C", "K_r @ r + g", "correct", []),
    ("tau_C", "K_r @ r", "incorrect", ["gravity_missing_13"]),
    # the exam (13) has + K_r r: the sign of that one term is flipped
    ("tau_C", "g - K_r @ r", "incorrect", ["sign_error"]),
]


@pytest.mark.parametrize("key, answer, verdict, recognised", TABLE)
def test_fixture_table(key, answer, verdict, recognised):
    j = judge_exercise2(key, answer, 3.0)
    assert j.verdict.value == verdict, j.feedback
    assert j.evidence["recognised"] == recognised
    assert j.score == (3.0 if verdict == "correct" else 0.0)


def test_the_printed_projector_gets_feedback_on_the_dimensions_and_the_official_slip():
    j = judge_exercise2("tau_B", TAU_B.replace("(I - J_p.T @ Lambda @ J_p", "(I - J.T @ Lambda @ J"))
    assert j.method == "shape" and "(6, 6) @ (3, 3)" in j.feedback
    assert "official solution" in j.feedback and "J_p" in j.feedback


def test_an_incorrect_law_shows_the_state_and_both_values():
    j = judge_exercise2("tau_C", "g - K_r @ r")
    d = j.evidence["first_disagreement"]
    assert d["state"] == 1 and d["answer"] != d["reference"]
    assert f"{d['answer']:.6g}" in j.feedback and f"{d['reference']:.6g}" in j.feedback


def test_a_law_of_the_wrong_shape_is_incorrect_not_a_crash():
    assert judge_exercise2("tau_C", "J_p @ g").verdict.value == "incorrect"
    assert judge_exercise2("tau_A", "M @ J_p").verdict.value == "incorrect"


def test_states_are_consistent():
    for s in random_states(7, 3):
        assert np.allclose(s["Jdot"] @ s["dq"], s["jdqd"], rtol=1e-5, atol=1e-6)
        assert np.allclose(s["Lambda"], np.linalg.inv(s["J_p"] @ np.linalg.inv(s["M"]) @ s["J_p"].T))
        # the names the exam defines, by hand: the task and its velocity, tau_0 of law (12)
        assert np.array_equal(s["x"], s["f"]) and np.allclose(s["dx"], s["J"] @ s["dq"])
        assert np.array_equal(s["p"], s["f_p"]) and np.allclose(s["dp"], s["J_p"] @ s["dq"])
        assert np.allclose(s["tau_0"], s["K_r"] @ s["r"])
        assert np.linalg.cond(s["J"]) < 1e4
        assert np.all(np.linalg.eigvalsh(s["K_P"]) > 0) and np.all(np.diag(s["K"]) > 0)
        # the dynamically consistent projector: tau_0 gives no end-effector acceleration
        N = np.eye(6) - s["J_p"].T @ s["Lambda"] @ s["J_p"] @ np.linalg.inv(s["M"])
        assert np.allclose(s["J_p"] @ np.linalg.inv(s["M"]) @ N, 0, atol=1e-9)


def test_the_same_answer_draws_the_same_states():
    a, b = judge_exercise2("tau_C", "g - K_r @ r"), judge_exercise2("tau_C", "g - K_r @ r")
    assert a == b


def test_hostile_laws_are_invalid_fast():
    for text in ("__import__('os')", "J.__class__", "inv(" * 200 + "M" + ")" * 200, "M @ " * 2000 + "g",
                 "(lambda x: x)(g)", "g + 1"):
        start = time.perf_counter()
        assert judge_exercise2("tau_C", text).verdict.value == "unreadable"
        assert time.perf_counter() - start < 1.0


# --- the solution's allowances, slips that earn credit only alone, feedback words (issue 24) ---

def _graded(key, answer):
    from robocheck.analyses.grading.rubric import default_rubric

    return default_rubric().apply(judge_exercise2(key, answer, 1.0))


@pytest.mark.parametrize("answer", ["g + K_r @ r - K_D @ dq", "g + K_r @ r - D @ dq",
                                    "K_r @ r - D @ dq + g", "g + K_r @ r - (D @ dq)"])
def test_law_13_with_the_joint_damping_the_solution_allows_is_correct_with_a_note(answer):
    # exam text after (13): "Joint velocity damping can be added so as to anticipate the
    # instant when the robot is finally at rest"
    j = judge_exercise2("tau_C", answer, 1.0)
    assert j.verdict.value == "correct" and j.score == 1.0, j.feedback
    assert j.evidence["outcome"] == "accepted_variant" and "damping" in j.feedback


def test_damping_of_the_wrong_sign_or_without_gravity_is_named():
    j = judge_exercise2("tau_C", "g + K_r @ r + D @ dq")
    assert j.verdict.value == "incorrect" and "sign error" in j.feedback and "D @ dq" in j.feedback
    j = judge_exercise2("tau_C", "K_r @ r - K_D @ dq")
    assert j.evidence["recognised"] == ["gravity_missing_13"] and "gravity" in j.feedback


PRINTED_B = TAU_B.replace("(I - J_p.T @ Lambda @ J_p", "(I - J.T @ Lambda @ J")
# the printed (12) read with its parenthesis where it is printed: J_p M^-1 (C dq + g + tau_f),
# a 3-vector, added to the 6-vector torques
PAREN_J = (f"J_p.T @ Lambda @ ({TASK_B}) + J_p @ inv(M) @ (C @ dq + g + tau_f)"
           " + (I - J.T @ Lambda @ J @ inv(M)) @ tau_0")
PAREN_JP = PAREN_J.replace("(I - J.T @ Lambda @ J @", "(I - J_p.T @ Lambda @ J_p @")


def test_the_printed_projector_earns_credit_only_as_the_only_difference():
    alone = _graded("tau_B", PRINTED_B)
    assert alone.evidence["recognised"] == ["projector_full_J"] and alone.score == 1.5
    # the same slip with the printed parenthesis: a shape error beside it, and the same
    # grouping with J_p scores the same
    with_paren, paren = _graded("tau_B", PAREN_J), _graded("tau_B", PAREN_JP)
    assert with_paren.score == paren.score == 0.0
    assert with_paren.evidence["recognised"] == [] == paren.evidence["recognised"]
    assert "(6, 6) @ (3, 3)" in with_paren.feedback and "J is written where the law has J_p" in with_paren.feedback
    assert "(3, 1)" in paren.feedback
    assert "official solution" not in with_paren.feedback


GAINS_B = TAU_B.replace("K_Dp", "K_D").replace("K_Pp", "K_P")


def test_the_gains_of_the_6d_task_in_law_12_are_a_named_slip():
    j = _graded("tau_B", GAINS_B)
    assert j.evidence["recognised"] == ["gains_of_6d_task"] and j.score == 1.5
    assert "wrong gain names" in j.feedback and "K_Pp" in j.feedback and "(6, 6) @ (3, 1)" in j.feedback
    # one name only is still that slip
    assert judge_exercise2("tau_B", TAU_B.replace("K_Pp", "K_P")).evidence["recognised"] == ["gains_of_6d_task"]


def test_a_slip_with_another_error_is_said_but_not_credited():
    j = _graded("tau_B", GAINS_B.replace(" - Jdot_p @ dq", ""))
    assert j.evidence["recognised"] == [] and j.score == 0.0
    assert "wrong gain names" in j.feedback and "Jdot" in j.feedback and "two or more errors" in j.feedback
    both = _graded("tau_B", GAINS_B.replace("(I - J_p.T @ Lambda @ J_p", "(I - J.T @ Lambda @ J"))
    assert both.evidence["recognised"] == [] and both.score == 0.0
    assert both.evidence["slips"] == ["projector_full_J", "gains_of_6d_task"]
    assert "two slips" in both.feedback and "gain names" in both.feedback and "J_p" in both.feedback


@pytest.mark.parametrize("key, answer, written, meant", [
    ("tau_B", TAU_B.replace("J_p.T @ Lambda @ (", "J_p @ Lambda @ (", 1), "J_p", "J_p.T"),
    ("tau_B", TAU_B.replace("J_p.T @ Lambda @ J_p @", "J_p.T @ Lambda @ J_p.T @"), "J_p.T", "J_p"),
    ("tau_A", TAU_A.replace("M @ inv(J)", "M @ inv(J.T)"), "J.T", "J"),
])
def test_a_transposed_jacobian_is_named(key, answer, written, meant):
    j = judge_exercise2(key, answer)
    assert j.verdict.value == "incorrect" and j.evidence["recognised"] == ["transposed_jacobian"]
    assert f"transposed Jacobian: {written} is written where the law has {meant}" in j.feedback


def test_a_transposed_jacobian_with_another_error_claims_no_single_cause():
    j = judge_exercise2("tau_A", TAU_A.replace("M @ inv(J)", "M @ inv(J.T)").replace(" - Jdot @ dq", ""))
    assert j.evidence["recognised"] == [] and "transposed" not in j.feedback


def test_tau_0_without_the_projector_is_a_missing_projector():
    for unprojected in ("tau_0", "K_r @ r"):
        j = judge_exercise2("tau_B", TAU_B.replace("(I - J_p.T @ Lambda @ J_p @ inv(M)) @ tau_0",
                                                   unprojected))
        assert j.evidence["recognised"] == ["missing_projector"] and "missing projector" in j.feedback


@pytest.mark.parametrize("key, answer, recognised, words", [
    # (11) has + C dq: the Coriolis term with its sign flipped
    ("tau_A", TAU_A.replace("+ C @ dq", "- C @ dq"), "sign_error", "sign error: the term C @ dq"),
    ("tau_A", TAU_A.replace(" - Jdot @ dq", ""), "missing_jdot_dq", "the term -Jdot dq is missing"),
    ("tau_A", TAU_A.replace(" + g", ""), "missing_term", "missing term: the term g is missing"),
    ("tau_B", TAU_B.replace(" - Jdot_p @ dq", ""), "missing_jdot_dq", "the term -Jdot dq is missing"),
    ("tau_C", "K_r @ r", "gravity_missing_13", "the gravity term is missing from (13)"),
    ("rdot", "K @ (r - tau_c)", "sign_error_10", "sign error in (10)"),
    ("rdot", "K @ tau_c", "missing_term", "the term -r is missing"),
])
def test_feedback_names_the_error_class(key, answer, recognised, words):
    j = judge_exercise2(key, answer)
    assert j.evidence["recognised"] == [recognised] and words in j.feedback


def test_two_errors_in_a_law_get_numbers_not_a_cause():
    j = judge_exercise2("tau_A", TAU_A.replace("+ C @ dq", "- C @ dq").replace(" - Jdot @ dq", ""))
    assert j.evidence["recognised"] == [] and "sign error" not in j.feedback and "missing" not in j.feedback
    assert "your answer gives" in j.feedback


def test_the_official_laws_are_still_correct():
    for key, answer in (("tau_A", TAU_A), ("tau_B", TAU_B), ("tau_C", "g + K_r @ r"),
                        ("rdot", "K @ (tau_c - r)")):
        assert judge_exercise2(key, answer).verdict.value == "correct"


def test_a_teachers_pack_names_and_credits_its_own_errors(tmp_path, monkeypatch):
    # the errors an answer is recognised by are the pack's (method.yaml errors): a teacher's
    # pack that declares law (11) without its Coriolis term names it in its own words, and
    # its rubric may credit it; the built-in pack does not know that id
    from robocheck.analyses.core.errors import InputError
    from robocheck.analyses.exams import EXAM_ENV, copy_pack, exam
    from robocheck.analyses.grading.rubric import load_rubric

    answer = TAU_A.replace(" + C @ dq", "")
    builtin = judge_exercise2("tau_A", answer)
    assert builtin.evidence["recognised"] == ["missing_term"] and "C @ dq" in builtin.feedback
    pack = tmp_path / "pack"
    copy_pack(exam().id, pack)
    rubric = (pack / "rubric.yaml").read_text()
    credit = '      - {when: missing_jdot_dq, score: 0.5, feedback: "Half credit: the law is right but for -Jdot dq."}\n'
    assert credit in rubric
    rubric = rubric.replace(credit, credit + "      - {when: coriolis_missing_11, score: 0.25}\n", 1)
    (tmp_path / "alone.yaml").write_text(rubric)  # (a rubric outside a pack: the built-in's ids)
    with pytest.raises(InputError, match="not a recognised error: coriolis_missing_11"):
        load_rubric(tmp_path / "alone.yaml")
    (pack / "rubric.yaml").write_text(rubric)
    text = (pack / "method.yaml").read_text()
    old = "    errors:\n      missing_jdot_dq:\n        drop: Jdot @ dq\n"
    assert old in text
    (pack / "method.yaml").write_text(text.replace(old, (
        "    errors:\n      coriolis_missing_11:\n        drop: C @ dq\n"
        "        says: the Coriolis terms are not compensated\n" + old[len("    errors:\n"):]), 1))
    monkeypatch.setenv(EXAM_ENV, str(pack))
    j = judge_exercise2("tau_A", answer)
    assert j.evidence["recognised"] == ["coriolis_missing_11"], j.evidence
    assert j.feedback.startswith("the Coriolis terms are not compensated")
    scored = load_rubric(pack / "rubric.yaml").apply(j)
    assert scored.evidence["rule"] == "coriolis_missing_11" and scored.score == pytest.approx(0.25 * scored.max_score)
    # the pack's other errors are still recognised, with the words it gives them
    j = judge_exercise2("tau_A", TAU_A.replace(" - Jdot @ dq", ""))
    assert j.evidence["recognised"] == ["missing_jdot_dq"] and "subtract Jdot dq" in j.feedback
