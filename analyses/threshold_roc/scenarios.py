"""The campaign: seeded draws of contact scenarios, sensing and model mismatch.

Every run is an episode of the built-in arm simulated *open loop in state
A*: its thresholds are set so high (:data:`NEVER`) that the state machine
never fires, and only ``||r(t)||`` is kept.  The threshold sets are judged
afterwards on those traces (:mod:`.grid`).

A run is a :class:`Scenario` (picklable, plain values) drawn by
:func:`draw_campaign` from one ``numpy`` generator seeded by the
campaign's seed, so the same parameters give the same campaign:

* **contact runs** -- a site along the arm (upper arm, forearm, wrist,
  end effector), a random world direction, a force magnitude log-uniform
  over one class's range (a gentle touch, a mild contact, an impact), a
  profile (``ramp``, ``pulse``, ``spring`` wall with preload) and its
  durations;
* **free-motion runs** -- no contact: the false-alarm rate;
* both with a sensing draw (encoder noise, resolution, velocity filter) and
  a model-mismatch draw (mass and friction scale of the controller's model).

The class of a contact run (its *desired reaction*) is decided from the
peak force the plant actually felt (:func:`force_class`): a spring's force
depends on the motion, so its drawn preload is only a target.

Examples
--------
>>> a = draw_campaign(size=1, seed=7)
>>> b = draw_campaign(size=1, seed=7)
>>> a == b, len([s for s in a if s.kind == "free"]) == FREE_PER_SIZE
(True, True)
>>> force_class(3.0), force_class(12.0), force_class(80.0)
('touch', 'mild', 'severe')
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

#: thresholds of the open-loop runs [N m]: never reached, the arm stays in state A
NEVER = {"r_low": 1e8, "r_mild": 2e8, "r_severe": 3e8}
#: force classes by the peak contact force [N]: (name, lower bound) -- the desired reaction
#: of a touch is "detected, task continued" (A), of a mild contact B, of an impact C
CLASSES = ("touch", "mild", "severe")
MILD_FORCE = 5.0
SEVERE_FORCE = 30.0
#: the force ranges the magnitudes are drawn from, log-uniform [N]
FORCE_RANGES = {"touch": (1.0, 4.5), "mild": (6.0, 25.0), "severe": (35.0, 150.0)}
#: contact sites along the arm: (role, link, point in the link frame [m])
SITES = (("upper arm", "upper_arm_link", (0.0, 0.0, 0.2)),
         ("forearm", "forearm_link", (0.06, 0.0, 0.10)),
         ("wrist", "wrist1_link", (0.0, 0.0, 0.09)),
         ("end effector", "tool0", (0.0, 0.0, 0.0)))
#: profiles a class may use
PROFILES = {"touch": ("ramp", "spring"), "mild": ("ramp", "spring", "pulse"),
            "severe": ("pulse", "ramp")}
#: sensing draws: (label, noise std [rad], encoder resolution [rad], velocity filter [Hz])
SENSING = (("clean", 0.0, 1e-7, 0.0),
           ("noise 5e-7, 100 Hz", 5e-7, 1e-7, 100.0),
           ("noise 2e-6, 100 Hz", 2e-6, 1e-7, 100.0),
           ("coarse 1e-6, 50 Hz", 0.0, 1e-6, 50.0))
#: model-mismatch draws: (label, mass scale, friction scale)
MISMATCH = (("exact", 1.0, 1.0), ("mass +2 %", 1.02, 1.0), ("mass -2 %", 0.98, 1.0),
            ("friction -20 %", 1.0, 0.8), ("friction +20 %", 1.0, 1.2))
#: contact runs per class and free-motion runs, per unit of ``size``
CONTACTS_PER_CLASS = 10
FREE_PER_SIZE = 8
#: durations [s]: a contact run, a free-motion run; the contact starts in CONTACT_START
CONTACT_DURATION = 0.8
FREE_DURATION = 2.0
CONTACT_START = (0.2, 0.3)


@dataclass(frozen=True)
class Scenario:
    """One open-loop run: what the plant meets and how it is sensed.

    ``kind`` ``"contact"`` or ``"free"``; ``target`` the class the force was
    drawn for; ``contact`` the episode-file mapping of the contact (None for
    free motion); ``sensing`` and ``mismatch`` labels of :data:`SENSING` and
    :data:`MISMATCH`; ``seed`` the sensor-noise seed; ``duration`` [s].
    """

    name: str
    kind: str
    target: str
    site: str
    profile: str
    contact: tuple | None
    sensing: str
    mismatch: str
    mode: str
    seed: int
    duration: float

    @property
    def start(self) -> float:
        """When the contact begins [s] (the free-motion runs: never)."""
        return dict(self.contact)["start"] if self.contact else math.inf

    def episode_data(self) -> dict:
        """The episode-file mapping of this run (see :mod:`analyses.arm6r.episodes`)."""
        _, noise, res, filt = next(s for s in SENSING if s[0] == self.sensing)
        _, mass, fric = next(m for m in MISMATCH if m[0] == self.mismatch)
        data = {"name": self.name, "duration": self.duration, "expected_states": ["A"],
                "thresholds": dict(NEVER), "trajectory": {"mode": self.mode},
                "sensors": {"noise_std": noise, "encoder_resolution": res,
                            "velocity_filter_hz": filt},
                "mismatch": {"mass_scale": mass, "friction_scale": fric}}
        if self.contact:
            data["contacts"] = [{k: list(v) if isinstance(v, tuple) else v for k, v in self.contact}]
        return data


def force_class(peak_force: float) -> str:
    """The class of a contact by its peak force [N]: touch, mild or severe."""
    if peak_force >= SEVERE_FORCE:
        return "severe"
    return "mild" if peak_force >= MILD_FORCE else "touch"


def _unit(rng) -> tuple:
    v = rng.normal(size=3)
    return tuple(float(x) for x in v / np.linalg.norm(v))


def _contact(rng, cls: str, site, profile: str) -> tuple:
    """The contact mapping (sorted items) of one draw."""
    lo, hi = FORCE_RANGES[cls]
    mag = float(math.exp(rng.uniform(math.log(lo), math.log(hi))))
    d = _unit(rng)
    start = float(rng.uniform(*CONTACT_START))
    c = {"link": site[1], "point": site[2], "profile": profile, "start": round(start, 4)}
    if profile == "ramp":
        fast = cls == "severe"
        c.update(force=tuple(mag * x for x in d),
                 rise=round(float(rng.uniform(0.002, 0.01) if fast else rng.uniform(0.02, 0.1)), 4),
                 hold=round(float(rng.uniform(0.002, 0.015) if fast else rng.uniform(0.1, 0.3)), 4))
        c["fall"] = c["rise"]
    elif profile == "pulse":
        c.update(force=tuple(mag * x for x in d),
                 width=round(float(rng.uniform(0.005, 0.03) if cls == "severe" else
                                   rng.uniform(0.05, 0.15)), 4))
    else:  # a wall preloaded by ``mag``, pushing along d, released after a while
        k = float(math.exp(rng.uniform(math.log(1e3), math.log(5e3))))
        c.update(stiffness=round(k, 1), normal=d, offset=-mag / k,
                 end=round(start + float(rng.uniform(0.1, 0.3)), 4))
    return tuple(sorted(c.items()))


def draw_campaign(size: int, seed: int) -> list[Scenario]:
    """The campaign's runs: ``size * CONTACTS_PER_CLASS`` contacts per class, then
    ``size * FREE_PER_SIZE`` free-motion runs (see the module docstring)."""
    rng = np.random.default_rng([seed, 14])
    out = []
    for cls in CLASSES:
        for i in range(size * CONTACTS_PER_CLASS):
            site = SITES[int(rng.integers(len(SITES)))]
            profile = PROFILES[cls][int(rng.integers(len(PROFILES[cls])))]
            out.append(Scenario(
                f"{cls}-{i:04d}", "contact", cls, site[0], profile, _contact(rng, cls, site, profile),
                SENSING[int(rng.integers(len(SENSING)))][0],
                MISMATCH[int(rng.integers(len(MISMATCH)))][0],
                "rest", int(rng.integers(2**31)), CONTACT_DURATION))
    for i in range(size * FREE_PER_SIZE):
        # free motion: i -> (i mod 4, 3 i mod 5) meets every sensing x mismatch pair in 20 runs
        sens = SENSING[i % len(SENSING)][0]
        mm = MISMATCH[(3 * i) % len(MISMATCH)][0]
        out.append(Scenario(f"free-{i:04d}", "free", "none", "", "", None, sens, mm,
                            "moving" if i % 2 else "rest", int(rng.integers(2**31)), FREE_DURATION))
    return out
