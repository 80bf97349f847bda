# A planar 3R arm on a vertical plane (x0 horizontal, y0 up).  Link i: length l_i, centre
# of mass at d_i from joint i, mass m_i, inertia I_i about its centre of mass.
name: planar-3R
description: planar 3R arm on a vertical plane
dh: standard
joints:
  - {type: R, a: l1}
  - {type: R, a: l2}
  - {type: R, a: l3}
links:
  - {mass: m1, com: [d1 - l1, 0, 0], inertia: {zz: I1}}
  - {mass: m2, com: [d2 - l2, 0, 0], inertia: {zz: I2}}
  - {mass: m3, com: [d3 - l3, 0, 0], inertia: {zz: I3}}
gravity: [0, -g0, 0]
positive: [l1, l2, l3, d1, d2, d3, m1, m2, m3, I1, I2, I3, g0]
