# A mild contact on the forearm (a person leaning on the arm): the robot
# keeps the end-effector position, relaxes the orientation (state B), and
# resumes the full task once the contact is gone.
name: mild-forearm-contact
description: 6 N pressed on the forearm for 0.6 s
duration: 2.0
expected_states: [A, B, A]
contacts:
  - site: forearm            # the robot profile's forearm point (lwr6r: [0.06, 0, 0.10] m in forearm_link)
    profile: ramp
    force: [0.0, 0.0, -6.0]    # N, world frame
    start: 0.5
    rise: 0.1
    hold: 0.4
    fall: 0.1
