"""What changed between two runs: the JSON results of a baseline and of now.

:func:`load_results` reads a result JSON file, or a folder of them (``NAME.json``
as ``robocheck run`` writes them, or ``NAME/NAME.json``), bounded and checked:
a baseline is untrusted input, so its expressions are read by the analyses' safe
reader (:mod:`robocheck.analyses.exams.expressions`, never ``sympify``) and every
problem is one :class:`InputError` line.

:func:`diff_results` lists the changes, analysis by analysis:

* a symbolic quantity whose text changed is compared as mathematics
  (:func:`~robocheck.analyses.core.compare.equivalent` over the exam's
  domain): rewritten but equal is a change, a different function a
  **regression**, shown with ``new - old``;
* a numeric quantity, an episode metric or a parameter that moved beyond
  ``rtol`` (relative) and ``atol`` (absolute) is a change;
* a check that now fails (and did not before) is a regression, as is a
  claim whose verdict changed, and a check, claim, quantity or analysis
  that disappeared (it can no longer fail);
* an episode whose sequence of states changed is a change.

:func:`render_markdown` and :func:`render_json` show the list; untrusted
text is escaped and cut to :data:`MAX_SHOWN` characters.

>>> old = {"analysis": "a", "checks": [{"id": "c", "passed": True}]}
>>> new = {"analysis": "a", "checks": [{"id": "c", "passed": False}]}
>>> [(c.key, c.old, c.new, c.regression) for c in diff_results({"a": old}, {"a": new})]
[('c', 'pass', 'FAIL', True)]
"""

from __future__ import annotations

import json
import math
import os
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from robocheck.analyses.core.errors import InputError
from robocheck.analyses.core.result import Verdict

#: largest result file read, bytes (a full collision-episodes result is ~1 MB)
MAX_FILE = 64_000_000
#: result files read from one folder
MAX_FILES = 100
#: characters of an old or new value shown
MAX_SHOWN = 300
#: default tolerances for numbers
RTOL, ATOL = 1e-6, 1e-12

_STATUS = {True: "pass", False: "FAIL", None: "undecided"}
_VERDICTS = {v.value for v in Verdict}
_CONSTANTS = {"NaN": "nan", "Infinity": "inf", "-Infinity": "-inf"}
#: seconds for the proof that a rewritten expression is unchanged (a hard limit)
PROOF_BUDGET = 2.0


@dataclass
class Change:
    """One difference between the old and the new run."""

    analysis: str
    kind: str  # analysis, status, quantity, check, claim, episode, metric, param
    key: str
    old: Any
    new: Any
    note: str = ""
    regression: bool = False
    #: for a symbolic quantity that changed: ``new - old`` as sympy text
    difference: str = ""


# -- reading ------------------------------------------------------------------

def _read_json(path: Path, label: str) -> Any:
    """The JSON document of a result file (its bounds and encoding checked by
    :func:`~analyses.core.yamlsafe.read_text`, as every input file's)."""
    from robocheck.analyses.core.yamlsafe import read_text

    text = read_text(path, "result JSON", where=label, max_bytes=MAX_FILE)
    try:
        # NaN and Infinity (not JSON, but Python writes them) read as the schema's strings
        return json.loads(text, parse_constant=_CONSTANTS.__getitem__)
    except json.JSONDecodeError as exc:
        raise InputError(f"{label}:{exc.lineno}: malformed JSON: {exc.msg}") from None
    except ValueError:  # e.g. an integer of more digits than Python converts
        raise InputError(f"{label}: malformed JSON (a number out of range)") from None
    except RecursionError:
        raise InputError(f"{label}: JSON nested too deeply") from None


def _objects(doc: dict, field: str, ident: str, label: str) -> dict[str, dict]:
    """``doc[field]`` (a list of objects, each with a text ``ident``) keyed by it."""
    items = doc.get(field, [])
    if not isinstance(items, list):
        raise InputError(f"{label}: {field}: expected a list")
    out: dict[str, dict] = {}
    for i, item in enumerate(items):
        if not isinstance(item, dict) or not isinstance(item.get(ident), str):
            raise InputError(f"{label}: {field}[{i}]: expected an object with a text {ident!r}")
        out.setdefault(item[ident], item)
    return out


def check_document(doc: Any, label: str) -> dict:
    """``doc`` if it has the shape of a result document; else :class:`InputError`."""
    if not isinstance(doc, dict) or not isinstance(doc.get("analysis"), str) \
            or "schema_version" not in doc:
        raise InputError(f"{label}: not a robocheck result (no schema_version and analysis)")
    for i, c in _objects(doc, "checks", "id", label).items():
        if c.get("passed") not in (True, False, None):
            raise InputError(f"{label}: check {_shown(i, 60)}: passed must be true, false or null")
    for i, c in _objects(doc, "claims", "id", label).items():
        if c.get("verdict") not in _VERDICTS:
            raise InputError(f"{label}: claim {_shown(i, 60)}: unknown verdict")
    for k, q in _objects(doc, "quantities", "key", label).items():
        if "expr" in q and not isinstance(q["expr"], str):
            raise InputError(f"{label}: quantity {_shown(k, 60)}: expr must be text")
    _objects(doc, "params", "name", label)
    if not isinstance(doc.get("data", {}), dict):
        raise InputError(f"{label}: data: expected an object")
    return doc


def load_results(path: str | os.PathLike) -> dict[str, dict]:
    """The result documents at ``path`` (a JSON file or an output folder), by analysis."""
    path = Path(path)
    if path.is_dir():
        files = sorted(path.glob("*.json")) + sorted(
            p / f"{p.name}.json" for p in path.iterdir() if p.is_dir() and (p / f"{p.name}.json").is_file())
        if not files:
            raise InputError(f"{path}: no result JSON (NAME.json or NAME/NAME.json) in the folder")
        if len(files) > MAX_FILES:
            raise InputError(f"{path}: more than {MAX_FILES} result files")
    else:
        files = [path]
    out: dict[str, dict] = {}
    for f in files:
        doc = check_document(_read_json(f, str(f)), str(f))
        if doc["analysis"] in out:
            raise InputError(f"{f}: a second result of {_shown(doc['analysis'], 60)}")
        out[doc["analysis"]] = doc
    return out


# -- comparing ------------------------------------------------------------------

def _shown(value: Any, limit: int = MAX_SHOWN) -> str:
    text = value if isinstance(value, str) else json.dumps(value, ensure_ascii=False)
    text = " ".join(str(text).split())
    return text if len(text) <= limit else text[:limit - 1] + "…"


def _number(x: Any) -> float | None:
    if isinstance(x, bool):
        return None
    if isinstance(x, (int, float)):
        return float(x)
    if x in ("nan", "inf", "-inf"):
        return float(x)
    return None


def moved(old: Any, new: Any, rtol: float = RTOL, atol: float = ATOL) -> bool:
    """Whether plain data ``new`` departs from ``old`` beyond the tolerances.

    >>> moved([1.0, "inf", None], [1.0 + 1e-9, "inf", None]), moved({"a": 1}, {"a": 1.1})
    (False, True)
    """
    a, b = _number(old), _number(new)
    if a is not None and b is not None:
        if math.isnan(a) or math.isnan(b):
            return not (math.isnan(a) and math.isnan(b))
        return not math.isclose(a, b, rel_tol=rtol, abs_tol=atol)
    if isinstance(old, list) and isinstance(new, list):
        return len(old) != len(new) or any(moved(x, y, rtol, atol) for x, y in zip(old, new))
    if isinstance(old, dict) and isinstance(new, dict):
        return old.keys() != new.keys() or any(moved(old[k], new[k], rtol, atol) for k in old)
    return type(old) is not type(new) or old != new  # true is not 1


def compare_expressions(old: str, new: str) -> tuple[str, bool, str]:
    """(note, regression, new - old or "") for two expression texts that differ: the
    analyses' comparison (:func:`robocheck.analyses.exams.expressions.compare_expressions`),
    with ``new - old`` cut for showing.

    >>> compare_expressions("2*q2", "q2 + q2")
    ('rewritten, the same expression', False, '')
    >>> compare_expressions("m2*q2", "m2*q2**2")[1]
    True
    """
    from robocheck.analyses.exams.expressions import compare_expressions as compare

    note, regression, d = compare(old, new, PROOF_BUDGET)
    return (note.replace(d, _shown(d)) if d else note), regression, _shown(d) if d else ""


def _keyed(analysis, kind, old: dict, new: dict, regress_removed: bool):
    """Changes for keys present on one side only."""
    for k in sorted(old.keys() - new.keys()):
        yield Change(analysis, kind, k, "present", "removed",
                     "disappeared: it can no longer fail" if regress_removed else "", regress_removed)
    for k in sorted(new.keys() - old.keys()):
        yield Change(analysis, kind, k, "absent", "added")


def _checks(analysis, old, new) -> list[Change]:
    changes = []
    for c in _keyed(analysis, "check", old, new, True):
        if c.new == "added" and new[c.key].get("passed") is False:
            c.new, c.note, c.regression = "FAIL", "a new check that fails", True
        changes.append(c)
    for k in sorted(old.keys() & new.keys()):
        a, b = _STATUS[old[k].get("passed")], _STATUS[new[k].get("passed")]
        if a != b:
            changes.append(Change(analysis, "check", k, a, b, "started failing" if b == "FAIL" else "",
                                  regression=b == "FAIL"))
    return changes


def _claims(analysis, old, new) -> list[Change]:
    changes = list(_keyed(analysis, "claim", old, new, True))
    for k in sorted(old.keys() & new.keys()):
        a, b = old[k]["verdict"], new[k]["verdict"]
        if a != b:
            changes.append(Change(analysis, "claim", k, a, b, "verdict changed", True))
    return changes


def _quantities(analysis, old, new, rtol, atol) -> list[Change]:
    changes = list(_keyed(analysis, "quantity", old, new, True))
    for k in sorted(old.keys() & new.keys()):
        a, b = old[k], new[k]
        if "expr" in a and "expr" in b:
            if a["expr"] != b["expr"]:
                note, regression, d = compare_expressions(a["expr"], b["expr"])
                changes.append(Change(analysis, "quantity", k, a["expr"], b["expr"], note,
                                      regression, d))
        elif "expr" in a or "expr" in b:
            changes.append(Change(analysis, "quantity", k, a.get("expr", a.get("value")),
                                  b.get("expr", b.get("value")), "symbolic on one side only", True))
        elif moved(a.get("value"), b.get("value"), rtol, atol):
            changes.append(Change(analysis, "quantity", k, a.get("value"), b.get("value"),
                                  f"moved beyond rtol={rtol:g}"))
    return changes


def _episodes(analysis, old_doc, new_doc, rtol, atol) -> list[Change]:
    def by_name(doc):
        eps = doc.get("data", {}).get("episodes", [])
        return {e["name"]: e for e in eps if isinstance(e, dict) and isinstance(e.get("name"), str)} \
            if isinstance(eps, list) else {}

    old, new = by_name(old_doc), by_name(new_doc)
    changes = list(_keyed(analysis, "episode", old, new, False))
    for name in sorted(old.keys() & new.keys()):
        a, b = old[name], new[name]
        if a.get("states") != b.get("states"):
            changes.append(Change(analysis, "episode", f"{name} states", a.get("states"),
                                  b.get("states"), "sequence of states changed"))
        ma, mb = a.get("metrics"), b.get("metrics")
        ma, mb = (ma if isinstance(ma, dict) else {}), (mb if isinstance(mb, dict) else {})
        for key in sorted(ma.keys() | mb.keys()):
            if moved(ma.get(key), mb.get(key), rtol, atol):
                changes.append(Change(analysis, "metric", f"{name}.{key}", ma.get(key),
                                      mb.get(key), f"moved beyond rtol={rtol:g}"))
    return changes


def _params(analysis, old, new, rtol, atol) -> list[Change]:
    return [Change(analysis, "param", k, old[k].get("value"), new[k].get("value"),
                   "the runs had different inputs")
            for k in sorted(old.keys() & new.keys())
            if moved(old[k].get("value"), new[k].get("value"), rtol, atol)]


def diff_results(old: dict[str, dict], new: dict[str, dict], rtol: float = RTOL,
                 atol: float = ATOL) -> list[Change]:
    """Every change from ``old`` to ``new`` (documents by analysis, as loaded)."""
    changes = list(_keyed("", "analysis", old, new, True))
    for name in sorted(old.keys() & new.keys()):
        a, b = old[name], new[name]
        if a.get("status") != b.get("status"):
            changes.append(Change(name, "status", "status", a.get("status"), b.get("status")))
        changes += _params(name, _objects(a, "params", "name", ""), _objects(b, "params", "name", ""),
                           rtol, atol)
        changes += _quantities(name, _objects(a, "quantities", "key", ""),
                               _objects(b, "quantities", "key", ""), rtol, atol)
        changes += _checks(name, _objects(a, "checks", "id", ""), _objects(b, "checks", "id", ""))
        changes += _claims(name, _objects(a, "claims", "id", ""), _objects(b, "claims", "id", ""))
        changes += _episodes(name, a, b, rtol, atol)
    return changes


# -- showing ----------------------------------------------------------------

def headline(changes: list[Change]) -> str:
    """``"2 regressions, 3 other changes"``."""
    n = sum(c.regression for c in changes)
    rest = len(changes) - n
    return (f"{n} regression{'' if n == 1 else 's'}, "
            f"{rest} other change{'' if rest == 1 else 's'}")


def render_markdown(changes: list[Change], old_label: str, new_label: str, rtol: float) -> str:
    """The changes as Markdown: a headline, then a table per analysis."""
    from robocheck.reports.markdown import md_escape

    out = [f"# robocheck diff: {headline(changes)}", "",
           f"old: {md_escape(old_label)}; new: {md_escape(new_label)}; rtol {rtol:g}", ""]
    if not changes:
        return "\n".join(out + ["No change.", ""])
    for analysis in sorted({c.analysis for c in changes}):
        out += [f"## {md_escape(analysis or 'analyses')}", "",
                "| | what | old | new | note |", "|---|---|---|---|---|"]
        for c in (c for c in changes if c.analysis == analysis):
            cells = [md_escape(c.kind), md_escape(c.key), _code(c.old), _code(c.new), md_escape(c.note)]
            out.append(f"| {'**regression**' if c.regression else 'change'} | "
                       + " | ".join(cells) + " |")
        out.append("")
    return "\n".join(out)


def _code(value: Any) -> str:
    """A value as an inline code span that cannot break out of its table cell.

    >>> print(_code("a|b`c"))
    `a\\|b'c`
    """
    text = _shown(value).replace("`", "'").replace("|", "\\|")
    return f"`{text}`"


def render_json(changes: list[Change], old_label: str, new_label: str, rtol: float) -> str:
    """The changes as JSON: ``{old, new, rtol, regressions, changes: [...]}``."""
    doc = {"old": old_label, "new": new_label, "rtol": rtol,
           "regressions": sum(c.regression for c in changes),
           "changes": [{**asdict(c), "old": _json_value(c.old), "new": _json_value(c.new)}
                       for c in changes]}
    return json.dumps(doc, indent=2, ensure_ascii=False) + "\n"


def _json_value(value: Any) -> Any:
    return _shown(value, 4 * MAX_SHOWN) if isinstance(value, str) else value
