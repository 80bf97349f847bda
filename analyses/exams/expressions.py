"""Expressions of a result or a pack read back and compared as mathematics.

A baseline result or an exam pack is untrusted text: its expressions are read by the
answers' safe parser (:func:`~robocheck.analyses.grading.parse.parse_expression`, never
``sympify``) and compared by :func:`~robocheck.analyses.core.compare.equivalent` over
the exam's domain.  The reports (``robocheck diff``, the evidence they typeset) call
these rather than the grader.

>>> compare_expressions("2*q2", "q2 + q2", 2.0)
('rewritten, the same expression', False, '')
>>> compare_expressions("m2*q2", "m2*q2**2", 2.0)
('changed: new - old = m2*q2**2 - m2*q2', True, 'm2*q2**2 - m2*q2')
"""

from __future__ import annotations


def read_expression(text: str):
    """``text`` as a sympy object by the safe parser; ``ParseError`` (a ``ValueError``)
    if it refuses it."""
    from robocheck.analyses.grading.parse import parse_expression

    return parse_expression(text)


def read_expression_or_none(text: str):
    """:func:`read_expression`, or None for text it refuses or cannot build."""
    from robocheck.analyses.grading.parse import ParseError

    try:
        return read_expression(text)
    except (ParseError, ValueError, TypeError, RecursionError):
        return None


def difference(a, b) -> str:
    """``b - a`` as text, cancelled where that is cheap.

    >>> from robocheck.analyses.core.symbols import m2, q2
    >>> difference(m2*q2**2, m2*q2**2 + m2)
    'm2'
    """
    import sympy as sp

    try:
        d = b - a
        if isinstance(d, sp.MatrixBase):
            d = d.applyfunc(lambda e: sp.cancel(e) if sp.count_ops(e) <= 200 else e)
        elif sp.count_ops(d) <= 200:
            d = sp.cancel(d)
    except (TypeError, ValueError, sp.ShapeError, sp.PolynomialError) as exc:
        return f"(not computed: {exc.__class__.__name__})"
    return str(d)


def compare_expressions(old: str, new: str, budget: float) -> tuple[str, bool, str]:
    """(note, regression, new - old or "") for two expression texts that differ.

    Text the parser refuses is compared as text (a regression, since nothing shows they
    agree).  Otherwise equal or proved equal (within ``budget`` seconds) is no
    regression; a counterexample is one, shown with ``new - old``; numeric agreement
    without a proof is reported but no regression.
    """
    from robocheck.analyses.core.compare import equivalent
    from robocheck.analyses.grading.parse import ParseError
    from robocheck.analyses.rp.domain import exam_domain

    try:
        a, b = read_expression(old), read_expression(new)
    except ParseError as exc:
        return f"changed (compared as text: {exc.reason})", True, ""
    if a == b:
        return "rewritten, the same expression", False, ""
    ev = equivalent(a, b, exam_domain(), seed=0, budget=budget, hard_limit=True)
    if ev.equivalent:
        how = f"proved equal ({ev.proof})" if ev.proof else "equal after expansion"
        return f"rewritten, {how}", False, ""
    if ev.equivalent is None:
        return f"rewritten; agrees at {ev.points_tested} points, not proved ({ev.reason})", False, ""
    d = difference(a, b)
    return f"changed: new - old = {d}", True, d
