# robot profile of ur3 (derived; derived: home, trajectory_amplitude, friction, threshold_scale, sites)
# home: smallest singular value of J 0.146 (maximised over the limits' interior)
# trajectory_amplitude: the default amplitudes times 1 (kept inside limits and margins)
# threshold_scale: reference contact torques / the built-in arm's: forearm 0.452, ee 0.599; free-motion noise floor 0.0709 N m (0.0598 N m with the 300 Hz filter, 0.963 N m with the mismatched model); scale 1.16
robot: ur3
urdf: ur3
ee_frame: tool0
home: [0.0, 1.5259, -2.0992, -1.1329, 1.4156, 0.0]
trajectory_amplitude: [0.05, 0.05, -0.04, 0.0, 0.1, 0.1]
friction:
  viscous: [2.64, 2.64, 1.2, 0.2496, 0.1338, 0.0374]
  coulomb: [1.65, 1.65, 0.75, 0.156, 0.0836, 0.0234]
  v_smooth: 0.1
encoder_resolution: 1.0e-07
threshold_scale: 1.16
sites:
  ee:
    link: tool0
    point: [0.0, 0.0, 0.0]
  wrist:
    link: wrist_2_link
    point: [0.0, 0.0, 0.0]
  forearm:
    link: forearm_link
    point: [0.0, 0.0, 0.106625]
  upper_arm:
    link: upper_arm_link
    point: [0.0, -0.04625, 0.121825]
