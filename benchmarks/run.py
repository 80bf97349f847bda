"""Print robocheck's speed table: ``make bench``.

Every ``benchmarks/bench_*.py`` module defines ``BENCHMARKS``, a list of
``(label, target_seconds_or_None, fn)``; ``fn()`` does the work once and may
return a dict of extra figures (e.g. ``{"steps/s": 31000}``) to print.  Each
case is timed as the best of a few repeats (wall clock), because on shared
machines the minimum is the most repeatable figure.  A missed target is
printed as "not met" and does not change the exit status: a loaded machine
must not fail the run.
"""

from __future__ import annotations

import importlib.util
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPEATS = 3


def _load(path: Path):
    spec = importlib.util.spec_from_file_location(path.stem, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def main(argv: list[str]) -> int:
    sys.path.insert(0, str(HERE))  # (the benchmarks' shared modules, e.g. pinocchio_floor)
    only = argv[1:]  # optional substrings selecting cases
    rows = []
    for path in sorted(HERE.glob("bench_*.py")):
        module = _load(path)
        repeats = getattr(module, "REPEATS", REPEATS)  # (a module that repeats inside says 1)
        for label, target, fn in module.BENCHMARKS:
            if only and not any(o in label for o in only):
                continue
            best, extra = float("inf"), {}
            for _ in range(repeats):
                t0 = time.perf_counter()
                out = fn() or {}
                elapsed = time.perf_counter() - t0
                if elapsed < best:  # the notes of the best repeat, like its time
                    best, extra = elapsed, out
            # a missed target on a loaded machine is reported, never a failed run (issue 14)
            ok = "" if target is None else ("met" if best <= target else "not met")
            # a target on another figure (us per episode-step, a ratio) is a note "target ...":
            # "met" / "not met", counted like a time target
            noted = [v for k, v in extra.items() if k.startswith("target") and v in ("met", "not met")]
            if noted and not ok:
                ok = "not met" if "not met" in noted else "met"
            rows.append((label, best, target, ok, extra))
            print(f"  measured {label}: {best:.3f} s", file=sys.stderr)
    width = max([len(r[0]) for r in rows] + [9])
    print(f"{'benchmark':<{width}}  {'best [s]':>9}  {'target [s]':>10}  {'target':>7}  notes")
    for label, best, target, ok, extra in rows:
        tgt = "-" if target is None else f"{target:.2f}"
        notes = ", ".join(f"{k} {v:.4g}" if isinstance(v, float) else f"{k} {v}"
                          for k, v in extra.items())
        print(f"{label:<{width}}  {best:>9.3f}  {tgt:>10}  {ok:>7}  {notes}")
    missed = sum(r[3] == "not met" for r in rows)
    print(f"{missed} of {sum(bool(r[3]) for r in rows)} targets not met" if missed
          else "every target met")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
