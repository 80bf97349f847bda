"""How the documented symbol names are displayed: dots over q, subscripts.

Machine output uses ``dq1``, ``ddq2``, ``d_c2``...; rendered output uses
\\dot q_1, \\ddot q_2, d_{c2}.  This table is shared by the LaTeX (hence
MathML) printing and the Typst printer, so both formats agree.
"""

from __future__ import annotations

import re

_GREEK = {
    "alpha", "beta", "gamma", "delta", "epsilon", "zeta", "eta", "theta", "iota",
    "kappa", "lambda", "mu", "nu", "xi", "pi", "rho", "sigma", "tau", "phi", "chi",
    "psi", "omega", "Gamma", "Delta", "Theta", "Lambda", "Xi", "Pi", "Sigma", "Phi",
    "Psi", "Omega",
}

_NAME = re.compile(r"^(?P<dots>d{0,2})(?P<base>q|p|r)(?P<index>\d+)$")


def split_name(name: str) -> tuple[int, str, str]:
    """Split a symbol name into (number of dots, base, subscript).

    >>> split_name("ddq2"), split_name("d_c2"), split_name("I1"), split_name("alpha")
    ((2, 'q', '2'), (0, 'd', 'c2'), (0, 'I', '1'), (0, 'alpha', ''))
    >>> split_name("Tmax"), split_name("g0")
    ((0, 'T', 'max'), (0, 'g', '0'))
    """
    m = _NAME.match(name)
    if m:
        return len(m.group("dots")), m.group("base"), m.group("index")
    if "_" in name:
        base, _, sub = name.partition("_")
        return 0, base, sub
    if name in _GREEK:
        return 0, name, ""
    m = re.match(r"^([A-Za-z])(\d+|max|min)$", name)
    if m:
        return 0, m.group(1), m.group(2)
    return 0, name, ""


def latex_name(name: str) -> str:
    """LaTeX for a symbol name.

    >>> latex_name("dq1"), latex_name("d_c2"), latex_name("alpha"), latex_name("Fmax")
    ('\\\\dot{q}_{1}', 'd_{c2}', '\\\\alpha', 'F_{max}')
    """
    dots, base, sub = split_name(name)
    body = f"\\{base}" if base in _GREEK else base
    if dots == 1:
        body = f"\\dot{{{body}}}"
    elif dots == 2:
        body = f"\\ddot{{{body}}}"
    return f"{body}_{{{sub}}}" if sub else body


def latex(expr) -> str:
    """sympy LaTeX of ``expr`` with the documented display names."""
    import sympy as sp

    names = {s: latex_name(s.name) for s in getattr(expr, "free_symbols", ())}
    return sp.latex(expr, symbol_names=names, mat_delim="(")
