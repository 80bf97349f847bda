"""The residual of eq. (9) in discrete time: exactness in free motion (its
discretisation error and its order in the control period), the first-order
response (10) to a known external torque, and the closed form of the
residual without the initial momentum.  The plant here is integrated by the
test itself (RK4 with Pinocchio's ABA, 8 substeps per period), not by the
simulator."""

import math

import numpy as np
import pinocchio as pin
import pytest

from robocheck.analyses.arm6r.friction import Friction
from robocheck.analyses.arm6r.observer import ResidualObserver
from robocheck.analyses.arm6r.robot import HOME, load_robot

FRICTION = Friction()
K = np.full(6, 50.0)


def run(rate, method, duration=0.6, tau_ext=None, include_p0=True, q0=None, v0=None):
    """Free motion of the arm under a smooth held torque; the observer fed exact samples."""
    robot = load_robot()
    model, data = robot.model, robot.new_data()
    dt = 1.0 / rate
    q = np.array(HOME if q0 is None else q0, float)
    v = np.zeros(6) if v0 is None else np.array(v0, float)
    tau_ext = np.zeros(6) if tau_ext is None else tau_ext
    obs = ResidualObserver(K, dt, method, include_p0)

    def terms(q, v):
        M = pin.crba(model, data, q)
        M = np.triu(M) + np.triu(M, 1).T
        C = pin.computeCoriolisMatrix(model, data, q, v)
        g = pin.computeGeneralizedGravity(model, data, q)
        return M @ v, C.T @ v - g - FRICTION.torque(v), g

    def f(q, v, tau):
        return pin.aba(model, data, q, v, tau - FRICTION.torque(v) + tau_ext)

    rs = []
    tau = np.zeros(6)
    n = int(round(duration * rate))
    for k in range(n + 1):
        p, beta, g = terms(q, v)
        r = obs.start(p, beta) if k == 0 else obs.update(p, beta, tau)
        rs.append(r.copy())
        t = k * dt
        # a smooth, joint-moving torque: gravity plus a sinusoid, held over the period
        tau = g + 2.0 * np.sin(2 * math.pi * 1.5 * t + np.arange(6)) * np.array([3, 3, 2, .3, .2, .05])
        h = dt / 8
        for _ in range(8):
            a1 = f(q, v, tau)
            a2 = f(q + h / 2 * v, v + h / 2 * a1, tau)
            a3 = f(q + h / 2 * (v + h / 2 * a1), v + h / 2 * a2, tau)
            a4 = f(q + h * (v + h / 2 * a2), v + h * a3, tau)
            q, v = (q + h / 6 * (v + 2 * (v + h / 2 * a1) + 2 * (v + h / 2 * a2) + v + h * a3),
                    v + h / 6 * (a1 + 2 * a2 + 2 * a3 + a4))
    return np.array(rs), dt


@pytest.fixture(scope="module")
def free_runs():
    return {(rate, m): run(rate, m)[0] for rate in (500, 1000) for m in ("trapezoidal", "euler")}


def test_free_motion_residual_is_small_and_second_order(free_runs):
    e1 = np.abs(free_runs[(1000, "trapezoidal")]).max()
    e2 = np.abs(free_runs[(500, "trapezoidal")]).max()
    assert 1e-7 < e1 < 5e-3            # pure discretisation error, far below any r_low
    assert 3.0 < e2 / e1 < 5.0         # halving dt divides it by about 4: second order


def test_forward_euler_is_first_order_and_larger(free_runs):
    e1 = np.abs(free_runs[(1000, "euler")]).max()
    e2 = np.abs(free_runs[(500, "euler")]).max()
    assert 1.6 < e2 / e1 < 2.5
    assert e1 > 10 * np.abs(free_runs[(1000, "trapezoidal")]).max()


def test_first_order_response_to_a_constant_external_torque():
    tau_ext = np.array([2.0, -1.5, 1.0, 0.2, -0.1, 0.05])
    rs, dt = run(1000, "trapezoidal", duration=0.3, tau_ext=tau_ext)
    t = np.arange(len(rs)) * dt
    expected = tau_ext[None, :] * (1 - np.exp(-K[None, :] * t[:, None]))   # eq. (10)
    assert np.abs(rs - expected).max() < 1e-2 * np.abs(tau_ext).max()


def test_residual_without_initial_momentum_has_the_closed_form():
    v0 = np.array([0.3, -0.2, 0.4, 0.5, -0.3, 0.6])
    with_p0, dt = run(1000, "trapezoidal", duration=0.1, v0=v0)
    without, _ = run(1000, "trapezoidal", duration=0.1, v0=v0, include_p0=False)
    robot = load_robot()
    M = pin.crba(robot.model, robot.new_data(), np.array(HOME))
    M = np.triu(M) + np.triu(M, 1).T
    p0 = M @ v0
    np.testing.assert_allclose(without[0], K * p0, rtol=1e-12)   # starts at K M(q0) qdot0
    rho = (1 - K * dt / 2) / (1 + K * dt / 2)
    k = np.arange(len(with_p0))[:, None]
    np.testing.assert_allclose(without - with_p0, rho ** k * (K * p0), atol=1e-9)
    assert np.abs(with_p0[0]).max() == 0.0


def test_observer_rejects_unknown_method():
    with pytest.raises(ValueError):
        ResidualObserver(K, 1e-3, "simpson")
