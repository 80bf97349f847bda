"""GitHub Actions output: escaping, annotations at the right file and line, the job summary;
and the example workflow's main job, run locally."""

import json
import os
import shutil
import subprocess
from pathlib import Path

import pytest
import yaml
from click.testing import CliRunner

from robocheck.analyses.core.result import Check, Claim, Result, Verdict
from robocheck.cli.main import cli
from robocheck.reports.github import (annotations, error_annotation, escape_data, escape_property,
                                      field_line, job_summary, workflow_command)

EPISODE = """\
name: bump
description: a push on the forearm
thresholds: {r_low: 1.0, r_mild: 2.0, r_severe: 6.0}
expected_states: [A, B, A]
control:
  law_b: tool
"""


def test_escaping_by_hand():
    assert escape_data("100% done\r\nnext") == "100%25 done%0D%0Anext"
    assert escape_property("a:b,c%\n") == "a%3Ab%2Cc%25%0A"
    assert escape_data("a:b,c") == "a:b,c"  # ':' and ',' are escaped in properties only


def test_a_forged_command_cannot_escape_its_line():
    line = workflow_command("warning", "x\n::error::forged", title="t,file=evil::y")
    assert "\n" not in line
    assert line == "::warning title=t%2Cfile=evil%3A%3Ay::x%0A::error::forged"


def test_field_line_reads_text_only(tmp_path):
    ep = tmp_path / "bump.yaml"
    ep.write_text(EPISODE)
    assert field_line(ep, "expected_states") == 4
    assert field_line(ep, "control") == 5
    assert field_line(ep, "law_b") is None  # nested: only top-level fields are located
    assert field_line(tmp_path / "missing.yaml", "name") is None


def episode_result(source) -> Result:
    r = Result(analysis="collision-episodes", title="Episodes")
    r.data["episodes"] = [{"name": "bump", "source": str(source)}]
    r.checks += [
        Check("bump:expected-states", "states are [A, B, A]", False, "replay"),
        Check("bump:control-C", "stops in C", None, "replay", {"reason_C": "not exercised"}),
        Check("bump:replay", "rules replayed", True, "replay"),
        Check("kinematics-fd", "J by finite differences", False, "numeric"),
    ]
    r.claims += [Claim("eq12-projector", "eq. (12)", "P projects", Verdict.DOES_NOT_HOLD,
                       finding="dimension mismatch, 6x6 vs 3x3"),
                 Claim("eq13-stop", "eq. (13)", "stops", Verdict.HOLDS, finding="it stops")]
    return r


def test_annotations_point_at_the_episode_file_and_line(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "eps").mkdir()
    (tmp_path / "eps" / "bump.yaml").write_text(EPISODE)
    lines = annotations([episode_result(tmp_path / "eps" / "bump.yaml")])
    assert lines == [
        "::error file=eps/bump.yaml,line=4,title=collision-episodes.check.bump%3Aexpected-states"
        " failed::states are [A, B, A] (replay)",
        "::notice file=eps/bump.yaml,line=5,title=collision-episodes.check.bump%3Acontrol-C"
        " not exercised or undecided::stops in C (replay): not exercised",
        "::error title=collision-episodes.check.kinematics-fd failed::J by finite differences (numeric)",
        "::warning title=collision-episodes.claim.eq12-projector%3A eq. (12) does not hold"
        "::dimension mismatch, 6x6 vs 3x3",
    ]
    strict = annotations([episode_result(tmp_path / "eps" / "bump.yaml")], strict_claims=True)
    assert strict[-1].startswith("::error title=collision-episodes.claim.eq12-projector")


def test_error_annotation_finds_file_and_line():
    assert error_annotation("parameter x (cfg/c.yaml:2): must be > 0, got -3") == (
        "::error file=cfg/c.yaml,line=2,title=robocheck%3A bad input::"
        "parameter x (cfg/c.yaml:2): must be > 0, got -3")
    assert error_annotation("x.yaml: thresholds.r_mild: must be > r_low (0.5), got 0.3").startswith(
        "::error file=x.yaml,title=")
    assert error_annotation("unknown analysis 'x'").startswith("::error title=robocheck%3A bad input::")


def test_job_summary_by_hand(tmp_path):
    r = episode_result(tmp_path / "none.yaml")
    r.claims.append(Claim("evil", "eq. (9)", "s", Verdict.UNDECIDED,
                          finding='<script>alert(1)</script> | pipe'))
    env = {"GITHUB_SERVER_URL": "https://github.com", "GITHUB_REPOSITORY": "me/robocheck",
           "GITHUB_RUN_ID": "42"}
    text = job_summary([r], written=["out/collision-episodes.html"], env=env)
    lines = text.splitlines()
    assert lines[0] == "## robocheck: ❌ failed"
    assert lines[2] == ("1 analysis; checks: 1 pass, 2 FAIL, 1 not exercised or undecided; claims of "
                        "the official solution: 1 holds, 1 does not hold, 0 holds approximately, "
                        "1 undecided")
    assert "| collision\\-episodes | failed | 1 | 2 | 1 | 1 | 1 | 0 | 1 |" in lines
    assert "### Findings on the official solution" in lines
    assert any(l.startswith("| collision\\-episodes | eq12\\-projector | eq. \\(12\\) | does not hold |")
               for l in lines)
    assert "<script>" not in text and "&lt;script&gt;" in text and "\\| pipe" in text
    assert ("<details><summary>collision\\-episodes: 1 of 4 pass, 2 FAIL, 1 undecided</summary>"
            in lines)
    assert "Download them from the [run's artifacts](https://github.com/me/robocheck/actions/runs/42#artifacts)." in lines
    assert lines[-1] == "- out/collision\\-episodes.html"
    assert "| bump:control\\-C | undecided | replay | stops in C \\(not exercised\\) |" in lines


def test_summary_status_passes_and_strict():
    r = Result(analysis="a", title="t")
    r.checks.append(Check("c", "s", True, "m"))
    r.claims.append(Claim("k", "eq. (1)", "s", Verdict.DOES_NOT_HOLD, finding="no"))
    assert job_summary([r], env={}).startswith("## robocheck: ✅ passed\n")
    assert job_summary([r], strict_claims=True, env={}).startswith("## robocheck: ❌ failed\n")
    forged = {"GITHUB_SERVER_URL": "javascript:alert(1)//", "GITHUB_REPOSITORY": "a/b",
              "GITHUB_RUN_ID": "1"}
    assert "javascript" not in job_summary([r], env=forged)


def gh_env(tmp_path):
    return {"GITHUB_ACTIONS": "true", "GITHUB_STEP_SUMMARY": str(tmp_path / "summary.md"),
            "GITHUB_SERVER_URL": None, "GITHUB_REPOSITORY": None, "GITHUB_RUN_ID": None}


def test_cli_github_mode_from_the_environment(tmp_path, demo_registered):
    env = gh_env(tmp_path)
    args = ["run", "demo", "-f", "json", "--out", str(tmp_path / "o")]
    ok = CliRunner().invoke(cli, args, env=env)
    assert ok.exit_code == 0 and "::" not in ok.stdout, ok.output
    failed = CliRunner().invoke(cli, args + ["-p", "fail=true"], env=env)
    assert failed.exit_code == 1
    assert [l for l in failed.stdout.splitlines() if l.startswith("::")] == [
        "::error title=demo.check.square-two-ways failed::x*x equals x**2 (arithmetic)"]
    summary = (tmp_path / "summary.md").read_text()
    assert summary.count("## robocheck: ") == 2  # appended, run after run
    assert "## robocheck: ✅ passed" in summary and "## robocheck: ❌ failed" in summary
    off = CliRunner().invoke(cli, args + ["-p", "fail=true", "--no-github"], env=env)
    assert "::error" not in off.stdout
    assert (tmp_path / "summary.md").read_text() == summary


def test_cli_bad_config_is_annotated_at_its_line(tmp_path, demo_registered, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "c.yaml").write_text("y: 0.5\nx: -3\n")
    result = CliRunner().invoke(cli, ["run", "demo", "-c", "c.yaml", "--out", "o", "--github"],
                                env={"GITHUB_STEP_SUMMARY": None})
    assert result.exit_code == 2
    assert result.stdout.splitlines() == [
        "::error file=c.yaml,line=2,title=robocheck%3A bad input::parameter x (c.yaml:2): must be > 0, got -3"]
    assert len(result.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "o").exists()


# -- the example workflow, run locally ----------------------------------------

ROOT = Path(__file__).resolve().parents[1]
WORKFLOW = ROOT / ".github" / "workflows" / "robocheck.yml"
#: the report step's command, and the reduced run the test puts in its place (the
#: same kind of output into $OUT: the pinned reduced rp-model run, JSON and Markdown)
REPORT_STEP = 'make report OUT="$OUT"'
REDUCED_REPORT = ('.venv/bin/robocheck run rp-model -p samples=20 -p alpha=pi/5 -f json,md '
                  '--out "$OUT"')


def run_step(command: str, env: dict) -> subprocess.CompletedProcess:
    return subprocess.run(["bash", "-e", "-o", "pipefail", "-c", command], cwd=ROOT, env=env,
                          capture_output=True, text=True, timeout=300)


def workflow_env(tmp_path, job) -> dict:
    env = {k: v for k, v in os.environ.items() if not k.startswith("GITHUB_")}
    env.update({k: str(tmp_path / v) if k in ("OUT", "BASELINE", "ROBOCHECK_JUNIT") else v
                for k, v in job["env"].items()})
    env.update(GITHUB_ACTIONS="true", GITHUB_EVENT_NAME="push", RUNNER_TEMP=str(tmp_path / "tmp"),
               GITHUB_STEP_SUMMARY=str(tmp_path / "summary.md"))
    (tmp_path / "tmp").mkdir()
    return env


def test_workflow_main_job_runs_locally(tmp_path):
    if not (ROOT / ".venv" / "bin" / "robocheck").exists():
        pytest.skip("the workflow's steps use .venv (make .venv/.installed-stamp)")
    job = yaml.safe_load(WORKFLOW.read_text())["jobs"]["report"]
    env = workflow_env(tmp_path, job)
    assert env["ROBOCHECK_JUNIT"] == str(tmp_path / "out" / "junit.xml")
    baseline = tmp_path / "baseline"
    baseline.mkdir()
    shutil.copy(ROOT / "tests" / "pinned" / "rp-model.json", baseline)  # the same reduced run
    uses, ran = [], []
    for step in job["steps"]:
        if "uses" in step:  # GitHub's own actions: checked for what they are given
            uses.append((step["uses"].split("@")[0], step.get("with", {})))
            continue
        if "github.event_name == 'release'" in step.get("if", ""):
            continue  # release only; this is a push
        command = step["run"]
        if command.strip() == "make .venv/.installed-stamp":
            if subprocess.run(["make", "-q", ".venv/.installed-stamp"], cwd=ROOT).returncode != 0:
                ran.append(step["name"] + " (skipped: the venv is out of date, installing takes minutes)")
                continue
        if step.get("id") == "report":
            assert command.strip() == REPORT_STEP
            command = REDUCED_REPORT
        done = run_step(command, env)
        assert done.returncode == 0, (step["name"], done.stdout, done.stderr)
        ran.append(step["name"])
    assert [u for u, _ in uses] == ["actions/checkout", "actions/setup-python",
                                    "actions/upload-artifact", "mikepenz/action-junit-report"]
    assert uses[2][1]["path"].rstrip("/") == job["env"]["OUT"]
    assert uses[3][1]["report_paths"] == job["env"]["ROBOCHECK_JUNIT"]
    assert [r.split(" (")[0] for r in ran] == ["Install", "Report", "Baseline",
                                               "Diff against the baseline"]
    out = tmp_path / "out"
    assert (out / "rp-model.json").is_file() and (out / "rp-model.md").is_file()
    from lxml import etree

    junit = etree.parse(str(out / "junit.xml"))
    assert etree.XMLSchema(etree.parse(str(ROOT / "tests" / "data" / "junit.xsd"))).validate(junit)
    assert [s.get("name") for s in junit.getroot()] == ["rp-model.checks", "rp-model.claims"]
    summary = (tmp_path / "summary.md").read_text()
    assert "## robocheck: ✅ passed" in summary
    assert "# robocheck diff: 0 regressions, 0 other changes" in summary

    # the same diff step against a baseline whose claim had another verdict fails the job
    doc = json.loads((baseline / "rp-model.json").read_text())
    doc["claims"][0]["verdict"] = "does not hold"
    (baseline / "rp-model.json").write_text(json.dumps(doc))
    diff_step = next(s for s in job["steps"] if s.get("name") == "Diff against the baseline")
    failed = run_step(diff_step["run"], env)
    assert failed.returncode == 1
    assert f"::error title=robocheck diff%3A rp-model regression::claim {doc['claims'][0]['id']}" \
           in failed.stdout
