"""Grading submissions and batches: the examples score what their comments say, bad files never stop a batch."""

import json
import shutil
import time
from concurrent.futures import ThreadPoolExecutor

import pytest
import yaml

from robocheck.analyses.core.data import builtin_path
from robocheck.analyses.core.errors import InputError
from robocheck.analyses.core.registry import RunContext
from robocheck.analyses.grading.grade import (WARM_UP_TIMEOUT, answer_keys, answer_keys_yaml,
                                              grade_batch, grade_submission, judge_answer, warm_up)
from robocheck.analyses.grading.rubric import SCORED_KEYS, default_rubric
from robocheck.analyses.grading.sandbox import Sandbox, judge_in_sandbox
from robocheck.analyses.grading.submission import read_submission

SUBMISSIONS = builtin_path("submissions")


@pytest.fixture(scope="module")
def examples():
    result = grade_batch([SUBMISSIONS])
    return {s.file.rsplit("/", 1)[-1]: s for s in result.submissions}, result


def _verdicts(sub):
    return {e.key: e.verdict.value for e in sub.entries}


def _recognised(sub):
    return {e.key: list(e.evidence.get("recognised") or []) for e in sub.entries}


def test_the_official_solution_scores_full_marks(examples):
    official = examples[0]["official.yaml"]
    assert official.status == "graded" and official.score == official.max_score == default_rubric().max_score
    assert set(_verdicts(official).values()) == {"correct"}
    assert [e.key for e in official.entries] == list(SCORED_KEYS)


def test_ada_has_her_three_slips(examples):
    ada = examples[0]["ada-example.yaml"]
    v, r = _verdicts(ada), _recognised(ada)
    wrong = {k for k, x in v.items() if x != "correct"}
    assert wrong == {"c", "g"}
    assert r["c"] == ["coriolis_factor_2"] and r["g"] == ["gravity_sign"]
    # B -> A at r_mild: accepted, with the note on the hysteresis and the hover episode's switches
    ba = next(e for e in ada.entries if e.key == "trans_BA")
    assert ba.verdict.value == "correct" and "hysteresis" in ba.feedback
    assert f"switches {ba.evidence['hover_switches']} times" in ba.feedback
    # the clipped q2_max is right
    assert v["q2_max"] == "correct"


def test_bruno_has_his_slips(examples):
    bruno = examples[0]["bruno-example.yaml"]
    v, r = _verdicts(bruno), _recognised(bruno)
    assert {k for k, x in v.items() if x != "correct"} == {
        "M", "qdd0", "q2_max", "crossover_ratio", "rdot", "tau_A", "tau_B", "tau_C", "trans_AB"}
    assert r["M"] == ["I2_forgotten"] and r["qdd0"] == ["scalar_for_vector"]
    assert r["q2_max"] == ["taylor_estimate"] and r["tau_C"] == ["gravity_missing_13"]
    assert r["rdot"] == ["sign_error_10"] and r["tau_B"] == ["projector_full_J"]
    assert r["trans_AB"] == ["missing_upper_bound"] and r["tau_A"] == ["missing_jdot_dq"]
    assert v["pdd0_norm2"] == "correct"  # the LaTeX answer
    m = next(e for e in bruno.entries if e.key == "M")
    assert 0 < m.score < m.max_score and "M[1,1]" in m.feedback  # partial credit, the entry named


def test_chiara_partial_hostile_and_unknown(examples):
    chiara = examples[0]["chiara-example.yaml"]
    v = _verdicts(chiara)
    assert v["g"] == "unreadable" and v["C"] == "correct" and "c" not in v
    assert v["qdd0"] == v["tau_A"] == "missing"
    assert chiara.unknown_keys == ("energy",)
    assert examples[1].summary()["unknown_keys"] == {chiara.file: ["energy"]}


def test_the_json_has_exactly_the_issues_fields(examples):
    data = examples[1].as_json()
    assert set(data) == {"submissions", "summary"}
    for s in data["submissions"]:
        assert list(s) == ["file", "student", "status", "error", "score", "max_score", "entries"]
        for e in s["entries"]:
            # the issue's fields first, then the texts added for the feedback pages
            assert list(e) == ["key", "verdict", "score", "max_score", "method", "feedback",
                               "answer", "answer_format", "reference"]
    summary = data["summary"]
    assert summary["graded"] == 4 and summary["success_rates"]["q2_min"] == 1.0
    assert sum(summary["histogram"]["counts"]) == 4
    ids = [e["id"] for e in summary["frequent_errors"]]
    assert "projector_full_J" in ids and "coriolis_factor_2" in ids
    json.dumps(data)


def test_a_batch_survives_bad_files_and_a_regrade_gives_the_same_bytes(tmp_path):
    shutil.copy(SUBMISSIONS / "ada-example.yaml", tmp_path / "a.yaml")
    (tmp_path / "b.yaml").write_text("student: Bad\nanswers: {M: [\n")
    (tmp_path / "c.yaml").write_text("student: [1, 2]\nexam: robotics2-2017-09-21\nanswers: {}\n")
    (tmp_path / "d.yaml").write_text("student: Typed\nexam: robotics2-2017-09-21\nanswers:\n  M: [1, 2]\n"
                                     "  q2_min: '-d_c2'\n")
    (tmp_path / "notes.txt").write_text("not a submission")
    first = grade_batch([tmp_path])
    status = {s.file.rsplit("/", 1)[-1]: s.status for s in first.submissions}
    assert status == {"a.yaml": "graded", "b.yaml": "unreadable", "c.yaml": "unreadable",
                      "d.yaml": "graded"}
    bad = {s.file.rsplit("/", 1)[-1]: s.error for s in first.submissions}
    assert "b.yaml:" in bad["b.yaml"] and "malformed" in bad["b.yaml"]
    assert "c.yaml:1" in bad["c.yaml"] and "student" in bad["c.yaml"]
    d = next(s for s in first.submissions if s.file.endswith("d.yaml"))
    assert _verdicts(d)["M"] == "unreadable" and _verdicts(d)["q2_min"] == "correct"
    again = grade_batch([tmp_path])
    assert first.json_text() == again.json_text()
    assert first.summary()["unreadable"] == 2


def test_the_batch_goes_through_ctx_map(tmp_path):
    for name in ("official", "ada-example"):
        shutil.copy(SUBMISSIONS / f"{name}.yaml", tmp_path / f"{name}.yaml")
    seen = []
    serial = grade_batch([tmp_path])
    with ThreadPoolExecutor(2) as pool:
        ctx = RunContext(executor=pool, progress=lambda m, d, t: seen.append((m, d, t)))
        parallel = grade_batch([tmp_path], ctx=ctx)
    assert parallel.json_text() == serial.json_text() and len(seen) == 2


def test_a_missing_path_is_bad_usage():
    with pytest.raises(InputError, match="no such file"):
        grade_batch(["/nonexistent/submissions"])


def test_a_hostile_answer_is_invalid_in_under_a_second(tmp_path):
    hostile = {"M": "__import__('os').system('touch " + str(tmp_path / "pwned") + "')",
               "q2_max": "9**9**9", "tau_B": "().__class__.__bases__",
               "trans_AB": "(" * 900 + "norm_r" + ")" * 900, "g": "[q1**(10**9), (lambda: q1)()]"}
    with Sandbox() as box:
        box.call(warm_up, timeout=WARM_UP_TIMEOUT)
        for key, text in hostile.items():
            start = time.perf_counter()
            j = judge_in_sandbox(judge_answer, key, text, sandbox=box, timeout=5.0)
            assert j.verdict.value == "unreadable", (key, j.feedback)
            assert time.perf_counter() - start < 1.0, key
    assert not (tmp_path / "pwned").exists()


def hanging_judge(key, answer, max_score=1.0):
    """A judge that hangs (a simplification that never ends)."""
    time.sleep(60)


def test_a_hanging_answer_is_undecided_not_zero(tmp_path):
    p = tmp_path / "slow.yaml"
    p.write_text(yaml.safe_dump({"student": "S", "exam": "robotics2-2017-09-21",
                                 "answers": {"q2_min": "-d_c2"}}))
    start = time.perf_counter()
    with Sandbox() as box:
        graded = grade_submission(read_submission(p), sandbox=box, timeout=0.5, judge=hanging_judge)
    e = next(e for e in graded.entries if e.key == "q2_min")
    assert e.verdict.value == "undecided" and "review" in e.feedback and e.score == 0.0
    assert next(e for e in graded.entries if e.key == "M").verdict.value == "missing"
    assert time.perf_counter() - start < 30


def test_the_answer_keys_reread_to_full_marks(tmp_path):
    keys = answer_keys()
    assert list(keys) == list(SCORED_KEYS)
    p = tmp_path / "keys.yaml"
    p.write_text(answer_keys_yaml())
    graded = grade_batch([p]).submissions[0]
    assert graded.score == graded.max_score, [(e.key, e.feedback) for e in graded.entries]


def test_entries_carry_the_texts_and_what_the_parser_built(examples):
    import sympy as sp

    from robocheck.analyses.core.symbols import I1, I2, dq1, dq2, m2, q2

    ada = {e.key: e for e in examples[0]["ada-example.yaml"].entries}
    m = ada["M"]
    assert m.answer == "Matrix([[m2*q2^2 + I2 + I1, 0], [0, m2]])"  # verbatim, as in the file
    expected = sp.Matrix([[I1 + I2 + m2 * q2**2, 0], [0, m2]])  # the exam's M
    assert sp.Matrix(m.answer_parsed) == expected == sp.Matrix(m.reference_parsed)
    assert m.reference is not None and "I1" in m.reference
    chiara = {e.key: e for e in examples[0]["chiara-example.yaml"].entries}
    assert chiara["g"].answer == "__import__('os').system('echo pwned')"
    assert chiara["g"].answer_parsed is None and chiara["g"].reference_parsed is not None
    assert chiara["qdd0"].answer is None and chiara["qdd0"].answer_parsed is None
    # the C answer is shown beside a factorisation whose C dq is the exam's c
    c_ref = sp.Matrix(chiara["C"].reference_parsed) * sp.Matrix([dq1, dq2])
    assert sp.simplify(c_ref - sp.Matrix([2 * m2 * q2 * dq1 * dq2, -m2 * q2 * dq1**2])) == sp.zeros(2, 1)
    bruno = {e.key: e for e in examples[0]["bruno-example.yaml"].entries}
    assert bruno["pdd0_norm2"].answer_format == "latex" and "\\frac" in bruno["pdd0_norm2"].answer
    assert type(bruno["tau_C"].answer_parsed).__name__ == "MatMul"  # K_r @ r, a law tree
