# A PR robot on a vertical plane: a cart slides on a horizontal rail (joint 1, along z0),
# a pendulum link turns on it (joint 2, about z1 = y0, normal to the plane).  x0 points up,
# so gravity is -g0 along x0; at q2 = 0 link 2 points up.  Link 2 has length l2, its centre
# of mass at d2 from joint 2, mass m2 and inertia I2 about its centre of mass.
name: PR
description: PR robot (cart and pendulum link) on a vertical plane
dh: standard
joints:
  - {type: P, a: 0, alpha: -pi/2, d: 0, theta: 0}
  - {type: R, a: l2, alpha: 0, d: 0, theta: 0}
links:
  - {mass: m1, com: [0, 0, 0]}
  - {mass: m2, com: [d2 - l2, 0, 0], inertia: {zz: I2}}
gravity: [-g0, 0, 0]
positive: [l2, d2, m1, m2, I2, g0]
