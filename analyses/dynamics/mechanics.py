"""The second symbolic route: the same description through ``sympy.physics.mechanics``.

The chain is built with sympy's own frames (``orientnew`` about the DH axes), points and
rigid bodies, the velocities found by sympy's kinematics (``Point.vel`` from the positions,
angular velocities from the frame chain), and the equations formed by
:class:`sympy.physics.mechanics.KanesMethod` with ``u = dq``: nothing of :mod:`.kinematics`,
:mod:`.trig` or :mod:`.lagrange` is used.  ``M ddq = forcing`` with no inputs gives
``g = -forcing`` at rest and ``c = -forcing - g``.

>>> from robocheck.analyses.dynamics.description import read_description, robot_path
>>> kane = kane_model(read_description(robot_path("PR")))
>>> kane.M[0, 0]
m1 + m2
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp


@dataclass(frozen=True)
class KaneDynamics:
    """M, c, g from KanesMethod, over the description's symbols (q, dq plain symbols)."""

    M: sp.ImmutableMatrix
    c: sp.ImmutableMatrix
    g: sp.ImmutableMatrix


def _chain(robot, me, q):
    """Frames and COM points of every link, and the base frame and origin."""
    base = me.ReferenceFrame("F0")
    origin = me.Point("O0")
    origin.set_vel(base, 0)
    frame, point = base, origin
    bodies_at = []
    for i, (joint, qi) in enumerate(zip(robot.joints, q), start=1):
        theta = joint.theta + (qi if joint.type == "R" else 0)
        d = joint.d + (qi if joint.type == "P" else 0)
        if robot.convention == "modified":  # Rx(alpha_{i-1}) Tx(a_{i-1}), then Rz Tz
            twisted = frame.orientnew(f"T{i}", "Axis", (joint.alpha, frame.x))
            moved = point.locatenew(f"P{i}", joint.a * frame.x)
            frame = twisted.orientnew(f"F{i}", "Axis", (theta, twisted.z))
            point = moved.locatenew(f"O{i}", d * twisted.z)
        else:                               # Rz(theta) Tz(d) Tx(a) Rx(alpha)
            turned = frame.orientnew(f"Z{i}", "Axis", (theta, frame.z))
            point = point.locatenew(f"O{i}", d * frame.z + joint.a * turned.x)
            frame = turned.orientnew(f"F{i}", "Axis", (joint.alpha, turned.x))
        link = robot.links[i - 1]
        com = point.locatenew(f"C{i}", sum((x * v for x, v in zip(link.com, (frame.x, frame.y, frame.z))),
                                           sp.S.Zero * frame.x))
        com.set_vel(base, com.pos_from(origin).dt(base))
        bodies_at.append((frame, com))
    return base, bodies_at


def kane_model(robot) -> KaneDynamics:
    """M, c, g of ``robot`` (a :class:`~.description.RobotDescription`) by Kane's method."""
    from sympy.physics import mechanics as me

    n = robot.n
    q = me.dynamicsymbols(f"qk1:{n + 1}")
    u = me.dynamicsymbols(f"uk1:{n + 1}")
    base, bodies_at = _chain(robot, me, q)
    gravity = sum((gi * v for gi, v in zip(robot.gravity, (base.x, base.y, base.z))),
                  sp.S.Zero * base.x)
    bodies, loads = [], []
    for i, ((frame, com), link) in enumerate(zip(bodies_at, robot.links), start=1):
        I = link.inertia
        dyadic = me.inertia(frame, I[0, 0], I[1, 1], I[2, 2], I[0, 1], I[1, 2], I[0, 2])
        bodies.append(me.RigidBody(f"link{i}", com, frame, link.mass, (dyadic, com)))
        if link.mass != 0:
            loads.append((com, link.mass * gravity))
    kane = me.KanesMethod(base, q_ind=list(q), u_ind=list(u),
                          kd_eqs=[qi.diff() - ui for qi, ui in zip(q, u)])
    kane.kanes_equations(bodies, loads)
    t = me.dynamicsymbols._t
    rates = {**{ui.diff(t): s for ui, s in zip(u, robot.ddq)},
             **{qi.diff(t): s for qi, s in zip(q, robot.dq)}}  # before q(t) itself goes
    states = {**{ui: s for ui, s in zip(u, robot.dq)}, **{qi: s for qi, s in zip(q, robot.q)}}
    M = sp.Matrix(kane.mass_matrix).xreplace(rates).xreplace(states)
    forcing = sp.Matrix(kane.forcing).xreplace(rates).xreplace(states)
    g = -forcing.subs({s: 0 for s in robot.dq})
    c = -forcing - g
    return KaneDynamics(M=sp.ImmutableMatrix(M), c=sp.ImmutableMatrix(c),
                        g=sp.ImmutableMatrix(g))


def differences(lagrange, kane: KaneDynamics) -> dict:
    """``{"M": [...], "c": [...], "g": [...]}``: the entries (flat index, Lagrange minus Kane)
    that are not identically zero -- all empty when the two routes agree exactly."""
    from robocheck.analyses.dynamics.trig import is_zero

    v = lagrange.vars
    out = {}
    for key in ("M", "c", "g"):
        ours, theirs = sp.Matrix(getattr(lagrange, key)), sp.Matrix(getattr(kane, key))
        out[key] = [(i, a - b) for i, (a, b) in enumerate(zip(ours, theirs))
                    if not is_zero(a - b, v)]
    return out
