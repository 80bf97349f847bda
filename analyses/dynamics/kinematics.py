"""Kinematics of a described chain: DH frames, link centres of mass and Jacobians.

Every entry is a polynomial in ``s_i = sin q_i``, ``c_i = cos q_i`` of the revolute
joints (the variables of a :class:`~.trig.TrigVars`), the prismatic ``q_j`` and the
parameters -- no trigonometric simplification is ever needed along the way.

Conventions (Siciliano et al.; Craig):

* standard DH: ``A_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i)``; joint i moves about or
  along ``z_{i-1}``; link i is fixed to frame i (at its distal end);
* modified DH: ``A_i = Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i) Tz(d_i)``, the row of joint i
  holding ``a_{i-1}, alpha_{i-1}``; joint i moves about or along ``z_i``; link i is fixed
  to frame i (at its proximal end).

``q_i`` is added to ``theta_i`` (R) or ``d_i`` (P).

>>> from robocheck.analyses.dynamics.description import parse_text
>>> robot = parse_text("joints: [{type: R, a: l1}]\\nlinks: [{mass: m1}]\\n"
...                    "gravity: [0, 0, 0]\\npositive: [l1, m1]", "one.yaml")
>>> k = chain_kinematics(robot)
>>> k.vars.expression(k.com_positions[0][0])    # x of the link's frame origin
l1*cos(q1)
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from robocheck.analyses.dynamics.trig import TrigVars


def _rot_x(c, s) -> sp.Matrix:
    return sp.Matrix([[1, 0, 0], [0, c, -s], [0, s, c]])


def _rot_z(c, s) -> sp.Matrix:
    return sp.Matrix([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def _frame(R, p) -> sp.Matrix:
    T = sp.eye(4)
    T[:3, :3] = R
    T[:3, 3] = p
    return T


def joint_transform(joint, q, v: TrigVars) -> sp.Matrix:
    """The moving part of the joint's DH row, ``Rz(theta) Tz(d)`` with q added (4x4)."""
    if joint.type == "R":
        s, c = v.sin_cos(q, joint.theta)
        return _frame(_rot_z(c, s), sp.Matrix([0, 0, joint.d]))
    R = _rot_z(sp.cos(joint.theta), sp.sin(joint.theta))
    return _frame(R, sp.Matrix([0, 0, q + joint.d]))


def twist_transform(joint) -> sp.Matrix:
    """The fixed part of the joint's DH row, ``Tx(a) Rx(alpha)`` (4x4)."""
    return _frame(_rot_x(sp.cos(joint.alpha), sp.sin(joint.alpha)), sp.Matrix([joint.a, 0, 0]))


@dataclass(frozen=True)
class ChainKinematics:
    """Frames, axes and Jacobians of every link, polynomials in ``vars``."""

    vars: TrigVars
    frames: tuple            # T_0i (4x4), i = 1..n
    axes: tuple              # (z axis of joint i, its origin) in frame 0
    com_positions: tuple     # p_ci (3x1) in frame 0
    linear_jacobians: tuple  # J_vi = dp_ci/dq (3xn)
    angular_jacobians: tuple  # J_wi (3xn): columns z_j of the revolute joints j <= i
    revolute: tuple          # bool per joint

    def rotation(self, i: int) -> sp.Matrix:
        return self.frames[i][:3, :3]


def _expanded(m: sp.Matrix) -> sp.Matrix:
    return m.applyfunc(sp.expand)


def chain_kinematics(robot) -> ChainKinematics:
    """The kinematics of a :class:`~.description.RobotDescription`."""
    revolute = tuple(j.type == "R" for j in robot.joints)
    v = TrigVars([q for q, r in zip(robot.q, revolute) if r])
    T = sp.eye(4)
    frames, axes = [], []
    for joint, q in zip(robot.joints, robot.q):
        moving, fixed = joint_transform(joint, q, v), twist_transform(joint)
        if robot.convention == "standard":
            axes.append((T[:3, 2], T[:3, 3]))
            T = _expanded(T * moving * fixed)
        else:
            T = _expanded(T * fixed)
            axes.append((T[:3, 2], T[:3, 3]))
            T = _expanded(T * moving)
        frames.append(T)
    coms, jv, jw = [], [], []
    n = robot.n
    for i, (frame, link) in enumerate(zip(frames, robot.links)):
        p = _expanded(frame[:3, 3] + frame[:3, :3] * sp.Matrix(link.com))
        coms.append(p)
        jv.append(sp.Matrix(3, n, lambda r, j: v.derivative(p[r], robot.q[j], revolute[j])
                            if j <= i else 0))
        jw.append(sp.Matrix(3, n, lambda r, j: axes[j][0][r] if j <= i and revolute[j] else 0))
    return ChainKinematics(vars=v, frames=tuple(frames), axes=tuple(axes),
                           com_positions=tuple(coms), linear_jacobians=tuple(jv),
                           angular_jacobians=tuple(jw), revolute=revolute)
