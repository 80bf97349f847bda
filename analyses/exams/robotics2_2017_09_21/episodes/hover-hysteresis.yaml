# A contact on the forearm whose residual hovers around r_mild (a rippling push
# plus encoder noise), on a slow task: in B the position task of law (12) moves
# mostly the light wrist (the dynamically consistent inverse favours it), so a
# faster task, or a push on the wrist itself, drives joint 5 past its limits.  B -> A when ||r|| < r_low: the band [r_low, r_mild) absorbs the ripple and the noise.
# The velocity filter is at 300 Hz: at 100 Hz its lag alone puts r - r_ref near
# 1 N m, the width of [r_low, r_mild), enough to flip a state.
# The twin file hover-no-hysteresis.yaml is the same episode with the other rule.
name: hover-hysteresis
description: rippling 2 Hz push on the forearm, ||r|| around r_mild; B -> A at r_low
duration: 3.0
expected_states: [A, B, A]
b_to_a: r_low
sensors: {encoder_resolution: 1.0e-7, noise_std: 5.0e-7, velocity_filter_hz: 300}
trajectory: {amplitude: [0.02, 0.02, -0.02, 0.0, 0.05, 0.05], frequency: 0.25}
contacts:
  - site: forearm            # the robot profile's forearm point (lwr6r: [0.06, 0, 0.10] m in forearm_link)
    profile: ramp
    force: [0.0, 0.0, -5.5]
    start: 0.5
    rise: 0.2
    hold: 1.6
    fall: 0.2
    ripple: 0.25
    ripple_frequency: 2.0
