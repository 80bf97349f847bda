"""Kernels of the ``collision-episodes`` analysis: the 6R arm of Exercise 2.

One module per quantity or stage, composed by :mod:`.simulator`:

* :mod:`.robot` -- loading a 6-DOF serial arm from URDF (Pinocchio), and the
  rigid-body quantities M, C, g and forward dynamics;
* :mod:`.task` -- end-effector position, ZYX Euler angles, the analytic
  Jacobian of eq. (2) and the drift term ``Jdot qdot``;
* :mod:`.friction` -- viscous plus smooth Coulomb joint friction;
* :mod:`.control` -- the control laws of states A, B, C (eqs. 11-13);
* :mod:`.observer` -- the momentum residual of eq. (9) in discrete time;
* :mod:`.contact` -- external force profiles applied at a point of a link;
* :mod:`.statemachine` -- thresholds and the transition rules of Fig. 2;
* :mod:`.simulator` -- fixed-rate control, RK4 plant, sensors;
* :mod:`.episodes` -- episode YAML files and their validation;
* :mod:`.audit` -- replay and residual audits, metrics;
* :mod:`.figures` -- per-episode plots.

Importing this package imports nothing heavy; the modules import Pinocchio
and NumPy themselves.
"""
