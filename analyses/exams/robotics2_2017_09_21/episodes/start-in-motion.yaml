# The episode starts with the arm already moving along the task (xdot_d(0)
# != 0).  The residual includes the initial momentum M(q0) qdot0; eq. (9) as
# printed omits it, which this episode shows (a shadow residual without it).
name: start-in-motion
description: starts at speed on a sinusoidal task; no contact
duration: 2.0
expected_states: [A]
trajectory:
  amplitude: [0.06, 0.05, -0.04, 0.0, 0.15, 0.15]
  frequency: 0.5
  mode: moving
