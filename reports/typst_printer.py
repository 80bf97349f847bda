"""A sympy printer producing Typst math markup (the body of ``$ ... $``).

The printer has the shape of sympy's own printers: a
:class:`~sympy.printing.printer.Printer` subclass that dispatches on type
through ``_print_<ClassName>`` methods, with a closed, validated settings
dict.  Symbol names follow :func:`reports.notation.split_name`, so the PDF
shows the same notation as the HTML report (dots over q, subscripts).

Choices, so the output reads like sympy's LaTeX:

* functions are printed with parentheses, ``sin(q_1)``; powers of the named
  operators go on the operator, ``sin^2(q_1)``; ``exp(x)`` prints as
  ``e^x``; ``log`` stays ``log`` (natural logarithm, as in sympy's LaTeX);
* ``1/x``, ``x**-n`` and rational coefficients become fractions
  ``(num)/(den)`` (Typst drops the outer parentheses of a fraction);
* matrices are ``mat(delim: "(", a, b; c, d)``; column vectors too; a cell
  holding a fraction is set in display style (``display(...)``) so it
  reads at full size;
* an N-dimensional array of rank 1 or 2 prints as a bracketed ``mat``; an
  array of rank k >= 3 prints as a bracketed row of its rank-(k-1) slices
  ``A[0, ...], A[1, ...], ...`` (so a rank-3 array of Christoffel symbols
  reads as a row of matrices, one per first index);
* text that is not mathematics (multi-letter names, fallbacks for types the
  printer does not know) is a Typst string literal, escaped by
  :func:`typst_string`, so it can never turn into markup or code.

Examples
--------
>>> from robocheck.analyses.core.symbols import q1, q2, dq1, ddq2, d_c2, m2, Tmax
>>> typst(q1**2)
'q_1^2'
>>> typst(m2*d_c2*dq1**2)
'd_(c 2) dot(q)_1^2 m_2'
>>> import sympy as sp
>>> typst(sp.sin(q1) / (1 + q2))
'(sin(q_1))/(q_2 + 1)'
>>> typst(sp.Matrix([[1, q1], [0, ddq2]]))
'mat(delim: "(", 1, q_1; 0, dot.double(q)_2)'
>>> typst(Tmax - sp.Rational(1, 2))
'T_"max" - 1/2'
"""

from __future__ import annotations

import math
import re
from typing import Any

from sympy.printing.precedence import PRECEDENCE, precedence_traditional
from sympy.printing.printer import Printer

from robocheck.reports.notation import GREEK, is_word, script_parts, signed_sum, split_name

__all__ = ["GREEK", "TypstPrinter", "typst", "typst_string"]

#: sympy function name -> Typst math operator (upright, built into Typst)
OPERATORS = {
    "sin": "sin", "cos": "cos", "tan": "tan", "cot": "cot", "sec": "sec",
    "csc": "csc", "sinh": "sinh", "cosh": "cosh", "tanh": "tanh", "coth": "coth",
    "sech": "sech", "csch": "csch", "asin": "arcsin", "acos": "arccos",
    "atan": "arctan", "log": "log", "ln": "ln", "det": "det", "arg": "arg",
    "gcd": "gcd", "lcm": "lcm", "im": "im", "re": "re",
}

#: allowed values of the ``mat_delim`` setting ("" means no delimiter)
MAT_DELIMS = ("(", "[", "{", "|", "||", "")

_CONTROL = re.compile(r"[\x00-\x08\x0b-\x1f\x7f-\x9f\u2028\u2029]")
_TOKEN = re.compile(r"[A-Za-z]+|\d+|.", re.S)
_INT = re.compile(r"^\d+$")


def typst_string(text: Any) -> str:
    """``text`` as a Typst string literal (valid in markup, code and math).

    Backslashes and double quotes are escaped; newlines and tabs become
    spaces and other control characters are dropped, so the literal is
    always one line and the text can never become markup.

    >>> typst_string('say "hi" \\\\ #import')
    '"say \\\\"hi\\\\" \\\\\\\\ #import"'
    >>> typst_string("two\\nlines")
    '"two lines"'
    """
    s = str(text).replace("\r\n", " ").replace("\n", " ").replace("\r", " ").replace("\t", " ")
    s = _CONTROL.sub("", s)
    s = s.replace("\\", "\\\\").replace('"', '\\"')
    return f'"{s}"'


#: a power of numbers whose exponent is above this is never evaluated by the printer
HUGE_EXPONENT = 64


def _huge_power(expr) -> bool:
    """Whether ``expr`` holds an unevaluated power of numbers that sympy would compute if
    the printer rearranged the expression (``-expr``, ``fraction``): ``5**(3**40)`` is an
    integer of 10^19 bits.  Printed as written instead, its size is its text's.

    >>> import sympy as sp
    >>> _huge_power(sp.Mul(2, sp.Pow(5, sp.Pow(3, 40, evaluate=False), evaluate=False), evaluate=False))
    True
    >>> _huge_power(sp.Symbol("x") * sp.Integer(5)**2)
    False
    """
    from sympy import Pow

    for p in expr.atoms(Pow):
        if p.free_symbols:
            continue
        if not p.exp.is_Number:
            return True
        try:
            if abs(float(p.exp)) > HUGE_EXPONENT:
                return True
        except (OverflowError, TypeError):
            return True
    return False


def _group(s: str) -> str:
    """Wrap ``s`` in parentheses unless it is one token (for ``^``, ``/``)."""
    if _INT.match(s) or re.match(r"^[A-Za-z]$", s) or s in GREEK:
        return s
    return f"({s})"


class TypstPrinter(Printer):
    """Print sympy expressions as Typst math.

    Settings (all optional, validated):

    ``mat_delim``
        delimiter of matrices, one of ``"("`` (default), ``"["``, ``"{"``,
        ``"|"``, ``"||"`` or ``""`` for none.
    ``fold_short_frac``
        print ``a/b`` with a short denominator inline (``a slash b``).
    ``symbol_names``
        dict ``Symbol -> Typst text`` overriding the display of a symbol;
        the text is trusted (it comes from code, never from input).
    ``float_digits``
        significant digits of floats (None: all that sympy keeps).
    ``order``
        term order, as in sympy's printers (None: sympy's default).

    >>> TypstPrinter({"colour": "red"})
    Traceback (most recent call last):
    ...
    TypeError: unknown Typst printer setting 'colour'; valid settings: float_digits, fold_short_frac, mat_delim, order, symbol_names
    """

    printmethod = "_typst"

    _default_settings: dict[str, Any] = {
        "mat_delim": "(",
        "fold_short_frac": False,
        "symbol_names": {},
        "float_digits": None,
        "order": None,
    }

    def __init__(self, settings: dict[str, Any] | None = None):
        settings = dict(settings or {})
        valid = ", ".join(sorted(self._default_settings))
        for key in settings:
            if key not in self._default_settings:
                raise TypeError(f"unknown Typst printer setting {key!r}; valid settings: {valid}")
        if settings.get("mat_delim", "(") not in MAT_DELIMS:
            raise ValueError(f"mat_delim must be one of {MAT_DELIMS!r}, "
                             f"got {settings['mat_delim']!r}")
        if not isinstance(settings.get("fold_short_frac", False), bool):
            raise ValueError("fold_short_frac must be True or False")
        names = settings.get("symbol_names", {})
        if not isinstance(names, dict) or not all(isinstance(v, str) for v in names.values()):
            raise ValueError("symbol_names must be a dict mapping symbols to Typst text")
        digits = settings.get("float_digits")
        if digits is not None and (isinstance(digits, bool) or not isinstance(digits, int)
                                   or not 1 <= digits <= 17):
            raise ValueError(f"float_digits must be None or an integer 1..17, got {digits!r}")
        super().__init__(settings)

    # -- helpers ----------------------------------------------------------
    def parenthesize(self, item, level: int, strict: bool = False) -> str:
        """Print ``item``, in parentheses if it binds looser than ``level``."""
        prec = precedence_traditional(item)
        if prec < level or (not strict and prec <= level):
            return f"({self._print(item)})"
        return self._print(item)

    def name(self, name: str) -> str:
        """Typst for a name, following :func:`~robocheck.reports.notation.split_name`.

        >>> p = TypstPrinter()
        >>> [p.name(n) for n in ("dq1", "ddq2", "d_c2", "I1", "alpha", "Tmax", "g0")]
        ['dot(q)_1', 'dot.double(q)_2', 'd_(c 2)', 'I_1', 'alpha', 'T_"max"', 'g_0']
        >>> [p.name(n) for n in ("q_2,max^*", "rho^*", "h_rod", "q_2,max,rod^(1)")]
        ['q_(2, "max")^*', 'rho^*', 'h_"rod"', 'q_(2, "max", "rod")^((1))']
        >>> p.name("speed")
        '"speed"'
        """
        dots, base, sub, sup = split_name(name)
        body = self._word(base, italic_single=True)
        if dots == 1:
            body = f"dot({body})"
        elif dots == 2:
            body = f"dot.double({body})"
        if sub:
            body += "_" + self._script(sub)
        if sup:
            body += "^" + self._script(sup)
        return body

    def _script(self, script: str) -> str:
        """A sub- or superscript: comma-separated parts of indices and upright words."""
        parts = [re.sub(r"\( | \)", lambda m: m.group(0).strip(),
                        " ".join(self._script_token(tok) for tok in part))
                 for part in script_parts(script)]
        text = ", ".join(parts)
        simple = len(parts) == 1 and re.fullmatch(r"""\w+|"\w+"|[*'+-]""", text)
        return text if simple else f"({text})"

    def _script_token(self, tok: str) -> str:
        if tok in ("*", "'", "+", "-", "(", ")"):
            return tok  # math as Typst reads it: asterisk, prime, signs, parentheses
        if is_word(tok) or not tok.isalnum():
            return typst_string(tok)
        return self._word(tok, italic_single=True)

    @staticmethod
    def _word(word: str, italic_single: bool) -> str:
        if len(word) == 1 and word.isascii() and word.isalpha():
            return word
        if _INT.match(word) or word in GREEK:
            return word
        return typst_string(word)

    def _number(self, text: str) -> str:
        """Typst for a decimal number text such as ``'-1.5e-07'``."""
        mant, _, exp = text.lower().partition("e")
        if not exp:
            return mant
        exp_int = int(exp)
        return f"{mant} times 10^({exp_int})" if exp_int < 0 else f"{mant} times 10^{exp_int}"

    def _float_text(self, value: float, fallback: str) -> str:
        if math.isnan(value):
            return '"NaN"'
        if math.isinf(value):
            return "oo" if value > 0 else "-oo"
        digits = self._settings["float_digits"]
        return self._number(format(value, f".{digits}g") if digits else fallback)

    def emptyPrinter(self, expr) -> str:
        """Types without a printing method: their ``str()`` as escaped text."""
        return typst_string(str(expr))

    # -- atoms ------------------------------------------------------------
    def _print_Symbol(self, expr) -> str:
        names = self._settings["symbol_names"]
        if expr in names:
            return names[expr]
        return self.name(expr.name)

    _print_Dummy = _print_Symbol

    def _print_MatrixSymbol(self, expr) -> str:
        return f"bold({self.name(expr.name)})"

    def _print_Integer(self, expr) -> str:
        return self._print_int(int(expr.p))

    def _print_int(self, expr) -> str:
        if abs(expr).bit_length() > 1000:  # ~300 digits: Python refuses str() of huge ints
            import mpmath

            return self._number(mpmath.nstr(mpmath.mpf(expr), 15))
        return str(expr)

    def _print_Rational(self, expr) -> str:
        if expr.q == 1:
            return str(expr.p)
        sign = "-" if expr.p < 0 else ""
        if self._settings["fold_short_frac"]:
            return f"{sign}{abs(expr.p)} slash {expr.q}"
        return f"{sign}{abs(expr.p)}/{expr.q}"

    def _print_Float(self, expr) -> str:
        from sympy.printing.str import StrPrinter

        return self._float_text(float(expr), StrPrinter({"full_prec": False})._print(expr))

    def _print_float(self, expr) -> str:
        return self._float_text(float(expr), repr(float(expr)))

    def _print_bool(self, expr) -> str:
        return '"true"' if expr else '"false"'

    def _print_str(self, expr) -> str:
        return typst_string(expr)

    def _print_BooleanTrue(self, expr) -> str:
        return '"true"'

    def _print_BooleanFalse(self, expr) -> str:
        return '"false"'

    def _print_Pi(self, expr) -> str:
        return "pi"

    def _print_Exp1(self, expr) -> str:
        return "e"

    def _print_ImaginaryUnit(self, expr) -> str:
        return "i"

    def _print_EulerGamma(self, expr) -> str:
        return "gamma"

    def _print_Infinity(self, expr) -> str:
        return "oo"

    def _print_NegativeInfinity(self, expr) -> str:
        return "-oo"

    def _print_ComplexInfinity(self, expr) -> str:
        return "tilde(oo)"

    def _print_NaN(self, expr) -> str:
        return '"NaN"'

    # -- arithmetic -------------------------------------------------------
    def add_terms(self, expr) -> list[str]:
        """The terms of a sum, each with its sign (``"- 2 q_2"``), first unsigned.

        Joined with spaces they give :meth:`_print_Add`; the PDF report uses
        them to break a long sum over several lines.

        >>> from robocheck.analyses.core.symbols import q1, q2
        >>> TypstPrinter().add_terms(q1 - 2*q2 + 1)
        ['q_1', '- 2 q_2', '+ 1']
        """
        # a matrix sum keeps the order it was built in
        terms = list(expr.args) if getattr(expr, "is_MatAdd", False) else \
            self._as_ordered_terms(expr, order=self._settings["order"])
        out: list[str] = []
        for i, term in enumerate(terms):
            text = self._print(term)
            negative = text.startswith("-")
            if negative:
                text = text[1:].lstrip()
            if precedence_traditional(term) < PRECEDENCE["Add"] or term.is_Add:
                text = f"({text})"
            if i == 0:
                out.append(f"-{text}" if negative else text)
            else:
                out.append(f"- {text}" if negative else f"+ {text}")
        return out

    def _print_Add(self, expr) -> str:
        return " ".join(self.add_terms(expr))

    def _needs_mul_parens(self, factor, first: bool) -> bool:
        if factor.is_Mul:
            return not first and factor.could_extract_minus_sign()
        if precedence_traditional(factor) < PRECEDENCE["Mul"]:
            return True
        return bool(factor.is_Relational or factor.is_Piecewise)

    def _print_factors(self, factors) -> str:
        out = ""
        for i, f in enumerate(factors):
            text = self._print(f)
            if self._needs_mul_parens(f, first=(i == 0)):
                text = f"({text})"
            if out:
                # two numbers side by side would read as one: put a dot between
                out += " dot " if (out[-1].isdigit() and (text[0].isdigit() or text[0] == "-")) else " "
            out += text
        return out

    def _print_Mul(self, expr) -> str:
        from sympy import Number, S
        from sympy.simplify import fraction

        args = expr.args
        if args and (args[0] is S.One or any(isinstance(a, Number) for a in args[1:])):
            return self._print_factors(args)  # unevaluated: keep every factor
        if _huge_power(expr):  # negating or splitting it would evaluate a power of numbers
            return self._print_factors(args)
        sign = ""
        if expr.could_extract_minus_sign():
            expr = -expr
            sign = "-"
            if expr.is_Add:
                return f"-({self._print(expr)})"
        numer, denom = fraction(expr, exact=True)

        def convert(e) -> str:
            if not e.is_Mul:
                return self.parenthesize(e, PRECEDENCE["Mul"], strict=True) \
                    if self._needs_mul_parens(e, first=True) else self._print(e)
            factors = e.as_ordered_factors() if self._settings["order"] not in ("old", "none") \
                else list(e.args)
            return self._print_factors(factors)

        if denom is S.One:
            body = convert(expr)
        else:
            # no parentheses of our own: Typst drops one pair around num and den
            snum = convert(numer) if numer.is_Mul else self._print(numer)
            sden = convert(denom) if denom.is_Mul else self._print(denom)
            if self._settings["fold_short_frac"] and len(sden.split()) == 1 and "^" not in sden:
                if self._needs_mul_parens(numer, first=False) or numer.is_Add:
                    snum = f"({snum})"
                body = f"{snum} slash {sden}"
            else:
                body = f"{_group(snum)}/{_group(sden)}"
        if sign and body.startswith("-"):
            body = f"({body})"
        return sign + body

    def _print_Pow(self, expr) -> str:
        from sympy import Float, Pow

        base, exp = expr.base, expr.exp
        if exp.is_Rational and base.is_commutative:
            p, q = int(exp.p), int(exp.q)
            if abs(p) == 1 and q != 1:
                inner = self._print(base)
                root = f"sqrt({inner})" if q == 2 else f"root({q}, {inner})"
                return f"1/{root}" if p < 0 else root
            if p < 0:
                if base == 1:
                    return f"1^({self._print(exp)})"
                den = self._print(Pow(base, -exp, evaluate=False)) if exp != -1 \
                    else self._print(base)
                if exp == -1 and precedence_traditional(base) < PRECEDENCE["Mul"]:
                    den = f"({den})"
                return f"1/{_group(den)}"
        if self._is_operator_call(base):
            return self._print_Function(base, exp=self._print(exp))
        if isinstance(base, Float) or (base.is_Number and base.is_negative):
            sbase = f"({self._print(base)})"
        else:
            # non-strict: a power of a power keeps its parentheses, (x^2)^3
            sbase = self.parenthesize(base, PRECEDENCE["Pow"], strict=False)
        return f"{sbase}^{_group(self._print(exp))}"

    def _print_exp(self, expr) -> str:
        return f"e^{_group(self._print(expr.args[0]))}"

    # -- functions --------------------------------------------------------
    def _is_operator_call(self, expr) -> bool:
        from sympy import Function

        return isinstance(expr, Function) and type(expr).__name__ in OPERATORS

    def _args(self, args) -> str:
        return ", ".join(self._print(a) for a in args)

    def _print_Function(self, expr, exp: str | None = None) -> str:
        fname = type(expr).__name__
        if fname in OPERATORS:
            head = OPERATORS[fname]
            if exp is not None:
                return f"{head}^{_group(exp)}({self._args(expr.args)})"
            return f"{head}({self._args(expr.args)})"
        base = split_name(fname)[1]
        if re.match(r"^[A-Za-z][A-Za-z0-9_,^*()'+-]*$", fname) and (len(base) == 1 or base in GREEK):
            head = self.name(fname)
        else:
            head = f"op({typst_string(fname)})"
        gap = " " if ("_" in head or "^" in head or head.startswith("op(")) else ""
        text = f"{head}{gap}({self._args(expr.args)})"
        return f"{text}^{_group(exp)}" if exp is not None else text

    def _print_Norm(self, expr) -> str:
        return f"norm({self._print(expr.args[0])})"

    def _print_Abs(self, expr) -> str:
        return f"abs({self._print(expr.args[0])})"

    def _print_Min(self, expr) -> str:
        return f"min({self._args(expr.args)})"

    def _print_Max(self, expr) -> str:
        return f"max({self._args(expr.args)})"

    def _print_floor(self, expr) -> str:
        return f"floor({self._print(expr.args[0])})"

    def _print_ceiling(self, expr) -> str:
        return f"ceil({self._print(expr.args[0])})"

    def _print_sign(self, expr) -> str:
        return f'op("sgn")({self._print(expr.args[0])})'

    def _print_atan2(self, expr) -> str:
        return f'op("atan2")({self._args(expr.args)})'

    def _print_Derivative(self, expr) -> str:
        from sympy.printing.conventions import requires_partial

        d = "partial" if requires_partial(expr.expr) else "dif"
        den, order = [], 0
        for var, n in reversed(expr.variable_count):
            order += int(n)
            v = self._print(var)
            den.append(f"{d} {v}" if n == 1 else f"{d} {_group(v)}^{_group(self._print(n))}")
        num = d if order == 1 else f"{d}^{order}"
        inner = self.parenthesize(expr.expr, PRECEDENCE["Mul"], strict=True)
        return f"({num})/({' '.join(den)}) {inner}"

    def _print_Subs(self, expr) -> str:
        body, old, new = expr.args
        pairs = ", ".join(f"{self._print(o)} = {self._print(n)}" for o, n in zip(old, new))
        return f"lr(({self._print(body)}) |)_({pairs})"

    def _print_Limit(self, expr) -> str:
        e, z, z0, direction = expr.args
        target = self._print(z0)
        if str(direction) in ("+", "-") and not z0.is_infinite:
            target = f"{_group(target)}^{str(direction)}"
        return f"lim_({self._print(z)} -> {target}) {self.parenthesize(e, PRECEDENCE['Mul'])}"

    def _print_Integral(self, expr) -> str:
        out = ""
        for lim in reversed(expr.limits):
            out += "integral"
            if len(lim) == 3:
                out += f"_{_group(self._print(lim[1]))}^{_group(self._print(lim[2]))}"
            out += " "
        body = self.parenthesize(expr.function, PRECEDENCE["Mul"], strict=True)
        dvars = " ".join(f"dif {self._print(lim[0])}" for lim in expr.limits)
        return f"{out}{body} {dvars}"

    def _print_Sum(self, expr) -> str:
        out = ""
        for var, lo, hi in reversed(expr.limits):
            out += f"sum_({self._print(var)} = {self._print(lo)})^{_group(self._print(hi))} "
        return out + self.parenthesize(expr.function, PRECEDENCE["Mul"], strict=True)

    # -- relations and logic ----------------------------------------------
    _REL = {"==": "=", "!=": "!=", "<": "<", "<=": "<=", ">": ">", ">=": ">="}

    def _print_Relational(self, expr) -> str:
        op = self._REL.get(expr.rel_op)
        if op is None:
            return self.emptyPrinter(expr)
        return f"{self._print(expr.lhs)} {op} {self._print(expr.rhs)}"

    _print_Equality = _print_Relational
    _print_Unequality = _print_Relational

    def _print_And(self, expr) -> str:
        chain = chained(expr)
        if chain:
            a, op1, x, op2, b = chain
            return f"{self._print(a)} {op1} {self._print(x)} {op2} {self._print(b)}"
        return " ∧ ".join(self.parenthesize(a, PRECEDENCE["And"]) for a in expr.args)

    def _print_Or(self, expr) -> str:
        return " ∨ ".join(self.parenthesize(a, PRECEDENCE["Or"]) for a in expr.args)

    def _print_Not(self, expr) -> str:
        return f"¬ {self.parenthesize(expr.args[0], PRECEDENCE['Not'])}"

    def _print_Piecewise(self, expr) -> str:
        rows = []
        for e, c in expr.args:
            cond = '"otherwise"' if c == True else f'"if" {self._print(c)}'  # noqa: E712
            rows.append(f"{self._print(e)} & {cond}")
        return f"cases({', '.join(rows)})"

    # -- matrix expressions (the laws of Exercise 2) ------------------------
    # Printed in the order they were built (``evaluate=False``), as a book
    # writes a law, never re-sorted.
    def _print_MatAdd(self, expr) -> str:
        return signed_sum([f"({self._print(t)})" if isinstance(t, type(expr)) else self._print(t)
                           for t in expr.args])

    def _print_MatMul(self, expr) -> str:
        from sympy import MatAdd

        args = list(expr.args)
        sign = ""
        if args and args[0] == -1:
            sign, args = "-", args[1:]
        parts = [f"({self._print(a)})" if isinstance(a, MatAdd) else self._print(a) for a in args]
        return sign + " ".join(parts)

    def _matrix_power(self, base, exp: str) -> str:
        text = self._print(base)
        if not getattr(base, "is_symbol", False) and not base.is_Symbol and \
                type(base).__name__ != "MatrixSymbol":
            text = f"({text})"
        return f"{text}^{exp}"

    def _print_Inverse(self, expr) -> str:
        return self._matrix_power(expr.arg, "(-1)")

    def _print_Transpose(self, expr) -> str:
        return self._matrix_power(expr.arg, "T")

    def _print_Identity(self, expr) -> str:
        return "bold(I)"

    def _print_TimeIntegral(self, expr) -> str:
        return f"integral_0^t ({self._print(expr.args[0])}) dif s"

    # -- containers -------------------------------------------------------
    def _print_Tuple(self, expr) -> str:
        return f"({self._args(expr)})"

    _print_tuple = _print_Tuple
    _print_list = _print_Tuple

    def _cell(self, entry) -> str:
        # Typst sets matrix cells in text style: keep fractions and nested
        # matrices full size
        text = self._print(entry)
        return f"display({text})" if ("/" in text or "mat(" in text) else text

    def _mat(self, rows, delim: str) -> str:
        d = "#none" if delim == "" else typst_string(delim)
        body = "; ".join(", ".join(self._cell(c) for c in row) for row in rows)
        return f"mat(delim: {d}, {body})" if body else f"mat(delim: {d})"

    def _print_MatrixBase(self, expr) -> str:
        rows = [[expr[i, j] for j in range(expr.cols)] for i in range(expr.rows)]
        return self._mat(rows, self._settings["mat_delim"])

    def _print_NDimArray(self, expr) -> str:
        shape = expr.shape
        if len(shape) == 0:
            return self._print(expr[()])
        if len(shape) == 1:
            return self._mat([[expr[i] for i in range(shape[0])]], "[")
        if len(shape) == 2:
            return self._mat([[expr[i, j] for j in range(shape[1])] for i in range(shape[0])], "[")
        slices = [expr[(i,) + tuple(slice(None) for _ in shape[1:])] for i in range(shape[0])]
        return f'mat(delim: "[", {", ".join(self._cell(s) for s in slices)})'

    def _print_ndarray(self, expr) -> str:
        from sympy import Array

        return self._print(Array(expr.tolist()))


_LESS = {"<": "<", "<=": "<="}


def chained(expr):
    """``a < x`` and ``x <= b`` as the chain ``(a, "<", x, "<=", b)``, else None.

    >>> import sympy as sp
    >>> a, x, b = sp.symbols("a x b")
    >>> chained(sp.And(a <= x, x < b, evaluate=False))
    (a, '<=', x, '<', b)
    """
    if len(expr.args) != 2:
        return None
    sides = []
    for rel in expr.args:
        op = getattr(rel, "rel_op", None)
        if op in _LESS:
            sides.append((rel.lhs, op, rel.rhs))
        elif op in (">", ">="):
            sides.append((rel.rhs, op.replace(">", "<"), rel.lhs))
        else:
            return None
    for (a, op1, x), (y, op2, b) in (sides, sides[::-1]):
        if x == y:
            return a, op1, x, op2, b
    return None


def typst(expr, **settings) -> str:
    """Typst math markup for ``expr`` (like :func:`sympy.latex`).

    >>> import sympy as sp
    >>> from robocheck.analyses.core.symbols import q1, alpha, g0
    >>> typst(sp.sin(q1)**2 + g0*sp.cos(alpha))
    'g_0 cos(alpha) + sin^2(q_1)'
    >>> typst(sp.Float(2.5e-7), float_digits=6)
    '2.5 times 10^(-7)'
    """
    return TypstPrinter(settings).doprint(expr)
