"""The documented symbol names of machine output (the exam's notation).

Every sympy expression robocheck emits is written over these names, so that
``str(expr)`` can be re-parsed by anyone with ``sympy.Symbol(name)``:

``q1 q2 dq1 dq2 ddq1 ddq2 I1 I2 m2 d_c2 L2 g0 alpha tau F`` and, for the
bounds of Exercise 1, ``Tmax Fmax``; ``t`` is time.

All physical parameters are declared positive (``alpha`` is nonnegative);
joint variables are real.

>>> str(q2**2 * m2)
'm2*q2**2'
"""

import sympy as sp

t = sp.Symbol("t", real=True)
q1, q2 = sp.symbols("q1 q2", real=True)
dq1, dq2 = sp.symbols("dq1 dq2", real=True)
ddq1, ddq2 = sp.symbols("ddq1 ddq2", real=True)
I1, I2, m2, L2, g0 = sp.symbols("I1 I2 m2 L2 g0", positive=True)
d_c2 = sp.Symbol("d_c2", real=True)
alpha = sp.Symbol("alpha", nonnegative=True)
tau, F = sp.symbols("tau F", real=True)
Tmax, Fmax = sp.symbols("Tmax Fmax", positive=True)

q = sp.Matrix([q1, q2])
dq = sp.Matrix([dq1, dq2])
ddq = sp.Matrix([ddq1, ddq2])

#: name -> symbol, for every documented symbol
BY_NAME = {s.name: s for s in (t, q1, q2, dq1, dq2, ddq1, ddq2, I1, I2, m2, L2, g0,
                               d_c2, alpha, tau, F, Tmax, Fmax)}


# -- names of quantities (the left-hand sides the reports typeset) -------------
# A left-hand side is a sympy object built from symbols and undefined functions
# whose names follow the notation grammar of ``reports.notation.split_name``:
# ``[d|dd]base[_sub,sub...][^sup]``, e.g. ``q_2,max^*`` for q*_{2,max}; each
# printer (MathML, Typst) renders it through the one notation table.


class Norm(sp.Function):
    """The Euclidean norm ``||x||`` as an unevaluated display object, e.g. ``Norm(p)**2``.

    >>> Norm(sp.Symbol("ddp_0"))**2
    Norm(ddp_0)**2
    """

    nargs = 1


#: the joint vector and its rate as one symbol each, for left-hand sides such as M(q)
q_display, dq_display = sp.Symbol("q"), sp.Symbol("dq")


def named(name: str, *args) -> sp.Expr:
    """The symbol ``name``, or the undefined function ``name`` applied to ``args``.

    >>> named("M", sp.Symbol("q")), named("q_2,max^*")
    (M(q), q_2,max^*)
    """
    return sp.Function(name)(*args) if args else sp.Symbol(name)
