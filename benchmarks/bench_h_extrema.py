"""Speed of the h-extrema analysis: ``make bench``.

The sweep is the closed form of q2_max (vectorised numpy) plus its numeric
check (dense grid and golden-section refinement, also vectorised) over
10,000 inertia ratios, for the exam's uniform rod (m2 = 1 kg, L2 = 0.5 m).
"""

import numpy as np

from robocheck.analyses.rp import h_kernels as K

RATIOS = np.logspace(-3, 3, 10_000)
ROD = dict(m2=1.0, L2=0.5, d_c2=0.25, I2=0.5**2 / 12)


def sweep_10k():
    out = K.sweep(RATIOS, ROD["m2"], ROD["L2"], ROD["d_c2"], ROD["I2"])
    if not out["passed"]:
        raise AssertionError("closed form and numeric check disagree in the sweep")
    return {"ratios": len(RATIOS), "max position error/L2": out["max_position_error"],
            "stroke end": int(out["stroke_end"].sum())}


def full_run():
    from robocheck.analyses import h_extrema as H
    from robocheck.analyses.core.params import resolve
    from robocheck.analyses.h_extrema import compute

    # the parameter-free symbolic work is cached per process: time it every repeat
    compute._symbolic_values.cache_clear()
    compute._symbolic_identities.cache_clear()
    result = H.run(resolve(H.PARAMS, validate=H.validate))
    return {"checks": len(result.checks), "status": result.status}


def reference_warm():
    from robocheck.analyses import h_extrema as H
    from robocheck.analyses.core.params import resolve

    p = resolve(H.PARAMS, validate=H.validate)
    H.reference(p)  # warm
    return {"keys": len(H.reference(p))}


BENCHMARKS = [
    ("h-extrema: sweep of 10,000 ratios (closed form + grid check)", 2.0, sweep_10k),
    ("h-extrema: full run, exam parameters (incl. figures)", None, full_run),
    ("h-extrema: reference(params), warm", 1.0, reference_warm),
]
