"""The files of a graded batch: class CSV, JSON, HTML pages, Gradescope results.

Everything renders from the batch's plain JSON document (the schema of
``robocheck grade``: ``{"submissions": [{"file", "student", "status",
"error", "score", "max_score", "entries": [{"key", "verdict", "score",
"max_score", "method", "feedback"}]}], ...}``), so every format says the
same thing and a renderer never judges.  Student names, file names and
feedback are untrusted text: HTML autoescapes them, the CSV neutralises
spreadsheet formulas, and file names on disk are made from the submission's
position and a sanitised stem, never from the student's name.

>>> doc = {"submissions": [{"file": "a.yaml", "student": "=HYPERLINK(1)", "status": "graded",
...        "error": "", "score": 1.0, "max_score": 2.0,
...        "entries": [{"key": "M", "verdict": "correct", "score": 1.0, "max_score": 1.0,
...                     "method": "structural", "feedback": "right"}]}]}
>>> print(grade_csv(doc).decode().splitlines()[1])
a.yaml,'=HYPERLINK(1),graded,1,1,2,
"""

from __future__ import annotations

import csv
import io
import json
import re
from typing import Any, Mapping, Sequence

from robocheck.reports.present import fmt_number

#: formats of ``robocheck grade --format``, in the order they are written
GRADE_FORMATS = ("csv", "json", "html", "gradescope")
#: characters that make a spreadsheet read a cell as a formula
_FORMULA_START = ("=", "+", "-", "@", "\t", "\r")
#: verdicts in the order the summary lists them
VERDICTS = ("correct", "incorrect", "invalid", "undecided", "missing")


def parse_grade_formats(text: str) -> list[str]:
    """``"csv,html"`` -> ``["csv", "html"]``, validated, duplicates dropped.

    >>> parse_grade_formats("json, csv,json")
    ['json', 'csv']
    """
    from robocheck.reports.base import parse_formats

    return parse_formats(text, GRADE_FORMATS, "grade format")


def spreadsheet_safe(text: Any) -> str:
    """A CSV cell that no spreadsheet reads as a formula (a leading ``'`` where needed).

    >>> spreadsheet_safe("=1+1"), spreadsheet_safe("@SUM(A1)"), spreadsheet_safe("Ada")
    ("'=1+1", "'@SUM(A1)", 'Ada')
    """
    s = "" if text is None else str(text)
    return "'" + s if s.startswith(_FORMULA_START) else s


def _number(x: Any) -> str:
    return "" if x is None else fmt_number(x)


def keys_of(doc: Mapping[str, Any]) -> list[str]:
    """The answer keys of the batch, in first-seen order."""
    keys: list[str] = []
    for sub in doc["submissions"]:
        for e in sub.get("entries", []):
            if e["key"] not in keys:
                keys.append(e["key"])
    return keys


def grade_csv(doc: Mapping[str, Any]) -> bytes:
    """The class sheet: one row per submission, a column per key, the total."""
    keys = keys_of(doc)
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["file", "student", "status", *keys, "score", "max_score", "error"])
    for sub in doc["submissions"]:
        by_key = {e["key"]: e for e in sub.get("entries", [])}
        w.writerow([spreadsheet_safe(sub["file"]), spreadsheet_safe(sub["student"]),
                    sub["status"], *(_number(by_key[k]["score"]) if k in by_key else "" for k in keys),
                    _number(sub.get("score")), _number(sub.get("max_score")),
                    spreadsheet_safe(sub.get("error") or "")])
    return buf.getvalue().encode("utf-8")


def grade_json(doc: Mapping[str, Any]) -> bytes:
    """The batch as JSON, keys sorted so the same batch gives the same bytes."""
    return (json.dumps(doc, indent=1, sort_keys=True, ensure_ascii=False) + "\n").encode("utf-8")


def gradescope_results(sub: Mapping[str, Any]) -> bytes:
    """Gradescope's ``results.json`` of one submission: score and one test per key."""
    tests = [{"name": e["key"], "score": e["score"], "max_score": e["max_score"],
              "output": f"{e['verdict']}: {e['feedback']}".strip()} for e in sub.get("entries", [])]
    out = {"score": sub.get("score") or 0.0, "tests": tests}
    if sub["status"] != "graded":
        out["output"] = f"the submission could not be read: {sub.get('error', '')}"
    return (json.dumps(out, indent=1, sort_keys=True, ensure_ascii=False) + "\n").encode("utf-8")


def page_names(doc: Mapping[str, Any]) -> list[str]:
    """One stable, safe file stem per submission: ``001-ada-example``.

    >>> page_names({"submissions": [{"file": "../x/Ada <b>.yaml"}, {"file": "b.yaml"}]})
    ['001-ada-b', '002-b']
    """
    names = []
    for i, sub in enumerate(doc["submissions"], start=1):
        stem = re.sub(r"\.ya?ml$", "", str(sub["file"]).replace("\\", "/").rsplit("/", 1)[-1])
        stem = re.sub(r"[^a-z0-9]+", "-", stem.lower()).strip("-")[:40] or "submission"
        names.append(f"{i:03d}-{stem}")
    return names


def class_summary(doc: Mapping[str, Any]) -> dict[str, Any]:
    """What the summary page shows: the batch's own summary, plus verdict counts per key.

    Success rates, the histogram and the frequent errors are the batch's
    (``doc["summary"]``, computed once where the grading is); only the
    verdicts per question are tallied here, for the table.
    """
    summary = doc.get("summary", {})
    graded = [s for s in doc["submissions"] if s["status"] == "graded"]
    rates = summary.get("success_rates", {})
    per_key = []
    for key in keys_of(doc):
        counts = {v: 0 for v in VERDICTS}
        for s in graded:
            for e in s["entries"]:
                if e["key"] == key:
                    counts[e["verdict"]] = counts.get(e["verdict"], 0) + 1
        per_key.append({"key": key, "counts": counts, "rate": rates.get(key)})
    hist = summary.get("histogram", {"edges": [], "counts": []})
    return {"graded": len(graded), "unreadable": len(doc["submissions"]) - len(graded),
            "mean": summary.get("mean_score"), "max_score": summary.get("max_score"),
            "per_key": per_key, "histogram": list(hist.get("counts", [])),
            "edges": list(hist.get("edges", [])),
            "frequent_errors": list(summary.get("frequent_errors", [])),
            "undecided": list(summary.get("undecided", []))}


def render_grade_files(doc: Mapping[str, Any], formats: Sequence[str]) -> dict[str, bytes]:
    """Every output file of a graded batch as ``relative path -> bytes``."""
    files: dict[str, bytes] = {}
    names = page_names(doc)
    if "csv" in formats:
        files["grades.csv"] = grade_csv(doc)
    if "json" in formats:
        files["grades.json"] = grade_json(doc)
    if "gradescope" in formats:
        for name, sub in zip(names, doc["submissions"]):
            files[f"gradescope/{name}/results.json"] = gradescope_results(sub)
    if "html" in formats:
        from robocheck.reports.html import render_page

        summary = class_summary(doc)
        files["index.html"] = render_page("grades.html.j2", doc=doc, names=names, summary=summary,
                                          peak=max(summary["histogram"], default=0) or 1)
        for name, sub in zip(names, doc["submissions"]):
            files[f"students/{name}.html"] = render_page("student.html.j2", sub=sub)
    return files
