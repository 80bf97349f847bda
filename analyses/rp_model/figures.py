"""The figures of an rp-model Result: ||pdd0||^2 over the configurations and along q2.

The drawing kernels are :mod:`analyses.rp.figures`; this module feeds them
the run's lambdified squared norm and minimiser.
"""

from __future__ import annotations


def figures(ev) -> list:
    """The two figures of ||pdd0||^2 for the run's parameters."""
    from robocheck.analyses.core.symbols import BY_NAME
    from robocheck.analyses.rp.dynamics import numeric
    from robocheck.analyses.rp.figures import norm_along_q2, norm_over_configurations

    p, dyn = ev.params, ev.dyn
    norm2 = numeric(dyn.pdd0_norm2)
    q2_min = float(dyn.q2_min.subs({BY_NAME[k]: p[k] for k in ("d_c2", "L2", "m2", "I1", "I2")}))
    return [norm_over_configurations(norm2, p), norm_along_q2(norm2, p, q2_min)]
