"""Presentation helpers shared by every format: numbers, statuses, evidence.

Decide what to show first (here), then render it (in each exporter), so all
formats say the same thing.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import Any

from robocheck.analyses.core.numbers import book_form, printed
from robocheck.analyses.core.result import Check, Claim, Verdict, plain

STATUS_LABEL = {True: "pass", False: "FAIL", None: "undecided"}


def check_status(check: Check) -> str:
    """``"pass"``, ``"FAIL"``, ``"undecided"``, or ``"finding"`` for a failed behaviour audit
    (the method left its bounds on that episode: a result, not a failure of the tool)."""
    if check.passed is False and check.kind == "behaviour":
        return "finding"
    return STATUS_LABEL[check.passed]



#: the one rule for numbers in reports: this many significant digits (the JSON keeps all)
DIGITS = 4
#: empty and undefined values in words, never ``None``, ``[]`` or ``nan``
NONE_WORD = "none"
UNDEFINED_WORD = "undefined"


def fmt_number(x: Any, digits: int = DIGITS) -> str:
    """A number for people: :data:`DIGITS` significant digits, integers as integers,
    booleans as yes and no, a NaN as "undefined".

    >>> fmt_number(0.1 + 0.2), fmt_number(3), fmt_number(1e-12), fmt_number(float("nan"))
    ('0.3', '3', '10⁻¹²', 'undefined')
    >>> fmt_number(0.000208333333), fmt_number(True), fmt_number(float("-inf"))
    ('0.0002083', 'yes', '−∞')
    """
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, int):
        return str(x)
    if isinstance(x, float):
        if math.isnan(x):
            return UNDEFINED_WORD
        if math.isinf(x):
            return "∞" if x > 0 else "−∞"
        return printed(x, digits)
    return str(x)


def fmt_value(value: Any, max_items: int = 8) -> str:
    """Any plain value as short text; long lists are cut with an ellipsis; empty values
    in words.

    >>> fmt_value([1.0, 2.5, [3, 4]])
    '[1, 2.5, [3, 4]]'
    >>> fmt_value(list(range(20)), max_items=3)
    '[0, 1, 2, … (20 items)]'
    >>> fmt_value(None), fmt_value([]), fmt_value(False), fmt_value("nan")
    ('none', 'none', 'no', 'undefined')
    """
    value = plain(value)
    if isinstance(value, list):
        if not value:
            return NONE_WORD
        items = [fmt_value(v, max_items) for v in value[:max_items]]
        if len(value) > max_items:
            items.append(f"… ({len(value)} items)")
        return "[" + ", ".join(items) + "]"
    if isinstance(value, dict):
        if not value:
            return NONE_WORD
        return "{" + ", ".join(f"{k}: {fmt_value(v, max_items)}" for k, v in value.items()) + "}"
    if isinstance(value, (float, bool)):
        return fmt_number(value)
    if value is None or value == "":
        return NONE_WORD
    if value in ("nan", "inf", "-inf"):  # plain()'s spelling of the non-finite floats
        return fmt_number(float(value))
    return str(value)


def evidence_items(evidence: dict[str, Any], max_items: int = 8) -> list[tuple[str, str]]:
    """Evidence as (key, short text) pairs, in the order given."""
    return [(str(k), fmt_value(v, max_items)) for k, v in evidence.items()]



def verdict_counts(claims: list[Claim]) -> dict[str, int]:
    """How many claims got each verdict, every verdict listed."""
    counts = {v.value: 0 for v in Verdict}
    for c in claims:
        counts[c.verdict.value] += 1
    return counts


def check_counts(checks: list[Check]) -> dict[str, int]:
    counts = {"pass": 0, "FAIL": 0, "undecided": 0, "finding": 0}
    for c in checks:
        counts[check_status(c)] += 1
    return counts


# -- prose -------------------------------------------------------------------------
#: plain-text maths of the analyses' prose -> its printed signs; a sign only counts
#: as maths where it stands as one (spaces around a relation, a name before ``**``)
_PROSE_SIGNS = (
    (re.compile(r"(?<=\s)(<=>|<=|>=|!=|->|=>)(?=\s)"),
     lambda m: {"<=>": "⇔", "<=": "≤", ">=": "≥", "!=": "≠", "->": "→", "=>": "⇒"}[m.group(1)]),
    (re.compile(r"(?<![\w)])\+-(?=[\w(])"), lambda m: "±"),
    (re.compile(r"(?<=[\w)])\*\*(?=[\w(])"), lambda m: "^"),
    (re.compile(r"(?<![\w.])sqrt\("), lambda m: "√("),
    (re.compile(r"(?<=[\w)|‖])\^(\d+)(?![\w.])"),
     lambda m: m.group(1).translate(str.maketrans("0123456789", "⁰¹²³⁴⁵⁶⁷⁸⁹"))),
    (re.compile(r"(?<=[\w)])\^-1(?![\w.])"), lambda m: "⁻¹"),
    (re.compile(r"(?<=[\w)])\^T(?!\w)"), lambda m: "ᵀ"),
    # the exam's symbols where they stand as words: Greek letters, dotted joint variables
    (re.compile(r"(?<![\w.])(alpha|tau|pi|theta|rho|epsilon|Lambda|Delta)(?![\w(])"),
     lambda m: {"alpha": "α", "tau": "τ", "pi": "π", "theta": "θ", "rho": "ρ",
                "epsilon": "ε", "Lambda": "Λ", "Delta": "Δ"}[m.group(1)]),
    (re.compile(r"(?<![\w./])(ddq|qdd|dq|pdd|pdot)(\d?)(?![\w(])"),
     lambda m: {"ddq": "q̈", "qdd": "q̈", "dq": "q̇", "pdd": "p̈", "pdot": "ṗ"}[m.group(1)]
     + m.group(2)),
    (re.compile(r"\|\|"), lambda m: "‖"),
    # a number in e-notation as :func:`fmt_number` prints it (1e-09 as 10⁻⁹, 7e+02 as 700),
    # where it stands as a number (not inside a word, a hash or a version)
    (re.compile(r"(?<![\w.])(-?\d+(?:\.\d+)?e[-+]?\d+)(?![\w.])"),
     lambda m: book_form(m.group(1))),
)


def prose(text: Any) -> str:
    """Prose with its plain-text maths printed: ``sqrt(`` as ``√(``, ``^2`` as ``²``, ``<=`` as ``≤``.

    Words stay as they are; only operator spellings change, so the text reads
    like a book in every format and no code (``**``, ``sqrt(``) is left in it.

    >>> prose("q2 = -d_c2 + sqrt(d_c2^2 + I1/m2), x**3 >= 0, +-1, a <=> b")
    'q2 = -d_c2 + √(d_c2² + I1/m2), x³ ≥ 0, ±1, a ⇔ b'
    >>> prose("||pdd0||^2 at alpha = 0, M^-1 (dU/dq)^T, c(q, dq), tau != 0, qdd0")
    '‖p̈0‖² at α = 0, M⁻¹ (dU/dq)ᵀ, c(q, q̇), τ ≠ 0, q̈0'
    >>> prose("<!-- --> {{ 7*7 }} *bold* a->b")
    '<!-- --> {{ 7*7 }} *bold* a->b'

    Numbers in e-notation read as the tables print them; a word, a hash or a version
    that contains one is left alone:

    >>> prose("below 1e-09, 1.2e-04 N m, up to 7e+02 rad/s, noise 2e-6; run 3e4f, v1.2e-3")
    'below 10⁻⁹, 1.2×10⁻⁴ N m, up to 700 rad/s, noise 2×10⁻⁶; run 3e4f, v1.2e-3'
    """
    if text is None:
        return ""
    text = str(text)
    for pattern, sign in _PROSE_SIGNS:
        text = pattern.sub(sign, text)
    return text


# -- evidence as typeset items ---------------------------------------------------------
#: evidence numbers follow the one rule (the JSON has them all)
EVIDENCE_DIGITS = DIGITS
#: longest list shown whole; a longer one shows its head and its last entry
MAX_LIST = 48


def as_math(value: Any):
    """The sympy object of a value that is maths, or None.

    Maths is typed: an analysis puts sympy objects into its evidence, so a value is
    maths exactly when it is one.  A string is text, never read as maths (words,
    episode names, ``"A B A"``, ``"m2*q2**2"`` written as text all stay text).

    >>> from robocheck.analyses.core.symbols import m2, q2
    >>> as_math(m2*q2**2), as_math("m2*q2**2"), as_math(3)
    (m2*q2**2, None, None)
    """
    from robocheck.analyses.core.result import _is_sympy

    return value if _is_sympy(value) else None


@dataclass
class Item:
    """One piece of evidence, decided before any format renders it.

    ``kind`` is ``"math"`` (``value`` a sympy object), ``"maths"`` (a list
    of sympy objects), ``"text"`` (a short string, numbers already
    formatted), ``"record"`` (``value`` a list of Items: a nested mapping)
    or ``"rows"`` (``value`` a :class:`Rows`: a list of mappings as a table).
    """

    key: str
    kind: str
    value: Any


@dataclass
class Rows:
    """A list of mappings shown as a small table: column keys and text cells."""

    columns: list[str]
    cells: list[list[str]]


def evidence_view(evidence: dict[str, Any], depth: int = 0) -> list[Item]:
    """Evidence as :class:`Item`\\ s: maths typeset, numbers short, nothing cut.

    >>> from robocheck.analyses.core.symbols import m2, q2
    >>> [(i.key, i.kind) for i in evidence_view({"exam": m2*q2**2, "seed": 7,
    ...     "runs": [{"seed": 1, "holds": True}, {"seed": 2, "holds": False}]})]
    [('exam', 'math'), ('seed', 'text'), ('runs', 'rows')]
    >>> evidence_view({"x": 0.123456789})[0].value
    '0.1235'
    """
    return [_item(str(k), v, depth) for k, v in evidence.items()]


def _item(key: str, value: Any, depth: int) -> Item:
    from robocheck.analyses.core.result import _is_sympy

    if _is_sympy(value) or isinstance(value, str):
        expr = as_math(value)
        if expr is not None:
            return Item(key, "math", expr)
        return Item(key, "text", prose(value))
    if isinstance(value, (list, tuple)) and value and all(isinstance(v, str) or _is_sympy(v)
                                                            for v in value):
        exprs = [as_math(v) for v in value]
        if all(e is not None for e in exprs):
            return Item(key, "maths", exprs)
    data = plain(value)
    if isinstance(data, dict) and data and depth < 2:
        return Item(key, "record", [_item(str(k), v, depth + 1) for k, v in value.items()])
    if (isinstance(data, list) and data and depth < 2
            and all(isinstance(r, dict) and r for r in data)):
        columns = list(dict.fromkeys(k for r in data for k in r))
        cells = [[cell_text(r.get(c)) for c in columns] for r in data]
        return Item(key, "rows", Rows(columns, cells))
    return Item(key, "text", short_text(data, EVIDENCE_DIGITS))


def cell_text(value: Any) -> str:
    """A table cell: :func:`short_text`, except that a list of sentences (a run's violations,
    in the order they happened) shows its first and how many follow -- the whole list stays
    in the JSON, and a cell of twenty sentences would be a page tall.

    >>> cell_text(["joint_5 velocity 17 rad/s", "joint_3 velocity 5.7 rad/s"]), cell_text([])
    ('joint_5 velocity 17 rad/s (and 1 more)', 'none')
    >>> cell_text(["joint_5 velocity 17 rad/s"]), cell_text([0.5, 2])
    ('joint_5 velocity 17 rad/s', '[0.5, 2]')
    """
    value = plain(value)
    if isinstance(value, list) and value and all(isinstance(v, str) and " " in v for v in value):
        more = f" (and {len(value) - 1} more)" if len(value) > 1 else ""
        return prose(value[0]) + more
    return short_text(value, EVIDENCE_DIGITS)


def short_text(value: Any, digits: int = EVIDENCE_DIGITS) -> str:
    """A plain value as text with ``digits`` significant digits, every entry kept
    (lists longer than :data:`MAX_LIST` show their head and their last entry).

    >>> short_text([0.123456, 2, True, None]), short_text({"a": 1.5}), short_text([])
    ('[0.1235, 2, yes, none]', '{a: 1.5}', 'none')
    """
    value = plain(value)
    if isinstance(value, list) and not value:
        return NONE_WORD
    if value in ("nan", "inf", "-inf"):
        return fmt_number(float(value))
    if isinstance(value, list):
        items = [short_text(v, digits) for v in value]
        if len(items) > MAX_LIST:
            items = items[:MAX_LIST - 1] + ["…", items[-1]]
        return "[" + ", ".join(items) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k}: {short_text(v, digits)}" for k, v in value.items()) + "}"
    if isinstance(value, float):
        return fmt_number(value, digits)
    if value is None:
        return NONE_WORD
    return prose(fmt_number(value, digits))


def method_notes(entries, name) -> dict[str, str]:
    """Each claim's or check's method by id, said once: a repeat points back.

    ``name(entry)`` is how a repeat names the first entry with that method.

    >>> from robocheck.analyses.core.result import Check
    >>> checks = [Check("a", "", True, "grid"), Check("b", "", True, "grid"), Check("c", "", True, "")]
    >>> method_notes(checks, lambda c: c.id)
    {'a': 'grid', 'b': 'as for a above', 'c': ''}
    """
    first: dict[str, Any] = {}
    out = {}
    for e in entries:
        if e.method and e.method in first:
            out[e.id] = f"as for {name(first[e.method])} above"
        else:
            first.setdefault(e.method, e)
            out[e.id] = e.method
    return out


#: the evidence key under which a claim keeps the official solution's printed form
OFFICIAL_KEY = "exam"


def official_form(evidence: dict[str, Any]):
    """The official solution's printed form of a claim as a sympy object, or None.

    >>> from robocheck.analyses.core.symbols import m2, q2
    >>> official_form({"exam": m2*q2**2}), official_form({"exam": "m2*q2**2"})
    (m2*q2**2, None)
    """
    return as_math(evidence.get(OFFICIAL_KEY)) if OFFICIAL_KEY in evidence else None


def without_official(evidence: dict[str, Any]) -> dict[str, Any]:
    """The evidence minus the printed form shown beside the statement."""
    if official_form(evidence) is None:
        return evidence
    return {k: v for k, v in evidence.items() if k != OFFICIAL_KEY}
