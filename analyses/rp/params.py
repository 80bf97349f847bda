"""Parameters of the RP robot's link 2, shared by rp-model and h-extrema.

Defaults are the exam pack's (``exercise1.yaml``: :mod:`robocheck.analyses.exams.exercise1`);
the built-in one describes the exam's uniform thin rod: m2 = 1 kg, L2 = 0.5 m,
d_c2 = L2/2, I2 = m2 L2^2 / 12.

>>> from robocheck.analyses.core.params import resolve
>>> p = resolve((M2, L2, D_C2, I2), options={"L2": "1.2"}, validate=validate_link2)
>>> p["d_c2"], round(p["I2"], 12)
(0.6, 0.12)
"""

from __future__ import annotations

from typing import Any, Mapping

from robocheck.analyses.core.errors import ParamError
from robocheck.analyses.core.params import real
from robocheck.analyses.exams.exercise1 import default

#: physically meaningful ranges (SI): from a gram to ten tonnes, a millimetre to 100 m,
#: ... so that every computation stays far from float over- and underflow
MASS = dict(ge=1e-3, le=1e4)
LENGTH = dict(ge=1e-3, le=100.0)
INERTIA = dict(ge=1e-9, le=1e5)
EFFORT = dict(ge=-1e6, le=1e6)

M2 = real("m2", default("m2"), "kg", "mass of link 2", **MASS)
L2 = real("L2", default("L2"), "m", "length of link 2; the prismatic stroke is q2 in [-L2, L2]",
          **LENGTH)
D_C2 = real("d_c2", default("d_c2"), "m",
            "distance from link 2's centre of mass to the end effector (in [0, L2])", ge=0)
I2 = real("I2", default("I2"), "kg m^2", "inertia of link 2 about its centre of mass", **INERTIA)


#: the parameters of one RP robot's dynamics (SI units), in the numeric functions' order
ROBOT_PARAMS = ("I1", "I2", "m2", "d_c2", "g0", "alpha")
#: the state and inputs, then the robot: the argument order of every numeric function
#: of the model (:func:`analyses.rp.dynamics.numeric`)
NUMERIC_ARGS = ("q1", "q2", "dq1", "dq2", "tau", "F") + ROBOT_PARAMS


def numeric_args(params: Mapping[str, Any], **values) -> tuple:
    """The arguments of a numeric function of the model, in :data:`NUMERIC_ARGS`
    order: each from ``values`` when given there, else from ``params``.

    >>> numeric_args(dict(I1=1, I2=2, m2=3, d_c2=4, g0=5, alpha=6, tau=7, F=8),
    ...              q1=0.1, q2=0.2, dq1=0, dq2=0, alpha=0)
    (0.1, 0.2, 0, 0, 7, 8, 1, 2, 3, 4, 5, 0)
    """
    return tuple(values[n] if n in values else params[n] for n in NUMERIC_ARGS)


def validate_link2(params: Mapping[str, Any]) -> None:
    """``0 <= d_c2 <= L2``: the end effector lies on the link.

    >>> validate_link2({"L2": 0.5, "d_c2": 0.6})
    Traceback (most recent call last):
    ...
    robocheck.analyses.core.errors.ParamError: parameter d_c2: must be in [0, L2] = [0, 0.5] m, got 0.6
    """
    L2_, d = params["L2"], params["d_c2"]
    if not 0 <= d <= L2_:
        raise ParamError("d_c2", f"must be in [0, L2] = [0, {L2_:g}] m, got {d:g}")
