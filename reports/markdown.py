"""Markdown: the report as plain text for a README, an issue or a terminal."""

from __future__ import annotations

import re

from robocheck.analyses.core.result import Result

from robocheck.reports.base import Exporter
from robocheck.reports.json_report import figure_path
from robocheck.reports.notation import latex
from robocheck.reports.quote import markdown_quote
from robocheck.reports.present import (check_status, evidence_view, fmt_value, method_notes,
                                      official_form, prose, without_official)

_MD_SPECIAL = re.compile(r"([\\`*_{}\[\]()#+!|~>-])")


def md_escape(text: str) -> str:
    """Escape text so Markdown shows it literally (also in table cells).

    >>> md_escape("a|b <script> *x*")
    'a\\\\|b &lt;script&gt; \\\\*x\\\\*'
    """
    text = str(text).replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
    text = _MD_SPECIAL.sub(r"\\\1", text)
    return " ".join(text.split())  # no newline may break a table row


def _table(headings: list[str], rows: list[list[str]]) -> list[str]:
    lines = ["| " + " | ".join(md_escape(h) for h in headings) + " |",
             "|" + "---|" * len(headings)]
    lines += ["| " + " | ".join(md_escape(c) for c in row) + " |" for row in rows]
    return lines + [""]


def _inline_math(expr) -> str:
    """A sympy object as inline LaTeX maths (``$...$``), on one line."""
    return "$" + " ".join(latex(expr).replace("$", r"\$").split()) + "$"


def evidence_lines(evidence: dict, depth: int = 0) -> list[str]:
    """Evidence as nested Markdown bullets, from the one evidence model of every format
    (:func:`~reports.present.evidence_view`): maths as inline LaTeX, numbers with a
    few significant digits, nested records as sub-bullets, lists of records as one
    bullet per row (the JSON keeps every digit).

    >>> from robocheck.analyses.core.symbols import m2, q2
    >>> print("\\n".join(evidence_lines({"residual": m2*q2**2, "tol": 1e-9,
    ...                                  "runs": [{"seed": 1, "holds": True}]})))
    - residual: $m_{2} q_{2}^{2}$
    - tol: 1e\\-09
    - runs:
      - seed: 1, holds: true
    """
    return _item_lines(evidence_view(evidence), depth)


def _item_lines(items, depth: int) -> list[str]:
    pad = "  " * depth
    out = []
    for it in items:
        key = md_escape(it.key)
        if it.kind == "math":
            out.append(f"{pad}- {key}: {_inline_math(it.value)}")
        elif it.kind == "maths":
            out.append(f"{pad}- {key}: " + ", ".join(_inline_math(v) for v in it.value))
        elif it.kind == "record":
            out.append(f"{pad}- {key}:")
            out += _item_lines(it.value, depth + 1)
        elif it.kind == "rows":
            out.append(f"{pad}- {key}:")
            out += [f"{pad}  - " + ", ".join(f"{md_escape(c)}: {md_escape(v)}"
                                             for c, v in zip(it.value.columns, row))
                    for row in it.value.cells]
        else:
            out.append(f"{pad}- {key}: {md_escape(it.value)}")
    return out


class MarkdownExporter(Exporter):
    name = "md"
    extension = ".md"
    mime = "text/markdown"

    def render(self, result: Result) -> bytes:
        out = [f"# {md_escape(result.title)}", ""]
        if result.summary:
            out += [md_escape(result.summary), ""]
        shown: set[str] = set()  # a statement shared by several questions: quoted once
        for q in result.questions:  # quoted from the exam pack, escaped (reports.quote)
            out += [f"> **Exercise {q.exercise}, question {md_escape(q.id)}**", ">"]
            for text in (*(c for c in q.context if c not in shown), q.text):
                out += markdown_quote(text) + [">"]
            shown.update(q.context)
            out[-1] = ""
        failed = len(result.failed_checks)
        out += [f"Status: **{result.status}** ({len(result.checks)} checks, {failed} failed; "
                f"{len(result.claims)} claims of the official solution, "
                f"{len(result.failed_claims)} do not hold)", ""]
        out += ["## Parameters", ""]
        out += _table(["name", "value", "unit", "meaning", "source"],
                      [[p.name, fmt_value(p.value), p.unit, p.meaning, p.source]
                       for p in result.params])
        if result.quantities:
            out += ["## Quantities", ""]
            for q in result.quantities:
                out.append(f"**{md_escape(q.key)}**: {md_escape(q.meaning)}"
                           + (f" \\[{md_escape(q.unit)}\\]" if q.unit else ""))
                out.append("")
                if q.is_symbolic:
                    out += ["$$", latex(q.value), "$$", "", "```", q.text, "```", ""]
                else:
                    out += ["```", fmt_value(q.value, max_items=50), "```", ""]
        if result.checks:
            methods = method_notes(result.checks, lambda c: c.id)
            out += ["## Checks", ""]
            out += _table(["id", "status", "statement", "method"],
                          [[c.id, check_status(c), prose(c.statement), prose(methods[c.id])]
                           for c in result.checks])
            out += ["### Evidence of the checks", ""]
            for c in result.checks:
                out += [f"- **{md_escape(c.id)}** ({check_status(c)})"]
                out += evidence_lines(c.evidence, 1) + [""]
        if result.claims:
            methods = method_notes(result.claims, lambda c: c.source)
            out += ["## Claims of the official solution", ""]
            out += _table(["source", "statement", "verdict", "finding"],
                          [[c.source, prose(c.statement), c.verdict.value, prose(c.finding)]
                           for c in result.claims])
            out += ["### Evidence of the claims", ""]
            for c in result.claims:
                out += [f"- **{md_escape(c.source)}** ({md_escape(c.id)}): {c.verdict.value}"]
                printed = official_form(c.evidence)
                if printed is not None:
                    out += [f"  - as printed: {_inline_math(printed)}"]
                if methods[c.id]:
                    out += [f"  - method: {md_escape(prose(methods[c.id]))}"]
                out += evidence_lines(without_official(c.evidence), 1) + [""]
        for t in result.tables:
            out += [f"## {md_escape(t.title)}", ""]
            if t.caption:
                out += [md_escape(t.caption), ""]
            out += _table([h for _, h in t.columns],
                          [[fmt_value(row.get(k)) for k, _ in t.columns] for row in t.rows])
        for f in result.figures:
            out += [f"## {md_escape(f.title)}", "",
                    f"![{md_escape(f.title)}]({figure_path(result, f.id)})", "",
                    md_escape(f.caption), ""]
        for s in result.sections:
            out += [f"## {md_escape(s.title)}", ""]
            for p in s.paragraphs:
                out += [md_escape(p), ""]
        return ("\n".join(out).rstrip() + "\n").encode("utf-8")
