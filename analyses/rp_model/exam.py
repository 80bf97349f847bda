"""The official solution's formulas of Exercise 1 (point a), typed as printed.

Each entry is the exam's right-hand side, over the documented symbols, keyed
by the claim id it is checked under; the derived side comes from
:func:`analyses.rp.dynamics.lagrange_model`.  Nothing here is derived.

>>> forms = printed_forms()
>>> forms["eq-3"]
Matrix([
[I1 + I2 + m2*q2**2,  0],
[                 0, m2]])
>>> forms["q2-min"]
-d_c2
"""

from __future__ import annotations

import sympy as sp

from robocheck.analyses.core.symbols import F, I1, I2, alpha, d_c2, dq1, dq2, g0, m2, q1, q2, tau


def printed_forms() -> dict[str, sp.Basic]:
    """Claim id -> the printed expression (a fresh dict of immutable sympy objects)."""
    s1, c1, sa = sp.sin(q1), sp.cos(q1), sp.sin(alpha)
    M11 = I1 + I2 + m2 * q2**2
    qdd0 = sp.ImmutableMatrix([(tau - m2 * g0 * sa * q2 * c1) / M11,
                               (F - m2 * g0 * sa * s1) / m2])
    radial, tangential = sp.Matrix([c1, s1]), sp.Matrix([-s1, c1])
    return {
        "T": (I1 * dq1**2 / 2) + (I2 + m2 * q2**2) * dq1**2 / 2 + m2 * dq2**2 / 2,
        "eq-3": sp.ImmutableMatrix([[M11, 0], [0, m2]]),
        "c": sp.ImmutableMatrix([2 * m2 * q2 * dq1 * dq2, -m2 * q2 * dq1**2]),
        "U2": m2 * g0 * sa * q2 * s1,
        "eq-4": sp.ImmutableMatrix(m2 * g0 * sa * sp.Matrix([q2 * c1, s1])),
        "p": sp.ImmutableMatrix((q2 + d_c2) * radial),
        "pdot": sp.ImmutableMatrix(dq2 * radial + (q2 + d_c2) * dq1 * tangential),
        "eq-5": qdd0,
        "eq-6": sp.ImmutableMatrix(qdd0[1] * radial + (q2 + d_c2) * qdd0[0] * tangential),
        "eq-7": (q2 + d_c2) ** 2 * qdd0[0] ** 2 + qdd0[1] ** 2,
        "eq-8": F**2 / m2**2 + (q2 + d_c2) ** 2 / M11**2 * tau**2,
        "eq-8-addends": sp.ImmutableMatrix([F / m2, (q2 + d_c2) * tau / M11]),
        # the underbrace before eq. (4): the factor and the label the text gives it
        "eq-4-underbrace": (g0 * sa, q2 * s1),
        "q2-min": -d_c2,
    }


def link_axes() -> tuple[sp.Matrix, sp.Matrix]:
    """(radial, tangential) unit vectors of the link frame in the base frame, 2x1 each:
    along link 2, and perpendicular to it (the exam's decomposition after eq. (8))."""
    s1, c1 = sp.sin(q1), sp.cos(q1)
    return sp.Matrix([c1, s1]), sp.Matrix([-s1, c1])
