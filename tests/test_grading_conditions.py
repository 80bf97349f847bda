"""Transition conditions: judged as sets of ||r|| on a grid straddling the thresholds."""

import numpy as np
import pytest

from robocheck.analyses.grading.conditions import (THRESHOLDS, compare_conditions, condition_text, grid,
                                                   holds, judge_condition, parse_condition)
from robocheck.analyses.grading.parse import ParseError
from robocheck.analyses.grading.verdict import Verdict

CORRECT = {
    "trans_AB": ["r_mild <= norm_r < r_severe", "norm_r >= r_mild and norm_r < r_severe",
                 "r_severe > norm_r >= r_mild", "norm_r < r_severe and r_mild <= norm_r",
                 "norm_r >= r_mild and norm_r < r_severe and norm_r >= 0"],
    "trans_AC": ["norm_r >= r_severe", "r_severe <= norm_r", "norm_r - r_severe >= 0"],
    "trans_BC": ["norm_r >= r_severe", "2*norm_r >= 2*r_severe"],
    "trans_BA": ["norm_r < r_low", "r_low > norm_r", "0 <= norm_r < r_low"],
}


@pytest.mark.parametrize("key, text", [(k, t) for k, ts in CORRECT.items() for t in ts])
def test_the_reference_in_other_spellings_is_correct(key, text):
    j = judge_condition(key, text)
    assert j.verdict is Verdict.CORRECT, j.feedback
    assert j.evidence["outcome"] == "correct" and j.score == j.max_score


#: (key, answer, the ||r|| where it first disagrees for the first triple (1, 2, 4), what the answer says)
WRONG = [
    ("trans_AB", "norm_r >= r_mild", 4.0, True),
    ("trans_AB", "norm_r > r_mild and norm_r < r_severe", 2.0, False),
    ("trans_AB", "r_low <= norm_r < r_severe", 1.0, True),
    ("trans_AC", "norm_r > r_severe", 4.0, False),
    ("trans_AC", "norm_r >= r_mild", 2.0, True),
    ("trans_BC", "norm_r < r_severe", 0.0, True),
    ("trans_BA", "norm_r <= r_low", 1.0, True),
    ("trans_BA", "norm_r < r_severe", 1.0, True),
    ("trans_BA", "norm_r > r_low", 0.0, False),
]


@pytest.mark.parametrize("key, text, at, says", WRONG)
def test_common_errors_are_incorrect_with_the_disagreeing_value(key, text, at, says):
    j = judge_condition(key, text)
    assert j.verdict is Verdict.INCORRECT and j.score == 0
    first = j.evidence["first_disagreement"]
    assert (first["norm_r"], first["r_low"], first["r_mild"], first["r_severe"]) == (at, 1.0, 2.0, 4.0)
    assert first["answer"] is says and first["reference"] is (not says)
    assert f"||r|| = {at:g}" in j.feedback


def test_a_condition_without_its_upper_bound_is_recognised():
    j = judge_condition("trans_AB", "norm_r >= r_mild")
    assert j.evidence["recognised"] == "missing_upper_bound"
    assert "Missing upper bound" in j.feedback and "r_severe" in j.feedback


def test_a_slip_only_at_the_threshold_is_recognised():
    j = judge_condition("trans_AC", "norm_r > r_severe")
    assert j.evidence["recognised"] == "boundary"


def test_the_B_to_A_variant_is_accepted_with_feedback_on_hysteresis():
    j = judge_condition("trans_BA", "norm_r < r_mild")
    assert j.verdict is Verdict.CORRECT and j.evidence["outcome"] == "accepted_variant"
    assert "hysteresis" in j.feedback
    # the variant is only accepted where the exam allows it
    assert judge_condition("trans_AB", "norm_r < r_mild").verdict is Verdict.INCORRECT


def test_a_number_instead_of_a_threshold_fails_on_another_triple():
    j = judge_condition("trans_AC", "norm_r >= 4")  # right for (1, 2, 4) only
    assert j.verdict is Verdict.INCORRECT
    assert j.evidence["first_disagreement"]["r_severe"] != 4.0


@pytest.mark.parametrize("text", ["not (norm_r < r_low and norm_r < r_mild)", "norm_r < r_low or norm_r > r_severe",
                                  "norm_r == r_low", "norm_r != r_low", "norm_r", "r < r_low",
                                  "__import__('os')", "norm_r.real < 1", "(norm_r < 1) < 2",
                                  "norm_r < 'r_low'", "norm_r < r_low " * 300])
def test_refused_conditions_are_invalid_with_a_reason(text):
    with pytest.raises(ParseError):
        parse_condition(text)
    j = judge_condition("trans_BA", text)
    assert j.verdict is Verdict.UNREADABLE and j.evidence["reason"]


def test_not_before_one_comparison_is_judged_as_that_comparison_turned_round():
    """The grammar itself has no 'not' (parse_condition refuses it); an answer reads it
    before one comparison as that comparison turned round, the same set of values."""
    with pytest.raises(ParseError):
        parse_condition("not norm_r < r_severe")
    assert judge_condition("trans_AC", "not norm_r < r_severe").verdict is Verdict.CORRECT
    assert judge_condition("trans_BA", "not norm_r >= r_low").verdict is Verdict.CORRECT
    assert judge_condition("trans_BA", "not norm_r > r_low").verdict is Verdict.INCORRECT  # <= r_low


def test_the_grid_straddles_every_threshold():
    g = grid()
    for low, mild, severe in THRESHOLDS:
        rows = (g["r_low"] == low) & (g["r_mild"] == mild) & (g["r_severe"] == severe)
        values = g["norm_r"][rows]
        for t in (low, mild, severe):
            assert t in values
            assert values[values < t].max() > t * (1 - 1e-5)
            assert values[values > t].min() < t * (1 + 1e-5)
        assert values.min() == 0 and values.max() > severe
    with pytest.raises(ValueError):
        grid(((1.0, 1.0, 2.0),))


def test_holds_on_arrays_matches_a_hand_written_truth_table():
    norm = np.array([0.0, 0.99, 1.0, 1.5, 2.0, 3.9, 4.0, 9.0])
    values = {"norm_r": norm, "r_low": 1.0, "r_mild": 2.0, "r_severe": 4.0}
    assert holds(parse_condition("r_mild <= norm_r < r_severe"), values).tolist() == \
        [False, False, False, False, True, True, False, False]
    assert holds(parse_condition("norm_r < 0.5*(r_low + r_mild)"), values).tolist() == \
        [True, True, True, False, False, False, False, False]


def test_compare_and_print():
    c = compare_conditions(parse_condition("norm_r >= r_severe"), parse_condition("r_severe <= norm_r"))
    assert c.agree and c.first is None and c.points == len(grid()["norm_r"])
    assert condition_text(parse_condition("r_mild <= norm_r < r_severe")) == \
        "r_mild <= norm_r and norm_r < r_severe"


def test_a_latex_answer_on_a_transition_key_never_crashes_the_judge():
    # issue 24: {latex: ...} was passed on as a condition: AttributeError 'left' to the student
    from robocheck.analyses.grading.conditions import judge_transition
    from robocheck.analyses.grading.submission import Latex

    for raw in (Latex(r"\|r\| < r_{low}"), Latex(r"\frac{1}{0"), "$\\|r\\| \\ge r_{severe}$"):
        j = judge_transition("trans_BA", raw)
        assert j.verdict in (Verdict.CORRECT, Verdict.INCORRECT, Verdict.UNREADABLE)
        assert "Error" not in j.feedback and "left" not in j.feedback


def test_the_judge_reads_answers_through_the_one_dispatch(monkeypatch):
    # the judge must call parse.parse_answer on a raw answer, never parse_condition itself
    from robocheck.analyses.grading import conditions as K

    seen = []

    def spy(key, raw):
        seen.append((key, raw))
        return K.parse_condition(raw)

    monkeypatch.setattr(K, "parse_answer", spy)
    assert judge_condition("trans_AC", "norm_r >= r_severe").verdict is Verdict.CORRECT
    assert seen == [("trans_AC", "norm_r >= r_severe")]


#: one threshold written for another, everything else right (exam text: A => B at
#: r_mild <= ||r|| < r_severe, B => A at ||r|| < r_low, A => C and B => C at ||r|| >= r_severe)
SWAPS = [
    ("trans_BA", "norm_r < r_severe", "r_low", "r_severe", True),
    ("trans_AB", "r_low <= norm_r < r_severe", "r_mild", "r_low", True),
    ("trans_AC", "norm_r >= r_mild", "r_severe", "r_mild", False),
    ("trans_BC", "norm_r >= r_low", "r_severe", "r_low", False),
]


@pytest.mark.parametrize("key, text, old, new, hysteresis", SWAPS)
def test_a_wrong_threshold_is_named_and_on_A_B_called_hysteresis(key, text, old, new, hysteresis):
    j = judge_condition(key, text)
    assert j.verdict is Verdict.INCORRECT and j.score == 0
    assert f"{new} where the reference has {old}" in j.feedback
    if hysteresis:
        assert j.evidence["recognised"] == "hysteresis_wrong_threshold"
        assert "Hysteresis on the wrong threshold" in j.feedback
        # the pair is named from the pack: A -> B enters at r_mild, B -> A returns below r_low
        assert "r_mild <= norm_r < r_severe" in j.feedback and "norm_r < r_low" in j.feedback
    else:
        assert j.evidence["recognised"] == "wrong_threshold" and "hysteresis" not in j.feedback.lower()


def test_two_errors_get_no_single_cause():
    # wrong threshold and a strict/non-strict slip together: neither name is claimed
    for key, text in (("trans_BA", "norm_r <= r_severe"), ("trans_AC", "norm_r > r_mild"),
                      ("trans_AB", "norm_r > r_mild")):  # no upper bound and > for >=
        j = judge_condition(key, text)
        assert j.verdict is Verdict.INCORRECT and "recognised" not in j.evidence, j.feedback
        assert "Hysteresis" not in j.feedback and "only at a threshold" not in j.feedback
        assert "Missing" not in j.feedback


def test_at_the_threshold_of_the_accepted_variant_is_a_boundary_slip():
    # B -> A may be ||r|| < r_mild (exam text); <= r_mild differs from it at r_mild only
    j = judge_condition("trans_BA", "norm_r <= r_mild")
    assert j.verdict is Verdict.INCORRECT and j.evidence["recognised"] == "boundary"
    assert judge_condition("trans_BA", "norm_r <= r_low").evidence["recognised"] == "boundary"


def test_a_missing_lower_bound_is_named():
    j = judge_condition("trans_AB", "norm_r < r_severe")
    assert j.evidence["recognised"] == "missing_lower_bound"
    assert "Missing lower bound" in j.feedback and "r_mild" in j.feedback


def test_the_boundary_slip_earns_the_rubrics_half():
    from robocheck.analyses.grading.conditions import judge_transition
    from robocheck.analyses.grading.rubric import default_rubric

    j = default_rubric().apply(judge_transition("trans_AC", "norm_r > r_severe"))
    assert j.score == 0.5 and "threshold itself" in j.feedback
