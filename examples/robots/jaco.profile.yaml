# robot profile of jaco (derived; derived: home, trajectory_amplitude, friction, threshold_scale, sites)
# home: smallest singular value of J 0.13 (maximised over the limits' interior)
# trajectory_amplitude: the default amplitudes times 0.5 (kept inside limits and margins)
# threshold_scale: reference contact torques / the built-in arm's: forearm 0.697, ee 1.48; free-motion noise floor 0.0908 N m; scale 0.697
robot: jaco
urdf: jaco
ee_frame: j2s6s200_end_effector
home: [0.0, 2.9241, 4.0991, -0.1376, 3.8282, 0.0]
trajectory_amplitude: [0.025, 0.025, -0.02, 0.0, 0.05, 0.05]
friction:
  viscous: [0.32, 0.64, 0.32, 0.16, 0.16, 0.0278]
  coulomb: [0.2, 0.4, 0.2, 0.1, 0.1, 0.0174]
  v_smooth: 0.1
encoder_resolution: 1.0e-07
threshold_scale: 0.697
sites:
  ee:
    link: j2s6s200_end_effector
    point: [0.0, 0.0, 0.0]
  wrist:
    link: j2s6s200_link_5
    point: [0.0, 0.0, 0.0]
  forearm:
    link: j2s6s200_link_3
    point: [0.0, 0.10365, -0.0057]
  upper_arm:
    link: j2s6s200_link_2
    point: [0.0, -0.205, 0.0]
# not_applicable: none -- every episode of the built-in suite meets its premise on this arm
# (the derived severe-ee-impact blow, see impact in `robocheck robot-profile jaco`; the
# derivation agrees, tests/test_robots_suite.py)
not_applicable: {}
