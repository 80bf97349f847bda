r"""LaTeX answers: sympy's Lark-based LaTeX parser, then the whitelist of the text parser.

A student may answer an Exercise 1 key in LaTeX (``{latex: "..."}`` in the
submission, or text in ``$...$``).  The text is bounded like any answer, more
tightly (:data:`MAX_LATEX` characters, :data:`MAX_LATEX_DEPTH` levels: the
Lark parser is slow, see there; digits as for text), its commands checked against a short list, the exam's
spellings mapped to the documented symbols (``q_1``, ``\dot{q}_1``,
``\ddot{q}_2``, ``I_1``, ``m_2``, ``d_{c2}``, ``L_2``, ``g_0``, ``\alpha``,
``\tau``, ``F``, ``T_{max}``, ``F_{max}``, ``\pi``), and it is parsed by
``sympy.parsing.latex.parse_latex(..., backend="lark")`` with sympy's
automatic evaluation switched off, so ``10^{10^{10}}`` is only a tree.  That
tree is then rebuilt through the same guarded operations as a text answer
(names, functions and exponents whitelisted, numbers bounded).

Where the Lark grammar is ambiguous (``\sin \alpha q_2``: is ``q_2`` inside
the sine?), the answer is refused with a hint to add parentheses.

>>> parse_latex_answer(r"\frac{\tau}{I_1 + I_2 + m_2 q_2^2}")
tau/(I1 + I2 + m2*q2**2)
>>> parse_latex_answer(r"2 m_2 q_2 \dot{q}_1 \dot{q}_2")
2*dq1*dq2*m2*q2
>>> parse_latex_answer(r"10^{10^{10}}")
Traceback (most recent call last):
...
robocheck.analyses.grading.parse.ParseError: an exponent must be a plain number such as 2, -1 or 1/2
"""

from __future__ import annotations

import re
from fractions import Fraction
from functools import reduce

import sympy as sp

from robocheck.analyses.core.symbols import BY_NAME
from robocheck.analyses.grading.parse import (MAX_DEPTH, MAX_DIGITS, MAX_EXPONENT, Built, ParseError,
                                              bounded_text, checked, echo, matrix, power)

_Q = r"\s*_\s*\{?\s*([12])\s*\}?"
#: the exam's LaTeX spellings -> placeholder names the Lark grammar reads as one symbol
_SPELLINGS = (
    (re.compile(r"\\(d?dot)\s*\{\s*q\s*\}" + _Q), r"z_{\1q\2}"),
    (re.compile(r"\\(d?dot)\s*\{\s*q" + _Q + r"\s*\}"), r"z_{\1q\2}"),
    (re.compile(r"\\(d?dot)\s+q" + _Q), r"z_{\1q\2}"),
    (re.compile(r"d\s*_\s*\{\s*c\s*,?\s*_?\s*\{?\s*2\s*\}?\s*\}"), "z_{dctwo}"),
    (re.compile(r"([TF])\s*_\s*\{\s*(?:\\max|max|\\mathrm\{max\}|\\text\{max\})\s*\}"), r"z_{\1max}"),
    (re.compile(r"\\pi(?![A-Za-z])"), "z_{pi}"),
    (re.compile(r"(?<!\\)\\[,;!: ]|\\quad|\\qquad"), " "),
)
_DIGIT_WORD = {"1": "one", "2": "two"}
#: commands left after the spellings are mapped, that the answer may use
_COMMANDS = {"frac", "dfrac", "tfrac", "sqrt", "sin", "cos", "tan", "cdot", "times", "left",
             "right", "alpha", "tau", "max", "min", "begin", "end"}
_ENVIRONMENTS = {"pmatrix", "bmatrix", "matrix"}
_ALLOWED_CHARS = re.compile(r"[A-Za-z0-9\s+\-*/^_{}()\[\].,&\\]")

#: the names the Lark parser gives -> the documented symbols
LATEX_NAMES = {
    "q_{1}": BY_NAME["q1"], "q_{2}": BY_NAME["q2"], "I_{1}": BY_NAME["I1"], "I_{2}": BY_NAME["I2"],
    "m_{2}": BY_NAME["m2"], "L_{2}": BY_NAME["L2"], "g_{0}": BY_NAME["g0"],
    "alpha": BY_NAME["alpha"], "tau": BY_NAME["tau"], "F": BY_NAME["F"],
    "z_{dotqone}": BY_NAME["dq1"], "z_{dotqtwo}": BY_NAME["dq2"],
    "z_{ddotqone}": BY_NAME["ddq1"], "z_{ddotqtwo}": BY_NAME["ddq2"],
    "z_{dctwo}": BY_NAME["d_c2"], "z_{Tmax}": BY_NAME["Tmax"], "z_{Fmax}": BY_NAME["Fmax"],
    "z_{pi}": sp.pi,
}
_FUNCTIONS = {sp.sin: sp.sin, sp.cos: sp.cos, sp.tan: sp.tan, sp.Max: sp.Max, sp.Min: sp.Min}


def _map_spellings(text: str) -> str:
    for pattern, replacement in _SPELLINGS:
        text = pattern.sub(replacement, text)
    # placeholders spell digits as words: the Lark grammar reads z_{ddotq1} as a product
    text = re.sub(r"z_\{(d?dotq)([12])\}", lambda m: f"z_{{{m[1]}{_DIGIT_WORD[m[2]]}}}", text)
    return _wrap_functions(text)


_FUNCTION_HEAD = re.compile(r"\\(sin|cos|tan)(\s*\^\s*(?:\{[^{}]*\}|\w))?\s*")
_ATOM = re.compile(r"\\[A-Za-z]+|[A-Za-z](?:\s*_\s*(?:\{[^{}]*\}|\w))?")


def _wrap_functions(text: str) -> str:
    r"""Each ``\sin(...)``, ``\sin^2(...)``, ``\sin \alpha`` wrapped in parentheses.

    The Lark grammar reads ``\sin(\alpha) q_2`` as ``sin(alpha*q_2)``; the
    exam (and every reader) means ``sin(alpha)*q_2``, so the call is closed
    off: its argument is the parenthesised group, or one symbol.

    >>> _wrap_functions(r"\sin(\alpha) q_2 \cos q_1")
    '(\\sin(\\alpha)) q_2 (\\cos(q_1))'
    """
    out, i = [], 0
    while True:
        m = _FUNCTION_HEAD.search(text, i)
        if m is None:
            return "".join(out) + text[i:]
        out.append(text[i:m.start()])
        j = m.end()
        power = (m[2] or "").strip()
        if text.startswith(("(", "\\left("), j):
            end = _closing(text, j)
            argument = text[j:end]
            if argument.startswith("\\left("):
                argument = "(" + argument[len("\\left("):-len("\\right)")] + ")"
            out.append(f"(\\{m[1]}{power}{argument})")
            i = end
            continue
        atom = _ATOM.match(text, j)
        if atom is None:
            raise ParseError(f"the argument of \\{m[1]} is not clear: write \\{m[1]}(...)")
        out.append(f"(\\{m[1]}{power}({atom[0]}))")
        i = atom.end()


def _closing(text: str, start: int) -> int:
    """The index just after the parenthesis (or ``\\right)``) closing the one at ``start``."""
    depth, k = 0, start
    while k < len(text):
        if text.startswith("\\left(", k) or text[k] == "(":
            depth += 1
            k += len("\\left(") if text[k] == "\\" else 1
        elif text.startswith("\\right)", k) or text[k] == ")":
            depth -= 1
            k += len("\\right)") if text[k] == "\\" else 1
            if depth == 0:
                return k
        else:
            k += 1
    raise ParseError("unbalanced parentheses in a LaTeX answer")


#: longest LaTeX answer accepted, in characters.  Lower than for text answers on purpose:
#: the Lark (Earley) parser takes about 5 ms per character here (measured: 163 characters
#: nested 20 deep 0.8-1.4 s, 543 characters 1.8 s), so 300 covers the exam's answers in
#: LaTeX (qdd0 as a pmatrix is about 150) and keeps a parse near a second
MAX_LATEX = 300
#: deepest nesting of { ( [ in a LaTeX answer (the exam's need at most 4)
MAX_LATEX_DEPTH = 12


def _check_text(text: str) -> str:
    source = bounded_text(text, "a LaTeX answer")
    if len(source) > MAX_LATEX:
        raise ParseError(f"LaTeX answer longer than {MAX_LATEX} characters ({len(source)} given); "
                         "write a long answer as text")
    mapped = _map_spellings(source)
    for ch in mapped:
        if not _ALLOWED_CHARS.fullmatch(ch):
            raise ParseError(f"character {echo(ch)} not allowed in a LaTeX answer")
    for command in re.findall(r"\\([A-Za-z]+)", mapped):
        if command not in _COMMANDS:
            raise ParseError(f"LaTeX command {echo(chr(92) + command)} not allowed")
    for env in re.findall(r"\\(?:begin|end)\s*\{([^}]*)\}", mapped):
        if env not in _ENVIRONMENTS:
            raise ParseError(f"LaTeX environment {echo(env)} not allowed; use pmatrix")
    if any(len(run) > MAX_DIGITS for run in re.findall(r"\d+", mapped)):
        raise ParseError(f"number with more than {MAX_DIGITS} digits")
    depth = 0
    for ch in mapped:
        depth += ch in "{([" and 1 or -(ch in "})]")
        if depth > MAX_LATEX_DEPTH:
            raise ParseError(f"formula nested too deeply (more than {MAX_LATEX_DEPTH} levels)")
    return mapped


def parse_latex_answer(text: str) -> sp.Basic:
    """An Exercise 1 answer written in LaTeX, as a sympy expression or ``ImmutableMatrix``.

    Raises :class:`~robocheck.analyses.grading.parse.ParseError` (refused
    command, name, exponent; ambiguous or unreadable LaTeX).

    >>> parse_latex_answer(r"\\begin{pmatrix} I_1 + I_2 + m_2 q_2^2 & 0 \\\\ 0 & m_2 \\end{pmatrix}").shape
    (2, 2)
    """
    mapped = _check_text(text)
    import sympy.physics.quantum  # noqa: F401  the Lark transformer imports it; not under evaluate(False)
    from sympy.core.parameters import evaluate
    from sympy.parsing.latex import parse_latex

    try:
        with evaluate(False):
            tree = parse_latex(mapped, backend="lark")
    except Exception as exc:  # the Lark parser raises many kinds; all mean "not read"
        first = (str(exc).strip().splitlines() or [type(exc).__name__])[0]
        raise ParseError(f"LaTeX not understood ({first[:60]})") from None
    result = _rebuild(tree, 0).value
    if not isinstance(result, (sp.Expr, sp.MatrixBase)):
        raise ParseError("a LaTeX answer must be an expression or a matrix")
    if result.has(sp.zoo, sp.nan, sp.oo, -sp.oo):
        raise ParseError(f"division by zero: {echo(text)}")
    return result


def _rebuild(e, depth: int) -> Built:
    """The unevaluated sympy tree of the Lark parser, rebuilt through the guarded operations."""
    if depth > MAX_DEPTH:
        raise ParseError(f"formula nested too deeply (more than {MAX_DEPTH} levels)")
    if getattr(e, "data", None) == "_ambig":
        return _resolve(e.children, depth)
    if not isinstance(e, (sp.Basic, sp.MatrixBase)):
        raise ParseError("LaTeX not understood")
    if isinstance(e, sp.MatrixBase):
        return matrix([[_rebuild(x, depth + 1) for x in e.row(i)] for i in range(e.rows)])
    if isinstance(e, sp.Symbol):
        if str(e) not in LATEX_NAMES:
            raise ParseError(f"unknown name {echo(str(e))} (not one of the exam's symbols)")
        return Built(LATEX_NAMES[str(e)], 1)
    if isinstance(e, (sp.Integer, sp.Rational, sp.Float)):
        value = _number(e)
        return Built(sp.Rational(value.numerator, value.denominator),
                     len(str(abs(value.numerator))) + len(str(value.denominator)))
    if e is sp.pi:
        return Built(sp.pi, 1)
    if isinstance(e, sp.Pow):
        exponent = _number(e.args[1])
        if abs(exponent.numerator) > MAX_EXPONENT or exponent.denominator > MAX_EXPONENT:
            raise ParseError(f"exponent too large (at most {MAX_EXPONENT} in absolute value)")
        return power(_rebuild(e.args[0], depth + 1), exponent)
    args = [_rebuild(a, depth + 1) for a in e.args]
    if isinstance(e, (sp.Add, sp.Mul)):
        op = (lambda a, b: a + b) if isinstance(e, sp.Add) else (lambda a, b: a * b)
        digits = (max(a.digits for a in args) + len(args)) if isinstance(e, sp.Add) \
            else sum(a.digits for a in args)
        return checked(digits, lambda: reduce(op, (a.value for a in args)))
    if e.func in _FUNCTIONS:
        return checked(max(a.digits for a in args), lambda: _FUNCTIONS[e.func](*(a.value for a in args)))
    raise ParseError(f"{type(e).__name__} not allowed in an answer")


#: most readings of an ambiguous LaTeX text that are compared
MAX_READINGS = 16


def _resolve(readings, depth: int) -> Built:
    """One reading of an ambiguous text, if every reading that can be built is the same.

    The Lark grammar returns ``a \\cdot b \\cdot c`` grouped both ways, and
    ``g_0 (x)`` as a call and a product; readings with an unknown function
    are dropped, and the rest must agree after sympy's evaluation.
    """
    if len(readings) > MAX_READINGS:
        raise ParseError("ambiguous LaTeX: write the products with \\cdot and parentheses")
    built = []
    for reading in readings:
        try:
            built.append(_rebuild(reading, depth + 1))
        except ParseError:
            continue
    if not built or any(b.value != built[0].value for b in built[1:]):
        raise ParseError("ambiguous LaTeX: write the products with \\cdot and parentheses, "
                         "e.g. \\sin(\\alpha) \\cdot q_2")
    return built[0]


def _number(e) -> Fraction:
    """The exact value of a number of the Lark tree: literals and unevaluated ``+ * **-1`` of them."""
    if isinstance(e, (sp.Integer, sp.Rational)):
        return Fraction(int(e.p), int(e.q))
    if isinstance(e, sp.Float):
        return Fraction(str(e))
    if isinstance(e, sp.Mul) and e.args:
        return reduce(lambda a, b: a * b, (_number(a) for a in e.args))
    if isinstance(e, sp.Add) and e.args:
        return sum((_number(a) for a in e.args), Fraction(0))
    if isinstance(e, sp.Pow) and e.args[1] == -1:
        base = _number(e.args[0])
        if base == 0:
            raise ParseError("division by zero")
        return 1 / base
    raise ParseError("an exponent must be a plain number such as 2, -1 or 1/2")
