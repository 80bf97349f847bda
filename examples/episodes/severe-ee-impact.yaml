# A severe impact at the end effector: ||r|| jumps above r_severe within one
# control period, the robot abandons the task (A -> C), reacts with K_r r and
# comes to rest by joint friction alone (no damping).
name: severe-ee-impact
description: 1000 N, 5 ms impact on the end effector, then free
duration: 3.0
expected_states: [A, C]
thresholds: {r_low: 1.0, r_mild: 2.0, r_severe: 6.0}
contacts:
  - link: tool0
    profile: ramp
    force: [-1000.0, 0.0, 0.0]
    start: 0.5
    rise: 0.0005
    hold: 0.003
    fall: 0.002
