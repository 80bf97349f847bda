"""How names are displayed: the one notation table of the MathML and Typst printers.

Machine output uses ``dq1``, ``ddq2``, ``d_c2``...; rendered output shows
dots over q and subscripts.  Quantity names (the left-hand sides a report
typesets, see :mod:`robocheck.analyses.core.symbols`) follow the same
grammar, ``[d|dd]base[_sub,sub...][^sup]``:

* ``dq1`` -> q̇_1, ``ddp_0`` or ``ddp0`` -> p̈_0 (one or two leading ``d``
  before ``q``, ``p``, ``r``, ``x`` or ``J`` are time derivatives: ``ddx_d``, ``dJ_p``);
* ``d_c2`` -> d_{c2}, ``I1`` -> I_1, ``Tmax`` -> T_max;
* ``q_2,max^*`` -> q*_{2,max}: subscript parts separated by commas, a
  superscript after ``^``;
* in a script, digits and single letters are italic indices; a word
  (``max``, ``rod``, ``Taylor``) reads upright;
* Greek names (``alpha``, ``rho``, ``Delta``) are the letters.

:func:`split_name` parses; :func:`latex_name` and
:meth:`robocheck.reports.typst_printer.TypstPrinter.name` render, so both
formats agree.
"""

from __future__ import annotations

import functools
import re

#: Greek letter names, as sympy and Typst spell them
GREEK = frozenset({
    "alpha", "beta", "gamma", "delta", "epsilon", "zeta", "eta", "theta", "iota",
    "kappa", "lambda", "mu", "nu", "xi", "omicron", "pi", "rho", "sigma", "tau",
    "upsilon", "phi", "chi", "psi", "omega", "Alpha", "Beta", "Gamma", "Delta",
    "Epsilon", "Zeta", "Eta", "Theta", "Iota", "Kappa", "Lambda", "Mu", "Nu", "Xi",
    "Omicron", "Pi", "Rho", "Sigma", "Tau", "Upsilon", "Phi", "Chi", "Psi", "Omega",
})

_DERIVED = re.compile(r"^(?P<dots>d{1,2})(?P<base>[qprxJ])(?P<index>\d*)(?:_(?P<sub>[^^]+))?$")
_EXAM = re.compile(r"^(?P<base>[qpr])(?P<index>\d+)$")
_SHORT = re.compile(r"^([A-Za-z])(\d+|max|min)$")
#: one token of a script: a number, a word, or any other character
SCRIPT_TOKEN = re.compile(r"[A-Za-z]+|\d+|\S")


def split_name(name: str) -> tuple[int, str, str, str]:
    """Split a name into (number of dots, base, subscript, superscript).

    >>> split_name("ddq2"), split_name("d_c2"), split_name("I1"), split_name("alpha")
    ((2, 'q', '2', ''), (0, 'd', 'c2', ''), (0, 'I', '1', ''), (0, 'alpha', '', ''))
    >>> split_name("Tmax"), split_name("g0"), split_name("dq"), split_name("ddp_0")
    ((0, 'T', 'max', ''), (0, 'g', '0', ''), (1, 'q', '', ''), (2, 'p', '0', ''))
    >>> split_name("q_2,max^*"), split_name("rho^*"), split_name("q_2^stat")
    ((0, 'q', '2,max', '*'), (0, 'rho', '', '*'), (0, 'q', '2', 'stat'))
    """
    name, _, sup = name.partition("^")
    m = _DERIVED.match(name)
    if m:
        sub = ",".join(s for s in (m.group("index"), m.group("sub") or "") if s)
        return len(m.group("dots")), m.group("base"), sub, sup
    m = _EXAM.match(name)
    if m:
        return 0, m.group("base"), m.group("index"), sup
    if "_" in name:
        base, _, sub = name.partition("_")
        return 0, base, sub, sup
    m = _SHORT.match(name)
    if m:
        return 0, m.group(1), m.group(2), sup
    return 0, name, "", sup


def script_parts(script: str) -> list[list[str]]:
    """The comma-separated parts of a script, each as its tokens.

    >>> script_parts("2,max"), script_parts("c2"), script_parts("(1)")
    ([['2'], ['max']], [['c', '2']], [['(', '1', ')']])
    """
    return [SCRIPT_TOKEN.findall(part) for part in script.split(",") if part]


def is_word(token: str) -> bool:
    """Whether a script token reads upright (a word of two or more letters, not Greek)."""
    return len(token) > 1 and token.isalpha() and token not in GREEK


@functools.lru_cache(maxsize=None)
def latex_name(name: str) -> str:
    """LaTeX for a name.

    >>> latex_name("dq1"), latex_name("d_c2"), latex_name("alpha"), latex_name("Fmax")
    ('\\\\dot{q}_{1}', 'd_{c2}', '\\\\alpha', 'F_{\\\\mathrm{max}}')
    >>> latex_name("q_2,max^*"), latex_name("Delta_-")
    ('q_{2,\\\\mathrm{max}}^{*}', '\\\\Delta_{-}')
    """
    from sympy.printing.latex import translate

    dots, base, sub, sup = split_name(name)
    if base in GREEK:
        body = translate(base)
    elif len(base) == 1 and base.isalnum() or base.isdigit():
        body = base
    else:
        body = rf"\mathrm{{{_latex_escape(base)}}}"
    if dots:
        body = rf"\{'d' * dots}ot{{{body}}}"
    if sub:
        body += f"_{{{_latex_script(sub)}}}"
    if sup:
        body += f"^{{{_latex_script(sup)}}}"
    return body


def _latex_script(script: str) -> str:
    from sympy.printing.latex import translate

    def token(tok: str) -> str:
        if tok in GREEK:
            return translate(tok)
        if is_word(tok):
            return rf"\mathrm{{{tok}}}"
        return tok if tok.isalnum() or tok in "*'+-()" else _latex_escape(tok)

    return ",".join("".join(token(t) for t in part) for part in script_parts(script))


_LATEX_SPECIAL = {"\\": r"\backslash ", "{": r"\{", "}": r"\}", "#": r"\#", "$": r"\$",
                  "%": r"\%", "&": r"\&", "_": r"\_", "~": r"\sim ", "^": r"\wedge "}


def _latex_escape(text: str) -> str:
    """Text of a name outside the grammar, with LaTeX's special characters escaped.

    >>> _latex_escape(r"\\input{x}")
    '\\\\backslash input\\\\{x\\\\}'
    """
    return "".join(_LATEX_SPECIAL.get(ch, ch) for ch in text)


def signed_sum(terms) -> str:
    """Printed terms joined in the order given, a leading minus as a subtraction.

    >>> signed_sum(["a", "-b", "c"])
    'a - b + c'
    """
    out = ""
    for i, text in enumerate(terms):
        if i == 0:
            out = text
        elif text.startswith("-"):
            out += f" - {text[1:].lstrip()}"
        else:
            out += f" + {text}"
    return out


def latex(expr) -> str:
    """LaTeX of ``expr`` (a sympy object) with the names of this table.

    >>> import sympy as sp
    >>> from robocheck.analyses.core.symbols import Norm, named
    >>> latex(named("c", sp.Symbol("q"), sp.Symbol("dq")))
    'c\\\\left(q, \\\\dot{q}\\\\right)'
    >>> latex(Norm(sp.Symbol("ddp_0"))**2)
    '\\\\left\\\\| \\\\ddot{p}_{0} \\\\right\\\\|^{2}'
    """
    return _latex_printer_class()({"mat_delim": "("}).doprint(expr)


@functools.lru_cache(maxsize=1)
def _latex_printer_class():
    """The printer class, built on first use so that importing this module stays light."""
    from sympy.printing.latex import LatexPrinter

    class NotationLatexPrinter(LatexPrinter):
        """sympy's LaTeX printer with symbol and function names from this table."""

        def _print_Symbol(self, expr, style="plain"):
            return latex_name(expr.name)

        def _print_Function(self, expr, exp=None):
            from sympy.core.function import AppliedUndef

            if not isinstance(expr, AppliedUndef):
                return super()._print_Function(expr, exp)
            args = ", ".join(self._print(a) for a in expr.args)
            text = rf"{latex_name(type(expr).__name__)}\left({args}\right)"
            return f"{text}^{{{exp}}}" if exp is not None else text

        def _print_MatrixSymbol(self, expr, style="plain"):
            return latex_name(expr.name)

        def _print_MatAdd(self, expr):
            # in the order built (evaluate=False), as a book writes a law
            return signed_sum([self._print(term) for term in expr.args])

        def _print_MatMul(self, expr):
            from sympy import MatAdd

            args = list(expr.args)
            sign = ""
            if args and args[0] == -1:
                sign, args = "-", args[1:]
            return sign + " ".join(rf"\left({self._print(a)}\right)" if isinstance(a, MatAdd)
                                   else self._print(a) for a in args)

        def _print_Identity(self, expr):
            return "I"

        def _print_TimeIntegral(self, expr):
            return rf"\int_0^t \left({self._print(expr.args[0])}\right) ds"

        def _print_And(self, expr):
            from robocheck.reports.typst_printer import chained

            chain = chained(expr)
            if not chain:
                return super()._print_And(expr)
            a, op1, x, op2, b = chain
            ops = {"<": "<", "<=": r"\le"}
            return f"{self._print(a)} {ops[op1]} {self._print(x)} {ops[op2]} {self._print(b)}"

        def _print_Norm(self, expr, exp=None):
            text = rf"\left\| {self._print(expr.args[0])} \right\|"
            return f"{text}^{{{exp}}}" if exp is not None else text

        def _print_Subs(self, subs):
            expr, old, new = subs.args
            at = ", ".join(f"{self._print(o)}={self._print(n)}" for o, n in zip(old, new))
            return rf"\left. {self._print(expr)} \right|_{{{at}}}"

    return NotationLatexPrinter
