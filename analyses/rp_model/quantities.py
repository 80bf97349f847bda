"""The rp-model quantities: key, meaning, unit and rendered left-hand side.

One line per quantity; the values come from :func:`.compute.quantity_values`
(the same dict that :func:`analyses.rp_model.reference` returns).
"""

from __future__ import annotations

from robocheck.analyses.core.symbols import Norm, dq_display, named, q_display

#: (key, meaning, unit, lhs) in report order; lhs over the notation grammar of
#: reports.notation (typeset by each printer)
QUANTITIES = (
    ("T", "kinetic energy T = T1 + T2", "J", named("T")),
    ("U", "potential energy of gravity in the plane tilted by alpha (zero at the origin)", "J", named("U")),
    ("M", "inertia matrix M(q)", "kg m^2 (M11), kg (M22)", named("M", q_display)),
    ("christoffel", "Christoffel symbols c[k][i][j] (nested list k, i, j, shape 2x2x2): c_k = sum_ij c[k][i][j] dq_i dq_j", "kg m", named("c_k,i,j")),
    ("C", "factorisation C(q, dq) from the Christoffel symbols, c = C dq, dM/dt - 2C skew-symmetric", "kg m^2/s, kg m/s", named("C", q_display, dq_display)),
    ("c", "Coriolis and centrifugal vector", "N m, N", named("c", q_display, dq_display)),
    ("g", "gravity vector (dU/dq)^T", "N m, N", named("g", q_display)),
    ("qdd0", "joint acceleration from rest, M^-1 ((tau, F) - g)", "rad/s^2, m/s^2", named("ddq_0")),
    ("p", "end-effector position in the plane", "m", named("p")),
    ("pdot", "end-effector velocity", "m/s", named("dp")),
    ("pdd0", "end-effector acceleration from rest (dq = 0, ddq = qdd0)", "m/s^2", named("ddp_0")),
    ("pdd0_norm2", "squared norm of pdd0 for general alpha (reduces to eq. (8) at alpha = 0)", "m^2/s^4", Norm(named("ddp_0"))**2),
    ("q2_min", "q2 minimising ||pdd0||^2 at alpha = 0 (tau != 0)", "m", named("q_2,min^*")),
)

