"""Grading submissions and batches: the examples score what their comments say, bad files never stop a batch."""

import json
from pathlib import Path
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


# -- nothing scored 0 in silence; no exception name reaches a student (issue 24) ----------------

def crashing_judge(key, answer, max_score=1.0):
    """A judge with the issue's bugs: an AttributeError on a LaTeX law, a ZeroDivisionError, a
    worker that dies; the other keys are judged correct."""
    from robocheck.analyses.grading.verdict import AnswerJudgement, Verdict

    if key == "tau_B":
        raise AttributeError("'Latex' object has no attribute 'left'")
    if key == "M":
        return 1 / 0
    if key == "g":
        import os

        os._exit(3)
    if key == "c":
        # a judge that lets the exception slip into its own feedback
        return AnswerJudgement(key, Verdict.INCORRECT, 0.0, max_score, "numeric",
                               "judging failed: sympy.matrices.common.ShapeError: (6, 6) @ (3, 1)")
    return AnswerJudgement(key, Verdict.CORRECT, max_score, max_score, "test", "right")


@pytest.fixture(scope="module")
def crashed(tmp_path_factory):
    from robocheck.analyses.grading.grade import ClassResult

    d = tmp_path_factory.mktemp("crash")
    shutil.copy(SUBMISSIONS / "official.yaml", d / "official.yaml")
    with Sandbox() as box:
        graded = grade_submission(read_submission(d / "official.yaml"), sandbox=box,
                                  judge=crashing_judge, timeout=20.0)
    rubric = default_rubric()
    return graded, ClassResult([graded], rubric.name, rubric.max_score)


def test_a_crashing_judge_is_undecided_and_listed_with_the_detail_for_the_teacher(crashed):
    graded, result = crashed
    v = _verdicts(graded)
    assert {k for k, x in v.items() if x != "correct"} == {"M", "c", "g", "tau_B"}
    assert {v[k] for k in ("M", "c", "g", "tau_B")} == {"undecided"}
    review = {r["key"]: r for r in result.summary()["review"]}
    assert set(review) == {"M", "c", "g", "tau_B"}
    assert review["tau_B"]["detail"] == "AttributeError: 'Latex' object has no attribute 'left'"
    assert review["M"]["detail"].startswith("ZeroDivisionError")
    assert "stopped" in review["g"]["detail"] and "ShapeError" in review["c"]["detail"]
    assert review["tau_B"]["answer"].startswith("J_p.T @ Lambda") and review["tau_B"]["student"]
    assert graded.score == sum(e.max_score for e in graded.entries if e.key not in review)


def test_no_exception_name_reaches_a_student_facing_field_or_page(crashed):
    from pypdf import PdfReader
    import io
    import re

    from robocheck.analyses.grading.verdict import exception_names
    from robocheck.reports.grades import page_names, render_grade_files

    graded, result = crashed
    doc = result.as_json()
    for e in doc["submissions"][0]["entries"]:  # what the student's page and Gradescope show
        for field in ("feedback", "method", "verdict"):
            assert exception_names(e[field]) == [], (e["key"], field, e[field])
    files = render_grade_files(doc, ["html", "pdf", "gradescope"], result.parsed())
    name = page_names(doc)[0]
    page = re.sub(r"<[^>]+>", " ", files[f"students/{name}.html"].decode())
    sheet = " ".join(p.extract_text() for p in PdfReader(io.BytesIO(files[f"students/{name}.pdf"])).pages)
    gradescope = files[f"gradescope/{name}/results.json"].decode()
    for text in (page, sheet, gradescope):
        assert exception_names(text) == [] and "Traceback" not in text
        assert "teacher" in text  # and each says who will look at them
    # the teacher's JSON has them
    assert "AttributeError" in json.dumps(doc["summary"]["review"])


def test_an_answer_of_the_wrong_type_gets_the_rubrics_unreadable_credit(tmp_path):
    from dataclasses import replace

    p = tmp_path / "typed.yaml"
    p.write_text("student: Typed\nexam: robotics2-2017-09-21\nanswers:\n  M: [1, 2]\n  q2_min: '-d_c2'\n")
    rubric = replace(default_rubric(), unreadable=0.25)
    result = grade_batch([p], rubric)
    m = next(e for e in result.submissions[0].entries if e.key == "M")
    assert m.verdict.value == "unreadable" and m.score == 0.25 * rubric.points("M")
    [item] = [r for r in result.summary()["review"] if r["key"] == "M"]
    assert item["score"] == 0.25 * rubric.points("M") and "got a list" in item["reason"]


OFFICIAL_TEXT = (SUBMISSIONS / "official.yaml").read_text()


@pytest.mark.parametrize("deep", [
    '"' + "[" * 300 + "q1" + "]" * 300 + '"',    # the issue's case: quoted, text to YAML
    "[" * 300 + "q1" + "]" * 300,                # a YAML structure, 300 deep
    "[" * 3000 + "q1" + "]" * 3000,              # past libyaml's nesting limit
])
def test_one_deep_answer_is_refused_alone_and_the_fifteen_others_are_judged(tmp_path, deep):
    line = next(r for r in OFFICIAL_TEXT.splitlines() if r.startswith("  M: "))
    p = tmp_path / "deep.yaml"
    p.write_text(OFFICIAL_TEXT.replace(line, "  M: " + deep))
    sub = grade_batch([p]).submissions[0]
    assert sub.status == "graded", sub.error
    v = _verdicts(sub)
    assert v.pop("M") == "unreadable"
    assert len(v) == 15 and set(v.values()) == {"correct"}  # the official solution's answers
    m = next(e for e in sub.entries if e.key == "M")
    assert "deep" in m.feedback or "nested" in m.feedback, m.feedback


def test_a_fifo_and_a_dev_zero_link_in_a_folder_are_skipped_and_listed(tmp_path):
    import os
    import threading

    shutil.copy(SUBMISSIONS / "official.yaml", tmp_path / "a.yaml")
    os.mkfifo(tmp_path / "pipe.yaml")
    os.symlink("/dev/zero", tmp_path / "zero.yaml")
    (tmp_path / "dir.yaml").mkdir()
    out = {}
    worker = threading.Thread(target=lambda: out.update(result=grade_batch([tmp_path])), daemon=True)
    worker.start()
    worker.join(120)  # a FIFO opened for reading would block here for ever
    assert not worker.is_alive(), "grading blocked on a folder entry that is not a file"
    result = out["result"]
    assert [s.file for s in result.submissions] == [str(tmp_path / "a.yaml")]
    skipped = {Path(s["file"]).name: s["reason"] for s in result.summary()["skipped"]}
    assert set(skipped) == {"dir.yaml", "pipe.yaml", "zero.yaml"}
    assert "named pipe" in skipped["pipe.yaml"] and "/dev/zero" in skipped["zero.yaml"]
    assert "folder" in skipped["dir.yaml"] and all("not read" in r for r in skipped.values())


def test_frequent_errors_count_the_errors_named_beside_another():
    """An answer with two errors gets no credit for either (the rubric's rules need the one
    difference) but the class summary still counts both, once each."""
    from robocheck.analyses.grading.grade import ClassResult, GradedSubmission
    from robocheck.analyses.grading.verdict import AnswerJudgement, Verdict

    two = AnswerJudgement("c", Verdict.INCORRECT, 0.0, 2.0, "numeric", "two errors",
                          {"named": ["coriolis_factor_2", "coriolis_sign"]})
    one = AnswerJudgement("c", Verdict.INCORRECT, 1.0, 2.0, "numeric", "one error",
                          {"recognised": ["coriolis_factor_2"], "named": ["coriolis_factor_2"]})
    subs = [GradedSubmission(f"{i}.yaml", "s", "graded", "", 0.0, 25.0, [j])
            for i, j in enumerate((two, one))]
    assert dict(ClassResult(subs, "default", 25.0).frequent_errors) == {
        "coriolis_factor_2": 2, "coriolis_sign": 1}
