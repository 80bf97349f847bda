"""Speed of dynamic-model (``make bench``): the symbolic derivation of a 4-joint spatial
chain (modified DH, a prismatic joint, offsets, full link inertias with products of inertia,
centres of mass off the axes, a tilted gravity), and the default run (the planar 2R)."""

from __future__ import annotations

SPATIAL_4 = """\
name: spatial-4
dh: modified
joints:
  - {type: R, a: 0, alpha: 0, d: d1}
  - {type: R, a: a1, alpha: pi/2}
  - {type: P, a: a2, alpha: -pi/2, d: 0.1}
  - {type: R, a: a3, alpha: pi/2, d: d4, theta: th4}
links:
  - {mass: m1, com: [cx1, cy1, cz1], inertia: {xx: Ixx_1, yy: Iyy_1, zz: Izz_1, xy: Ixy_1}}
  - {mass: m2, com: [cx2, cy2, cz2], inertia: {xx: Ixx_2, yy: Iyy_2, zz: Izz_2, xz: Ixz_2}}
  - {mass: m3, com: [cx3, 0, cz3], inertia: {xx: Ixx_3, yy: Iyy_3, zz: Izz_3, yz: Iyz_3}}
  - {mass: m4, com: [cx4, cy4, cz4], inertia: [[Ixx_4, Ixy_4, 0], [Ixy_4, Iyy_4, 0], [0, 0, Izz_4]]}
gravity: [0, -g0*sin(alpha), -g0*cos(alpha)]
positive: [d1, a1, a2, a3, d4, m1, m2, m3, m4, Ixx_1, Iyy_1, Izz_1, Ixx_2, Iyy_2, Izz_2,
           Ixx_3, Iyy_3, Izz_3, Ixx_4, Iyy_4, Izz_4, g0]
real: [cx1, cy1, cz1, cx2, cy2, cz2, cx3, cz3, cx4, cy4, cz4, Ixy_1, Ixz_2, Iyz_3, Ixy_4, th4]
nonnegative: [alpha]
"""


def _derive_spatial_4():
    from robocheck.analyses.dynamics.description import parse_text
    from robocheck.analyses.dynamics.lagrange import lagrange_model

    dyn = lagrange_model(parse_text(SPATIAL_4, "spatial-4.yaml"))
    return {"chars of M": len(str(dyn.M))}


def _kane_spatial_4():
    from robocheck.analyses.dynamics.description import parse_text
    from robocheck.analyses.dynamics.mechanics import kane_model

    kane_model(parse_text(SPATIAL_4, "spatial-4.yaml"))
    return {}


def _default_run():
    from robocheck.analyses import dynamic_model
    from robocheck.analyses.core import registry
    from robocheck.analyses.dynamic_model import compute

    compute._DERIVED.clear()
    result = dynamic_model.run(registry.resolve_params(dynamic_model), registry.RunContext())
    return {"status": result.status}


BENCHMARKS = [
    ("dynamic-model: Lagrange derivation, 4-joint spatial chain", 30.0, _derive_spatial_4),
    ("dynamic-model: Kane derivation, 4-joint spatial chain", None, _kane_spatial_4),
    ("dynamic-model run(), default robot (planar 2R)", 3.0, _default_run),
]
