"""The 6R arm: loading and validation, Pinocchio cross-checks, task kinematics
against finite differences."""

import numpy as np
import pinocchio as pin
import pytest

from robocheck.analyses.arm6r import robot as rb
from robocheck.analyses.arm6r import task as tk
from robocheck.analyses.core.errors import InputError

RNG = np.random.default_rng(5)


@pytest.fixture(scope="module")
def robot():
    return rb.load_robot()


def random_q():
    # near HOME, away from the ZYX (pitch = +-pi/2) and wrist (q5 = 0) singularities
    return np.array(rb.HOME) + RNG.uniform(-0.3, 0.3, 6)


def test_builtin_is_6dof_serial_with_spherical_wrist(robot):
    assert robot.model.nq == 6 and list(robot.model.parents) == [0, 0, 1, 2, 3, 4, 5]
    for _ in range(3):
        assert rb.wrist_centre_distance(robot, random_q()) < 1e-12


def test_wrist_not_spherical_when_axis_offset(tmp_path):
    text = rb.DEFAULT_URDF.read_text().replace(
        '<origin xyz="0 0 0.19" rpy="0 0 0"/>', '<origin xyz="0.03 0 0.19" rpy="0 0 0"/>')
    p = tmp_path / "offset.urdf"
    p.write_text(text)
    r = rb.load_robot(p)
    assert rb.wrist_centre_distance(r, rb.HOME) > 1e-3
    assert not rb.wrist_is_spherical(r)


def test_dynamics_consistent_with_rnea(robot):
    data = robot.new_data()
    for _ in range(3):
        q, v, a = random_q(), RNG.normal(size=6), RNG.normal(size=6)
        M = rb.inertia_matrix(robot, data, q)
        C = rb.coriolis_matrix(robot, data, q, v)
        g = rb.gravity_torques(robot, data, q)
        tau = pin.rnea(robot.model, robot.new_data(), q, v, a)
        np.testing.assert_allclose(M @ a + C @ v + g, tau, atol=1e-10)
        np.testing.assert_allclose(M, M.T, atol=0)
        assert np.all(np.linalg.eigvalsh(M) > 0)
        np.testing.assert_allclose(rb.forward_dynamics(robot, data, q, v, tau), a, atol=1e-9)
        # Mdot - 2C skew-symmetric: Mdot by central differences along v
        h = 1e-6
        Md = (rb.inertia_matrix(robot, data, q + h * v) - rb.inertia_matrix(robot, data, q - h * v)) / (2 * h)
        S = Md - 2 * C
        np.testing.assert_allclose(S + S.T, 0, atol=1e-7)


def test_zyx_rate_matrix_maps_phidot_to_omega():
    phi = np.array([0.4, 0.3, -0.8])
    phidot = np.array([0.2, -0.5, 0.7])
    h = 1e-6
    Rd = (tk.zyx_matrix(phi + h * phidot) - tk.zyx_matrix(phi - h * phidot)) / (2 * h)
    W = Rd @ tk.zyx_matrix(phi).T
    omega = np.array([W[2, 1], W[0, 2], W[1, 0]])
    np.testing.assert_allclose(tk.zyx_rate_matrix(phi) @ phidot, omega, atol=1e-8)
    assert abs(np.linalg.det(tk.zyx_rate_matrix(phi)) + np.cos(phi[1])) < 1e-12


def test_analytic_jacobian_matches_finite_differences(robot):
    data = robot.new_data()
    h = 1e-6
    for _ in range(3):
        q = random_q()
        J = tk.analytic_jacobian(robot, data, q)
        Jfd = np.empty((6, 6))
        for i in range(6):
            e = np.zeros(6)
            e[i] = h
            Jfd[:, i] = (tk.task_pose(robot, data, q + e) - tk.task_pose(robot, data, q - e)) / (2 * h)
        np.testing.assert_allclose(J, Jfd, atol=1e-7)


def test_jdot_qdot_matches_finite_differences_of_J(robot):
    data = robot.new_data()
    h = 1e-6
    for _ in range(3):
        q, v = random_q(), RNG.normal(size=6)
        Jd = (tk.analytic_jacobian(robot, data, q + h * v)
              - tk.analytic_jacobian(robot, data, q - h * v)) / (2 * h)
        np.testing.assert_allclose(tk.jdot_qdot(robot, data, q, v), Jd @ v, atol=1e-6)


def test_position_is_forward_kinematics_of_a_hand_chain(robot):
    # independent: the chain of the built-in URDF written out by hand
    q = random_q()
    def rz(a):
        c, s = np.cos(a), np.sin(a)
        return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    def ry(a):
        c, s = np.cos(a), np.sin(a)
        return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    z = lambda d: np.array([0, 0, d])
    R = rz(q[0]); p = z(0.31)
    R = R @ ry(q[1])
    p = p + R @ z(0.40); R = R @ ry(q[2])
    p = p + R @ z(0.20); R = R @ rz(q[3])
    p = p + R @ z(0.19); R = R @ ry(q[4]) @ rz(q[5])
    p = p + R @ z(0.078)
    x = tk.task_pose(robot, robot.new_data(), q)
    np.testing.assert_allclose(x[:3], p, atol=1e-12)
    np.testing.assert_allclose(tk.zyx_matrix(x[3:]), R, atol=1e-12)


@pytest.mark.parametrize("edit, words", [
    (lambda t: t.replace('<mass value="0.35"/>', '<mass value="0"/>'), "mass"),  # continuous joints load now (issue 11)
    (lambda t: t.replace('<joint name="joint_6" type="revolute">', '<joint name="joint_6" type="fixed">'), "6-DOF"),
    (lambda t: t.replace('<parent link="wrist1_link"/><child link="wrist2_link"/>',
                         '<parent link="upper_arm_link"/><child link="wrist2_link"/>'), "serial"),
    (lambda t: t[: len(t) // 2], "URDF"),
    # issue 26: a prismatic joint is refused, not called revolute
    (lambda t: t.replace('<joint name="joint_3" type="revolute">', '<joint name="joint_3" type="prismatic">'),
     "joint joint_3 is prismatic: Exercise 2's arm is 6R"),
])
def test_bad_robot_files(tmp_path, edit, words):
    p = tmp_path / "bad.urdf"
    p.write_text(edit(rb.DEFAULT_URDF.read_text()))
    with pytest.raises(InputError) as err:
        rb.load_robot(p)
    msg = str(err.value)
    assert "bad.urdf" in msg and words in msg and "\n" not in msg


def test_the_chain_is_described_from_the_model(robot):
    """The report's sentence on the chain comes from the joints Pinocchio built."""
    assert rb.chain_text(robot.model) == ("6 revolute joints (joint_1, joint_2, joint_3, joint_4, "
                                          "joint_5, joint_6) in a serial chain")
    m = pin.Model()
    j = m.addJoint(0, pin.JointModelRZ(), pin.SE3.Identity(), "a")
    m.addJoint(j, pin.JointModelPrismaticUnaligned(1.0, 0.0, 0.0), pin.SE3.Identity(), "b")
    assert rb.chain_text(m) == "1 revolute joint and 1 prismatic joint (a, b) in a serial chain"


def test_missing_frame_and_file(tmp_path):
    with pytest.raises(InputError, match="no frame 'gripper'"):
        rb.load_robot(None, "gripper")
    with pytest.raises(InputError, match="not found"):
        rb.load_robot(tmp_path / "none.urdf")


def test_a_link_and_a_joint_of_one_name_are_told_apart(tmp_path, robot):
    """A URDF names links and joints apart, and Pinocchio makes a frame of each: a joint
    called like a link made model.getFrameId raise "Several frames match" (a traceback,
    found on example-robot-data's SO-100).  The link's frame is the one meant."""
    import pinocchio as pin

    from robocheck.analyses.arm6r.plant import Plant

    text = rb.DEFAULT_URDF.read_text()
    text = text.replace('<joint name="flange" type="fixed">', '<joint name="tool0" type="fixed">')
    text = text.replace('<joint name="joint_3" type="revolute">',
                        '<joint name="forearm_link" type="revolute">')
    p = tmp_path / "clash.urdf"
    p.write_text(text)
    clash = rb.load_robot(p)
    assert [f.name for f in clash.model.frames].count("tool0") == 2
    assert clash.model.frames[clash.ee_id].type == pin.FrameType.BODY
    q = np.array([0.3, -0.5, 0.9, 0.2, -0.4, 0.7])
    np.testing.assert_allclose(tk.task_pose(clash, clash.new_data(), q),
                               tk.task_pose(robot, robot.new_data(), q), atol=1e-12)
    site = [("forearm_link", (0.06, 0.0, 0.10))]
    a, b = Plant(clash, sites=site), Plant(robot, sites=site)
    fa, fb = a.frame_of(*site[0]), b.frame_of(*site[0])
    assert a.model.frames[fa].parentJoint == b.model.frames[fb].parentJoint == 3
