"""The structural properties of a derived model, each returning evidence a wrong model fails.

* :func:`positive_definiteness` -- M symmetric, smallest eigenvalue > 0 at sampled states
  and parameter draws;
* :func:`skew_residual` -- the entries of ``N + N^T``, ``N = dM/dt - 2C``, that are not
  identically zero (exact, by :func:`.trig.is_zero`);
* :func:`energy_balance` -- ``d(T + U)/dt = dq . u`` along a motion integrated with scipy.
"""

from __future__ import annotations

import numpy as np
import sympy as sp


def mass_matrix_rate(dyn) -> sp.Matrix:
    """dM/dt = sum_k dM/dq_k dq_k (n x n)."""
    robot, M = dyn.robot, sp.Matrix(dyn.M)
    return sp.Matrix(robot.n, robot.n, lambda a, b: sum(
        sp.diff(M[a, b], q) * dq for q, dq in zip(robot.q, robot.dq)))


def skew_residual(dyn, C=None) -> list:
    """``[(flat index, entry)]`` of ``N + N^T`` not identically zero (``C``: another
    factorisation, for tests)."""
    from robocheck.analyses.dynamics.trig import is_zero

    N = mass_matrix_rate(dyn) - 2 * sp.Matrix(dyn.C if C is None else C)
    S = N + N.T
    n = dyn.robot.n
    return [(a * n + b, S[a, b]) for a in range(n) for b in range(a, n)
            if not is_zero(S[a, b], dyn.vars)]


def physical(robot, values) -> bool:
    """Whether every link has a mass >= 0 and a positive semidefinite inertia at ``values``
    (a draw of real products of inertia may give a body no rigid body has)."""
    from robocheck.analyses.dynamics.pinocchio_model import numeric_value

    for link in robot.links:
        I = np.array([[numeric_value(e, values) for e in row] for row in link.inertia.tolist()])
        if numeric_value(link.mass, values) < 0 or np.min(np.linalg.eigvalsh(I)) < -1e-12:
            return False
    return True


def positive_definiteness(dyn, samples, evaluate) -> dict:
    """The smallest eigenvalue of M (and the asymmetry) over the physical ``samples`` of
    :func:`.pinocchio_model.draw_samples` (the others are counted, not judged)."""
    worst, asym, judged = np.inf, 0.0, 0
    for values, q, dq, ddq in samples:
        if not physical(dyn.robot, values):
            continue
        judged += 1
        M = evaluate(q, dq, ddq, values)["M"]
        asym = max(asym, float(np.max(np.abs(M - M.T))))
        worst = min(worst, float(np.min(np.linalg.eigvalsh((M + M.T) / 2))))
    return {"samples": judged, "non_physical_draws_skipped": len(samples) - judged,
            "min_eigenvalue": worst, "max_asymmetry": asym,
            "symbolic_symmetric": bool(sp.Matrix(dyn.M) == sp.Matrix(dyn.M).T)}


def energy_balance(dyn, values, *, t_end: float = 1.0, points: int = 101, M=None,
                   rtol: float = 1e-8) -> dict:
    """Integrate ``M ddq = u - c - g`` under ``u_i = cos((i + 2) t)`` with the input work as
    an extra state, and report ``max_t |E(t) - E(0) - W(t)|`` relative to
    ``max(max|W|, max|E - E0|, T(0), 1e-12)`` (``M``: another inertia matrix, for tests).

    DOP853 with rtol = atol = 1e-12, from ``q = 0.3, dq = 0.5`` at each joint.
    """
    from scipy.integrate import solve_ivp

    robot = dyn.robot
    n = robot.n
    params = list(values)
    args = [*robot.q, *robot.dq, *params]
    Msym = sp.Matrix(dyn.M if M is None else M)
    f_M = sp.lambdify(args, Msym, modules="numpy", cse=True)
    f_cg = sp.lambdify(args, sp.Matrix(dyn.c) + sp.Matrix(dyn.g), modules="numpy", cse=True)
    f_U = sp.lambdify(args, dyn.U, modules="numpy", cse=True)
    pv = [values[s] for s in params]

    def inputs(t):
        return np.cos((np.arange(n) + 2.0) * t)

    def rhs(t, x):
        q, dq = x[:n], x[n:2 * n]
        Mq = np.asarray(f_M(*q, *dq, *pv), dtype=float)
        rest = np.asarray(f_cg(*q, *dq, *pv), dtype=float).reshape(n)
        u = inputs(t)
        return np.concatenate([dq, np.linalg.solve(Mq, u - rest), [dq @ u]])

    x0 = np.concatenate([np.full(n, 0.3), np.full(n, 0.5), [0.0]])
    ts = np.linspace(0.0, t_end, points)
    sol = solve_ivp(rhs, (0.0, t_end), x0, method="DOP853", t_eval=ts, rtol=1e-12, atol=1e-12)

    def energy(x):
        q, dq = x[:n], x[n:2 * n]
        Mq = np.asarray(f_M(*q, *dq, *pv), dtype=float)
        return 0.5 * dq @ Mq @ dq + float(f_U(*q, *dq, *pv)), 0.5 * dq @ Mq @ dq

    E = np.array([energy(sol.y[:, k])[0] for k in range(sol.y.shape[1])])
    W = sol.y[2 * n]
    scale = max(float(np.max(np.abs(W))), float(np.max(np.abs(E - E[0]))),
                energy(x0)[1], 1e-12)
    residual = float(np.max(np.abs(E - E[0] - W))) / scale
    return {"relative_residual": residual, "rtol": rtol, "t_end": t_end,
            "success": bool(sol.success), "steps": int(sol.t.size),
            "inputs": "u_i = cos((i + 2) t), i = 0..n-1", "q0": 0.3, "dq0": 0.5}
