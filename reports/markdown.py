"""Markdown: the report as plain text for a README, an issue or a terminal."""

from __future__ import annotations

import re

from robocheck.analyses.core.result import Result

from robocheck.reports.base import Exporter
from robocheck.reports.json_report import figure_path
from robocheck.reports.notation import latex
from robocheck.reports.present import check_status, evidence_items, fmt_value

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


class MarkdownExporter(Exporter):
    name = "md"
    extension = ".md"
    mime = "text/markdown"

    def render(self, result: Result) -> bytes:
        out = [f"# {md_escape(result.title)}", ""]
        if result.summary:
            out += [md_escape(result.summary), ""]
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
                    out += ["$$", latex(q.value), "$$", "", "```", str(q.value), "```", ""]
                else:
                    out += ["```", fmt_value(q.value, max_items=50), "```", ""]
        if result.checks:
            out += ["## Checks", ""]
            out += _table(["id", "status", "statement", "method", "evidence"],
                          [[c.id, check_status(c), c.statement, c.method,
                            "; ".join(f"{k}: {v}" for k, v in evidence_items(c.evidence))]
                           for c in result.checks])
        if result.claims:
            out += ["## Claims of the official solution", ""]
            out += _table(["source", "statement", "verdict", "finding"],
                          [[c.source, c.statement, c.verdict.value, c.finding]
                           for c in result.claims])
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
