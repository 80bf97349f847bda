# A mild forearm contact on top of the model mismatch: the controller's and
# observer's model has masses and inertias 1 % too large and friction 20 % too
# small, with the encoder noise of model-mismatch.  The model error adds to the
# contact's torque in ||r||, either way: the push is 9 N (1.5 times
# mild-forearm-contact's 6 N, whose ||r|| sits just above r_mild) so that its
# torque lies inside the mild band [r_mild, r_severe) with room for the error.
# The robot must still go to B, keep the position there, and come back to A
# once the contact is gone (B -> A needs ||r|| below r_low, the floor included).
# On a 6 N push the mismatch masks the contact on the UR10 and the Kinova Jaco2
# (||r|| 3.23 against r_mild 3.48; 1.35 against 1.39): it stays in A.
name: mild-contact-under-mismatch
description: 9 N pressed on the forearm for 0.6 s, masses +1 % and friction -20 % in the model
duration: 2.0
expected_states: [A, B, A]
mismatch: {mass_scale: 1.01, friction_scale: 0.8}
sensors: {encoder_resolution: 1.0e-7, noise_std: 5.0e-7, velocity_filter_hz: 100}
contacts:
  - site: forearm
    profile: ramp
    force: [0.0, 0.0, -9.0]    # N, world frame
    start: 0.5
    rise: 0.1
    hold: 0.4
    fall: 0.1
audit:
  orientation_tolerance: 0.2    # feedback linearisation with a wrong model tracks worse
