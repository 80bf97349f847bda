"""Kernels of the ``collision-episodes`` analysis: the 6R arm of Exercise 2.

One module per quantity or stage, composed by :mod:`.simulator`:

* :mod:`.robot` -- loading a 6-DOF serial arm from URDF (Pinocchio), and the
  rigid-body quantities M, C, g and forward dynamics;
* :mod:`.task` -- end-effector position, ZYX Euler angles, the analytic
  Jacobian of eq. (2) and the drift term ``Jdot qdot``;
* :mod:`.friction` -- viscous plus smooth Coulomb joint friction;
* :mod:`.contact` -- external force profiles applied at a point of a link;
* :mod:`.plant` -- the true robot (model with contact-site frames, true
  friction; never mutated by an episode) and its RK4 over one period;
* :mod:`.sensors` -- encoders (quantisation, noise) and the velocity estimate;
* :mod:`.observer` -- the momentum residual of eq. (9) in discrete time;
* :mod:`.control` -- the control laws of states A, B, C (eqs. 11-13) and the
  named, injectable controllers (``tool``, ``printed``);
* :mod:`.statemachine` -- thresholds and the transition rules of Fig. 2;
* :mod:`.simulator` -- fixed-rate control loop, returns a :class:`.trace.Trace`;
* :mod:`.trace` -- what an episode leaves behind (arrays, transitions);
* :mod:`.episodes` -- episode YAML files parsed into frozen dataclasses (:mod:`.ranges`:
  the range of each of their numbers);
* :mod:`.audit` -- replay and residual audits, metrics (on a trace);
* :mod:`.figures` -- the per-episode plot (drawing only).

Importing this package imports nothing heavy; the modules import Pinocchio
and NumPy themselves.
"""
