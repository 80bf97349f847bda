"""Exercise 2 laws: matrix expressions as a small typed tree, evaluated with numpy.

An answer such as ``J.T @ Lambda @ (ddx_d - Jdot @ dq) + g`` is parsed
(through :func:`~robocheck.analyses.grading.parse.read_tree`, never
evaluated as Python) into frozen dataclasses -- :class:`Name`,
:class:`Add`, :class:`Neg`, :class:`Scale`, :class:`MatMul`, :class:`Inv`,
:class:`Transpose` -- over the documented names (:func:`law_names`: the pack's), with
``@`` (or ``*``, as students write it: the laws hold no elementwise product) for the
matrix product, ``inv(X)``, ``X.T``, ``+ -``, ``*`` or ``/`` by a plain number.  A tree can be

- evaluated with :func:`evaluate` given ``name -> ndarray`` (vectors are
  columns; a 1-D array is taken as one), with shapes checked: a mismatch is
  a :class:`LawEvaluationError` naming the operands and shapes;
- printed back with :func:`law_text`, which parses to the same tree.

>>> law = parse_law("g + K_r @ r")
>>> law
Add(terms=(Name(name='g'), MatMul(factors=(Name(name='K_r'), Name(name='r')))))
>>> import numpy as np
>>> evaluate(law, {"g": np.ones(6), "K_r": 2 * np.eye(6), "r": np.arange(6.0)}).ravel()
array([ 1.,  3.,  5.,  7.,  9., 11.])
>>> evaluate(parse_law("J.T @ Lambda"), {"J": np.eye(6), "Lambda": np.eye(3)})
Traceback (most recent call last):
...
robocheck.analyses.grading.laws.LawEvaluationError: J.T @ Lambda: (6, 6) @ (3, 3)
"""

from __future__ import annotations

import ast
import difflib
from dataclasses import dataclass
from fractions import Fraction
from typing import Mapping, Union

import numpy as np

from robocheck.analyses.core.errors import RobocheckError
from robocheck.analyses.grading.parse import (ParseError, echo, literal_number, read_tree, refuse,
                                              refuse_node, refuse_operator)



def law_names() -> tuple[str, ...]:
    """The names an Exercise 2 answer may use: the symbols the exam pack's method declares
    (its notation), but the input the residual holds over a period (the commanded ``tau``,
    which a law defines); none when the pack declares no method.

    >>> law_names()[:4]
    ('M', 'C', 'g', 'tau_f')
    """
    from robocheck.analyses.exams import exam

    m = exam().method
    return () if m is None else tuple(n for n in m.symbols if n != m.residual.held)


class LawEvaluationError(RobocheckError):
    """A law that cannot be evaluated: shapes that do not match, a singular inverse, a missing value."""


@dataclass(frozen=True)
class Name:
    """A documented matrix or vector, e.g. ``Name("J_p")``."""

    name: str


@dataclass(frozen=True)
class Add:
    """The sum of ``terms`` (a difference is a sum with a :class:`Neg` term)."""

    terms: tuple


@dataclass(frozen=True)
class Neg:
    """``-arg``."""

    arg: "Law"


@dataclass(frozen=True)
class Scale:
    """``factor * arg``, ``factor`` a plain number (a :class:`fractions.Fraction`)."""

    factor: Fraction
    arg: "Law"


@dataclass(frozen=True)
class MatMul:
    """The matrix product of ``factors``, left to right."""

    factors: tuple


@dataclass(frozen=True)
class Inv:
    """``inv(arg)``, the inverse of a square matrix."""

    arg: "Law"


@dataclass(frozen=True)
class Transpose:
    """``arg.T``."""

    arg: "Law"


Law = Union[Name, Add, Neg, Scale, MatMul, Inv, Transpose]


def children(t) -> tuple:
    """The sub-laws of ``t`` (its terms, factors or argument; none for a name)."""
    if isinstance(t, Add):
        return t.terms
    if isinstance(t, MatMul):
        return t.factors
    if isinstance(t, (Neg, Scale, Inv, Transpose)):
        return (t.arg,)
    return ()


def _rebuilt(t, kids):
    if isinstance(t, Add):
        return Add(tuple(kids))
    if isinstance(t, MatMul):
        return MatMul(tuple(kids))
    if isinstance(t, Scale):
        return Scale(t.factor, kids[0])
    return type(t)(kids[0]) if kids else t


def rewrite(t, change):
    """``t`` with every node for which ``change`` gives a replacement replaced (top first)."""
    new = change(t)
    if new is not None:
        return new
    kids = children(t)
    return _rebuilt(t, [rewrite(c, change) for c in kids]) if kids else t


def count_nodes(t, match) -> int:
    """How many nodes of ``t`` ``match`` (a node that matches is not searched further)."""
    if match(t):
        return 1
    return sum(count_nodes(c, match) for c in children(t))


def dropped(t, term):
    """``t`` with ``term`` (or its negation) taken out of every sum that holds it: a law with
    that term missing (``t`` itself if no sum holds it).

    >>> law_text(dropped(parse_law("g + K_r @ r - D @ dq"), parse_law("D @ dq")))
    'g + K_r @ r'
    """
    def change(node):
        if not isinstance(node, Add):
            return None
        kept = tuple(rewrite(x, change) for x in node.terms
                     if x != term and not (isinstance(x, Neg) and x.arg == term))
        if len(kept) == len(node.terms):
            return None
        return kept[0] if len(kept) == 1 else Add(kept) if kept else node
    return rewrite(t, change)


def parse_law(text, names=None) -> Law:
    """An Exercise 2 answer as a :data:`Law` tree; :class:`~robocheck.analyses.grading.parse.ParseError` if refused.

    ``names`` are the names it may use (default the answers' :func:`law_names`; the
    reader of a pack's method gives the symbols it declares).

    >>> parse_law("M @ inv(J) @ (ddx_d - Jdot @ dq) + C @ dq + g + tau_f")  # doctest: +ELLIPSIS
    Add(terms=(MatMul(factors=(Name(name='M'), Inv(arg=Name(name='J')), Add(...))), ...))
    >>> parse_law("K_r * r") == parse_law("K_r @ r")  # * between matrices is their product
    True
    """
    node, source = read_tree(text)
    law = _LawBuilder(source, tuple(law_names() if names is None else names)).build(node)
    if isinstance(law, Fraction):
        raise ParseError(f"a law is a vector, not a number: {echo(source)}")
    return law


class _LawBuilder:
    """ast -> Law; plain numbers are carried as Fraction until they scale a matrix."""

    def __init__(self, source: str, names: tuple):
        self.source, self.names = source, names

    def build(self, node):
        method = getattr(self, "_" + type(node).__name__, None)
        if method is None:
            raise refuse_node(node, self.source)
        return method(node)

    def _Constant(self, node):
        return literal_number(node, self.source)

    def _Name(self, node):
        if node.id in self.names:
            return Name(node.id)
        if node.id == "inv":
            raise refuse(node, self.source, "inv is a function: write inv(X)")
        close = difflib.get_close_matches(node.id, self.names, n=1)
        hint = f"; did you mean {close[0]}?" if close else ""
        raise refuse(node, self.source, f"unknown name (not one of the exam's matrices){hint}")

    def _Attribute(self, node):
        if node.attr != "T":
            raise refuse(node, self.source, "attribute access not allowed (only X.T)")
        return Transpose(self._matrix(node.value))

    def _Call(self, node):
        if not (isinstance(node.func, ast.Name) and node.func.id == "inv"):
            raise refuse(node, self.source, "calls only to inv")
        if node.keywords or len(node.args) != 1 or isinstance(node.args[0], ast.Starred):
            raise refuse(node, self.source, "inv takes 1 argument")
        return Inv(self._matrix(node.args[0]))

    def _UnaryOp(self, node):
        if not isinstance(node.op, (ast.USub, ast.UAdd)):
            raise refuse_operator(node, node.op, self.source)
        arg = self.build(node.operand)
        if isinstance(node.op, ast.UAdd):
            return arg
        return -arg if isinstance(arg, Fraction) else Neg(arg)

    def _BinOp(self, node):
        a, b = self.build(node.left), self.build(node.right)
        op = node.op
        if isinstance(op, (ast.Add, ast.Sub)):
            if isinstance(a, Fraction) or isinstance(b, Fraction):
                raise refuse(node, self.source, "a number cannot be added to a matrix")
            right = Neg(b) if isinstance(op, ast.Sub) else b
            return Add(_terms(a) + _terms(right))
        if isinstance(op, ast.MatMult):
            return MatMul(_factors(self._law(a, node)) + _factors(self._law(b, node)))
        if isinstance(op, ast.Mult):
            if isinstance(a, Fraction) and isinstance(b, Fraction):
                return a * b
            if isinstance(a, Fraction) or isinstance(b, Fraction):
                factor, law = (a, b) if isinstance(a, Fraction) else (b, a)
                return _scale(factor, law)
            # the exam writes a product by juxtaposition and means the matrix product, as
            # a student's K_r*r does: there is no elementwise product in these laws
            return MatMul(_factors(a) + _factors(b))
        if isinstance(op, ast.Div):
            if not isinstance(b, Fraction) or b == 0:
                raise refuse(node, self.source, "/ only by a nonzero number; write inv(X) for an inverse")
            return a / b if isinstance(a, Fraction) else _scale(1 / b, a)
        raise refuse_operator(node, op, self.source, "; laws use @ + - inv(X) X.T")

    def _matrix(self, node):
        return self._law(self.build(node), node)

    def _law(self, value, node):
        if isinstance(value, Fraction):
            raise refuse(node, self.source, "a number where a matrix is expected")
        return value


def _scale(factor: Fraction, law: Law) -> Law:
    return Scale(factor * law.factor, law.arg) if isinstance(law, Scale) else Scale(factor, law)


def _terms(law: Law) -> tuple:
    return law.terms if isinstance(law, Add) else (law,)


def _factors(law: Law) -> tuple:
    return law.factors if isinstance(law, MatMul) else (law,)


# ---------------------------------------------------------------------------
# evaluation


def evaluate(law: Law, values: Mapping[str, np.ndarray]) -> np.ndarray:
    """The value of ``law`` for ``values`` (name -> array), shapes checked.

    Vectors are columns: a 1-D array of length n is taken as shape ``(n, 1)``;
    the result is 2-D.  Raises :class:`LawEvaluationError` naming the
    operands and their shapes, a singular inverse, or a name without value.

    >>> evaluate(parse_law("inv(K) @ r / 2"), {"K": 2 * np.eye(2), "r": np.array([4.0, 8.0])}).ravel()
    array([1., 2.])
    """
    if isinstance(law, Name):
        if law.name not in values:
            raise LawEvaluationError(f"no value for {law.name}")
        value = np.asarray(values[law.name], dtype=float)
        return value.reshape(-1, 1) if value.ndim == 1 else value
    if isinstance(law, Neg):
        return -evaluate(law.arg, values)
    if isinstance(law, Scale):
        return float(law.factor) * evaluate(law.arg, values)
    if isinstance(law, Transpose):
        return evaluate(law.arg, values).T
    if isinstance(law, Inv):
        return _inverse(law, evaluate(law.arg, values))
    if isinstance(law, Add):
        return _sum(law, [evaluate(t, values) for t in law.terms])
    if isinstance(law, MatMul):
        return _product(law, [evaluate(f, values) for f in law.factors])
    raise TypeError(f"not a law: {law!r}")


def _inverse(law: Inv, value: np.ndarray) -> np.ndarray:
    if value.shape[0] != value.shape[1]:
        raise LawEvaluationError(f"{law_text(law)}: inverse of a {value.shape} matrix")
    try:
        return np.linalg.inv(value)
    except np.linalg.LinAlgError:
        raise LawEvaluationError(f"{law_text(law)}: the matrix is singular") from None


def _sum(law: Add, values: list) -> np.ndarray:
    total = values[0]
    for term, value in zip(law.terms[1:], values[1:]):
        if value.shape != total.shape:
            shapes = " + ".join(str(v.shape) for v in values)
            raise LawEvaluationError(f"{law_text(law)}: {shapes}")
        total = total + value
    return total


def _product(law: MatMul, values: list) -> np.ndarray:
    result = values[0]
    for k, value in enumerate(values[1:], start=1):
        if result.shape[1] != value.shape[0]:
            left = law_text(MatMul(law.factors[:k])) if k > 1 else law_text(law.factors[0])
            raise LawEvaluationError(f"{left} @ {law_text(law.factors[k])}: "
                                     f"{result.shape} @ {value.shape}")
        result = result @ value
    return result


# ---------------------------------------------------------------------------
# printing

_SUM, _PRODUCT, _UNARY, _ATOM = range(4)


def law_text(law: Law) -> str:
    """The law as answer text, parenthesised only where needed; it parses back to ``law``.

    >>> law_text(parse_law("(I - J_p.T @ Lambda @ J_p @ inv(M)) @ tau_0"))
    '(I - J_p.T @ Lambda @ J_p @ inv(M)) @ tau_0'
    """
    return _text(law)[0]


def _text(law: Law) -> tuple[str, int]:
    if isinstance(law, Name):
        return law.name, _ATOM
    if isinstance(law, Inv):
        return f"inv({law_text(law.arg)})", _ATOM
    if isinstance(law, Transpose):
        return f"{_wrapped(law.arg, _ATOM)}.T", _ATOM
    if isinstance(law, Neg):
        return f"-{_wrapped(law.arg, _UNARY + 1)}", _UNARY
    if isinstance(law, Scale):
        f = law.factor
        number = str(f.numerator) if f.denominator == 1 else f"({f.numerator}/{f.denominator})"
        return f"{number}*{_wrapped(law.arg, _PRODUCT + 1)}", _PRODUCT
    if isinstance(law, MatMul):
        return " @ ".join([_wrapped(law.factors[0], _UNARY)]
                          + [_wrapped(f, _PRODUCT + 1) for f in law.factors[1:]]), _PRODUCT
    parts = [_wrapped(law.terms[0], _SUM + 1)]
    for term in law.terms[1:]:
        if isinstance(term, Neg):
            parts.append(f"- {_wrapped(term.arg, _SUM + 1)}")
        else:
            parts.append(f"+ {_wrapped(term, _SUM + 1)}")
    return " ".join(parts), _SUM


def _wrapped(law: Law, least: int) -> str:
    text, level = _text(law)
    return text if level >= least else f"({text})"
