"""The dynamic model ``M(q) ddq + c(q, dq) + g(q) = u`` of a described chain, by Lagrange.

From the kinematics (:mod:`.kinematics`): the kinetic energy
``T = 1/2 sum_i (m_i v_ci . v_ci + w_i . R_i I_i R_i^T w_i)`` with ``v_ci = J_vi dq`` and
``w_i = J_wi dq`` gives ``M = sum_i m_i J_vi^T J_vi + J_wi^T R_i I_i R_i^T J_wi`` (the
Hessian of T in dq); the Christoffel symbols of the first kind
``c_kij = (dM_kj/dq_i + dM_ki/dq_j - dM_ij/dq_k) / 2`` give ``C_kj = sum_i c_kij dq_i``
(so that dM/dt - 2C is skew-symmetric) and ``c = C dq``; the potential
``U = -sum_i m_i g0 . p_ci`` gives ``g = (dU/dq)^T``.  The working form is polynomial in
``sin q_i, cos q_i``; each result is then put in its textbook form (:func:`.trig.textbook`):
M collected by the link masses, c and g by their harmonics, common factors out.

>>> from robocheck.analyses.dynamics.description import read_description, robot_path
>>> model = lagrange_model(read_description(robot_path("planar-2R")))
>>> model.g[1]
d2*g0*m2*cos(q1 + q2)
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp


@dataclass(frozen=True)
class ChainDynamics:
    """The symbolic model of one chain, in textbook form.

    Shapes: ``M``, ``C`` n x n; ``c``, ``g`` n x 1; ``christoffel`` an Array n x n x n
    indexed ``[k, i, j]``; ``T``, ``U`` scalars.  ``poly`` holds the working polynomial
    forms (keys ``M``, ``c``, ``g``, ``U``) for the exact zero tests.
    """

    robot: object
    kinematics: object
    T: sp.Expr
    U: sp.Expr
    M: sp.ImmutableMatrix
    christoffel: sp.ImmutableDenseNDimArray
    C: sp.ImmutableMatrix
    c: sp.ImmutableMatrix
    g: sp.ImmutableMatrix
    poly: dict

    @property
    def vars(self):
        return self.kinematics.vars

    def equations_of_motion(self, u) -> sp.Matrix:
        """``M ddq + c + g - u`` (n x 1)."""
        ddq = sp.Matrix(self.robot.ddq)
        return self.M * ddq + self.c + self.g - sp.Matrix(u)


def inertia_matrix(kin, robot) -> sp.Matrix:
    """M(q) as polynomials in ``sin q, cos q`` (n x n, symmetric by construction)."""
    n = robot.n
    M = sp.zeros(n, n)
    for i, link in enumerate(robot.links):
        Jv, Jw, R = kin.linear_jacobians[i], kin.angular_jacobians[i], kin.rotation(i)
        M += link.mass * Jv.T * Jv
        if any(e != 0 for e in Jw) and any(e != 0 for e in link.inertia):
            M += Jw.T * (R * sp.Matrix(link.inertia) * R.T) * Jw
    v = kin.vars
    reduced = sp.zeros(n, n)
    for a in range(n):
        for b in range(a, n):  # one reduction per entry: the Fourier form drops s^2 + c^2 - 1
            reduced[a, b] = reduced[b, a] = _reduced(M[a, b], v)
    return reduced


def _reduced(poly, v) -> sp.Expr:
    """A polynomial in ``s, c`` with ``s^2 + c^2 = 1`` applied: the canonical polynomial
    of its Fourier form (smaller for what follows)."""
    from robocheck.analyses.dynamics.trig import textbook_from

    return v.poly(textbook_from(v.fourier(poly), v))


def potential_energy(kin, robot) -> sp.Expr:
    """U(q) = -sum_i m_i g0 . p_ci, zero where every centre of mass is at the origin."""
    g0 = sp.Matrix(robot.gravity)
    return sp.expand(-sum(link.mass * (g0.T * p)[0]
                          for link, p in zip(robot.links, kin.com_positions)))


def christoffel_symbols(M, kin, robot) -> list:
    """``c[k][i][j]`` (polynomial forms), from the derivatives of M."""
    n = robot.n
    d = [[[kin.vars.derivative(M[a, b], robot.q[k], kin.revolute[k]) for k in range(n)]
          for b in range(n)] for a in range(n)]  # d[a][b][k] = dM_ab/dq_k
    return [[[sp.expand((d[k][j][i] + d[k][i][j] - d[i][j][k]) / 2) for j in range(n)]
             for i in range(n)] for k in range(n)]


def lagrange_model(robot) -> ChainDynamics:
    """Derive the model of ``robot`` (a :class:`~.description.RobotDescription`)."""
    from robocheck.analyses.dynamics.kinematics import chain_kinematics
    from robocheck.analyses.dynamics.trig import textbook_from

    kin = chain_kinematics(robot)
    v, n = kin.vars, robot.n
    dq = sp.Matrix(robot.dq)
    M = inertia_matrix(kin, robot)
    U = potential_energy(kin, robot)
    gamma = christoffel_symbols(M, kin, robot)
    C = sp.Matrix(n, n, lambda k, j: sp.expand(sum(gamma[k][i][j] * dq[i] for i in range(n))))
    c = (C * dq).applyfunc(sp.expand)
    g = sp.Matrix([kin.vars.derivative(U, q, r) for q, r in zip(robot.q, kin.revolute)])

    def form(e, group=None):
        return textbook_from(v.fourier(e), v, group)

    masses = robot.masses
    Mt = sp.ImmutableMatrix(n, n, lambda a, b: form(M[a, b], masses))
    T = form(sp.expand((dq.T * M * dq)[0] / 2), masses)
    return ChainDynamics(
        robot=robot, kinematics=kin, T=T, U=form(U, masses),
        M=Mt,
        christoffel=sp.ImmutableDenseNDimArray(
            [[[form(gamma[k][i][j]) for j in range(n)] for i in range(n)] for k in range(n)]),
        C=sp.ImmutableMatrix(C.applyfunc(form)), c=sp.ImmutableMatrix(c.applyfunc(form)),
        g=sp.ImmutableMatrix(g.applyfunc(form)),
        poly={"M": sp.ImmutableMatrix(M), "c": sp.ImmutableMatrix(c),
              "g": sp.ImmutableMatrix(g), "U": U, "C": sp.ImmutableMatrix(C)})
