"""The method of Exercise 2 as mathematics: the residual (9), its dynamics
(10), the control laws (11)-(13), the task inertia, the dynamically
consistent projector and the switching conditions, as sympy objects over
matrix symbols, plus the state diagram A/B/C (the exam's Fig. 2).

Nothing here is computed from a run, and nothing is written here: the formulas are
the exam pack's declaration (``method.yaml``, read by :mod:`robocheck.analyses.exams.method`),
which the episodes' kernels are held to, typeset the same way in every report.  Sums
and products are built unevaluated, in the order the exam prints them, and matrix
symbols keep the order of the factors.

Examples
--------
>>> [q.key for q in quantities()][:3]
['residual_eq9', 'residual_eq9_with_p0', 'residual_dynamics_eq10']
>>> str(dict((q.key, q.value) for q in quantities())["law_C_eq13"])
'K_r*r + g'
"""

from __future__ import annotations

import sympy as sp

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


def textbook(text: str) -> str:
    """Plain-text maths of the pack's prose (a law's meaning, an episode's description) as
    the reports print maths in text: ‖r‖, →, τ, φ, Λ, ᵀ and ⁻¹.

    >>> textbook("tau_0 = K_r r; ||r|| around r_mild; B -> A; (J_p M^-1 J_p^T)^-1")
    'τ_0 = K_r r; ‖r‖ around r_mild; B → A; (J_p M⁻¹ J_pᵀ)⁻¹'
    """
    import re

    for pattern, sign in ((r"\|\|([^|]+)\|\|", r"‖\1‖"), (r"(?<=\s)->(?=\s)", "→"),
                          (r"(?<![A-Za-z])tau(?![A-Za-z])", "τ"),
                          (r"(?<![A-Za-z])phi(?![A-Za-z])", "φ"),
                          (r"(?<![A-Za-z])Lambda(?![A-Za-z])", "Λ"),
                          (r"(?<=[\w)])\^T\b", "ᵀ"), (r"(?<=[\w)])\^\(?-1\)?(?![\d.])", "⁻¹")):
        text = re.sub(pattern, sign, text)
    return text


#: the key of the residual as printed, and the suffix of a law's key as printed: forms the
#: evidence shows beside the answer's (:func:`answer_keys`)
PRINTED_RESIDUAL, PRINTED = "residual_eq9", "_printed"


def answer_keys(qs) -> list[str]:
    """The keys of the quantities ``qs`` (:func:`quantities`) that answer the question, in
    their order: every formula as implemented and every condition, not the forms as
    printed."""
    return [q.key for q in qs if q.key != PRINTED_RESIDUAL and not q.key.endswith(PRINTED)]


def quantities():
    """The method's formulas as :class:`~analyses.core.result.Quantity` objects, in the
    exam's order, built from the pack's declaration (:func:`~robocheck.analyses.exams.method.method`;
    left-hand sides as sympy objects, so every report typesets them)."""
    from robocheck.analyses.core.result import Quantity
    from robocheck.analyses.exams.method import method

    m = method()
    res, n = m.residual, m.symbols["r"][0][0]
    r, dr = (sp.MatrixSymbol(name, n, 1) for name in ("r", "dr"))
    K = sp.MatrixSymbol(res.gain, n, n)
    integral = TimeIntegral(m.sympy(res.integrand))
    momentum = m.sympy(res.momentum)
    p_0 = sp.MatrixSymbol("p_0", n, 1)  # the initial generalized momentum M(q(0)) qdot(0)
    rows = [
        (PRINTED_RESIDUAL, printed("residual", m),
         f"{res.source} as printed: {textbook(res.meaning)} (no initial momentum)", r),
        ("residual_eq9_with_p0", mul(K, add(momentum, neg(p_0), neg(integral))),
         f"{res.source} as implemented: with the initial momentum p_0 = M(q(0)) q̇(0) "
         "subtracted, so r(0) = 0 when the arm starts in motion", r),
        ("residual_dynamics_eq10", m.sympy(m.dynamics.tree), f"{m.dynamics.source}: the "
         "residual is a first-order filter of the collision torque τ_c", dr),
    ]
    for state, law in m.laws.items():
        key = f"law_{state}_{_eq(law)}"
        tau = sp.MatrixSymbol(f"tau_{state}", n, 1)  # typeset τ_A: the law of state A
        if law.printed_tree is None:
            rows.append((key, m.sympy(law.tree), f"{law.source}, state {state}: "
                         f"{textbook(law.meaning)}", tau))
            continue
        if "Lambda" in m.definitions:
            (rows_, cols), what = m.symbols["Lambda"]
            rows.append(("task_inertia", m.sympy(m.definitions["Lambda"].tree),
                         f"{textbook(what)} ({rows_} × {cols}, {m.definitions['Lambda'].source})",
                         sp.MatrixSymbol("Lambda", rows_, cols)))
        rows.append((key + PRINTED, m.sympy(law.printed_tree, conform=True),
                     f"{law.source} as printed (brackets balanced)"
                     + (f": {textbook(law.printed_note)}" if law.printed_note else ""), tau))
        rows.append((key, m.sympy(law.tree), f"{law.source} as implemented: "
                     f"{textbook(law.meaning)}", tau))
        projector = _factor_of(law.tree, "tau_0")
        if projector is not None:
            rows.append(("null_space_projector", m.sympy(projector), "the dynamically "
                         f"consistent projector Nᵀ of {law.source}: J_p M⁻¹ Nᵀ = 0, so τ_0 "
                         "leaves the position task's acceleration alone", sp.Symbol("N^T")))
    return [Quantity(key, value, meaning, "", lhs) for key, value, meaning, lhs in rows] + conditions(m)


def conditions(m=None):
    """The transition conditions of Fig. 2 as :class:`~analyses.core.result.Quantity` objects
    (``condition_A_to_B`` ...), in the order A → B, A → C, B → C, B → A.

    >>> [str(q.value) for q in conditions()][-1]
    'Norm(r) < r_low'
    """
    from robocheck.analyses.core.result import Quantity
    from robocheck.analyses.exams.method import condition_sympy, method

    m = m or method()
    meaning = {("A", "B"): "switch from A to B: a mild collision",
               ("A", "C"): "switch from A to C: a severe collision",
               ("B", "C"): "switch from B to C: the collision becomes severe",
               ("B", "A"): "switch back from B to A" + (
                   " (below another threshold than the one that led to B: a hysteresis)"
                   if m.hysteresis() else "")}
    rules = m.in_force()
    rules.sort(key=lambda t: list(meaning).index((t.source, t.target))
               if (t.source, t.target) in meaning else len(meaning))
    return [Quantity(f"condition_{t.source}_to_{t.target}", condition_sympy(t.tree),
                     meaning.get((t.source, t.target), f"switch from {t.source} to {t.target}"),
                     "", sp.Symbol(f"{t.source} ⇒ {t.target}")) for t in rules]


def printed(what: str, m=None):
    """The official solution's printed form of one part of the method, as sympy, for a
    claim's ``exam`` evidence (the reports typeset it beside the statement): ``"residual"``
    (9) without p(0), ``"rdot"`` (10), ``"projector"`` (the factor of tau_0 in (12) as
    printed), a state's law (``"A"``, ``"B"`` as printed, ``"C"``), or a rule ``"A->C"``.

    >>> str(printed("C")), str(printed("A->C"))
    ('K_r*r + g', 'Norm(r) >= r_severe')
    """
    from robocheck.analyses.exams.method import condition_sympy, method

    m = m or method()
    if what == "residual":
        res, n = m.residual, m.symbols["r"][0][0]
        return mul(sp.MatrixSymbol(res.gain, n, n),
                   add(m.sympy(res.momentum), neg(TimeIntegral(m.sympy(res.integrand)))))
    if what == "rdot":
        return m.sympy(m.dynamics.tree)
    if what == "projector":
        law = m.laws["B"]
        return m.sympy(_factor_of(law.printed_tree or law.tree, "tau_0"), conform=True)
    if what in m.laws:
        law = m.laws[what]
        return m.sympy(law.printed_tree, conform=True) if law.printed_tree is not None \
            else m.sympy(law.tree)
    source, _, target = what.partition("->")
    rule = next(t for t in m.transitions if (t.source, t.target) == (source, target)
                and not t.accepted)
    return condition_sympy(rule.tree)


def _eq(law) -> str:
    """``eq11`` of a law printed as ``eq. (11)``."""
    digits = "".join(ch for ch in law.source if ch.isdigit())
    return f"eq{digits}" if digits else "law"


def _factor_of(tree, name: str):
    """What multiplies the symbol ``name`` in the sum ``tree`` (``P @ name``: P), or None."""
    from robocheck.analyses.grading import laws as L

    for term in tree.terms if isinstance(tree, L.Add) else (tree,):
        if isinstance(term, L.MatMul) and term.factors[-1] == L.Name(name) and len(term.factors) > 1:
            rest = term.factors[:-1]
            return rest[0] if len(rest) == 1 else L.MatMul(rest)
    return None


#: the id of :func:`state_diagram`'s figure
STATE_DIAGRAM = "state-diagram"


def state_diagram(thresholds=None):
    """The state diagram A/B/C with the switching conditions on its edges (the exam's
    Fig. 2), as a :class:`~analyses.core.result.Figure`.

    The laws and the conditions are the pack's (the sources of its laws, its rules in
    force); ``thresholds`` (``r_low, r_mild, r_severe`` in N m), when given, are named in
    the caption.
    """
    from matplotlib.patches import Circle, FancyArrowPatch

    from robocheck.analyses.core.result import Figure, pyplot
    from robocheck.analyses.exams.method import method

    import math

    m = method()
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(5.6, 3.2))
    radius = 0.95
    centres = {"A": (0.0, 0.0), "B": (4.4, 0.0), "C": (2.2, -2.9)}
    roles = {"A": "full task", "B": "position\ntask only", "C": "reaction"}
    names = {s: f"{roles[s]}\n{m.laws[s].source.replace('eq.', 'law')}" for s in centres}
    fill = {"A": "#ffffff", "B": "#d4e6f4", "C": "#f6d3c4"}  # as the episodes shade them
    for s, (x, y) in centres.items():
        ax.add_patch(Circle((x, y), radius, facecolor=fill[s], edgecolor="#333333", lw=1.2))
        # text of 10-15 pt: 11 px and more where a phone shows the figure 350 px wide
        ax.text(x, y + 0.45, s, ha="center", va="center", fontsize=15, weight="bold")
        ax.text(x, y - 0.2, names[s], ha="center", va="center", fontsize=10,
                linespacing=1.05)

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
        ax.text(*at, label, ha=ha, va="center", fontsize=11)

    # where each edge runs and its condition stands: (tilt, label position, alignment)
    place = {("A", "B"): (0.45, (2.2, 1.0), "center"), ("B", "A"): (0.45, (2.2, -0.95), "center"),
             ("A", "C"): (0.0, (0.7, -1.75), "right"), ("B", "C"): (0.0, (3.7, -1.75), "left")}
    for t in m.in_force():
        (xa, ya), (xb, yb) = centres[t.source], centres[t.target]
        # (a rule between other states than these: an edge tilted off the straight one, its
        # condition at its middle)
        middle = ((xa + xb) / 2, (ya + yb) / 2)
        tilt, at, ha = place.get((t.source, t.target), (0.3, middle, "center"))
        edge(t.source, t.target, _mathtext(t.label), tilt, at, ha=ha)
    ax.set_xlim(-1.6, 6.0)
    ax.set_ylim(-4.0, 1.45)
    ax.set_aspect("equal")
    ax.axis("off")
    caption = ("The states and the switching conditions on ‖r‖ of the official solution "
               "(the exam's Fig. 2)." + (" C is final: no condition leaves it." if m.final("C") else ""))
    if thresholds:
        caption += (" Thresholds of the built-in episodes: r_low = {:g}, r_mild = {:g}, "
                    "r_severe = {:g} N m.".format(*thresholds))
    from robocheck.analyses.arm6r.figures import mark_type

    out = Figure.from_matplotlib(fig, STATE_DIAGRAM, "State diagram A/B/C", caption)
    out.svg = mark_type(out.svg, 10.0)  # its smallest text: the laws in the circles
    return out


def _mathtext(label: str) -> str:
    """A condition as :func:`~.exams.method.condition_label` prints it (``r_mild <= ||r|| <
    r_severe``) in matplotlib's mathtext: the norm's bars, the signs, the thresholds'
    subscripts upright."""
    import re

    out = label.replace("||r||", r"\|r\|").replace("<=", r"\leq").replace(">=", r"\geq")
    return "$" + re.sub(r"\b([a-z])_([a-z]+)\b", r"\1_{\\mathrm{\2}}", out) + "$"


def typeset_method(result, diagram=None) -> list:
    """Put the method's formulas first among ``result``'s quantities and the state
    diagram (``diagram``, or drawn now) first among its figures (the one hook of
    :func:`..run`); the formulas put there (what the answer lists: :func:`answer_keys`)."""
    method_quantities = quantities()
    result.quantities = method_quantities + list(result.quantities)
    result.figures = [diagram or state_diagram()] + list(result.figures)
    return method_quantities
