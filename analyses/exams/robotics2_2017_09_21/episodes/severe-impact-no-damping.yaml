# The severe end-effector impact of severe-ee-impact under law (13) exactly as
# printed, tau = g + K_r r, without the optional joint damping: friction alone
# must bring the arm to rest once r has decayed.
name: severe-impact-no-damping
description: 500 N, 1.25 ms impact on the end effector towards the wrist centre; law (13) without damping
duration: 3.0
expected_states: [A, C]
control:
  damping: 0.0
contacts:
  - site: ee
    profile: ramp
    force: [-322.5, 0.0, -382.0]   # N: 500 N along -(0.645, 0, 0.764)
    start: 0.5
    rise: 0.00025
    hold: 0.001
    fall: 0.00025
