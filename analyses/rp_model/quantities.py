"""The rp-model quantities: key, meaning, unit and rendered left-hand side.

One line per quantity; the values come from :func:`.compute.quantity_values`
(the same dict that :func:`analyses.rp_model.reference` returns).
"""

from __future__ import annotations

from robocheck.analyses.core.result import Quantity

#: (key, meaning, unit, lhs) in report order
QUANTITIES = (
    ("T", "kinetic energy T = T1 + T2", "J", "T"),
    ("U", "potential energy of gravity in the plane tilted by alpha (zero at the origin)", "J", "U"),
    ("M", "inertia matrix M(q)", "kg m^2 (M11), kg (M22)", r"M(q)"),
    ("christoffel", "Christoffel symbols c[k][i][j] (nested list k, i, j, shape 2x2x2): c_k = sum_ij c[k][i][j] dq_i dq_j", "kg m", r"c_{kij}"),
    ("C", "factorisation C(q, dq) from the Christoffel symbols, c = C dq, dM/dt - 2C skew-symmetric", "kg m^2/s, kg m/s", r"C(q,\dot{q})"),
    ("c", "Coriolis and centrifugal vector", "N m, N", r"c(q,\dot{q})"),
    ("g", "gravity vector (dU/dq)^T", "N m, N", r"g(q)"),
    ("qdd0", "joint acceleration from rest, M^-1 ((tau, F) - g)", "rad/s^2, m/s^2", r"\ddot{q}_0"),
    ("p", "end-effector position in the plane", "m", r"p"),
    ("pdot", "end-effector velocity", "m/s", r"\dot{p}"),
    ("pdd0", "end-effector acceleration from rest (dq = 0, ddq = qdd0)", "m/s^2", r"\ddot{p}_0"),
    ("pdd0_norm2", "squared norm of pdd0 for general alpha (reduces to eq. (8) at alpha = 0)", "m^2/s^4", r"\|\ddot{p}_0\|^2"),
    ("q2_min", "q2 minimising ||pdd0||^2 at alpha = 0 (tau != 0)", "m", r"q^*_{2,min}"),
)


def quantities(values: dict) -> list[Quantity]:
    """The Quantity objects of a run, from the values keyed as in :data:`QUANTITIES`."""
    return [Quantity(key, values[key], meaning, unit, lhs)
            for key, meaning, unit, lhs in QUANTITIES]
