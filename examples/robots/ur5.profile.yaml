# robot profile of ur5 (derived; derived: home, trajectory_amplitude, friction, threshold_scale, sites)
# home: smallest singular value of J 0.264 (maximised over the limits' interior)
# trajectory_amplitude: the default amplitudes times 1 (kept inside limits and margins)
# threshold_scale: reference contact torques / the built-in arm's: forearm 1.09, ee 0.786; free-motion noise floor 0.184 N m; scale 0.786
robot: ur5
urdf: ur5
ee_frame: tool0
home: [0.0, 1.1171, -2.0552, -1.5824, 1.2279, 0.0]
trajectory_amplitude: [0.05, 0.05, -0.04, 0.0, 0.1, 0.1]
friction:
  viscous: [1.2, 1.2, 1.2, 0.224, 0.224, 0.224]
  coulomb: [0.75, 0.75, 0.75, 0.14, 0.14, 0.14]
  v_smooth: 0.1
encoder_resolution: 1.0e-07
threshold_scale: 0.786
sites:
  ee:
    link: tool0
    point: [0.0, 0.0, 0.0]
  wrist:
    link: wrist_2_link
    point: [0.0, 0.0, 0.0]
  forearm:
    link: forearm_link
    point: [0.0, 0.0, 0.196125]
  upper_arm:
    link: upper_arm_link
    point: [0.0, -0.05985, 0.2125]
# not_applicable: none -- every episode of the built-in suite meets its premise on this arm
# (the derived severe-ee-impact blow, see impact in `robocheck robot-profile ur5`; the
# derivation agrees, tests/test_robots_suite.py)
not_applicable: {}
