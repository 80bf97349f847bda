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
