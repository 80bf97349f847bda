"""The official solution's formulas of Exercise 1 (point a), typed as printed.

Each entry is the exam's right-hand side, over the documented symbols, keyed
by the claim id it is checked under: the exam pack's ``statements``; the
derived side comes from :func:`analyses.rp.dynamics.lagrange_model`.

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

from robocheck.analyses.core.symbols import d_c2, q1, q2


#: the statements of the exam pack that rp-model checks, each under the claim of its id
PRINTED = ("T", "eq-3", "c", "U2", "eq-4", "p", "pdot", "eq-5", "eq-8", "eq-8-addends",
           "eq-4-underbrace", "q2-min")


def printed_forms() -> dict[str, sp.Basic]:
    """Claim id -> the printed expression (a fresh dict of immutable sympy objects): the
    exam pack's statements, and (6), (7) composed from (5) as the text derives them."""
    from robocheck.analyses.exams import stated

    out = stated("rp-model", PRINTED)
    qdd0 = out["eq-5"]
    radial, tangential = link_axes()
    out["eq-6"] = sp.ImmutableMatrix(qdd0[1] * radial + (q2 + d_c2) * qdd0[0] * tangential)
    out["eq-7"] = (q2 + d_c2) ** 2 * qdd0[0] ** 2 + qdd0[1] ** 2
    # the underbrace: the factor and the label the text gives it, a pair
    out["eq-4-underbrace"] = tuple(out["eq-4-underbrace"])
    return out


def link_axes() -> tuple[sp.Matrix, sp.Matrix]:
    """(radial, tangential) unit vectors of the link frame in the base frame, 2x1 each:
    along link 2, and perpendicular to it (the exam's decomposition after eq. (8))."""
    s1, c1 = sp.sin(q1), sp.cos(q1)
    return sp.Matrix([c1, s1]), sp.Matrix([-s1, c1])
