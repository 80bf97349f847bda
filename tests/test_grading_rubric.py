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
