"""Robot profiles: what an episode needs of a robot beyond its URDF.

A :class:`RobotProfile` names the end-effector frame, the home pose (the
episodes' default ``initial.q``), the default trajectory amplitudes, the
friction, the encoder resolution, the scale of the episodes' thresholds and
the contact-site roles (``ee``, ``wrist``, ``forearm``, ``upper_arm``) as
links and points of this robot.  It is read from YAML (``NAME.profile.yaml``
next to the URDF, or a file given explicitly) or derived from the URDF
(:func:`derive_profile`); a file may give some keys only, the others are
derived.

Derivation (every number from the URDF, seeded, bounded cost):

* **home**: maximise the smallest singular value of the geometric Jacobian over
  the interior of the joint limits (continuous joints: ``[-pi, pi]``), with the
  ZYX pitch kept away from +-pi/2 and the end effector above the base;
* **amplitudes**: the default amplitudes, halved until the desired motion,
  tracked by differential inverse kinematics, stays inside the limits and
  outside the singularity margin;
* **friction**: viscous and Coulomb coefficients proportional to the effort
  limits (the built-in arm's ratios), capped so that RK4 at 1 kHz stays accurate;
* **threshold scale**: the built-in suite's thresholds are written for the
  built-in arm; they are scaled by the smallest ratio, over the reference
  contacts (the suite's 6 N push on the forearm, its 500 N blow on the end
  effector), of the joint torque the contact makes at home on this robot to
  the torque on the built-in arm, and raised if needed so that ``r_low`` stays
  at least :data:`NOISE_MARGIN` times the measured noise floor of free motion.

Examples
--------
>>> p = load_profile_for("lwr6r")
>>> p.ee_frame, p.threshold_scale, p.sites["forearm"]
('tool0', 1.0, ('forearm_link', (0.06, 0.0, 0.1)))
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from robocheck.analyses.core.errors import InputError

#: the contact-site roles an episode may name (``site:``)
ROLES = ("ee", "wrist", "forearm", "upper_arm")
#: the joint whose child link each non-ee role is (1-based)
ROLE_JOINT = {"wrist": 5, "forearm": 3, "upper_arm": 2}
#: the default trajectory amplitudes of an episode [m, m, m, rad, rad, rad]
DEFAULT_AMPLITUDE = (0.05, 0.05, -0.04, 0.0, 0.1, 0.1)
#: the reference contacts of the threshold scale, (role, world force [N]): the suite's
#: mild push on the forearm and its impact on the end effector (at their peaks)
REFERENCE_FORCE = (0.0, 0.0, -6.0)
REFERENCE_CONTACTS = (("forearm", REFERENCE_FORCE), ("ee", (-322.5, 0.0, -382.0)))
#: ``r_low`` of the built-in suite [N m] and how many noise floors it must stay above
SUITE_R_LOW = 1.0
NOISE_MARGIN = 3.0
#: the suite's narrowest threshold band [N m] (written for the built-in arm) and how many
#: times the noise floor at its least-filtered sensors half of it (the residual audit's
#: tolerance) must be
SUITE_BAND = 1.0
BAND_NOISE_MARGIN = 1.25
#: and ``r_low`` this many times the floor of the suite's mismatched model (1.26 on lwr6r)
MISMATCH_MARGIN = 1.2
#: friction per unit effort limit [s/rad], [-] (about the built-in arm's)
VISCOUS_PER_EFFORT, COULOMB_PER_EFFORT = 0.008, 0.005
#: the largest friction slope at rest per unit joint inertia [1/s] (RK4 at 1 kHz)
MAX_FRICTION_RATE = 300.0
#: the built-in suite's impact on the end effector (its direction and magnitude) [N]
SUITE_IMPACT = REFERENCE_CONTACTS[1][1]
#: its time course, (rise, hold, fall) [s] of a smoothstep ramp, and its impulse [N s]
#: (a smoothstep rise or fall carries half of its length at full force): 500 N x 1.25 ms
SUITE_IMPACT_TIMES = (0.25e-3, 1.0e-3, 0.25e-3)
#: when it lands [s] (on the episodes' default desired motion)
SUITE_IMPACT_START = 0.5
SUITE_IMPULSE = float(np.linalg.norm(SUITE_IMPACT)) * (SUITE_IMPACT_TIMES[0] / 2 + SUITE_IMPACT_TIMES[1]
                                                       + SUITE_IMPACT_TIMES[2] / 2)
#: a ramp or pulse at the end effector that is over within this time is a blow [s]
BLOW_MAX_DURATION = 5.0e-3
_KEYS = ("robot", "urdf", "ee_frame", "lock_joints", "home", "trajectory_amplitude", "friction", "encoder_resolution",
         "threshold_scale", "sites", "force_scale", "impact", "not_applicable", "null_damping")


@dataclass(frozen=True)
class RobotProfile:
    """A robot's defaults for the episodes (see the module docstring).

    ``sites`` maps a role to ``(link, point)``, ``point`` (3,) [m] in the link's
    frame; ``derived`` lists the keys that were derived rather than read;
    ``evidence`` holds the numbers of the derivation.
    """

    name: str
    ee_frame: str
    home: tuple
    trajectory_amplitude: tuple = DEFAULT_AMPLITUDE
    friction: object = None
    encoder_resolution: float = 1e-7
    threshold_scale: float = 1.0
    sites: dict = field(default_factory=dict)
    source: str = "derived"
    derived: tuple = ()
    evidence: dict = field(default_factory=dict)
    #: ``(direction (3,), scale, duration)``: end-effector forces written for the built-in
    #: arm are turned from :data:`SUITE_IMPACT`'s direction onto ``direction`` and multiplied
    #: by ``scale``; a blow (:meth:`ee_blow`) keeps that impulse (``scale`` times the written
    #: one) but lasts ``duration`` [s] (None: as written).  None: the built-in arm's forces
    impact: tuple | None = None
    #: the episodes' default damping d_0 of the self-motion in B [1/s] (law (12)'s tau_0)
    null_damping: float = 20.0
    #: ``{role: s}`` (not ``ee``): forces at that site written for the built-in arm are
    #: multiplied by ``s`` (absent: 1)
    force_scale: dict = field(default_factory=dict)
    #: ``{episode name: reason}``: episodes whose premise this robot cannot meet (reported
    #: as not applicable, with the reason; never passed)
    not_applicable: dict = field(default_factory=dict)
    #: the robot's name or URDF file name (the ``urdf`` key: relative to the profile)
    urdf: str = ""
    #: the loaded :class:`.robot.Robot` (resolves ``joint:`` and ``fraction:`` sites)
    robot: object = field(default=None, compare=False, repr=False)
    #: the joints locked out of the URDF's model, ``(name, value)`` pairs (the robot's)
    lock_joints: tuple = ()

    def ee_force(self, force) -> tuple:
        """An end-effector force or wall normal written for the built-in arm, on this robot:
        turned from :data:`SUITE_IMPACT`'s direction onto the profile's impact direction (the
        rotation about their common normal) and scaled; unchanged without ``impact``."""
        if self.impact is None:
            return tuple(force)
        R = turn(np.asarray(SUITE_IMPACT, float), np.asarray(self.impact[0], float))
        return tuple(float(x) for x in self.impact[1] * (R @ np.asarray(force, float)))

    def ee_blow(self, spec):
        """A blow on the end effector (a ramp or pulse contact at site ``ee`` over within
        :data:`BLOW_MAX_DURATION`) on this robot: its time course compressed to the profile's
        impact ``duration``, its force raised as much, so its impulse (already scaled by
        :meth:`ee_force`) is kept.  Any other contact, or no duration: ``spec`` unchanged.

        A light arm cannot take the written blow's impulse spread over 1.5 ms: the residual
        at the next control sample sees only part of it (A -> B -> C), and the impulse that
        would carry it past ``r_severe`` drives the joints past their velocity limits.  The
        same momentum delivered within half a control period is seen whole at the next sample.
        """
        from dataclasses import replace as _replace

        if (self.impact is None or len(self.impact) < 3 or self.impact[2] is None
                or spec.site != "ee" or spec.profile not in ("ramp", "pulse")):
            return spec
        length = spec.t_end - spec.start
        if not 0 < length <= BLOW_MAX_DURATION:
            return spec
        k = float(self.impact[2]) / length
        return _replace(spec, rise=spec.rise * k, hold=spec.hold * k, fall=spec.fall * k,
                        width=spec.width * k, ripple_frequency=spec.ripple_frequency / k,
                        force=tuple(float(x) / k for x in spec.force))

    @property
    def amplitude_scale(self) -> float:
        """How much smaller this robot's default amplitudes are than the built-in arm's
        (:data:`DEFAULT_AMPLITUDE`): the smallest ratio over the nonzero components, at most 1.
        An episode's own amplitudes are written for the built-in arm and scaled by it."""
        ratios = [abs(a) / abs(d) for a, d in zip(self.trajectory_amplitude, DEFAULT_AMPLITUDE) if d]
        return min([1.0, *ratios])

    def as_yaml(self) -> str:
        """The profile as a YAML document (what ``robocheck robot-profile`` prints)."""
        import yaml

        f = self.friction
        doc = {"robot": self.name, **({"urdf": self.urdf} if self.urdf else {}),
               "ee_frame": self.ee_frame,
               **({"lock_joints": {n: round(float(v), 12) + 0.0 for n, v in self.lock_joints}}
                  if self.lock_joints else {}),
               "home": _floats(self.home),
               "trajectory_amplitude": _floats(self.trajectory_amplitude),
               "friction": {"viscous": _floats(f.viscous), "coulomb": _floats(f.coulomb),
                            "v_smooth": float(f.v_smooth)},
               "encoder_resolution": float(self.encoder_resolution),
               "threshold_scale": round(float(self.threshold_scale), 4),
               "sites": {role: {"link": link, "point": _floats(point)}
                         for role, (link, point) in self.sites.items()}}
        doc["null_damping"] = round(float(self.null_damping), 4)
        doc["force_scale"] = {r: round(float(v), 4) for r, v in self.force_scale.items()}
        doc["impact"] = None if self.impact is None else {
            "direction": _floats(self.impact[0]), "scale": round(self.impact[1], 4),
            **({"duration": float(self.impact[2])} if len(self.impact) > 2 and self.impact[2] is not None
               else {})}
        doc["not_applicable"] = dict(self.not_applicable)
        head = (f"# robot profile of {self.name} ({self.source}; derived: "
                f"{', '.join(self.derived) or 'nothing'})\n")
        notes = "".join(f"# {k}: {v}\n" for k, v in self.evidence.items())
        return head + notes + yaml.safe_dump(doc, sort_keys=False, default_flow_style=None)


def turn(a, b) -> np.ndarray:
    """The rotation (3, 3) taking the direction of ``a`` onto that of ``b`` about ``a x b``.

    >>> np.round(turn(np.array([1.0, 0, 0]), np.array([0, 2.0, 0])) @ [1.0, 0, 0], 12) + 0.0
    array([0., 1., 0.])
    """
    a, b = a / np.linalg.norm(a), b / np.linalg.norm(b)
    v, c = np.cross(a, b), float(a @ b)
    if np.linalg.norm(v) < 1e-12:
        if c > 0:
            return np.eye(3)
        # opposite: a half turn about any axis normal to a
        n = np.cross(a, [1.0, 0, 0] if abs(a[0]) < 0.9 else [0, 1.0, 0])
        n /= np.linalg.norm(n)
        return 2 * np.outer(n, n) - np.eye(3)
    vx = np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
    return np.eye(3) + vx + vx @ vx / (1 + c)


def _floats(v) -> list:
    return [round(float(x), 6) + 0.0 for x in v]  # + 0.0: no "-0.0" in the file


def load_profile_for(robot_name_or_path=None, profile_file=None, ee_frame=None, robot=None,
                     lock_joints=None):
    """The profile of a robot: ``profile_file`` if given, else its own (next to the
    URDF as ``NAME.profile.yaml``, or the built-in one of a robot named in
    :data:`.robot.BUILTIN_ROBOTS`), with every key it lacks derived from the URDF.

    ``robot_name_or_path`` may also be a profile file itself (``.yaml``): its
    ``urdf`` key names the robot (a name, or a path relative to the profile).
    ``ee_frame`` (an option) overrides the profile's frame, ``lock_joints`` (an option,
    ``NAME[=VALUE],...``) the profile's ``lock_joints`` (a mapping NAME: VALUE or null);
    ``robot`` is the loaded :class:`.robot.Robot` if the caller has it.  ``InputError`` on
    a bad file or a bad lock.
    """
    from robocheck.analyses.arm6r.robot import BUILTIN_ROBOTS, DEFAULT_ROBOT, load_robot, robot_file
    from robocheck.analyses.core.data import builtin_path

    if not robot_name_or_path and profile_file is not None:
        # a profile given alone names its robot by its urdf key (else the built-in arm)
        robot_name_or_path = _urdf_of(Path(profile_file)) or None
    text = str(robot_name_or_path or DEFAULT_ROBOT)
    if text.endswith((".yaml", ".yml")) and profile_file is None:
        profile_file, data, where = Path(text), *_read_profile(Path(text))
        urdf_key = data.get("urdf")
        if not isinstance(urdf_key, str) or not urdf_key:
            raise InputError(f"{where}: urdf: missing (the robot's name or URDF path)")
        text = urdf_key if urdf_key in BUILTIN_ROBOTS else str(Path(text).parent / urdf_key)
    urdf, default_frame, name = robot_file(text)
    if profile_file:
        path = Path(profile_file)
    elif text in BUILTIN_ROBOTS:
        path = builtin_path("robots", f"{name}.profile.yaml")
    else:
        path = urdf.with_name(urdf.stem + ".profile.yaml")
    data, where = ({}, "derived") if not (profile_file or path.is_file()) else _read_profile(path)
    frame = ee_frame or data.get("ee_frame") or default_frame
    if not isinstance(frame, str):
        raise InputError(f"{where}: ee_frame: expected a frame name")
    if lock_joints:
        locks, source = lock_joints, "lock_joints"
    else:
        locks, source = _lock_key(data.get("lock_joints"), where), f"{where}: lock_joints"
    if robot is None or robot.ee_frame != frame or bool(locks) != bool(robot.locked):
        robot = load_robot(text if text in BUILTIN_ROBOTS else urdf, frame, locks or None,
                           lock_source=source if locks else "")
    return parse_profile(data, where, robot, name)


def _lock_key(raw, where):
    """A profile's ``lock_joints``: ``{joint name: value or null}`` (null or absent: none);
    the values are read and checked against the joints' limits by
    :func:`.robot.locked_model`."""
    if raw is None:
        return {}
    if not isinstance(raw, dict) or not all(isinstance(k, str) and k.strip() for k in raw):
        raise InputError(f"{where}: lock_joints: expected a mapping of joint names to values "
                         "(a number, or null for the default)")
    return dict(raw)


def _urdf_of(path: Path) -> str:
    """The robot a profile file names by its ``urdf`` key (a name, or a path made relative
    to the profile's folder), or ``""``."""
    from robocheck.analyses.arm6r.robot import BUILTIN_ROBOTS

    key = _read_profile(path)[0].get("urdf")
    if not isinstance(key, str) or not key:
        return ""
    return key if key in BUILTIN_ROBOTS else str(path.parent / key)


def derived_profile(robot_name_or_path, ee_frame=None, lock_joints=None) -> RobotProfile:
    """The profile of a robot (URDF file or name) with every key derived from its URDF.

    ``lock_joints`` (``NAME[=VALUE],...``) locks joints as given; without it, an arm of 6
    joints plus a gripper's gets its gripper's joints locked at their defaults
    (:func:`.robot.proposed_locks`), said in the evidence (a comment of the YAML)."""
    from robocheck.analyses.arm6r.robot import (BUILTIN_ROBOTS, load_robot, locked_text,
                                                proposed_locks, robot_file)

    path, _, name = robot_file(robot_name_or_path)
    urdf = name if str(robot_name_or_path) in BUILTIN_ROBOTS else path.name
    proposal = {} if lock_joints else proposed_locks(robot_name_or_path, ee_frame)
    locks = lock_joints or tuple((n, None) for n in proposal)
    robot = load_robot(robot_name_or_path, ee_frame, locks or None,
                       lock_source="lock_joints" if lock_joints else "")
    p = replace(derive_profile(robot, name), urdf=urdf)
    if proposal:
        why = "; ".join(f"{n}: {w}" for n, w in proposal.items())
        p = replace(p, derived=("lock_joints", *p.derived),
                    evidence={"lock_joints": f"proposed, not given: {locked_text(robot)} "
                              f"(the gripper's joints, each at 0 if within its limits, else the "
                              f"middle of its range; {why})", **p.evidence})
    return p


def _read_profile(path: Path):
    """``(mapping, where)`` of a profile file; ``InputError`` naming the file otherwise."""
    from robocheck.analyses.core.data import display_path
    from robocheck.analyses.core.params import read_yaml

    where = display_path(path)
    data, _ = read_yaml(path, "robot profile", where)
    if not isinstance(data, dict):
        raise InputError(f"{where}: expected a mapping of {', '.join(_KEYS)}")
    for key in data:
        if key not in _KEYS:
            raise InputError(f"{where}: {str(key)[:40]}: unknown key (valid: {', '.join(_KEYS)})")
    return data, where


def parse_profile(data: dict, where: str, robot, name: str) -> RobotProfile:
    """Validate a profile mapping against ``robot``; derive what it lacks."""
    from robocheck.analyses.arm6r.friction import Friction

    fields_ = {}
    if "home" in data:
        fields_["home"] = tuple(_vector(data["home"], f"{where}: home", 6))
        check_inside_limits(robot, fields_["home"], f"{where}: home")
    if "trajectory_amplitude" in data:
        fields_["trajectory_amplitude"] = tuple(_vector(data["trajectory_amplitude"],
                                                        f"{where}: trajectory_amplitude", 6))
    if "friction" in data:
        fr = data["friction"]
        if not isinstance(fr, dict) or set(fr) - {"viscous", "coulomb", "v_smooth"}:
            raise InputError(f"{where}: friction: expected a mapping of viscous, coulomb, v_smooth")
        try:
            fields_["friction"] = Friction(
                tuple(_vector(fr.get("viscous"), f"{where}: friction.viscous", 6)),
                tuple(_vector(fr.get("coulomb"), f"{where}: friction.coulomb", 6)),
                _real(fr.get("v_smooth", 0.1), f"{where}: friction.v_smooth"))
        except ValueError as exc:
            raise InputError(f"{where}: friction: {exc}") from None
    for key in ("encoder_resolution", "threshold_scale", "null_damping"):
        if key in data:
            fields_[key] = _real(data[key], f"{where}: {key}")
            if not fields_[key] > 0 or fields_[key] > 1e3:
                raise InputError(f"{where}: {key}: must be > 0 and <= 1000, got {fields_[key]:g}")
    if "sites" in data:
        fields_["sites"] = _sites(data["sites"], where, robot)
    if "impact" in data:
        fields_["impact"] = _impact(data["impact"], f"{where}: impact")
    if "force_scale" in data:
        fields_["force_scale"] = _force_scale(data["force_scale"], f"{where}: force_scale")
    if "not_applicable" in data:
        fields_["not_applicable"] = _not_applicable(data["not_applicable"], f"{where}: not_applicable")
    missing = [k for k in ("home", "trajectory_amplitude", "friction", "threshold_scale", "sites", "force_scale",
                           "impact", "not_applicable",
                           "null_damping") if k not in fields_]
    base = RobotProfile(name=name, ee_frame=robot.ee_frame, home=fields_.get("home", ()),
                        source=where, robot=robot, lock_joints=tuple(robot.locked),
                        **{k: v for k, v in fields_.items() if k != "home"})
    if missing:
        base = derive_profile(robot, name, base, missing)
    return base


def _force_scale(raw, where) -> dict:
    """``force_scale: {role: s}`` for the roles other than ``ee``, 0 < s <= 10."""
    if raw is None:
        return {}
    if not isinstance(raw, dict):
        raise InputError(f"{where}: expected a mapping of roles ({', '.join(ROLES[1:])}) to scales")
    out = {}
    for role, v in raw.items():
        if role not in ROLES[1:]:
            raise InputError(f"{where}: {str(role)[:20]}: unknown role (valid: {', '.join(ROLES[1:])})")
        out[role] = _real(v, f"{where}.{role}")
        if not 0 < out[role] <= 10:
            raise InputError(f"{where}.{role}: must be > 0 and <= 10, got {out[role]:g}")
    return out


def _not_applicable(raw, where) -> dict:
    """``not_applicable: {episode name: reason}`` (text, bounded)."""
    if raw is None:
        return {}
    if not isinstance(raw, dict) or not all(isinstance(k, str) and isinstance(v, str) and
                                            0 < len(k) <= 80 and 0 < len(v) <= 500
                                            for k, v in raw.items()):
        raise InputError(f"{where}: expected a mapping of episode names to reasons (text)")
    return dict(raw)


def _impact(raw, where):
    """``impact: {direction: [x, y, z], scale: s, duration: T}`` (``duration`` optional;
    ``null``: the built-in arm's forces)."""
    if raw is None:
        return None
    if not isinstance(raw, dict) or not {"direction", "scale"} <= set(raw) <= {"direction", "scale",
                                                                                 "duration"}:
        raise InputError(f"{where}: expected a mapping of direction, scale and optionally "
                         "duration (or null)")
    d = np.array(_vector(raw["direction"], f"{where}.direction", 3))
    if not np.linalg.norm(d) > 0:
        raise InputError(f"{where}.direction: must not be the zero vector")
    scale = _real(raw["scale"], f"{where}.scale")
    if not 0 < scale <= 10:
        raise InputError(f"{where}.scale: must be > 0 and <= 10, got {scale:g}")
    duration = None
    if raw.get("duration") is not None:
        duration = _real(raw["duration"], f"{where}.duration")
        if not 0 < duration <= BLOW_MAX_DURATION:
            raise InputError(f"{where}.duration: must be > 0 and <= {BLOW_MAX_DURATION:g} s, "
                             f"got {duration:g}")
    return tuple(float(x) for x in d / np.linalg.norm(d)), scale, duration


def _sites(raw, where, robot) -> dict:
    if not isinstance(raw, dict):
        raise InputError(f"{where}: sites: expected a mapping of roles ({', '.join(ROLES)})")
    out = default_sites(robot)
    for role, spec in raw.items():
        f = f"{where}: sites.{str(role)[:20]}"
        if role not in ROLES:
            raise InputError(f"{f}: unknown role (valid: {', '.join(ROLES)})")
        if not isinstance(spec, dict) or set(spec) - {"link", "point", "fraction"} \
                or not isinstance(spec.get("link"), str):
            raise InputError(f"{f}: expected a mapping with link and point or fraction")
        if spec["link"] not in robot.links:
            raise InputError(f"{f}.link: unknown link {spec['link'][:60]!r} "
                             f"(links: {', '.join(robot.links)})")
        out[role] = (spec["link"], site_point(robot, spec["link"], spec.get("point"),
                                              spec.get("fraction"), f))
    return out


def default_sites(robot) -> dict:
    """The roles of a serial arm: ``ee`` the end-effector frame; ``wrist``, ``forearm``,
    ``upper_arm`` the child links of joints 5, 3 and 2; the wrist at its link's origin,
    forearm and upper arm half-way along the link (to the next joint)."""
    from robocheck.analyses.arm6r.robot import link_of_joint

    out = {"ee": (robot.ee_frame, (0.0, 0.0, 0.0))}
    for role, j in ROLE_JOINT.items():
        link = link_of_joint(robot.model, j)
        out[role] = (link, site_point(robot, link, None, None if role == "wrist" else 0.5, role))
    return {r: out[r] for r in ROLES}


def site_point(robot, link: str, point, fraction, where: str) -> tuple:
    """A contact point [m] in ``link``'s frame: ``point`` as given, or ``fraction`` of
    the way from the link frame's origin to the origin of the next joint (0..1)."""
    if point is not None and fraction is not None:
        raise InputError(f"{where}: give point or fraction, not both")
    if fraction is None:
        return tuple(float(x) for x in _vector(point, f"{where}.point", 3)) if point is not None \
            else (0.0, 0.0, 0.0)
    fr = _real(fraction, f"{where}.fraction")
    if not 0.0 <= fr <= 1.0:
        raise InputError(f"{where}.fraction: must be in [0, 1], got {fr:g}")
    from robocheck.analyses.arm6r.robot import frame_id

    model = robot.model
    frame = model.frames[frame_id(model, link)]
    j = frame.parentJoint
    # the next joint's origin (the tool's on the last link), in joint j's frame, then the link's
    end = model.jointPlacements[j + 1].translation if j + 1 < model.njoints else \
        model.frames[robot.ee_id].placement.translation
    local = frame.placement.actInv(np.asarray(end, float))
    return tuple(round(float(x) * fr, 12) for x in local)


def check_inside_limits(robot, q, where: str) -> None:
    """Refuse a configuration outside the joint limits (one line naming the joint)."""
    m = robot.model
    for j, x in enumerate(q):
        lo, hi = m.lowerPositionLimit[j], m.upperPositionLimit[j]
        if not lo <= x <= hi:
            raise InputError(f"{where}: q{j + 1} = {x:.4g} is outside the joint limits "
                             f"[{lo:.4g}, {hi:.4g}] of {m.names[j + 1]}")


def _vector(raw, where, n) -> list:
    if not isinstance(raw, list) or len(raw) != n:
        raise InputError(f"{where}: expected a list of {n} numbers, got {str(raw)[:60]}")
    return [_real(v, where) for v in raw]


def _real(raw, where) -> float:
    from robocheck.analyses.core.params import to_real

    try:
        x = to_real(raw)
    except ValueError as exc:
        raise InputError(f"{where}: {exc}") from None
    if not math.isfinite(x):
        raise InputError(f"{where}: expected a finite number")
    return x


def derive_profile(robot, name: str, base: RobotProfile | None = None, keys=None) -> RobotProfile:
    """Fill ``keys`` of ``base`` (default: everything) from the URDF; see the module docstring."""
    from robocheck.analyses.arm6r import derive

    keys = list(keys or ("home", "trajectory_amplitude", "friction", "threshold_scale", "sites", "force_scale",
                         "impact", "not_applicable",
                         "null_damping"))
    p = base or RobotProfile(name=name, ee_frame=robot.ee_frame, home=(), robot=robot,
                             lock_joints=tuple(getattr(robot, "locked", ())))
    ev = dict(p.evidence)
    if "home" in keys:
        home, sigma = derive.home_pose(robot)
        p = replace(p, home=home)
        ev["home"] = f"smallest singular value of J {sigma:.3g} (maximised over the limits' interior)"
    if "sites" in keys:
        p = replace(p, sites=default_sites(robot))
    if "friction" in keys:
        p = replace(p, friction=derive.friction_from_efforts(robot, p.home))
    if "trajectory_amplitude" in keys:
        amp, note = derive.amplitudes(robot, p.home)
        p = replace(p, trajectory_amplitude=amp)
        ev["trajectory_amplitude"] = note
    if "threshold_scale" in keys:
        scale, note = derive.threshold_scale(robot, p)
        p = replace(p, threshold_scale=scale)
        ev["threshold_scale"] = note
    if "force_scale" in keys:
        p = replace(p, force_scale=derive.force_scales(robot, p))
    if "null_damping" in keys:
        d0, note = derive.null_damping(robot)
        p = replace(p, null_damping=d0)
        ev["null_damping"] = note
    if "impact" in keys:
        impact, note, speed = derive.impact(robot, p)
        p = replace(p, impact=impact)
        ev["impact"] = note
        if "not_applicable" in keys:
            p = replace(p, not_applicable=derive.not_applicable(speed, note))
    return replace(p, derived=tuple(k for k in _KEYS if k in keys), evidence=ev)
