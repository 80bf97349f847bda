"""The range of every number an episode file may give (:data:`RANGES`), apart from the
episode parser (:mod:`.episodes`) so that ``robocheck list`` shows them without loading
Pinocchio or SciPy."""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

from robocheck.analyses.core.params import _bounds_message


@dataclass(frozen=True)
class Range:
    """The values an episode file may give a number: bounds (``None``: unbounded) and unit."""

    unit: str
    gt: float | None = None
    ge: float | None = None
    lt: float | None = None
    le: float | None = None

    @property
    def bounds(self) -> dict:
        return {"gt": self.gt, "ge": self.ge, "lt": self.lt, "le": self.le}

    def text(self) -> str:
        """``">= 0 and <= 1e+04 [N]"``."""
        return _bounds_message(self.gt, self.ge, self.lt, self.le) + (f" [{self.unit}]" if self.unit else "")


_TIME = Range("s", ge=0, le=60)
_SPAN = Range("s", gt=0, le=60)
#: every number an episode file may give (a list's entries each; ``contacts[]`` is any
#: contact), and its range: what a contact episode of a lightweight arm can physically be
#: (forces up to 2 kN, four times the exam's severe impact; encoder noise up to 1e-4 rad)
#: and what the simulator integrates at its default 1 kHz (gains with K dt, K_D dt <= 1; a
#: contact force of 1e9 N, a noise of 1e12 rad or a gain of 1e12 would only make it
#: diverge).  Inside the ranges the method may still do badly (findings, with their
#: numbers: the residual under a noise of 1e-5 rad departs from eq. (10) by about 9 N m).  Outside it the file is refused
#: with one line naming the file, the key and the range (exit 2); ``robocheck list`` and
#: the README show this table.  Relations between values (r_low < r_mild < r_severe, a
#: contact's start before the end of the episode, end after start) are checked besides.
RANGES: dict[str, Range] = {
    "duration": Range("s", gt=0, le=60),
    "thresholds.r_low": Range("N m", gt=0, le=1e9),
    "thresholds.r_mild": Range("N m", gt=0, le=1e9),
    "thresholds.r_severe": Range("N m", gt=0, le=1e9),
    "initial.q": Range("rad", ge=-2 * math.pi, le=2 * math.pi),
    "trajectory.amplitude": Range("m, rad", ge=-1, le=1),
    "trajectory.frequency": Range("Hz", ge=0, le=50),
    "sensors.encoder_resolution": Range("rad", ge=0, le=1e-3),
    "sensors.noise_std": Range("rad", ge=0, le=1e-4),
    "sensors.velocity_filter_hz": Range("Hz (0: none)", ge=0, le=1e4),
    "mismatch.mass_scale": Range("", gt=0, le=10),
    "mismatch.friction_scale": Range("", ge=0, le=10),
    "friction.viscous": Range("N m s/rad", ge=0, le=1e3),
    "friction.coulomb": Range("N m", ge=0, le=1e3),
    "friction.v_smooth": Range("rad/s", gt=0, le=10),
    "control.kp": Range("1/s^2", gt=0, le=1e5),
    "control.kd": Range("1/s", gt=0, le=1e3),
    "control.kp_pos": Range("1/s^2", gt=0, le=1e5),
    "control.kd_pos": Range("1/s", gt=0, le=1e3),
    "control.observer_gain": Range("1/s", gt=0, le=1e3),
    "control.reaction_gain": Range("", ge=0, le=1e3),
    "control.damping": Range("1/s", ge=0, le=1e3),
    "control.null_damping": Range("1/s", ge=0, le=1e3),
    "control.null_gravity_compensation": Range("", ge=0, le=1),
    "control.stop_speed": Range("rad/s", gt=0, le=10),
    "control.stop_hold": Range("s", ge=0, le=10),
    "audit.residual_tolerance": Range("N m", gt=0, le=1e4),
    "audit.tracking_tolerance": Range("m", gt=0, le=10),
    "audit.orientation_tolerance": Range("rad", gt=0, le=10),
    "audit.position_tolerance_b": Range("m", gt=0, le=10),
    "contacts[].point": Range("m", ge=-10, le=10),
    "contacts[].fraction": Range("", ge=0, le=1),
    "contacts[].force": Range("N", ge=-2000, le=2000),
    "contacts[].normal": Range("", ge=-1e3, le=1e3),
    "contacts[].start": _TIME,
    "contacts[].rise": _SPAN,
    "contacts[].hold": _TIME,
    "contacts[].fall": _SPAN,
    "contacts[].width": _SPAN,
    "contacts[].end": Range("s", gt=0, le=60),
    "contacts[].ripple": Range("", ge=0, lt=1),
    "contacts[].ripple_frequency": Range("Hz", ge=0, le=1e3),
    "contacts[].stiffness": Range("N/m", ge=0, le=1e6),
    "contacts[].offset": Range("m", ge=-1, le=1),
}


def range_of(field_: str) -> Range:
    """The :data:`RANGES` entry of a field as a message names it (``contacts[2].force[0]``).

    >>> range_of("contacts[2].force[0]").text()
    '>= -2000 and <= 2000 [N]'
    """
    generic = re.sub(r"\[\d+\]$", "", re.sub(r"^contacts\[\d+\]", "contacts[]", field_))
    return RANGES[generic]
