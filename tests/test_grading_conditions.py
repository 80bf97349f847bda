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
    assert "without its upper bound" in j.feedback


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


@pytest.mark.parametrize("text", ["not norm_r < r_low", "norm_r < r_low or norm_r > r_severe",
                                  "norm_r == r_low", "norm_r != r_low", "norm_r", "r < r_low",
                                  "__import__('os')", "norm_r.real < 1", "(norm_r < 1) < 2",
                                  "norm_r < 'r_low'", "norm_r < r_low " * 300])
def test_refused_conditions_are_invalid_with_a_reason(text):
    with pytest.raises(ParseError):
        parse_condition(text)
    j = judge_condition("trans_BA", text)
    assert j.verdict is Verdict.UNREADABLE and j.evidence["reason"]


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
