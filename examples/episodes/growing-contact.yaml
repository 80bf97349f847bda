# The end effector moves into an obstacle (a spring wall, 500 N/m): first a
# mild contact (A -> B, position task kept, so the robot keeps pushing), then
# the force grows past r_severe (B -> C) and the robot backs off and stops.
name: growing-contact
description: end effector pushed into a 500 N/m wall by its own position task
duration: 3.0
expected_states: [A, B, C]
thresholds: {r_low: 1.0, r_mild: 2.0, r_severe: 6.0}
trajectory:
  amplitude: [0.10, 0.0, 0.0, 0.0, 0.0, 0.0]
  frequency: 0.25
  mode: rest
contacts:
  - link: tool0
    profile: spring
    stiffness: 500.0          # N/m
    normal: [-1.0, 0.0, 0.0]  # the wall pushes back along -x
    start: 0.3
    offset: 0.0
audit:
  # in B the wall holds the end effector back from p_d: the position error is
  # the penetration the task asks for, bounded but not small
  position_tolerance_b: 0.15
