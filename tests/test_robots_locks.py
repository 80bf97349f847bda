"""Real arms as they come (issue 26, item 1): a gripper's joints locked out of the URDF.

The arms are example-robot-data's: Unitree Z1 (joint1..joint6 and jointGripper after
joint6), Talos's left arm (arm_left_2..7 and gripper_left_joint), the Panda (7 arm
joints and 2 fingers) and the SO-100 (5 joints and the joint ``gripper`` that moves the
frame ``jaw``), plus the built-in arm with a gripper joint added by hand.  Expected
values come from the URDF text (joint names, limits, masses, read here with an XML
parser), from the exam's 6R arm (six joints), or from arithmetic done by hand (the
middle of a range, pi/8); never from the code under test.
"""

import importlib.metadata as md
import math
import re
import xml.etree.ElementTree as ET
from concurrent.futures import ProcessPoolExecutor
from dataclasses import replace
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from robocheck.analyses.arm6r import robot as rb
from robocheck.analyses.arm6r.episodes import BUILTIN_DIR
from robocheck.analyses.arm6r.profile import load_profile_for
from robocheck.analyses.collision_episodes.plan import Job, batch_runs, load_inputs, plan_jobs, share_runs
from robocheck.analyses.collision_episodes.worker import run_item
from robocheck.analyses.core.errors import InputError
from robocheck.analyses.core.registry import RunContext, load, resolve_params
from robocheck.cli.main import cli


def erd(rel: str) -> Path:
    return Path(str(md.distribution("example-robot-data").locate_file(
        f"cmeel.prefix/share/example-robot-data/robots/{rel}")))


Z1 = erd("z1_description/urdf/z1.urdf")
TALOS = erd("talos_data/robots/talos_left_arm.urdf")
PANDA = erd("panda_description/urdf/panda.urdf")
SO100 = erd("so_arm_description/urdf/so100.urdf")
FREE = str(BUILTIN_DIR / "free-motion-noise.yaml")


def urdf_joints(path):
    """{name: (type, lower, upper)} of the URDF's joints, from the XML."""
    out = {}
    for j in ET.parse(path).getroot().findall("joint"):  # not a transmission's
        lim = j.find("limit")
        lo = float(lim.get("lower", "nan")) if lim is not None else math.nan
        hi = float(lim.get("upper", "nan")) if lim is not None else math.nan
        out[j.get("name")] = (j.get("type"), lo, hi)
    return out


def moving_mass(path) -> float:
    """The sum of the <inertial><mass> values of a URDF's links that some joint moves
    (a link hangs from the world through fixed joints only: not moving)."""
    root = ET.parse(path).getroot()
    up = {j.find("child").get("link"): (j.find("parent").get("link"), j.get("type"))
          for j in root.findall("joint")}

    def moves(link):
        while link in up:
            link, kind = up[link]
            if kind != "fixed":
                return True
        return False

    return sum(float(m.get("value")) for link in root.findall("link") if moves(link.get("name"))
               for m in link.iter("mass"))


def invoke(*args):
    from click.testing import CliRunner

    return CliRunner().invoke(cli, [str(a) for a in args], catch_exceptions=False)


def one_line_error(result, *parts):
    assert result.exit_code == 2, result.output
    text = result.stderr.strip()
    assert len(text.splitlines()) == 1, text
    assert "Traceback" not in text and "Error:" not in text.replace("robocheck: error:", "")
    for p in parts:
        assert p in text, text
    return text


# a built-in arm with a gripper joint added after joint_6: limits [0.2, 0.6] rad (0 is
# outside them), a 0.3 kg finger 5 cm off the axis
FINGER = """
  <link name="finger_link">
    <inertial><origin xyz="0.05 0 0.02"/><mass value="0.3"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.0001"/></inertial>
  </link>
  <joint name="{name}" type="revolute">
    <parent link="wrist3_link"/><child link="finger_link"/>
    <origin xyz="0 0.03 0.05" rpy="0 0 0"/><axis xyz="1 0 0"/>{mimic}
    <limit lower="0.2" upper="0.6" effort="5" velocity="2"/>
  </joint>
</robot>"""


def arm_with_gripper(tmp_path, name="finger_joint", mimic=""):
    text = rb.DEFAULT_URDF.read_text().replace("</robot>", FINGER.format(name=name, mimic=mimic))
    p = tmp_path / "lwr6r_gripper.urdf"
    p.write_text(text)
    return p


# --- the refusal names the way forward -------------------------------------------------

def test_z1_and_talos_are_refused_with_the_gripper_joint_to_lock():
    for path, frame, grip in ((Z1, "link06", "jointGripper"), (TALOS, "arm_left_7_link",
                                                                "gripper_left_joint")):
        assert urdf_joints(path)[grip][0] == "revolute"
        with pytest.raises(InputError) as e:
            rb.load_robot(path, frame)
        msg = str(e.value)
        assert "not a 6-DOF arm: 7 actuated joints" in msg
        assert f"{grip} moves a gripper, not the arm" in msg
        assert f"--lock-joints {grip}" in msg and "lock_joints:" in msg
        assert "\n" not in msg


def test_the_cli_refuses_z1_in_one_line_naming_the_flag():
    one_line_error(invoke("run", "collision-episodes", "--robot", Z1, "--ee-frame", "link06",
                          "-p", "studies=0", "-p", f"episodes={FREE}"),
                   "jointGripper", "--lock-joints jointGripper")


def test_the_panda_is_refused_as_a_redundant_arm_with_its_fingers_named():
    fingers = [n for n, (t, *_) in urdf_joints(PANDA).items() if "finger" in n and t != "fixed"]
    assert len(fingers) == 2
    for frame in (None, "panda_hand_tcp"):
        with pytest.raises(InputError) as e:
            rb.load_robot(PANDA, frame)
        msg = str(e.value)
        assert "9 actuated joints" in msg and "7 arm joints (a redundant arm)" in msg
        assert "Exercise 2's arm has 6" in msg and "locking an arm joint changes the arm" in msg
        assert f"--lock-joints {','.join(fingers)}" in msg
    # its fingers locked, it is still 7 joints of an arm
    with pytest.raises(InputError, match=r"7 actuated joints, all 7 arm joints \(a redundant arm\)"):
        rb.load_robot(PANDA, "panda_hand_tcp", ",".join(fingers))


def test_a_gripper_jaw_as_end_effector_frame_is_refused():
    joints = urdf_joints(SO100)
    assert joints["gripper"][0] == "revolute"
    with pytest.raises(InputError) as e:
        rb.load_robot(SO100, "jaw")
    msg = str(e.value)
    assert "frame 'jaw' is moved by gripper" in msg and "a gripper's jaw is not an arm joint" in msg
    # the frame to use instead: the link that wrist_roll (the gripper's parent joint) moves
    assert "'gripper' (the link of wrist_roll)" in msg
    assert "the arm then has 5 joints" in msg
    # and that frame leaves the arm 5 joints: refused, saying so
    with pytest.raises(InputError, match="gripper moves a gripper.*the arm has 5 joints"):
        rb.load_robot(SO100, "gripper")


def test_a_gripper_joint_is_told_by_its_place_its_name_or_a_mimic_tag(tmp_path):
    # a neutral name after joint_6: it moves no frame tool0 depends on
    p = arm_with_gripper(tmp_path, "aux_joint")
    with pytest.raises(InputError, match="aux_joint moves a gripper.*--lock-joints aux_joint"):
        rb.load_robot(p, "tool0")
    # without a frame to tell, a neutral name is an arm joint: 7 of them
    with pytest.raises(InputError, match="7 arm joints"):
        rb.load_robot(p, "no_such_frame")
    # ... unless the URDF marks it as mimic
    p = arm_with_gripper(tmp_path, "aux_joint", '<mimic joint="joint_6"/>')
    with pytest.raises(InputError, match="aux_joint moves a gripper"):
        rb.load_robot(p, "no_such_frame")
    # or its name says so
    p = arm_with_gripper(tmp_path, "hand_roll")
    with pytest.raises(InputError, match="hand_roll moves a gripper"):
        rb.load_robot(p, "no_such_frame")


# --- locking ---------------------------------------------------------------------------

@pytest.mark.parametrize("path, frame, grip", [(Z1, "link06", "jointGripper"),
                                               (TALOS, "arm_left_7_link", "gripper_left_joint")])
def test_a_locked_gripper_leaves_the_six_arm_joints(path, frame, grip):
    joints = urdf_joints(path)
    _, lo, hi = joints[grip]
    assert lo <= 0.0 <= hi  # both grippers' ranges hold 0: the default lock value
    robot = rb.load_robot(path, frame, grip)
    m = robot.model
    assert m.nv == 6 and m.nq == 6
    arm = [n for n, (t, *_) in joints.items() if t in ("revolute", "continuous") and n != grip]
    assert list(m.names[1:]) == arm
    assert robot.ee_frame == frame and m.frames[robot.ee_id].name == frame
    assert robot.locked == ((grip, 0.0),) and robot.locked_units == ("rad",)
    # the gripper's links are carried by the last arm link: no mass is lost
    assert pin.computeTotalMass(m) == pytest.approx(moving_mass(path), rel=1e-12)
    assert "jointGripper = 0 rad" == rb.locked_text(rb.load_robot(Z1, "link06", "jointGripper"))


def test_the_lock_value_default_and_given(tmp_path):
    p = arm_with_gripper(tmp_path)
    # 0 is outside [0.2, 0.6]: the middle, 0.4
    robot = rb.load_robot(p, "tool0", "finger_joint")
    assert robot.locked == (("finger_joint", pytest.approx(0.4, abs=1e-12)),)
    assert robot.model.nv == 6
    given = rb.load_robot(p, "tool0", "finger_joint=pi/8")
    assert given.locked[0][1] == pytest.approx(0.39269908169872414, abs=1e-15)
    # the finger hangs where its angle puts it: its centre of mass, x 0.05 off the axis
    # (x), turned about x by 0.4 rad: y = 0.03 - 0.02 sin(0.4), z = 0.05 + 0.02 cos(0.4)
    # in the wrist3 link; the locked model carries it in joint_6's inertia
    full = pin.buildModelFromUrdf(str(p))
    i6 = full.getJointId("joint_6")
    expected = full.inertias[i6] + pin.Inertia(
        0.3, np.array([0.05, 0.03 - 0.02 * math.sin(0.4), 0.05 + 0.02 * math.cos(0.4)]),
        pin.utils.rpyToMatrix(0.4, 0, 0) @ np.diag([0.0002, 0.0002, 0.0001])
        @ pin.utils.rpyToMatrix(0.4, 0, 0).T)
    got = robot.model.inertias[6]
    assert got.mass == pytest.approx(expected.mass, rel=1e-12)
    assert np.allclose(got.lever, expected.lever, atol=1e-12)
    assert np.allclose(got.inertia, expected.inertia, atol=1e-12)


BAD_LOCKS = [
    ("jointFoo", "'jointFoo': no such joint"),
    ("universe", "'universe': no such joint"),
    ("jointGripper,jointGripper", "'jointGripper' is locked twice"),
    ("jointGripper=abc", "'jointGripper': expected a number"),
    ("jointGripper=__import__('os').system('touch PWNED')", "'jointGripper': expected a number"),
    ("jointGripper=1e400", "'jointGripper'"),
    # the URDF's upper limit of jointGripper is 0
    ("jointGripper=0.5", "'jointGripper' = 0.5 rad is outside the joint's limits [-1.5707, 0]"),
    ("jointGripper=-pi", "'jointGripper' = -3.14159 rad is outside the joint's limits"),
    ("jointGripper=", "'jointGripper': expected a number"),
    ("jointGripper,,joint1", "a joint name is missing"),
]


@pytest.mark.parametrize("spec, part", BAD_LOCKS)
def test_a_bad_lock_is_one_line_naming_the_joint(spec, part, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(InputError) as e:
        rb.load_robot(Z1, "link06", spec)
    assert part in str(e.value) and "\n" not in str(e.value)
    assert not (tmp_path / "PWNED").exists()


def test_a_bad_lock_exits_2_on_run_report_and_robot_profile():
    one_line_error(invoke("run", "collision-episodes", "--robot", Z1, "--ee-frame", "link06",
                          "--lock-joints", "jointGripper=0.5", "-p", "studies=0",
                          "-p", f"episodes={FREE}"), "'jointGripper' = 0.5 rad is outside")
    one_line_error(invoke("run", "collision-episodes", "--robot", Z1, "--ee-frame", "link06",
                          "-p", "lock_joints=jointGripper=x", "-p", f"episodes={FREE}"),
                   "'jointGripper': expected a number")
    one_line_error(invoke("robot-profile", Z1, "--ee-frame", "link06", "--lock-joints", "jointFoo"),
                   "'jointFoo': no such joint")
    one_line_error(invoke("report", "--robot", Z1, "--ee-frame", "link06", "--lock-joints",
                          "jointGripper,jointGripper"), "'jointGripper' is locked twice")
    # an analysis without a robot takes no lock
    r = invoke("run", "rp-model", "--lock-joints", "jointGripper")
    assert r.exit_code == 2 and "--lock-joints applies to analyses with a robot" in r.output


def test_lock_joints_in_a_profile_and_the_option_over_it(tmp_path):
    prof = tmp_path / "z1.profile.yaml"
    prof.write_text(f"urdf: {Z1}\nee_frame: link06\nlock_joints: {{jointGripper: -pi/4}}\n"
                    "threshold_scale: 1.0\n")
    p = load_profile_for(str(prof))
    assert p.robot.locked == (("jointGripper", pytest.approx(-math.pi / 4, abs=1e-15)),)
    assert p.robot.model.nv == 6 and "lock_joints" not in p.derived
    # null: the default value
    prof.write_text(f"urdf: {Z1}\nee_frame: link06\nlock_joints: {{jointGripper: null}}\n"
                    "threshold_scale: 1.0\n")
    assert load_profile_for(str(prof)).robot.locked == (("jointGripper", 0.0),)
    # the option replaces the profile's locks
    p = load_profile_for(str(Z1), profile_file=str(prof), lock_joints="jointGripper=-1")
    assert p.robot.locked == (("jointGripper", -1.0),)
    # a bad lock in the file names the file and the joint
    prof.write_text(f"urdf: {Z1}\nee_frame: link06\nlock_joints: {{jointGripper: 2}}\n")
    with pytest.raises(InputError, match=r"z1.profile.yaml: lock_joints: 'jointGripper' = 2 rad "
                                         r"is outside"):
        load_profile_for(str(prof))
    prof.write_text(f"urdf: {Z1}\nee_frame: link06\nlock_joints: [jointGripper]\n")
    with pytest.raises(InputError, match="z1.profile.yaml: lock_joints: expected a mapping"):
        load_profile_for(str(prof))


# --- the locks are part of the robot's identity ----------------------------------------

def test_jobs_of_other_locks_are_never_batched_together():
    from robocheck.analyses.arm6r.episodes import parse_episode

    ep = parse_episode({"thresholds": {"r_low": 1, "r_mild": 2, "r_severe": 6},
                        "expected_states": ["A"], "duration": 0.2}, "demo")
    jobs = [Job(ep, str(Z1), "link06", 1000.0, 1, seed=1, audit=False, watch_every=0,
                locked=(("jointGripper", v),)) for v in (0.0, -0.5)]
    runs = share_runs(jobs)
    assert len(runs) == 2  # one run each: not shared
    batches = batch_runs(runs)
    assert sorted(len(b.runs) for b in batches) == [1, 1]
    assert {b.runs[0].job.locked for b in batches} == {(("jointGripper", 0.0),),
                                                        (("jointGripper", -0.5),)}


def profile_without_noise_floor(tmp_path, urdf, frame):
    """A profile giving the frame and the threshold scale (1: the suite's thresholds as
    written); the rest is derived."""
    p = tmp_path / f"{Path(urdf).stem}.profile.yaml"
    p.write_text(f"urdf: {urdf}\nee_frame: {frame}\nthreshold_scale: 1.0\n")
    return p


def z1_job(tmp_path, lock="jointGripper"):
    params = resolve_params(load("collision-episodes"), options={
        "robot": str(Z1), "robot_profile": str(profile_without_noise_floor(tmp_path, Z1, "link06")),
        "lock_joints": lock, "episodes": [FREE], "studies": "0"})
    robot, episodes = load_inputs(params)
    plan = plan_jobs(params, episodes, quantities_only=True)
    return robot, replace(plan.jobs[0], audit=False, duration=0.3)


def test_a_worker_process_loads_the_same_locked_arm(tmp_path):
    robot, job = z1_job(tmp_path)
    assert job.locked == (("jointGripper", 0.0),) and job.robot == str(Z1.resolve())
    here = run_item(job)
    with ProcessPoolExecutor(2) as pool:
        there, there2 = pool.map(run_item, [job, job])
    assert here.ok and there.ok
    assert here.trace.q.shape[1] == 6
    np.testing.assert_array_equal(there.trace.q, here.trace.q)
    np.testing.assert_array_equal(there2.trace.tau, here.trace.tau)
    # the lock's value is part of the arm: the gripper held elsewhere is another plant
    _, other = z1_job(tmp_path, "jointGripper=-1.2")
    assert other.locked == (("jointGripper", -1.2),)
    assert not np.array_equal(run_item(other).trace.tau, here.trace.tau)


# --- the report names the locks --------------------------------------------------------

def run_analysis(options, ctx=None):
    module = load("collision-episodes")
    return module.run(resolve_params(module, options=options), ctx or RunContext())


def robot_paragraph(res) -> str:
    return next(s for s in res.sections if s.id == "robot").paragraphs[0]


def test_the_z1_report_names_the_locked_gripper(tmp_path):
    res = run_analysis({"robot": str(Z1), "lock_joints": "jointGripper",
                        "robot_profile": str(profile_without_noise_floor(tmp_path, Z1, "link06")),
                        "episodes": [FREE], "studies": "0"})
    para = robot_paragraph(res)
    assert "end-effector frame link06" in para
    assert "6 revolute joints (joint1, joint2, joint3, joint4, joint5, joint6)" in para
    assert "joints locked: jointGripper = 0 rad" in para
    assert res.data["robot"]["locked_joints"] == [{"joint": "jointGripper", "value": 0.0,
                                                   "unit": "rad"}]
    assert res.data["robot"]["profile"]["values"]["lock_joints"] == {"jointGripper": 0.0}
    assert res.data["robot"]["ee_frame"] == "link06"


def test_the_talos_arm_runs_locked_with_two_workers_as_in_process(tmp_path):
    import json

    prof = profile_without_noise_floor(tmp_path, TALOS, "arm_left_7_link")
    out = tmp_path / "out"
    r = invoke("run", "collision-episodes", "--robot", TALOS, "--robot-profile", prof,
               "--lock-joints", "gripper_left_joint", "-p", "studies=0", "-p", f"episodes={FREE}",
               "-f", "json", "-o", out, "-j", "2")
    assert r.exit_code == 0, r.output
    doc = json.loads((out / "collision-episodes.json").read_text())
    assert doc["data"]["robot"]["locked_joints"] == [
        {"joint": "gripper_left_joint", "value": 0.0, "unit": "rad"}]
    para = next(s for s in doc["sections"] if s["id"] == "robot")["paragraphs"][0]
    assert "joints locked: gripper_left_joint = 0 rad" in para
    res = run_analysis({"robot": str(TALOS), "robot_profile": str(prof),
                        "lock_joints": "gripper_left_joint", "episodes": [FREE], "studies": "0"})
    here = res.data["episodes"][0]
    there = doc["data"]["episodes"][0]
    assert there["states"] == json.loads(json.dumps(here["states"]))
    assert there["metrics"] == json.loads(json.dumps(here["metrics"]))
    assert there["trace"] == json.loads(json.dumps(here["trace"]))


# --- robot-profile proposes the locks; the profile runs with them ----------------------

@pytest.mark.parametrize("path, frame, grip", [(Z1, "link06", "jointGripper"),
                                               (TALOS, "arm_left_7_link", "gripper_left_joint")])
def test_robot_profile_proposes_the_gripper_locks_and_they_run(path, frame, grip, tmp_path):
    import yaml

    r = invoke("robot-profile", path, "--ee-frame", frame)
    assert r.exit_code == 0, r.stderr
    text = r.output
    assert yaml.safe_load(text)["lock_joints"] == {grip: 0.0}
    assert re.search(rf"^# lock_joints: proposed.*{grip}", text, re.M)
    prof = tmp_path / "arm.profile.yaml"
    prof.write_text(text.replace(f"urdf: {path.name}", f"urdf: {path}"))
    for options in ({"robot": str(path), "robot_profile": str(prof)}, {"robot": str(prof)}):
        p = load_profile_for(options["robot"], profile_file=options.get("robot_profile"))
        assert p.robot.locked == ((grip, 0.0),) and p.robot.model.nv == 6
        assert p.ee_frame == frame
    res = run_analysis({"robot": str(prof), "episodes": [FREE], "studies": "0"})
    assert f"joints locked: {grip} = 0 rad" in robot_paragraph(res)
