# Free motion with encoder noise: the false-alarm check.  No contact at all;
# ||r|| is the noise floor (position noise differentiated into velocity) and
# must stay below r_low for the whole episode.
name: free-motion-noise
description: free motion along the nominal trajectory with encoder noise; no contact
duration: 2.0
expected_states: [A]
sensors:
  encoder_resolution: 1.0e-7   # rad, link side (motor encoder through the gearbox)
  noise_std: 5.0e-7            # rad, Gaussian, every sample
  velocity_filter_hz: 100      # first-order low-pass after differentiation
