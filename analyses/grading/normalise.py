r"""One rule for how an answer may be typed: unicode, a leading name, norms, juxtaposition.

Every answer, to every key, text or LaTeX, goes through this module before a
parser sees it (:func:`robocheck.analyses.grading.parse.parse_answer`).  It
only *rewrites text into text*: what comes out is read by the safe parsers of
:mod:`~robocheck.analyses.grading.parse` (and the LaTeX translator of
:mod:`~robocheck.analyses.grading.latex`), whose whitelists and bounds decide
what is accepted.  Nothing here evaluates anything.

The steps, in order (:func:`~robocheck.analyses.grading.parse.parse_answer` runs them):
the answer's text and whether it is LaTeX (``{latex: ...}``, ``$...$``, ``\(...\)``,
``\[...\]``, or a backslash anywhere; math-mode wrappers and a final full stop
dropped: :func:`~robocheck.analyses.grading.parse.answer_source`), then 1 (unicode),
6 (code spellings, text answers), 5 (prose, text answers), 2 (a leading name), then for
LaTeX the translator, for text 3 and 4; then the key's parser.

1. Unicode (:func:`normalise_unicode`), the table :data:`UNICODE` first:

   ============================  =====================  ==========================
   typed                         read in a text answer  read in a LaTeX answer
   ============================  =====================  ==========================
   Greek letters ``α τ Λ π φ``   ``alpha tau Lambda``   ``\alpha \tau \Lambda``
   subscript digits ``q₁``       ``q1``                 ``q_{1}``
   superscript digits ``q²``     ``q^2`` (a power)      ``q^{2}``
   superscript ``ᵀ``, ``⁻¹``     ``.T``, ``^-1``        ``^{T}``, ``^{-1}``
   ``·  ×  ∙  ⋅``                ``*`` (see below)      ``\cdot``
   ``≤ ≥``                       ``<= >=``              ``\le \ge``
   ``∧``, ``¬``                  ``and``, ``not``       ``\land``, ``\lnot``
                                 (``not``: rule 3)
   ``−`` and other dashes        ``-``                  ``-``
   ``‖``                         ``||``                 ``\|``
   ``≠``, ``∨``                  refused, with the reason
   ============================  =====================  ==========================

   On a law key a product sign in a text answer is read as two factors side by side
   (rule 4: ``@``, or ``*`` by a number), as ``\cdot`` is in LaTeX: ``K_r·r`` is
   ``K_r @ r``.  Then any other character whose compatibility form (NFKC) is an ASCII
   letter or digit -- fullwidth ``ｑ１``, mathematical bold or italic ``𝐪𝟏``
   -- is that letter or digit (so ``𝐪1`` is ``q1`` everywhere: Python's own
   identifier normalisation, which did this for some answers and not others,
   is no longer the rule); a mathematical Greek letter (``𝛂``) is its Greek
   letter, then the table; every Unicode space (non-breaking, thin, ...) is a
   space; zero-width characters are dropped.  Any other non-ASCII character
   is refused, named by its Unicode name.

2. A leading name (:func:`strip_leading_name`): ``NAME = ...``, ``NAME(q) =
   ...`` or ``NAME := ...``, when ``NAME`` is one of the names the exam pack
   declares for the key (``answer_keys[*].names`` in exam.yaml, compared after
   :func:`canonical_name`), is dropped; for a ratio ``N/D`` among them, ``N =
   value`` is read as ``value / D`` (``I1 = 23*I2``); any other leading ``X =``
   is refused with the names expected.

3. Norms on condition keys (:func:`read_norms`): ``norm(r)``, ``||r||``,
   ``|r|`` are ``norm_r`` (LaTeX norms are read by the translator).  ``not``
   before one comparison is that comparison turned round (:func:`turn_not`:
   ``not norm_r < r_severe`` is ``norm_r >= r_severe``, the same set); before
   anything else it is refused, saying what to write.

4. Juxtaposition in a text answer (:func:`explicit_products`): two operands
   written side by side are a product, as in LaTeX and on paper: ``2 m2 q2``
   is ``2*m2*q2`` and ``2(q2 + d_c2)`` is ``2*(q2 + d_c2)`` on Exercise 1 and
   condition keys; on a law key it is the matrix product ``@``, except next to
   a plain number (``*``).  A name of a function followed by ``(`` is a call
   (``sin(q1)``); a function before one plain atom that nothing else multiplies
   takes it (``sin q1`` is ``sin(q1)``, as ``\sin q_1`` in LaTeX), and before
   anything else (``sin q1 q2``, ``sin q1^2``) is refused with ``write sin(q1)``;
   on a law key a documented name followed by its arguments, ``M(q)``,
   ``C(q, dq)``, ``p_d(t)``, is that name.  A factor, a space, then ``[`` is a
   product (``m2 g0 [q2, 1]``); nothing is inserted between two brackets
   (``[a, b] [c, d]`` is a forgotten comma, not a product) nor without a space.
   On a law key ``X^T`` is ``X.T`` and ``X^-1`` (``X^(-1)``) is ``inv(X)``, as in
   LaTeX; on a condition key ``&&`` is ``and``.

5. Prose (:func:`refuse_prose`): a text with two or more words that are not
   names of the exam (``the inertia matrix is ...``) is refused with what to
   write instead.

>>> normalise_unicode("τ − m₂·g₀·sin(α)·q₂²")
'tau - m2*g0*sin(alpha)*q2^2'
>>> normalise_unicode("ｑ１ + 𝐪2")
'q1 + q2'
>>> normalise_unicode("‖r‖ ≥ r_mild", latex=True)
'\\|r\\| \\ge  r_mild'
>>> normalise_unicode("norm_r ≠ r_low")
Traceback (most recent call last):
...
robocheck.analyses.grading.parse.ParseError: '≠' (not equal) is not a condition of this exam: use < <= > >=
>>> explicit_products("2 m2 q2^2 + 2(q2 + d_c2)", "ex1")
'2*m2*q2^2 + 2*(q2 + d_c2)'
>>> explicit_products("2 K_r r + M(q) ddq", "law")
'2*K_r @ r + M @ ddq'

6. Code spellings in a text answer (:func:`code_spellings`), as students copy them from
   a notebook or MATLAB: a module before a function the grammar has (``np.sin(q1)``,
   ``numpy.sqrt``, ``math.cos``, ``np.linalg.inv(J)``, ``sp.sqrt``) is the function;
   MATLAB's rows (``[a, b; c, d]`` is ``[[a, b], [c, d]]``, ``[a; b]`` the column
   ``[a, b]``; without commas, spaces separate a row's entries as in MATLAB:
   ``[a 0; 0 b]``, ``[a -b]`` two entries, ``[a - b]`` one); on a law key MATLAB's
   transpose ``J_p'`` is ``J_p.T``.
"""

from __future__ import annotations

import ast
import re
import unicodedata

from robocheck.analyses.grading.parse import ParseError, echo, shortened

#: Greek letters -> their names (the exam's notation spells them out)
GREEK = {
    "α": "alpha", "β": "beta", "γ": "gamma", "δ": "delta", "ε": "epsilon", "ϵ": "epsilon",
    "ζ": "zeta", "η": "eta", "θ": "theta", "ϑ": "theta", "ι": "iota", "κ": "kappa",
    "λ": "lambda", "μ": "mu", "ν": "nu", "ξ": "xi", "π": "pi", "ρ": "rho", "σ": "sigma",
    "τ": "tau", "υ": "upsilon", "φ": "phi", "ϕ": "phi", "χ": "chi", "ψ": "psi", "ω": "omega",
    "Γ": "Gamma", "Δ": "Delta", "Θ": "Theta", "Λ": "Lambda", "Ξ": "Xi", "Π": "Pi",
    "Σ": "Sigma", "Φ": "Phi", "Ψ": "Psi", "Ω": "Omega",
}
_SUB = dict(zip("₀₁₂₃₄₅₆₇₈₉", "0123456789"))
_SUP = dict(zip("⁰¹²³⁴⁵⁶⁷⁸⁹", "0123456789"))

#: character -> (text form, LaTeX form); Greek letters and sub/superscript digits are
#: added below, and runs of sub/superscript digits are read as one number
UNICODE: dict[str, tuple[str, str]] = {
    "·": ("*", r"\cdot "), "⋅": ("*", r"\cdot "), "∙": ("*", r"\cdot "), "×": ("*", r"\cdot "),
    "∗": ("*", "*"), "÷": ("/", "/"), "⁄": ("/", "/"), "∕": ("/", "/"),
    "≤": ("<=", r"\le "), "⩽": ("<=", r"\le "), "≥": (">=", r"\ge "), "⩾": (">=", r"\ge "),
    "∧": (" and ", r"\land "), "¬": (" not ", r"\lnot "),
    "−": ("-", "-"), "–": ("-", "-"), "—": ("-", "-"), "‐": ("-", "-"), "‑": ("-", "-"),
    "‒": ("-", "-"), "﹣": ("-", "-"), "－": ("-", "-"), "＋": ("+", "+"),
    "‖": ("||", r"\|"), "∥": ("||", r"\|"),
    "ᵀ": (".T", "^{T}"), "⊤": (".T", r"^{T}"),
    "⁻": ("^-", "^-"), "₊": ("+", "+"), "₋": ("-", "-"),
    "√": ("sqrt", r"\sqrt "), "′": ("'", "'"), "’": ("'", "'"),
    "≔": (" := ", " := "), "∈": (" in ", r"\in "),
}
UNICODE.update({g: (name, f"\\{name} ") for g, name in GREEK.items()})

#: characters refused with a reason (the conditions of this exam need none of them)
REFUSED = {
    "≠": "'≠' (not equal) is not a condition of this exam: use < <= > >=",
    "∨": "'∨' (or) is not read: a condition is one comparison, a chain, or several joined by 'and'",
    "≈": "'≈' is not read: write the exact value",
    "∞": "'∞' is not a value of this exam",
}

_ZERO_WIDTH = {"\u200b", "\u200c", "\u200d", "\u2060", "\ufeff", "\u00ad"}


#: the product signs; on a law key, in text, a product sign is juxtaposition (``@``, or
#: ``*`` by a number), as ``\cdot`` is in LaTeX
PRODUCT_SIGNS = "·⋅∙×"


_COMBINING_DOTS = re.compile("([A-Za-z])([\u0307\u0308])")


def normalise_unicode(text: str, latex: bool = False, law: bool = False) -> str:
    """``text`` in ASCII by the table of the module docstring; :class:`ParseError` naming
    a character that has no reading.  With ``law`` (a text answer to a law key) the
    product signs stay, for :func:`explicit_products` to read as juxtaposition.

    >>> normalise_unicode("q₁₂ + I²")
    'q12 + I^2'
    >>> normalise_unicode("I₁ + m₂ q²", latex=True)
    'I_{1} + m_{2} q^{2}'
    >>> normalise_unicode("2 m2 q2 q\u03071 q\u03072"), normalise_unicode("q\u03081")
    ('2 m2 q2 dq1 dq2', 'ddq1')
    >>> normalise_unicode("m₂g₀ + m₂q₂²")
    'm2 g0 + m2 q2^2'
    """
    if text.isascii():
        return text
    # a combining dot above a letter is its time derivative, as on paper: q̇1 is dq1, q̈1 ddq1
    text = _COMBINING_DOTS.sub(lambda m: (r"\%s{%s}" % ("ddot" if m[2] == "\u0308" else "dot", m[1]))
                               if latex else ("dd" if m[2] == "\u0308" else "d") + m[1], text)
    out, i = [], 0
    while i < len(text):
        ch = text[i]
        if ch in _SUB or ch in _SUP:
            table = _SUB if ch in _SUB else _SUP
            j = i
            while j < len(text) and text[j] in table:
                j += 1
            digits = "".join(table[c] for c in text[i:j])
            if table is _SUB:
                # a subscript ends its name: m₂g₀ is m2 g0 (side by side: a product)
                follows = j < len(text) and (text[j].isalpha() or text[j] in _SUB)
                out.append(f"_{{{digits}}}" if latex else digits + (" " if follows else ""))
            else:
                # a superscript digit after ⁻ continues the exponent: x⁻¹ is x^-1
                joined = out and out[-1] in ("^-",)
                out.append(f"{{{digits}}}" if latex and joined else
                           digits if joined else f"^{{{digits}}}" if latex else f"^{digits}")
            i = j
            continue
        out.append(ch if law and not latex and ch in PRODUCT_SIGNS else _one(ch, latex))
        i += 1
    return "".join(out)


def _one(ch: str, latex: bool) -> str:
    if ch.isascii():
        return ch
    if ch in REFUSED:
        raise ParseError(REFUSED[ch])
    if ch in UNICODE:
        return UNICODE[ch][1 if latex else 0]
    if ch in _ZERO_WIDTH:
        return ""
    if unicodedata.category(ch) == "Zs" or ch in "\u2028\u2029":
        return " "
    compat = unicodedata.normalize("NFKC", ch)
    if compat != ch and len(compat) == 1:
        if compat.isascii() and compat.isalnum():
            return compat
        if compat in UNICODE and compat in GREEK:
            return UNICODE[compat][1 if latex else 0]
    name = unicodedata.name(ch, "").lower()
    described = f"{echo(ch)} ({name})" if name else echo(ch)
    raise ParseError(f"character {described} has no reading in an answer: write it with the "
                     "exam's names in plain letters (e.g. alpha, q1, <=)")


# ---------------------------------------------------------------------------
# a leading name


#: commands that only style a name (their argument is the name)
_STYLE = re.compile(r"\\(?:mathrm|text|textrm|mathit|mathbf|boldsymbol|bm|mathsf|operatorname|"
                    r"mathbb|mathcal|bf|rm|it)\b\s*")
_DOTS = re.compile(r"\\(ddot|dot)\s*(?:\{\s*\\?([A-Za-z]+)\s*\}|\\?([A-Za-z]+))")
_SPACING = re.compile(r"\\[,;:! ]|\\q?quad\b|~")


def canonical_name(text: str) -> str:
    r"""A name as typed, reduced so that its spellings compare equal: ``\tau_{C}``,
    ``\tau_C`` and ``tau_C`` are ``tauC``; ``\ddot{q}(0)`` is ``ddq(0)``;
    ``\|\ddot{p}_0\|^2``, ``||ddp_0||**2`` and ``norm(ddp0)^2`` are ``||ddp0||^2``.

    >>> canonical_name(r"\tau_{C}"), canonical_name("tau_C")
    ('tauC', 'tauC')
    >>> canonical_name(r"c(q, \dot{q})"), canonical_name(r"\frac{I_1}{I_2}"), canonical_name("I1/I2")
    ('c(qdq)', 'I1/I2', 'I1/I2')
    >>> canonical_name(r"\|\ddot{p}_0\|^2") == canonical_name("norm(ddp_0)**2")
    True
    >>> canonical_name(r"\boldsymbol{\tau}_C"), canonical_name(r"\dot{\mathbf{r}}")
    ('tauC', 'dr')
    """
    s = normalise_unicode(text, latex=True)
    s = _SPACING.sub("", s)
    s = _STYLE.sub("", s)
    for _ in range(3):  # {{r}} left by a style inside a group
        s = re.sub(r"\{\s*(\{[^{}]*\})\s*\}", r"\1", s)
    s = re.sub(r"\\[dt]?frac\s*\{([^{}]*)\}\s*\{([^{}]*)\}", r"\1/\2", s)
    s = _DOTS.sub(lambda m: ("dd" if m[1] == "ddot" else "d") + (m[2] or m[3]), s)
    s = re.sub(r"\\(?:lVert|rVert|Vert|\|)", "||", s)
    s = re.sub(r"\\(?:left|right|big|Big|bigl|bigr|Bigl|Bigr)\b", "", s)
    s = s.replace("\\", "").replace("**", "^")
    s = re.sub(r"norm\s*\(([^()]*)\)", r"||\1||", s)
    s = re.sub(r"\^\s*\{?\s*\*\s*\}?", "", s)
    return re.sub(r"[\s{}_,*]", "", s)


_NEGATED = {ast.Lt: ast.GtE, ast.LtE: ast.Gt, ast.Gt: ast.LtE, ast.GtE: ast.Lt}
NOT_MESSAGE = ("'not' is read before one comparison only: write the comparison the other way "
               "round (norm_r >= r_low for not norm_r < r_low), joined by 'and'")


def turn_not(text: str) -> str:
    """A condition with ``not`` before single comparisons, with each of them turned round:
    ``not norm_r < r_severe`` is ``norm_r >= r_severe``, the same set of values (the
    reals are ordered), so it is judged as written by the student.  A ``not`` before
    anything else (an ``and``, a chain) is refused, saying what to write.  The text is
    read with the parser's bounded :func:`~robocheck.analyses.grading.parse.read_tree`
    and printed back with :func:`ast.unparse`: nothing is evaluated.

    >>> turn_not("not norm_r < r_severe")
    'norm_r >= r_severe'
    >>> turn_not("norm_r >= r_mild and not (norm_r >= r_severe)")
    'norm_r >= r_mild and norm_r < r_severe'
    >>> turn_not("not r_mild <= norm_r < r_severe")
    Traceback (most recent call last):
    ...
    robocheck.analyses.grading.parse.ParseError: 'not' is read before one comparison only: write the comparison the other way round (norm_r >= r_low for not norm_r < r_low), joined by 'and'
    """
    from robocheck.analyses.grading.parse import read_tree

    tree, _ = read_tree(text)

    class Turn(ast.NodeTransformer):
        def visit_UnaryOp(self, node):
            if not isinstance(node.op, ast.Not):
                return self.generic_visit(node)
            inner = node.operand
            if (isinstance(inner, ast.Compare) and len(inner.ops) == 1
                    and type(inner.ops[0]) in _NEGATED):
                return ast.Compare(inner.left, [_NEGATED[type(inner.ops[0])]()], inner.comparators)
            raise ParseError(NOT_MESSAGE)

    return ast.unparse(Turn().visit(tree))


def strip_leading_ratio(text: str, key: str, names: tuple[str, ...], latex: bool) -> str | None:
    """For a key whose quantity is a ratio ``N/D`` (a name of the pack such as ``I1/I2``),
    an answer ``N = value`` states it too (``I1 = 23*I2``): it is read as ``value / D``;
    None when ``text`` is not of that form.

    >>> strip_leading_ratio("I1 = 23*I2", "crossover_ratio", ("I1/I2",), False)
    '(23*I2)/(I2)'
    >>> strip_leading_ratio("I_1 = 23 I_2", "crossover_ratio", ("I1/I2",), True)
    '\\\\frac{23 I_2}{I_{2}}'
    """
    match = _LEADING.match(text)
    if match is None:
        return None
    lhs, rest = canonical_name(match["lhs"]), text[match.end():].strip()
    for name in names:
        parts = re.fullmatch(r"\s*([A-Za-z]\w*)\s*/\s*([A-Za-z]\w*)\s*", name)
        if parts and rest and canonical_name(parts[1]) == lhs:
            below = parts[2]
            if latex:
                spelled = re.sub(r"^([A-Za-z]+)_?(\d+)$", r"\1_{\2}", below)
                return f"\\frac{{{rest}}}{{{spelled}}}"
            return f"({rest})/({below})"
    return None


#: a leading "X =" or "X :=": the first "=" that is not part of <= >= == != => =<
_LEADING = re.compile(r"^(?P<lhs>[^=<>!]*?)(?P<op>:=|\\coloneqq|(?<![<>!=:])=(?![=<>]))")


def strip_leading_name(text: str, key: str, names: tuple[str, ...], latex: bool = False) -> str:
    r"""``text`` without a leading ``NAME =`` that names the key's quantity.

    ``names`` are the names the pack declares for ``key``; a leading ``X =`` whose
    ``X`` is not one of them is refused (:class:`ParseError`) naming them.

    >>> strip_leading_name("M(q) = [[m2, 0], [0, m2]]", "M", ("M", "M(q)"))
    '[[m2, 0], [0, m2]]'
    >>> strip_leading_name(r"\tau_C := g", "tau_C", ("tau_C", "tau"))
    'g'
    >>> strip_leading_name("c = [0, 0]", "M", ("M", "M(q)"))
    Traceback (most recent call last):
    ...
    robocheck.analyses.grading.parse.ParseError: the answer to M starts with "c =": write the value alone, or M = ... (the names accepted: M, M(q))
    """
    match = _LEADING.match(text)
    if match is None or not match["lhs"].strip():
        return text
    lhs = match["lhs"].strip()
    if canonical_name(lhs) in {canonical_name(n) for n in (key,) + tuple(names)}:
        rest = text[match.end():].strip()
        if not rest:
            raise ParseError(f"nothing after {echo(lhs + ' =')}: write the value of {key}")
        return rest
    ratio = strip_leading_ratio(text, key, names, latex or "\\" in text)
    if ratio is not None:
        return ratio
    accepted = ", ".join(list(dict.fromkeys(tuple(names) + (key,)))[:4])
    shown = names[0] if names else key
    raise ParseError(f"the answer to {key} starts with {echo(lhs + ' =')}: write the value alone, "
                     f"or {shown} = ... (the names accepted: {accepted})")


# ---------------------------------------------------------------------------
# text answers: norms, juxtaposition, prose


_NORMS = (re.compile(r"\bnorm\s*\(\s*r\s*\)"), re.compile(r"\|\|\s*r\s*\|\|"),
          re.compile(r"(?<!\|)\|\s*r\s*\|(?!\|)"))


def read_norms(text: str) -> str:
    """``norm(r)``, ``||r||`` and ``|r|`` in a condition's text, as ``norm_r``.

    >>> read_norms("||r|| >= r_mild and norm(r) < r_severe")
    'norm_r >= r_mild and norm_r < r_severe'
    """
    for pattern in _NORMS:
        text = pattern.sub("norm_r", text)
    return read_intervals(text)


#: ``norm_r in [a, b)`` (any of the four brackets' combinations, ``b`` may be ``inf``)
_INTERVAL = re.compile(r"\bnorm_r\s+in\s*([\[(])\s*([^,\[\]()]+?)\s*,\s*([^,\[\]()]+?)\s*([\])])")


def read_intervals(text: str) -> str:
    """``norm_r in [a, b)`` (``∈`` too) as the comparisons it means, ``a <= norm_r < b``:
    a square bracket includes its end, a round one excludes it; an end ``inf`` (or
    ``oo``) drops that side.  The ends are left as written for the parser.

    >>> read_intervals("norm_r in [r_mild, r_severe)")
    'r_mild <= norm_r < r_severe'
    >>> read_intervals("norm_r in [r_severe, inf)")
    'r_severe <= norm_r'
    >>> read_intervals("norm_r in (0, r_low)")
    '0 < norm_r < r_low'
    """
    return _INTERVAL.sub(lambda m: _interval("norm_r", *m.groups(), "<="), text)


#: the ends of an interval that leave its side open for good (text and LaTeX)
_INFINITE = {"-inf", "-oo", "inf", "+inf", "oo", "-\\infty", "\\infty", "+\\infty"}


def _interval(x: str, lo: str, a: str, b: str, hi: str, le: str) -> str:
    """``x in [a, b)`` and its kin as comparisons: a square bracket includes its end (``le``,
    the syntax's ``<=``), a round one excludes it (``<``), an infinite end drops its side."""
    a, b = a.strip(), b.strip()
    low = "" if a in _INFINITE else f"{a} {le if lo == '[' else '<'} "
    high = "" if b in _INFINITE else f" {le if hi == ']' else '<'} {b}"
    return f"{low}{x}{high}"


_TOKEN = re.compile(r"(?P<num>(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)|(?P<name>[A-Za-z_]\w*)|"
                    r"(?P<space>\s+)|(?P<other>.)", re.S)
#: Python's keywords: never an operand (``and`` joins conditions; the others are refused later)
_KEYWORDS = {"and", "or", "not", "in", "is", "if", "else", "for", "lambda", "True", "False",
             "None", "await", "yield", "from", "import", "as", "async", "del", "global",
             "with", "while", "def", "class", "return", "pass", "raise", "try", "except",
             "finally", "assert", "break", "continue", "elif", "nonlocal"}
#: what a law's documented name may be followed by, read as its arguments: M(q), C(q, dq)
_LAW_ARGUMENTS = re.compile(r"\(\s*(?:q|dq|t)(?:\s*,\s*(?:q|dq|t))*\s*\)")


def _functions(grammar: str) -> set[str]:
    from robocheck.analyses.grading.parse import FUNCTIONS

    return {"inv"} if grammar == "law" else set(FUNCTIONS) if grammar == "ex1" else set()


def explicit_products(text: str, grammar: str) -> str:
    """``text`` with a product operator between operands written side by side.

    ``*`` on Exercise 1 and condition keys; on a law key ``@``, or ``*`` when
    either side is a plain number.  See rule 4 of the module docstring.

    >>> explicit_products("m2 q2 (q2 + d_c2) sin(q1)", "ex1")
    'm2*q2*(q2 + d_c2)*sin(q1)'
    >>> explicit_products("J.T Lambda (ddp_d - Jdot_p dq)", "law")
    'J.T @ Lambda @ (ddp_d - Jdot_p @ dq)'
    >>> explicit_products("J_p^T Lambda J_p M^-1", "law")
    'J_p.T @ Lambda @ J_p @ inv(M)'
    >>> explicit_products("sin q1 + m2 g0 [q2, 1]", "ex1")
    'sin(q1) + m2*g0*[q2, 1]'
    >>> explicit_products("sin q1 q2", "ex1")
    Traceback (most recent call last):
    ...
    robocheck.analyses.grading.parse.ParseError: sin is a function: write sin(q1)
    """
    functions = _functions(grammar)
    if grammar == "law" and any(c in text for c in PRODUCT_SIGNS):
        sign = re.compile(f"[{PRODUCT_SIGNS}]")
        for m in sign.finditer(text):
            before, after = text[:m.start()].rstrip(), text[m.end():].lstrip()
            if not (before and (before[-1].isalnum() or before[-1] in ")_")
                    and after and (after[0].isalnum() or after[0] in "(_")):
                raise ParseError(f"a product sign {echo(m[0])} stands between two factors: "
                                 "write K_r·r or K_r @ r")
        text = sign.sub(" ", text)
    if grammar == "condition":
        text = text.replace("&&", " and ")
    if grammar == "law":
        from robocheck.analyses.grading.laws import law_names

        names = set(law_names())
        # X^T and X^-1 as students write them: X.T and inv(X), as in LaTeX
        text = re.sub(r"(\b[A-Za-z_]\w*|\))\s*\^\s*(?:T\b|\{\s*T\s*\})", r"\1.T", text)
        text = re.sub(r"\b([A-Za-z_]\w*)\s*\^\s*(?:-\s*1\b|\(\s*-\s*1\s*\)|\{\s*-\s*1\s*\})",
                      r"inv(\1)", text)
        text = re.sub(r"\b([A-Za-z_]\w*)\s*" + _LAW_ARGUMENTS.pattern,
                      lambda m: m[1] if m[1] in names else m[0], text)
    tokens = [(m.lastgroup, m.group()) for m in _TOKEN.finditer(text)]
    solid = [k for k, (kind, _) in enumerate(tokens) if kind != "space"]  # non-space positions
    out, last = [], None  # last: (kind, text) of the previous non-space token
    for n, k in enumerate(solid):
        kind, value = tokens[k]
        spaced = k > 0 and tokens[k - 1][0] == "space"
        if spaced:
            out.append(tokens[k - 1][1])
        # a bracket after a space and a factor (not after a row: a forgotten comma) multiplies
        starts = _operand_start(kind, value) or (value == "[" and spaced and last is not None
                                                 and last[1] != "]")
        if last is not None and _operand_end(last) and starts:
            if last[0] == "name" and last[1] in functions:
                if value != "(":
                    # a function before one plain atom that nothing else multiplies takes it
                    # (sin q1), as the LaTeX translator reads \sin q_1; anything else is refused
                    if not (kind in ("name", "num") and _ends_an_argument(tokens, solid, n)):
                        raise ParseError(f"{last[1]} is a function: write {last[1]}({value})")
                    while out and out[-1].isspace():
                        out.pop()
                    out.append(f"({value})")
                    last = ("other", ")")
                    continue
            else:
                number = last[0] == "num" or kind == "num"
                op = "@" if grammar == "law" and not number else "*"
                while out and out[-1].isspace():
                    out.pop()
                out.append(f" {op} " if op == "@" else op)
        out.append(value)
        last = (kind, value)
    return "".join(out)


def _ends_an_argument(tokens, solid, n: int) -> bool:
    """Whether the non-space token after ``solid[n]`` ends a brace-less argument there: the
    end, a closing bracket, a comma, a comparison, ``and`` or a sum, product or quotient
    sign -- not a power (``sin q1**2`` and ``sin q1^2`` are ambiguous) nor another factor."""
    if n + 1 == len(solid):
        return True
    value = tokens[solid[n + 1]][1]
    if value in ("*", "^") and n + 2 < len(solid) and tokens[solid[n + 2]][1] == "*" \
            or value == "^":
        return False
    return value in ("-", "+", "*", "/", ")", "]", ",", "<", ">", "=", ";", "and")


def _operand_end(token: tuple[str, str]) -> bool:
    kind, value = token
    return (kind == "num" or (kind == "name" and value not in _KEYWORDS)
            or value in (")", "]"))


def _operand_start(kind: str, value: str) -> bool:
    return kind == "num" or (kind == "name" and value not in _KEYWORDS) or value == "("


_WORD = re.compile(r"(?<![\w.\\])[A-Za-z]{2,}(?![\w(])")
#: what a LaTeX answer's prose check skips: commands, environments' names, subscripts
_LATEX_NOT_WORDS = re.compile(r"\\(?:begin|end)\s*\{[^{}]*\}|\\[A-Za-z]+|_\s*\{[^{}]*\}|_\s*[A-Za-z]+")


def refuse_prose(text: str, latex: bool, known: set[str]) -> None:
    """Refuse a text that reads as a sentence: two or more words that are not names of the
    exam (``known``), nor Python's operators ``and``/``or``/``not``.

    >>> refuse_prose("the inertia matrix is [[m2, 0], [0, m2]]", False, {"m2"})
    Traceback (most recent call last):
    ...
    robocheck.analyses.grading.parse.ParseError: this reads as prose ("the", "inertia", ...): write only the formula, in the exam's names with explicit operators (e.g. 2*m2*q2)
    >>> refuse_prose(r"r_{mild} \\le \\|r\\| \\text{and} \\|r\\| < r_{severe}", True, set())
    """
    if latex:
        text = _LATEX_NOT_WORDS.sub(" ", text)
    words = [w for w in _WORD.findall(text) if w not in known and w not in _KEYWORDS]
    if len(words) >= 2:
        shown = ", ".join(echo(w, 12) for w in words[:2])
        raise ParseError(f"this reads as prose ({shown}, ...): write only the formula, in the "
                         "exam's names with explicit operators (e.g. 2*m2*q2)")


#: a module before a function call, as copied from code: np.sin(, numpy.linalg.inv(, math.cos(
_MODULE_PREFIX = re.compile(r"\b(?:np|numpy|math|sp|sympy|cmath|scipy)\s*\.\s*(?:linalg\s*\.\s*)?"
                            r"(?=[A-Za-z_]\w*\s*\()")
#: MATLAB's transpose after a name, a closing bracket or another transpose
_MATLAB_TRANSPOSE = re.compile(r"(?<=[\w)\]])'")


def code_spellings(text: str, grammar: str) -> str:
    """Rule 6: a text answer's code spellings as the text syntax (see the module docstring).

    >>> code_spellings("m2*g0*np.sin(alpha)*math.cos(q1)", "ex1")
    'm2*g0*sin(alpha)*cos(q1)'
    >>> code_spellings("[I1 + m2*q2^2, 0; 0, m2]", "ex1")
    '[[I1 + m2*q2^2, 0], [0, m2]]'
    >>> code_spellings("[2*q2; -q1]", "ex1")
    '[2*q2, -q1]'
    >>> code_spellings("J_p'*Lambda*(J_p*inv(M))'", "law")
    'J_p.T*Lambda*(J_p*inv(M)).T'
    """
    text = _MODULE_PREFIX.sub("", text)
    if ";" in text:
        text = _matlab_rows(text)
    if grammar == "law" and "'" in text:
        text = _MATLAB_TRANSPOSE.sub(".T", text)
    return text


def _matlab_rows(text: str) -> str:
    """Each ``[...]`` whose own level holds a ``;`` written as rows (``[[...], [...]]``, or a
    column ``[a, b]`` when every row has one entry); one linear scan, the brackets left
    as they are otherwise (the parser refuses what is still wrong)."""
    out, stack = [], []  # stack: for each open '[', the index in out where its body starts
    for ch in text:
        if ch == "[":
            out.append(ch)
            stack.append(len(out))
        elif ch == "]" and stack:
            start = stack.pop()
            body = "".join(out[start:])
            if ";" in _own_level(body):
                rows = [r.strip() for r in _split_own_level(body, ";")]
                if all("," not in _own_level(r) for r in rows):
                    # MATLAB's own rule: without commas, spaces separate a row's entries
                    rows = [", ".join(_matlab_entries(r)) for r in rows]
                if all("," not in _own_level(r) for r in rows):
                    body = ", ".join(rows)
                else:
                    body = ", ".join(f"[{r}]" for r in rows)
            del out[start:]
            out.append(body + "]")
        else:
            out.append(ch)
    return "".join(out)


_BINARY = set("+-*/^@(,=<>")


def _matlab_entries(row: str) -> list[str]:
    """A MATLAB row's entries, split at spaces as MATLAB splits them: a space separates two
    entries unless an operator stands next to it -- but a sign written against what follows
    (``a -b``) starts an entry, as in MATLAB (``[a - b]`` is one entry, ``[a -b]`` two).

    >>> _matlab_entries("I1+I2+m2*q2^2 0"), _matlab_entries("a -b"), _matlab_entries("a - b")
    (['I1+I2+m2*q2^2', '0'], ['a', '-b'], ['a - b'])
    """
    entries, cur, i, n = [], [], 0, len(row)
    own = _own_level_mask(row)
    while i < n:
        ch = row[i]
        if ch.isspace() and own[i]:
            j = i
            while j < n and row[j].isspace():
                j += 1
            prev = "".join(cur).rstrip()[-1:]
            nxt = row[j:j + 1]
            signed = nxt in "+-" and j + 1 < n and not row[j + 1].isspace()
            if prev and nxt and prev not in _BINARY and (nxt not in _BINARY | set(")]") or signed):
                entries.append("".join(cur).strip())
                cur = []
            else:
                cur.append(" ")
            i = j
            continue
        cur.append(ch)
        i += 1
    entries.append("".join(cur).strip())
    return [e for e in entries if e]


def _own_level_mask(body: str) -> list[bool]:
    """For each character of ``body``, whether it stands at ``body``'s own level (outside
    every nested bracket and parenthesis; the brackets themselves are not)."""
    mask, depth = [], 0
    for ch in body:
        if ch in "([":
            depth += 1
            mask.append(False)
        elif ch in ")]":
            depth -= 1
            mask.append(False)
        else:
            mask.append(depth == 0)
    return mask


def _own_level(body: str) -> str:
    """``body`` with everything inside nested brackets or parentheses removed."""
    return "".join(ch for ch, own in zip(body, _own_level_mask(body)) if own)


def _split_own_level(body: str, sep: str) -> list[str]:
    parts, cur = [], []
    for ch, own in zip(body, _own_level_mask(body)):
        if ch == sep and own:
            parts.append("".join(cur))
            cur = []
        else:
            cur.append(ch)
    parts.append("".join(cur))
    return parts


#: a whole LaTeX condition ``X \in [a, b)`` (``\left[`` and ``\right)`` too)
_LATEX_INTERVAL = re.compile(r"^(?P<x>.+?)\\in\s*(?:\\left)?\s*(?P<lo>[\[(])(?P<a>[^,]+),(?P<b>[^,]+?)"
                             r"(?:\\right)?\s*(?P<hi>[\])])\s*$", re.S)


def latex_interval(text: str) -> str:
    r"""A LaTeX condition written as an interval, ``\|r\| \in [r_{mild}, r_{severe})``, as
    the comparisons it means (:func:`read_intervals` for text); anything else unchanged.

    >>> print(latex_interval(r"\|r\| \in [r_{mild}, r_{severe})"))
    {r_{mild}} \le {\|r\|} < {r_{severe}}
    >>> print(latex_interval(r"\|r\| \ge r_{low}"))
    \|r\| \ge r_{low}
    """
    m = _LATEX_INTERVAL.match(text.strip())
    if m is None:
        return text
    braced = {k: m[k].strip() if m[k].strip() in _INFINITE else "{%s}" % m[k].strip() for k in "ab"}
    return _interval("{%s}" % m["x"].strip(), m["lo"], braced["a"], braced["b"], m["hi"], r"\le")


def name_aliases(text: str, names) -> str:
    """A text answer's spellings of the exam's names as the names: an underscore before the
    index (``q_1``, ``I_1``, ``m_2``, ``g_0``, ``dq_1``), a dot written out (``q1dot``,
    ``q1_dot``, ``qdot1``, ``q1ddot``), ``dc2`` for ``d_c2``.  Only a token that is not
    itself a name and whose alias is one of ``names`` changes.

    >>> name_aliases("2*m_2*q_2*q1dot*q2_dot + g_0", {"m2", "q2", "dq1", "dq2", "g0"})
    '2*m2*q2*dq1*dq2 + g0'
    """
    def alias(m):
        word = m[0]
        if word in names:
            return word
        for candidate in _aliases_of(word):
            if candidate in names:
                return candidate
        return word

    return re.sub(r"\b[A-Za-z_]\w*\b", alias, text)


def _aliases_of(word: str) -> list[str]:
    """What ``word`` may spell (see :func:`name_aliases`), most literal first."""
    out = [re.sub(r"_(?=\d+$)", "", word), word.replace("_", "")]
    m = re.fullmatch(r"([A-Za-z]+?)_?(\d*)_?(dot|ddot|d|dd)_?(\d*)", word)
    if m and (m[2] or m[4]):
        prefix = "dd" if m[3] in ("ddot", "dd") else "d"
        out.append(f"{prefix}{m[1]}{m[2] or m[4]}")
    if re.fullmatch(r"dc_?2", word):
        out.append("d_c2")
    return out
