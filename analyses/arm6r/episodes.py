"""Episode files: YAML descriptions of one scripted contact episode each.

An episode names its duration, thresholds, desired motion, contacts,
sensors, model mismatch and the ``expected_states`` sequence.  Every field
but ``thresholds`` and ``expected_states`` has a default (see
:data:`DEFAULTS`); numbers may be written as text such as ``pi/6`` (read by
the safe :func:`analyses.params.to_real`, never evaluated).  Any problem
raises :class:`~analyses.errors.InputError` with one line naming the file
and the field::

    examples/episodes/x.yaml: thresholds.r_mild: must be > r_low (0.5), got 0.3

:func:`load_episode` returns the episode as plain data (a dict of lists and
numbers), ready to be sent to a worker process.

Examples
--------
>>> spec = parse_episode({"thresholds": {"r_low": 1, "r_mild": 1.5, "r_severe": 8},
...                       "expected_states": ["A"]}, "demo.yaml")
>>> spec["name"], spec["duration"], spec["b_to_a"]
('demo', 2.0, 'r_low')
>>> parse_episode({"thresholds": {"r_low": 1, "r_mild": 0.5, "r_severe": 8},
...                "expected_states": ["A"]}, "x.yaml")
Traceback (most recent call last):
...
robocheck.analyses.core.errors.InputError: x.yaml: thresholds.r_mild: must be > r_low (1), got 0.5
"""

from __future__ import annotations

import copy
import re
from pathlib import Path
from typing import Any

from robocheck.analyses.core.errors import InputError
from robocheck.analyses.core.params import check_bounds, read_yaml, to_real
from robocheck.analyses.arm6r.contact import PROFILES
from robocheck.analyses.arm6r.friction import DEFAULT_COULOMB, DEFAULT_V_SMOOTH, DEFAULT_VISCOUS
from robocheck.analyses.arm6r.robot import HOME
from robocheck.analyses.core.data import builtin_path, display_path
from robocheck.analyses.arm6r.statemachine import B_TO_A, STATES, Thresholds

#: the built-in suite
BUILTIN_DIR = builtin_path("episodes")

DEFAULTS: dict[str, Any] = {
    "description": "",
    "duration": 2.0,
    "b_to_a": "r_low",
    "initial": {"q": list(HOME)},
    "trajectory": {"amplitude": [0.05, 0.05, -0.04, 0.0, 0.1, 0.1], "frequency": 0.5, "mode": "rest"},
    "contacts": [],
    # link-side encoder resolution of a motor encoder seen through the gearbox
    "sensors": {"encoder_resolution": 1e-7, "noise_std": 0.0, "velocity_filter_hz": 0.0},
    "mismatch": {"mass_scale": 1.0, "friction_scale": 1.0},
    "friction": {"viscous": list(DEFAULT_VISCOUS), "coulomb": list(DEFAULT_COULOMB),
                 "v_smooth": DEFAULT_V_SMOOTH},
    "control": {"kp": [400.0] * 3 + [100.0] * 3, "kd": [40.0] * 3 + [20.0] * 3, "kp_pos": [400.0] * 3, "kd_pos": [40.0] * 3,
                "observer_gain": [50.0] * 6, "reaction_gain": 0.5, "damping": 0.0,
                "null_damping": 20.0, "null_gravity_compensation": 1.0,
                "stop_speed": 0.01, "stop_hold": 0.1},
    # residual audit: max ||r - r_ref|| <= residual_tolerance (default r_low / 2)
    # + residual_relative_tolerance * max ||tau_c||
    "audit": {"residual_tolerance": None, "residual_relative_tolerance": 0.05,
              "tracking_tolerance": 0.01,
              "orientation_tolerance": 0.05, "position_tolerance_b": 0.05},
}

CONTACT_DEFAULTS = {"point": [0.0, 0.0, 0.0], "force": [0.0, 0.0, 0.0], "start": 0.0,
                    "rise": 0.05, "hold": 0.5, "fall": 0.05, "width": 0.05, "ripple": 0.0,
                    "ripple_frequency": 0.0, "stiffness": 0.0, "normal": [0.0, 0.0, 1.0],
                    "offset": 0.0, "end": None}

_TOP = ("name", "description", "duration", "expected_states", "thresholds", "b_to_a", "initial",
        "trajectory", "contacts", "sensors", "mismatch", "friction", "control", "audit")
_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]{0,63}$")


class _Bad(Exception):
    def __init__(self, field: str, message: str):
        self.field, self.message = field, message


def builtin_paths() -> list[Path]:
    """The built-in suite's episode files, in name order."""
    return sorted(BUILTIN_DIR.glob("*.yaml"))


def load_episode(path: str | Path) -> dict:
    """Read and validate one episode file; see the module docstring."""
    p = Path(path)
    where = display_path(p)
    data, _ = read_yaml(p, "episode file", where)
    spec = parse_episode(data, where)
    spec["source"] = where
    return spec


def parse_episode(data: Any, where: str) -> dict:
    """Validate an episode mapping (already read from YAML); fill the defaults."""
    try:
        return _parse(data, where)
    except _Bad as bad:
        raise InputError(f"{where}: {bad.field}: {bad.message}") from None


def check_links(spec: dict, robot) -> None:
    """Raise :class:`InputError` if a contact names a link the robot lacks."""
    for i, c in enumerate(spec["contacts"]):
        if c["link"] not in robot.links:
            raise InputError(f"{spec.get('source', spec['name'])}: contacts[{i}].link: unknown link "
                             f"{c['link']!r} (links of {robot.path}: {', '.join(robot.links)})")


# ---------------------------------------------------------------------------


def _parse(data, where) -> dict:
    if data is None:
        raise _Bad("(top)", "empty file; expected a mapping with thresholds and expected_states")
    if not isinstance(data, dict):
        raise _Bad("(top)", f"expected a mapping, got {type(data).__name__}")
    _no_unknown(data, _TOP, "")
    spec = copy.deepcopy(DEFAULTS)
    stem = Path(where).stem
    name = data.get("name", stem)
    if not isinstance(name, str) or not _NAME.match(name):
        raise _Bad("name", f"expected letters, digits, '-', '_' or '.', got {name!r}")
    spec["name"] = name
    if "description" in data:
        if not isinstance(data["description"], str):
            raise _Bad("description", "expected text")
        spec["description"] = data["description"].strip()
    if "duration" in data:
        spec["duration"] = _real(data["duration"], "duration", gt=0, le=60)
    # expected states
    if "expected_states" not in data:
        raise _Bad("expected_states", "missing (e.g. [A, B, A])")
    exp = data["expected_states"]
    if not isinstance(exp, list) or not exp:
        raise _Bad("expected_states", f"expected a non-empty list of A, B, C, got {exp!r}")
    for i, s in enumerate(exp):
        if s not in STATES and not (s == "..." and i == len(exp) - 1 and i >= 2):
            raise _Bad(f"expected_states[{i}]", f"expected A, B or C (or a final '...'), got {s!r}")
    if exp[0] != "A":
        raise _Bad("expected_states[0]", f"episodes start in state A, got {exp[0]!r}")
    spec["expected_states"] = list(exp)
    # thresholds
    th = data.get("thresholds")
    if not isinstance(th, dict):
        raise _Bad("thresholds", "missing or not a mapping of r_low, r_mild, r_severe")
    _no_unknown(th, ("r_low", "r_mild", "r_severe"), "thresholds.")
    vals = {}
    for key in ("r_low", "r_mild", "r_severe"):
        if key not in th:
            raise _Bad(f"thresholds.{key}", "missing")
        vals[key] = _real(th[key], f"thresholds.{key}")
    try:
        Thresholds(**vals)
    except ValueError as exc:
        field, _, message = str(exc).partition(": ")
        raise _Bad(f"thresholds.{field}", message) from None
    spec["thresholds"] = vals
    if "b_to_a" in data:
        if data["b_to_a"] not in B_TO_A:
            raise _Bad("b_to_a", f"expected r_low (hysteresis) or r_mild, got {data['b_to_a']!r}")
        spec["b_to_a"] = data["b_to_a"]
    # sub-mappings
    ini = _mapping(data, "initial", ("q",))
    if "q" in ini:
        spec["initial"]["q"] = _vector(ini["q"], "initial.q", 6)
    tr = _mapping(data, "trajectory", ("amplitude", "frequency", "mode"))
    if "amplitude" in tr:
        spec["trajectory"]["amplitude"] = _vector(tr["amplitude"], "trajectory.amplitude", 6)
    if "frequency" in tr:
        spec["trajectory"]["frequency"] = _real(tr["frequency"], "trajectory.frequency", ge=0, le=50)
    if "mode" in tr:
        if tr["mode"] not in ("rest", "moving"):
            raise _Bad("trajectory.mode", f"expected rest or moving, got {tr['mode']!r}")
        spec["trajectory"]["mode"] = tr["mode"]
    se = _mapping(data, "sensors", ("encoder_resolution", "noise_std", "velocity_filter_hz"))
    for key in se:
        spec["sensors"][key] = _real(se[key], f"sensors.{key}", ge=0)
    mm = _mapping(data, "mismatch", ("mass_scale", "friction_scale"))
    if "mass_scale" in mm:
        spec["mismatch"]["mass_scale"] = _real(mm["mass_scale"], "mismatch.mass_scale", gt=0, le=10)
    if "friction_scale" in mm:
        spec["mismatch"]["friction_scale"] = _real(mm["friction_scale"], "mismatch.friction_scale",
                                                   ge=0, le=10)
    fr = _mapping(data, "friction", ("viscous", "coulomb", "v_smooth"))
    for key in ("viscous", "coulomb"):
        if key in fr:
            spec["friction"][key] = _vector(fr[key], f"friction.{key}", 6, ge=0)
    if "v_smooth" in fr:
        spec["friction"]["v_smooth"] = _real(fr["v_smooth"], "friction.v_smooth", gt=0)
    co = _mapping(data, "control", tuple(DEFAULTS["control"]))
    sizes = {"kp": 6, "kd": 6, "kp_pos": 3, "kd_pos": 3, "observer_gain": 6}
    for key, val in co.items():
        if key in sizes:
            spec["control"][key] = _vector(val, f"control.{key}", sizes[key], gt=0, broadcast=True)
        elif key in ("stop_speed",):
            spec["control"][key] = _real(val, f"control.{key}", gt=0)
        else:
            spec["control"][key] = _real(val, f"control.{key}", ge=0)
    au = _mapping(data, "audit", tuple(DEFAULTS["audit"]))
    for key, val in au.items():
        spec["audit"][key] = _real(val, f"audit.{key}", gt=0)
    if spec["audit"]["residual_tolerance"] is None:
        spec["audit"]["residual_tolerance"] = 0.5 * vals["r_low"]
    # contacts
    cs = data.get("contacts", [])
    if cs is None:
        cs = []
    if not isinstance(cs, list):
        raise _Bad("contacts", f"expected a list of contacts, got {type(cs).__name__}")
    spec["contacts"] = [_contact(c, i, spec["duration"]) for i, c in enumerate(cs)]
    return spec


def _contact(c, i, duration) -> dict:
    f = f"contacts[{i}]"
    if not isinstance(c, dict):
        raise _Bad(f, "expected a mapping with link and profile")
    _no_unknown(c, ("link", "profile", *CONTACT_DEFAULTS), f + ".")
    out = dict(CONTACT_DEFAULTS)
    if not isinstance(c.get("link"), str) or not c["link"]:
        raise _Bad(f + ".link", "missing or not a link name")
    out["link"] = c["link"]
    if c.get("profile") not in PROFILES:
        raise _Bad(f + ".profile", f"expected one of {', '.join(PROFILES)}, got {c.get('profile')!r}")
    out["profile"] = c["profile"]
    for key in ("point", "force", "normal"):
        if key in c:
            out[key] = _vector(c[key], f"{f}.{key}", 3)
    for key, kw in (("start", {"ge": 0}), ("rise", {"gt": 0}), ("hold", {"ge": 0}),
                    ("fall", {"gt": 0}), ("width", {"gt": 0}), ("ripple", {"ge": 0, "lt": 1}),
                    ("ripple_frequency", {"ge": 0}), ("stiffness", {"ge": 0}), ("offset", {})):
        if key in c:
            out[key] = _real(c[key], f"{f}.{key}", **kw)
    if "end" in c and c["end"] is not None:
        out["end"] = _real(c["end"], f"{f}.end", gt=out["start"])
    if out["profile"] == "spring":
        if not out["stiffness"] > 0:
            raise _Bad(f + ".stiffness", "a spring contact needs stiffness > 0 [N/m]")
        if not any(out["normal"]):
            raise _Bad(f + ".normal", "must not be the zero vector")
    elif not any(out["force"]):
        raise _Bad(f + ".force", f"a {out['profile']} contact needs a nonzero force [N]")
    if out["start"] >= duration:
        raise _Bad(f + ".start", f"must be < duration ({duration:g}), got {out['start']:g}")
    if out["end"] is None:
        out["end"] = float("inf")
    return out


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


def _real(raw, field: str, *, gt=None, ge=None, lt=None, le=None) -> float:
    try:
        return check_bounds(to_real(raw), gt, ge, lt, le)
    except ValueError as exc:
        raise _Bad(field, str(exc)) from None


def _vector(raw, field: str, size: int, broadcast: bool = False, **bounds) -> list[float]:
    if broadcast and not isinstance(raw, list):
        return [_real(raw, field, **bounds)] * size
    if not isinstance(raw, list) or len(raw) != size:
        raise _Bad(field, f"expected a list of {size} numbers, got {raw!r}")
    return [_real(v, f"{field}[{i}]", **bounds) for i, v in enumerate(raw)]
