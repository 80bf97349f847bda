"""Kernels of the ``h-extrema`` analysis (Exercise 1, point b).

At rest and with ``alpha = 0`` the squared end-effector acceleration of the
RP robot is (eq. (8) of the official solution)

    ||pdd0||^2 = F^2 / m2^2 + tau^2 h(q2),
    h(q2) = ((q2 + d_c2) / (I1 + I2 + m2 q2^2))^2,

where ``q2`` is the position of the centre of mass of link 2 along the
prismatic axis and the end effector sits at ``q2 + d_c2``.  This module
holds

* :class:`TangentialGain`: the symbolic side (``h``, its factored
  derivative, the stationary points, ``q2_max`` clipped to the stroke as a
  Piecewise, the crossover ratio, the limit ``I1 -> 0``...), one property
  per quantity, over the documented symbols of :mod:`analyses.symbols`;
* vectorised numpy kernels named after what they return (``h_values``,
  ``q2_max_values``, ``crossover_ratio_value``, ``accel_norm_sq``...);
* the independent numeric maximisers used by the checks
  (:func:`grid_maximum`, vectorised, and :func:`scipy_maximum`, a dense
  grid refined by :func:`scipy.optimize.minimize_scalar`), the comparison
  :func:`compare_maxima`, and :func:`sweep`, the benchmarked ratio sweep.

Two facts used throughout, both verified by the checks rather than assumed:
at a stationary point with ``q2 != -d_c2`` the condition
``A + m2 q^2 = 2 m2 q (q + d_c2)`` (``A = I1 + I2``) gives
``h = 1 / (4 m2^2 q^2)``; and ``q2_plus = -d_c2 + sqrt(d_c2^2 + A/m2) <= L2``
exactly when ``A <= m2 L2 (L2 + 2 d_c2)``.

Examples
--------
The exam's uniform rod (m2 = 1 kg, L2 = 0.5 m, I2 = m2 L2^2/12) at
I1/I2 = 0.01:

>>> I2v = 0.5**2 / 12
>>> round(float(q2_max_values(0.01 * I2v, I2v, 1.0, 0.25, 0.5)), 6)
0.039036
"""

from __future__ import annotations

import math

import numpy as np
import sympy as sp

from robocheck.analyses.core.symbols import Fmax, I1, I2, L2, Tmax, d_c2, m2, q2

#: uniform thin rod: CoM at mid-length, I2 about the CoM
ROD = {d_c2: L2 / 2, I2: m2 * L2**2 / 12}


class TangentialGain:
    """Symbolic study of ``h(q2)``, the tangential gain of motor 1.

    One property per quantity; every expression is written over the
    documented symbols ``q2 I1 I2 m2 d_c2 L2 Tmax Fmax`` so that its
    ``str()`` can be re-parsed with ``sympy.Symbol(name)``.

    Examples
    --------
    >>> g = TangentialGain()
    >>> g.q2_min
    -d_c2
    >>> g.crossover_ratio_rod
    23
    >>> g.q2_max_limit_I1_to_0_rod
    -L2/2 + sqrt(3)*L2/3
    """

    # -- the function and its derivative -------------------------------
    @property
    def inertia_seen_by_motor1(self) -> sp.Expr:
        """``I1 + I2 + m2 q2^2``, the (1,1) entry of M(q) [kg m^2]."""
        return I1 + I2 + m2 * q2**2

    @property
    def h(self) -> sp.Expr:
        """``h(q2)`` for a general link 2 [1/(kg^2 m^2)]."""
        return ((q2 + d_c2) / self.inertia_seen_by_motor1) ** 2

    @property
    def h_rod(self) -> sp.Expr:
        """``h(q2)`` for the uniform thin rod (``d_c2 = L2/2``, ``I2 = m2 L2^2/12``)."""
        return self.h.subs(ROD)

    @property
    def quadratic_factor(self) -> sp.Expr:
        """The quadratic factor of ``dh/dq2``'s numerator (up to the factor 2 (q2 + d_c2))."""
        return I1 + I2 - m2 * q2**2 - 2 * m2 * d_c2 * q2

    @property
    def dh_dq2(self) -> sp.Expr:
        """``dh/dq2`` in factored form: one linear and one quadratic factor."""
        return 2 * (q2 + d_c2) * self.quadratic_factor / self.inertia_seen_by_motor1**3

    # -- stationary points ---------------------------------------------
    @property
    def root_offset(self) -> sp.Expr:
        """``sqrt(d_c2^2 + (I1 + I2)/m2)``, the half distance between the quadratic's roots."""
        return sp.sqrt(d_c2**2 + (I1 + I2) / m2)

    @property
    def q2_plus(self) -> sp.Expr:
        """Upper root of the quadratic factor (the maximum when inside the stroke)."""
        return -d_c2 + self.root_offset

    @property
    def q2_minus(self) -> sp.Expr:
        """Lower root of the quadratic factor."""
        return -d_c2 - self.root_offset

    @property
    def stationary_points(self) -> tuple[sp.Expr, sp.Expr, sp.Expr]:
        """``(-d_c2, q2_plus, q2_minus)``: the zeros of ``dh/dq2``."""
        return (-d_c2, self.q2_plus, self.q2_minus)

    @property
    def q2_min(self) -> sp.Expr:
        """The minimiser of ``h``: the end effector on the axis of joint 1."""
        return -d_c2

    @property
    def interior_condition(self) -> sp.Expr:
        """``q2_plus <= L2`` rewritten without the square root."""
        return sp.Le(I1 + I2, m2 * L2 * (L2 + 2 * d_c2))

    @property
    def q2_max(self) -> sp.Piecewise:
        """The maximiser over ``[-L2, L2]``: ``q2_plus`` clipped to the stroke end."""
        return sp.Piecewise((self.q2_plus, self.interior_condition), (L2, True))

    @property
    def q2_max_rod(self) -> sp.Piecewise:
        """``q2_max`` for the uniform rod."""
        cond = self.interior_condition.subs(ROD)  # increasing in I1 on the left
        # linear in I1: solve_linear gives sp.solve's root without its general machinery
        # (0.1 s), else (0 or another symbol first) the general solve
        solved, boundary = sp.solve_linear(cond.lhs - cond.rhs, symbols=[I1])
        if solved != I1:
            boundary = sp.solve(sp.Eq(cond.lhs, cond.rhs), I1)[0]
        return sp.Piecewise((self.q2_plus.subs(ROD), sp.Le(I1, boundary)), (L2, True))

    @property
    def h_at_interior_max(self) -> sp.Expr:
        """``h(q2_plus) = (root_offset + d_c2)^2 / (4 (I1 + I2)^2)``."""
        return (self.root_offset + d_c2) ** 2 / (4 * (I1 + I2) ** 2)

    @property
    def h_max(self) -> sp.Piecewise:
        """``max h`` over the stroke."""
        return sp.Piecewise((self.h_at_interior_max, self.interior_condition),
                            (self.h.subs(q2, L2), True))

    @property
    def H(self) -> sp.Expr:
        """``H = Fmax^2/m2^2 + Tmax^2 max h``, the largest ``||pdd0||^2`` [m^2/s^4]."""
        return Fmax**2 / m2**2 + Tmax**2 * self.h_max

    # -- regimes ---------------------------------------------------------
    @property
    def crossover_ratio(self) -> sp.Expr:
        """The ratio I1/I2 at which ``q2_plus = L2`` (general link 2)."""
        return m2 * L2 * (L2 + 2 * d_c2) / I2 - 1

    @property
    def crossover_ratio_rod_inertia(self) -> sp.Expr:
        """``crossover_ratio`` with ``I2 = m2 L2^2/12`` and ``d_c2`` free."""
        return sp.expand(self.crossover_ratio.subs(I2, m2 * L2**2 / 12))

    @property
    def crossover_ratio_rod(self) -> sp.Expr:
        """``crossover_ratio`` for the uniform rod: a pure number."""
        return sp.simplify(self.crossover_ratio.subs(ROD))

    @property
    def second_root_margin(self) -> sp.Expr:
        """``I1 + I2 - m2 L2 (L2 - 2 d_c2)``: positive exactly when ``q2_minus < -L2``."""
        return I1 + I2 - m2 * L2 * (L2 - 2 * d_c2)

    @property
    def second_root_condition(self) -> sp.Expr:
        """``q2_minus < -L2`` rewritten without the square root."""
        return sp.Gt(I1 + I2, m2 * L2 * (L2 - 2 * d_c2))

    @property
    def q2_max_limit_I1_to_0(self) -> sp.Piecewise:
        """``lim q2_max`` as ``I1 -> 0`` for a general link 2."""
        # q2_plus is continuous in I1 >= 0, so the limit is the value at I1 = 0
        # (the check ``limit-I1-to-0`` confirms it with sympy.limit)
        q = self.q2_plus.subs(I1, 0)
        return sp.Piecewise((q, sp.Le(I2, m2 * L2 * (L2 + 2 * d_c2))), (L2, True))

    @property
    def q2_max_limit_I1_to_0_rod(self) -> sp.Expr:
        """``lim q2_max`` as ``I1 -> 0`` for the uniform rod: ``L2 (1/sqrt(3) - 1/2)``."""
        return sp.limit(self.q2_plus.subs(ROD), I1, 0)

    @property
    def exam_taylor_estimate(self) -> sp.Expr:
        """The expansion behind the exam's ``q2_max ~ L2/12``.

        Drop ``I1/m2``, then expand ``sqrt(a^2 + eps)`` to first order in
        ``eps`` about ``a = L2/2`` with ``eps = L2^2/12``: this gives
        ``-L2/2 + L2/2 + (L2^2/12)/(2 (L2/2)) = L2/12``.  The expansion
        parameter ``eps/a^2 = 1/3`` is not small, hence the error.
        """
        eps = sp.Symbol("eps", positive=True)
        expr = -L2 / 2 + sp.sqrt(L2**2 / 4 + eps)
        first_order = sp.series(expr, eps, 0, 2).removeO()
        return sp.simplify(first_order.subs(eps, L2**2 / 12))

    @property
    def q2_max_series_in_I1_rod(self) -> sp.Expr:
        """First-order expansion of the rod's ``q2_plus`` in ``I1`` about 0."""
        return sp.series(self.q2_plus.subs(ROD), I1, 0, 2).removeO()

    @property
    def h_dc2_zero(self) -> sp.Expr:
        """``h`` with the centre of mass at the tip (``d_c2 = 0``)."""
        return self.h.subs(d_c2, 0)

    @property
    def q2_max_dc2_zero(self) -> sp.Piecewise:
        """``|q2_max|`` at ``d_c2 = 0``: ``sqrt((I1 + I2)/m2)`` clipped to ``L2``."""
        return sp.Piecewise((sp.sqrt((I1 + I2) / m2), sp.Le(I1 + I2, m2 * L2**2)), (L2, True))


# ---------------------------------------------------------------------------
# vectorised numeric kernels (SI units; arguments broadcast as numpy arrays)


def h_values(q2, I1, I2, m2, d_c2):
    """``h(q2)`` [1/(kg^2 m^2)], broadcasting over all arguments.

    >>> float(h_values(0.5, 0.0, 0.25 / 12, 1.0, 0.25)) == (0.75 / (1/48 + 1/4))**2
    True
    """
    q2 = np.asarray(q2, dtype=float)
    return ((q2 + d_c2) / (I1 + I2 + m2 * q2 * q2)) ** 2


def q2_plus_values(I1, I2, m2, d_c2):
    """Upper root of the quadratic factor, unclipped [m]."""
    d = np.asarray(d_c2, dtype=float)
    return -d + np.sqrt(d * d + (np.asarray(I1, dtype=float) + I2) / m2)


def q2_max_values(I1, I2, m2, d_c2, L2):
    """The maximiser of ``h`` over ``[-L2, L2]`` (closed form, clipped) [m].

    >>> float(q2_max_values(50 * 0.25 / 12, 0.25 / 12, 1.0, 0.25, 0.5))
    0.5
    """
    return np.minimum(q2_plus_values(I1, I2, m2, d_c2), L2)


def h_max_values(I1, I2, m2, d_c2, L2):
    """``max h`` over the stroke from the closed form [1/(kg^2 m^2)]."""
    return h_values(q2_max_values(I1, I2, m2, d_c2, L2), I1, I2, m2, d_c2)


def crossover_ratio_value(m2, L2, d_c2, I2) -> float:
    """I1/I2 at which the maximum reaches the stroke end.

    Below it the maximum is interior, above it at ``q2 = L2``.  A value
    ``<= 0`` means the maximum is at the stroke end for every ratio.

    >>> crossover_ratio_value(1.0, 0.5, 0.25, 0.25 / 12)
    23.0
    """
    return float(m2 * L2 * (L2 + 2 * d_c2) / I2 - 1)


def accel_norm_sq(q1, q2, tau, F, I1, I2, m2, d_c2):
    """``||pdd0||^2`` at rest and ``alpha = 0``, from the dynamics directly.

    ``qdd = M(q)^-1 (tau, F)`` with ``M = diag(I1 + I2 + m2 q2^2, m2)``, and
    ``pdd0 = J(q) qdd`` with the Jacobian of ``p = (q2 + d_c2)(cos q1, sin q1)``
    (at rest the ``Jdot qdot`` term vanishes).  Deliberately not written
    through ``h``, so that it can check ``H``.  Broadcasts [m^2/s^4].
    """
    q1 = np.asarray(q1, dtype=float)
    q2 = np.asarray(q2, dtype=float)
    ddq1 = tau / (I1 + I2 + m2 * q2 * q2)
    ddq2 = F / m2
    c, s = np.cos(q1), np.sin(q1)
    r = q2 + d_c2
    ax = c * ddq2 - r * s * ddq1
    ay = s * ddq2 + r * c * ddq1
    return ax * ax + ay * ay


def accel_norm_sq_pinocchio(robot, q1, q2, tau, F) -> float:
    """``||pdd0||^2`` at rest from Pinocchio's ABA and frame acceleration.

    ``robot`` is the RP robot of :func:`analyses.rp_pinocchio.build_model`
    (at ``alpha = 0``, the setting of eq. (8)).
    """
    from robocheck.analyses.rp.pinocchio_check import pinocchio_terms

    acc = pinocchio_terms(robot, [q1, q2], [0.0, 0.0], [tau, F])["pdd0"]
    return float(acc @ acc)


# ---------------------------------------------------------------------------
# independent numeric maximisers


_GOLDEN = (math.sqrt(5.0) - 1.0) / 2.0


def _golden_max(f, a, b, iterations: int):
    """Vectorised golden-section maximisation of ``f`` on ``[a, b]`` (arrays)."""
    x1 = b - _GOLDEN * (b - a)
    x2 = a + _GOLDEN * (b - a)
    f1, f2 = f(x1), f(x2)
    for _ in range(iterations):
        left = f1 >= f2  # keep [a, x2], else keep [x1, b]
        a, b = np.where(left, a, x1), np.where(left, x2, b)
        x_new = np.where(left, b - _GOLDEN * (b - a), a + _GOLDEN * (b - a))
        f_new = f(x_new)
        x1, x2, f1, f2 = (np.where(left, x_new, x2), np.where(left, x1, x_new),
                          np.where(left, f_new, f2), np.where(left, f1, f_new))
    # the interval ends can beat the midpoint when the maximum is at a bound
    cands = np.stack([a, 0.5 * (a + b), b], axis=1)  # (n, 3): rows stay rows
    best = np.argmax(f(cands), axis=1)
    return cands[np.arange(len(best)), best]


def _zoom_bracket(f, a, b, points: int = 21, levels: int = 6):
    """Shrink brackets ``[a, b]`` (arrays) around the best of ``points`` samples, ``levels`` times.

    Each level keeps one sample step either side of the best sample, so a
    peak narrower than the outer grid step is still resolved before the
    golden section (which needs a unimodal bracket) takes over.  ``f`` takes
    an array of shape ``(n, points)``.
    """
    t = np.linspace(0.0, 1.0, points)
    for _ in range(levels):
        x = a[:, None] + (b - a)[:, None] * t[None, :]
        k = np.argmax(f(x), axis=1)
        a, b = (x[np.arange(len(k)), np.maximum(k - 1, 0)],
                x[np.arange(len(k)), np.minimum(k + 1, points - 1)])
    return a, b


def _row_function(sign, I1, I2, m2, d_c2):
    """``sign * h`` with per-row parameters, for x of shape (n,) or (n, k)."""
    def f(x):
        if x.ndim == 2:
            return sign * h_values(x, I1[:, None], I2[:, None], m2[:, None], d_c2[:, None])
        return sign * h_values(x, I1, I2, m2, d_c2)
    return f


def grid_maximum(I1, I2, m2, d_c2, L2, *, points: int = 1001, iterations: int = 48,
                 chunk: int = 2000):
    """Maximise ``h`` over ``[-L2, L2]`` numerically, vectorised over parameter sets.

    A dense grid of ``points`` samples locates the best sample on each side
    of ``q2 = 0`` (the two local maxima of ``h`` are never on the same side:
    ``q2_plus >= 0 >= -d_c2 >= q2_minus``); zoomed local grids, then a
    golden-section search, refine each within one grid step either side,
    and the better of the two wins.  Nothing of the closed form is used.
    Arguments broadcast to one shape ``(n,)``; returns ``(q2_arg, h_max)``
    arrays.

    >>> q, hm = grid_maximum(0.01 * 0.25 / 12, 0.25 / 12, 1.0, 0.25, 0.5)
    >>> round(float(q[0]), 6)
    0.039036
    """
    I1, I2, m2, d_c2, L2 = (np.atleast_1d(np.asarray(x, dtype=float))
                            for x in np.broadcast_arrays(I1, I2, m2, d_c2, L2))
    n = I1.shape[0]
    q_out = np.empty(n)
    h_out = np.empty(n)
    s = np.linspace(-1.0, 1.0, points)  # grid in units of L2; 0 is a node when points is odd
    step = s[1] - s[0]
    for lo in range(0, n, chunk):
        sl = slice(lo, lo + chunk)
        i1, i2, m, d, ell = (x[sl][:, None] for x in (I1, I2, m2, d_c2, L2))
        qg = s[None, :] * ell
        hg = h_values(qg, i1, i2, m, d)
        best_q, best_h = None, None
        for side in (s < 0, s >= 0):
            idx = np.flatnonzero(side)
            k = idx[np.argmax(hg[:, idx], axis=1)]
            sa = np.maximum(s[k] - step, s[idx[0]])
            sb = np.minimum(s[k] + step, s[idx[-1]])
            e = ell[:, 0]
            args = (i1[:, 0], i2[:, 0], m[:, 0], d[:, 0])
            f = _row_function(1.0, *args)
            za, zb = _zoom_bracket(f, sa * e, sb * e)
            q = _golden_max(f, za, zb, iterations)
            hv = h_values(q, *args)
            if best_q is None:
                best_q, best_h = q, hv
            else:
                better = hv > best_h
                best_q = np.where(better, q, best_q)
                best_h = np.where(better, hv, best_h)
        q_out[sl] = best_q
        h_out[sl] = best_h
    return q_out, h_out


def grid_minimum(I1, I2, m2, d_c2, L2, *, points: int = 1001, iterations: int = 60):
    """Minimise ``h`` over ``[-L2, L2]``: a dense grid, then golden section.

    Vectorised over parameter sets like :func:`grid_maximum`; returns
    ``(q2_arg, h_min)`` arrays.

    >>> q, hmin = grid_minimum(1.0, 0.02, 1.0, 0.1, 0.5)
    >>> round(float(q[0]), 9), float(hmin[0]) < 1e-15
    (-0.1, True)
    """
    I1, I2, m2, d_c2, L2 = (np.atleast_1d(np.asarray(x, dtype=float))
                            for x in np.broadcast_arrays(I1, I2, m2, d_c2, L2))
    s = np.linspace(-1.0, 1.0, points)
    step = s[1] - s[0]
    hg = h_values(s[None, :] * L2[:, None], I1[:, None], I2[:, None], m2[:, None],
                  d_c2[:, None])
    k = np.argmin(hg, axis=1)
    a = np.maximum(s[k] - step, -1.0) * L2
    b = np.minimum(s[k] + step, 1.0) * L2
    f = _row_function(-1.0, I1, I2, m2, d_c2)
    a, b = _zoom_bracket(f, a, b)
    q = _golden_max(f, a, b, iterations)
    return q, h_values(q, I1, I2, m2, d_c2)


def scipy_maximum(I1: float, I2: float, m2: float, d_c2: float, L2: float, *,
                  points: int = 4001) -> tuple[float, float]:
    """Maximise ``h`` over ``[-L2, L2]`` with a dense grid and scipy.

    Every local maximum of the grid (ends included) is resampled on a local
    grid one step either side, then refined by
    :func:`scipy.optimize.minimize_scalar` (bounded, within one local step
    either side); the best refined point wins.  Returns ``(q2_arg, h_max)``.
    """
    from scipy.optimize import minimize_scalar

    qg = np.linspace(-L2, L2, points)
    hg = h_values(qg, I1, I2, m2, d_c2)
    padded = np.concatenate([[-np.inf], hg, [-np.inf]])
    peaks = np.flatnonzero((padded[1:-1] >= padded[:-2]) & (padded[1:-1] >= padded[2:]))
    step = qg[1] - qg[0]
    best = (float(qg[np.argmax(hg)]), float(hg.max()))
    for k in peaks:
        # a local grid first: the bracket must hold one peak for Brent's method
        local = np.linspace(max(qg[k] - step, -L2), min(qg[k] + step, L2), 201)
        j = int(np.argmax(h_values(local, I1, I2, m2, d_c2)))
        a, b = local[max(j - 1, 0)], local[min(j + 1, 200)]
        res = minimize_scalar(lambda x: -h_values(x, I1, I2, m2, d_c2), bounds=(a, b),
                              method="bounded", options={"xatol": 1e-13 * L2})
        for x in (res.x, a, b):
            hx = float(h_values(x, I1, I2, m2, d_c2))
            if hx > best[1]:
                best = (float(x), hx)
    return best


def brute_force_H(I1: float, I2: float, m2: float, d_c2: float, L2: float, Tmax: float,
                  Fmax: float, *, points: int = 10001, zoom_levels: int = 3) -> float:
    """Largest ``||pdd0||^2`` found by brute force over q2, q1, tau and F.

    Evaluates :func:`accel_norm_sq` (the dynamics, not ``h``) on a grid of
    ``points`` values of q2 in [-L2, L2], q1 in {0, 1.1} rad, 5 values of tau
    in [-Tmax, Tmax] and 5 of F in [-Fmax, Fmax]; then re-grids q2 (201
    points) one step either side of the best sample, ``zoom_levels`` times.
    Nothing of the closed form is used.

    >>> round(brute_force_H(50 * 0.25 / 12, 0.25 / 12, 1.0, 0.25, 0.5, 1.0, 1.0), 9)
    1.326530612
    """
    q1 = np.array([0.0, 1.1])[None, :, None, None]
    tau = np.linspace(-Tmax, Tmax, 5)[None, None, :, None]
    force = np.linspace(-Fmax, Fmax, 5)[None, None, None, :]
    q = np.linspace(-L2, L2, points)
    best = -np.inf
    for level in range(zoom_levels + 1):
        vals = accel_norm_sq(q1, q[:, None, None, None], tau, force, I1, I2, m2, d_c2)
        per_q = vals.reshape(len(q), -1).max(axis=1)
        k = int(np.argmax(per_q))
        best = max(best, float(per_q[k]))
        if level < zoom_levels:
            q = np.linspace(q[max(k - 1, 0)], q[min(k + 1, len(q) - 1)], 201)
    return best


def compare_maxima(q_closed, h_closed, q_numeric, h_numeric, L2, d_c2, *, tol: float = 1e-6):
    """Compare a closed-form maximum with a numeric one.

    Positions agree when ``|q_closed - q_numeric| <= tol * L2``; values when
    ``|h_closed - h_numeric| <= tol * h_numeric``.  With ``d_c2 = 0`` the two
    maxima ``+-q*`` tie, so the position is compared up to sign there.
    Returns a dict of arrays: ``position_error`` (in units of L2),
    ``value_error`` (relative) and ``ok``.

    >>> r = compare_maxima([0.039035], [1.0], [0.039035], [1.0], 0.5, 0.25)
    >>> bool(r["ok"][0])
    True
    >>> bool(compare_maxima([0.0417], [1.0], [0.039035], [1.0], 0.5, 0.25)["ok"][0])
    False
    """
    qc, hc, qn, hn, ell, d = np.broadcast_arrays(*(np.atleast_1d(np.asarray(x, dtype=float))
                                                   for x in
                                                   (q_closed, h_closed, q_numeric, h_numeric,
                                                    L2, d_c2)))
    pos = np.abs(qc - qn) / ell
    pos = np.where(d == 0.0, np.minimum(pos, np.abs(qc + qn) / ell), pos)
    val = np.abs(hc - hn) / np.abs(hn)
    return {"position_error": pos, "value_error": val, "ok": (pos <= tol) & (val <= tol)}


def random_parameter_sets(n: int, seed: int) -> dict[str, np.ndarray]:
    """``n`` seeded random link-2 parameter sets spanning several decades.

    ``m2`` in [0.1, 10] kg and ``L2`` in [0.1, 2] m log-uniform, ``d_c2``
    uniform in [0, L2], ``I2 = c m2 L2^2`` with ``c`` log-uniform in
    [1e-3, 1], ``I1/I2`` log-uniform in [1e-3, 1e3].

    >>> p = random_parameter_sets(3, seed=1)
    >>> sorted(p), bool(np.all(p["d_c2"] <= p["L2"]))
    (['I1', 'I2', 'L2', 'd_c2', 'm2', 'ratio'], True)
    """
    rng = np.random.default_rng(seed)
    m = 10 ** rng.uniform(-1, 1, n)
    ell = 10 ** rng.uniform(-1, math.log10(2), n)
    d = rng.uniform(0, 1, n) * ell
    i2 = 10 ** rng.uniform(-3, 0, n) * m * ell**2
    ratio = 10 ** rng.uniform(-3, 3, n)
    return {"m2": m, "L2": ell, "d_c2": d, "I2": i2, "ratio": ratio, "I1": ratio * i2}


def sweep(ratios, m2: float, L2: float, d_c2: float, I2: float, *, points: int = 1001,
          tol: float = 1e-6) -> dict:
    """The closed form and its numeric check over many ratios I1/I2.

    Returns a dict with arrays ``ratio``, ``q2_max``, ``h_max``,
    ``stroke_end`` and the numeric ``q2_numeric``, ``h_numeric``, plus
    ``max_position_error``, ``max_value_error`` and ``passed``.

    >>> out = sweep([50, 0.01], 1.0, 0.5, 0.25, 0.25 / 12)
    >>> out["stroke_end"].tolist(), out["passed"]
    ([True, False], True)
    """
    ratios = np.asarray(ratios, dtype=float)
    i1 = ratios * I2
    qc = q2_max_values(i1, I2, m2, d_c2, L2)
    hc = h_values(qc, i1, I2, m2, d_c2)
    qn, hn = grid_maximum(i1, I2, m2, d_c2, L2, points=points)
    cmp = compare_maxima(qc, hc, qn, hn, L2, d_c2, tol=tol)
    return {
        "ratio": ratios, "q2_max": qc, "h_max": hc,
        "stroke_end": q2_plus_values(i1, I2, m2, d_c2) >= L2,
        "q2_numeric": qn, "h_numeric": hn,
        "max_position_error": float(cmp["position_error"].max()),
        "max_value_error": float(cmp["value_error"].max()),
        "passed": bool(cmp["ok"].all()),
    }
