"""HTML: one self-contained file (inline CSS, MathML, inline SVG, no network)."""

from __future__ import annotations

import functools
from typing import Any

from markupsafe import Markup

from robocheck.analyses.core.result import SCHEMA_VERSION, Figure, Result

from robocheck.reports.base import Exporter, template_environment, tool_version
from robocheck.reports.notation import latex
from robocheck.reports.present import check_counts, check_status, evidence_items, fmt_value, verdict_counts


@functools.lru_cache(maxsize=1)
def _environment():
    return template_environment("html", autoescape=True)


def _css() -> str:
    from robocheck import templates

    return (templates.ROOT / "html" / "style.css").read_text(encoding="utf-8")


def mathml(expr, lhs=None, key: str = "") -> Markup:
    """Display MathML of a sympy expression, with dots over q.

    ``lhs`` is the left-hand side, a sympy object (``named("M", q)``),
    printed like the expression by our LaTeX printer over the notation table;
    without one, ``key`` (a quantity key of the code) is shown upright.  The
    LaTeX is converted by latex2mathml; it never contains user text.
    """
    import latex2mathml.converter

    body = latex(expr)
    if lhs is not None:
        body = f"{latex(lhs)} = {body}"
    elif key:
        body = rf"\mathrm{{{_latex_text(key)}}} = {body}"
    return Markup(latex2mathml.converter.convert(body, display="block"))


def _latex_text(key: str) -> str:
    return key.replace("_", r"\_")


def _svg(figure: Figure) -> Markup:
    svg = figure.svg
    if not svg.lstrip().startswith("<svg"):
        raise ValueError(f"figure {figure.id!r} does not hold SVG text")
    return Markup(svg)


def _quantity_views(result: Result) -> list[dict[str, Any]]:
    views = []
    for q in result.quantities:
        view = {"key": q.key, "meaning": q.meaning, "unit": q.unit}
        if q.is_symbolic:
            view.update(mathml=mathml(q.value, q.lhs, q.key),
                        expr=str(q.value))
        else:
            view.update(mathml=None, text=fmt_value(q.value, max_items=24))
        views.append(view)
    return views


def render_page(template: str, **context: Any) -> bytes:
    """Render an HTML template of ``templates/html`` with the shared helpers."""
    page = _environment().get_template(template).render(
        css=Markup(_css()), version=tool_version(), schema_version=SCHEMA_VERSION,
        evidence=evidence_items, value=fmt_value, status=check_status, svg=_svg,
        **context)
    return page.encode("utf-8")


class HtmlExporter(Exporter):
    name = "html"
    extension = ".html"
    mime = "text/html"

    def render(self, result: Result) -> bytes:
        return render_page("report.html.j2", r=result, quantities=_quantity_views(result),
                           checks_count=check_counts(result.checks),
                           claims_count=verdict_counts(result.claims))


def render_index(results: list[Result], files: dict[str, list[tuple[str, str]]]) -> bytes:
    """The index page of a report run: one row per analysis, links to its files.

    ``files`` maps an analysis name to (label, relative href) pairs.
    """
    entries = [{"analysis": r.analysis, "title": r.title, "status": r.status,
                "checks": check_counts(r.checks), "claims": verdict_counts(r.claims),
                "files": files.get(r.analysis, [])} for r in results]
    return render_page("index.html.j2", entries=entries)
