"""The domain over which Exercise 1's expressions are compared.

The ranges of the exam's symbols for :func:`analyses.core.compare.equivalent`:
the stroke ``q2 in [-L2, L2]``, the end effector on the link
``d_c2 in [0, L2]``, the tilt ``alpha in [0, pi/2]``, masses, lengths and
inertias positive (log-uniform over the decades around the exam's example,
m2 = 1 kg, L2 = 0.5 m), the same spans as the Pinocchio cross-check draws.

>>> from robocheck.analyses.core.compare import equivalent
>>> from robocheck.analyses.core.symbols import q2, d_c2
>>> equivalent(abs(q2 + d_c2), q2 + d_c2, EXAM_DOMAIN).equivalent
False
"""

import sympy as sp

from robocheck.analyses.core.compare import Domain, log_uniform
from robocheck.analyses.core.symbols import (F, Fmax, I1, I2, L2, Tmax, alpha, d_c2, ddq1, ddq2,
                                             dq1, dq2, g0, m2, q1, q2, t, tau)

EXAM_DOMAIN = Domain({
    q1: (-sp.pi, sp.pi), q2: (-L2, L2),
    dq1: (-2, 2), dq2: (-2, 2), ddq1: (-2, 2), ddq2: (-2, 2),
    I1: log_uniform(1e-3, 1), I2: log_uniform(1e-3, 1), m2: log_uniform(0.2, 5),
    L2: (0.2, 1), d_c2: (0, L2), g0: (0, 12), alpha: (0, sp.pi / 2),
    tau: (-5, 5), F: (-5, 5), Tmax: log_uniform(0.1, 10), Fmax: log_uniform(0.1, 10),
    t: (0, 10),
})
