# robot profile of ur10 (derived; derived: home, trajectory_amplitude, friction, threshold_scale, sites)
# home: smallest singular value of J 0.373 (maximised over the limits' interior)
# trajectory_amplitude: the default amplitudes times 1 (kept inside limits and margins)
# threshold_scale: reference contact torques / the built-in arm's: forearm 1.46, ee 1.18; free-motion noise floor 0.36 N m (0.695 N m with the 300 Hz filter, 1.13 N m with the mismatched model); scale 1.74
robot: ur10
urdf: ur10
ee_frame: tool0
home: [0.0, 1.2571, -2.0587, -1.8239, 1.2384, 0.0]
trajectory_amplitude: [0.05, 0.05, -0.04, 0.0, 0.1, 0.1]
friction:
  viscous: [2.64, 2.64, 1.2, 0.432, 0.2512, 0.0217]
  coulomb: [1.65, 1.65, 0.75, 0.27, 0.157, 0.0136]
  v_smooth: 0.1
encoder_resolution: 1.0e-07
threshold_scale: 1.74
sites:
  ee:
    link: tool0
    point: [0.0, 0.0, 0.0]
  wrist:
    link: wrist_2_link
    point: [0.0, 0.0, 0.0]
  forearm:
    link: forearm_link
    point: [0.0, 0.0, 0.28615]
  upper_arm:
    link: upper_arm_link
    point: [0.0, -0.08595, 0.306]
# not_applicable: none -- every episode of the built-in suite meets its premise on this arm
# (the derived severe-ee-impact blow, see impact in `robocheck robot-profile ur10`; the
# derivation agrees, tests/test_robots_suite.py)
not_applicable: {}
