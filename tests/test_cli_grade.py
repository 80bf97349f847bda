"""robocheck grade and answer-keys through the real command line (CliRunner)."""

import csv
import html
import io
import json
import os
import re
import shutil
import threading
from pathlib import Path

import pytest
import yaml
from click.testing import CliRunner
from pypdf import PdfReader

from robocheck.cli.main import cli

ROOT = Path(__file__).resolve().parents[1]
SUBMISSIONS = ROOT / "examples" / "submissions"
HOSTILE_NAME = '$x$ #eval("1") <b>'
HOSTILE_ANSWER = '<b>&"\'#['


def invoke(*args):
    return CliRunner().invoke(cli, [str(a) for a in args], catch_exceptions=False)


def one_line_error(result):
    assert result.exit_code == 2, (result.exit_code, result.output)
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("robocheck: error: "), result.stderr
    return lines[0]


@pytest.fixture(scope="module")
def graded(tmp_path_factory):
    out = tmp_path_factory.mktemp("grades")
    folder = tmp_path_factory.mktemp("subs")
    for f in SUBMISSIONS.glob("*.yaml"):
        shutil.copy(f, folder / f.name)
    (folder / "zz-broken.yaml").write_text("student: [unclosed\nanswers: {M: 1\n")
    (folder / "zz-hostile.yaml").write_text(yaml.safe_dump(
        {"student": HOSTILE_NAME, "exam": "robotics2-2017-09-21",
         "answers": {"M": HOSTILE_ANSWER, "q2_min": "-d_c2"}}))
    # folder entries that are not files: skipped and listed, never read (a FIFO would block)
    os.mkfifo(folder / "zz-pipe.yaml")
    os.symlink("/dev/zero", folder / "zz-zero.yaml")
    result = _in_time(lambda: invoke("grade", folder, "-o", out, "-f", "csv,json,html,pdf,gradescope",
                                     "-j", "1", "-q"), 600)
    return result, out, json.loads((out / "grades.json").read_text())


def _in_time(call, seconds):
    """``call()``, failing (not hanging) when it does not return within ``seconds``."""
    box = {}
    worker = threading.Thread(target=lambda: box.update(value=call()), daemon=True)
    worker.start()
    worker.join(seconds)
    assert not worker.is_alive(), f"did not return within {seconds} s (blocked on a FIFO?)"
    return box["value"]


def test_a_batch_with_an_unreadable_file_grades_the_rest_and_exits_1(graded):
    result, out, doc = graded
    assert result.exit_code == 1, result.output
    by_file = {Path(s["file"]).name: s for s in doc["submissions"]}
    broken = by_file["zz-broken.yaml"]
    assert broken["status"] == "unreadable" and re.search(r"zz-broken\.yaml:\d+: ", broken["error"])
    assert all(s["status"] == "graded" for n, s in by_file.items() if n != "zz-broken.yaml")
    for name in ("grades.csv", "grades.json", "index.html"):
        assert (out / name).stat().st_size > 100
    assert len(list((out / "gradescope").glob("*/results.json"))) == len(doc["submissions"])
    assert len(list((out / "students").glob("*.html"))) == len(doc["submissions"])
    assert len(list((out / "students").glob("*.pdf"))) == len(doc["submissions"])
    assert (out / "grades.pdf").read_bytes().startswith(b"%PDF")
    index = (out / "index.html").read_text()
    for href in re.findall(r'href="([^"#]+)"', index):  # every link of the summary page resolves
        assert (out / href).is_file(), href


def _pdf_text(path) -> str:
    return " ".join(" ".join(p.extract_text() for p in PdfReader(path).pages).replace("\u200b", "").split())


def _answer_block(page: str, key: str) -> tuple[str, str]:
    """The "your answer" and "reference" halves of one answer's block on a student page."""
    block = re.search(rf'<article class="answer" id="answer-{key}">(.*?)</article>', page, re.S).group(1)
    given, _, reference = block.partition('class="answer-side answer-reference"')
    return given, reference


def test_the_student_page_typesets_both_answers_of_M(graded):
    _, out, _ = graded
    page = next((out / "students").glob("*ada-example.html")).read_text()
    for half in _answer_block(page, "M"):
        [math] = re.findall(r"<math.*?</math>", half, re.S)
        # M = [[I1 + I2 + m2 q2^2, 0], [0, m2]] (the exam): a 2x2 table over I, m and q
        assert math.count("<mtr>") == 2 and math.count("<mtd") == 4
        identifiers = set(re.findall(r"<mi>(\w)</mi>", math))
        assert {"I", "m", "q"} <= identifiers, identifiers
        assert "<msubsup><mi>q</mi><mn>2</mn><mn>2</mn></msubsup>" in math or "<mi>q</mi>" in math
    assert "as written: <code>Matrix([[m2*q2^2 + I2 + I1, 0], [0, m2]])</code>" in page


def test_every_read_answer_is_typeset(graded):
    _, out, doc = graded
    checked = 0
    for sub, page in ((s, p) for s in doc["submissions"] if s["status"] == "graded"
                      for p in (out / "students").glob(f"*{Path(s['file']).stem}.html")):
        text = page.read_text()
        for e in sub["entries"]:
            given, reference = _answer_block(text, e["key"])
            assert "<math" in reference, (sub["file"], e["key"])
            read = e["verdict"] not in ("unreadable", "missing", "undecided")
            assert ("<math" in given) == read, (sub["file"], e["key"], e["verdict"])
            checked += read
    assert checked >= 40  # four example files and the hostile one, most answers read


def test_format_pdf_writes_one_pdf_per_submission_and_nothing_else(tmp_path):
    out = tmp_path / "out"
    done = invoke("grade", SUBMISSIONS / "official.yaml", SUBMISSIONS / "chiara-example.yaml",
                  "-o", out, "-f", "pdf", "-q", "-j", "1")
    assert done.exit_code == 0, done.output
    written = sorted(str(p.relative_to(out)) for p in out.rglob("*") if p.is_file())
    assert written == ["grades.pdf", "students/001-official.pdf", "students/002-chiara-example.pdf"]
    assert _pdf_text(out / "students" / "002-chiara-example.pdf").startswith("Chiara <Example> & co")


def test_a_hostile_name_and_answer_are_shown_literally_and_never_run(graded):
    _, out, doc = graded
    sub = next(s for s in doc["submissions"] if s["file"].endswith("zz-hostile.yaml"))
    m = next(e for e in sub["entries"] if e["key"] == "M")
    assert sub["student"] == HOSTILE_NAME and m["answer"] == HOSTILE_ANSWER and m["verdict"] == "unreadable"
    page = next((out / "students").glob("*zz-hostile.html")).read_text()
    assert "<b>" not in page and "&lt;b&gt;&amp;&#34;&#39;#[" in page
    given, _ = _answer_block(page, "M")
    assert "<math" not in given  # never typeset from a failed parse
    text = _pdf_text(next((out / "students").glob("*zz-hostile.pdf")))
    assert text.startswith(HOSTILE_NAME) and HOSTILE_ANSWER in text
    assert HOSTILE_NAME in _pdf_text(out / "grades.pdf")


def test_the_official_solution_scores_full_marks(graded):
    _, _, doc = graded
    official = next(s for s in doc["submissions"] if s["file"].endswith("official.yaml"))
    assert official["score"] == official["max_score"] > 0
    assert {e["verdict"] for e in official["entries"]} == {"correct"}


def test_the_students_slips_are_found(graded):
    _, out, doc = graded
    bruno = {e["key"]: e for s in doc["submissions"] if s["file"].endswith("bruno-example.yaml")
             for e in s["entries"]}
    # his header comment: Taylor estimate for q2_max, gravity missing from (13), A -> B unbounded
    assert bruno["q2_max"]["verdict"] == "incorrect" and bruno["tau_C"]["verdict"] == "incorrect"
    assert bruno["trans_AB"]["verdict"] == "incorrect"
    chiara = {e["key"]: e for s in doc["submissions"] if s["file"].endswith("chiara-example.yaml")
              for e in s["entries"]}
    assert chiara["g"]["verdict"] == "unreadable" and chiara["qdd0"]["verdict"] == "missing"
    page = next((out / "students").glob("*chiara*.html")).read_text()
    assert "Chiara &lt;Example&gt; &amp; co" in page and "<Example>" not in page
    rows = list(csv.reader(io.StringIO((out / "grades.csv").read_text())))
    assert [r[1] for r in rows[1:] if r[1].startswith("Chiara")] == ["Chiara <Example> & co"]


def test_min_score_turns_a_low_score_into_exit_1(tmp_path):
    ok = invoke("grade", SUBMISSIONS / "official.yaml", "-o", tmp_path / "a", "-f", "json", "-q",
                "-j", "1", "--min-score", "1")
    assert ok.exit_code == 0, ok.output
    low = invoke("grade", SUBMISSIONS / "chiara-example.yaml", "-o", tmp_path / "b", "-f", "json",
                 "-q", "-j", "1", "--min-score", "20")
    assert low.exit_code == 1


def test_answer_keys_grade_to_full_marks(tmp_path):
    keys = invoke("answer-keys")
    assert keys.exit_code == 0
    (tmp_path / "key.yaml").write_text(keys.output)
    done = invoke("grade", tmp_path / "key.yaml", "-o", tmp_path / "out", "-f", "json", "-q", "-j", "1")
    assert done.exit_code == 0, done.output
    sub = json.loads((tmp_path / "out" / "grades.json").read_text())["submissions"][0]
    assert sub["score"] == sub["max_score"] > 0


@pytest.mark.parametrize("args, fragment", [
    (["grade", "no/such/folder"], "no/such/folder"),
    (["grade", str(SUBMISSIONS / "official.yaml"), "--rubric", "no-rubric.yaml"], "no-rubric.yaml"),
    (["grade", str(SUBMISSIONS / "official.yaml"), "-f", "xlsx"], "xlsx"),
    (["grade", str(SUBMISSIONS / "official.yaml"), "-f", "pdf,xlsx"], "xlsx"),
])
def test_bad_usage_is_one_line_exit_2_and_writes_nothing(tmp_path, args, fragment):
    out = tmp_path / "out"
    line = one_line_error(invoke(*args, "-o", out))
    assert fragment in line
    assert not out.exists()


def test_a_bad_rubric_names_its_field(tmp_path):
    rubric = tmp_path / "r.yaml"
    default = (ROOT / "analyses" / "exams" / "robotics2_2017_09_21" / "rubric.yaml").read_text()
    assert "  M:\n    points: 2\n" in default
    rubric.write_text(default.replace("  M:\n    points: 2\n", "  M:\n    points: -3\n"))
    line = one_line_error(invoke("grade", SUBMISSIONS / "official.yaml", "--rubric", rubric, "-o",
                                 tmp_path / "out"))
    assert "r.yaml" in line and "M" in line


# -- the review list in every format; skipped entries; the teacher's log (issue 24) -------------

def _review(doc):
    return {(Path(r["file"]).name, r["key"]): r for r in doc["summary"]["review"]}


def test_the_review_list_is_in_the_json(graded):
    _, _, doc = graded
    review = _review(doc)
    # Chiara's g (code, refused) and the hostile M: unreadable, on the list with the text as written
    assert review[("chiara-example.yaml", "g")]["verdict"] == "unreadable"
    assert review[("chiara-example.yaml", "g")]["answer"] == "__import__('os').system('echo pwned')"
    assert review[("zz-hostile.yaml", "M")]["answer"] == HOSTILE_ANSWER
    assert review[("zz-hostile.yaml", "M")]["student"] == HOSTILE_NAME
    # every unreadable or undecided entry is on it, and nothing else
    listed = {(Path(s["file"]).name, e["key"]) for s in doc["submissions"] for e in s["entries"]
              if e["verdict"] in ("unreadable", "undecided")}
    assert set(review) == listed
    for r in review.values():
        assert r["reason"] and r["max_score"] > 0 and 0 <= r["score"] <= r["max_score"]
    skipped = {Path(k["file"]).name: k["reason"] for k in doc["summary"]["skipped"]}
    assert set(skipped) == {"zz-pipe.yaml", "zz-zero.yaml"}
    assert "named pipe" in skipped["zz-pipe.yaml"] and "/dev/zero" in skipped["zz-zero.yaml"]


def test_the_review_list_is_in_the_csv(graded):
    _, out, doc = graded
    rows = {Path(r["file"]).name: r for r in csv.DictReader(io.StringIO((out / "grades.csv").read_text()))}
    for (name, key), r in _review(doc).items():
        assert f"{key}: {r['verdict']}" in rows[name]["review"].split("; ")
    assert rows["official.yaml"]["review"] == ""
    assert rows["zz-pipe.yaml"]["status"] == rows["zz-zero.yaml"]["status"] == "skipped"


def test_the_review_list_opens_the_class_page(graded):
    _, out, doc = graded
    page = (out / "index.html").read_text()
    banner = page[page.index('<section id="review"'):page.index('<section id="submissions"')]
    text = html.unescape(re.sub(r"<[^>]+>", " ", banner))
    n = len(doc["summary"]["review"])
    assert f"{n} answer{'' if n == 1 else 's'} for the teacher's review" in text
    assert len(re.findall(r"<tr><td", banner)) == n
    assert "&lt;b&gt;&amp;&#34;&#39;#[" in banner and HOSTILE_ANSWER not in banner  # escaped
    assert "zz-pipe.yaml" in banner and "zz-zero.yaml" in banner


def test_the_review_list_is_in_the_class_pdf_and_the_students_pages(graded):
    _, out, doc = graded
    summary = _pdf_text(out / "grades.pdf")
    assert "for the teacher's review" in summary and HOSTILE_ANSWER in summary
    assert summary.index("for the teacher's review") < summary.index("Submissions")
    page = next((out / "students").glob("*chiara-example.html")).read_text()
    assert 'id="review"' in page and 'href="#answer-g"' in page
    assert "listed for the teacher's review" in _pdf_text(next((out / "students").glob("*chiara-example.pdf")))
    official = next((out / "students").glob("*official.html")).read_text()
    assert 'id="review"' not in official


def test_the_review_list_flags_gradescope_tests(graded):
    _, out, _ = graded
    chiara = json.loads(next((out / "gradescope").glob("*chiara-example/results.json")).read_text())
    g = next(t for t in chiara["tests"] if t["name"] == "g")
    assert g["visibility"] == "after_published" and g["tags"] == ["needs-review"]
    assert {"key": "g", "verdict": "unreadable"} in chiara["extra_data"]["review"]


def test_skipped_entries_are_warned_about_and_counted(tmp_path):
    folder = tmp_path / "subs"
    folder.mkdir()
    shutil.copy(SUBMISSIONS / "official.yaml", folder / "a.yaml")
    os.mkfifo(folder / "pipe.yaml")
    os.symlink("/dev/zero", folder / "zero.yaml")
    done = _in_time(lambda: invoke("grade", folder, "-o", tmp_path / "out", "-f", "json", "-j", "1"), 300)
    assert done.exit_code == 1, done.output  # not every file of the folder was graded
    warnings = [line for line in done.stderr.splitlines() if "warning: skipped" in line]
    assert len(warnings) == 2 and any("pipe.yaml: a named pipe" in w for w in warnings)
    assert "2 skipped (not files)" in done.stdout
    assert all("Traceback" not in line for line in done.stderr.splitlines())


def test_a_folder_of_nothing_but_fifos_is_one_line_of_bad_usage(tmp_path):
    os.mkfifo(tmp_path / "pipe.yaml")
    line = one_line_error(_in_time(lambda: invoke("grade", tmp_path, "-o", tmp_path / "out"), 60))
    assert "no .yaml submission files" in line and "1 skipped" in line
