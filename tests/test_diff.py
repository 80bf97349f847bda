"""robocheck diff: hand-made result pairs in tests/data/diff, expected changes written by hand."""

import json
import shutil
from pathlib import Path

import pytest
import sympy as sp
from click.testing import CliRunner

from robocheck.analyses.core.errors import InputError
from robocheck.analyses.core.symbols import alpha, g0, m2, q1, q2
from robocheck.analyses.grading.parse import parse_expression
from robocheck.cli.main import cli
from robocheck.reports.diff import diff_results, load_results, moved

DATA = Path(__file__).resolve().parent / "data" / "diff"
PINNED = Path(__file__).resolve().parent / "pinned"


def invoke(*args):
    return CliRunner().invoke(cli, [str(a) for a in args], env={"GITHUB_ACTIONS": None})


def summary(changes):
    return [(c.kind, c.key, c.old if len(str(c.old)) < 20 else "…",
             c.new if len(str(c.new)) < 20 else "…", c.regression) for c in changes]


def test_hand_made_pair():
    # old/ holds NAME.json, new/ holds NAME/NAME.json: both layouts are read
    changes = diff_results(load_results(DATA / "old"), load_results(DATA / "new"))
    assert summary(changes) == [
        ("quantity", "gone", "present", "removed", True),
        ("quantity", "added", "absent", "added", False),
        ("quantity", "T", "…", "…", False),          # rewritten, the same function
        ("quantity", "g", "…", "…", True),           # sin(alpha) became cos(alpha)
        ("quantity", "h_max", [0.5, 2.0], [0.6, 2.0], False),
        ("quantity", "trig", "sin(q1)**2", "1 - cos(q1)**2", False),
        ("check", "removed", "present", "removed", True),
        ("check", "e", "absent", "FAIL", True),
        ("check", "f", "absent", "added", False),
        ("check", "b", "pass", "FAIL", True),
        ("check", "c", "undecided", "pass", False),
        ("claim", "eq-8", "holds", "does not hold", True),
    ]
    # ratio moved by 4e-9 relative, residual by 4e-13 absolute: inside the tolerances
    assert not [c for c in changes if c.key in ("ratio", "residual", "M", "a", "d", "eq-3", "m2")]


def test_the_difference_is_symbolic():
    changes = {c.key: c for c in diff_results(load_results(DATA / "old"), load_results(DATA / "new"))}
    got = parse_expression(changes["g"].difference)
    expected = sp.Matrix([g0 * m2 * q2 * (sp.cos(alpha) - sp.sin(alpha)) * sp.cos(q1), 0])
    assert sp.simplify(got - expected) == sp.zeros(2, 1)
    assert changes["trig"].difference == "" and "proved equal" in changes["trig"].note


def test_episodes_states_and_metrics():
    changes = diff_results(load_results(DATA / "episodes" / "old.json"),
                           load_results(DATA / "episodes" / "new.json"))
    assert summary(changes) == [
        ("episode", "bump states", ["A", "B", "A"], ["A", "B", "C"], False),
        ("metric", "bump.switches", 2, 3, False),
        ("metric", "bump.t_stop", None, 2.5, False),
        ("metric", "bump.transition_times", [0.751, 2.417], [0.751, 2.5], False),
    ]
    # detection_delay moved by 1e-10 s (rel 8e-10): below the default rtol, above 1e-10
    loose = diff_results(load_results(DATA / "episodes" / "old.json"),
                         load_results(DATA / "episodes" / "new.json"), rtol=1e-10, atol=0)
    assert "bump.detection_delay" in [c.key for c in loose]


def test_moved_by_hand():
    assert not moved(1.0, 1.0 + 1e-7)
    assert moved(1.0, 1.0 + 1e-5)
    assert moved("nan", 1.0) and not moved("nan", "nan") and not moved("inf", "inf")
    assert moved([1, 2], [1, 2, 3]) and moved(None, 0.0) and moved(True, 1)


def test_cli_exit_codes_and_formats(tmp_path):
    regress = invoke("diff", DATA / "old", DATA / "new")
    assert regress.exit_code == 1, regress.output
    lines = regress.stdout.splitlines()
    assert lines[0] == "# robocheck diff: 6 regressions, 6 other changes"
    assert ("| **regression** | claim | eq\\-8 | `holds` | `does not hold` | verdict changed |"
            in lines)
    same = invoke("diff", DATA / "old", DATA / "old" / "demo.json")
    assert same.exit_code == 0 and "No change." in same.stdout
    episodes = invoke("diff", DATA / "episodes" / "old.json", DATA / "episodes" / "new.json")
    assert episodes.exit_code == 0  # changes, no regression
    as_json = invoke("diff", DATA / "old", DATA / "new", "--format", "json")
    doc = json.loads(as_json.stdout)
    assert doc["regressions"] == 6 and len(doc["changes"]) == 12
    assert {"analysis", "kind", "key", "old", "new", "note", "regression", "difference"} == \
        set(doc["changes"][0])


def test_diff_against_a_pinned_reduced_run_has_no_regression(tmp_path):
    # the pin of rp-model and the same document rewritten: every quantity re-read and compared
    doc = json.loads((PINNED / "rp-model.json").read_text())
    (tmp_path / "rp-model.json").write_text(json.dumps(doc, indent=4))
    result = invoke("diff", PINNED / "rp-model.json", tmp_path)
    assert result.exit_code == 0 and "No change." in result.stdout


def test_untrusted_expressions_are_never_evaluated(tmp_path):
    marker = tmp_path / "pwned"
    doc = json.loads((DATA / "old" / "demo.json").read_text())
    for q in doc["quantities"]:
        if q["key"] == "M":
            q["expr"] = f"__import__('os').system('touch {marker}')"
    (tmp_path / "demo.json").write_text(json.dumps(doc))
    changes = {c.key: c for c in diff_results(load_results(tmp_path), load_results(DATA / "old"))}
    assert changes["M"].regression and "compared as text" in changes["M"].note
    assert not marker.exists()
    md = invoke("diff", tmp_path, DATA / "old").stdout
    assert "`__import__('os').system('touch" in md  # shown as code, escaped


def write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text) if isinstance(text, str) else p.write_bytes(text)
    return p


@pytest.mark.parametrize("make, fragment", [
    (lambda t: t / "missing.json", "missing.json: result JSON not found"),
    (lambda t: write(t, "x.json", "{\n  'a': 1}"), "x.json:2: malformed JSON"),
    (lambda t: write(t, "x.json", "[]"), "not a robocheck result"),
    (lambda t: write(t, "x.json", b"\xff\xfe{}"), "not UTF-8"),
    (lambda t: write(t, "x.json", "[" * 100000 + "]" * 100000), "x.json"),
    (lambda t: write(t, "x.json", '{"schema_version": "1.0", "analysis": "a", "n": ' + "9" * 5000 + "}"),
     "a number out of range"),
    (lambda t: write(t, "x.json", '{"schema_version": "1.0", "analysis": "a", "checks": {}}'),
     "checks: expected a list"),
    (lambda t: write(t, "x.json", '{"schema_version": "1.0", "analysis": "a", '
                                  '"claims": [{"id": "c", "verdict": "maybe"}]}'), "unknown verdict"),
    (lambda t: write(t, "x.json", '{"schema_version": "1.0", "analysis": "a", '
                                  '"checks": [{"id": 3}]}'), "checks[0]"),
    (lambda t: (t / "empty").mkdir() or t / "empty", "no result JSON"),
    (lambda t: Path("/dev/zero"), "not a regular file"),
])
def test_bad_input_is_one_line_exit_2(tmp_path, make, fragment):
    bad = make(tmp_path)
    for args in (("diff", bad, DATA / "old"), ("diff", DATA / "old", bad)):
        result = invoke(*args)
        assert result.exit_code == 2, (result.exit_code, result.output)
        lines = result.stderr.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith("robocheck: error: "), result.stderr
        assert fragment in lines[0] and len(lines[0]) < 300, lines[0]
        assert "Traceback" not in result.output


def test_two_results_of_one_analysis_are_refused(tmp_path):
    shutil.copy(DATA / "old" / "demo.json", tmp_path / "demo.json")
    (tmp_path / "demo").mkdir()
    shutil.copy(DATA / "old" / "demo.json", tmp_path / "demo" / "demo.json")
    with pytest.raises(InputError, match="a second result of demo"):
        load_results(tmp_path)


def test_bad_options_exit_2():
    for args in (("--rtol", "-1"), ("--format", "xml")):
        result = invoke("diff", DATA / "old", DATA / "new", *args)
        assert result.exit_code == 2 and len(result.stderr.strip().splitlines()) == 1


def test_diff_in_github_mode(tmp_path):
    summary_file = tmp_path / "summary.md"
    result = CliRunner().invoke(cli, ["diff", str(DATA / "old"), str(DATA / "new"), "--github", "-q"],
                                env={"GITHUB_STEP_SUMMARY": str(summary_file)})
    assert result.exit_code == 1
    errors = [l for l in result.stdout.splitlines() if l.startswith("::error ")]
    assert len(errors) == 6
    assert "::error title=robocheck diff%3A demo regression::claim eq-8: holds -> does not hold" \
           " (verdict changed)" in errors
    assert summary_file.read_text().startswith("# robocheck diff: 6 regressions")


def test_help_shows_an_example():
    result = invoke("diff", "--help")
    assert result.exit_code == 0 and "robocheck diff baseline/ out/" in result.stdout
