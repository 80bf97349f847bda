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
    ("tau_C", "g - K_r @ r", "incorrect", []),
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
