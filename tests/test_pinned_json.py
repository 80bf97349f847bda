"""The JSON of a reduced run of each analysis, pinned before the structure change (issue 8).

The pins were written by the code *before* the science moved into the
library layout, so they hold the refactored code to the old behaviour: text,
structure and verdicts exactly, numbers to rounding (1e-9 relative).  A
change that alters a value on purpose rewrites its pin with
``ROBOCHECK_WRITE_PINS=1 pytest tests/test_pinned_json.py`` and says which
fields changed and why in its commit message.
"""

import json
import math
import os
from pathlib import Path

import pytest

from robocheck.analyses.core import registry
from robocheck.reports.json_report import JsonExporter

PINS = Path(__file__).resolve().parent / "pinned"

REDUCED = {
    "rp-model": {"samples": "20", "alpha": "pi/5"},
    "h-extrema": {"ratios": "50,23,1,0.01", "samples": "200", "seed": "3"},
    # relative to the checkout (the test runs there), so the pin holds in any clone
    "collision-episodes": {"episodes": "examples/episodes/hover-hysteresis.yaml,"
                                       "examples/episodes/severe-ee-impact.yaml", "seed": "7"},
}
ROOT = Path(__file__).resolve().parents[1]


def reduced_json(name: str) -> dict:
    module = registry.load(name)
    params = registry.resolve_params(module, options=dict(REDUCED[name]))
    result = module.run(params, registry.RunContext())
    return json.loads(JsonExporter().render(result))


def differences(old, new, path="$"):
    """Where ``new`` departs from ``old``: exact for all but floats (rel 1e-9, abs 1e-12)."""
    if isinstance(old, dict) and isinstance(new, dict):
        out = [f"{path}: keys {sorted(set(old) ^ set(new))} added or removed"] if set(old) != set(new) else []
        for k in old.keys() & new.keys():
            out += differences(old[k], new[k], f"{path}.{k}")
        return out
    if isinstance(old, list) and isinstance(new, list):
        if len(old) != len(new):
            return [f"{path}: {len(old)} items pinned, {len(new)} now"]
        return [d for i, (a, b) in enumerate(zip(old, new)) for d in differences(a, b, f"{path}[{i}]")]
    if isinstance(old, float) and isinstance(new, (int, float)) and not isinstance(new, bool):
        return [] if math.isclose(old, new, rel_tol=1e-9, abs_tol=1e-12) else [f"{path}: {old!r} -> {new!r}"]
    return [] if old == new and type(old) is type(new) else [f"{path}: {old!r} -> {new!r}"]


def test_differences_sees_a_change():
    assert differences({"a": [1.0, "x"]}, {"a": [1.0 + 1e-12, "x"]}) == []
    assert differences({"a": [1.0, "x"]}, {"a": [1.001, "x"]}) == ["$.a[0]: 1.0 -> 1.001"]
    assert differences({"a": 1}, {"a": 1, "b": 2}) == ["$: keys ['b'] added or removed"]


@pytest.mark.parametrize("name", sorted(REDUCED))
def test_json_is_pinned(name, monkeypatch):
    monkeypatch.chdir(ROOT)
    got = reduced_json(name)
    pin = PINS / f"{name}.json"
    if os.environ.get("ROBOCHECK_WRITE_PINS") == "1":
        pin.write_text(json.dumps(got, indent=1, sort_keys=True) + "\n")
    pinned = json.loads(pin.read_text())
    diffs = differences(pinned, got)
    assert not diffs, f"{len(diffs)} fields of {name} moved from the pin:\n" + "\n".join(diffs[:40])
