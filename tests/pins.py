"""What a pinned result holds, and how a new run is compared with it.

A pin (``tests/pinned/NAME.json``) is the JSON of a reduced run of one analysis. It
must fail when a result changes and never because of round-off, so every leaf is
compared by what it is:

- keys, list lengths, verdicts, states, ids, counts, booleans and ``None``: exact;
- a float that is zero up to round-off (a residual, a finite-difference error, the
  norm of a matrix that should vanish) is pinned as a bound, never as a value: its
  path matches a row of :data:`ROUND_OFF` and its pinned value is within the row's
  bound, and the new value must be finite and within that bound too (a leaf of such a
  path pinned above the bound, a comparison that found two sides unequal, is a value);
- every other float to :data:`REL_TOL` relative;
- prose (a string with a space) with its numbers masked exactly; each number in it then
  to the precision it is printed with (one unit of its last digit, plus
  :data:`REL_TOL`: round-off moves a printed number by one unit at most, when it
  crosses a rounding boundary); a number printed without a point or exponent (a count,
  a seed) exactly; a string of one token (an id, a file name) exactly.

A float whose pinned magnitude is below :data:`TINY` is most likely round-off: it must
be classified, as a :data:`ROUND_OFF` row or as a stated constant (:data:`CONSTANTS`),
or the comparison fails and says so.

Running this file writes the reduced JSON of the analyses named on the command line
into a folder (``python tests/pins.py OUT rp-model ...``): the test runs it in
subprocesses, once as this machine computes and once as another CPU would.
"""

from __future__ import annotations

import json
import math
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PINS = Path(__file__).resolve().parent / "pinned"

#: the reduced runs that are pinned: small, and together they reach every claim kind
REDUCED = {
    "rp-model": {"samples": "20", "alpha": "pi/5"},
    "h-extrema": {"ratios": "50,23,1,0.01", "samples": "200", "seed": "3"},
    # relative to the checkout (the run's working directory), so the pin holds in any clone
    "collision-episodes": {"episodes": "analyses/exams/robotics2_2017_09_21/episodes/hover-hysteresis.yaml,"
                                       "analyses/exams/robotics2_2017_09_21/episodes/severe-ee-impact.yaml", "seed": "7"},
}

#: Relative tolerance of every float that is not round-off.  Why 1e-6: across CPUs the
#: last bits of a BLAS product, a libm call or a summation differ (1e-16 relative); a
#: symbolic or closed-form value keeps that, and the 6R simulations amplify it through
#: up to 2.6 s of contact dynamics to at most a few 1e-9 (measured with the other-CPU run
#: of test_pinned_json.py).  Any change of a law, a parameter, a threshold or a sample
#: moves a result by far more: one control period of a switch time is 1e-3 s, a gain's
#: last printed digit 1e-4 relative.
REL_TOL = 1e-6

#: Below this a pinned float is taken to be round-off unless classified otherwise.
TINY = 1e-8

#: (path pattern, bound, why): the floats that are zero up to round-off, pinned as a
#: bound.  A pattern is the leaf's path with ``*`` for any part of one key and ``[*]``
#: for any list item; a list item with an ``id`` (a check, a claim, a table) is named by
#: it.  Each bound sits between the value's round-off scale (measured on two CPUs) and
#: the tolerance of the check that guards it, so a bound exceeded is a real change.
ROUND_OFF = [
    ("$.checks[kernels-follow-the-method].evidence.kernels[*].deviation", 1e-9,
     "a numeric kernel against the declared law evaluated alike, relative; 1e-15, check "
     "tolerance 1e-9"),
    ("$.checks[pinocchio-*].evidence.worst_relative_residual.*", 1e-11,
     "symbolic model against Pinocchio, relative; round-off 1e-14, check tolerance 1e-9"),
    ("$.tables[pinocchio-residuals].rows[*].worst", 1e-11, "the same residuals, tabulated"),
    ("$.checks[energy-*].evidence.integral", 1e-10,
     "energy balance along an integrated motion, relative; 1e-12, check tolerance 1e-8"),
    ("$.checks[energy-*].evidence.pointwise", 1e-10, "the same balance, pointwise"),
    ("$.claims[*].evidence.comparison*.max_deviation", 1e-12,
     "numeric deviation of two equal expressions at sample points; 1e-15"),
    ("$.checks[closed-form-vs-scipy-*].evidence.max_position_error*", 3e-7,
     "closed-form maximiser against scipy's, which stops within its own xatol; 4e-9 to 3e-8, "
     "check tolerance 1e-6"),
    ("$.checks[dc2-zero-numeric].evidence.max_error", 3e-7,
     "the same kind of optimiser position error; 6e-9, check tolerance 1e-6"),
    ("$.checks[*].evidence.max_value_error_scipy", 1e-12,
     "h at the closed-form and at scipy's maximiser, relative; 1e-16"),
    ("$.checks[q2-min-numeric].evidence.max_error_*", 1e-12,
     "minimiser position error where the minimum is exact; 1e-16"),
    ("$.checks[q2-min-numeric].evidence.max_h_min", 1e-20, "h at its exact zero; 1e-29"),
    ("$.checks[H-vs-brute-force].evidence.*_relative_gap", 1e-12,
     "closed form against brute force, signed relative gap; 1e-16"),
    ("$.checks[eq8-pinocchio].evidence.max_relative_error", 1e-12,
     "eq. (8) against Pinocchio, relative; 1e-16"),
    ("$.checks[*].evidence.null_space_max", 1e-11,
     "J_p times a null-space acceleration, exactly zero in exact arithmetic; 1e-14, "
     "check tolerance 1e-9"),
    ("$.checks[*:null-space].evidence.max", 1e-11, "the same, the audit's own check"),
    ("$.data.episodes[*].audit.control.null_space_max", 1e-11, "the same, per episode"),
    ("$.claims[eq12-projector].evidence.max_null_space_accel_consistent", 1e-11, "the same"),
    ("$.claims[eq12-projector].evidence.norm_projector_with_6x6_Lambda", 1e-10,
     "norm of a projector that is the zero matrix; 1e-13 to 2e-12 across CPUs"),
    ("$.checks[*].evidence.inertia_kinetic_energy", 1e-12,
     "q' M q' / 2 against Pinocchio's kinetic energy, relative; 1e-16"),
    ("$.checks[*].evidence.*_fd", 1e-7,
     "central differences with h = 1e-6, relative: truncation h^2 and round-off eps/h, "
     "1e-10 to 5e-10 across CPUs"),
    ("$.checks[dynamics-energy-balance].evidence.max_imbalance_J", 1e-6,
     "work-energy imbalance of RK4 at 1 ms over 0.4 s, J; 9e-9 (energy change 8.5 J)"),
    ("$.checks[dynamics-energy-balance].evidence.relative_error", 1e-7,
     "the same imbalance, relative; 1e-9"),
    ("$.claims[jacobian-nonsingular].evidence.study_runs_near[*].min_sigma*", 0.01,
     "a study run's smallest singular value once it came within SINGULAR_SIGMA of a kinematic "
     "singularity: there Lambda and J^-1 amplify round-off by up to 1/sigma^2 (2e-5 relative "
     "at sigma 5e-5 across CPUs), so it is pinned as the bound that listed it"),
    ("$.data.robot.wrist_axes_distance_m", 1e-12,
     "distance between the wrist axes of a spherical wrist; 1e-16 m"),
    ("$.quantities[wrist_axes_distance].value", 1e-12, "the same distance"),
    ("$.claims[spherical-wrist].evidence.wrist_axes_distance_m", 1e-12, "the same distance"),
]

#: Keys of small floats that are stated, not computed (tolerances, step sizes): exact.
CONSTANTS = {"tolerance", "tolerance_m", "rtol", "atol", "dt_s"}


def _pattern(glob: str) -> re.Pattern:
    out = []
    for token in re.split(r"(\[\*\]|\*)", glob):
        if token == "[*]":
            out.append(r"\[[^\]]*\]")
        elif token == "*":
            out.append(r"[^.\[\]]*")
        else:
            out.append(re.escape(token))
    return re.compile("".join(out) + "$")


_ROUND_OFF = [(_pattern(p), bound, why) for p, bound, why in ROUND_OFF]


def round_off_bound(path: str) -> tuple[float, str] | None:
    """The bound and reason of a round-off leaf, or None.

    >>> round_off_bound("$.checks[kinematics-fd].evidence.jacobian_fd")[0]
    1e-07
    >>> round_off_bound("$.checks[kinematics-fd].evidence.samples") is None
    True
    """
    for pattern, bound, why in _ROUND_OFF:
        if pattern.match(path):
            return bound, why
    return None


def is_constant(path: str) -> bool:
    """Whether the leaf is a stated constant (a tolerance), compared exactly.

    >>> is_constant("$.checks[kinematics-fd].evidence.tolerance"), is_constant("$.x.max")
    (True, False)
    """
    return path.rpartition(".")[2] in CONSTANTS


#: a number in prose: not part of a name (q2, tool0, joint_5) nor of a longer number
NUMBER = re.compile(r"(?<![\w.])[-+]?(?:\d+\.\d+|\d+)(?:[eE][-+]?\d+)?(?![\w])")


def printed_unit(text: str) -> float:
    """One unit of the last digit a number is printed with (0 for an integer: exact).

    >>> printed_unit("1.25e-04"), printed_unit("0.786"), printed_unit("1666"), printed_unit("1e-09")
    (1e-06, 0.001, 0, 1e-09)
    """
    mantissa, _, exponent = text.lower().partition("e")
    if not exponent and "." not in mantissa:
        return 0
    decimals = len(mantissa.partition(".")[2])
    return 10.0 ** (int(exponent or 0) - decimals)


def _item_name(item, index: int) -> str:
    if isinstance(item, dict) and isinstance(item.get("id"), str):
        return item["id"]
    if isinstance(item, dict) and isinstance(item.get("key"), str):
        return item["key"]
    return str(index)


def _float_difference(path: str, old: float, new) -> str | None:
    if isinstance(new, bool) or not isinstance(new, (int, float)):
        return f"{path}: {old!r} -> {new!r}"
    rule = round_off_bound(path)
    if rule is not None and abs(old) <= rule[0]:  # pinned at round-off (else a real value)
        bound, why = rule
        if math.isfinite(new) and abs(new) <= bound:
            return None
        return f"{path}: {new!r} exceeds its round-off bound {bound:g} ({why})"
    if is_constant(path):
        return None if new == old else f"{path}: {old!r} -> {new!r} (a stated constant)"
    if old != 0 and abs(old) < TINY:
        return (f"{path}: pinned {old!r} is below {TINY:g}: declare it round-off (a ROUND_OFF "
                "row with its bound) or a stated constant (CONSTANTS) in tests/pins.py")
    if math.isclose(old, new, rel_tol=REL_TOL, abs_tol=0.0) or (math.isnan(old) and math.isnan(new)):
        return None
    return f"{path}: {old!r} -> {new!r} (beyond {REL_TOL:g} relative)"


def _text_difference(path: str, old: str, new: str) -> str | None:
    if old == new:
        return None
    if not any(c.isspace() for c in old):  # one token (an id, a file, a state): exact
        return f"{path}: {old!r} -> {new!r}"
    a, b = NUMBER.findall(old), NUMBER.findall(new)
    if NUMBER.sub("#", old) != NUMBER.sub("#", new) or len(a) != len(b):
        return f"{path}: {old!r} -> {new!r}"
    for x, y in zip(a, b):
        unit = printed_unit(x)
        if unit == 0:
            if x != y:
                return f"{path}: the count {x} is now {y} in {new!r}"
        elif abs(float(x) - float(y)) > unit + REL_TOL * abs(float(x)):
            return f"{path}: {x} -> {y}, beyond its printed precision, in {new!r}"
    return None


def differences(old, new, path: str = "$") -> list[str]:
    """Where ``new`` departs from the pin ``old``, one line each (empty: it holds).

    >>> differences({"a": [1.0, "x 2.50 y"]}, {"a": [1.0 + 1e-9, "x 2.51 y"]})
    []
    >>> differences({"a": [1.0, "x 2.50 y"]}, {"a": [1.001, "x 2.53 y"]})  # doctest: +NORMALIZE_WHITESPACE
    ['$.a[0]: 1.0 -> 1.001 (beyond 1e-06 relative)',
     "$.a[1]: 2.50 -> 2.53, beyond its printed precision, in 'x 2.53 y'"]
    """
    if isinstance(old, dict) and isinstance(new, dict):
        out = ([f"{path}: keys {sorted(set(old) ^ set(new))} added or removed"]
               if set(old) != set(new) else [])
        for k in old.keys() & new.keys():
            out += differences(old[k], new[k], f"{path}.{k}")
        return out
    if isinstance(old, list) and isinstance(new, list):
        if len(old) != len(new):
            return [f"{path}: {len(old)} items pinned, {len(new)} now"]
        out = []
        for i, (a, b) in enumerate(zip(old, new)):
            name_a, name_b = _item_name(a, i), _item_name(b, i)
            if name_a != name_b:
                out.append(f"{path}[{i}]: {name_a!r} pinned here, {name_b!r} now")
            out += differences(a, b, f"{path}[{name_a}]")
        return out
    if isinstance(old, float):
        d = _float_difference(path, old, new)
        return [d] if d else []
    if isinstance(old, str) and isinstance(new, str):
        d = _text_difference(path, old, new)
        return [d] if d else []
    if type(old) is type(new) and old == new:
        return []
    return [f"{path}: {old!r} -> {new!r}"]


def pinned(name: str) -> dict:
    """The pinned JSON of one analysis."""
    return json.loads((PINS / f"{name}.json").read_text())


def reduced_json(name: str) -> dict:
    """The JSON of this process's reduced run of one analysis (run from the checkout)."""
    from robocheck.analyses.core import registry
    from robocheck.reports.json_report import JsonExporter

    module = registry.load(name)
    params = registry.resolve_params(module, options=dict(REDUCED[name]))
    result = module.run(params, registry.RunContext())
    return json.loads(JsonExporter().render(result))


def write_pin(name: str, doc: dict) -> None:
    (PINS / f"{name}.json").write_text(json.dumps(doc, indent=1, sort_keys=True) + "\n")


if __name__ == "__main__":  # python tests/pins.py OUT NAME...: write OUT/NAME.json
    out = Path(sys.argv[1])
    for name in sys.argv[2:]:
        (out / f"{name}.json").write_text(json.dumps(reduced_json(name), sort_keys=True))
