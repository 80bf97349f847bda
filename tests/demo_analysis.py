"""A small analysis used to test the CLI and the reports in isolation.

Its one check compares a value computed two ways and can be made to fail
with ``-p fail=true``; its claim can be made false with ``-p claim_false=true``.
Text fields can carry hostile strings via ``-p label=...``.
"""

from robocheck.analyses.core.params import boolean, real, text

NAME = "demo"
SUMMARY = "test analysis: x^2 computed two ways"
PARAMS = (
    real("x", 3.0, "m", "a length", gt=0),
    real("y", lambda p: p["x"] / 2, "m", "half of x by default", ge=0, default_text="x/2"),
    boolean("fail", False, "make the check fail"),
    boolean("claim_false", False, "make the claim false"),
    text("label", "demo", "a free-text label shown in reports"),
)


def validate(params):
    from robocheck.analyses.core.errors import ParamError

    if params["y"] > params["x"]:
        raise ParamError("y", f"must be <= x ({params['x']:g}), got {params['y']:g}")


def run(params, ctx):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import sympy as sp

    from robocheck.analyses.core.result import Check, Claim, Figure, Quantity, Result, Section, Table, Verdict
    from robocheck.analyses.core.symbols import dq1, q2

    x = params["x"]
    square = x * x + (1.0 if params["fail"] else 0.0)
    ctx.progress("squaring", 1, 1)
    fig, ax = plt.subplots(figsize=(3, 2))
    ax.plot([0, 1, 2], [0, 1, 4])
    ax.set_title(params["label"])
    verdict = Verdict.DOES_NOT_HOLD if params["claim_false"] else Verdict.HOLDS
    return Result(
        analysis=NAME,
        title=f"Demo: {params['label']}",
        summary=f"label {params['label']}",
        params=params.records(),
        quantities=[Quantity("expr", sp.Matrix([dq1 ** 2 * q2, sp.sin(q2)]), "a matrix", "m"),
                    Quantity("square", square, "x squared", "m^2")],
        checks=[Check("square-two-ways", "x*x equals x**2", square == x ** 2, "arithmetic",
                      {"x": x, "residual": square - x ** 2, "label": params["label"]})],
        claims=[Claim("claim-1", "eq. (1)", f"the label is {params['label']}", verdict,
                      "inspection", {"label": params["label"]}, f"finding {params['label']}")],
        figures=[Figure.from_matplotlib(fig, "curve", f"Curve {params['label']}", "a parabola")],
        tables=[Table("t", "Table", [("a", "A"), ("b", "B")], [{"a": 1, "b": params["label"]}])],
        sections=[Section("s", "Story", [f"paragraph {params['label']}"])],
    )
