"""Other robots: loading (continuous joints, refusals), contact sites by role, profiles.

Expected values come from the URDF text, Pinocchio's own model of the file, or
the geometry of the built-in arm (written out here), never from the code under test.
"""

import re

import numpy as np
import pinocchio as pin
import pytest
import yaml

from robocheck.analyses.arm6r import robot as rb
from robocheck.analyses.arm6r.episodes import parse_episode
from robocheck.analyses.arm6r.profile import load_profile_for
from robocheck.analyses.arm6r.task import smallest_singular_value, task_pose
from robocheck.analyses.core.errors import InputError
from robocheck.cli.main import cli


LWR = rb.DEFAULT_URDF.read_text()
GOOD = {"expected_states": ["A"], "thresholds": {"r_low": 1.0, "r_mild": 2.0, "r_severe": 6.0}}


def invoke(*args):
    from click.testing import CliRunner

    return CliRunner().invoke(cli, list(args), catch_exceptions=False)


def write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text)
    return p


# --- refusals: one line naming the problem, exit 2 -------------------------------------

REFUSALS = [
    ("noinertia.urdf", re.sub(r"<inertial>.*?</inertial>", "", LWR, flags=re.S), [],
     "link shoulder_link (moved by joint joint_1) has mass 0 kg"),
    ("zeromass.urdf", LWR.replace('<mass value="1"/>', '<mass value="0"/>'), [],
     "link wrist2_link (moved by joint joint_5) has mass 0 kg"),
    ("flat.urdf", re.sub(r'(<link name="wrist3_link">\s*<inertial>.*?)<inertia [^>]*/>',
                         r'\1<inertia ixx="0.001" iyy="0.001" izz="-0.001" ixy="0" ixz="0" iyz="0"/>',
                         LWR, flags=re.S), [], "wrist3_link (moved by joint joint_6) has an inertia that is not positive definite"),
    ("fivedof.urdf", LWR.replace('<joint name="joint_6" type="revolute">',
                                 '<joint name="joint_6" type="fixed">'), [], "not a 6-DOF arm: 5 actuated joints"),
    ("lwr.urdf", LWR, ["--ee-frame", "shoulder_link"], "frame 'shoulder_link' is moved by joint 1 only"),
    ("lwr.urdf", LWR, ["--ee-frame", "gripper"], "no frame 'gripper'"),
]


@pytest.mark.parametrize("name, text, extra, words", REFUSALS)
def test_refusals_are_one_line_and_exit_2(tmp_path, name, text, extra, words):
    urdf = write(tmp_path, name, text)
    with pytest.raises(InputError) as err:
        frame = extra[1] if extra else None
        rb.load_robot(urdf, frame)
    assert words in str(err.value) and "\n" not in str(err.value)
    # the command line: one line on stderr, exit 2, no traceback, no files
    out = invoke("run", "collision-episodes", "--robot", str(urdf), *extra, "-p", "studies=0",
                 "-f", "json", "-o", str(tmp_path / "out"))
    assert out.exit_code == 2, out.stderr
    assert words in out.stderr and "Traceback" not in out.stderr
    assert len(out.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "out").exists()


def test_home_outside_the_limits_is_refused(tmp_path):
    # Kinova joint 2: lower limit 0.82 rad in its URDF; the built-in arm's home has q2 = 0.5
    prof = write(tmp_path, "bad.profile.yaml", "urdf: jaco\nhome: [0.0, 0.5, 1.2, 0.0, -1.0, 0.0]\n")
    with pytest.raises(InputError, match=r"bad\.profile\.yaml: home: q2 = 0\.5 is outside the joint "
                                         r"limits \[0\.8203, 5\.463\]"):
        load_profile_for(str(prof))
    ep = write(tmp_path, "e.yaml", yaml.safe_dump(dict(GOOD, initial={"q": [0, 0.5, 1.2, 0, -1, 0]})))
    from robocheck.analyses.collision_episodes.plan import load_inputs

    with pytest.raises(InputError, match=r"e\.yaml: initial\.q: q2 = 0\.5 is outside"):
        load_inputs({"robot": "jaco", "ee_frame": "tool0", "episodes": [str(ep)]})


def test_unknown_robot_name():
    with pytest.raises(InputError, match="neither a URDF file nor a known robot .*ur5"):
        rb.load_robot("ur7")


# --- continuous joints -------------------------------------------------------------------

def test_continuous_joints_are_angles_with_the_dynamics_of_pinocchios_model():
    robot = rb.load_robot("jaco")
    original = pin.buildModelFromUrdf(str(rb.robot_file("jaco")[0]))
    assert original.nq == 9 and original.nv == 6  # three continuous joints: (cos, sin) each
    assert robot.model.nq == robot.model.nv == 6
    assert robot.continuous == (True, False, False, True, False, True)
    d, do = robot.new_data(), original.createData()
    rng = np.random.default_rng(4)
    for _ in range(5):
        th, v, tau = rng.uniform(-3, 3, 6), rng.normal(size=6), rng.normal(size=6)
        # Pinocchio's configuration of the angles: integrate from the neutral one
        qo = pin.integrate(original, pin.neutral(original), th)
        np.testing.assert_allclose(pin.crba(robot.model, d, th), pin.crba(original, do, qo), atol=1e-12)
        np.testing.assert_allclose(pin.aba(robot.model, d, th, v, tau), pin.aba(original, do, qo, v, tau),
                                   atol=1e-9)
        pin.framesForwardKinematics(robot.model, d, th)
        pin.framesForwardKinematics(original, do, qo)
        np.testing.assert_allclose(d.oMf[robot.ee_id].homogeneous, do.oMf[robot.ee_id].homogeneous,
                                   atol=1e-12)
    lo = robot.model.lowerPositionLimit
    assert np.isinf(lo[0]) and lo[1] == pytest.approx(0.8203047484373349)


# --- contact sites by role -----------------------------------------------------------------

def contact(**site):
    return dict(GOOD, contacts=[{**site, "profile": "ramp", "force": [0, 0, -1]}])


@pytest.mark.parametrize("site, link, point", [
    ({"site": "forearm"}, "forearm_link", (0.06, 0.0, 0.10)),       # the lwr6r profile's point
    ({"site": "wrist"}, "wrist2_link", (0.0, 0.0, 0.0)),
    ({"site": "ee"}, "tool0", (0.0, 0.0, 0.0)),
    ({"site": "upper_arm"}, "upper_arm_link", (0.0, 0.0, 0.2)),      # half of joint_3's 0.4 m
    ({"joint": 3, "fraction": 0.5}, "forearm_link", (0.0, 0.0, 0.1)),  # joint_4 at 0.2 m
    ({"joint": 6, "fraction": 1.0}, "wrist3_link", (0.0, 0.0, 0.078)),  # to the tool (flange 0.078 m)
    ({"site": "forearm", "point": [0.0, 0.05, 0.0]}, "forearm_link", (0.0, 0.05, 0.0)),
    ({"link": "wrist1_link", "point": [0.0, 0.0, 0.1]}, "wrist1_link", (0.0, 0.0, 0.1)),
])
def test_sites_resolve_on_the_built_in_arm(site, link, point):
    c = parse_episode(contact(**site), "s.yaml").contacts[0]
    assert c.link == link
    np.testing.assert_allclose(c.point, point, atol=1e-12)


@pytest.mark.parametrize("site, message", [
    ({"site": "elbow"}, "contacts[0].site: expected one of ee, wrist, forearm, upper_arm, got 'elbow'"),
    ({"site": "ee", "link": "tool0"}, "contacts[0].site: give exactly one of site"),
    ({}, "contacts[0].site: give exactly one of site"),
    ({"joint": 7}, "contacts[0].joint: expected a joint number 1..6, got '7'"),
    ({"site": "ee", "point": [0, 0, 0], "fraction": 0.5}, "contacts[0].fraction: give point or fraction"),
    ({"site": "ee", "fraction": 2}, "contacts[0].fraction: must be >= 0 and <= 1"),
])
def test_bad_sites(site, message):
    with pytest.raises(InputError) as err:
        parse_episode(contact(**site), "s.yaml")
    assert message in str(err.value)


def test_roles_resolve_on_other_arms():
    ur5 = load_profile_for("ur5")
    c = parse_episode(contact(site="forearm"), "s.yaml", ur5).contacts[0]
    # ur5_robot.urdf: wrist_1_joint sits 0.39225 m along z of forearm_link
    assert c.link == "forearm_link" and c.point == pytest.approx((0.0, 0.0, 0.39225 / 2))
    jaco = load_profile_for("jaco")
    assert parse_episode(contact(site="wrist"), "s.yaml", jaco).contacts[0].link == "j2s6s200_link_5"
    assert parse_episode(contact(joint=2), "s.yaml", jaco).contacts[0].link == "j2s6s200_link_2"


# --- profiles -------------------------------------------------------------------------------

def test_the_built_in_profile_is_the_suites_values():
    p = load_profile_for("lwr6r")
    assert p.derived == () and p.home == rb.HOME and p.threshold_scale == 1.0
    ep = parse_episode(GOOD, "x.yaml", p)
    assert ep == parse_episode(GOOD, "x.yaml")  # the same episode as without a profile


@pytest.mark.parametrize("name", ["ur5", "jaco"])
def test_derived_home_is_inside_the_limits_and_away_from_singularities(name):
    robot = rb.load_robot(name)
    from robocheck.analyses.arm6r.profile import derive_profile

    p = derive_profile(robot, name, keys=["home", "sites", "friction", "trajectory_amplitude"])
    q = np.array(p.home)
    m = robot.model
    assert np.all(q >= m.lowerPositionLimit) and np.all(q <= m.upperPositionLimit)
    data = robot.new_data()
    assert smallest_singular_value(robot, data, q) > 0.1
    x = task_pose(robot, data, q)
    assert x[2] > 0.0 and abs(x[4]) < np.pi / 2 - 0.4  # above the base, pitch far from +-pi/2
    # the built-in arm's HOME, used on these arms before, is worse or outside the limits
    hq = np.array(rb.HOME)
    inside = np.all(hq >= m.lowerPositionLimit) and np.all(hq <= m.upperPositionLimit)
    assert not inside or smallest_singular_value(robot, data, hq) < smallest_singular_value(robot, data, q)


def test_robot_profile_command_prints_a_profile_that_loads_back(tmp_path):
    out = invoke("robot-profile", "ur5")
    assert out.exit_code == 0, out.stderr
    doc = yaml.safe_load(out.stdout)
    assert doc["ee_frame"] == "tool0" and len(doc["home"]) == 6
    assert set(doc["sites"]) == {"ee", "wrist", "forearm", "upper_arm"}
    assert doc["urdf"] == "ur5"  # so the file can be passed to --robot as it is
    f = write(tmp_path, "mine.profile.yaml", out.stdout)
    p = load_profile_for(str(f))
    assert p.derived == () and p.home == tuple(doc["home"])
    bad = invoke("robot-profile", "ur5", "--ee-frame", "shoulder_link")
    assert bad.exit_code == 2 and "Traceback" not in bad.output
    assert "frame 'shoulder_link' is moved by joint 1 only" in bad.stderr


def test_a_profile_next_to_the_urdf_is_used_and_its_missing_keys_derived(tmp_path):
    from robocheck.analyses.collision_episodes.plan import robot_setup

    write(tmp_path, "arm.urdf", LWR)
    write(tmp_path, "arm.profile.yaml", "home: [0.1, 0.4, 1.1, 0.0, -0.9, 0.0]\nthreshold_scale: 2\n"
                                        "sites: {forearm: {link: forearm_link, fraction: 0.25}}\n")
    robot, p = robot_setup({"robot": str(tmp_path / "arm.urdf"), "ee_frame": "tool0"})
    assert p.home == (0.1, 0.4, 1.1, 0.0, -0.9, 0.0) and p.threshold_scale == 2.0
    assert p.sites["forearm"] == ("forearm_link", pytest.approx((0.0, 0.0, 0.05)))  # 0.25 of 0.2 m
    assert set(p.derived) == {"trajectory_amplitude", "friction", "impact", "not_applicable",
                              "force_scale", "null_damping"}  # sites: given
    # the episode thresholds are the file's times the scale
    assert parse_episode(GOOD, "x.yaml", p).thresholds.r_mild == 4.0
    write(tmp_path, "arm.profile.yaml", "home: [0.1, 0.4, 1.1, 0.0, -0.9, 0.0]\nspeed: 3\n")
    with pytest.raises(InputError, match=r"arm\.profile\.yaml: speed: unknown key"):
        robot_setup({"robot": str(tmp_path / "arm.urdf"), "ee_frame": "tool0"})


def test_a_given_impact_duration_shapes_the_blow_and_is_bounded(tmp_path):
    """``impact.duration`` in a profile: the suite's blow lasts that long with the impulse
    ``scale`` times the written one (500 N x 1.25 ms); longer than a blow (5 ms) is refused."""
    from robocheck.analyses.arm6r.episodes import BUILTIN_DIR, load_episode
    from robocheck.analyses.arm6r.profile import load_profile_for

    f = write(tmp_path, "j.profile.yaml",
              "urdf: jaco\nimpact: {direction: [0, 0, -1], scale: 0.4, duration: 0.0004}\n")
    p = load_profile_for(str(f))
    assert p.impact == ((0.0, 0.0, -1.0), 0.4, 0.0004) and "impact" not in p.derived
    c = load_episode(BUILTIN_DIR / "severe-ee-impact.yaml", p).contacts[0]
    assert c.t_end - c.start == pytest.approx(0.0004) and c.force[:2] == pytest.approx((0, 0), abs=1e-9)
    # a smoothstep ramp carries half its rise and fall: (rise/2 + hold + fall/2) |F|
    impulse = (c.rise / 2 + c.hold + c.fall / 2) * abs(c.force[2])
    assert impulse == pytest.approx(0.4 * 1.25e-3 * float(np.hypot(322.5, 382.0)))
    write(tmp_path, "j.profile.yaml", "urdf: jaco\nimpact: {direction: [0, 0, -1], scale: 0.4, "
                                      "duration: 0.01}\n")
    with pytest.raises(InputError, match=r"impact\.duration: must be > 0 and <= 0\.005 s, got 0\.01"):
        load_profile_for(str(f))
