"""Contacts, the plant and the simulator: tau_c = J_c^T F by virtual work, the
wall model, the plant integration's order, the start in motion, determinism,
a plant an episode never mutates, failures as exceptions."""

from dataclasses import replace

import numpy as np
import pinocchio as pin
import pytest

from robocheck.analyses.arm6r.contact import contact_torque, pulse_level, ramp_level
from robocheck.analyses.arm6r.episodes import ContactSpec, parse_episode
from robocheck.analyses.arm6r.plant import Plant
from robocheck.analyses.arm6r.robot import HOME, load_robot
from robocheck.analyses.arm6r.simulator import simulate as simulate_on_plant
from robocheck.analyses.arm6r.task import task_terms
from robocheck.analyses.arm6r.trace import Trace
from robocheck.analyses.core.errors import SimulationDiverged

TH = {"r_low": 1.0, "r_mild": 2.0, "r_severe": 6.0}


def spec(**over):
    d = {"name": "t", "duration": 0.3, "expected_states": ["A"], "thresholds": TH}
    d.update(over)
    return parse_episode(d, "t.yaml")


def simulate(robot, episode, **kw):
    """The episode on its own plant (Plant.for_episode), as the analysis's worker runs it."""
    return simulate_on_plant(Plant.for_episode(robot, episode), episode, **kw)


@pytest.fixture(scope="module")
def robot():
    return load_robot()


def one_contact(robot, c: ContactSpec):
    plant = Plant(robot, sites=[(c.link, c.point)])
    return plant, plant.contacts([c])[0]


def test_contact_torque_by_virtual_work(robot):
    c = ContactSpec(link="forearm_link", point=(0.06, 0.01, 0.1), profile="ramp", force=(3.0, -2.0, 5.0),
                    start=0.0, rise=0.1, hold=1.0, fall=0.1)
    plant, c = one_contact(robot, c)
    model, data = plant.model, plant.workspace()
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
    plant, c = one_contact(robot, ContactSpec(link="tool0", point=(0, 0, 0), profile="spring",
                                              stiffness=400.0, normal=(-1.0, 0, 0), start=0.0))
    c.arm_spring(plant.model, plant.workspace(), np.array(HOME))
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
    q = {n: simulate(robot, s, substeps=n, ideal_sensors=True).q for n in (1, 2, 8)}
    e1 = np.abs(q[1] - q[8]).max()
    e2 = np.abs(q[2] - q[8]).max()
    assert e1 < 1e-5          # rad, over 0.3 s at 1 kHz
    assert e1 / e2 > 8          # about 16 for a fourth-order method


def test_start_in_motion_matches_the_task_velocity(robot):
    s = spec(trajectory={"amplitude": [0.05, 0.0, 0.0, 0.0, 0.1, 0.0], "frequency": 0.5, "mode": "moving"})
    out = simulate(robot, s)
    x, J, _, xdot = task_terms(robot, robot.new_data(), out.q[0], out.qdot[0])
    w = 2 * np.pi * 0.5
    np.testing.assert_allclose(xdot, [0.05 * w, 0, 0, 0, 0.1 * w, 0], atol=1e-9)
    assert out.norm_r.max() < 0.1                     # with p(0): no start-up residual
    assert out.norm_r_no_initial_momentum[0] > 1.0    # without it: K M(q0) qdot0


def test_deterministic_for_a_seed(robot):
    s = spec(sensors={"noise_std": 1e-6, "velocity_filter_hz": 100})
    a, b = simulate(robot, s, seed=3), simulate(robot, s, seed=3)
    c = simulate(robot, s, seed=4)
    np.testing.assert_array_equal(a.r, b.r)
    assert np.abs(a.r - c.r).max() > 0


def test_does_not_modify_the_robot(robot):
    nframes = robot.model.nframes
    simulate(robot, spec(contacts=[{"link": "tool0", "profile": "pulse", "force": [1, 0, 0],
                                    "start": 0.1}]), duration=0.15)
    assert robot.model.nframes == nframes


def _model_fingerprint(model):
    frames = [(f.name, f.parentJoint, f.placement.homogeneous.tolist()) for f in model.frames]
    inertias = [(I.mass, I.lever.tolist(), I.inertia.tolist()) for I in model.inertias]
    return model.nframes, frames, inertias


def test_an_episode_never_mutates_its_plant(robot):
    """Contacts (a spring wall placed at its start) and a mass mismatch run, the plant's
    model -- frames, placements, inertias -- is the same after the run as before, and so
    is the robot's; a second run on the same plant gives the same trace."""
    s = spec(duration=0.2, mismatch={"mass_scale": 1.05},
             contacts=[{"link": "tool0", "profile": "spring", "stiffness": 500.0,
                        "normal": [-1, 0, 0], "start": 0.05, "offset": 0.002},
                       {"link": "forearm_link", "profile": "pulse", "force": [0, 0, -20],
                        "start": 0.1, "width": 0.02}])
    plant = Plant.for_episode(robot, s)
    before, robot_before = _model_fingerprint(plant.model), _model_fingerprint(robot.model)
    a = simulate_on_plant(plant, s)
    assert a.force.max() > 0                          # both contacts acted
    assert _model_fingerprint(plant.model) == before
    assert _model_fingerprint(robot.model) == robot_before
    b = simulate_on_plant(plant, s)                   # no spring wall left behind
    np.testing.assert_array_equal(a.q, b.q)


def test_the_plant_friction_must_be_the_episode_s(robot):
    s = spec()
    other = replace(s, friction=replace(s.friction, viscous=(0.0,) * 6))
    with pytest.raises(ValueError, match="friction"):
        simulate_on_plant(Plant.for_episode(robot, other), s)


def test_the_plant_s_inlined_friction_is_friction_torque(robot):
    """The step's RK4 accelerations (friction inlined for speed) against ABA with Friction.torque."""
    from hypothesis import given, settings, strategies as st

    from robocheck.analyses.arm6r.simulator import _accel, _Episodes, _Lockstep

    s = spec()
    E = _Episodes(robot, [s], [0], 1e-3, 2, np.arange(2) * 1e-3)
    L = _Lockstep(E, 1e-3, 2, 1, "loop", record=())

    def accel(t, q, v, tau):
        return _accel(L, t, q[None], v[None], tau[None], np.zeros(1, np.int64), False, False)[0]

    vec = st.lists(st.floats(-3, 3, allow_nan=False), min_size=6, max_size=6)

    @settings(max_examples=200, deadline=None)
    @given(vec, vec, vec)
    def same(q, v, tau):
        q, v, tau = np.array(q), np.array(v), 20 * np.array(tau)
        ref = pin.aba(robot.model, robot.new_data(), q, v, tau - s.friction.torque(v),
                      convention=pin.Convention.WORLD)  # (the step's convention)
        np.testing.assert_allclose(accel(0.0, q, v, tau), ref, rtol=1e-10, atol=1e-9)

    same()


def test_divergence_is_an_exception_not_a_dict(robot):
    """A wall of 1e15 N/m pressed 1 cm in: explicit RK4 at 1 kHz is unstable on it
    (|h sqrt(k / m)| >> 2.8) and the state overflows -- SimulationDiverged, one line."""
    from dataclasses import replace

    s = spec(duration=0.2, contacts=[{"link": "tool0", "profile": "spring", "stiffness": 1e5,
                                      "normal": [-1, 0, 0], "start": 0.01, "offset": 0.01}])
    # past an episode file's range (1e6 N/m), which refuses it: set on the parsed spec
    s = replace(s, contacts=(replace(s.contacts[0], stiffness=1e15),))
    with pytest.raises(SimulationDiverged) as err:
        simulate(robot, s)
    assert str(err.value).startswith("episode t: ") and "\n" not in str(err.value)


def test_simulate_returns_a_trace(robot):
    out = simulate(robot, spec(), duration=0.01)
    assert isinstance(out, Trace) and out.q.shape == (11, 6) and out.states() == ["A"] * 11


def test_mass_mismatch_shows_in_the_residual(robot):
    exact = simulate(robot, spec(), ideal_sensors=True).norm_r.max()
    wrong = simulate(robot, spec(mismatch={"mass_scale": 1.05}), ideal_sensors=True).norm_r.max()
    # a 5 % mass error leaves about 5 % of the gravity torque (tens of N m) in r
    assert exact < 1e-3 < 0.5 < wrong


def test_short_impacts_are_resolved_by_substeps(robot):
    # a 1 ms pulse inside one 1 ms control period: without extra substeps RK4
    # would step over it; with them, 1 and 8 substeps per period agree
    s = spec(duration=0.12, contacts=[{"link": "tool0", "profile": "pulse", "force": [-300, 0, 0],
                                       "start": 0.0503, "width": 0.001}])
    q1 = simulate(robot, s, substeps=1, ideal_sensors=True).q
    q8 = simulate(robot, s, substeps=8, ideal_sensors=True).q
    moved = np.abs(q1[-1] - q1[0]).max()
    assert moved > 1e-3                              # the impulse did move the arm
    assert np.abs(q1 - q8).max() < 1e-3 * moved


def test_integration_probe(robot):
    out = simulate(robot, spec(), probe_every=5)
    assert out.integration_probes == len(range(0, 300, 5))
    assert 0 < out.integration_error < 1e-7
    assert simulate(robot, spec()).integration_probes == 0


B_EPISODE = {"name": "b", "duration": 0.4, "expected_states": ["A", "B", "A"],
             "thresholds": {"r_low": 1.0, "r_mild": 2.0, "r_severe": 6.0},
             "sensors": {"noise_std": 5.0e-7, "velocity_filter_hz": 100},
             "contacts": [{"link": "forearm_link", "point": [0.06, 0, 0.1], "profile": "ramp",
                           "force": [0, 0, -10], "start": 0.05, "rise": 0.05, "hold": 0.1,
                           "fall": 0.05}]}


def test_law_b_printed_is_the_tool_law_with_its_departures_off(robot):
    """``law_b: printed`` in the file gives, sample for sample, the run of the tool's law
    with null_damping = 0 and null_gravity_compensation = 0 (tau_0 = K_r r, no
    null-space compensation): the same law by two routes, through B and back."""
    printed = parse_episode(dict(B_EPISODE, control={"law_b": "printed"}), "b.yaml")
    knobs = parse_episode(dict(B_EPISODE, control={"null_damping": 0, "null_gravity_compensation": 0}),
                          "b.yaml")
    a, b = simulate(robot, printed, seed=5), simulate(robot, knobs, seed=5)
    assert (a.state == 1).any()
    for key in ("r", "q", "tau", "null_space_accel"):
        np.testing.assert_array_equal(getattr(a, key), getattr(b, key))
    tool = simulate(robot, parse_episode(B_EPISODE, "b.yaml"), seed=5)
    assert np.abs(tool.tau - a.tau).max() > 1e-3   # and the default law is another one


def test_an_injected_controller_is_the_one_that_runs(robot):
    """simulate(controller=...) replaces the episode's choice: a law C that outputs
    exactly g + K_r r + 1 N m on joint 1 shows up in the recorded torque."""
    from robocheck.analyses.arm6r.control import ToolController

    class Biased(ToolController):
        def law_a(self, M, n, tau_f, J, jdqd, e, edot, xd_ddot):
            return super().law_a(M, n, tau_f, J, jdqd, e, edot, xd_ddot) + np.eye(6)[0]

    s = spec(duration=0.02)
    base = simulate(robot, s, ideal_sensors=True)
    biased = simulate(robot, s, ideal_sensors=True, controller=Biased.from_spec(s.control))
    np.testing.assert_allclose((biased.tau - base.tau)[0], np.eye(6)[0], atol=1e-9)


def test_skipping_symmetrised_is_an_identity(robot, monkeypatch):
    """The loop skips symmetrised() when this Pinocchio's crba is already symmetric;
    forcing it back in changes no bit of the trace."""
    from robocheck.analyses.arm6r import robot as robot_module

    s = parse_episode(B_EPISODE, "b.yaml")
    fast = simulate(robot, s, seed=2, duration=0.15)
    monkeypatch.setattr(robot_module, "_CRBA_FULL", [False])
    slow = simulate(robot, s, seed=2, duration=0.15)
    for key in ("r", "q", "tau"):
        np.testing.assert_array_equal(getattr(fast, key), getattr(slow, key))
    q = np.random.default_rng(4).uniform(-2, 2, 6)
    M = pin.crba(robot.model, robot.new_data(), q)
    monkeypatch.setattr(robot_module, "_CRBA_FULL", [])
    assert robot_module.crba_fills_both_triangles(robot.model) == bool(np.array_equal(M, M.T))


def test_a_plant_without_the_episode_s_sites_says_so(robot):
    s = spec(contacts=[{"link": "tool0", "profile": "pulse", "force": [1, 0, 0], "start": 0.1}])
    with pytest.raises(ValueError, match="no contact site"):
        simulate_on_plant(Plant(robot), s)


def _same_trace(a, b):
    """Every field of two traces equal (arrays bit for bit, watch and transitions too)."""
    import dataclasses

    for f in dataclasses.fields(Trace):
        x, y = getattr(a, f.name), getattr(b, f.name)
        if isinstance(x, np.ndarray) or isinstance(y, np.ndarray):
            assert x is not None and y is not None and x.shape == y.shape, f.name
            assert np.array_equal(x, y, equal_nan=True), f.name
        elif isinstance(x, dict):
            assert x.keys() == y.keys(), f.name
            for k in x:
                u, w = np.asarray(x[k]), np.asarray(y[k])
                assert np.array_equal(u, w, equal_nan=u.dtype.kind == "f"), (f.name, k)
        else:
            assert x == y, f.name


@pytest.mark.parametrize("cut", [0.45, 0.52, 0.75, 1.0])
def test_a_shorter_run_is_the_longer_one_cut(robot, cut):
    """The run sharing of collision-episodes rests on this: the first n samples of a long
    run, with the end-of-run quantities recomputed (stop time, last period mean of
    tau_c, transitions, watch), are exactly the short run -- here through a 1.25 ms
    impact (sub-stepped periods), a switch to C, the stop, noisy sensors."""
    from robocheck.analyses.arm6r.episodes import BUILTIN_DIR, load_episode
    from robocheck.analyses.arm6r.simulator import run_samples, shorter_run

    ep = load_episode(BUILTIN_DIR / "severe-ee-impact.yaml")
    ep = replace(ep, sensors=replace(ep.sensors, noise_std=5e-7), duration=1.0)
    plant = Plant.for_episode(robot, ep)
    long = simulate_on_plant(plant, ep, seed=4, watch_every=10, euler_shadow=True)
    assert any(x.to_state == "C" for x in long.transitions) and long.t_stop is not None
    for watch, euler in ((0, False), (10, True)):
        short = simulate_on_plant(plant, ep, seed=4, duration=cut, watch_every=watch,
                                  euler_shadow=euler)
        _same_trace(shorter_run(long, ep, run_samples(cut, 1000.0), watch_every=watch,
                                euler_shadow=euler, null_space_audit=True), short)
    if cut < 1.0:  # a probe's maximum is over the whole run: not cut
        with pytest.raises(ValueError, match="whole run"):
            shorter_run(long, ep, run_samples(cut, 1000.0), probe_every=10)


def test_the_null_space_audit_only_records(robot):
    """Off (a run no audit reads), the null-space record is NaN and nothing else moves."""
    from robocheck.analyses.arm6r.episodes import BUILTIN_DIR, load_episode

    ep = replace(load_episode(BUILTIN_DIR / "hover-hysteresis.yaml"), duration=1.0)
    plant = Plant.for_episode(robot, ep)
    on = simulate_on_plant(plant, ep, seed=2, watch_every=0)
    off = simulate_on_plant(plant, ep, seed=2, watch_every=0, null_space_audit=False)
    assert (on.state == 1).any() and np.isfinite(on.null_space_accel[on.state == 1]).all()
    assert np.isnan(off.null_space_accel).all()
    _same_trace(replace(off, null_space_accel=on.null_space_accel), on)
