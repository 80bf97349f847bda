"""The JSON of a reduced run of each analysis, held to its pin, here and as another CPU computes.

The pins (``tests/pinned/``) were first written by the code before the science moved
into the library layout (issue 8), so they hold it to that behaviour. How a run is
compared with its pin, and why each tolerance, is in ``tests/pins.py``: verdicts,
states, counts, ids and prose exactly; floats that are zero up to round-off as a bound;
every other float to one relative tolerance; numbers in prose to their printed digits.

**Portable.** The pins must hold on any x86-64 machine, so each reduced run is made
twice, in two subprocesses side by side: once as this machine computes, once as
another CPU would. What can differ between x86 CPUs, and how the second run differs:

- OpenBLAS (NumPy's and SciPy's bundled builds) picks its kernels at run time from the
  CPU (Haswell, SkylakeX, Zen, ...), and with them the order of a dot product's sums
  and the use of FMA: ``OPENBLAS_CORETYPE`` is set to another core type this CPU can
  run (Sandybridge: AVX without FMA, or Nehalem: SSE only), and ``OPENBLAS_NUM_THREADS``
  to another count (a threaded product splits its sums differently).
- glibc's libm picks FMA and AVX2 variants of exp, log, pow, sin, cos, tan and atan at
  load time; their results differ in the last bit for some arguments:
  ``GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2,-FMA,-AVX512F`` turns them off.
- NumPy dispatches its own SIMD loops (X86_V3/V4: AVX2, AVX512) at import, and its
  AVX512 exp, log, sin and cos are not libm's: ``NPY_DISABLE_CPU_FEATURES`` turns off
  every dispatched target, down to NumPy's baseline.
- Pinocchio (Eigen) and sympy do not dispatch at run time: Eigen is compiled for the
  wheel's baseline x86-64 and gives the same bits on every x86 CPU; sympy's exact
  arithmetic has no round-off, and its floats are mpmath's, computed in software.

``ROBOCHECK_WRITE_PINS=1 pytest tests/test_pinned_json.py`` rewrites the pins from this
machine's run; a change that alters a value on purpose does so and says in its commit
message which fields changed and why.
"""

from __future__ import annotations

import copy
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

import pins

HERE = Path(__file__).resolve().parent


def _openblas_core() -> tuple[str, int]:
    """This process's OpenBLAS core type and thread count (threadpoolctl)."""
    import numpy  # noqa: F401  (loads OpenBLAS)
    from threadpoolctl import threadpool_info

    blas = [i for i in threadpool_info() if i["internal_api"] == "openblas"]
    assert blas, "NumPy is not linked to OpenBLAS here: the other-CPU run would change nothing"
    return blas[0].get("architecture") or "", blas[0]["num_threads"]


def other_cpu_env() -> dict[str, str]:
    """The environment of a run that computes as another x86-64 CPU would (see above)."""
    from numpy._core._multiarray_umath import __cpu_dispatch__, __cpu_features__

    core, threads = _openblas_core()
    flags = Path("/proc/cpuinfo").read_text().split("flags", 1)[-1].split("\n", 1)[0].split()
    other = "Sandybridge" if "avx" in flags and core != "Sandybridge" else "Nehalem"
    dispatched = [f for f in __cpu_dispatch__ if __cpu_features__.get(f)]
    tunables = [t for t in [os.environ.get("GLIBC_TUNABLES", ""),
                            "glibc.cpu.hwcaps=-AVX2,-FMA,-AVX512F"] if t]
    return {**os.environ, "OPENBLAS_CORETYPE": other,
            "OPENBLAS_NUM_THREADS": "1" if threads > 1 else "2",
            "GLIBC_TUNABLES": ":".join(tunables),
            "NPY_DISABLE_CPU_FEATURES": " ".join(dispatched)}


def _start(out: Path, env: dict) -> subprocess.Popen:
    out.mkdir()
    return subprocess.Popen([sys.executable, str(HERE / "pins.py"), str(out), *sorted(pins.REDUCED)],
                            cwd=pins.ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            text=True)


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """{"this CPU": {name: json}, "another CPU": {name: json}}, the two made side by side."""
    tmp = tmp_path_factory.mktemp("pins")
    started = {"this CPU": _start(tmp / "here", dict(os.environ)),
               "another CPU": _start(tmp / "other", other_cpu_env())}
    out = {}
    for label, proc in started.items():
        log, _ = proc.communicate(timeout=600)
        assert proc.returncode == 0, f"the reduced runs ({label}) failed:\n{log[-3000:]}"
        folder = Path(proc.args[2])
        out[label] = {n: json.loads((folder / f"{n}.json").read_text()) for n in pins.REDUCED}
    if os.environ.get("ROBOCHECK_WRITE_PINS") == "1":
        for name, doc in out["this CPU"].items():
            pins.write_pin(name, doc)
    return out


@pytest.mark.parametrize("cpu", ["this CPU", "another CPU"])
@pytest.mark.parametrize("name", sorted(pins.REDUCED))
def test_json_is_pinned(name, cpu, runs):
    diffs = pins.differences(pins.pinned(name), runs[cpu][name])
    assert not diffs, (f"{len(diffs)} fields of {name} ({cpu}) moved from the pin:\n"
                       + "\n".join(diffs[:40]))


def test_the_other_cpu_run_does_compute_differently(runs):
    # else the portability test above proves nothing: some float must move in its last bits
    here, there = runs["this CPU"], runs["another CPU"]
    moved = [n for n in pins.REDUCED if json.dumps(here[n]) != json.dumps(there[n])]
    assert moved, "the run under another OpenBLAS core, libm and NumPy dispatch gave the same bits"


def test_the_other_cpu_env_names_another_core():
    env = other_cpu_env()
    core, threads = _openblas_core()
    assert env["OPENBLAS_CORETYPE"] != core and env["OPENBLAS_NUM_THREADS"] != str(threads)
    assert "-FMA" in env["GLIBC_TUNABLES"]


# -- the comparison fails on what matters and holds through round-off --------------------


def _leaves(doc, path="$"):
    """(path, container, key) of every leaf, paths named as pins.differences names them."""
    items = doc.items() if isinstance(doc, dict) else enumerate(doc)
    for k, v in items:
        p = f"{path}.{k}" if isinstance(doc, dict) else f"{path}[{pins._item_name(v, k)}]"
        if isinstance(v, (dict, list)):
            yield from _leaves(v, p)
        else:
            yield p, doc, k


def _find(doc, test):
    return next((p, c, k) for p, c, k in _leaves(doc) if test(p, c[k]))


def _edited(name, test, change):
    doc = copy.deepcopy(pins.pinned(name))
    path, container, key = _find(doc, test)
    container[key] = change(container[key])
    return path, pins.differences(pins.pinned(name), doc)


_DECIMAL = re.compile(r"(?<![\w.])\d+\.\d{2,}(?![\w.])")


def _five_up(m):  # five units of the last printed digit more: beyond the printed precision
    return f"{float(m.group(0)) + 5 * pins.printed_unit(m.group(0)):.{len(m.group(0).partition('.')[2])}f}"


def _value_float(p, v):
    return (isinstance(v, float) and abs(v) > 1e-3 and pins.round_off_bound(p) is None
            and not pins.is_constant(p))


@pytest.mark.parametrize("what, name, test, change", [
    ("a claim's verdict", "collision-episodes",
     lambda p, v: p.endswith("].verdict") and v == "holds", lambda v: "does not hold"),
    ("a state sequence", "collision-episodes",
     lambda p, v: p.endswith(".states") and v == "A B A", lambda v: "A B C"),
    ("a count", "collision-episodes",
     lambda p, v: p.endswith("null_space_samples") and isinstance(v, int) and v > 0, lambda v: v + 1),
    ("a check's outcome", "rp-model", lambda p, v: p.endswith("].passed") and v is True,
     lambda v: False),
    ("a value beyond its tolerance", "h-extrema", _value_float, lambda v: v * (1 + 10 * pins.REL_TOL)),
    ("a round-off residual beyond its bound", "collision-episodes",
     lambda p, v: p.endswith("jacobian_fd"), lambda v: 10 * pins.round_off_bound("$.checks[x].evidence.jacobian_fd")[0]),
    ("a number in prose beyond its printed digits", "collision-episodes",
     lambda p, v: isinstance(v, str) and _DECIMAL.search(v), lambda v: _DECIMAL.sub(_five_up, v, 1)),
    ("a count in prose", "collision-episodes",
     lambda p, v: isinstance(v, str) and "1000 Hz" in v, lambda v: v.replace("1000 Hz", "1001 Hz")),
    ("a number in an id", "h-extrema", lambda p, v: p.endswith(".id") and "0.01" in v,
     lambda v: v.replace("0.01", "0.02")),
    ("a word of prose", "rp-model", lambda p, v: isinstance(v, str) and " holds" in v,
     lambda v: v.replace(" holds", " fails", 1)),
])
def test_a_real_change_fails_the_pin(what, name, test, change):
    path, diffs = _edited(name, test, change)
    assert any(path in d for d in diffs), f"{what} at {path} went unseen: {diffs}"


def test_round_off_passes_the_pin():
    # every float nudged by 1e-9 relative, every round-off leaf 20 times larger (within its
    # bound), every printed decimal number's last digit moved by one: nothing must fail
    for name in sorted(pins.REDUCED):
        doc = copy.deepcopy(pins.pinned(name))
        touched = 0
        for path, container, key in list(_leaves(doc)):
            v = container[key]
            if isinstance(v, float) and not pins.is_constant(path):
                bound = pins.round_off_bound(path)
                container[key] = (min(20 * v, bound[0]) if bound and abs(v) <= bound[0]
                                  else v * (1 + 1e-9))
                touched += 1
            elif isinstance(v, str) and " " in v:
                container[key] = pins.NUMBER.sub(_last_digit_up, v)
        assert touched > 10
        assert pins.differences(pins.pinned(name), doc) == [], name


def _last_digit_up(m):
    text = m.group(0)
    mantissa, e, exponent = text.partition("e") if "e" in text else text.partition("E")
    if "." not in mantissa or not mantissa[-1].isdigit() or mantissa[-1] == "9":
        return text
    return mantissa[:-1] + str(int(mantissa[-1]) + 1) + e + exponent


def test_an_unclassified_tiny_float_is_refused():
    d = pins.differences({"x": {"residual": 3e-15}}, {"x": {"residual": 3e-15}})
    assert d and "declare it round-off" in d[0]
    assert pins.differences({"x": {"tolerance": 1e-9}}, {"x": {"tolerance": 1e-9}}) == []
    assert pins.differences({"x": {"tolerance": 1e-9}}, {"x": {"tolerance": 1e-8}})


def test_the_comparison_s_own_examples():
    import doctest

    failed, tried = doctest.testmod(pins)
    assert tried >= 5 and failed == 0
