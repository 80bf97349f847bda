# A slow push at the wrist centre that stays below r_mild: the exam's "detect but
# continue".  ||r|| crosses r_low (the contact is detected) but never r_mild,
# so the robot stays in A on its task; the tracking during the push is
# reported as a metric (max_position_error_A_contact), and judged only away
# from the contact.
name: push-below-mild
description: slow 1.9 N push at the wrist centre, ||r|| between r_low and r_mild
duration: 2.0
expected_states: [A]
sensors: {encoder_resolution: 1.0e-7, noise_std: 5.0e-7, velocity_filter_hz: 300}
contacts:
  - site: wrist              # the wrist centre on lwr6r: no torque on the wrist joints
    profile: ramp
    force: [0.0, 0.0, -1.9]
    start: 0.4
    rise: 0.3
    hold: 0.4
    fall: 0.3
