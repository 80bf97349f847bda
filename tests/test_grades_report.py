"""The files of a graded batch, rendered from the batch's JSON document."""

import csv
import io
import json

import pytest

from robocheck.reports.grades import (class_summary, grade_csv, gradescope_results, page_names,
                                      parse_grade_formats, render_grade_files)

from conftest import HOSTILE


def entry(key, verdict, score, max_score=2.0, feedback="ok", method="structural"):
    return {"key": key, "verdict": verdict, "score": score, "max_score": max_score,
            "method": method, "feedback": feedback}


def batch(names=("Ada", "Bruno")):
    subs = [{"file": f"sub/{n.lower()}.yaml", "student": n, "status": "graded", "error": "",
             "score": 3.0, "max_score": 4.0,
             "entries": [entry("M", "correct", 2.0), entry("c", "incorrect", 1.0, feedback="factor 2")]}
            for n in names]
    subs.append({"file": "sub/broken.yaml", "student": "", "status": "unreadable",
                 "error": "broken.yaml: line 3: mapping values are not allowed here",
                 "score": 0.0, "max_score": 4.0, "entries": []})
    counts = [0] * 10
    counts[7] = len(names)
    summary = {"max_score": 4.0, "mean_score": 3.0, "success_rates": {"M": 1.0, "c": 0.0},
               "histogram": {"edges": [0.4 * k for k in range(11)], "counts": counts},
               "frequent_errors": [{"id": "coriolis_factor_2", "count": len(names)}],
               "undecided": []}
    return {"submissions": subs, "summary": summary}


def test_csv_has_a_row_per_submission_and_a_column_per_key():
    rows = list(csv.reader(io.StringIO(grade_csv(batch()).decode())))
    assert rows[0] == ["file", "student", "status", "M", "c", "score", "max_score", "error"]
    assert rows[1] == ["sub/ada.yaml", "Ada", "graded", "2", "1", "3", "4", ""]
    assert rows[3][2] == "unreadable" and rows[3][3:5] == ["", ""] and "line 3" in rows[3][7]


@pytest.mark.parametrize("name", ["=cmd|' /C calc'!A0", "+1", "-2+3", "@SUM(A1)", "\t=1"])
def test_csv_cells_never_start_a_formula(name):
    doc = batch(names=(name,))
    doc["submissions"][0]["file"] = name + ".yaml"
    rows = list(csv.reader(io.StringIO(grade_csv(doc).decode())))
    for cell in rows[1]:
        assert not cell.startswith(("=", "+", "-", "@", "\t", "\r")), cell


@pytest.mark.parametrize("hostile", HOSTILE)
def test_html_escapes_names_files_and_feedback(hostile):
    doc = batch(names=(hostile,))
    doc["submissions"][0]["entries"][1]["feedback"] = hostile
    files = render_grade_files(doc, ["html"])
    for name, data in files.items():
        text = data.decode()
        assert "<script>" not in text, name
    student = files[f"students/{page_names(doc)[0]}.html"].decode()
    assert "&lt;script&gt;" in student or "<script" not in hostile


def test_page_names_are_safe_and_distinct():
    doc = {"submissions": [{"file": "../../etc/passwd"}, {"file": "a/b/ADA Example.yaml"},
                           {"file": "a/b/ADA Example.yaml"}, {"file": "<>.yaml"}]}
    names = page_names(doc)
    assert names == ["001-passwd", "002-ada-example", "003-ada-example", "004-submission"]
    files = render_grade_files({"submissions": [dict(batch()["submissions"][0], file="../../x.yaml")]},
                               ["html", "gradescope"])
    assert all(".." not in p and not p.startswith("/") for p in files)


def test_gradescope_results_per_submission():
    doc = batch()
    files = render_grade_files(doc, ["gradescope"])
    assert sorted(files) == [f"gradescope/{n}/results.json" for n in page_names(doc)]
    ada = json.loads(files[f"gradescope/{page_names(doc)[0]}/results.json"])
    assert ada["score"] == 3.0
    assert [(t["name"], t["score"], t["max_score"]) for t in ada["tests"]] == [("M", 2.0, 2.0), ("c", 1.0, 2.0)]
    assert ada["tests"][1]["output"] == "incorrect: factor 2"
    broken = json.loads(gradescope_results(doc["submissions"][2]))
    assert broken["tests"] == [] and "could not be read" in broken["output"]


def test_summary_counts_by_hand():
    s = class_summary(batch(names=("A", "B", "C")))
    assert s["graded"] == 3 and s["unreadable"] == 1
    by_key = {k["key"]: k for k in s["per_key"]}
    assert by_key["M"]["counts"]["correct"] == 3 and by_key["c"]["counts"]["incorrect"] == 3
    assert by_key["M"]["rate"] == 1.0  # the batch's own rate, shown as given
    page = render_grade_files(batch(names=("A", "B", "C")), ["html"])["index.html"].decode()
    assert "coriolis_factor_2" in page and "mean score 3 of 4" in page


def test_same_batch_same_bytes():
    assert render_grade_files(batch(), ["csv", "json", "html", "gradescope"]) == \
        render_grade_files(batch(), ["csv", "json", "html", "gradescope"])


def test_unknown_format_lists_the_valid_ones():
    from robocheck.analyses.core.errors import UnknownNameError

    with pytest.raises(UnknownNameError, match="gradescope"):
        parse_grade_formats("csv,xlsx")
