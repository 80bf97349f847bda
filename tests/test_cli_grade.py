"""robocheck grade and answer-keys through the real command line (CliRunner)."""

import csv
import io
import json
import re
import shutil
from pathlib import Path

import pytest
from click.testing import CliRunner

from robocheck.cli.main import cli

ROOT = Path(__file__).resolve().parents[1]
SUBMISSIONS = ROOT / "examples" / "submissions"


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
    result = invoke("grade", folder, "-o", out, "-f", "csv,json,html,gradescope", "-j", "1", "-q")
    return result, out, json.loads((out / "grades.json").read_text())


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
    assert chiara["g"]["verdict"] == "invalid" and chiara["qdd0"]["verdict"] == "missing"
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
])
def test_bad_usage_is_one_line_exit_2_and_writes_nothing(tmp_path, args, fragment):
    out = tmp_path / "out"
    line = one_line_error(invoke(*args, "-o", out))
    assert fragment in line
    assert not out.exists()


def test_a_bad_rubric_names_its_field(tmp_path):
    rubric = tmp_path / "r.yaml"
    default = (ROOT / "examples" / "rubrics" / "default.yaml").read_text()
    assert "  M:\n    points: 2\n" in default
    rubric.write_text(default.replace("  M:\n    points: 2\n", "  M:\n    points: -3\n"))
    line = one_line_error(invoke("grade", SUBMISSIONS / "official.yaml", "--rubric", rubric, "-o",
                                 tmp_path / "out"))
    assert "r.yaml" in line and "M" in line
