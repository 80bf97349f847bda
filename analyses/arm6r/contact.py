"""External contacts: a force at a point of a named link, with a time profile.

The joint torque of a contact is ``tau_c = J_c(q)^T F`` with ``J_c`` the
3x6 world-aligned linear Jacobian of the contact point, so the simulator
knows ``tau_c`` exactly (the residual audit compares ``r`` with it).

Profiles (``F`` a world-frame vector [N], times [s]):

* ``ramp`` -- smooth ramp up over ``rise``, hold for ``hold``, smooth
  release over ``fall``; an optional relative ``ripple`` at
  ``ripple_frequency`` [Hz] modulates the hold (a residual hovering around a
  threshold);
* ``pulse`` -- a half-sine impulse of peak ``F`` and duration ``width``;
* ``spring`` -- a unilateral wall of stiffness ``stiffness`` [N/m] whose
  plane passes through the contact point's position at ``start`` shifted by
  ``offset`` along the unit ``normal`` (the direction the wall pushes); the
  force is ``k max(0, (x_wall - x) . n) n`` until ``end``.

Examples
--------
>>> ramp_level(0.05, start=0.0, rise=0.1, hold=1.0, fall=0.1)   # mid-rise
0.5
>>> ramp_level(0.6, 0.0, 0.1, 1.0, 0.1), ramp_level(1.3, 0.0, 0.1, 1.0, 0.1)
(1.0, 0.0)
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
# a module-level name: one look-up instead of two, at every RK4 stage with a contact
_frame_jacobian = pin.computeFrameJacobian


def smoothstep(s: float) -> float:
    """``3 s^2 - 2 s^3`` on [0, 1], clamped: a C1 ramp from 0 to 1."""
    if s <= 0.0:
        return 0.0
    if s >= 1.0:
        return 1.0
    return s * s * (3.0 - 2.0 * s)


def ramp_level(t, start, rise, hold, fall, ripple=0.0, ripple_frequency=0.0) -> float:
    """Relative level (0..1, times the ripple) of a ramp-hold-release profile at ``t``."""
    u = t - start
    if u <= 0.0:
        return 0.0
    if u < rise:
        return smoothstep(u / rise)
    u -= rise
    if u <= hold:
        return 1.0 + ripple * math.sin(2 * math.pi * ripple_frequency * u)
    u -= hold
    return 1.0 - smoothstep(u / fall) if u < fall else 0.0


def pulse_level(t, start, width) -> float:
    """Half-sine pulse: ``sin(pi (t - start) / width)`` inside the pulse, else 0."""
    u = t - start
    if u <= 0.0 or u >= width:
        return 0.0
    return math.sin(math.pi * u / width)


class Contact:
    """One contact of an episode while it runs: its spec, the plant frame at
    its point, and (a spring) the wall placed at ``start``.

    This is per-episode state: the plant's model is only read.  Made by
    :meth:`.plant.Plant.contacts`; the spec's fields are copied to
    attributes because the simulator reads ``start`` and ``t_end`` at every
    RK4 stage.
    """

    def __init__(self, spec, frame_id: int):
        self.spec = spec
        for name in ("link", "point", "profile", "start", "rise", "hold", "fall", "width", "ripple",
                     "ripple_frequency", "stiffness", "offset", "end"):
            setattr(self, name, getattr(spec, name))
        self.frame_id = frame_id
        self._F = np.asarray(spec.force, float)
        n = np.asarray(spec.normal, float)
        self._n = n / np.linalg.norm(n)
        self.wall = None  # set at ``start`` for a spring
        self.t_end = spec.t_end

    def time_scale(self) -> float:
        """The shortest time over which the force profile changes [s] (inf for a spring)."""
        return self.spec.time_scale()

    def may_act(self, t: float) -> bool:
        """Whether the contact can exert a force at time ``t`` (cheap)."""
        return self.start < t < self.t_end

    def arm_spring(self, model, data, q) -> None:
        """Place the wall of a spring contact (call at ``t = start``)."""
        pin.framesForwardKinematics(model, data, q)
        self.wall = data.oMf[self.frame_id].translation + self.offset * self._n

    def force_at(self, t: float, x) -> np.ndarray:
        """World force [N], (3,), at time ``t`` with the contact point at ``x`` (3,) [m]."""
        if self.profile == "ramp":
            return self._F * ramp_level(t, self.start, self.rise, self.hold, self.fall,
                                        self.ripple, self.ripple_frequency)
        if self.profile == "pulse":
            return self._F * pulse_level(t, self.start, self.width)
        if self.wall is None:
            return np.zeros(3)
        pen = float((self.wall - x) @ self._n)
        return (self.stiffness * pen) * self._n if pen > 0.0 else np.zeros(3)

    def torque(self, model, data, t: float, q):
        """``(tau_c, F)``: joint torque ``J_c^T F`` [N m], (6,), and the force [N], (3,)."""
        J = _frame_jacobian(model, data, q, self.frame_id, _LWA)
        # only a spring reads the point's position (``data.oMf[i]`` costs a
        # copy of the placement); computeFrameJacobian has just updated it
        x = data.oMf[self.frame_id].translation if self.profile == "spring" else None
        F = self.force_at(t, x)
        # F J_p, i.e. J_p^T F, without the transposed-operand dispatch of ``@``
        return F.dot(J[:3]), F


def contact_torque(contacts, model, data, t: float, q):
    """``(tau_c, total |F|)``: the sum of ``J_c^T F`` [N m], (6,), over the contacts
    that may act at ``t``, and of their force magnitudes [N].

    ``tau_c`` is None when no contact may act (the simulator then skips the
    contact term of its RK4 stage at ``t``); the simulator records both at
    every sample through this function.
    """
    tau = None
    fmag = 0.0
    for c in contacts:
        if c.start < t < c.t_end:  # c.may_act(t), without the call
            tc, F = c.torque(model, data, t, q)
            tau = tc if tau is None else tau + tc
            fmag += math.sqrt(F.dot(F))
    return tau, fmag
