# The spatial RRR anthropomorphic arm (Siciliano et al., Robotics, sec. 2.9.2 and 7.3):
# joint 1 about the vertical z0, joints 2 and 3 about parallel horizontal axes.  Link 1's
# centre of mass is on z0 (inertia Izz_1 about it, y1 = z0); links 2 and 3 have lengths
# l2, l3, centres of mass at d2, d3 from their joints on the link axes, and principal
# inertias (xx along the link) about their centres of mass.  Gravity is -g0 along z0.
name: RRR-anthropomorphic
description: spatial RRR anthropomorphic arm
dh: standard
joints:
  - {type: R, a: 0, alpha: pi/2, d: 0, theta: 0}
  - {type: R, a: l2, alpha: 0, d: 0, theta: 0}
  - {type: R, a: l3, alpha: 0, d: 0, theta: 0}
links:
  - {mass: m1, com: [0, 0, 0], inertia: {yy: Izz_1}}
  - {mass: m2, com: [d2 - l2, 0, 0], inertia: {xx: Ixx_2, yy: Iyy_2, zz: Izz_2}}
  - {mass: m3, com: [d3 - l3, 0, 0], inertia: {xx: Ixx_3, yy: Iyy_3, zz: Izz_3}}
gravity: [0, 0, -g0]
positive: [l2, l3, d2, d3, m1, m2, m3, Izz_1, Ixx_2, Iyy_2, Izz_2, Ixx_3, Iyy_3, Izz_3, g0]
