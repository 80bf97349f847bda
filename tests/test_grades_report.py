"""The files of a graded batch, rendered from the batch's JSON document."""

import csv
import html
import io
import json
import re

import pytest

from robocheck.analyses.grading.verdict import exception_names
from robocheck.reports.grades import (class_summary, grade_csv, gradescope_results, page_names,
                                      parse_grade_formats, render_grade_files, review_items)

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
    assert rows[0] == ["file", "student", "status", "M", "c", "score", "max_score", "error", "review"]
    assert rows[1] == ["sub/ada.yaml", "Ada", "graded", "2", "1", "3", "4", "", ""]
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


# -- the review list in every format (issue 24, item 3) -----------------------------------------

REVIEW_ANSWER = '<b>x"#[ =1'
REASON = "calls only to sqrt, sin, cos: '<i>'"


def reviewed_batch():
    """Ada: M unreadable (the rubric gave it 0.5 of 2), tau_B undecided (the judge failed);
    a FIFO skipped in the folder."""
    doc = batch()
    ada = doc["submissions"][0]
    ada["entries"][0] = dict(entry("M", "unreadable", 0.5, feedback="the answer could not be read: "
                                   + REASON, method="parse"), answer=REVIEW_ANSWER)
    ada["entries"].append(dict(entry("tau_B", "undecided", 0.0, 3.0, method="sandbox",
                                     feedback="could not be judged automatically; listed for the "
                                              "teacher's review"), answer="g + K_r @ r"))
    ada["score"], ada["max_score"] = 1.5, 7.0
    doc["summary"]["review"] = [
        {"file": ada["file"], "student": "Ada", "key": "M", "verdict": "unreadable", "reason": REASON,
         "answer": REVIEW_ANSWER, "answer_format": "text", "score": 0.5, "max_score": 2.0},
        {"file": ada["file"], "student": "Ada", "key": "tau_B", "verdict": "undecided",
         "reason": "judging failed inside the tool", "answer": "g + K_r @ r", "answer_format": "text",
         "score": 0.0, "max_score": 3.0, "detail": "AttributeError: 'Latex' object has no attribute 'left'"}]
    doc["summary"]["skipped"] = [{"file": "sub/pipe.yaml", "reason": "a named pipe (FIFO), not a file: not read"}]
    return doc


def test_the_csv_has_a_review_column_and_a_row_per_skipped_entry():
    rows = list(csv.DictReader(io.StringIO(grade_csv(reviewed_batch()).decode())))
    assert [r["review"] for r in rows] == ["M: unreadable; tau_B: undecided", "", "", ""]
    assert rows[0]["M"] == "0.5"  # the rubric's credit for an unreadable answer, shown
    assert rows[3]["file"] == "sub/pipe.yaml" and rows[3]["status"] == "skipped"
    assert "named pipe" in rows[3]["error"]


def test_the_class_page_opens_with_the_review_banner():
    page = render_grade_files(reviewed_batch(), ["html"])["index.html"].decode()
    banner = page[page.index('<section id="review"'):page.index('<section id="submissions"')]
    assert page.index('<section id="review"') < page.index("Table 1")
    assert "2 answers for the teacher's review" in html.unescape(banner)
    rows = re.findall(r"<tr><td.*?</tr>", banner, re.S)
    assert len(rows) == 2
    cells = [re.sub(r"<[^>]+>", "", c) for c in re.findall(r"<td[^>]*>(.*?)</td>", rows[0], re.S)]
    assert cells[:4] == ["sub/ada.yaml", "Ada", "M", "unreadable"]
    assert html.unescape(cells[4]) == REASON and html.unescape(cells[5]) == REVIEW_ANSWER
    assert cells[6] == "0.5 / 2"
    assert "<b>x" not in page and "&lt;b&gt;x&#34;#[ =1" in banner  # escaped, as written
    assert "AttributeError" not in page  # the detail is the JSON's and the log's
    assert "sub/pipe.yaml" in banner and "named pipe" in banner


def test_the_student_page_names_the_answers_under_review_and_no_exception():
    doc = reviewed_batch()
    files = render_grade_files(doc, ["html", "gradescope"])
    page = files[f"students/{page_names(doc)[0]}.html"].decode()
    note = page[page.index('<section id="review"'):page.index("Table 1")]
    assert "2 answers listed for the teacher's review" in html.unescape(note)
    assert 'href="#answer-M"' in note and 'href="#answer-tau_B"' in note and "0.5 / 2" in note
    assert exception_names(html.unescape(re.sub(r"<[^>]+>", " ", page))) == []
    bruno = files[f"students/{page_names(doc)[1]}.html"].decode()
    assert 'id="review"' not in bruno  # nothing of his to review


def test_gradescope_flags_the_answers_under_review():
    doc = reviewed_batch()
    ada = json.loads(render_grade_files(doc, ["gradescope"])[f"gradescope/{page_names(doc)[0]}/results.json"])
    tests = {t["name"]: t for t in ada["tests"]}
    for key in ("M", "tau_B"):
        assert tests[key]["visibility"] == "after_published" and tests[key]["tags"] == ["needs-review"]
    assert "visibility" not in tests["c"] and "tags" not in tests["c"]
    assert tests["M"]["score"] == 0.5
    assert ada["extra_data"]["review"] == [{"key": "M", "verdict": "unreadable"},
                                           {"key": "tau_B", "verdict": "undecided"}]
    assert "2 answers listed for the teacher's review: M, tau_B" == ada["output"]
    assert exception_names(json.dumps(ada)) == []


def test_the_json_keeps_the_review_list_with_the_detail():
    doc = json.loads(render_grade_files(reviewed_batch(), ["json"])["grades.json"])
    review = doc["summary"]["review"]
    assert [(r["key"], r["verdict"]) for r in review] == [("M", "unreadable"), ("tau_B", "undecided")]
    assert review[1]["detail"].startswith("AttributeError") and "detail" not in review[0]
    assert doc["summary"]["skipped"][0]["file"] == "sub/pipe.yaml"


def test_the_pdfs_carry_the_review_list():
    from pypdf import PdfReader

    doc = reviewed_batch()
    files = render_grade_files(doc, ["pdf"])

    def text(name):
        pages = PdfReader(io.BytesIO(files[name])).pages
        return " ".join(" ".join(p.extract_text() for p in pages).replace("\u200b", "").split())

    summary = text("grades.pdf")
    assert "2 answers for the teacher's review" in summary
    assert summary.index("for the teacher's review") < summary.index("Submissions")
    assert REVIEW_ANSWER in summary and "0.5 / 2" in summary and "named pipe" in summary
    assert "AttributeError" not in summary
    sheet = text(f"students/{page_names(doc)[0]}.pdf")
    assert "2 answers listed for the teacher's review" in sheet and exception_names(sheet) == []


def test_review_items_without_a_summary_are_read_off_the_entries():
    doc = reviewed_batch()
    del doc["summary"]
    assert [(r["key"], r["verdict"], r["score"]) for r in review_items(doc)] == [
        ("M", "unreadable", 0.5), ("tau_B", "undecided", 0.0)]
