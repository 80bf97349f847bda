"""robocheck exam new / exam check: a teacher's copy of the built-in pack, and a pack
read and checked with one clear line for what is wrong (exit 2), nothing overwritten."""

from pathlib import Path

import pytest
from click.testing import CliRunner

from robocheck.analyses.exams import BUILTIN_PACKS, exam
from robocheck.cli.main import cli

PACK = BUILTIN_PACKS["robotics2-2017-09-21"]


def invoke(*args):
    return CliRunner().invoke(cli, [str(a) for a in args])


def one_line(result) -> str:
    assert result.exit_code == 2, result.output
    lines = [l for l in result.stderr.splitlines() if l.strip()]
    assert len(lines) == 1 and lines[0].startswith("robocheck: error: "), result.stderr
    assert "Traceback" not in result.output
    return lines[0]


def test_new_copies_the_pack_and_check_reads_it(tmp_path):
    dest = tmp_path / "mine"
    done = invoke("exam", "new", dest)
    assert done.exit_code == 0 and "3 files" in done.stdout
    assert sorted(p.name for p in dest.iterdir()) == ["exam.txt", "exam.yaml", "rubric.yaml"]
    assert all((dest / p.name).read_bytes() == p.read_bytes() for p in dest.iterdir()
               for p in [PACK / p.name])
    checked = invoke("exam", "check", dest)
    e = exam()
    assert checked.exit_code == 0, checked.output
    assert checked.stdout.strip() == (f"{e.id}: {e.title}: 2 exercises, {len(e.questions)} questions, "
                                      f"{len(e.keys)} answer keys, 25 points")


def test_an_edited_pack_is_read_with_its_edits(tmp_path):
    dest = tmp_path / "mine"
    assert invoke("exam", "new", dest).exit_code == 0
    text = (dest / "exam.yaml").read_text().replace("title: Robotics II, 21 September 2017",
                                                     "title: Robotics II, 3 June 2031")
    (dest / "exam.yaml").write_text(text)
    rubric = (dest / "rubric.yaml").read_text().replace("  tau_B:\n    points: 3\n",
                                                         "  tau_B:\n    points: 5\n")
    (dest / "rubric.yaml").write_text(rubric)
    out = invoke("exam", "check", dest).stdout
    assert "Robotics II, 3 June 2031" in out and "27 points" in out


@pytest.mark.parametrize("setup, args, fragment", [
    (lambda d: (d.mkdir(), (d / "keep.txt").write_text("mine")), ["exam", "new", "{d}"],
     "is a folder that is not empty"),
    (lambda d: d.write_text("a file"), ["exam", "new", "{d}"], "is a file"),
    (lambda d: None, ["exam", "new", "{d}", "--from", "robotics2-2017-09-22"],
     "unknown exam pack 'robotics2-2017-09-22'; did you mean 'robotics2-2017-09-21'?"),
    (lambda d: d.mkdir(), ["exam", "check", "{d}"], "exam.yaml: exam pack not found"),
])
def test_bad_use_is_one_line_and_touches_nothing(tmp_path, setup, args, fragment):
    d = tmp_path / "dest"
    setup(d)
    before = sorted(p.name for p in tmp_path.rglob("*"))
    line = one_line(invoke(*[a.replace("{d}", str(d)) for a in args]))
    assert fragment in line
    assert sorted(p.name for p in tmp_path.rglob("*")) == before
    if d.is_dir() and (d / "keep.txt").exists():
        assert (d / "keep.txt").read_text() == "mine"


def test_a_broken_copy_is_refused_at_its_line(tmp_path):
    dest = tmp_path / "mine"
    assert invoke("exam", "new", dest).exit_code == 0
    text = (dest / "exam.yaml").read_text()
    (dest / "exam.yaml").write_text(text.replace("keys: [qdd0]", "keys: [qdd0, M]"))
    line = one_line(invoke("exam", "check", dest))
    assert "exam.yaml:" in line and "asked for by questions 1.1 and 1.2" in line
    (dest / "exam.yaml").write_text(text)
    rubric = (dest / "rubric.yaml").read_text()
    (dest / "rubric.yaml").write_text(rubric.replace("  M:\n    points: 2\n", "  M:\n    points: x\n"))
    line = one_line(invoke("exam", "check", dest))
    assert "rubric.yaml" in line and "keys.M.points: must be a number" in line
