"""The end-effector task of Exercise 2: ``x = (p, phi) = f(q)`` and eq. (2).

Minimal orientation: ZYX Euler angles ``phi = (yaw, pitch, roll)`` with
``R = Rz(yaw) Ry(pitch) Rx(roll)``.  The angular velocity is
``omega = T(phi) phidot`` with

    T(phi) = [[0, -sin(yaw), cos(yaw) cos(pitch)],
              [0,  cos(yaw), sin(yaw) cos(pitch)],
              [1,  0,        -sin(pitch)]],

``det T = -cos(pitch)``: the representation is singular at
``pitch = +-pi/2`` (tool x-axis vertical), where yaw and roll are not
distinguished.  The analytic Jacobian is ``J = (J_p; T^-1 J_omega)`` and

    Jdot qdot = (a_p ; T^-1 (alpha - Tdot phidot))

where ``a_p`` and ``alpha`` are the classical linear and the angular
accelerations of the end-effector frame at ``qddot = 0`` (Pinocchio,
world-aligned), i.e. the velocity-product terms, exact, no differencing.

Examples
--------
>>> import numpy as np
>>> from robocheck.analyses.arm6r.robot import load_robot, HOME
>>> robot = load_robot()
>>> x = task_pose(robot, robot.new_data(), HOME)
>>> np.round(x[3:], 6).tolist()   # yaw, pitch = q2 + q3 + q5, roll
[0.0, 0.7, 0.0]
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
_ZERO6 = np.zeros(6)


def zyx_angles(R) -> np.ndarray:
    """ZYX Euler angles ``(yaw, pitch, roll)`` [rad] of a rotation matrix.

    ``pitch`` is in [-pi/2, pi/2], yaw and roll in (-pi, pi].

    >>> zyx_angles(np.eye(3)).tolist()
    [0.0, -0.0, 0.0]
    """
    yaw = math.atan2(R[1, 0], R[0, 0])
    pitch = math.atan2(-R[2, 0], math.hypot(R[0, 0], R[1, 0]))
    roll = math.atan2(R[2, 1], R[2, 2])
    return np.array([yaw, pitch, roll])


def zyx_matrix(phi) -> np.ndarray:
    """``R = Rz(yaw) Ry(pitch) Rx(roll)``.

    >>> phi = np.array([0.3, -0.4, 1.1])
    >>> bool(np.allclose(zyx_angles(zyx_matrix(phi)), phi))
    True
    """
    a, b, c = phi
    ca, sa, cb, sb, cc, sc = (math.cos(a), math.sin(a), math.cos(b), math.sin(b),
                              math.cos(c), math.sin(c))
    return np.array([[ca * cb, ca * sb * sc - sa * cc, ca * sb * cc + sa * sc],
                     [sa * cb, sa * sb * sc + ca * cc, sa * sb * cc - ca * sc],
                     [-sb, cb * sc, cb * cc]])


def zyx_rate_matrix(phi) -> np.ndarray:
    """``T(phi)`` with ``omega = T(phi) phidot`` (world frame)."""
    a, b = phi[0], phi[1]
    ca, sa, cb, sb = math.cos(a), math.sin(a), math.cos(b), math.sin(b)
    return np.array([[0.0, -sa, ca * cb], [0.0, ca, sa * cb], [1.0, 0.0, -sb]])


def zyx_rate_matrix_inverse(phi) -> np.ndarray:
    """``T(phi)^-1`` in closed form (singular at ``cos(pitch) = 0``).

    >>> phi = np.array([0.3, -0.4, 1.1])
    >>> bool(np.allclose(zyx_rate_matrix_inverse(phi) @ zyx_rate_matrix(phi), np.eye(3)))
    True
    """
    a, b = phi[0], phi[1]
    ca, sa, cb, sb = math.cos(a), math.sin(a), math.cos(b), math.sin(b)
    k = 1.0 / cb
    return np.array([[ca * sb * k, sa * sb * k, 1.0],
                     [-sa, ca, 0.0],
                     [ca * k, sa * k, 0.0]])


def zyx_rate_matrix_dot(phi, phidot) -> np.ndarray:
    """``d T(phi) / dt`` along ``phidot``."""
    a, b = phi[0], phi[1]
    da, db = phidot[0], phidot[1]
    ca, sa, cb, sb = math.cos(a), math.sin(a), math.cos(b), math.sin(b)
    return np.array([[0.0, -ca * da, -sa * cb * da - ca * sb * db],
                     [0.0, -sa * da, ca * cb * da - sa * sb * db],
                     [0.0, 0.0, -cb * db]])


def task_pose(robot, data, q) -> np.ndarray:
    """``x = (f_p(q), f_phi(q))``: position [m] and ZYX angles [rad], shape (6,)."""
    q = np.asarray(q, float)
    pin.framesForwardKinematics(robot.model, data, q)
    M = data.oMf[robot.ee_id]
    return np.concatenate([M.translation, zyx_angles(M.rotation)])


def analytic_jacobian(robot, data, q) -> np.ndarray:
    """The 6x6 analytic Jacobian ``J = (J_p; J_phi)`` of eq. (2)."""
    return task_terms(robot, data, q, _ZERO6)[1]


def jdot_qdot(robot, data, q, qdot) -> np.ndarray:
    """``Jdot(q, qdot) qdot`` of the analytic Jacobian, shape (6,)."""
    return task_terms(robot, data, q, qdot)[2]


def task_terms(robot, data, q, qdot):
    """Everything the control laws need from the task, in one kinematics pass.

    Written for speed (it runs every control period): Pinocchio does the
    kinematics, the 3x3 Euler-angle algebra is done on Python floats.

    Returns
    -------
    x : (6,) ndarray
        ``(p, phi)``.
    J : (6, 6) ndarray
        Analytic Jacobian.
    jdqd : (6,) ndarray
        ``Jdot qdot``.
    xdot : (6,) ndarray
        ``J qdot``.
    """
    model, fid = robot.model, robot.ee_id
    _fk(model, data, q, qdot, _ZERO6)
    _jacobians(model, data)
    oMf = _placement(model, data, fid)
    J = _frame_jacobian(model, data, fid, _LWA)
    acc = _classical_acceleration(model, data, fid, _LWA).vector.tolist()
    # rotation and translation in one conversion (each property is a copy)
    (r00, _, _, px), (r10, _, _, py), (r20, r21, r22, pz), _ = oMf.homogeneous.tolist()
    yaw = _atan2(r10, r00)
    pitch = _atan2(-r20, _hypot(r00, r10))
    roll = _atan2(r21, r22)
    ca, sa, cb, sb = _cos(yaw), _sin(yaw), _cos(pitch), _sin(pitch)
    k = 1.0 / cb
    # T^-1 (zyx_rate_matrix_inverse), written out; ``ndarray.dot`` rather than
    # ``@``: the same BLAS product with less dispatch on small matrices
    Tinv = _array((ca * sb * k, sa * sb * k, 1.0, -sa, ca, 0.0, ca * k, sa * k, 0.0)).reshape(3, 3)
    J[3:] = Tinv.dot(J[3:])
    xdot = J.dot(qdot)
    da, db, dc = xdot[3:].tolist()
    # w = alpha - Tdot phidot (zyx_rate_matrix_dot), then T^-1 w, on floats
    w0 = acc[3] - (-ca * da * db + (-sa * cb * da - ca * sb * db) * dc)
    w1 = acc[4] - (-sa * da * db + (ca * cb * da - sa * sb * db) * dc)
    w2 = acc[5] + cb * db * dc
    u = (ca * w0 + sa * w1) * k
    jdqd = _array((acc[0], acc[1], acc[2], u * sb + w2, -sa * w0 + ca * w1, u))
    x = _array((px, py, pz, yaw, pitch, roll))
    return x, J, jdqd, xdot


# module-level names for the per-period kernel above: a global look-up is one
# dictionary probe, ``pin.x`` / ``math.x`` two
_fk, _jacobians, _placement = pin.forwardKinematics, pin.computeJointJacobians, pin.updateFramePlacement
_frame_jacobian, _classical_acceleration = pin.getFrameJacobian, pin.getFrameClassicalAcceleration
_atan2, _hypot, _cos, _sin, _array = math.atan2, math.hypot, math.cos, math.sin, np.array


def smallest_singular_value(robot, data, q) -> float:
    """The smallest singular value of the geometric Jacobian ``(J_p; J_omega)`` at ``q``
    (world-aligned frame, [m] and [-] mixed as in eq. (2)): 0 at a kinematic singularity,
    independent of the Euler-angle representation."""
    q = np.asarray(q, float)
    Jg = pin.computeFrameJacobian(robot.model, data, q, robot.ee_id, pin.LOCAL_WORLD_ALIGNED)
    return float(np.linalg.svd(Jg, compute_uv=False)[-1])


def task_terms_batch(raw, vm):
    """:func:`task_terms` of a stack of episodes: ``x`` (N, 6), ``J`` (N, 6, 6), ``Jdot qdot``,
    ``xdot`` (N, 6), from ``raw`` = the end effector's rotation (N, 3, 3) and position (N, 3),
    its frame Jacobian (N, 6, 6, world-aligned; transformed in place) and classical
    acceleration at ``qddot = 0`` (N, 6), at the velocities ``vm`` (N, 6): the ZYX-angle
    algebra of :func:`task_terms` on arrays (a test holds it to task_terms), the same
    operations whatever N, so an episode's bits do not depend on its batch.

    The per-episode numbers of the algebra (the angles' cosines and sines, the angular
    rates, the terms of ``Tdot phidot``) are Python floats for one episode and (N,) arrays
    for more, through the same expressions: + - * / round alike on both (IEEE 754, one
    operation at a time), and at N = 1 a float costs a few percent of a NumPy call."""
    R, p, J, acc = raw
    n = len(R)
    # x and Jdot qdot written in place (no stacking of columns afterwards)
    x, jdqd = np.empty((n, 6)), np.empty((n, 6))
    x[:, :3], jdqd[:, :3] = p, acc[:, :3]
    r00, r10, r20 = R[:, 0, 0], R[:, 1, 0], R[:, 2, 0]
    np.arctan2(r10, r00, out=x[:, 3])  # yaw
    np.arctan2(-r20, np.hypot(r00, r10), out=x[:, 4])  # pitch
    np.arctan2(R[:, 2, 1], R[:, 2, 2], out=x[:, 5])  # roll
    cos, sin = np.cos(x[:, 3:5]), np.sin(x[:, 3:5])  # yaw and pitch at once
    if n == 1:
        (ca, cb), (sa, sb) = cos[0].tolist(), sin[0].tolist()
        a3, a4, a5 = acc[0, 3:].tolist()
        col = _same
    else:
        ca, cb, sa, sb = cos[:, 0], cos[:, 1], sin[:, 0], sin[:, 1]
        a3, a4, a5 = acc[:, 3], acc[:, 4], acc[:, 5]
        col = _column
    k = 1.0 / cb
    # T^-1 on the angular rows of J: row 5 = k (ca J3 + sa J4), row 3 = sb row 5 + J5,
    # row 4 = ca J4 - sa J3 (zyx_rate_matrix_inverse, its zeros written out)
    J3, J4, J5 = J[:, 3], J[:, 4], J[:, 5]
    row5 = col(ca * k) * J3 + col(sa * k) * J4
    row4 = col(ca) * J4 - col(sa) * J3
    np.multiply(col(sb), row5, out=J3)
    J3 += J5
    J[:, 4], J[:, 5] = row4, row5
    xdot = np.matvec(J, vm)
    da, db, dc = xdot[0, 3:].tolist() if n == 1 else (xdot[:, 3], xdot[:, 4], xdot[:, 5])
    # w = alpha - Tdot phidot (zyx_rate_matrix_dot), then T^-1 w as above
    P, Q, S = da * db, cb * da, sb * db
    w0 = a3 + ca * P + (sa * Q + ca * S) * dc
    w1 = a4 + sa * P - (ca * Q - sa * S) * dc
    u = (ca * w0 + sa * w1) * k
    jdqd[:, 5] = u
    jdqd[:, 3] = u * sb + (a5 + cb * db * dc)
    jdqd[:, 4] = ca * w1 - sa * w0
    return x, J, jdqd, xdot


def _same(x):
    return x


def _column(x):
    return x[:, None]


def wrap_batch(e):
    """:func:`.control.task_error`'s wrapping of the orientation rows, batched (in place)."""
    o = e[:, 3:]
    if np.abs(o).max(initial=0.0) < math.pi:  # all strictly inside: nothing to wrap (2 calls, not 5)
        return e
    bad = ~((-math.pi < o) & (o <= math.pi))
    if bad.any():
        o[bad] = (o[bad] + math.pi) % (2 * math.pi) - math.pi
    return e
