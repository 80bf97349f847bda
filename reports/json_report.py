"""JSON: the machine form of a Result (schema documented in the README)."""

from __future__ import annotations

import json
from typing import Any

from robocheck.analyses.core.result import SCHEMA_VERSION, Result, plain

from robocheck.reports.base import Exporter
from robocheck.reports.present import check_counts, check_status, verdict_counts


def figure_path(result: Result, figure_id: str) -> str:
    """Where the writer puts a figure's SVG, relative to the output folder."""
    return f"{result.analysis}/figures/{figure_id}.svg"


def result_document(result: Result) -> dict[str, Any]:
    """The Result as plain data: the JSON schema, version ``SCHEMA_VERSION``."""
    from robocheck.reports.notation import latex

    quantities = []
    for q in result.quantities:
        entry: dict[str, Any] = {"key": q.key, "meaning": q.meaning, "unit": q.unit}
        if q.is_symbolic:
            entry["expr"] = q.text
            entry["latex"] = latex(q.value)
        else:
            entry["value"] = plain(q.value)
        quantities.append(entry)
    return {
        "schema_version": SCHEMA_VERSION,
        "analysis": result.analysis,
        "title": result.title,
        "summary": result.summary,
        "questions": [{"id": q.id, "exercise": q.exercise, "context": list(q.context),
                       "text": q.text} for q in result.questions],
        "status": result.status,
        "counts": {"checks": check_counts(result.checks),
                   "claims": verdict_counts(result.claims)},
        "params": [{"name": p.name, "value": plain(p.value), "unit": p.unit,
                    "meaning": p.meaning, "source": p.source} for p in result.params],
        "quantities": quantities,
        "checks": [{"id": c.id, "statement": c.statement, "passed": plain(c.passed),
                    "status": check_status(c), "kind": c.kind, "method": c.method,
                    "evidence": plain(c.evidence)} for c in result.checks],
        "claims": [{"id": c.id, "source": c.source, "statement": c.statement,
                    "verdict": c.verdict.value, "method": c.method, "finding": c.finding,
                    "evidence": plain(c.evidence)} for c in result.claims],
        "answers": [{"question": a.question, "answer": list(a.answer),
                     "derivation": list(a.derivation), "check": a.check, "claims": list(a.claims),
                     "verdict": a.verdict, "figures": list(a.figures)} for a in result.answers],
        "tables": [{"id": t.id, "title": t.title, "caption": t.caption,
                    "columns": [{"key": k, "heading": h} for k, h in t.columns],
                    "rows": plain(t.rows), "appendix": t.appendix} for t in result.tables],
        "figures": [{"id": f.id, "title": f.title, "caption": f.caption,
                     "file": figure_path(result, f.id), "appendix": f.appendix}
                    for f in result.figures],
        "sections": [{"id": s.id, "title": s.title, "paragraphs": list(s.paragraphs),
                      "appendix": s.appendix} for s in result.sections],
        "data": plain(result.data),
        "attachments": [{"name": a.name, "media_type": a.media_type}
                        for a in result.attachments],
    }


def dumps(document: Any) -> str:
    """Canonical JSON text: stable key order, two-space indent, final newline."""
    return json.dumps(document, indent=2, ensure_ascii=False, allow_nan=False) + "\n"


class JsonExporter(Exporter):
    name = "json"
    extension = ".json"
    mime = "application/json"

    def render(self, result: Result) -> bytes:
        return dumps(result_document(result)).encode("utf-8")
