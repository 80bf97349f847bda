"""Markdown: the report as plain text for a README, an issue or a terminal."""

from __future__ import annotations

import re

from robocheck.analyses.core.result import Result

from robocheck.reports.base import Exporter
from robocheck.reports.json_report import figure_path
from robocheck.reports.notation import latex
from robocheck.reports.quote import markdown_quote
from robocheck.reports.present import (cell_text, check_status, evidence_view, fmt_value,
                                      method_notes, official_form, prose, without_official)
from robocheck.reports.solution import check_outcome, question_texts, solution, verdict_box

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
    - tol: 10⁻⁹
    - runs:
      - seed: 1, holds: yes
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


def _quoted(questions) -> list[str]:
    """Questions quoted from the exam pack, escaped (reports.quote)."""
    out = []
    for q, context in questions:
        out += [f"> **Exercise {q.exercise}, question {md_escape(q.id)}**", ">"]
        for text in (*context, q.text):
            out += markdown_quote(text) + [">"]
        out[-1] = ""
    return out


def _answer(a, result) -> list[str]:
    """One answered question: the question, the answer typeset (and the figures that show
    it), the derivation, the check, the official statements and the verdict."""
    out = [f"## {md_escape(a.title)}", ""]
    if a.question is not None:
        out += _quoted([(a.question, a.context)])
    for q in a.quantities:
        lhs = f"{latex(q.lhs)} = " if q.lhs is not None else ""
        value = latex(q.value) if q.is_symbolic else md_escape(fmt_value(q.value))
        out += ["$$", lhs + value, "$$", ""]
    for f in a.figures:
        out += [f"![{md_escape(f.title)}]({figure_path(result, f.id)})", ""]
    out += [md_escape(prose(p)) + "\n" for p in a.derivation]
    if a.check is not None:
        out += [f"Independent check ({check_outcome(a.check)}): {md_escape(prose(a.check.statement))}", ""]
    for c in a.claims:
        printed = official_form(c.evidence)
        shown = _inline_math(printed) if printed is not None else md_escape(prose(c.statement))
        out += [f"- {md_escape(c.source)}, **{c.verdict.value}**: {shown}. {md_escape(prose(c.finding))}"]
    if a.claims:
        out.append("")
    if a.verdict:
        out += [f"**Verdict.** {md_escape(prose(a.verdict))}", ""]
    return out


class MarkdownExporter(Exporter):
    name = "md"
    extension = ".md"
    mime = "text/markdown"

    def render(self, result: Result) -> bytes:
        out = [f"# {md_escape(result.title)}", ""]
        if result.summary:
            out += [md_escape(result.summary), ""]
        box = verdict_box(result)
        out += [f"**Verdict** ({box.outcome}): " + " ".join(md_escape(prose(x)) for x in box.lines), ""]
        out += [f"- {md_escape(prose(f.label))}: {md_escape(prose(f.sentence))}" for f in box.findings]
        out += [""] if box.findings else []
        plan = solution(result)
        if plan.questions:
            out += _quoted([(q, ctx) for q, ctx in question_texts(plan.questions)])
        for a in plan.answers:
            out += _answer(a, result)
        out += ["## Appendix: the evidence", ""]
        out += ["### Parameters", ""]
        out += _table(["name", "value", "unit", "meaning", "source"],
                      [[p.name, fmt_value(p.value), p.unit, p.meaning, p.source]
                       for p in result.params])
        if result.quantities:
            out += ["### Quantities", ""]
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
            out += ["### Checks", ""]
            out += _table(["id", "status", "statement", "method"],
                          [[c.id, check_status(c), prose(c.statement), prose(methods[c.id])]
                           for c in result.checks])
            out += ["#### Evidence of the checks", ""]
            for c in result.checks:
                out += [f"- **{md_escape(c.id)}** ({check_status(c)})"]
                out += evidence_lines(c.evidence, 1) + [""]
        if result.claims:
            methods = method_notes(result.claims, lambda c: c.source)
            out += ["### Claims of the official solution", ""]
            out += _table(["source", "statement", "verdict", "finding"],
                          [[c.source, prose(c.statement), c.verdict.value, prose(c.finding)]
                           for c in result.claims])
            out += ["#### Evidence of the claims", ""]
            for c in result.claims:
                out += [f"- **{md_escape(c.source)}** ({md_escape(c.id)}): {c.verdict.value}"]
                printed = official_form(c.evidence)
                if printed is not None:
                    out += [f"  - as printed: {_inline_math(printed)}"]
                if methods[c.id]:
                    out += [f"  - method: {md_escape(prose(methods[c.id]))}"]
                out += evidence_lines(without_official(c.evidence), 1) + [""]
        for t in result.tables:
            out += [f"### {md_escape(t.title)}", ""]
            if t.caption:
                out += [md_escape(t.caption), ""]
            out += _table([prose(h) for _, h in t.columns],
                          [[cell_text(row.get(k)) for k, _ in t.columns] for row in t.rows])
        for f in result.figures:
            out += [f"### {md_escape(f.title)}", "",
                    f"![{md_escape(f.title)}]({figure_path(result, f.id)})", "",
                    md_escape(f.caption), ""]
        for s in result.sections:
            out += [f"### {md_escape(s.title)}", ""]
            for p in s.paragraphs:
                out += [md_escape(p), ""]
        return ("\n".join(out).rstrip() + "\n").encode("utf-8")
