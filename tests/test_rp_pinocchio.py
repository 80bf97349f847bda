"""The Pinocchio RP robot: against the exam's formulas at hand-picked states,
against the symbolic model at seeded random draws, and the cross-check's
ability to fail on a perturbed model or a wrong reference."""

import math

import numpy as np
import pytest

from robocheck.analyses.rp import pinocchio_check as rpp
from robocheck.analyses.rp.dynamics import lagrange_model

pin = pytest.importorskip("pinocchio")

ROBOT = dict(I1=0.1, I2=1 / 48, m2=1.0, d_c2=0.25, g0=9.81, alpha=math.pi / 6)


@pytest.fixture(scope="module")
def reference():
    return rpp.symbolic_evaluator(lagrange_model())


@pytest.fixture(scope="module")
def samples():
    return rpp.draw_samples(2017, 24)


def exam_terms(I1, I2, m2, d_c2, g0, alpha, q, dq, u):
    """Eqs. (3)-(6) of the official solution, typed here as numbers."""
    q1, q2 = q
    dq1, dq2 = dq
    tau, F = u
    M11 = I1 + I2 + m2 * q2**2
    M = np.array([[M11, 0.0], [0.0, m2]])
    c = np.array([2 * m2 * q2 * dq1 * dq2, -m2 * q2 * dq1**2])
    g = m2 * g0 * math.sin(alpha) * np.array([q2 * math.cos(q1), math.sin(q1)])
    a1 = (tau - g[0]) / M11
    a2 = (F - g[1]) / m2
    radial = np.array([math.cos(q1), math.sin(q1), 0.0])
    tangential = np.array([-math.sin(q1), math.cos(q1), 0.0])
    pdd0 = a2 * radial + (q2 + d_c2) * a1 * tangential
    return {"M": M, "c": c, "g": g, "qdd0": np.array([a1, a2]), "pdd0": pdd0}


@pytest.mark.parametrize("q, dq, u", [((0.0, 0.3), (1.0, -0.5), (1.0, 2.0)),
                                      ((2.0, -0.4), (-0.3, 0.7), (-1.5, 0.5)),
                                      ((-2.5, 0.0), (0.0, 0.0), (0.0, 0.0))])
def test_pinocchio_matches_the_exam_formulas(q, dq, u):
    robot = rpp.build_model(**ROBOT)
    got = rpp.pinocchio_terms(robot, q, dq, u)
    want = exam_terms(**ROBOT, q=q, dq=dq, u=u)
    for key in rpp.QUANTITIES:
        np.testing.assert_allclose(got[key], want[key], rtol=1e-10, atol=1e-12,
                                   err_msg=key)


def test_model_structure():
    robot = rpp.build_model(**ROBOT)
    model = robot.model
    assert (model.nq, model.nv, model.njoints) == (2, 2, 3)
    assert model.frames[robot.ee_frame].name == "ee"
    np.testing.assert_allclose(model.gravity.linear,
                               9.81 * np.array([0, -0.5, -math.sqrt(3) / 2]), rtol=1e-12)


def test_world_frame_acceleration_differs_from_local_world_aligned():
    # In WORLD, Pinocchio's classical acceleration refers to the world origin,
    # not to the frame origin: that is why the cross-check uses LOCAL_WORLD_ALIGNED.
    robot = rpp.build_model(**ROBOT)
    model, data = robot.model, robot.model.createData()
    q, u = np.array([0.7, 0.3]), np.array([1.0, 0.5])
    qdd0 = pin.aba(model, data, q, np.zeros(2), u)
    pin.forwardKinematics(model, data, q, np.zeros(2), qdd0)
    lwa = pin.getFrameClassicalAcceleration(model, data, robot.ee_frame,
                                            pin.ReferenceFrame.LOCAL_WORLD_ALIGNED).linear
    world = pin.getFrameClassicalAcceleration(model, data, robot.ee_frame,
                                              pin.ReferenceFrame.WORLD).linear
    want = exam_terms(**ROBOT, q=q, dq=(0, 0), u=u)["pdd0"]
    np.testing.assert_allclose(lwa, want, rtol=1e-10, atol=1e-12)
    assert np.max(np.abs(world - want)) > 1e-3


def test_samples_are_seeded_and_in_range():
    a = rpp.draw_samples(7, 30)
    assert a == rpp.draw_samples(7, 30)
    assert a != rpp.draw_samples(8, 30)
    for s in a:
        p = s["params"]
        assert 0 <= p["d_c2"] <= p["L2"] and 0 <= p["alpha"] <= math.pi / 2
        assert min(p["I1"], p["I2"], p["m2"]) > 0 and abs(s["q"][1]) <= p["L2"]


def test_crosscheck_passes_at_20_or_more_draws(reference, samples):
    report = rpp.crosscheck(reference, samples, rtol=1e-9)
    assert report.count >= 20
    assert report.passed, report.worst
    assert set(report.worst) == set(rpp.QUANTITIES)


def _perturbed(**changes):
    def build(**params):
        for key, factor in changes.items():
            params[key] = params[key] * factor
        return rpp.build_model(**params)
    return build


@pytest.mark.parametrize("change, failing", [
    ({"m2": 1.001}, {"M", "c", "g", "qdd0", "pdd0"}),
    ({"I1": 1.01}, {"M", "qdd0", "pdd0"}),
    ({"d_c2": 1.01}, {"pdd0"}),
    ({"alpha": -1.0}, {"g", "qdd0", "pdd0"}),
])
def test_crosscheck_fails_on_a_perturbed_model(reference, samples, change, failing):
    report = rpp.crosscheck(reference, samples, rtol=1e-9, build=_perturbed(**change))
    assert not report.passed
    assert set(report.failures()) == failing


def test_crosscheck_fails_on_a_wrong_reference(samples):
    import sympy as sp

    dyn = lagrange_model()

    class Wrong:
        M = dyn.M + sp.diag(0, sp.Rational(1, 1000))
        c, g, qdd0, pdd0 = dyn.c, dyn.g, dyn.qdd0, dyn.pdd0

    report = rpp.crosscheck(rpp.symbolic_evaluator(Wrong), samples)
    assert report.failures() == ["M"]
    values = report.worst_values["M"]
    assert values["pinocchio"] != values["symbolic"]


def test_relative_residual():
    assert rpp.relative_residual([0.0, 0.0], [0.0, 0.0]) == 0.0
    assert rpp.relative_residual([1.0, -4.0], [1.0, -4.0]) == 0.0
    assert rpp.relative_residual([2.0], [1.0]) == pytest.approx(0.5)


def test_link_1_mass_on_the_axis_does_not_matter():
    q, dq, u = (0.4, -0.2), (0.3, 1.1), (0.7, -0.9)
    light = rpp.pinocchio_terms(rpp.build_model(**ROBOT, m1=1e-3), q, dq, u)
    heavy = rpp.pinocchio_terms(rpp.build_model(**ROBOT, m1=50.0), q, dq, u)
    for key in rpp.QUANTITIES:
        np.testing.assert_allclose(light[key], heavy[key], rtol=1e-12, atol=1e-12)
