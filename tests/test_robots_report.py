"""The report names the robot and shows its profile and home pose; ``--robot-profile``
overrides the profile next to the URDF; ``report --robot`` reaches collision-episodes only.

Expected values are written out from the profile files in examples/robots/ and the
URDF's limits (read with Pinocchio), not from the code under test.
"""

from types import SimpleNamespace

import pinocchio as pin
import pytest
from click.testing import CliRunner

from robocheck.analyses.arm6r.profile import load_profile_for
from robocheck.analyses.arm6r.robot import robot_file
from robocheck.analyses.collision_episodes import narrative
from robocheck.analyses.collision_episodes.plan import robot_setup
from robocheck.analyses.core.registry import load, resolve_params
from robocheck.cli import main as cli_main

# the ur5 profile's home and threshold scale, as written in examples/robots/ur5.profile.yaml
UR5_HOME = (0.0, 1.1171, -2.0552, -1.5824, 1.2279, 0.0)


def evidence(profile, records=()):
    return SimpleNamespace(profile=profile, robot=profile.robot, records=list(records))


def test_profile_table_lists_every_key_with_its_source_and_the_home_pose():
    ev = evidence(load_profile_for("ur5"))
    table = narrative.profile_table(ev)
    assert table.title == "Robot profile of ur5"
    rows = {r["key"]: r for r in table.rows}
    assert {"ee_frame", "home", "friction.viscous", "threshold_scale", "sites.forearm"} <= set(rows)
    assert rows["threshold_scale"]["value"] == "0.786"
    # the shipped ur5 profile gives every key but the impact, which is derived
    assert all(r["source"] == "given (examples/robots/ur5.profile.yaml)"
               for r in table.rows if r["key"] != "impact")
    assert rows["impact"]["source"] == "derived from the URDF" and rows["impact"]["evidence"]
    home = narrative.home_table(ev)
    assert [r["q"] for r in home.rows] == pytest.approx(UR5_HOME, abs=1e-6)
    # the elbow's limits from Pinocchio's own model of the URDF: [-pi, pi]
    model = pin.buildModelFromUrdf(str(robot_file("ur5")[0]))
    elbow = home.rows[2]
    assert elbow["joint"] == "elbow_joint" == model.names[3]
    assert elbow["lower"] == pytest.approx(model.lowerPositionLimit[2], abs=1e-6)
    assert elbow["margin"] == pytest.approx(UR5_HOME[2] - model.lowerPositionLimit[2], abs=1e-6)


def test_a_partial_profile_says_which_keys_were_derived(tmp_path):
    f = tmp_path / "mine.profile.yaml"
    f.write_text("threshold_scale: 0.5\n")
    p = load_profile_for("ur5", profile_file=f)
    rows = {r["key"]: r["source"] for r in narrative.profile_rows(p)}
    assert rows["threshold_scale"].startswith("given (")
    assert rows["home"] == rows["sites.ee"] == "derived from the URDF"
    text = narrative._profile_paragraphs(evidence(p))[0]
    assert "derived from the URDF: home, trajectory_amplitude, friction, sites" in text


def test_an_impact_duration_given_in_a_profile_is_shown_in_the_table(tmp_path):
    f = tmp_path / "mine.profile.yaml"
    f.write_text("impact: {direction: [0, 0, -1], scale: 0.5, duration: 0.0004}\n")
    rows = {r["key"]: r for r in narrative.profile_rows(load_profile_for("ur5", profile_file=f))}
    assert rows["impact"]["source"].startswith("given (")
    assert "scale 0.5" in rows["impact"]["value"] and "over 0.4 ms" in rows["impact"]["value"]


def test_the_suite_table_has_a_robot_column():
    rec = {"name": "x", "expected_states": ["A"], "states": ["A"], "audit": {"passed": True},
           "metrics": {}}
    table = narrative.suite_table(evidence(load_profile_for("jaco"), [rec]))
    assert table.columns[0] == ("robot", "robot") and table.rows[0]["robot"] == "jaco"


def test_robot_profile_overrides_the_profile_next_to_the_urdf(tmp_path):
    f = tmp_path / "other.profile.yaml"
    f.write_text("threshold_scale: 2.5\nencoder_resolution: 1.0e-6\n")
    params = resolve_params(load("collision-episodes"),
                            options={"robot": "ur5", "robot_profile": str(f)})
    _, profile = robot_setup(params)
    assert profile.threshold_scale == 2.5 and profile.encoder_resolution == 1e-6
    plain = robot_setup(resolve_params(load("collision-episodes"), options={"robot": "ur5"}))[1]
    assert plain.threshold_scale == pytest.approx(0.786)


def test_a_profile_given_alone_names_its_robot_by_its_urdf_key(tmp_path):
    f = tmp_path / "j.profile.yaml"
    f.write_text("urdf: jaco\nthreshold_scale: 3.0\n")
    params = resolve_params(load("collision-episodes"), options={"robot_profile": str(f)})
    robot, profile = robot_setup(params)
    assert profile.name == "jaco" and profile.threshold_scale == 3.0
    assert robot.ee_frame == "j2s6s200_end_effector"


def captured_work(monkeypatch, *args):
    seen = {}

    def fake(ctx, work, *rest, **kw):
        seen.update({m.NAME: p for m, p in work})
        return 0

    monkeypatch.setattr(cli_main, "_run_and_write", fake)
    res = CliRunner().invoke(cli_main.cli, list(args))
    return res, seen


def test_report_robot_reaches_collision_episodes_only(monkeypatch, tmp_path):
    res, seen = captured_work(monkeypatch, "report", "--robot", "ur10", "--out", str(tmp_path))
    assert res.exit_code == 0, res.output
    assert seen["collision-episodes"]["robot"] == "ur10"
    # (dynamic-model's robot parameter is a description file, and keeps its default)
    assert all(dict(p).get("robot") != "ur10" for n, p in seen.items() if n != "collision-episodes")
    assert dict(seen["dynamic-model"])["robot"] == "planar-2R"


def test_run_robot_profile_flag_and_a_bad_profile(monkeypatch, tmp_path):
    f = tmp_path / "bad.profile.yaml"
    f.write_text("threshold_scale: -1\n")
    res = CliRunner().invoke(cli_main.cli, ["run", "collision-episodes", "--robot", "ur5",
                                            "--robot-profile", str(f), "--out", str(tmp_path)])
    assert res.exit_code == 2 and "threshold_scale: must be > 0" in res.output
    assert "Traceback" not in res.output and not list(tmp_path.glob("*.json"))
    res = CliRunner().invoke(cli_main.cli, ["run", "rp-model", "--robot-profile", str(f)])
    assert res.exit_code == 2 and "--robot-profile applies to analyses with a robot" in res.output
