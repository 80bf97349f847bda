"""Grading against an examiner (issue 24, done-when): the agreement with hand marks.

``tests/data/examiner`` holds 24 realistic submissions (384 answers) and the points an
examiner gave each answer under the pack's rubric, written before the tool graded them
(see its README for the marking notes).  The tool must give the examiner's points on at
least 97 % of the answers, and every answer where it does not must be on the teacher's
review list: a difference nobody is told about is a wrong grade.
"""

from __future__ import annotations

import re
from collections import Counter
from pathlib import Path

import pytest
import yaml

from robocheck.analyses.grading.grade import grade_batch

HERE = Path(__file__).resolve().parent / "data" / "examiner"
#: the share of answers on which the tool must give the examiner's points
AGREEMENT = 0.97


@pytest.fixture(scope="module")
def graded():
    files = sorted(str(p) for p in HERE.glob("*.yaml") if p.name != "marks.yaml")
    marks = yaml.safe_load((HERE / "marks.yaml").read_text())
    return grade_batch(files).as_json(), marks


def _differences(data, marks):
    per_key, agree, differ = Counter(), Counter(), []
    for sub in data["submissions"]:
        name = Path(sub["file"]).name
        assert sub["status"] == "graded", (name, sub["error"])
        for e in sub["entries"]:
            key = "c" if e["key"] == "C" else e["key"]
            per_key[key] += 1
            if abs(e["score"] - marks[name][key]) < 1e-9:
                agree[key] += 1
            else:
                differ.append((name, e["key"], marks[name][key], e["score"], e["verdict"], e["feedback"]))
    return per_key, agree, differ


def test_every_answer_is_marked(graded):
    data, marks = graded
    assert len(data["submissions"]) == len(marks) == 24
    per_key, _, _ = _differences(data, marks)
    assert sum(per_key.values()) == 24 * 16 and all(n == 24 for n in per_key.values())


def test_the_tool_agrees_with_the_examiner(graded):
    data, marks = graded
    per_key, agree, differ = _differences(data, marks)
    share = sum(agree.values()) / sum(per_key.values())
    table = "\n".join(f"{k}: {agree[k]}/{n}" for k, n in per_key.items())
    shown = "\n".join(map(str, differ))
    assert share >= AGREEMENT, f"agreement {share:.1%}\n{table}\n{shown}"


def test_every_difference_is_on_the_review_list(graded):
    data, marks = graded
    _, _, differ = _differences(data, marks)
    review = {(Path(r["file"]).name, r["key"]) for r in data["summary"]["review"]}
    silent = [d for d in differ if (d[0], d[1]) not in review]
    assert not silent, "\n".join(map(str, silent))


def test_no_student_text_names_a_python_exception(graded):
    data, _ = graded
    # a class name such as AttributeError or KeyError, a traceback, Python's attribute message
    python = re.compile(r"\b[A-Z][A-Za-z]*(Error|Exception|Warning)\b|Traceback|object has no attribute")
    for sub in data["submissions"]:
        for e in sub["entries"]:
            assert not python.search(e["feedback"] or ""), (sub["file"], e["key"], e["feedback"])
