"""PDF: Typst source from a jinja2 template, compiled by the typst package.

No LaTeX and no system fonts: the typst package bundles its fonts and the
compiler is told to ignore the system's, and ``#set document(date: none)``
keeps the timestamp out, so the same Result gives the same bytes anywhere.

Every string of the Result reaches Typst as a string literal (the
:func:`typst_str` / :func:`typst_lit` filters), never as markup.  Quantities
are printed by :mod:`reports.typst_printer`; this module only decides how
to lay them out (long matrices entry by entry, long sums over several
lines) and computes no science.
"""

from __future__ import annotations

import functools
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from robocheck.analyses.core.result import Quantity, Result, plain

from robocheck.reports.base import Exporter, template_environment, tool_version
from robocheck.reports.present import (Item, cell_text, evidence_view, fmt_value, method_notes,
                                      official_form, prose, without_official)

# reports.typst_printer subclasses sympy's Printer, so it (and sympy) is
# imported inside the functions: importing this module stays cheap.

__all__ = ["PdfExporter", "typst_source", "compile_typst", "typst_str", "typst_lit", "evidence_markup"]

#: significant digits of numbers in equations: the reports' one rule
from robocheck.reports.present import DIGITS  # noqa: E402
#: the text width of the A4 page with the preamble's margins (210 mm - 2 x 18 mm), in pt
TEXT_WIDTH_PT = 493
#: a display line longer than this many visible characters is split
LINE_CHARS = 80
#: numeric arrays longer than this are shown cut, with a count
MAX_ITEMS = 10
#: a maths line of evidence longer than this many visible characters is broken
EVIDENCE_CHARS = 60


def typst_lit(text: Any) -> str:
    """A Typst string literal for code positions: ``"..."``.

    >>> typst_lit('a "b"')
    '"a \\\\"b\\\\""'
    """
    from robocheck.reports.typst_printer import typst_string

    return typst_string("" if text is None else text)


def typst_str(text: Any) -> str:
    """A Typst string literal for markup positions: ``#"..."``.

    >>> typst_str('#import "x"')
    '#"#import \\\\"x\\\\""'
    """
    return "#" + typst_lit(text)


@functools.lru_cache(maxsize=1)
def _environment():
    from robocheck.reports.quote import typst_quote

    env = template_environment("typst", autoescape=False)
    env.filters["typst_str"] = typst_str
    env.filters["quoted"] = typst_quote
    env.filters["typst_lit"] = typst_lit
    env.filters["prose"] = prose
    env.filters["breakable_text"] = breakable_text
    return env


# -- left-hand sides ---------------------------------------------------------------
def _lhs(q: Quantity, printer) -> str:
    from robocheck.reports.typst_printer import typst_string

    if q.lhs is not None:
        return printer.doprint(q.lhs)
    # a key is a word of the code, never a symbol of the report: no left-hand side
    return ""


# -- quantity layout -------------------------------------------------------------
def _visible(text: str) -> int:
    """Rough printed width of Typst math source, in characters."""
    text = re.sub(r'mat\(delim: ("[^"]*"|#none),?', "", text)
    text = re.sub(r"dot\.double\(|dot\(|sqrt\(|abs\(|upright\(|bold\(", "", text)
    return len(re.sub(r'[_^()" ]|\\,', "", text))


def _is_simple(lhs: str) -> bool:
    from robocheck.reports.notation import GREEK

    return bool(re.fullmatch(r"[A-Za-z]|[A-Za-z]+", lhs)) and (len(lhs) == 1 or lhs in GREEK)


def _indexed(lhs: str, index: str) -> str:
    """``M`` -> ``M_(1 2)``; a compound left-hand side gets brackets first."""
    return f"{lhs}_({index})" if _is_simple(lhs) else f"[{lhs}]_({index})"


def relation(expr) -> str:
    """``=`` between a name and its value; ``:`` before a condition (a condition is
    stated, not equated).

    >>> import sympy as sp
    >>> relation(sp.Symbol("x") < 1), relation(sp.Symbol("x"))
    (':', '=')
    """
    from sympy.logic.boolalg import Boolean

    return ":" if isinstance(expr, Boolean) and not getattr(expr, "is_Symbol", False) else "="


def _is_sum(expr) -> bool:
    return bool(getattr(expr, "is_Add", False) or getattr(expr, "is_MatAdd", False))


def _lines(lhs: str, expr, printer) -> list[str]:
    """``lhs = expr``, broken over several aligned lines if it is a long sum."""
    text = printer.doprint(expr)
    sign = relation(expr)
    if _visible(lhs) + _visible(text) <= LINE_CHARS or not _is_sum(expr):
        return [f"{lhs} {sign} {text}"]
    rows: list[list[str]] = [[]]
    width = 0
    for term in printer.add_terms(expr):
        w = _visible(term)
        if rows[-1] and width + w > LINE_CHARS - 8:
            rows.append([])
            width = 0
        rows[-1].append(term)
        width += w
    # the empty string keeps the leading sign of a continued line binary
    body = ' \\\n  & quad "" '.join(" ".join(r) for r in rows)
    return [f"{lhs} & {sign} {body}"]


def _sympy_equations(lhs: str, value, printer) -> list[str]:
    from sympy import MatrixBase, NDimArray

    whole = printer.doprint(value)
    if _visible(lhs) + _visible(whole) <= LINE_CHARS:
        return [f"{lhs} {relation(value)} {whole}"]
    if isinstance(value, MatrixBase) and value.rows * value.cols > 1:
        eqs = []
        vector = value.cols == 1 or value.rows == 1
        for i in range(value.rows):
            for j in range(value.cols):
                index = str(max(i, j) + 1) if vector else f"{i + 1} {j + 1}"
                eqs += _lines(_indexed(lhs, index), value[i, j], printer)
        return eqs
    if isinstance(value, NDimArray) and value.rank() >= 3:
        eqs = []
        rest = tuple(slice(None) for _ in value.shape[1:])
        for k in range(value.shape[0]):
            eqs.append(f"{_indexed(lhs, str(k + 1))} = {printer.doprint(value[(k,) + rest])}")
        return eqs
    return _lines(lhs, value, printer)


def _number(x: Any, printer) -> str:
    from robocheck.reports.typst_printer import typst_string

    if isinstance(x, bool) or x is None or isinstance(x, str):
        return typst_string(fmt_value(x))
    if isinstance(x, (int, float)):
        return printer.doprint(x)
    return typst_string(fmt_value(x))


def _row(items: list, printer) -> list[str]:
    if len(items) <= MAX_ITEMS:
        return [_number(x, printer) for x in items]
    head = [_number(x, printer) for x in items[:MAX_ITEMS - 2]]
    return head + ["dots.h"] + [_number(x, printer) for x in items[-1:]]


def _numeric_value(value: Any, printer) -> str:
    """A number, a list or a 2-D array of numbers as Typst math."""
    from robocheck.reports.typst_printer import typst_string

    data = plain(value)
    if isinstance(data, list) and data and all(isinstance(r, list) for r in data):
        widths = {len(r) for r in data}
        if len(widths) == 1 and all(not isinstance(x, list) for r in data for x in r):
            rows = [_row(r, printer) for r in data[:MAX_ITEMS]]
            if len(data) > MAX_ITEMS:
                rows = rows[:MAX_ITEMS - 2] + [["dots.v"] * len(rows[0])] + [_row(data[-1], printer)]
            note = (f' quad "({len(data)} × {widths.pop()})"' if len(data) > MAX_ITEMS
                    or len(data[0]) > MAX_ITEMS else "")
            return 'mat(delim: "[", ' + "; ".join(", ".join(r) for r in rows) + ")" + note
        return typst_string(fmt_value(data, max_items=MAX_ITEMS))
    if isinstance(data, list):
        if all(not isinstance(x, (list, dict)) for x in data):
            note = f' quad "({len(data)} values)"' if len(data) > MAX_ITEMS else ""
            return "(" + ", ".join(_row(data, printer)) + ")" + note
        return typst_string(fmt_value(data, max_items=MAX_ITEMS))
    return _number(data, printer)


def _quantity_view(q: Quantity, printer) -> dict[str, Any]:
    lhs = _lhs(q, printer)
    if q.is_symbolic:
        equations = _sympy_equations(lhs, q.value, printer) if lhs else [printer.doprint(q.value)]
    else:
        value = _numeric_value(q.value, printer)
        equations = [f"{lhs} = {value}" if lhs else value]
    return {"key": q.key, "meaning": q.meaning, "unit": q.unit, "equations": equations,
            "symbolic": q.is_symbolic}


def figure_width(svg: str) -> str:
    """The printed width of a figure: its own size (so its 7 pt labels print at
    7 pt), or the text width if it is wider.

    >>> figure_width('<svg width="300pt" height="10pt">'), figure_width('<svg width="900pt">')
    ('300pt', '100%')
    """
    m = re.search(r'<svg[^>]*\swidth="([\d.]+)pt"', svg[:2000])
    if not m or float(m.group(1)) > TEXT_WIDTH_PT:
        return "100%"
    return f"{float(m.group(1)):.0f}pt"


# -- evidence ---------------------------------------------------------------------
def _breakable(text: str) -> str:
    """A key as a Typst string that may break after ``_`` and ``.`` (zero-width spaces)."""
    from robocheck.reports.typst_printer import typst_string

    return typst_string(re.sub(r"([_.])(?=\w)", "\\1\u200b", text))


def expr_lines(expr, printer, chars: int = EVIDENCE_CHARS) -> list[str]:
    """Typst math of ``expr`` as display lines of at most ~``chars`` visible characters.

    A matrix too wide for one line goes entry by entry (``(i, j):`` before
    each), a long sum term by term over several lines; nothing is cut.

    >>> from robocheck.reports.typst_printer import TypstPrinter
    >>> import sympy as sp
    >>> expr_lines(sp.Symbol("m2") * sp.Symbol("q2")**2, TypstPrinter())
    ['m_2 q_2^2']
    >>> len(expr_lines(sp.Matrix([sp.Symbol("x" * 40), sp.Symbol("y" * 40)]), TypstPrinter()))
    2
    """
    from sympy import MatrixBase

    whole = printer.doprint(expr)
    if _visible(whole) <= chars:
        return [whole]
    if isinstance(expr, MatrixBase) and expr.rows * expr.cols > 1:
        vector = expr.cols == 1 or expr.rows == 1
        out = []
        for i in range(expr.rows):
            for j in range(expr.cols):
                index = str(max(i, j) + 1) if vector else f"{i + 1}, {j + 1}"
                lines = expr_lines(expr[i, j], printer, chars - 6)
                # the entry's index on its first line only
                out += [f'"({index}):" quad {lines[0]}'] + [f"quad quad {x}" for x in lines[1:]]
        return out
    if getattr(expr, "is_Mul", False):
        from sympy import fraction

        num, den = fraction(expr)
        if den != 1 and _is_sum(num):
            # a long fraction: 1/den times its numerator, term by term over the lines
            body = expr_lines(num, printer, chars)
            return ([f"1/({printer.doprint(den)}) dot paren.l {body[0]}"] + body[1:-1]
                    + [f"{body[-1]} paren.r"] if len(body) > 1 else
                    [f"1/({printer.doprint(den)}) dot paren.l {body[0]} paren.r"])
    if _is_sum(expr):
        rows: list[list[str]] = [[]]
        width = 0
        for term in printer.add_terms(expr):
            w = _visible(term)
            if rows[-1] and width + w > chars:
                rows.append([])
                width = 0
            rows[-1].append(term)
            width += w
        # the empty string keeps the leading sign of a continued line binary
        return [" ".join(rows[0])] + ['quad "" ' + " ".join(r) for r in rows[1:]]
    return [whole]


def _math_markup(exprs: list, printer, inline_ok: bool = False) -> str:
    lines = [line for e in exprs for line in expr_lines(e, printer)]
    inline = ", ".join(lines)
    # short and flat maths stays in the line; fractions and matrices are displayed
    if len(lines) == len(exprs) and (inline_ok or (_visible(inline) <= 24 and "/" not in inline
                                                   and "mat(" not in inline)):
        return "$" + inline + "$"
    return "#evidence-math[$ " + " \\\n  ".join(lines) + " $]"


def _is_short(item: Item, printer) -> bool:
    if item.kind == "text":
        return len(item.value) <= 60
    if item.kind == "math":
        return _visible(printer.doprint(item.value)) <= 30
    return False


def _item_markup(item: Item, printer, inline: bool = False) -> str:
    from robocheck.reports.typst_printer import typst_string

    if item.kind in ("math", "maths"):
        value = _math_markup([item.value] if item.kind == "math" else item.value, printer,
                             inline_ok=inline)
    elif item.kind == "record" and all(_is_short(i, printer) for i in item.value):
        # a mapping of short values reads as one wrapped line: k: v · k: v
        value = " #sym.dot.c ".join(_item_markup(i, printer, inline=True) for i in item.value)
    elif item.kind == "record":
        value = "#evidence-list((" + "".join(f"[{_item_markup(i, printer)}], "
                                              for i in item.value) + "))"
    elif item.kind == "rows":
        head = ", ".join(f"mono({_breakable(c)})" for c in item.value.columns)
        body = ", ".join(f"mono({typst_string(cell)})" for row in item.value.cells for cell in row)
        value = f"#evidence-rows({len(item.value.columns)}, ({head},), ({body},))"
    else:
        value = f"#{typst_string(item.value)}"
    text = f"#mono({_breakable(item.key)}): {value}"
    # a label never ends a page without its maths
    if item.kind in ("math", "maths") and not inline:
        return f"#block(breakable: false)[{text}]"
    return text


def _official_markup(evidence: dict[str, Any], printer) -> str:
    """The printed form of a claim, typeset on its own lines ("" if it has none)."""
    expr = official_form(evidence)
    if expr is None:
        return ""
    return "#official-math[$ " + " \\\n  ".join(expr_lines(expr, printer, LINE_CHARS - 10)) + " $]"


def evidence_markup(evidence: dict[str, Any], printer) -> str:
    """Typst markup of an evidence mapping: every text a string literal, maths typeset.

    >>> from robocheck.reports.typst_printer import TypstPrinter
    >>> from robocheck.analyses.core.symbols import m2, q2
    >>> evidence_markup({"exam": m2*q2**2, "seed": 7}, TypstPrinter())
    '#evidence-list(([#block(breakable: false)[#mono("exam"): $m_2 q_2^2$]], [#mono("seed"): #"7"], ))'
    """
    items = evidence_view(evidence)
    if not items:
        return ""
    return "#evidence-list((" + "".join(f"[{_item_markup(i, printer)}], " for i in items) + "))"


# -- source and compilation --------------------------------------------------------
@dataclass(frozen=True)
class TypstDocument:
    """Typst source of a report and the side files it includes (SVG figures)."""

    source: str
    files: dict[str, str]


#: the evidence summary lists each check and claim when there are at most this many
SUMMARY_ROWS = 16
#: how an outcome is badged (the preamble's colours are keyed by these words)
OUTCOME_WORDS = {"pass": "PASS", "fail": "FAIL", "undecided": "UNDECIDED",
                 "not exercised": "NOT EXERCISED", "finding": "FINDING"}


def breakable_text(text: Any) -> str:
    """A table cell as a Typst string literal in markup, breakable after ``_``, ``/`` and
    ``.`` inside a long word (a zero-width space), so no word runs into the next column.

    >>> breakable_text("a_b")
    '#"a_b"'
    >>> breakable_text("stop_after_C_audit_long_word") == '#"stop_\u200bafter_\u200bC_\u200baudit_\u200blong_\u200bword"'
    True
    """
    text = prose(text)
    words = [re.sub(r"([_/.])(?=\w)", "\\1\u200b", w) if len(w) > 14 else w for w in text.split(" ")]
    return typst_str(" ".join(words))


#: the width of a character of a table's type, per pt of its size (Libertinus Serif's bold
#: headings run a little over half an em), and a cell's side insets, in pt
CHAR_EM, CELL_INSET_PT = 0.58, 8.0
#: a table's type, and the smaller type of a table too wide for it, in pt
TABLE_PT, SMALL_TABLE_PT = 8.5, 7.0


def column_widths(table) -> tuple[str, str]:
    """``(columns, size)`` of a table in Typst: column widths that give each column at
    least its longest word (a word never runs into the next column) and the rest in
    proportion to its typical text, and the type size (smaller when the words of a wide
    table would not fit at the usual size).

    >>> from robocheck.analyses.core.result import Table
    >>> column_widths(Table("t", "t", [("a", "a"), ("b", "recommended")], [{"a": 1, "b": 1.71}]))
    ('(auto, auto)', '8.5pt')
    >>> wide = Table("t", "t", [(str(i), "recommended") for i in range(9)], [])
    >>> cols, size = column_widths(wide); size, cols.count("pt")
    ('7pt', 9)
    """
    from robocheck.reports.present import cell_text

    stats = []
    for key, heading in table.columns:
        cells = [prose(cell_text(row.get(key))) for row in table.rows] + [prose(heading)]
        longest_word = max(len(w) for c in cells for w in (c.split() or [""]))
        typical = max((len(c) for c in cells[:-1]), default=0)
        stats.append((longest_word, max(longest_word, min(typical, 24))))
    comma = "," if len(stats) == 1 else ""
    if sum(t for _, t in stats) + 2 * len(stats) <= 90:  # fits the text width as it is
        return "(" + ", ".join("auto" for _ in stats) + comma + ")", f"{TABLE_PT:g}pt"
    for size in (TABLE_PT, SMALL_TABLE_PT):
        char = CHAR_EM * size
        least = [w * char + CELL_INSET_PT for w, _ in stats]
        if sum(least) <= TEXT_WIDTH_PT:
            want = [t * char + CELL_INSET_PT for _, t in stats]
            room = TEXT_WIDTH_PT - sum(least)
            extra = [x - m for x, m in zip(want, least)]
            k = min(1.0, room / sum(extra)) if sum(extra) else 0.0
            widths = [m + k * e for m, e in zip(least, extra)]
            return "(" + ", ".join(f"{w:.0f}pt" for w in widths) + comma + ")", f"{size:g}pt"
    # words too long for the page even in small type: shares of the width
    return ("(" + ", ".join(f"{w}fr" for w, _ in stats) + comma + ")", f"{SMALL_TABLE_PT:g}pt")


def outcome_word(check) -> str:
    from robocheck.reports.solution import check_outcome

    return OUTCOME_WORDS[check_outcome(check)]


def evidence_summary(result: Result, plan) -> str:
    """The solution PDF's one-page evidence summary: each check and claim in one line (or
    their counts when there are many), and where the full evidence is."""
    from robocheck.reports.solution import check_outcome, first_sentence

    out = ["#evidence-summary["]
    if result.checks:
        listed = (result.checks if len(result.checks) <= SUMMARY_ROWS else
                  [c for c in result.checks if check_outcome(c) != "pass"][:SUMMARY_ROWS])
        out.append(f"  #part-head({typst_lit('The checks of the tool' + chr(39) + 's own work')})")
        if listed:
            out.append("  #summary-table((" + "".join(
                f"[#badge({typst_lit(outcome_word(c))})], [{typst_str(prose(first_sentence(c.statement)))}], "
                for c in listed) + "))")
        if not listed:
            out.append(f"  {typst_str(f'All {len(result.checks)} pass; each is listed with its evidence in the evidence document.')}")
        elif len(listed) < len(result.checks):
            rest = len(result.checks) - len(listed)
            out.append(f"  {typst_str(f'… and {rest} more, each listed with its evidence in the evidence document.')}")
    if result.claims:
        listed = result.claims[:SUMMARY_ROWS]
        out.append(f"  #part-head({typst_lit('The statements of the official solution')})")
        out.append("  #summary-table((" + "".join(
            f"[#badge({typst_lit(c.verdict.value)})], [{typst_str(prose(c.source + ': ' + first_sentence(c.statement)))}], "
            for c in listed) + "))")
        if len(listed) < len(result.claims):
            out.append(f"  {typst_str(f'… and {len(result.claims) - len(listed)} more.')}")
    parts = [w for w, present in (("every check and statement with its evidence", True),
                                  ("the tables and figures of the evidence", bool(plan.appendix_tables or plan.appendix_figures)),
                                  ("the other quantities of the derivation", bool(plan.appendix_quantities)),
                                  ("the parameters of this run", True)) if present]
    note = ("The full evidence (" + ", ".join(parts) + ") is in the evidence document of this "
            "report and in the appendix of its web page; the machine-readable results keep every digit.")
    out.append(f"  #text(size: 8.5pt, fill: luma(60))[{typst_str(note)}]")
    out.append("]")
    return "\n".join(out)


def typst_source(result: Result, part: str = "solution") -> TypstDocument:
    """The Typst document for ``result`` (main source plus figure files).

    ``part``: ``"solution"`` (the worked solution and a one-page evidence summary) or
    ``"evidence"`` (the appendix in full: every check and claim with its evidence, the
    appendix's tables and figures, the other quantities, the parameters)."""
    from robocheck import templates

    from robocheck.reports.solution import question_texts, solution, verdict_box
    from robocheck.reports.typst_printer import TypstPrinter

    printer = TypstPrinter({"float_digits": DIGITS, "mat_delim": "["})
    plan = solution(result)
    shown = plan.answer_figures + plan.figures if part == "solution" else plan.appendix_figures
    figures = {}
    files = {"preamble.typ": (templates.ROOT / "typst" / "preamble.typ").read_text("utf-8")}
    for n, f in enumerate(result.figures, start=1):
        if not f.svg.lstrip().startswith("<svg"):
            raise ValueError(f"figure {f.id!r} does not hold SVG text")
        if f not in shown:
            continue
        name = f"fig-{n}.svg"
        files[name] = f.svg
        figures[f.id] = {"file": name, "title": f.title,
                         "caption": f.caption, "width": figure_width(f.svg)}
    views: dict[str, Any] = {}

    def quantity_view(key: str):
        if key not in views:
            views[key] = _quantity_view(result.quantity(key), printer)
        return views[key]

    source = _environment().get_template("report.typ.j2").render(
        r=result, part=part, plan=plan, box=verdict_box(result),
        quantity_view=quantity_view, quoted_questions=question_texts,
        figures=figures,
        footer=f"robocheck {tool_version()} · {result.title}",
        evidence=lambda ev: evidence_markup(without_official(ev), printer),
        official=lambda ev: _official_markup(ev, printer),
        claim_methods=method_notes(result.claims, lambda c: c.source),
        check_methods=method_notes(result.checks, lambda c: c.id),
        maths_title="The mathematics, typeset",
        value=fmt_value, cell=cell_text, column_widths=column_widths, outcome_word=outcome_word,
        evidence_summary=evidence_summary(result, plan) if part == "solution" else "",
    )
    return TypstDocument(source=source, files=files)


def compile_typst(doc: TypstDocument) -> bytes:
    """Compile a :class:`TypstDocument` to PDF bytes in a temporary directory.

    Raises ``typst.TypstError`` (with Typst's own message) if the source is
    invalid, which is a bug of this exporter, never of the user's input.
    """
    import tempfile

    import typst

    with tempfile.TemporaryDirectory(prefix="robocheck-typst-") as tmp:
        root = Path(tmp)
        for name, text in doc.files.items():
            (root / name).write_text(text, encoding="utf-8")
        main = root / "main.typ"
        main.write_text(doc.source, encoding="utf-8")
        return typst.compile(str(main), root=str(root), format="pdf",
                             font_paths=[], ignore_system_fonts=True)


class PdfExporter(Exporter):
    """A4 PDF report compiled with Typst (fonts embedded, reproducible bytes): the worked
    solution and a one-page evidence summary."""

    name = "pdf"
    extension = ".pdf"
    mime = "application/pdf"
    #: which part of the report (:func:`typst_source`)
    part = "solution"

    def render(self, result: Result) -> bytes:
        return compile_typst(self.prepare(result))

    def prepare(self, result: Result) -> TypstDocument:
        """The Typst document; :meth:`finish` compiles it.  Typst's compiler is not safe
        in a process forked after it ran (its thread pool does not survive the fork), so
        a pool's worker prepares and the pool's owner compiles."""
        return typst_source(result, self.part)

    def finish(self, prepared: TypstDocument) -> bytes:
        return compile_typst(prepared)


class EvidencePdfExporter(PdfExporter):
    """The evidence PDF, ``<analysis>-evidence.pdf``: the appendix the solution PDF only
    summarises (``robocheck report/run --appendix`` writes it)."""

    name = "evidence"
    extension = "-evidence.pdf"
    part = "evidence"
