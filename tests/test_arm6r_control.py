"""Each control law's defining property, checked with quantities computed
independently of the laws (Pinocchio's ABA for the plant, finite differences
of the forward kinematics for task accelerations)."""

import numpy as np
import pinocchio as pin
import pytest

from robocheck.analyses.arm6r import control as ctl
from robocheck.analyses.arm6r.friction import Friction
from robocheck.analyses.arm6r.robot import HOME, load_robot
from robocheck.analyses.arm6r.task import task_pose, task_terms

RNG = np.random.default_rng(11)
FRICTION = Friction()


@pytest.fixture(scope="module")
def robot():
    return load_robot()


def dynamics(robot, q, v):
    data = robot.new_data()
    M = pin.crba(robot.model, data, q)
    M = np.triu(M) + np.triu(M, 1).T
    nle = pin.rnea(robot.model, robot.new_data(), q, v, np.zeros(6))
    g = pin.rnea(robot.model, robot.new_data(), q, np.zeros(6), np.zeros(6))
    return M, nle, g


def task_acceleration_fd(robot, q, v, qdd, h=1e-4):
    """d^2/ds^2 f(q + v s + qdd s^2 / 2) at s = 0: central second differences
    with one Richardson extrapolation (error O(h^4))."""
    data = robot.new_data()
    f = lambda s: task_pose(robot, data, q + v * s + 0.5 * qdd * s * s)
    d2 = lambda h: (f(h) - 2 * f(0.0) + f(-h)) / (h * h)
    return (4 * d2(h / 2) - d2(h)) / 3


def random_state():
    return np.array(HOME) + RNG.uniform(-0.2, 0.2, 6), RNG.normal(0, 0.5, 6)


def test_law_a_gives_the_commanded_task_acceleration(robot):
    for _ in range(3):
        q, v = random_state()
        M, nle, g = dynamics(robot, q, v)
        tf = FRICTION.torque(v)
        x, J, jdqd, xdot = task_terms(robot, robot.new_data(), q, v)
        e, edot, xdd_d = RNG.normal(0, 0.01, 6), RNG.normal(0, 0.1, 6), RNG.normal(0, 1, 6)
        KP, KD = np.full(6, 400.0), np.full(6, 40.0)
        tau = ctl.law_a(M, nle, tf, J, jdqd, e, edot, xdd_d, KP, KD)
        qdd = pin.aba(robot.model, robot.new_data(), q, v, tau - tf)
        xdd = task_acceleration_fd(robot, q, v, qdd)
        np.testing.assert_allclose(xdd, xdd_d + KD * edot + KP * e, atol=2e-5)


def test_law_b_position_acceleration_and_null_space(robot):
    for _ in range(3):
        q, v = random_state()
        M, nle, g = dynamics(robot, q, v)
        tf = FRICTION.torque(v)
        x, J, jdqd, xdot = task_terms(robot, robot.new_data(), q, v)
        ep, epdot, pdd_d = RNG.normal(0, 0.01, 3), RNG.normal(0, 0.1, 3), RNG.normal(0, 1, 3)
        KPp, KDp = np.full(3, 400.0), np.full(3, 40.0)
        tau0 = RNG.normal(0, 5, 6)
        lb = ctl.law_b(M, nle, tf, J[:3], jdqd[:3], ep, epdot, pdd_d, KPp, KDp, tau0)
        qdd = pin.aba(robot.model, robot.new_data(), q, v, lb.tau - tf)
        pdd = task_acceleration_fd(robot, q, v, qdd)[:3]
        np.testing.assert_allclose(pdd, pdd_d + KDp * epdot + KPp * ep, atol=2e-5)
        # the null-space torque alone accelerates the end effector by nothing:
        # at rest, ABA with tau = N^T tau0 + g gives qdd0 = M^-1 N^T tau0, and
        # the finite-difference position Jacobian maps it to zero
        data = robot.new_data()
        qdd0 = pin.aba(robot.model, data, q, np.zeros(6), lb.tau_null + g)
        Jp_fd = np.array([(task_pose(robot, data, q + 1e-6 * np.eye(6)[i])[:3]
                           - task_pose(robot, data, q - 1e-6 * np.eye(6)[i])[:3]) / 2e-6
                          for i in range(6)]).T
        assert np.max(np.abs(Jp_fd @ qdd0)) < 1e-6 * max(1.0, np.max(np.abs(qdd0)))
        assert np.max(np.abs(J[:3] @ np.linalg.solve(M, lb.tau_null))) < 1e-9
        # and the null-space torque is not trivially zero
        assert np.linalg.norm(lb.tau_null) > 0.1 * np.linalg.norm(tau0)


def test_law_c_compensates_gravity(robot):
    q, _ = random_state()
    _, _, g = dynamics(robot, q, np.zeros(6))
    tau = ctl.law_c(g, np.zeros(6), 1.0, np.zeros(6), 0.0, np.eye(6))
    qdd = pin.aba(robot.model, robot.new_data(), q, np.zeros(6), tau)
    np.testing.assert_allclose(qdd, 0, atol=1e-9)
    r, v = RNG.normal(size=6), RNG.normal(size=6)
    M, _, _ = dynamics(robot, q, v)
    np.testing.assert_allclose(ctl.law_c(g, r, 2.0, v, 0.5, M) - g, 2.0 * r - 0.5 * M @ v)
    # with damping d M qdot and no residual, the gravity-free joint
    # acceleration is -d qdot (friction aside): every joint slows at rate d
    qdd = pin.aba(robot.model, robot.new_data(), q, np.zeros(6), ctl.law_c(g, 0 * r, 1.0, v, 3.0, M))
    np.testing.assert_allclose(qdd, -3.0 * v, atol=1e-9)


def test_printed_projector_is_undefined_and_full_inverse_is_zero(robot):
    q, v = random_state()
    M, _, _ = dynamics(robot, q, v)
    _, J, _, _ = task_terms(robot, robot.new_data(), q, v)
    Minv = np.linalg.inv(M)
    Lambda3 = np.linalg.inv(J[:3] @ Minv @ J[:3].T)
    defined, message, residual6 = ctl.printed_projector(J, Lambda3, Minv)
    assert not defined and "mismatch" in message
    assert residual6 < 1e-9


def test_trajectory_derivatives():
    tr = ctl.Trajectory(np.zeros(6), np.arange(1.0, 7.0), 0.7, "rest")
    t, h = 0.37, 1e-5
    x, xd, xdd = tr.at(t)
    np.testing.assert_allclose(xd, (tr.at(t + h)[0] - tr.at(t - h)[0]) / (2 * h), rtol=1e-7)
    np.testing.assert_allclose(xdd, (tr.at(t + h)[1] - tr.at(t - h)[1]) / (2 * h), rtol=1e-6)
    X, XD, XDD = tr.sampled(np.array([0.0, t]))
    np.testing.assert_allclose(X[1], x); np.testing.assert_allclose(XDD[1], xdd)
    np.testing.assert_allclose(XD[0], 0.0)


def _printed_eq12(M, n, tf, Jp, jpdqd, ep, epdot, pdd_d, KPp, KDp, Kr, r):
    """Eq. (12) as printed, with J_p in the projector, written out with np.linalg.inv:
    tau = J_p^T Lambda (pdd_d + K_D edot + K_P e - Jdot_p qdot + J_p M^-1 (n + tau_f))
          + (I - J_p^T Lambda J_p M^-1) K_r r,   Lambda = (J_p M^-1 J_p^T)^-1."""
    Minv = np.linalg.inv(M)
    Lam = np.linalg.inv(Jp @ Minv @ Jp.T)
    a = pdd_d + KDp * epdot + KPp * ep - jpdqd + Jp @ Minv @ (n + tf)
    return Jp.T @ Lam @ a + (np.eye(6) - Jp.T @ Lam @ Jp @ Minv) @ (Kr * r)


def _terms(robot):
    q, v = random_state()
    M, nle, _ = dynamics(robot, q, v)
    _, J, jdqd, _ = task_terms(robot, robot.new_data(), q, v)
    return M, nle, FRICTION.torque(v), J, jdqd, v


def test_printed_controller_gives_the_printed_law(robot):
    from robocheck.analyses.arm6r.episodes import default_control

    spec = default_control(law_b="printed", reaction_gain=0.7)
    law = ctl.controller_for(spec)
    assert isinstance(law, ctl.PrintedController) and law.name == "printed"
    for _ in range(3):
        M, nle, tf, J, jdqd, v = _terms(robot)
        ep, epdot, pdd, r = RNG.normal(0, 0.01, 3), RNG.normal(0, 0.1, 3), RNG.normal(0, 1, 3), RNG.normal(0, 3, 6)
        got = law.law_b(M, nle, tf, J[:3], jdqd[:3], ep, epdot, pdd, r, M @ v).tau
        want = _printed_eq12(M, nle, tf, J[:3], jdqd[:3], ep, epdot, pdd, np.full(3, 400.0),
                             np.full(3, 40.0), 0.7, r)
        np.testing.assert_allclose(got, want, rtol=1e-9, atol=1e-9)


def test_tool_controller_adds_null_compensation_and_damping(robot):
    """The tool's law: the printed law plus N^T (n + tau_f) and - N^T d_0 M qdot."""
    from robocheck.analyses.arm6r.episodes import default_control

    law = ctl.controller_for(default_control())
    assert isinstance(law, ctl.ToolController) and law.name == "tool"
    M, nle, tf, J, jdqd, v = _terms(robot)
    ep, epdot, pdd, r = RNG.normal(0, 0.01, 3), RNG.normal(0, 0.1, 3), RNG.normal(0, 1, 3), RNG.normal(0, 3, 6)
    Jp = J[:3]
    Minv = np.linalg.inv(M)
    NT = np.eye(6) - Jp.T @ np.linalg.inv(Jp @ Minv @ Jp.T) @ Jp @ Minv
    want = (_printed_eq12(M, nle, tf, Jp, jdqd[:3], ep, epdot, pdd, np.full(3, 400.0), np.full(3, 40.0),
                          0.5, r) + NT @ (nle + tf) - NT @ (20.0 * M @ v))
    got = law.law_b(M, nle, tf, Jp, jdqd[:3], ep, epdot, pdd, r, M @ v).tau
    np.testing.assert_allclose(got, want, rtol=1e-9, atol=1e-9)


def test_the_episode_file_names_the_controller():
    from robocheck.analyses.arm6r.episodes import parse_episode
    from robocheck.analyses.core.errors import InputError

    base = {"expected_states": ["A"], "thresholds": {"r_low": 1, "r_mild": 2, "r_severe": 3}}
    assert parse_episode(base, "a.yaml").control.law_b == "tool"
    ep = parse_episode(dict(base, control={"law_b": "printed"}), "a.yaml")
    assert type(ctl.controller_for(ep.control)) is ctl.PrintedController
    with pytest.raises(InputError, match=r"^a\.yaml: control\.law_b: expected one of tool, printed, got 'eq12'$"):
        parse_episode(dict(base, control={"law_b": "eq12"}), "a.yaml")
