"""Episode files: YAML descriptions of one scripted contact episode each.

An episode names its duration, thresholds, desired motion, contacts,
sensors, model mismatch, controller and the ``expected_states`` sequence.
Every field but ``expected_states`` has a default: the thresholds and the gains are the
exam pack's setting (``method.yaml``: :func:`default_thresholds`, :func:`default_control`),
the rest the defaults of the dataclasses below; numbers may be written as text such as
``pi/6`` (read by the safe :func:`analyses.params.to_real`, never
evaluated).  Any problem raises :class:`~analyses.errors.InputError` with
one line naming the file and the field::

    my-episodes/x.yaml: thresholds.r_mild: must be > r_low (0.5), got 0.3

Contacts name their site by role (``site: forearm``), by joint (``joint: 3``) or
by link; a role's link and point, and the defaults of the fields the file
leaves out, come from the robot's profile (:mod:`.profile`; without one, the
built-in arm's), which also scales the thresholds.

The file is parsed here and nowhere else: :func:`parse_episode` returns an
:class:`Episode`, a frozen dataclass of frozen sections (picklable, so it
can be sent to a worker process).  A variant of an episode is
``dataclasses.replace(episode, control=replace(episode.control, law_b="printed"))``.

Examples
--------
>>> ep = parse_episode({"thresholds": {"r_low": 1, "r_mild": 1.5, "r_severe": 8},
...                     "expected_states": ["A"]}, "demo.yaml")
>>> ep.name, ep.duration, ep.b_to_a, ep.control.law_b
('demo', 2.0, 'r_low', 'tool')
>>> ep.audit.residual_tolerance      # default: half the narrowest band, min(r_low, 0.5, 6.5) / 2 [N m]
0.25
>>> parse_episode({"thresholds": {"r_low": 1, "r_mild": 0.5, "r_severe": 8},
...                "expected_states": ["A"]}, "x.yaml")
Traceback (most recent call last):
...
robocheck.analyses.core.errors.InputError: x.yaml: thresholds.r_mild: must be > r_low (1), got 0.5
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field, fields, replace
from pathlib import Path
from typing import Any

import numpy as np

from robocheck.analyses.arm6r.control import CONTROLLERS
from robocheck.analyses.arm6r.friction import DEFAULT_COULOMB, DEFAULT_V_SMOOTH, DEFAULT_VISCOUS, Friction
from robocheck.analyses.arm6r.robot import HOME
from robocheck.analyses.arm6r import statemachine
from robocheck.analyses.arm6r.statemachine import Thresholds
from robocheck.analyses.core.data import builtin_pack_path, display_path
from robocheck.analyses.core.errors import InputError
from robocheck.analyses.arm6r.ranges import RANGES, Range, range_of  # noqa: F401  (re-exported)
from robocheck.analyses.core.params import check_bounds, read_yaml, to_real

#: the built-in suite: the built-in exam pack's episodes
BUILTIN_DIR = builtin_pack_path("episodes")
#: the force profiles of a contact (see :mod:`.contact`)
PROFILES = ("ramp", "pulse", "spring")


@dataclass(frozen=True)
class TrajectorySpec:
    """The desired task ``x_d(t) = x0 + a s(2 pi f t)`` (see :class:`.control.Trajectory`).

    ``amplitude`` (6,) [m, m, m, rad, rad, rad], ``frequency`` [Hz], ``mode``
    ``"rest"`` (starts at rest) or ``"moving"`` (starts at speed ``a 2 pi f``).
    """

    amplitude: tuple[float, ...] = (0.05, 0.05, -0.04, 0.0, 0.1, 0.1)
    frequency: float = 0.5
    mode: str = "rest"


@dataclass(frozen=True)
class ContactSpec:
    """One contact: a force profile at ``point`` [m] of link ``link`` (see :mod:`.contact`).

    The file names the site by role (``site: ee | wrist | forearm | upper_arm``,
    the robot profile's links and points), by joint (``joint: 3``, the child link of
    the third joint) or by ``link``; ``point`` in that link's frame or ``fraction``
    along the link (to the next joint) override the role's point.

    ``force`` and ``normal`` are world-frame (3,) vectors [N], [-]; times [s];
    ``stiffness`` [N/m]; ``end`` ends a spring (inf: never).
    """

    link: str
    profile: str
    point: tuple[float, ...] = (0.0, 0.0, 0.0)
    force: tuple[float, ...] = (0.0, 0.0, 0.0)
    start: float = 0.0
    rise: float = 0.05
    hold: float = 0.5
    fall: float = 0.05
    width: float = 0.05
    ripple: float = 0.0
    ripple_frequency: float = 0.0
    stiffness: float = 0.0
    normal: tuple[float, ...] = (0.0, 0.0, 1.0)
    offset: float = 0.0
    end: float = math.inf
    #: how the file named the contact site: a role (``forearm``), ``joint 3``, or "" (a link)
    site: str = ""

    def describe(self) -> str:
        """What this contact is, as it runs (after the robot profile mapped it): profile,
        link, size, direction and timing, for captions.

        >>> ContactSpec("tool0", "pulse", force=(0.0, 0.0, -300.0), start=0.3, width=0.0005).describe()
        'a pulse on tool0 of 300 N along (0, 0, -1) from t = 0.3 s for 0.5 ms'
        """
        def ms(x):
            return f"{1e3 * x:.3g} ms" if x < 0.1 else f"{x:.3g} s"

        if self.profile == "spring":
            n = np.asarray(self.normal, float)
            direction = ", ".join(f"{x:.2g}" for x in n / np.linalg.norm(n))
            end = "" if math.isinf(self.end) else f" until t = {self.end:.3g} s"
            return (f"a wall of {self.stiffness:.3g} N/m on {self.link}, normal ({direction}), "
                    f"from t = {self.start:.3g} s{end}")
        f = np.asarray(self.force, float)
        size = float(np.linalg.norm(f))
        direction = ", ".join(f"{x:.2g}" for x in f / size) if size else "0, 0, 0"
        timing = (f"for {ms(self.width)}" if self.profile == "pulse" else
                  f"rising over {ms(self.rise)}, held {ms(self.hold)}, released over {ms(self.fall)}")
        return (f"a {self.profile} on {self.link} of {size:.3g} N along ({direction}) "
                f"from t = {self.start:.3g} s {timing}")

    @property
    def t_end(self) -> float:
        """When the force is zero for good [s] (the spring's ``end``; inf if never)."""
        if self.profile == "ramp":
            return self.start + self.rise + self.hold + self.fall
        if self.profile == "pulse":
            return self.start + self.width
        return self.end

    def time_scale(self) -> float:
        """The shortest time over which the force profile changes [s] (inf for a spring).

        >>> ContactSpec("tool0", "pulse", width=0.002).time_scale()
        0.001
        """
        if self.profile == "ramp":
            scales = [self.rise, self.fall]
            if self.ripple > 0 and self.ripple_frequency > 0:
                scales.append(1.0 / (4 * self.ripple_frequency))
            return min(scales)
        if self.profile == "pulse":
            return self.width / 2
        return math.inf


@dataclass(frozen=True)
class SensorSpec:
    """Encoder resolution [rad] (0: exact), Gaussian noise std [rad], velocity low-pass [Hz] (0: none)."""

    # link-side resolution of a motor encoder seen through the gearbox
    encoder_resolution: float = 1e-7
    noise_std: float = 0.0
    velocity_filter_hz: float = 0.0


@dataclass(frozen=True)
class MismatchSpec:
    """The controller's model against the plant: link masses and friction scaled by these factors."""

    mass_scale: float = 1.0
    friction_scale: float = 1.0


@dataclass(frozen=True)
class ControlSpec:
    """Gains of laws (11)-(13), the observer and the stop detection; the law B to use.

    ``kp``, ``kd`` (6,) [1/s^2], [1/s]; ``kp_pos``, ``kd_pos`` (3,);
    ``observer_gain`` (6,) [1/s]; ``reaction_gain`` K_r [-]; ``damping`` of
    law (13) and ``null_damping`` d_0 of tau_0 [1/s];
    ``null_gravity_compensation`` (0 or 1: project C qdot + g + tau_f into
    the null space too); ``stop_speed`` [rad/s] held ``stop_hold`` [s]
    counts as stopped; ``law_b`` names the controller (:data:`.control.CONTROLLERS`:
    ``tool``, this tool's law; ``printed``, eq. (12) as printed, which
    ignores ``null_damping`` and ``null_gravity_compensation``).
    """

    # the gains have no default here: the exam pack's setting gives them (default_control)
    kp: tuple[float, ...]
    kd: tuple[float, ...]
    kp_pos: tuple[float, ...]
    kd_pos: tuple[float, ...]
    observer_gain: tuple[float, ...]
    reaction_gain: float
    damping: float = 0.0
    null_damping: float = 20.0
    null_gravity_compensation: float = 1.0
    stop_speed: float = 0.01
    stop_hold: float = 0.1
    law_b: str = "tool"


@dataclass(frozen=True)
class AuditSpec:
    """Tolerances of the audits: ``max ||r - r_ref|| <= residual_tolerance`` [N m]
    (absolute: never scaled by the contact torque); tracking in A [m], [rad];
    position error in B [m].

    ``residual_tolerance`` defaults to half the narrowest threshold band
    :func:`guarded_band` and may never exceed it (an error that large could
    flip a state); a value set in the file needs ``residual_tolerance_reason``,
    which the report prints.
    """

    residual_tolerance: float | None = None  # None: guarded_band / 2, filled by the parser
    residual_tolerance_reason: str = ""
    tracking_tolerance: float = 0.01
    orientation_tolerance: float = 0.05
    position_tolerance_b: float = 0.05


@dataclass(frozen=True)
class Episode:
    """One validated episode (see the module docstring); ``initial_q`` (6,) [rad]."""

    name: str
    expected_states: tuple[str, ...]
    thresholds: Thresholds
    description: str = ""
    duration: float = 2.0
    b_to_a: str = ""  # the B -> A rule (statemachine.rules()); the parser fills the default
    initial_q: tuple[float, ...] = tuple(HOME)
    trajectory: TrajectorySpec = field(default_factory=TrajectorySpec)
    contacts: tuple[ContactSpec, ...] = ()
    sensors: SensorSpec = field(default_factory=SensorSpec)
    mismatch: MismatchSpec = field(default_factory=MismatchSpec)
    friction: Friction = field(default_factory=lambda: Friction(DEFAULT_VISCOUS, DEFAULT_COULOMB,
                                                                DEFAULT_V_SMOOTH))
    control: ControlSpec = field(default_factory=ControlSpec)
    audit: AuditSpec = field(default_factory=AuditSpec)
    #: the file it was read from, as shown in messages ("" if parsed from data)
    source: str = ""

    @property
    def where(self) -> str:
        """How messages name the episode: its file, else its name."""
        return self.source or self.name


def _names(cls) -> tuple[str, ...]:
    return tuple(f.name for f in fields(cls))


_TOP = ("name", "description", "duration", "expected_states", "thresholds", "b_to_a", "initial",
        "trajectory", "contacts", "sensors", "mismatch", "friction", "control", "audit")
_CONTACT_KEYS = ("link", "site", "joint", "fraction", "profile",
                 *(n for n in _names(ContactSpec) if n not in ("link", "profile", "site")))
_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]{0,63}$")
_SIZES = {"kp": 6, "kd": 6, "kp_pos": 3, "kd_pos": 3, "observer_gain": 6}


class _Bad(Exception):
    def __init__(self, field: str, message: str):
        self.field, self.message = field, message


def builtin_paths() -> list[Path]:
    """The episode suite's files, in name order: the exam pack's suite (``method.yaml``,
    ``setting.episodes``), else the built-in one."""
    own = statemachine._method().episodes
    return sorted((own or BUILTIN_DIR).glob("*.yaml"))


def load_episode(path: str | Path, profile=None) -> Episode:
    """Read and validate one episode file for a robot's ``profile`` (default: the
    built-in arm's); see the module docstring and :func:`parse_episode`."""
    p = Path(path)
    where = display_path(p)
    data, _ = read_yaml(p, "episode file", where)
    return replace(parse_episode(data, where, profile), source=where)


def parse_episode(data: Any, where: str, profile=None) -> Episode:
    """Validate an episode mapping (already read from YAML); fill the defaults.

    ``profile`` (a :class:`.profile.RobotProfile`; default the built-in arm's)
    gives what the file leaves out -- ``initial.q`` (its home), the trajectory
    amplitudes, the friction, the encoder resolution -- the links and points of
    the contact-site roles, and the scale of the thresholds (which multiplies
    the file's ``thresholds``; 1 on the built-in arm).
    """
    try:
        return _parse(data, where, profile)
    except _Bad as bad:
        raise InputError(f"{where}: {bad.field}: {bad.message}") from None


class _BuiltinDefaults:
    """The built-in arm's profile values, without loading it (sites load it lazily)."""

    home = tuple(HOME)
    trajectory_amplitude = TrajectorySpec.amplitude
    friction = Friction(DEFAULT_VISCOUS, DEFAULT_COULOMB, DEFAULT_V_SMOOTH)
    encoder_resolution = SensorSpec.encoder_resolution
    threshold_scale = 1.0
    amplitude_scale = 1.0
    robot = None

    @property
    def sites(self):
        return _builtin_profile().sites


def _builtin_profile():
    from robocheck.analyses.arm6r.profile import load_profile_for

    if not _BUILTIN:
        _BUILTIN.append(load_profile_for(None))  # the default robot's
    return _BUILTIN[0]


_BUILTIN: list = []


def check_links(episode: Episode, robot) -> None:
    """Raise :class:`InputError` if a contact names a link the robot lacks."""
    for i, c in enumerate(episode.contacts):
        if c.link not in robot.links:
            raise InputError(f"{episode.where}: contacts[{i}].link: unknown link "
                             f"{c.link!r} (links of {robot.path}: {', '.join(robot.links)})")


# ---------------------------------------------------------------------------


def _parse(data, where, profile=None) -> Episode:
    prof = profile if profile is not None else _BuiltinDefaults()
    if data is None:
        raise _Bad("(top)", "empty file; expected a mapping with expected_states")
    if not isinstance(data, dict):
        raise _Bad("(top)", f"expected a mapping, got {type(data).__name__}")
    _no_unknown(data, _TOP, "")
    name = data.get("name", Path(where).stem)
    if not isinstance(name, str) or not _NAME.match(name):
        raise _Bad("name", f"expected letters, digits, '-', '_' or '.', got {name!r}")
    out: dict[str, Any] = {"name": name}
    if "description" in data:
        if not isinstance(data["description"], str):
            raise _Bad("description", "expected text")
        out["description"] = data["description"].strip()
    duration = _real(data["duration"], "duration") if "duration" in data else 2.0
    out["duration"] = duration
    out["expected_states"] = _expected_states(data)
    thresholds = _thresholds(data, float(prof.threshold_scale))
    out["thresholds"] = thresholds
    rules = statemachine.rules()
    if "b_to_a" in data and data["b_to_a"] not in rules:
        raise _Bad("b_to_a", f"expected {' or '.join(rules) or 'nothing (the exam has one rule)'}, "
                             f"got {str(data['b_to_a'])[:40]!r}")
    out["b_to_a"] = data.get("b_to_a", rules[0] if rules else "")
    ini = _mapping(data, "initial", ("q",))
    out["initial_q"] = tuple(_vector(ini["q"], "initial.q", 6)) if "q" in ini else tuple(prof.home)
    out["trajectory"] = _trajectory(data, tuple(prof.trajectory_amplitude),
                                    float(getattr(prof, "amplitude_scale", 1.0)))
    sensors = {"encoder_resolution": float(prof.encoder_resolution)}
    sensors.update({key: _real(val, f"sensors.{key}")
                    for key, val in _mapping(data, "sensors", _names(SensorSpec)).items()})
    out["sensors"] = SensorSpec(**sensors)
    out["mismatch"] = _mismatch(data)
    out["friction"] = _friction(data, prof.friction)
    out["control"] = _control(data, float(getattr(prof, "null_damping", ControlSpec.null_damping)))
    out["audit"] = _audit(data, thresholds)
    cs = data.get("contacts", [])
    if cs is None:
        cs = []
    if not isinstance(cs, list):
        raise _Bad("contacts", f"expected a list of contacts, got {type(cs).__name__}")
    out["contacts"] = tuple(_contact(c, i, duration, prof) for i, c in enumerate(cs))
    return Episode(**out)


def _expected_states(data) -> tuple[str, ...]:
    m = statemachine._method()
    names = f"{', '.join(m.states[:-1])} or {m.states[-1]}"
    if "expected_states" not in data:
        raise _Bad("expected_states", "missing (e.g. [A, B, A])")
    exp = data["expected_states"]
    if not isinstance(exp, list) or not exp:
        raise _Bad("expected_states", f"expected a non-empty list of {names}, got {exp!r}")
    for i, s in enumerate(exp):
        if s not in m.states and not (s == "..." and i == len(exp) - 1 and i >= 2):
            raise _Bad(f"expected_states[{i}]", f"expected {names} (or a final '...'), got {s!r}")
    if exp[0] != m.initial:
        raise _Bad("expected_states[0]", f"episodes start in state {m.initial}, got {exp[0]!r}")
    for i in range(1, len(exp)):
        if exp[i - 1] != "..." and m.final(exp[i - 1]):
            raise _Bad(f"expected_states[{i}]", f"cannot happen: {exp[i - 1]} is final (nothing "
                       f"follows it), got {exp[i]!r} after {exp[i - 1]}")
        if exp[i] == exp[i - 1]:
            raise _Bad(f"expected_states[{i}]", f"cannot happen: a visited-state sequence never "
                       f"repeats a state ({exp[i]!r} twice in a row)")
    return tuple(exp)


def _thresholds(data, scale: float = 1.0) -> Thresholds:
    """The file's thresholds, else the exam pack's; times the robot profile's ``scale``."""
    th = data.get("thresholds", default_thresholds())
    if not isinstance(th, dict):
        raise _Bad("thresholds", "not a mapping of r_low, r_mild, r_severe")
    _no_unknown(th, ("r_low", "r_mild", "r_severe"), "thresholds.")
    vals = {}
    for key in ("r_low", "r_mild", "r_severe"):
        if key not in th:
            raise _Bad(f"thresholds.{key}", "missing")
        vals[key] = _real(th[key], f"thresholds.{key}")
    try:
        Thresholds(**vals)  # the file's numbers, so messages quote what it says
    except ValueError as exc:
        field_, _, message = str(exc).partition(": ")
        raise _Bad(f"thresholds.{field_}", message) from None
    return Thresholds(**{k: v * scale for k, v in vals.items()}) if scale != 1.0 else Thresholds(**vals)


def _trajectory(data, amplitude, scale: float = 1.0) -> TrajectorySpec:
    """The trajectory section; amplitudes given in the file are written for the built-in
    arm and multiplied by the robot profile's ``amplitude_scale`` (1 on the built-in arm),
    as its default amplitudes are (e.g. a start at speed within the velocity limits)."""
    tr = _mapping(data, "trajectory", _names(TrajectorySpec))
    out = {"amplitude": amplitude}
    if "amplitude" in tr:
        given = _vector(tr["amplitude"], "trajectory.amplitude", 6)
        out["amplitude"] = tuple(given) if scale == 1.0 else tuple(a * scale for a in given)
    if "frequency" in tr:
        out["frequency"] = _real(tr["frequency"], "trajectory.frequency")
    if "mode" in tr:
        if tr["mode"] not in ("rest", "moving"):
            raise _Bad("trajectory.mode", f"expected rest or moving, got {tr['mode']!r}")
        out["mode"] = tr["mode"]
    return TrajectorySpec(**out)


def _mismatch(data) -> MismatchSpec:
    mm = _mapping(data, "mismatch", _names(MismatchSpec))
    out = {}
    if "mass_scale" in mm:
        out["mass_scale"] = _real(mm["mass_scale"], "mismatch.mass_scale")
    if "friction_scale" in mm:
        out["friction_scale"] = _real(mm["friction_scale"], "mismatch.friction_scale")
    return MismatchSpec(**out)


def _friction(data, default: Friction) -> Friction:
    fr = _mapping(data, "friction", ("viscous", "coulomb", "v_smooth"))
    if not fr:
        return default
    out = {"viscous": default.viscous, "coulomb": default.coulomb, "v_smooth": default.v_smooth}
    for key in ("viscous", "coulomb"):
        if key in fr:
            out[key] = tuple(_vector(fr[key], f"friction.{key}", 6))
    if "v_smooth" in fr:
        out["v_smooth"] = _real(fr["v_smooth"], "friction.v_smooth")
    return Friction(**out)


#: ControlSpec's gain fields -> the symbols of the exam pack's ``setting.gains``
GAIN_SYMBOLS = {"kp": "K_P", "kd": "K_D", "kp_pos": "K_Pp", "kd_pos": "K_Dp", "observer_gain": "K",
                "reaction_gain": "K_r"}


def default_control(**changes) -> ControlSpec:
    """The control section of an episode that sets nothing: the exam pack's gains
    (``method.yaml``, ``setting.gains``; a number is the same on every joint), then ``changes``.

    >>> c = default_control()
    >>> c.kp_pos, c.reaction_gain
    ((400.0, 400.0, 400.0), 0.5)
    """
    m = statemachine._method()
    out: dict[str, Any] = {}
    for name, symbol in GAIN_SYMBOLS.items():
        if symbol not in m.gains:
            raise InputError(f"{m.path}: setting.gains: missing {symbol} (the episodes' {name})")
        value = m.gains[symbol]
        if name == "reaction_gain":
            if isinstance(value, tuple):
                raise InputError(f"{m.path}: setting.gains.K_r: one number (K_r = k I, as the "
                                 "laws (12) and (13) take it)")
            out[name] = float(value)
        else:
            out[name] = tuple(value) if isinstance(value, tuple) else (float(value),) * _SIZES[name]
            if len(out[name]) != _SIZES[name]:
                raise InputError(f"{m.path}: setting.gains.{symbol}: expected {_SIZES[name]} "
                                 f"numbers, got {len(out[name])}")
    return ControlSpec(**{**out, **changes})


def default_thresholds() -> dict[str, float]:
    """The thresholds of an episode that sets none: the exam pack's (``setting.thresholds``) [N m]."""
    return dict(statemachine._method().thresholds)


def _control(data, null_damping: float = ControlSpec.null_damping) -> ControlSpec:
    """The control section: the pack's gains (:func:`default_control`), ``null_damping``
    (the robot profile's), then what the file gives."""
    co = _mapping(data, "control", _names(ControlSpec))
    out: dict[str, Any] = {} if null_damping == ControlSpec.null_damping else \
        {"null_damping": null_damping}
    for key, val in co.items():
        if key == "law_b":
            if val not in CONTROLLERS:
                raise _Bad("control.law_b", f"expected one of {', '.join(CONTROLLERS)}, got {val!r}")
            out[key] = val
        elif key in _SIZES:
            out[key] = tuple(_vector(val, f"control.{key}", _SIZES[key], broadcast=True))
        else:
            out[key] = _real(val, f"control.{key}")
    return default_control(**out)


def guarded_band(th: Thresholds) -> float:
    """The narrowest band an error of ``||r||`` could jump, ``min(r_low, r_mild - r_low,
    r_severe - r_mild)`` [N m]: an error of half of it can already flip a state.

    >>> guarded_band(Thresholds(1.0, 2.0, 6.0))
    1.0
    """
    return min(th.r_low, th.r_mild - th.r_low, th.r_severe - th.r_mild)


def _audit(data, thresholds: Thresholds) -> AuditSpec:
    au = _mapping(data, "audit", _names(AuditSpec))
    reason = au.get("residual_tolerance_reason", "")
    if not isinstance(reason, str):
        raise _Bad("audit.residual_tolerance_reason", "expected text")
    out = {key: _real(val, f"audit.{key}") for key, val in au.items()
           if key != "residual_tolerance_reason"}
    cap = 0.5 * guarded_band(thresholds)
    if out.get("residual_tolerance") is None:
        out["residual_tolerance"] = cap
    else:
        if out["residual_tolerance"] > cap:
            raise _Bad("audit.residual_tolerance",
                       f"must be <= {cap:g} N m, half the narrowest threshold band "
                       f"(an error that large can flip a state), got {out['residual_tolerance']:g}")
        if not reason.strip():
            raise _Bad("audit.residual_tolerance_reason",
                       "missing: a residual_tolerance set in the file needs its reason (printed in the report)")
    out["residual_tolerance_reason"] = reason.strip()
    return AuditSpec(**out)


def _contact(c, i, duration, prof) -> ContactSpec:
    f = f"contacts[{i}]"
    if not isinstance(c, dict):
        raise _Bad(f, "expected a mapping with site (or link) and profile")
    _no_unknown(c, _CONTACT_KEYS, f + ".")
    if c.get("profile") not in PROFILES:
        raise _Bad(f + ".profile", f"expected one of {', '.join(PROFILES)}, got {c.get('profile')!r}")
    out: dict[str, Any] = {"profile": c["profile"], **_site(c, f, prof)}
    for key in ("force", "normal"):
        if key in c:
            out[key] = tuple(_vector(c[key], f"{f}.{key}", 3))
            if out.get("site") == "ee" and getattr(prof, "impact", None) is not None:
                # end-effector forces are written for the built-in arm: the profile maps them
                v = prof.ee_force(out[key])
                out[key] = v if key == "force" else tuple(x / prof.impact[1] for x in v)
            elif key == "force" and out.get("site") in getattr(prof, "force_scale", {}):
                # forces at a role are written for the built-in arm: raised where the
                # thresholds were raised above this site's torque ratio (see the profile)
                out[key] = tuple(x * prof.force_scale[out["site"]] for x in out[key])
    for key in ("start", "rise", "hold", "fall", "width", "ripple", "ripple_frequency",
                "stiffness", "offset"):
        if key in c:
            out[key] = _real(c[key], f"{f}.{key}")
    spec = ContactSpec(**out)
    if "end" in c and c["end"] is not None:
        spec = ContactSpec(**out, end=_real(c["end"], f"{f}.end", gt=spec.start))
    if hasattr(prof, "ee_blow"):
        # a blow on the end effector, on this robot: the profile's duration, the same impulse
        spec = prof.ee_blow(spec)
    if spec.profile == "spring":
        if not spec.stiffness > 0:
            raise _Bad(f + ".stiffness", "a spring contact needs stiffness > 0 [N/m]")
        if not any(spec.normal):
            raise _Bad(f + ".normal", "must not be the zero vector")
    elif not any(spec.force):
        raise _Bad(f + ".force", f"a {spec.profile} contact needs a nonzero force [N]")
    if spec.start >= duration:
        raise _Bad(f + ".start", f"must be < duration ({duration:g}), got {spec.start:g}")
    return spec


def _site(c: dict, f: str, prof) -> dict:
    """``link``, ``point`` and ``site`` of a contact, from exactly one of ``site``,
    ``joint``, ``link``, with an optional ``point`` or ``fraction``."""
    from robocheck.analyses.arm6r.profile import ROLES

    given = [k for k in ("site", "joint", "link") if k in c]
    if len(given) != 1:
        raise _Bad(f + ".site", "give exactly one of site (" + " | ".join(ROLES) + "), joint or "
                   f"link, got {', '.join(given) or 'none'}")
    key = given[0]
    if "point" in c and "fraction" in c:
        raise _Bad(f + ".fraction", "give point or fraction, not both")
    point = tuple(_vector(c["point"], f"{f}.point", 3)) if "point" in c else None
    fraction = _real(c["fraction"], f"{f}.fraction") if "fraction" in c else None
    if key == "link":
        if not isinstance(c["link"], str) or not c["link"]:
            raise _Bad(f + ".link", "missing or not a link name")
        link, site, role_point = c["link"], "", (0.0, 0.0, 0.0)
    elif key == "site":
        if c["site"] not in ROLES:
            raise _Bad(f + ".site", f"expected one of {', '.join(ROLES)}, got {str(c['site'])[:40]!r}")
        (link, role_point), site = prof.sites[c["site"]], c["site"]
    else:
        j = c["joint"]
        if not isinstance(j, int) or isinstance(j, bool) or not 1 <= j <= 6:
            raise _Bad(f + ".joint", f"expected a joint number 1..6, got {str(j)[:20]!r}")
        from robocheck.analyses.arm6r.robot import link_of_joint

        link, site, role_point = link_of_joint(_robot_of(prof).model, j), f"joint {j}", (0.0, 0.0, 0.0)
    if fraction is not None:
        from robocheck.analyses.arm6r.profile import site_point

        robot = _robot_of(prof)
        if link not in robot.links:
            raise _Bad(f + ".link", f"unknown link {link!r} (links of {robot.path}: {', '.join(robot.links)})")
        point = site_point(robot, link, None, fraction, f)
    return {"link": link, "point": point if point is not None else tuple(role_point), "site": site}


def _robot_of(prof):
    """The robot a profile belongs to (the built-in arm for the built-in defaults)."""
    robot = getattr(prof, "robot", None)
    if robot is None:
        from robocheck.analyses.arm6r.robot import load_robot

        robot = load_robot()
    return robot


def _no_unknown(d: dict, valid, prefix: str) -> None:
    for key in d:
        if key not in valid:
            raise _Bad(f"{prefix}{key}", f"unknown key (valid: {', '.join(valid)})")


def _mapping(data: dict, key: str, valid) -> dict:
    val = data.get(key, {})
    if val is None:
        return {}
    if not isinstance(val, dict):
        raise _Bad(key, f"expected a mapping, got {type(val).__name__}")
    _no_unknown(val, valid, key + ".")
    return val


def _real(raw, field: str, **extra) -> float:
    """A number of the file, within its :data:`RANGES` entry and any ``extra`` bound
    (``gt=start`` for an end)."""
    rng = range_of(field)
    try:
        x = to_real(raw)
        check_bounds(x, **rng.bounds)
        if extra:
            check_bounds(x, **extra)
        return x
    except ValueError as exc:
        unit = f" [{rng.unit}]" if rng.unit and "must be" in str(exc) else ""
        raise _Bad(field, f"{exc}{unit}") from None


def _vector(raw, field: str, size: int, broadcast: bool = False) -> list[float]:
    if broadcast and not isinstance(raw, list):
        return [_real(raw, field)] * size
    if not isinstance(raw, list) or len(raw) != size:
        raise _Bad(field, f"expected a list of {size} numbers, got {str(raw)[:60]}")
    return [_real(v, f"{field}[{i}]") for i, v in enumerate(raw)]
