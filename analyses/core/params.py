"""Parameter specifications, parsing and validation.

Every analysis declares its inputs as a tuple of :class:`ParamSpec`.  Values
come from three layers -- defaults, a YAML config file, ``-p key=value``
options -- and each layer overrides the one before.  Text from the command
line or a file is parsed by :func:`parse_number`, a small arithmetic reader
built on :mod:`ast` that accepts numbers, ``pi`` and ``+ - * / **`` only: no
``eval``, no ``sympify``.

Examples
--------
>>> specs = (real("m2", 1.0, "kg", "mass of link 2", gt=0),
...          real("d_c2", lambda p: p["m2"] / 2, "m", "CoM distance", default_text="m2/2"))
>>> p = resolve(specs, options={"m2": "3"})
>>> p["m2"], p["d_c2"]
(3.0, 1.5)
>>> resolve(specs, options={"m2": "-1"})
Traceback (most recent call last):
...
robocheck.analyses.core.errors.ParamError: parameter m2 (option -p): must be > 0, got -1
"""

from __future__ import annotations

import ast
import math
import operator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Mapping

from robocheck.analyses.core.errors import InputError, ParamError, UnknownNameError
from robocheck.analyses.core.result import Param

# ---------------------------------------------------------------------------
# safe arithmetic


_BINOPS = {
    ast.Add: operator.add,
    ast.Sub: operator.sub,
    ast.Mult: operator.mul,
    ast.Div: operator.truediv,
    ast.Pow: operator.pow,
}
_UNARY = {ast.UAdd: operator.pos, ast.USub: operator.neg}
_CONSTANTS = {"pi": math.pi, "e": math.e}
_MAX_TEXT = 200


def parse_number(text: str) -> float:
    """Read a real number from text: ``"0.5"``, ``"pi/6"``, ``"1e-3"``, ``"2*pi/3"``.

    Only numeric literals, ``pi``, ``e``, parentheses and ``+ - * / **`` are
    accepted; anything else raises ``ValueError``.  The text is never
    evaluated as Python.

    >>> parse_number("pi/4") == math.pi / 4
    True
    >>> parse_number("__import__('os')")
    Traceback (most recent call last):
    ...
    ValueError: not a number: "__import__('os')"
    """
    if not isinstance(text, str):
        raise ValueError(f"not a number: {shown(text)}")
    stripped = text.strip()
    if not stripped or len(stripped) > _MAX_TEXT:
        raise ValueError(f"not a number: {shown(text)}" if stripped else "empty value")
    try:
        tree = ast.parse(stripped, mode="eval")
    except SyntaxError:
        raise ValueError(f"not a number: {shown(text)}") from None
    try:
        value = _eval_node(tree.body)
    except (ArithmeticError, _Rejected):
        raise ValueError(f"not a number: {shown(text)}") from None
    if not math.isfinite(value):
        raise ValueError(f"not a finite number: {shown(text)}")
    return value


class _Rejected(Exception):
    pass


def _eval_node(node: ast.AST) -> float:
    if isinstance(node, ast.Constant) and type(node.value) in (int, float):
        return float(node.value)
    if isinstance(node, ast.Name) and node.id in _CONSTANTS:
        return _CONSTANTS[node.id]
    if isinstance(node, ast.UnaryOp) and type(node.op) in _UNARY:
        return _UNARY[type(node.op)](_eval_node(node.operand))
    if isinstance(node, ast.BinOp) and type(node.op) in _BINOPS:
        left, right = _eval_node(node.left), _eval_node(node.right)
        if isinstance(node.op, ast.Pow) and (abs(right) > 64 or abs(left) > 1e6):
            raise _Rejected  # keep hostile input from burning CPU
        return float(_BINOPS[type(node.op)](left, right))
    raise _Rejected


# ---------------------------------------------------------------------------
# specifications


@dataclass(frozen=True)
class ParamSpec:
    """How one parameter is named, defaulted, parsed and checked.

    ``default`` is a value or a callable taking the parameters resolved so
    far (specs are resolved in order), for defaults such as ``d_c2 = L2/2``.
    ``convert`` turns raw input (a string from the command line, or a YAML
    value) into the typed value, raising ``ValueError`` with a message that
    names the expected form.
    """

    name: str
    default: Any
    unit: str
    meaning: str
    convert: Callable[[Any], Any]
    kind: str = "real"
    default_text: str = ""
    #: human description of the allowed values, shown by ``robocheck list``
    allowed: str = ""

    def default_for(self, resolved: Mapping[str, Any]) -> Any:
        return self.default(resolved) if callable(self.default) else self.default

    def describe_default(self) -> str:
        if self.default_text:
            return self.default_text
        if hasattr(self.default, "text"):  # a default declared elsewhere (an exam pack)
            return self.default.text
        d = self.default
        if isinstance(d, tuple):
            return ",".join(_fmt(v) for v in d)
        return _fmt(d)


#: at most this many characters of a user's value are echoed in a message
ECHO_CHARS = 60


def shown(value: Any, limit: int = ECHO_CHARS) -> str:
    """``repr(value)``, cut to about ``limit`` characters with a count: an error
    message never echoes a 100 kB value.

    >>> shown("x" * 100)
    "'xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx'... (100 characters)"
    >>> shown(0.5)
    '0.5'
    """
    if isinstance(value, str) and len(value) > limit:
        return f"{value[:limit - 5]!r}... ({len(value)} characters)"
    text_ = repr(value)
    return text_ if len(text_) <= limit else f"{text_[:limit]}... ({len(text_)} characters)"


def _fmt(v: Any) -> str:
    if isinstance(v, float):
        return f"{v:g}"
    return str(v)


def _bounds_message(gt, ge, lt, le) -> str:
    parts = []
    if gt is not None:
        parts.append(f"> {_fmt(gt)}")
    if ge is not None:
        parts.append(f">= {_fmt(ge)}")
    if lt is not None:
        parts.append(f"< {_fmt(lt)}")
    if le is not None:
        parts.append(f"<= {_fmt(le)}")
    return " and ".join(parts)


def check_bounds(x: float, gt=None, ge=None, lt=None, le=None) -> float:
    """``x`` if it meets every given bound, else ``ValueError`` saying which.

    >>> check_bounds(2.0, gt=0, le=1)
    Traceback (most recent call last):
    ...
    ValueError: must be > 0 and <= 1, got 2
    """
    ok = ((gt is None or x > gt) and (ge is None or x >= ge)
          and (lt is None or x < lt) and (le is None or x <= le))
    if not ok:
        raise ValueError(f"must be {_bounds_message(gt, ge, lt, le)}, got {_fmt(x)}")
    return x


def to_real(raw: Any) -> float:
    """Convert a raw value (YAML number or text) to a finite float."""
    if isinstance(raw, bool):
        raise ValueError(f"expected a number, got {shown(raw)}")
    if isinstance(raw, (int, float)):
        x = float(raw)
        if not math.isfinite(x):
            raise ValueError(f"expected a finite number, got {shown(raw)}")
        return x
    if isinstance(raw, str):
        if not raw.strip():
            raise ValueError("expected a number, got an empty value")
        try:
            return parse_number(raw)
        except ValueError:
            raise ValueError(f"expected a number (e.g. 0.5, pi/6), got {shown(raw)}") from None
    raise ValueError(f"expected a number, got {type(raw).__name__}")


def real(name, default, unit, meaning, *, gt=None, ge=None, lt=None, le=None,
         default_text="") -> ParamSpec:
    """A real parameter with optional bounds (``gt``, ``ge``, ``lt``, ``le``)."""

    def convert(raw):
        return check_bounds(to_real(raw), gt, ge, lt, le)

    return ParamSpec(name, default, unit, meaning, convert, "real", default_text,
                     _bounds_message(gt, ge, lt, le) or "any real")


def integer(name, default, unit, meaning, *, ge=None, le=None) -> ParamSpec:
    """An integer parameter with optional inclusive bounds."""

    def convert(raw):
        if isinstance(raw, bool):
            raise ValueError(f"expected an integer, got {shown(raw)}")
        if isinstance(raw, int):
            x = raw
        elif (isinstance(raw, str) and raw.strip().lstrip("+-").isascii()
              and raw.strip().lstrip("+-").isdigit() and len(raw) < 20):
            x = int(raw.strip())
        else:
            raise ValueError(f"expected an integer, got {shown(raw)}")
        check_bounds(x, None, ge, None, le)
        return x

    return ParamSpec(name, default, unit, meaning, convert, "integer", "",
                     _bounds_message(None, ge, None, le) or "any integer")


def choice(name, default, meaning, options) -> ParamSpec:
    """One of a closed set of strings."""
    options = tuple(options)

    def convert(raw):
        if not isinstance(raw, str) or raw not in options:
            raise ValueError(f"expected one of {', '.join(options)}, got {shown(raw)}")
        return raw

    return ParamSpec(name, default, "", meaning, convert, "choice", "", " | ".join(options))


def boolean(name, default, meaning) -> ParamSpec:
    """true/false (also yes/no, on/off, 1/0)."""

    def convert(raw):
        if isinstance(raw, bool):
            return raw
        text = str(raw).strip().lower()
        if text in ("true", "yes", "on", "1"):
            return True
        if text in ("false", "no", "off", "0"):
            return False
        raise ValueError(f"expected true or false, got {shown(raw)}")

    return ParamSpec(name, default, "", meaning, convert, "boolean", "", "true | false")


def real_list(name, default, unit, meaning, *, gt=None, ge=None, lt=None, le=None,
              allow_range=True, max_count=100_000, distinct=False) -> ParamSpec:
    """A non-empty list of reals: ``"50,20,10"`` or a YAML list.

    With ``allow_range``, ``"start:stop:count"`` gives ``count`` evenly spaced
    values and ``"start:stop:count:log"`` logarithmically spaced ones.  With
    ``distinct``, a value given twice is refused (a study of the same value twice
    is a typing slip, and its rows would repeat).

    >>> spec = real_list("ratios", (1.0,), "", "", distinct=True)
    >>> spec.convert("1,2")
    (1.0, 2.0)
    >>> spec.convert("1,2,1")
    Traceback (most recent call last):
    ...
    ValueError: each value once: 1 is given twice
    """

    def convert(raw):
        if isinstance(raw, (int, float, str)) and not isinstance(raw, bool):
            text = str(raw).strip()
            if not text:
                raise ValueError("expected at least one value, got an empty list")
            if allow_range and ":" in text:
                values = _parse_range(text, max_count)
            else:
                items = [t for t in text.split(",")]
                if any(not t.strip() for t in items):
                    raise ValueError(f"expected a comma-separated list of numbers, got {shown(raw)}")
                values = [to_real(t) for t in items]
        elif isinstance(raw, (list, tuple)):
            values = [to_real(v) for v in raw]
        else:
            raise ValueError(f"expected a list of numbers, got {type(raw).__name__}")
        if not values:
            raise ValueError("expected at least one value, got an empty list")
        if len(values) > max_count:
            raise ValueError(f"at most {max_count} values, got {len(values)}")
        for v in values:
            check_bounds(v, gt, ge, lt, le)
        if distinct and len(set(values)) < len(values):
            twice = next(v for i, v in enumerate(values) if v in values[:i])
            raise ValueError(f"each value once: {twice:g} is given twice")
        return tuple(values)

    forms = "list a,b,c" + (" or start:stop:count[:log]" if allow_range else "")
    bounds = _bounds_message(gt, ge, lt, le)
    return ParamSpec(name, tuple(default), unit, meaning, convert, "real list", "",
                     forms + (f"; each {bounds}" if bounds else ""))


def _parse_range(text: str, max_count: int) -> list[float]:
    parts = text.split(":")
    if len(parts) not in (3, 4) or (len(parts) == 4 and parts[3].strip() not in ("log", "lin")):
        raise ValueError(f"expected start:stop:count or start:stop:count:log, got {shown(text)}")
    start, stop = to_real(parts[0]), to_real(parts[1])
    count_text = parts[2].strip()
    # ASCII digits only, as everywhere (str.isdigit also takes '٣' and '³')
    if not (count_text.isascii() and count_text.isdigit()) or not (1 <= int(count_text) <= max_count):
        raise ValueError(f"range count must be a whole number from 1 to {max_count}, got {shown(parts[2])}")
    count = int(count_text)
    log = len(parts) == 4 and parts[3].strip() == "log"
    if log and (start <= 0 or stop <= 0):
        raise ValueError(f"a log range needs positive ends, got {shown(text)}")
    if count == 1:
        return [start]
    if log:
        a, b = math.log10(start), math.log10(stop)
        return [10 ** (a + (b - a) * i / (count - 1)) for i in range(count)]
    return [start + (stop - start) * i / (count - 1) for i in range(count)]


def path_list(name, default, meaning, *, suffixes=(".yaml", ".yml"),
              max_count: int = 100) -> ParamSpec:
    """A non-empty list of at most ``max_count`` existing files, comma-separated."""

    def convert(raw):
        if isinstance(raw, str):
            items = [t.strip() for t in raw.split(",")]
        elif isinstance(raw, (list, tuple)) and all(isinstance(t, str) for t in raw):
            items = [t.strip() for t in raw]
        else:
            raise ValueError(f"expected comma-separated file paths, got {shown(raw)}")
        if not items or any(not t for t in items):
            raise ValueError(f"expected comma-separated file paths, got {shown(raw)}")
        if len(items) > max_count:
            raise ValueError(f"at most {max_count} files, got {len(items)}")
        paths = []
        for t in items:
            p = Path(t)
            if suffixes and p.suffix.lower() not in suffixes:
                raise ValueError(f"{t}: expected a {' or '.join(suffixes)} file")
            if not p.is_file():
                raise ValueError(f"{t}: no such file")
            paths.append(str(p))
        return tuple(paths)

    return ParamSpec(name, tuple(default), "", meaning, convert, "file list",
                     "built-in" if not default else "", f"comma-separated, at most {max_count} files")


def text(name, default, meaning, *, max_len=200) -> ParamSpec:
    """A short free-text value (kept as data, never evaluated)."""

    def convert(raw):
        if not isinstance(raw, str) or len(raw) > max_len:
            raise ValueError(f"expected text of at most {max_len} characters")
        return raw

    return ParamSpec(name, default, "", meaning, convert, "text", "", "text")


# ---------------------------------------------------------------------------
# resolution


@dataclass
class Params(Mapping[str, Any]):
    """Resolved, validated parameter values with their provenance.

    Behaves as a read-only mapping from name to value; :meth:`records`
    gives the :class:`~analyses.result.Param` list a Result carries.
    """

    specs: tuple[ParamSpec, ...]
    values: dict[str, Any]
    sources: dict[str, str] = field(default_factory=dict)

    def __getitem__(self, key: str) -> Any:
        return self.values[key]

    def __iter__(self):
        return iter(self.values)

    def __len__(self) -> int:
        return len(self.values)

    def records(self) -> list[Param]:
        return [Param(s.name, self.values[s.name], s.unit, s.meaning,
                      self.sources.get(s.name, "default")) for s in self.specs]


def resolve(specs, config: Mapping[str, Any] | None = None,
            options: Mapping[str, Any] | None = None,
            *, config_where: Mapping[str, str] | None = None,
            validate: Callable[[Mapping[str, Any]], None] | None = None) -> Params:
    """Resolve defaults, then ``config`` (YAML values), then ``options`` (text).

    ``config_where`` maps a parameter name to ``"file:line"`` for messages.
    ``validate`` checks relations between parameters (raising ParamError).
    Unknown names raise :class:`UnknownNameError` listing the valid ones.
    """
    specs = tuple(specs)
    by_name = {s.name: s for s in specs}
    config = dict(config or {})
    options = dict(options or {})
    config_where = dict(config_where or {})
    for layer, where in ((config, "config"), (options, "option -p")):
        for key in layer:
            if key not in by_name:
                loc = config_where.get(key, where)
                raise UnknownNameError("parameter", str(key), by_name, where=loc)
    values: dict[str, Any] = {}
    sources: dict[str, str] = {}
    for spec in specs:
        if spec.name in options:
            raw, src, where = options[spec.name], "option", "option -p"
        elif spec.name in config:
            raw, src, where = config[spec.name], "config", config_where.get(spec.name, "config")
        else:
            values[spec.name] = spec.default_for(values)
            sources[spec.name] = "default"
            if getattr(spec.default, "checked", False):  # declared outside the code: bounded too
                try:
                    values[spec.name] = spec.convert(values[spec.name])
                except ValueError as exc:
                    raise ParamError(f"{spec.name} ({spec.default.where})", str(exc)) from None
            continue
        try:
            values[spec.name] = spec.convert(raw)
        except ValueError as exc:
            raise ParamError(f"{spec.name} ({where})", str(exc)) from None
        sources[spec.name] = src
    params = Params(specs, values, sources)
    if validate is not None:
        validate(params)
    return params


def parse_assignments(items) -> dict[str, str]:
    """Split ``["m2=1", "L2=0.5"]`` into a dict; repeated keys: last wins."""
    out: dict[str, str] = {}
    for item in items:
        key, sep, value = item.partition("=")
        key = key.strip()
        if not sep or not key:
            raise InputError(f"option -p: expected key=value, got {shown(item)}")
        out[key] = value
    return out


def read_yaml(path: str | Path, kind: str, where: str | None = None):
    """Read a YAML file safely: ``(data, root node)``.

    ``kind`` names the file in messages ("config file", "episode file");
    ``where`` is how to show the path (default: as given).  Every problem --
    missing, a folder or a device rather than a regular file, unreadable, not
    UTF-8, over 1 MB, malformed, nested too deep, aliases that expand too far,
    a key given twice -- raises :class:`InputError` with one line naming the
    file (and line).  Only the safe loader is used: no Python tags, no code.
    The bounds are in :mod:`analyses.core.yamlsafe`.
    """
    from robocheck.analyses.core.yamlsafe import load

    return load(path, kind, where)


def load_config(path: str | Path) -> tuple[dict[str, Any], dict[str, str]]:
    """Read a YAML mapping of parameter values.

    Returns the mapping and, for each key, ``"file:line"`` for messages.
    Raises :class:`InputError` naming the file (and line) on any problem.
    """
    import yaml

    data, node = read_yaml(path, "config file")
    if data is None:
        return {}, {}
    if not isinstance(data, dict) or not isinstance(node, yaml.MappingNode):
        raise InputError(f"{path}:1: expected a mapping of parameter names to values")
    where: dict[str, str] = {}
    for key_node, _ in node.value:
        where[str(key_node.value)] = f"{path}:{key_node.start_mark.line + 1}"
    for key in data:
        if not isinstance(key, str):
            raise InputError(f"{path}: parameter names must be text, got {shown(key)}")
    return data, where
