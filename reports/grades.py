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
a.yaml,'=HYPERLINK(1),graded,1,1,2,,

Nothing is scored 0 in silence: every answer that could not be read
(``unreadable``) or not judged (``undecided``) is on one review list
(:func:`review_items`), shown in every format -- the CSV's ``review`` column,
the JSON's ``summary.review``, a banner on the class page and on the student's
page, a section of the class PDF and a note on the student's, and in the
Gradescope results as hidden-until-published tests tagged ``needs-review``.
The ``detail`` of a failure inside the tool (an exception) is the teacher's: it
is in the JSON only, never on a student's page.
"""

from __future__ import annotations

import csv
import functools
import io
import json
import re
from typing import Any, Mapping, Sequence

from robocheck.reports.present import fmt_number

#: formats of ``robocheck grade --format``, in the order they are written
GRADE_FORMATS = ("csv", "json", "html", "pdf", "gradescope")
#: characters that make a spreadsheet read a cell as a formula
_FORMULA_START = ("=", "+", "-", "@", "\t", "\r")
#: verdicts in the order the summary lists them
VERDICTS = ("correct", "incorrect", "unreadable", "undecided", "missing")
#: the verdicts that put an answer on the teacher's review list
REVIEW_VERDICTS = ("unreadable", "undecided")
#: Gradescope: a test the teacher must review is shown once the grades are published
REVIEW_VISIBILITY = "after_published"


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


def review_items(doc: Mapping[str, Any]) -> list[dict[str, Any]]:
    """The answers listed for the teacher's review: the batch's own list
    (``summary.review``), or, for a document without one, read off the entries.

    Each ``{"file", "student", "key", "verdict", "reason", "answer", "answer_format",
    "score", "max_score"}`` (and ``"detail"`` when the tool failed: the teacher's).

    >>> doc = {"submissions": [{"file": "a.yaml", "student": "A", "status": "graded",
    ...        "entries": [{"key": "M", "verdict": "unreadable", "score": 0.5, "max_score": 2.0,
    ...                     "feedback": "the answer could not be read: x", "answer": "x"}]}]}
    >>> [(r["key"], r["verdict"], r["score"]) for r in review_items(doc)]
    [('M', 'unreadable', 0.5)]
    """
    summary = doc.get("summary") or {}
    if "review" in summary:
        return list(summary["review"])
    return [{"file": sub["file"], "student": sub.get("student", ""), "key": e["key"],
             "verdict": e["verdict"], "reason": e.get("feedback", ""), "answer": e.get("answer"),
             "answer_format": e.get("answer_format", "text"), "score": e.get("score"),
             "max_score": e.get("max_score")}
            for sub in doc["submissions"] if sub.get("status") == "graded"
            for e in sub.get("entries", []) if e["verdict"] in REVIEW_VERDICTS]


def skipped_items(doc: Mapping[str, Any]) -> list[dict[str, str]]:
    """The folder entries that were not files (a FIFO, a link to a device), listed, not read."""
    return list((doc.get("summary") or {}).get("skipped", []))


def _review_cell(sub: Mapping[str, Any]) -> str:
    """``M: unreadable; tau_B: undecided``: the submission's answers on the review list."""
    return "; ".join(f"{e['key']}: {e['verdict']}" for e in sub.get("entries", [])
                     if e["verdict"] in REVIEW_VERDICTS)


def grade_csv(doc: Mapping[str, Any]) -> bytes:
    """The class sheet: one row per submission, a column per key, the total, the reason a
    file is unreadable, and ``review``: the answers the teacher must look at.  A folder
    entry that is not a file is a row of status ``skipped`` with the reason."""
    keys = keys_of(doc)
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["file", "student", "status", *keys, "score", "max_score", "error", "review"])
    for sub in doc["submissions"]:
        by_key = {e["key"]: e for e in sub.get("entries", [])}
        w.writerow([spreadsheet_safe(sub["file"]), spreadsheet_safe(sub["student"]),
                    sub["status"], *(_number(by_key[k]["score"]) if k in by_key else "" for k in keys),
                    _number(sub.get("score")), _number(sub.get("max_score")),
                    spreadsheet_safe(sub.get("error") or ""), spreadsheet_safe(_review_cell(sub))])
    for item in skipped_items(doc):
        w.writerow([spreadsheet_safe(item["file"]), "", "skipped", *([""] * len(keys)), "", "",
                    spreadsheet_safe(item["reason"]), ""])
    return buf.getvalue().encode("utf-8")


def grade_json(doc: Mapping[str, Any]) -> bytes:
    """The batch as JSON, keys sorted so the same batch gives the same bytes."""
    return (json.dumps(doc, indent=1, sort_keys=True, ensure_ascii=False) + "\n").encode("utf-8")


def gradescope_results(sub: Mapping[str, Any]) -> bytes:
    """Gradescope's ``results.json`` of one submission: score and one test per key.

    An answer on the review list (unreadable, undecided) is a test tagged
    ``needs-review``, shown to the student only once the grades are published
    (``visibility: after_published``), so the teacher can look at it first; the
    submission's ``output`` says which, and ``extra_data.review`` lists them.
    """
    tests, review = [], []
    for e in sub.get("entries", []):
        test = {"name": e["key"], "score": e["score"], "max_score": e["max_score"],
                "output": f"{e['verdict']}: {e['feedback']}".strip()}
        if e["verdict"] in REVIEW_VERDICTS:
            test.update(visibility=REVIEW_VISIBILITY, tags=["needs-review"])
            if "teacher's review" not in test["output"]:
                test["output"] += " (listed for the teacher's review)"
            review.append({"key": e["key"], "verdict": e["verdict"]})
        tests.append(test)
    out = {"score": sub.get("score") or 0.0, "tests": tests}
    if sub["status"] != "graded":
        out["output"] = f"the submission could not be read: {sub.get('error', '')}"
    elif review:
        out["output"] = (f"{len(review)} answer{'' if len(review) == 1 else 's'} listed for the "
                         f"teacher's review: {', '.join(r['key'] for r in review)}")
        out["extra_data"] = {"review": review}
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


def student_review(sub: Mapping[str, Any]) -> list[dict[str, Any]]:
    """What a student's page says is under review: key, verdict, points -- and no reason or
    detail beyond the entry's own feedback (the tool's failures are the teacher's)."""
    return [{"key": e["key"], "verdict": e["verdict"], "score": e["score"],
             "max_score": e["max_score"]}
            for e in sub.get("entries", []) if e["verdict"] in REVIEW_VERDICTS]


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
            "undecided": list(summary.get("undecided", [])),
            "review": review_items(doc), "skipped": skipped_items(doc)}


# -- answers typeset as math ----------------------------------------------------------

#: Exercise 2 names the name grammar of reports.notation does not give: (LaTeX, Typst)
_LAW_DISPLAY = {
    "Jdot": (r"\dot{J}", "dot(J)"),
    "Jdot_p": (r"\dot{J}_{p}", "dot(J)_p"),
    "dx_d": (r"\dot{x}_{d}", "dot(x)_d"),
    "ddx_d": (r"\ddot{x}_{d}", "dot.double(x)_d"),
    "K_Pp": (r"K_{Pp}", "K_(P p)"),
    "K_Dp": (r"K_{Dp}", "K_(D p)"),
    "norm_r": (r"\left\| r \right\|", "norm(r)"),
}
_SUM, _PRODUCT, _UNARY, _SCRIPT, _ATOM = range(5)
#: a law longer than this many characters (answer or reference) is laid out full width
WIDE_LAW = 40


class TreeMath:
    """Exercise 2 law and condition trees as LaTeX or Typst math, terms in the order written.

    The trees (the answers' law and condition syntax, which the exam pack's method is
    declared in too) hold only whitelisted names and numbers, so the output holds no
    submitted text.  (The tests print submitted answers: tests/test_grades_math.py.)

    >>> from robocheck.analyses.exams.method import method
    >>> m = method()
    >>> print(TreeMath("latex")(m.laws["C"].tree))
    g + K_{r} r
    >>> print(TreeMath("typst")(m.definitions["Lambda"].tree))
    (J_p M^(-1) J_p^T)^(-1)
    >>> print(TreeMath("typst")(m.transitions[1].tree))
    r_"mild" <= norm(r) < r_"severe"
    >>> print(TreeMath("latex")(m.transitions[1].tree))
    r_{\\mathrm{mild}} \\le \\left\\| r \\right\\| < r_{\\mathrm{severe}}
    """

    _COMPARE = {"latex": {"<": "<", "<=": r"\le", ">": ">", ">=": r"\ge"},
                "typst": {"<": "<", "<=": "<=", ">": ">", ">=": ">="}}

    def __init__(self, target: str):
        if target not in self._COMPARE:
            raise ValueError(f"target must be latex or typst, got {target!r}")
        self.target = target
        self.latex = target == "latex"

    def __call__(self, tree) -> str:
        return self._tree(tree)[0]

    def name(self, name: str) -> str:
        if name in _LAW_DISPLAY:
            return _LAW_DISPLAY[name][0 if self.latex else 1]
        if self.latex:
            from robocheck.reports.notation import latex_name

            return latex_name(name)
        return _typst_printer().name(name)

    def _paren(self, text: str) -> str:
        return rf"\left({text}\right)" if self.latex else f"({text})"

    def _wrap(self, tree, least: int) -> str:
        text, level = self._tree(tree)
        return text if level >= least else self._paren(text)

    def _fraction(self, f) -> tuple[str, int]:
        p, q = abs(f.numerator), f.denominator
        body = str(p) if q == 1 else (rf"\frac{{{p}}}{{{q}}}" if self.latex else f"frac({p}, {q})")
        return (f"-{body}", _UNARY) if f < 0 else (body, _ATOM)

    def _script(self, tree, script: str) -> tuple[str, int]:
        base = self._wrap(tree, _ATOM)
        return (f"{base}^{{{script}}}" if self.latex else f"{base}^({script})" if len(script) > 1
                else f"{base}^{script}"), _SCRIPT

    def _tree(self, tree) -> tuple[str, int]:
        method = getattr(self, "_" + type(tree).__name__, None)
        if method is None:
            raise TypeError(f"not a law or condition tree: {type(tree).__name__}")
        return method(tree)

    # laws
    def _Name(self, t):
        return self.name(t.name), _ATOM

    def _Transpose(self, t):
        return self._script(t.arg, "T")

    def _Inv(self, t):
        return self._script(t.arg, "-1")

    def _negated(self, tree) -> tuple[str, int]:
        text, level = self._tree(tree)
        return "-" + (self._paren(text) if level < _PRODUCT or text.startswith("-") else text), _UNARY

    def _Neg(self, t):
        return self._negated(t.arg)

    def _Scale(self, t):
        number, _ = self._fraction(abs(t.factor))
        text = f"{number} {self._wrap(t.arg, _PRODUCT)}"
        return ("-" + text, _UNARY) if t.factor < 0 else (text, _PRODUCT)

    def _MatMul(self, t):
        first = self._wrap(t.factors[0], _PRODUCT)
        return " ".join([first] + [self._wrap(f, _SCRIPT) for f in t.factors[1:]]), _PRODUCT

    def _Add(self, t):
        parts = [self._wrap(t.terms[0], _PRODUCT)]
        for term in t.terms[1:]:
            text, level = self._tree(term)
            if level >= _PRODUCT and text.startswith("-"):  # -x, or a product led by -a
                parts.append(f"- {text[1:]}")
            else:
                parts.append(f"+ {text if level >= _PRODUCT else self._paren(text)}")
        return " ".join(parts), _SUM

    # conditions
    def _Var(self, t):
        return self.name(t.name), _ATOM

    def _Const(self, t):
        return self._fraction(t.value)

    def _Arith(self, t):
        def const(x):  # a plain number of the tree (its class, without importing the grader)
            return type(x).__name__ == "Const"

        if t.op == "/":
            a, b = self(t.left), self(t.right)
            return (rf"\frac{{{a}}}{{{b}}}" if self.latex else f"frac({a}, {b})"), _ATOM
        if t.op == "*":
            joint = " " if const(t.left) and not const(t.right) \
                else (r" \cdot " if self.latex else " dot.c ")
            return self._wrap(t.left, _PRODUCT) + joint + self._wrap(t.right, _SCRIPT), _PRODUCT
        if t.op == "-" and const(t.left) and t.left.value == 0:
            return self._negated(t.right)
        right = self._wrap(t.right, _PRODUCT if t.op == "-" else _UNARY)
        return f"{self._wrap(t.left, _SUM)} {t.op} {right}", _SUM

    def _Comparison(self, t):
        op = self._COMPARE[self.target][t.op]
        return f"{self(t.left)} {op} {self(t.right)}", _SUM

    def _AllOf(self, t):
        # a chain a < b <= c is shown as written; other parts are joined by "and"
        text = self(t.parts[0])
        for prev, part in zip(t.parts, t.parts[1:]):
            if part.left == prev.right:
                text += f" {self._COMPARE[self.target][part.op]} {self(part.right)}"
            else:
                text += (r" \;\wedge\; " if self.latex else " and ") + self(part)
        return text, _SUM


@functools.lru_cache(maxsize=1)
def _typst_printer():
    from robocheck.reports.typst_printer import TypstPrinter

    return TypstPrinter({"float_digits": 6, "mat_delim": "("})


#: the node classes of the answers' law and condition trees (their roots) that TreeMath prints
_TREE_ROOTS = ("Name", "Add", "Neg", "Scale", "MatMul", "Inv", "Transpose", "Comparison", "AllOf")


def _is_tree(obj: Any) -> bool:
    """Whether ``obj`` is a law or condition tree: a frozen dataclass whose class is one of
    :data:`_TREE_ROOTS` (told by name: a report does not import the grader)."""
    import dataclasses

    return dataclasses.is_dataclass(obj) and type(obj).__name__ in _TREE_ROOTS


def math_latex(obj: Any) -> str:
    """LaTeX of what the safe parser built: a sympy object, a law or a condition tree."""
    if _is_tree(obj):
        return TreeMath("latex")(obj)
    from robocheck.reports.notation import latex

    return latex(obj)


def math_typst(obj: Any) -> str:
    """Typst math (the body of ``$ ... $``) of what the safe parser built."""
    if _is_tree(obj):
        return TreeMath("typst")(obj)
    return _typst_printer().doprint(obj)


def _typeset(obj: Any, printer) -> str | None:
    """``printer(obj)``, or None when there is nothing to typeset (the page then shows the text)."""
    if obj is None:
        return None
    try:
        return printer(obj)
    except Exception:  # a printer gap must not cost the batch its pages: the raw text is shown
        return None


def _cached(render):
    """``render`` memoised on the (hashable, immutable) parsed object: a class repeats its
    answers, and every page shows the same references (a 200-submission batch renders
    about 7000 formulas, most of them alike)."""
    cached = functools.lru_cache(maxsize=2048)(render)

    def call(obj):
        try:
            return cached(obj)
        except TypeError:  # unhashable: render it afresh
            return render(obj)
    return call


@_cached
def _typst_math(obj: Any) -> str | None:
    return _typeset(obj, math_typst)


@_cached
def _mathml(obj: Any):
    from markupsafe import Markup

    body = _typeset(obj, math_latex)
    if body is None:
        return None
    import latex2mathml.converter

    try:
        return Markup(latex2mathml.converter.convert(body, display="block"))
    except Exception:  # as above: the text is shown instead
        return None


def entry_views(sub: Mapping[str, Any], parsed: Mapping[str, tuple] | None,
                target: str) -> list[dict[str, Any]]:
    """The entries of one submission with their meaning and the math of both answers.

    ``parsed`` maps a key to ``(answer object, reference object)`` as the
    safe parser built them (None or a missing key: nothing typeset, the
    texts are shown as they are).  ``target`` is ``"html"`` (MathML) or
    ``"typst"`` (Typst math source).
    """
    from robocheck.analyses.exams import Kind, exam

    KEYS = exam().keys
    render = _mathml if target == "html" else _typst_math
    views = []
    for e in sub.get("entries", []):
        answer_obj, reference_obj = (parsed or {}).get(e["key"], (None, None))
        spec = KEYS.get(e["key"])
        longest = max(len(e.get("answer") or ""), len(e.get("reference") or ""))
        views.append({**e, "meaning": spec.meaning if spec else "",
                      # a long law reads better with the reference below the answer than beside it
                      "wide": bool(spec and spec.kind is Kind.LAW and longest > WIDE_LAW),
                      "answer": e.get("answer"), "reference": e.get("reference"),
                      "answer_format": e.get("answer_format", "text"),
                      "answer_math": render(answer_obj), "reference_math": render(reference_obj)})
    return views


def render_grade_files(doc: Mapping[str, Any], formats: Sequence[str],
                       parsed: Sequence[Mapping[str, tuple]] | None = None, *,
                       threads: int = 1, progress=None) -> dict[str, bytes]:
    """Every output file of a graded batch as ``relative path -> bytes``.

    ``parsed`` (one mapping per submission, see :func:`entry_views`; from
    :meth:`~robocheck.analyses.grading.grade.ClassResult.parsed`) lets the
    feedback pages typeset the answers; without it they show the texts.
    ``threads`` and ``progress``: as :func:`grade_pdfs`.
    """
    files: dict[str, bytes] = {}
    names = page_names(doc)
    parsed = list(parsed) if parsed is not None else [None] * len(doc["submissions"])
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
        pdf = "pdf" in formats  # the pages then link to their PDFs
        files["index.html"] = render_page("grades.html.j2", doc=doc, names=names, summary=summary,
                                          peak=max(summary["histogram"], default=0) or 1, pdf=pdf)
        for name, sub, objs in zip(names, doc["submissions"], parsed):
            files[f"students/{name}.html"] = render_page("student.html.j2", sub=sub, name=name, pdf=pdf,
                                                         entries=entry_views(sub, objs, "html"),
                                                         review=student_review(sub))
    if "pdf" in formats:
        files.update(grade_pdfs(doc, names, parsed, threads=threads, progress=progress))
    return files


# -- PDF -----------------------------------------------------------------------------

#: verdict -> colour of its label in the PDF (the HTML's colours)
VERDICT_COLOURS = {"correct": "#1a7f37", "incorrect": "#cf222e", "unreadable": "#57606a",
                   "undecided": "#9a6700", "missing": "#57606a"}


@functools.lru_cache(maxsize=1)
def _typst_environment():
    from robocheck.reports.base import template_environment
    from robocheck.reports.pdf import typst_lit, typst_str

    env = template_environment("typst", autoescape=False)
    env.filters["typst_str"] = typst_str
    env.filters["typst_lit"] = typst_lit
    return env


def _typst_document(template: str, **context: Any):
    from robocheck import templates
    from robocheck.reports.base import tool_version
    from robocheck.reports.pdf import TypstDocument

    source = _typst_environment().get_template(template).render(
        version=tool_version(), number=_number, colours=VERDICT_COLOURS, **context)
    preamble = (templates.ROOT / "typst" / "preamble.typ").read_text("utf-8")
    return TypstDocument(source=source, files={"preamble.typ": preamble})


def student_typst(sub: Mapping[str, Any], parsed: Mapping[str, tuple] | None = None):
    """The Typst document of one student's feedback sheet (see :func:`entry_views`)."""
    return _typst_document("student.typ.j2", sub=sub, entries=entry_views(sub, parsed, "typst"),
                           review=student_review(sub))


def summary_typst(doc: Mapping[str, Any]):
    """The Typst document of the class summary."""
    summary = class_summary(doc)
    return _typst_document("grades.typ.j2", doc=doc, summary=summary,
                           peak=max(summary["histogram"], default=0) or 1)


def grade_pdfs(doc: Mapping[str, Any], names: Sequence[str],
               parsed: Sequence[Mapping[str, tuple] | None], *, threads: int = 1,
               progress=None) -> dict[str, bytes]:
    """``grades.pdf`` (the class summary) and ``students/NAME.pdf`` per submission.

    The Typst sources are made here, one after the other; ``threads`` compile them at
    once (Typst's compiler leaves Python's lock while it lays a document out: two
    threads compile two sheets in about 0.6 of the time one takes for both; the bytes
    do not depend on it).  ``progress(message, done, total)`` hears of each PDF."""
    from concurrent.futures import ThreadPoolExecutor

    from robocheck.reports.pdf import compile_typst

    paths = ["grades.pdf"] + [f"students/{name}.pdf" for name in names]
    docs = [summary_typst(doc)] + [student_typst(sub, objs)
                                   for sub, objs in zip(doc["submissions"], parsed)]
    out = {}
    with ThreadPoolExecutor(max(1, min(int(threads), len(docs)))) as pool:
        for n, (path, pdf) in enumerate(zip(paths, pool.map(compile_typst, docs)), 1):
            out[path] = pdf
            if progress is not None:
                progress("feedback PDFs", n, len(docs))
    return out
