"""The RP robot as a :class:`pinocchio.Model`, and the numeric cross-check.

The robot description (:func:`build_model`) is kept apart from the state:
every algorithm call takes the state as arguments, and
:func:`pinocchio_terms` computes everything it returns from them.

:func:`crosscheck` compares M (``crba``), c (``nonLinearEffects`` minus
gravity), g (``computeGeneralizedGravity``), qdd0 (``aba`` at rest) and the
end-effector classical acceleration at rest (``LOCAL_WORLD_ALIGNED``) with
any reference evaluator -- normally the lambdified symbolic model -- at
seeded random states and parameter sets.

Examples
--------
>>> robot = build_model(I1=0.1, I2=0.02, m2=1.0, d_c2=0.25, g0=9.81, alpha=0.0)
>>> terms = pinocchio_terms(robot, q=(0.0, 0.5), dq=(0.0, 0.0), u=(1.0, 0.0))
>>> terms["M"].round(6).tolist()
[[0.37, 0.0], [0.0, 1.0]]
>>> terms["pdd0"].round(6).tolist()     # tangential: (q2 + d_c2) * tau / M11
[0.0, 2.027027, 0.0]
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Callable, Mapping, Sequence

import numpy as np

from robocheck.analyses.rp.params import ROBOT_PARAMS, numeric_args

#: the quantities compared, in report order
QUANTITIES = ("M", "c", "g", "qdd0", "pdd0")


@dataclass(frozen=True)
class RPRobot:
    """A Pinocchio model of the RP robot and the id of its end-effector frame."""

    model: Any
    ee_frame: int
    params: Mapping[str, float]


def build_model(*, I1: float, I2: float, m2: float, d_c2: float, g0: float,
                alpha: float, m1: float = 1.0) -> RPRobot:
    """The RP robot: a revolute joint about z, then a prismatic joint along x.

    Joint 2's frame origin is link 2's centre of mass (``q2`` is its position
    along the link axis), so link 2's inertia has zero lever; the end-effector
    frame is ``d_c2`` further along x.  Link 1's mass ``m1`` sits on the axis
    and does not enter the planar dynamics (any value gives the same result).
    Gravity is ``g0 (0, -sin alpha, -cos alpha)`` in the base frame.
    """
    import pinocchio as pin

    model = pin.Model()
    model.name = "rp-planar"
    j1 = model.addJoint(0, pin.JointModelRZ(), pin.SE3.Identity(), "q1")
    link1 = np.diag([I1 / 2, I1 / 2, I1])  # about the axis: only zz matters
    model.appendBodyToJoint(j1, pin.Inertia(m1, np.zeros(3), link1), pin.SE3.Identity())
    j2 = model.addJoint(j1, pin.JointModelPX(), pin.SE3.Identity(), "q2")
    link2 = np.diag([1e-3 * I2, I2, I2])  # a slender rod along x
    model.appendBodyToJoint(j2, pin.Inertia(m2, np.zeros(3), link2), pin.SE3.Identity())
    ee = pin.SE3(np.eye(3), np.array([d_c2, 0.0, 0.0]))
    frame = model.addFrame(pin.Frame("ee", j2, ee, pin.FrameType.OP_FRAME))
    model.gravity.linear = g0 * np.array([0.0, -math.sin(alpha), -math.cos(alpha)])
    return RPRobot(model=model, ee_frame=frame,
                   params=dict(I1=I1, I2=I2, m2=m2, d_c2=d_c2, g0=g0, alpha=alpha))


def pinocchio_terms(robot: RPRobot, q, dq, u) -> dict[str, np.ndarray]:
    """M, c, g, qdd0 and the end-effector acceleration at rest from Pinocchio.

    Parameters
    ----------
    q, dq : (2,) joint positions [rad, m] and velocities [rad/s, m/s]
    u : (2,) actuator inputs (tau [N m], F [N])

    Returns
    -------
    dict with ``M`` (2, 2), ``c``, ``g``, ``qdd0`` (2,), ``pdd0`` (3,): the
    frame's classical acceleration at dq = 0 under u, in LOCAL_WORLD_ALIGNED
    (the frame origin's acceleration in base axes).
    """
    import pinocchio as pin

    model = robot.model
    data = model.createData()
    q = np.asarray(q, dtype=float)
    dq = np.asarray(dq, dtype=float)
    u = np.asarray(u, dtype=float)
    rest = np.zeros(model.nv)
    M = pin.crba(model, data, q).copy()
    M = np.triu(M) + np.triu(M, 1).T  # crba fills the upper triangle
    g = pin.computeGeneralizedGravity(model, data, q).copy()
    c = pin.nonLinearEffects(model, data, q, dq).copy() - g
    qdd0 = pin.aba(model, data, q, rest, u).copy()
    pin.forwardKinematics(model, data, q, rest, qdd0)
    acc = pin.getFrameClassicalAcceleration(model, data, robot.ee_frame,
                                            pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
    return {"M": M, "c": c, "g": g, "qdd0": qdd0, "pdd0": np.array(acc.linear)}


# ---------------------------------------------------------------------------
# the reference side: the symbolic model, lambdified


def symbolic_evaluator(dynamics) -> Callable[..., dict[str, np.ndarray]]:
    """A function ``(params, q, dq, u) -> dict`` evaluating the symbolic model.

    ``dynamics`` has sympy attributes ``M``, ``c``, ``g``, ``qdd0``, ``pdd0``
    (an :class:`~analyses.rp_dynamics.RPDynamics`); the planar ``pdd0`` gets
    a zero z component so it compares with Pinocchio's 3-vector.
    """
    from robocheck.analyses.rp.dynamics import numeric

    fns = {k: numeric(getattr(dynamics, k)) for k in QUANTITIES}

    def evaluate(params, q, dq, u):
        args = numeric_args(params, q1=q[0], q2=q[1], dq1=dq[0], dq2=dq[1], tau=u[0], F=u[1])
        out = {k: np.asarray(f(*args), dtype=float) for k, f in fns.items()}
        out["M"] = out["M"].reshape(2, 2)
        for k in ("c", "g", "qdd0"):
            out[k] = out[k].reshape(2)
        out["pdd0"] = np.append(out["pdd0"].reshape(2), 0.0)
        return out

    return evaluate


# ---------------------------------------------------------------------------
# sampling and comparison


def draw_samples(seed: int, count: int,
                 params: Mapping[str, float] | None = None) -> list[dict[str, Any]]:
    """``count`` random (parameters, state, input) draws from ``seed``.

    Parameters span a few orders of magnitude around the exam's example
    (m2 = 1 kg, L2 = 0.5 m): I1 in [1e-3, 1] kg m^2 (log-uniform), m2 in
    [0.2, 5] kg, L2 in [0.2, 1] m, d_c2 in [0, L2], I2 = k m2 L2^2/12 with
    k in [0.2, 2], g0 in [0, 12] m/s^2, alpha in [0, pi/2]; q1 in [-pi, pi],
    q2 in [-L2, L2], velocities in [-2, 2], tau, F in [-5, 5].  With
    ``params`` (keys I1 I2 m2 d_c2 g0 alpha L2), those fixed parameters are
    used and only the states and inputs are drawn.

    >>> s = draw_samples(2017, 3)
    >>> len(s), sorted(s[0])
    (3, ['dq', 'params', 'q', 'u'])
    """
    rng = np.random.default_rng(seed)
    samples = []
    for _ in range(count):
        m2 = rng.uniform(0.2, 5.0)
        L2 = rng.uniform(0.2, 1.0)
        drawn = dict(
            I1=10 ** rng.uniform(-3, 0), I2=rng.uniform(0.2, 2.0) * m2 * L2**2 / 12,
            m2=m2, d_c2=rng.uniform(0, L2), g0=rng.uniform(0, 12.0),
            alpha=rng.uniform(0, math.pi / 2), L2=L2)
        if params is not None:
            drawn = {k: float(params[k]) for k in (*ROBOT_PARAMS, "L2")}
            L2 = drawn["L2"]
        samples.append(dict(
            params=drawn,
            q=(rng.uniform(-math.pi, math.pi), rng.uniform(-L2, L2)),
            dq=tuple(rng.uniform(-2, 2, size=2)),
            u=tuple(rng.uniform(-5, 5, size=2))))
    return samples


def relative_residual(a, b) -> float:
    """``max|a - b| / max(max|a|, max|b|)`` (0 when both are zero).

    >>> relative_residual([1.0, 2.0], [1.0, 2.5])
    0.2
    """
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    scale = max(float(np.max(np.abs(a))), float(np.max(np.abs(b))))
    if scale == 0.0:
        return 0.0
    return float(np.max(np.abs(a - b))) / scale


@dataclass
class CrosscheckReport:
    """Worst relative residual per quantity over the samples."""

    rtol: float
    count: int
    worst: dict[str, float] = field(default_factory=dict)
    worst_sample: dict[str, int] = field(default_factory=dict)
    #: for the worst sample of each quantity: both values, for the message
    worst_values: dict[str, dict[str, Any]] = field(default_factory=dict)
    #: largest |z| of Pinocchio's end-effector acceleration (0 for a planar robot)
    max_abs_pdd0_z: float = 0.0

    @property
    def passed(self) -> bool:
        return bool(self.worst) and all(r <= self.rtol for r in self.worst.values())

    def failures(self) -> list[str]:
        return [k for k, r in self.worst.items() if r > self.rtol]


def crosscheck(reference: Callable[..., dict[str, np.ndarray]],
               samples: Sequence[Mapping[str, Any]], *, rtol: float = 1e-9,
               build: Callable[..., RPRobot] = build_model) -> CrosscheckReport:
    """Compare ``reference(params, q, dq, u)`` with Pinocchio at every sample.

    ``build`` makes the Pinocchio robot from the robot parameters (a
    perturbed builder is how the tests make sure this comparison can fail).
    """
    report = CrosscheckReport(rtol=rtol, count=len(samples))
    for index, s in enumerate(samples):
        robot_params = {k: s["params"][k] for k in ROBOT_PARAMS}
        robot = build(**robot_params)
        pin_terms = pinocchio_terms(robot, s["q"], s["dq"], s["u"])
        ref_terms = reference(s["params"], s["q"], s["dq"], s["u"])
        report.max_abs_pdd0_z = max(report.max_abs_pdd0_z, abs(float(pin_terms["pdd0"][2])))
        for key in QUANTITIES:
            r = relative_residual(pin_terms[key], ref_terms[key])
            if key not in report.worst or r > report.worst[key]:
                report.worst[key] = r
                report.worst_sample[key] = index
                report.worst_values[key] = {"pinocchio": pin_terms[key].tolist(),
                                            "symbolic": ref_terms[key].tolist()}
    return report
