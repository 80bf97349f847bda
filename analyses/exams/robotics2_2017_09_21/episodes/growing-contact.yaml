# The end effector moves into an obstacle (a spring wall, 500 N/m): first a
# mild contact (A -> B, position task kept, so the robot keeps pushing), then
# the force grows past r_severe (B -> C) and the robot backs off and stops
# (friction plus a joint damping d = 10 1/s in C).
# The motion and the wall's normal lie along the line from the wrist centre to
# the tool point: the wall puts no torque on the light wrist, and in B the
# wrist cannot ease the push by turning, so the shoulder and elbow keep
# pushing (a wall across that line spins joint 5 past its 1.9 rad/s limit).
name: growing-contact
description: end effector pushed into a 500 N/m wall by its own position task, towards the wrist centre
duration: 3.0
expected_states: [A, B, C]
trajectory:
  amplitude: [0.0645, 0.0, 0.0764, 0.0, 0.0, 0.0]   # 0.1 m along (0.645, 0, 0.764)
  frequency: 0.25
  mode: rest
contacts:
  - site: ee
    profile: spring
    stiffness: 500.0          # N/m
    normal: [-0.645, 0.0, -0.764]  # the wall pushes back towards the wrist centre
    start: 0.3
    offset: 0.0
control:
  damping: 10.0
audit:
  # in B the wall holds the end effector back from p_d: the position error is
  # the penetration the task asks for, bounded but not small
  position_tolerance_b: 0.15
