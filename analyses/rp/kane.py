"""A second, independent derivation of the RP robot's dynamics: Kane's method.

:mod:`analyses.rp_dynamics` goes through energies and Lagrange's equations;
this module builds the robot with :mod:`sympy.physics.mechanics` as two rigid
bodies in reference frames, applies gravity as a vector of a *world* frame
(the robot's base frame is that world frame rotated by ``alpha`` about
``x``) and lets :class:`~sympy.physics.mechanics.KanesMethod` form the
equations from partial velocities.  The only thing the two derivations share
is the geometry of the exam.

Examples
--------
>>> km = kane_model()
>>> km.M
Matrix([
[I1 + I2 + m2*q2**2,  0],
[                 0, m2]])
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import sympy as sp

from robocheck.analyses.core.symbols import F, I1, I2, alpha, ddq1, ddq2, dq1, dq2, g0, m2, q1, q2, tau


@dataclass(frozen=True)
class KaneDynamics:
    """``M ddq + c + g = B u`` from Kane's method, over the documented symbols.

    ``input_matrix`` maps the actuator inputs (tau, F) to generalized forces
    (2x2; the identity for these collocated actuators).
    """

    M: sp.Matrix
    c: sp.Matrix
    g: sp.Matrix
    input_matrix: sp.Matrix


@lru_cache(maxsize=1)
def kane_model() -> KaneDynamics:
    """Derive M, c, g with :class:`~sympy.physics.mechanics.KanesMethod`."""
    from sympy.physics import mechanics as me

    qa, qb = me.dynamicsymbols("qa qb")
    ua, ub = me.dynamicsymbols("ua ub")
    world = me.ReferenceFrame("W")
    base = world.orientnew("B", "Axis", (alpha, world.x))  # the tilted plane
    link = base.orientnew("A", "Axis", (qa, base.z))       # links 1 and 2 turn together
    origin = me.Point("O")
    origin.set_vel(world, 0)
    com2 = origin.locatenew("C2", qb * link.x)
    com2.set_vel(link, ub * link.x)
    com2.v1pt_theory(origin, world, link)
    link.set_ang_vel(base, ua * base.z)

    link1 = me.RigidBody("link1", origin, link, sp.S.Zero,
                         (me.inertia(link, 0, 0, I1), origin))
    link2 = me.RigidBody("link2", com2, link, m2, (me.inertia(link, 0, 0, I2), com2))
    loads = [
        (com2, -m2 * g0 * world.z),        # gravity acts along the world's vertical
        (link, tau * base.z),              # motor 1 on the turning links
        (com2, F * link.x),                # motor 2 pushes link 2 along its axis ...
        (origin, -F * link.x),             # ... and reacts on link 1 at the axis
    ]
    kane = me.KanesMethod(world, q_ind=[qa, qb], u_ind=[ua, ub],
                          kd_eqs=[qa.diff() - ua, qb.diff() - ub])
    kane.kanes_equations([link1, link2], loads)

    t = me.dynamicsymbols._t
    to_doc = {ua.diff(t): ddq1, ub.diff(t): ddq2, ua: dq1, ub: dq2, qa: q1, qb: q2}
    M = sp.Matrix(kane.mass_matrix).subs(to_doc).applyfunc(sp.expand)
    forcing = sp.Matrix(kane.forcing).subs(to_doc).applyfunc(sp.expand)
    # M ddq = forcing = B u - c - g
    inputs = {tau: 0, F: 0}
    B = forcing.jacobian(sp.Matrix([tau, F]))
    passive = forcing.subs(inputs)
    g = (-passive.subs({dq1: 0, dq2: 0})).applyfunc(sp.expand)
    c = (-passive - g).applyfunc(sp.expand)
    frozen = sp.ImmutableMatrix  # the cached model is shared: keep it immutable
    return KaneDynamics(M=frozen(M), c=frozen(c), g=frozen(g), input_matrix=frozen(B))


def symbolic_differences(lagrange, kane: KaneDynamics) -> dict[str, sp.Matrix]:
    """Simplified differences Lagrange minus Kane for M, c, g and the inputs.

    ``lagrange`` is anything with ``M``, ``c``, ``g`` attributes (an
    :class:`~analyses.rp_dynamics.RPDynamics`).  Every entry is zero when the
    two derivations agree.
    """
    from robocheck.analyses.rp.dynamics import normal_form

    def diff(a, b):
        return (sp.Matrix(a) - sp.Matrix(b)).applyfunc(normal_form)

    return {
        "M": diff(lagrange.M, kane.M),
        "c": diff(lagrange.c, kane.c),
        "g": diff(lagrange.g, kane.g),
        "inputs": diff(sp.eye(2), kane.input_matrix),
    }
