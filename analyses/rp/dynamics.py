"""Symbolic dynamics of the planar RP robot of Exercise 1, by Lagrange.

Everything is derived from the kinematics: the positions of link 2's centre
of mass and of the end effector as functions of ``q``, the angular velocity
of link 2, and gravity as a vector of the base frame for the plane tilted by
``alpha`` about ``x0``.  No dynamic term is typed in.

Geometry (official solution): joint 1 revolute about ``z0`` (angle ``q1``);
joint 2 prismatic along link 2's axis, ``q2`` being the position of link 2's
centre of mass on that axis; the end effector lies ``d_c2`` beyond the centre
of mass.  Link 1 has inertia ``I1`` about ``z0`` (its centre of mass on the
axis), link 2 mass ``m2`` and inertia ``I2`` about its centre of mass.

The kernels are small pure functions named after what they return; the
:func:`lagrange_model` bundles them into one :class:`RPDynamics`.

Examples
--------
>>> from robocheck.analyses.core.symbols import q1, q2, d_c2
>>> ee_position(q1, q2, d_c2).T
Matrix([[d_c2*cos(q1) + q2*cos(q1), d_c2*sin(q1) + q2*sin(q1), 0]])
>>> model = lagrange_model()
>>> model.M
Matrix([
[I1 + I2 + m2*q2**2,  0],
[                 0, m2]])
>>> model.q2_min
-d_c2
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import sympy as sp

from robocheck.analyses.rp.params import NUMERIC_ARGS, numeric_args
from robocheck.analyses.core.symbols import F, I1, I2, alpha, d_c2, ddq1, ddq2, dq1, dq2, g0, m2, q1, q2, tau

Q = sp.Matrix([q1, q2])
DQ = sp.Matrix([dq1, dq2])
DDQ = sp.Matrix([ddq1, ddq2])
#: generalized forces of the two actuators: torque of joint 1, force of joint 2
U_IN = sp.Matrix([tau, F])


# ---------------------------------------------------------------------------
# kinematics


def com_position(q1_, q2_) -> sp.Matrix:
    """Position (3x1, base frame, m) of link 2's centre of mass.

    >>> com_position(sp.Symbol("a"), 2).T
    Matrix([[2*cos(a), 2*sin(a), 0]])
    """
    return sp.Matrix([q2_ * sp.cos(q1_), q2_ * sp.sin(q1_), 0])


def ee_position(q1_, q2_, d_c2_) -> sp.Matrix:
    """Position (3x1, base frame, m) of the end effector, ``d_c2`` beyond the CoM."""
    axis = sp.Matrix([sp.cos(q1_), sp.sin(q1_), 0])
    return com_position(q1_, q2_) + d_c2_ * axis


def gravity_vector(g0_, alpha_) -> sp.Matrix:
    """Gravity acceleration (3x1, m/s^2) in base coordinates.

    The plane (x0, y0) is tilted by ``alpha`` about ``x0``: the vertical is
    rotated by ``alpha`` about ``x0``, so gravity is ``-g0`` times the
    vertical expressed in the base frame.

    >>> gravity_vector(sp.Symbol("g"), sp.Symbol("a")).T
    Matrix([[0, -g*sin(a), -g*cos(a)]])
    """
    # the base frame is the world frame rotated by R_x(alpha); the world's
    # vertical in base coordinates is R_x(alpha)^T e_z (sympy's rot_axis1
    # is that transpose)
    vertical = sp.rot_axis1(alpha_) * sp.Matrix([0, 0, 1])
    return -g0_ * vertical


def time_derivative(expr, q=Q, dq=DQ, ddq=DDQ):
    """d/dt of an expression in (q, dq) by the chain rule (q, dq as symbols).

    >>> time_derivative(sp.sin(q1) * dq2)
    ddq2*sin(q1) + dq1*dq2*cos(q1)
    """
    if isinstance(expr, sp.MatrixBase):
        return expr.applyfunc(lambda e: time_derivative(e, q, dq, ddq))
    out = 0
    for qi, dqi, ddqi in zip(q, dq, ddq):
        out += sp.diff(expr, qi) * dqi + sp.diff(expr, dqi) * ddqi
    return out


def pythagoras(expr) -> sp.Expr:
    """Expand and eliminate ``sin(q1)**2`` by ``1 - cos(q1)**2``.

    A targeted, cheap stand-in for ``trigsimp``: q1 is the only angle in the
    kinematics.

    >>> pythagoras(dq1**2 * (sp.sin(q1)**2 + sp.cos(q1)**2))
    dq1**2
    """
    e = sp.expand(expr)
    return sp.expand(e.subs(sp.sin(q1) ** 2, 1 - sp.cos(q1) ** 2))


# ---------------------------------------------------------------------------
# energies and the terms of M ddq + c + g = u


def kinetic_energy() -> sp.Expr:
    """T (J): link 1 spinning about z0, link 2 translating and spinning at dq1."""
    v_c2 = time_derivative(com_position(q1, q2))
    t1 = I1 * dq1**2 / 2
    t2 = m2 * (v_c2.T * v_c2)[0] / 2 + I2 * dq1**2 / 2
    return pythagoras(t1 + t2)


def potential_energy() -> sp.Expr:
    """U (J), zero at the origin: ``-m2 g . r_c2`` (link 1's CoM is on the axis)."""
    return sp.expand(-m2 * (gravity_vector(g0, alpha).T * com_position(q1, q2))[0])


def inertia_matrix(T) -> sp.Matrix:
    """M(q) (2x2): the Hessian of T with respect to dq."""
    return sp.hessian(T, DQ)


def christoffel_symbols(M) -> sp.ImmutableDenseNDimArray:
    """Christoffel symbols of the first kind, as an Array ``c[k, i, j]`` (2x2x2).

    ``c[k, i, j] = (dM_kj/dq_i + dM_ki/dq_j - dM_ij/dq_k) / 2``, so that
    ``c_k = sum_ij c[k, i, j] dq_i dq_j``.
    """
    n = M.shape[0]
    entries = [[[sp.expand((sp.diff(M[k, j], Q[i]) + sp.diff(M[k, i], Q[j])
                            - sp.diff(M[i, j], Q[k])) / 2)
                 for j in range(n)] for i in range(n)] for k in range(n)]
    return sp.ImmutableDenseNDimArray(entries)


def coriolis_matrix(christoffel) -> sp.Matrix:
    """The factorisation C(q, dq) with ``C[k, j] = sum_i c[k, i, j] dq_i``."""
    n = christoffel.shape[0]
    return sp.Matrix(n, n, lambda k, j: sp.expand(sum(christoffel[k, i, j] * DQ[i]
                                                       for i in range(n))))


def lagrange_equations(T, U) -> sp.Matrix:
    """The left-hand side ``d/dt dL/ddq - dL/dq`` (2x1), L = T - U."""
    L = T - U
    dL_ddq = sp.Matrix([sp.diff(L, v) for v in DQ])
    dL_dq = sp.Matrix([sp.diff(L, v) for v in Q])
    return (time_derivative(dL_ddq) - dL_dq).applyfunc(sp.expand)


def split_equations(lhs) -> tuple[sp.Matrix, sp.Matrix, sp.Matrix]:
    """Split ``lhs = M ddq + c + g`` into (M, c, g) by its dependence.

    M is the Jacobian in ddq; g is what remains at dq = ddq = 0; c is the rest.
    """
    M = lhs.jacobian(DDQ)
    at_rest = {v: 0 for v in list(DQ) + list(DDQ)}
    g = lhs.subs(at_rest).applyfunc(sp.expand)
    c = (lhs - M * DDQ - g).applyfunc(sp.expand)
    return M, c, g


def generalized_gravity(U) -> sp.Matrix:
    """g(q) = (dU/dq)^T (2x1)."""
    return sp.Matrix([sp.diff(U, v) for v in Q])


def rest_joint_acceleration(M, g) -> sp.Matrix:
    """qdd0 = M^-1 ((tau, F) - g): the joint acceleration at dq = 0."""
    return M.LUsolve(U_IN - g).applyfunc(sp.factor_terms)


def ee_acceleration_at_rest(p) -> sp.Matrix:
    """pdd at dq = 0 (same shape as ``p``), linear in the symbols ddq1, ddq2."""
    pdd = time_derivative(time_derivative(p))
    rest = pdd.subs({dq1: 0, dq2: 0})
    return rest.applyfunc(lambda e: sp.collect(sp.expand(e), [ddq1, ddq2], sp.factor_terms))


def squared_norm(v) -> sp.Expr:
    """``v . v``, trigonometrically simplified and collected in ddq1, ddq2."""
    return sp.collect(pythagoras((v.T * v)[0]), [ddq1, ddq2], sp.factor)


def at_acceleration(expr, qdd):
    """Substitute ddq = qdd (2x1) in ``expr``."""
    return expr.subs({ddq1: qdd[0], ddq2: qdd[1]})


def minimiser_over_q2(norm2_alpha0) -> sp.Expr:
    """The q2 minimising ||pdd0||^2 at alpha = 0, derived, not typed.

    The tau-dependent part of the norm is a ratio whose numerator is a
    polynomial in q2 and whose denominator is positive (M11^2); that part is
    >= 0, so its zeros are the global minimisers over q2 when tau != 0.
    """
    tau_part = sp.cancel(norm2_alpha0 - norm2_alpha0.subs(tau, 0))
    num, den = sp.fraction(sp.factor(tau_part))
    roots = list(sp.roots(sp.Poly(num, q2)))
    if len(roots) != 1:
        raise ArithmeticError(f"expected one minimiser of the tau term, got {roots}")
    return roots[0]


# ---------------------------------------------------------------------------
# the bundle


@dataclass(frozen=True)
class RPDynamics:
    """The symbolic dynamic model ``M ddq + c + g = (tau, F)`` and kinematics.

    Shapes: ``M``, ``C`` 2x2; ``c``, ``g``, ``qdd0``, ``p``, ``pdot``,
    ``pdd0`` 2x1 (planar, base frame); ``christoffel`` Array 2x2x2 indexed
    ``[k, i, j]``; the rest scalars.
    """

    T: sp.Expr
    U: sp.Expr
    M: sp.Matrix
    christoffel: sp.ImmutableDenseNDimArray
    C: sp.Matrix
    c: sp.Matrix
    g: sp.Matrix
    qdd0: sp.Matrix
    p: sp.Matrix
    pdot: sp.Matrix
    pdd0: sp.Matrix
    pdd0_norm2: sp.Expr
    q2_min: sp.Expr
    #: g obtained the other way: (dU/dq)^T, for the cross-check
    g_from_U: sp.Matrix

    def equations_of_motion(self) -> sp.Matrix:
        """``M ddq + c + g - (tau, F)`` (2x1), zero along every motion."""
        return self.M * DDQ + self.c + self.g - U_IN


@lru_cache(maxsize=1)
def lagrange_model() -> RPDynamics:
    """Derive the whole model (cached: the derivation is fully symbolic)."""
    T = kinetic_energy()
    U = potential_energy()
    M_from_T = inertia_matrix(T)
    M, c, g = split_equations(lagrange_equations(T, U))
    if (M - M_from_T).applyfunc(sp.expand) != sp.zeros(2, 2):  # pragma: no cover
        raise ArithmeticError("the Lagrange equations disagree with the Hessian of T")
    christoffel = christoffel_symbols(M)
    C = coriolis_matrix(christoffel)
    qdd0 = rest_joint_acceleration(M, g)
    p3 = ee_position(q1, q2, d_c2)
    p = p3[:2, :].applyfunc(sp.factor_terms)
    pdot = time_derivative(p).applyfunc(sp.factor_terms)
    pdd_rest = ee_acceleration_at_rest(p)
    pdd0 = at_acceleration(pdd_rest, qdd0)
    # the squared norm is simplified while still in ddq (a small sum of
    # squares), then evaluated at qdd0: the route of eqs. (6)-(7)
    norm2 = at_acceleration(squared_norm(pdd_rest), qdd0)
    q2_min = minimiser_over_q2(norm2.subs(alpha, 0))
    frozen = sp.ImmutableMatrix  # the cached model is shared: keep it immutable
    return RPDynamics(T=T, U=U, M=frozen(M), christoffel=christoffel, C=frozen(C),
                      c=frozen(c), g=frozen(g), qdd0=frozen(qdd0), p=frozen(p),
                      pdot=frozen(pdot), pdd0=frozen(pdd0), pdd0_norm2=norm2,
                      q2_min=q2_min, g_from_U=frozen(generalized_gravity(U)))


def numeric(expr):
    """A numpy function of :data:`NUMERIC_ARGS` evaluating ``expr``.

    >>> f = numeric(lagrange_model().M)
    >>> f(0, 2.0, 0, 0, 0, 0, 1.0, 0.5, 3.0, 0.1, 9.81, 0.0).tolist()
    [[13.5, 0.0], [0.0, 3.0]]
    >>> f(*numeric_args(dict(I1=1.0, I2=0.5, m2=3.0, d_c2=0.1, g0=9.81, alpha=0.0),
    ...                 q1=0, q2=2.0, dq1=0, dq2=0, tau=0, F=0)).tolist()
    [[13.5, 0.0], [0.0, 3.0]]
    """
    from robocheck.analyses.core.symbols import BY_NAME

    args = [BY_NAME[n] for n in NUMERIC_ARGS]
    return sp.lambdify(args, expr, modules="numpy", cse=True)


__all__ = ["RPDynamics", "lagrange_model", "numeric", "NUMERIC_ARGS", "numeric_args", "com_position",
           "ee_position", "gravity_vector", "kinetic_energy", "potential_energy",
           "inertia_matrix", "christoffel_symbols", "coriolis_matrix",
           "lagrange_equations", "split_equations", "generalized_gravity",
           "rest_joint_acceleration", "ee_acceleration_at_rest", "squared_norm", "at_acceleration",
           "minimiser_over_q2", "time_derivative", "pythagoras",
           "mass_matrix_leading_minors", "mass_matrix_time_derivative",
           "skew_symmetry_residual", "factorisation_residual", "q1_derivative",
           "energy_balance", "normal_form"]


# ---------------------------------------------------------------------------
# structural properties (each returns residuals, so a wrong model shows)


def normal_form(expr) -> sp.Expr:
    """A canonical form for zero tests: ``numerator / denominator`` with the
    numerator reduced modulo ``sin(q1)**2 + cos(q1)**2 - 1``.

    The numerator of the combined fraction is expanded as a polynomial in
    ``s = sin(q1)``, ``c = cos(q1)`` and the other symbols, and replaced by
    its remainder on division by ``s**2 + c**2 - 1`` in ``s`` (degree <= 1
    in ``s``).  That remainder is zero iff the numerator vanishes as a
    function, so the result is 0 exactly when ``expr`` is identically 0
    (for the rational expressions in q2, sin(q1), cos(q1) and the
    parameters that this model produces; q1 is its only angle besides
    alpha, which enters through sin(alpha) alone).  Cheaper than
    ``simplify`` or ``cancel`` on the larger expressions.

    >>> normal_form(sp.sin(q1)**2 / (1 - sp.cos(q1)**2) - 1)
    0
    >>> normal_form(sp.sin(q1)**4 - sp.cos(q1)**4 + 2*sp.cos(q1)**2 - 1)
    0
    >>> normal_form(sp.sin(q1)**3 + sp.cos(q1))
    -sin(q1)*cos(q1)**2 + sin(q1) + cos(q1)
    """
    from robocheck.analyses.core.compare import trig_normal_form

    return trig_normal_form(expr, angles=(q1,))


def _simplified(m) -> sp.Matrix:
    return sp.Matrix(m).applyfunc(normal_form)


def mass_matrix_leading_minors(M) -> list[sp.Expr]:
    """The leading principal minors of M, simplified.

    M is symmetric positive definite iff M = M^T and every minor is > 0
    (Sylvester's criterion); with the parameters declared positive, sympy
    decides the signs (``minor.is_positive``).

    >>> mass_matrix_leading_minors(lagrange_model().M)
    [I1 + I2 + m2*q2**2, m2*(I1 + I2 + m2*q2**2)]
    """
    n = M.shape[0]
    return [sp.factor(M[:k, :k].det()) for k in range(1, n + 1)]


def mass_matrix_time_derivative(M) -> sp.Matrix:
    """dM/dt along a motion (2x2)."""
    return time_derivative(M)


def skew_symmetry_residual(M, C) -> sp.Matrix:
    """``N + N^T`` with ``N = dM/dt - 2 C``: zero iff N is skew-symmetric."""
    N = mass_matrix_time_derivative(M) - 2 * C
    return _simplified(N + N.T)


def factorisation_residual(c, C) -> sp.Matrix:
    """``c - C dq`` simplified: zero iff C is a factorisation of c."""
    return _simplified(sp.Matrix(c) - C * DQ)


def q1_derivative(expr, at_alpha=None, *, reduce=True) -> sp.Expr:
    """``d expr / d q1``, at ``alpha = at_alpha`` when given, in normal form
    (unless ``reduce`` is false: for numeric evaluation only)."""
    e = expr if at_alpha is None else expr.subs(alpha, at_alpha)
    d = sp.diff(e, q1)
    return normal_form(d) if reduce else d


# ---------------------------------------------------------------------------
# energy balance along an integrated motion


def energy_balance(dynamics, params: dict, *, q0=(0.3, 0.1), dq0=(0.5, -0.2),
                   t_end: float = 2.0, amplitudes=(1.0, 1.0), points: int = 201,
                   M=None, c=None, g=None) -> dict:
    """Integrate the dynamics under inputs and compare d(T+U)/dt with dq.u.

    The inputs are ``tau(t) = A_tau cos(3 t)``, ``F(t) = A_F cos(2 t)``.
    The motion is integrated with :func:`scipy.integrate.solve_ivp`
    (DOP853, rtol = atol = 1e-12) using ``M``, ``c``, ``g`` (the model's by
    default; pass others to test a wrong model), with the input work
    ``W(t) = int dq.u dt`` as an extra state.  Two residuals are reported,
    both relative to ``max(max|W|, max|E - E0|, T(0))``:

    * ``integral``: ``max_t |E(t) - E(0) - W(t)|``;
    * ``pointwise``: ``max_t |dE/dt - dq.u|`` with dE/dt by the chain rule
      from T and U (scaled by the time span).

    ``T`` and ``U`` always come from ``dynamics``: a dynamic model that does
    not derive from them breaks the balance.

    Returns a dict with ``integral``, ``pointwise``, ``scale`` and the
    integration figures (``nfev``, ``points``, ``t_end``).
    """
    import numpy as np
    from scipy.integrate import solve_ivp

    M = dynamics.M if M is None else M
    c = dynamics.c if c is None else c
    g = dynamics.g if g is None else g
    accel = M.LUsolve(U_IN - c - g)
    E = dynamics.T + dynamics.U
    dE = time_derivative(E)  # linear in ddq
    def args(x, u):
        return numeric_args(params, q1=x[0], q2=x[1], dq1=x[2], dq2=x[3], tau=u[0], F=u[1])

    f_acc = numeric(accel)
    f_E = numeric(E)
    f_T = numeric(dynamics.T)
    from robocheck.analyses.core.symbols import BY_NAME

    f_dE = sp.lambdify([BY_NAME[n] for n in NUMERIC_ARGS] + [ddq1, ddq2], dE, "numpy")
    a_tau, a_F = amplitudes

    def inputs(t):
        return a_tau * np.cos(3.0 * t), a_F * np.cos(2.0 * t)

    def rhs(t, x):
        u = inputs(t)
        acc = np.asarray(f_acc(*args(x, u)), float).ravel()
        return [x[2], x[3], acc[0], acc[1], x[2] * u[0] + x[3] * u[1]]

    ts = np.linspace(0.0, t_end, points)
    sol = solve_ivp(rhs, (0.0, t_end), [*q0, *dq0, 0.0], method="DOP853",
                    rtol=1e-12, atol=1e-12, t_eval=ts)
    if not sol.success:  # pragma: no cover - smooth, non-stiff dynamics
        raise ArithmeticError(f"integration failed: {sol.message}")
    x = sol.y
    energy = np.array([f_E(*args(x[:4, k], (0, 0))) for k in range(len(ts))], float)
    work = x[4]
    delta = energy - energy[0]
    rates, powers = [], []
    for k, t in enumerate(ts):
        u = inputs(t)
        acc = np.asarray(f_acc(*args(x[:4, k], u)), float).ravel()
        rates.append(float(f_dE(*args(x[:4, k], u), acc[0], acc[1])))
        powers.append(x[2, k] * u[0] + x[3, k] * u[1])
    scale = max(float(np.max(np.abs(work))), float(np.max(np.abs(delta))),
                float(f_T(*args(x[:4, 0], (0, 0)))))
    integral = float(np.max(np.abs(delta - work))) / scale
    pointwise = float(np.max(np.abs(np.array(rates) - np.array(powers)))) * t_end / scale
    return {"integral": integral, "pointwise": pointwise, "scale": scale,
            "nfev": int(sol.nfev), "points": points, "t_end": t_end,
            "inputs": f"tau = {a_tau:g} cos(3 t) N m, F = {a_F:g} cos(2 t) N",
            "q0": list(q0), "dq0": list(dq0)}
