"""Rubrics: the default rubric, validation with one-line errors, and how rules score."""

import pytest

from robocheck.analyses.core.errors import InputError
from robocheck.analyses.grading.rubric import SCORED_KEYS, default_rubric, load_rubric, parse_rubric
from robocheck.analyses.grading.verdict import AnswerJudgement, Verdict


def _valid():
    return {"name": "t", "keys": {k: {"points": 1} for k in SCORED_KEYS}}


def test_the_default_rubric_is_built_in_and_complete():
    from robocheck.analyses.exams import exam

    assert exam().rubric.name == "rubric.yaml" and exam().rubric.parent == exam().folder
    r = default_rubric()
    assert set(r.keys) == set(SCORED_KEYS) and "C" not in r.keys
    assert r.max_score == sum(k.points for k in r.keys.values()) > 0
    assert r.points("C") == r.points("c")


@pytest.mark.parametrize("change, message", [
    (lambda d: d["keys"].pop("M"), "keys: missing M"),
    (lambda d: d["keys"].__setitem__("tau_D", {"points": 1}), "keys.tau_D: not an answer key"),
    (lambda d: d["keys"].__setitem__("C", {"points": 1}), "(C is scored as c)"),
    (lambda d: d["keys"]["M"].__setitem__("points", "two"), "keys.M.points: must be a number"),
    (lambda d: d["keys"]["M"].__setitem__("points", True), "keys.M.points: must be a number"),
    (lambda d: d["keys"]["M"].__setitem__("partial", "half"), "keys.M.partial: must be one of entry, none"),
    (lambda d: d["keys"]["M"].__setitem__("rules", [{"when": "typo", "score": 0.5}]),
     "keys.M.rules[1].when: not a recognised error"),
    (lambda d: d["keys"]["M"].__setitem__("rules", [{"when": "gravity_sign", "score": 2}]),
     "keys.M.rules[1].score: must be a fraction"),
    (lambda d: d["keys"]["M"].__setitem__("rules", [{"when": "gravity_sign", "score": 0.5, "x": 1}]),
     "keys.M.rules[1]: unknown field 'x'"),
    (lambda d: d.__setitem__("extra", 1), "unknown field 'extra'"),
    (lambda d: d.__setitem__("name", ""), "name: must be a nonempty text"),
])
def test_validation_names_the_field(change, message):
    data = _valid()
    change(data)
    with pytest.raises(InputError) as exc:
        parse_rubric(data, "r.yaml")
    text = str(exc.value)
    assert text.startswith("r.yaml: ") and message in text and "\n" not in text


def test_a_malformed_file_is_one_line_naming_it(tmp_path):
    p = tmp_path / "bad.yaml"
    p.write_text("name: x\nkeys: [\n")
    with pytest.raises(InputError, match="bad.yaml"):
        load_rubric(p)
    p.write_text("!!python/object/apply:os.system ['true']\n")
    with pytest.raises(InputError, match="bad.yaml"):
        load_rubric(p)


def test_rules_and_partial_credit():
    data = _valid()
    data["keys"]["c"] = {"points": 4, "rules": [{"when": "coriolis_factor_2", "score": 0.75,
                                                  "feedback": "Most of it."}]}
    data["keys"]["g"] = {"points": 2, "partial": "none"}
    r = parse_rubric(data)
    # the judge gave half (one entry of two, out of 1 point): rescaled to 2 of 4, then the rule: 3 of 4
    j = AnswerJudgement("c", Verdict.INCORRECT, 0.5, 1.0, "numeric", "c[1] is wrong",
                        {"recognised": ["coriolis_factor_2"]})
    out = r.apply(j)
    assert out.score == 3.0 and out.max_score == 4.0 and out.feedback.endswith("Most of it.")
    assert r.apply(AnswerJudgement("c", Verdict.INCORRECT, 0.5, 1.0, "numeric", "x",
                                   {"recognised": []})).score == 2.0
    # all or nothing
    assert r.apply(AnswerJudgement("g", Verdict.INCORRECT, 0.5, 1.0, "numeric", "x", {})).score == 0.0
    assert r.apply(AnswerJudgement("g", Verdict.CORRECT, 1.0, 1.0, "numeric", "ok", {})).score == 2.0
    # a rule never lowers a score
    data["keys"]["M"] = {"points": 2, "rules": [{"when": "offdiagonal_M", "score": 0.1}]}
    r = parse_rubric(data)
    j = AnswerJudgement("M", Verdict.INCORRECT, 0.75, 1.0, "numeric", "x", {"recognised": ["offdiagonal_M"]})
    assert r.apply(j).score == 1.5


@pytest.mark.parametrize("value", [-0.1, 1.5, "half", True, float("nan")])
def test_the_unreadable_fraction_is_validated(value):
    data = _valid()
    data["unreadable"] = value
    with pytest.raises(InputError) as exc:
        parse_rubric(data, "r.yaml")
    text = str(exc.value)
    assert text.startswith("r.yaml: unreadable: must be a fraction of the points in [0, 1]")
    assert "\n" not in text


def test_unreadable_answers_earn_the_rubrics_fraction():
    # default 0: the pack's rubric gives nothing for an answer nobody could read
    j = AnswerJudgement.unreadable("tau_B", "unknown name 'x'", 1.0)
    assert default_rubric().unreadable == 0.0 and default_rubric().apply(j).score == 0.0
    data = _valid()
    data["unreadable"] = 0.4
    data["keys"]["tau_B"] = {"points": 3}
    out = parse_rubric(data).apply(j)
    # 0.4 of 3 points, by hand: 1.2
    assert out.score == pytest.approx(1.2) and out.max_score == 3.0
    assert out.verdict is Verdict.UNREADABLE and out.evidence["unreadable_credit"] == 0.4
    # only unreadable answers: an incorrect or missing one is not raised to the floor
    wrong = AnswerJudgement("tau_B", Verdict.INCORRECT, 0.0, 1.0, "numeric", "x", {"recognised": []})
    assert parse_rubric(data).apply(wrong).score == 0.0
    assert parse_rubric(data).apply(AnswerJudgement.missing("tau_B", 1.0)).score == 0.0


def test_the_boundary_rule_gives_half_by_default_on_every_condition():
    r = default_rubric()
    for key in ("trans_AB", "trans_AC", "trans_BC", "trans_BA"):
        j = AnswerJudgement(key, Verdict.INCORRECT, 0.0, 1.0, "grid", "at ||r|| = 6",
                            {"recognised": ["boundary"]})
        out = r.apply(j)
        assert out.score == 0.5 * r.points(key) and out.evidence["rule"] == "boundary"


def test_the_rule_gives_at_least_its_score_as_the_docs_say():
    # off-diagonal M: 3 of 4 entries right is 1.5 of 2 points, above the rule's 0.25 x 2
    r = default_rubric()
    j = AnswerJudgement("M", Verdict.INCORRECT, 0.75, 1.0, "numeric", "M[1,2] is wrong",
                        {"recognised": ["offdiagonal_M"]})
    assert r.apply(j).score == 1.5
    j = AnswerJudgement("M", Verdict.INCORRECT, 0.0, 1.0, "numeric", "all wrong",
                        {"recognised": ["offdiagonal_M"]})
    assert r.apply(j).score == 0.5
    from robocheck.analyses.grading import rubric as R
    assert "instead" not in R.__doc__
    assert "instead" not in r_text()


def r_text():
    from robocheck.analyses.exams import exam

    return exam().rubric.read_text()


def test_every_recognised_id_has_words_a_student_reads():
    # each id the rubric can name is produced by a judge whose feedback names the error
    # class (issue 24, item 6): answers with exactly that error, words by hand
    from robocheck.analyses.grading.conditions import judge_transition
    from robocheck.analyses.grading.exercise1 import judge_exercise1
    from robocheck.analyses.grading.exercise2 import judge_exercise2

    b = ("J_p.T @ Lambda @ (ddp_d + K_Dp @ (dp_d - J_p @ dq) + K_Pp @ (p_d - f_p) - Jdot_p @ dq"
         " + J_p @ inv(M) @ (C @ dq + g + tau_f)) + (I - J_p.T @ Lambda @ J_p @ inv(M)) @ tau_0")
    cases = {
        "coriolis_factor_2": (judge_exercise1, "c", "[m2*q2*dq1*dq2, -m2*q2*dq1**2]", "wrong factor"),
        "coriolis_sign": (judge_exercise1, "c", "[-2*m2*q2*dq1*dq2, m2*q2*dq1**2]", "sign error"),
        "gravity_sign": (judge_exercise1, "g", "[-m2*g0*sin(alpha)*q2*cos(q1), -m2*g0*sin(alpha)*sin(q1)]",
                         "sign error"),
        "I2_forgotten": (judge_exercise1, "M", "[[I1 + m2*q2**2, 0], [0, m2]]", "missing term"),
        "sign_error_10": (judge_exercise2, "rdot", "K @ (r - tau_c)", "sign error"),
        "missing_jdot_dq": (judge_exercise2, "tau_B", b.replace(" - Jdot_p @ dq", ""), "missing"),
        "projector_full_J": (judge_exercise2, "tau_B", b.replace("J_p.T @ Lambda @ J_p @", "J.T @ Lambda @ J @"),
                             "J_p"),
        "gains_of_6d_task": (judge_exercise2, "tau_B", b.replace("K_Pp", "K_P"), "wrong gain names"),
        "transposed_jacobian": (judge_exercise2, "tau_B", b.replace("J_p.T @ Lambda @ (", "J_p @ Lambda @ ("),
                                "transposed Jacobian"),
        "missing_projector": (judge_exercise2, "tau_B",
                              b.replace("(I - J_p.T @ Lambda @ J_p @ inv(M)) @ tau_0", "tau_0"),
                              "missing projector"),
        "gravity_missing_13": (judge_exercise2, "tau_C", "K_r @ r", "gravity term is missing"),
        "missing_term": (judge_exercise2, "tau_A", "M @ inv(J) @ (ddx_d + K_D @ (dx_d - J @ dq) + "
                         "K_P @ (x_d - f) - Jdot @ dq) + C @ dq + tau_f", "the term g is missing"),
        "sign_error": (judge_exercise2, "tau_C", "g - K_r @ r", "sign error"),
        "missing_upper_bound": (judge_transition, "trans_AB", "norm_r >= r_mild", "Missing upper bound"),
        "missing_lower_bound": (judge_transition, "trans_AB", "norm_r < r_severe", "Missing lower bound"),
        "boundary": (judge_transition, "trans_BC", "norm_r > r_severe", "at a threshold itself"),
        "hysteresis_wrong_threshold": (judge_transition, "trans_BA", "norm_r < r_severe",
                                       "Hysteresis on the wrong threshold"),
        "wrong_threshold": (judge_transition, "trans_AC", "norm_r >= r_mild", "Wrong threshold"),
        "no_hysteresis": (judge_transition, "trans_BA", "norm_r < r_mild", "hysteresis"),
    }
    from robocheck.analyses.grading.rubric import recognised_ids

    for rid, (judge, key, answer, words) in cases.items():
        j = judge(key, answer, 1.0)
        assert rid in j.evidence["recognised"] and words in j.feedback, (rid, j.feedback)
        assert rid in recognised_ids()
