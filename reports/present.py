"""Presentation helpers shared by every format: numbers, statuses, evidence.

Decide what to show first (here), then render it (in each exporter), so all
formats say the same thing.
"""

from __future__ import annotations

import math
from typing import Any

from robocheck.analyses.core.result import Check, Claim, Verdict, plain

STATUS_LABEL = {True: "pass", False: "FAIL", None: "undecided"}


def check_status(check: Check) -> str:
    """``"pass"``, ``"FAIL"`` or ``"undecided"``."""
    return STATUS_LABEL[check.passed]



def fmt_number(x: Any, digits: int = 6) -> str:
    """A number for people: ``%.6g``, integers as integers.

    >>> fmt_number(0.1 + 0.2), fmt_number(3), fmt_number(1e-12), fmt_number(float("nan"))
    ('0.3', '3', '1e-12', 'nan')
    """
    if isinstance(x, bool):
        return str(x).lower()
    if isinstance(x, int):
        return str(x)
    if isinstance(x, float):
        if math.isnan(x):
            return "nan"
        if math.isinf(x):
            return "inf" if x > 0 else "-inf"
        return f"{x:.{digits}g}"
    return str(x)


def fmt_value(value: Any, max_items: int = 8) -> str:
    """Any plain value as short text; long lists are cut with an ellipsis.

    >>> fmt_value([1.0, 2.5, [3, 4]])
    '[1, 2.5, [3, 4]]'
    >>> fmt_value(list(range(20)), max_items=3)
    '[0, 1, 2, … (20 items)]'
    """
    value = plain(value)
    if isinstance(value, list):
        items = [fmt_value(v, max_items) for v in value[:max_items]]
        if len(value) > max_items:
            items.append(f"… ({len(value)} items)")
        return "[" + ", ".join(items) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k}: {fmt_value(v, max_items)}" for k, v in value.items()) + "}"
    if isinstance(value, float):
        return fmt_number(value)
    if value is None:
        return "–"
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
    counts = {"pass": 0, "FAIL": 0, "undecided": 0}
    for c in checks:
        counts[check_status(c)] += 1
    return counts
