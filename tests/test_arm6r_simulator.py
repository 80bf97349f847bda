"""Contacts and the simulator: tau_c = J_c^T F by virtual work, the wall
model, the plant integration's order, the start in motion, determinism."""


import numpy as np
import pinocchio as pin
import pytest

from robocheck.analyses.arm6r.contact import Contact, contact_torque, pulse_level, ramp_level
from robocheck.analyses.arm6r.episodes import parse_episode
from robocheck.analyses.arm6r.robot import HOME, load_robot
from robocheck.analyses.arm6r.simulator import simulate
from robocheck.analyses.arm6r.task import task_terms

TH = {"r_low": 1.0, "r_mild": 2.0, "r_severe": 6.0}


def spec(**over):
    d = {"name": "t", "duration": 0.3, "expected_states": ["A"], "thresholds": TH}
    d.update(over)
    return parse_episode(d, "t.yaml")


@pytest.fixture(scope="module")
def robot():
    return load_robot()


def test_contact_torque_by_virtual_work(robot):
    model = pin.Model(robot.model)
    c = Contact(link="forearm_link", point=(0.06, 0.01, 0.1), profile="ramp", force=(3.0, -2.0, 5.0),
                start=0.0, rise=0.1, hold=1.0, fall=0.1)
    c.attach(model)
    data = model.createData()
    q = np.array(HOME) + 0.1
    tau, fmag = contact_torque([c], model, data, 0.5, q)
    assert fmag == pytest.approx(np.linalg.norm([3, -2, 5]))
    # tau . dq = F . dx for any small dq (x: the contact point, by forward kinematics)
    def x(q):
        pin.framesForwardKinematics(model, data, q)
        return data.oMf[c.frame_id].translation.copy()
    h = 1e-6
    for i in range(6):
        dq = np.eye(6)[i] * h
        dx = (x(q + dq) - x(q - dq)) / 2
        assert tau[i] * h == pytest.approx(np.array([3.0, -2.0, 5.0]) @ dx, abs=1e-12)
    # the point is where the link frame says: placement of the forearm body frame times the offset
    pin.framesForwardKinematics(model, data, q)
    body = data.oMf[model.getFrameId("forearm_link")]
    np.testing.assert_allclose(x(q), body.act(np.array([0.06, 0.01, 0.1])), atol=1e-12)


def test_wall_pushes_only_when_penetrated(robot):
    model = pin.Model(robot.model)
    c = Contact(link="tool0", point=(0, 0, 0), profile="spring", stiffness=400.0,
                normal=(-1.0, 0, 0), start=0.0)
    c.attach(model)
    data = model.createData()
    c.arm_spring(model, data, np.array(HOME))
    w = c.wall.copy()
    np.testing.assert_allclose(c.force_at(0.1, w + np.array([0.01, 0, 0])), [-4.0, 0, 0])
    np.testing.assert_allclose(c.force_at(0.1, w - np.array([0.01, 0, 0])), 0.0)


def test_profiles():
    assert ramp_level(0.0, 0.0, 0.1, 0.2, 0.1) == 0.0
    assert ramp_level(0.2, 0.0, 0.1, 0.2, 0.1) == 1.0
    assert ramp_level(0.35, 0.0, 0.1, 0.2, 0.1) == pytest.approx(0.5)
    assert ramp_level(0.1 + 0.125, 0.0, 0.1, 0.2, 0.1, ripple=0.3, ripple_frequency=2.0) == pytest.approx(1.3)
    assert pulse_level(0.025, 0.0, 0.05) == pytest.approx(1.0)
    assert pulse_level(0.06, 0.0, 0.05) == 0.0


def test_rk4_plant_is_fourth_order(robot):
    s = spec(contacts=[{"link": "forearm_link", "profile": "ramp", "force": [0, 0, -5], "start": 0.05,
                        "rise": 0.05, "hold": 0.1, "fall": 0.05}])
    q = {n: simulate(robot, s, substeps=n, ideal_sensors=True)["q"] for n in (1, 2, 8)}
    e1 = np.abs(q[1] - q[8]).max()
    e2 = np.abs(q[2] - q[8]).max()
    assert e1 < 1e-5          # rad, over 0.3 s at 1 kHz
    assert e1 / e2 > 8          # about 16 for a fourth-order method


def test_start_in_motion_matches_the_task_velocity(robot):
    s = spec(trajectory={"amplitude": [0.05, 0.0, 0.0, 0.0, 0.1, 0.0], "frequency": 0.5, "mode": "moving"})
    out = simulate(robot, s)
    x, J, _, xdot = task_terms(robot, robot.new_data(), out["q"][0], out["qdot"][0])
    w = 2 * np.pi * 0.5
    np.testing.assert_allclose(xdot, [0.05 * w, 0, 0, 0, 0.1 * w, 0], atol=1e-9)
    assert out["norm_r"].max() < 0.1                     # with p(0): no start-up residual
    assert out["norm_r_no_initial_momentum"][0] > 1.0    # without it: K M(q0) qdot0


def test_deterministic_for_a_seed(robot):
    s = spec(sensors={"noise_std": 1e-6, "velocity_filter_hz": 100})
    a, b = simulate(robot, s, seed=3), simulate(robot, s, seed=3)
    c = simulate(robot, s, seed=4)
    np.testing.assert_array_equal(a["r"], b["r"])
    assert np.abs(a["r"] - c["r"]).max() > 0


def test_does_not_modify_the_robot(robot):
    nframes = robot.model.nframes
    simulate(robot, spec(contacts=[{"link": "tool0", "profile": "pulse", "force": [1, 0, 0],
                                    "start": 0.1}]), duration=0.15)
    assert robot.model.nframes == nframes


def test_mass_mismatch_shows_in_the_residual(robot):
    exact = simulate(robot, spec(), ideal_sensors=True)["norm_r"].max()
    wrong = simulate(robot, spec(mismatch={"mass_scale": 1.05}), ideal_sensors=True)["norm_r"].max()
    # a 5 % mass error leaves about 5 % of the gravity torque (tens of N m) in r
    assert exact < 1e-3 < 0.5 < wrong


def test_short_impacts_are_resolved_by_substeps(robot):
    # a 1 ms pulse inside one 1 ms control period: without extra substeps RK4
    # would step over it; with them, 1 and 8 substeps per period agree
    s = spec(duration=0.12, contacts=[{"link": "tool0", "profile": "pulse", "force": [-300, 0, 0],
                                       "start": 0.0503, "width": 0.001}])
    q1 = simulate(robot, s, substeps=1, ideal_sensors=True)["q"]
    q8 = simulate(robot, s, substeps=8, ideal_sensors=True)["q"]
    moved = np.abs(q1[-1] - q1[0]).max()
    assert moved > 1e-3                              # the impulse did move the arm
    assert np.abs(q1 - q8).max() < 1e-3 * moved


def test_integration_probe(robot):
    out = simulate(robot, spec(), probe_every=5)
    assert out["integration_probes"] == len(range(0, 300, 5))
    assert 0 < out["integration_error"] < 1e-7
    assert simulate(robot, spec())["integration_probes"] == 0
