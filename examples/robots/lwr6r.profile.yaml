# Robot profile of the built-in arm: the values the built-in suite was written for.
# Start a profile of another arm with `robocheck robot-profile ARM.urdf`.
robot: lwr6r
ee_frame: tool0
home: [0.0, 0.5, 1.2, 0.0, -1.0, 0.0]          # elbow and wrist bent, ZYX pitch 0.7 rad
trajectory_amplitude: [0.05, 0.05, -0.04, 0.0, 0.1, 0.1]
friction:
  viscous: [1.5, 1.5, 0.8, 0.2, 0.1, 0.02]
  coulomb: [1.0, 1.0, 0.6, 0.15, 0.08, 0.01]
  v_smooth: 0.1
encoder_resolution: 1.0e-7
threshold_scale: 1.0
sites:
  ee: {link: tool0, point: [0.0, 0.0, 0.0]}
  wrist: {link: wrist2_link, point: [0.0, 0.0, 0.0]}        # the wrist centre
  forearm: {link: forearm_link, point: [0.06, 0.0, 0.10]}
  upper_arm: {link: upper_arm_link, fraction: 0.5}
impact: null   # the built-in suite's forces are written for this arm
not_applicable: {}
force_scale: {}
null_damping: 20.0
