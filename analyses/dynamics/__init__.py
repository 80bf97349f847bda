"""Symbolic dynamics of any small serial robot (1 to 4 joints, R or P) from a DH description.

The kernels of the ``dynamic-model`` analysis, each a module doing one thing:

* :mod:`.description` -- the robot description file (YAML, untrusted): parsed, bounded and
  refused in one line naming the file, the key and the line;
* :mod:`.kinematics` -- DH frames (standard or modified), link centres of mass and
  Jacobians, as polynomials in ``sin q_i``, ``cos q_i``;
* :mod:`.trig` -- the canonical (Fourier) form of trigonometric polynomials: the exact zero
  test and the textbook form (angles combined, masses collected, common factors out);
* :mod:`.lagrange` -- M(q), the Christoffel symbols, C(q, dq), c, g(q) by Lagrange;
* :mod:`.mechanics` -- the second symbolic route (``sympy.physics.mechanics.KanesMethod``);
* :mod:`.pinocchio_model` -- a :class:`pinocchio.Model` built from the same description,
  and the numeric cross-check;
* :mod:`.properties` -- M symmetric positive definite, dM/dt - 2C skew, energy balance.

Nothing here imports Pinocchio or scipy at module level but the modules that need them.
"""
