# The controller's and observer's model is wrong: masses and inertias 1 %
# too large, friction 20 % too small.  No contact: the mismatch shows in
# ||r|| as a raised floor, to be compared with r_low.
name: model-mismatch
description: masses +1 %, friction -20 % in the model; encoder noise; no contact
duration: 2.0
expected_states: [A]
mismatch: {mass_scale: 1.01, friction_scale: 0.8}
sensors: {encoder_resolution: 1.0e-7, noise_std: 5.0e-7, velocity_filter_hz: 100}
audit:
  orientation_tolerance: 0.2    # feedback linearisation with a wrong model tracks worse
