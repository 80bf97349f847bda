# A severe impact at the end effector: ||r|| jumps above r_severe within one
# control period, the robot abandons the task (A -> C), reacts with K_r r and
# comes to rest (friction plus a joint damping d = 10 1/s in C).
# The force acts along the line from the wrist centre to the tool point, so it
# puts no torque on the light wrist joints; 500 N for about 1.25 ms is enough to
# jump the band [r_mild, r_severe) in one period (||tau_c|| ~ 80 N m or more)
# and keeps every joint within the URDF's limits (a 1000 N, 5 ms blow across
# the tool spun joint 5 to 93 rad/s).
# On another arm the robot profile's impact turns the blow onto that arm's
# direction and gives it the impulse derived from its reflected inertia, its
# thresholds and its velocity limits, delivered within half a control period
# (0.5 ms): e.g. 0.17 N s on the Kinova Jaco2 (README, "Other robots").
name: severe-ee-impact
description: 500 N, 1.25 ms impact on the end effector towards the wrist centre, then free
duration: 3.0
expected_states: [A, C]
control:
  damping: 10.0
contacts:
  - site: ee
    profile: ramp
    force: [-322.5, 0.0, -382.0]   # N: 500 N along -(0.645, 0, 0.764)
    start: 0.5
    rise: 0.00025
    hold: 0.001
    fall: 0.00025
