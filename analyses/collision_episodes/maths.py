"""The method of Exercise 2 as mathematics: the residual (9), its dynamics
(10), the control laws (11)-(13), the task inertia, the dynamically
consistent projector and the switching conditions, as sympy objects over
matrix symbols, plus the state diagram A/B/C (the exam's Fig. 2).

Nothing here is computed from a run: these are the formulas the episodes
implement (:mod:`analyses.arm6r.control`, :mod:`analyses.arm6r.observer`,
:mod:`analyses.arm6r.statemachine`), written once so every report typesets
them the same way.  Sums and products are built unevaluated, in the order the
exam prints them, and matrix symbols keep the order of the factors.

Examples
--------
>>> [q.key for q in quantities()][:3]
['residual_eq9', 'residual_eq9_with_p0', 'residual_dynamics_eq10']
>>> str(dict((q.key, q.value) for q in quantities())["law_C_eq13"])
'K_r*r + g'
"""

from __future__ import annotations

import sympy as sp

from robocheck.analyses.core.symbols import Norm

N, TASK = 6, 3


def _m(name: str, rows: int = N, cols: int = N) -> sp.MatrixSymbol:
    return sp.MatrixSymbol(name, rows, cols)


def _v(name: str, rows: int = N) -> sp.MatrixSymbol:
    return sp.MatrixSymbol(name, rows, 1)


def add(*terms):
    """A sum in the order written (sympy would sort it)."""
    return sp.MatAdd(*terms, evaluate=False)


def mul(*factors):
    """A product in the order written."""
    return sp.MatMul(*factors, evaluate=False)


def neg(x):
    return mul(sp.S.NegativeOne, x)


class TimeIntegral(sp.MatrixExpr):
    """``int_0^t integrand ds``, unevaluated: a display object of the residual (9)."""

    def __new__(cls, integrand):
        return sp.Basic.__new__(cls, integrand)

    @property
    def shape(self):
        return self.args[0].shape


# the exam's symbols (dots and subscripts follow reports.notation)
M, C, J, dJ, K, K_r = _m("M"), _m("C"), _m("J"), _m("dJ"), _m("K"), _m("K_r")
K_P, K_D = _m("K_P"), _m("K_D")
J_p, dJ_p = _m("J_p", TASK, N), _m("dJ_p", TASK, N)
K_Pp, K_Dp = _m("K_P,p", TASK, TASK), _m("K_D,p", TASK, TASK)
Lambda = _m("Lambda", TASK, TASK)
# the printed projector multiplies Lambda by the 6 x 6 J: as printed it can only be read
# with a 6 x 6 Lambda, which contradicts its definition (sympy refuses the 3 x 3 one)
Lambda_6 = _m("Lambda", N, N)
q, dq, g, tau, tau_f, tau_c, tau_0, r = (_v(n) for n in ("q", "dq", "g", "tau", "tau_f",
                                                          "tau_c", "tau_0", "r"))
dr, f, x_d, dx_d, ddx_d = _v("dr"), _v("f"), _v("x_d"), _v("dx_d"), _v("ddx_d")
f_p, p_d, dp_d, ddp_d = (_v(n, TASK) for n in ("f_p", "p_d", "dp_d", "ddp_d"))
M0dq0 = _v("p_0")  # the initial generalized momentum M(q(0)) qdot(0)
I6 = sp.Identity(N)
r_low, r_mild, r_severe = sp.symbols("r_low r_mild r_severe", positive=True)
norm_r = Norm(sp.Symbol("r"))


def _residual(initial: bool):
    integrand = add(tau, mul(C.T, dq), neg(g), neg(tau_f), r)
    inside = add(mul(M, dq), neg(M0dq0), neg(TimeIntegral(integrand))) if initial else \
        add(mul(M, dq), neg(TimeIntegral(integrand)))
    return mul(K, inside)


def _law_b(projector_jacobian, projector_lambda):
    task = add(ddp_d, mul(K_Dp, add(dp_d, neg(mul(J_p, dq)))), mul(K_Pp, add(p_d, neg(f_p))),
               neg(mul(dJ_p, dq)), mul(J_p, M.I, add(mul(C, dq), g, tau_f)))
    jac, lam = projector_jacobian, projector_lambda
    return add(mul(J_p.T, Lambda, task), mul(add(I6, neg(mul(jac.T, lam, jac, M.I))), tau_0))


def quantities():
    """The method's formulas as :class:`~analyses.core.result.Quantity` objects, in the
    exam's order (left-hand sides as sympy objects, so every report typesets them)."""
    from robocheck.analyses.core.result import Quantity

    law_a = add(mul(M, J.I, add(ddx_d, mul(K_D, add(dx_d, neg(mul(J, dq)))),
                               mul(K_P, add(x_d, neg(f))), neg(mul(dJ, dq)))),
                mul(C, dq), g, tau_f)
    arrow = {"AB": "A ⇒ B", "AC": "A ⇒ C", "BC": "B ⇒ C", "BA": "B ⇒ A"}
    rows = [
        ("residual_eq9", _residual(False), "eq. (9) as printed: the momentum residual from "
         "encoder signals, with K > 0 diagonal (no initial momentum)", r),
        ("residual_eq9_with_p0", _residual(True), "eq. (9) as implemented: with the initial "
         "momentum p_0 = M(q(0)) q̇(0) subtracted, so r(0) = 0 when the arm starts in motion", r),
        ("residual_dynamics_eq10", mul(K, add(tau_c, neg(r))), "eq. (10): the residual is a "
         "first-order filter of the collision torque tau_c", dr),
        ("law_A_eq11", law_a, "eq. (11), state A: Cartesian feedback linearization of the "
         "6-D task x = (p, phi), gains K_P, K_D > 0", tau),
        ("task_inertia", mul(J_p, M.I, J_p.T).I, "the 3 x 3 task inertia of the position "
         "task, Lambda = (J_p M^-1 J_p^T)^-1", Lambda),
        ("law_B_eq12_printed", _law_b(J, Lambda_6), "eq. (12) as printed (brackets balanced): the "
         "projector uses the 6 x 6 Jacobian J with the 3 x 3 Lambda, whose sizes do not "
         "match", tau),
        ("law_B_eq12", _law_b(J_p, Lambda), "eq. (12) as implemented: position task through J_p, "
         "tau_0 = K_r r projected by the dynamically consistent null-space projector", tau),
        ("null_space_projector", add(I6, neg(mul(J_p.T, Lambda, J_p, M.I))), "the dynamically "
         "consistent projector N^T of law (12): J_p M^-1 N^T = 0, so tau_0 leaves the position "
         "task's acceleration alone", sp.Symbol("N^T")),
        ("law_C_eq13", add(g, mul(K_r, r)), "eq. (13), state C: gravity compensation plus the "
         "reaction K_r r; the task is abandoned", tau),
        ("condition_A_to_B", sp.And(r_mild <= norm_r, norm_r < r_severe, evaluate=False),
         "switch from A to B: a mild collision", sp.Symbol(arrow["AB"])),
        ("condition_A_to_C", norm_r >= r_severe, "switch from A to C: a severe collision",
         sp.Symbol(arrow["AC"])),
        ("condition_B_to_C", norm_r >= r_severe, "switch from B to C: the collision becomes "
         "severe", sp.Symbol(arrow["BC"])),
        ("condition_B_to_A", norm_r < r_low, "switch back from B to A (r_low < r_mild gives "
         "hysteresis)", sp.Symbol(arrow["BA"])),
    ]
    return [Quantity(key, value, meaning, "", lhs) for key, value, meaning, lhs in rows]


def state_diagram(thresholds=None):
    """The state diagram A/B/C with the switching conditions on its edges (the exam's
    Fig. 2), as a :class:`~analyses.core.result.Figure`.

    ``thresholds`` (``r_low, r_mild, r_severe`` in N m), when given, are named in
    the caption.
    """
    from matplotlib.patches import Circle, FancyArrowPatch

    from robocheck.analyses.core.result import Figure, pyplot

    import math

    plt = pyplot()
    fig, ax = plt.subplots(figsize=(5.6, 3.2))
    radius = 0.8
    centres = {"A": (0.0, 0.0), "B": (4.4, 0.0), "C": (2.2, -2.9)}
    names = {"A": "full task\nlaw (11)", "B": "position task\nlaw (12)",
             "C": "reaction\nlaw (13)"}
    fill = {"A": "#ffffff", "B": "#fff1c1", "C": "#f7c9c9"}
    for s, (x, y) in centres.items():
        ax.add_patch(Circle((x, y), radius, facecolor=fill[s], edgecolor="#333333", lw=1.2))
        ax.text(x, y + 0.3, s, ha="center", va="center", fontsize=12, weight="bold")
        ax.text(x, y - 0.22, names[s], ha="center", va="center", fontsize=7.5,
                linespacing=1.1)

    def edge(a, b, label, tilt, at, ha="center"):
        """An arrow between the rims of a and b, leaving ``tilt`` rad off the centre line."""
        (xa, ya), (xb, yb) = centres[a], centres[b]
        theta = math.atan2(yb - ya, xb - xa)
        start = (xa + radius * math.cos(theta + tilt), ya + radius * math.sin(theta + tilt))
        end = (xb + radius * math.cos(theta + math.pi - tilt),
               yb + radius * math.sin(theta + math.pi - tilt))
        ax.add_patch(FancyArrowPatch(start, end, connectionstyle=f"arc3,rad={-0.6 * tilt}",
                                     arrowstyle="-|>,head_length=6,head_width=3.5", lw=1.1,
                                     color="#333333", shrinkA=0, shrinkB=0))
        ax.text(*at, label, ha=ha, va="center", fontsize=8.5)

    edge("A", "B", r"$r_{\mathrm{mild}} \leq \|r\| < r_{\mathrm{severe}}$", 0.45, (2.2, 0.92))
    edge("B", "A", r"$\|r\| < r_{\mathrm{low}}$", 0.45, (2.2, -0.92))
    edge("A", "C", r"$\|r\| \geq r_{\mathrm{severe}}$", 0.0, (0.75, -1.7), ha="right")
    edge("B", "C", r"$\|r\| \geq r_{\mathrm{severe}}$", 0.0, (3.65, -1.7), ha="left")
    ax.set_xlim(-1.2, 5.6)
    ax.set_ylim(-3.8, 1.3)
    ax.set_aspect("equal")
    ax.axis("off")
    caption = ("The states and the switching conditions on ||r|| of the official solution "
               "(the exam's Fig. 2). C is final: no condition leaves it.")
    if thresholds:
        caption += (" Thresholds of the built-in episodes: r_low = {:g}, r_mild = {:g}, "
                    "r_severe = {:g} N m.".format(*thresholds))
    return Figure.from_matplotlib(fig, "state-diagram", "State diagram A/B/C", caption)


def typeset_method(result, diagram=None) -> None:
    """Put the method's formulas first among ``result``'s quantities and the state
    diagram (``diagram``, or drawn now) first among its figures (the one hook of
    :func:`..run`)."""
    result.quantities = quantities() + list(result.quantities)
    result.figures = [diagram or state_diagram()] + list(result.figures)
