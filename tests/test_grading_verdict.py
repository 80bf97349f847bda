"""The verdict model and the table of answer keys."""

from dataclasses import replace

import pytest

from robocheck.analyses.core.errors import UnknownNameError
from robocheck.analyses.grading.keys import KEYS, Kind, answer_key
from robocheck.analyses.grading.verdict import AnswerJudgement, Verdict


def test_the_five_verdicts():
    assert [v.value for v in Verdict] == ["correct", "incorrect", "unreadable", "undecided", "missing"]


def test_a_judgement_checks_its_score_and_verdict():
    with pytest.raises(ValueError):
        AnswerJudgement("M", Verdict.CORRECT, 3.0, 2.0)
    with pytest.raises(TypeError):
        AnswerJudgement("M", "correct", 1.0, 1.0)


def test_the_record_is_the_json_entry_of_issue_9():
    j = AnswerJudgement("c", Verdict.INCORRECT, 0.5, 2.0, "test point", "entry 2 is wrong", {"point": {}})
    assert j.as_record() == {"key": "c", "verdict": "incorrect", "score": 0.5, "max_score": 2.0,
                             "method": "test point", "feedback": "entry 2 is wrong",
                             "answer": None, "answer_format": "text", "reference": None}
    # the texts are added; what the parser built stays out of the JSON
    k = AnswerJudgement("M", Verdict.CORRECT, 2.0, 2.0, answer="m2", reference="m2",
                        answer_parsed=object(), reference_parsed=object())
    assert (k.as_record()["answer"], k.as_record()["reference"]) == ("m2", "m2")
    assert "answer_parsed" not in k.as_record() and k == replace(k, answer_parsed=None)


def test_missing_invalid_undecided_score_nothing_and_say_why():
    for j in (AnswerJudgement.missing("M", 2.0), AnswerJudgement.unreadable("M", "bad", 2.0),
              AnswerJudgement.undecided("M", "timed out", 2.0)):
        assert j.score == 0.0 and j.max_score == 2.0 and j.feedback
    assert "teacher" in AnswerJudgement.undecided("M", "timed out").feedback


def test_the_keys_of_issue_9_and_their_kinds():
    assert list(KEYS) == ["M", "c", "C", "g", "qdd0", "pdd0_norm2", "q2_min", "q2_max",
                          "crossover_ratio", "rdot", "tau_A", "tau_B", "tau_C",
                          "trans_AB", "trans_AC", "trans_BC", "trans_BA"]
    assert {k for k, v in KEYS.items() if v.kind is Kind.LAW} == {"rdot", "tau_A", "tau_B", "tau_C"}
    assert KEYS["M"].shape == (2, 2) and KEYS["qdd0"].shape == (2, 1)
    assert all(v.exercise == (1 if v.kind.grammar == "ex1" else 2) for v in KEYS.values())
    with pytest.raises(UnknownNameError, match="did you mean 'crossover_ratio'"):
        answer_key("crossover")
