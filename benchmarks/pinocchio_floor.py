"""The Pinocchio floor of a simulation run: its own Pinocchio calls, counted and replayed.

A simulator's step can be no cheaper than the Pinocchio calls it makes; the speed table
divides each row by that floor, measured at the same moment of a shared machine's load
(issue 22).  The floor is not a list written here of what the step is believed to call:
:func:`count` runs the simulation once with every function of the ``pinocchio`` module
wrapped, and keeps, for each function called inside the lockstep's periods
(``_Lockstep.run``, so not the setup or the audits after the run), how many times it was
called and a sample of its arguments (arrays copied, their memory layout kept).
:func:`replay` calls those samples again in a tight loop, so a changed step (a call
added, dropped or replaced) changes its floor with it.

Examples
--------
>>> calls = count(lambda: simulate(plant, episode))       # doctest: +SKIP
>>> replay(calls) / (1 * calls.steps)                     # us per episode-step  # doctest: +SKIP
"""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from robocheck.analyses.arm6r import simulator

SAMPLE_EVERY = 37  # keep the arguments of one call in this many (a spread over the run)
REPLAYS = 3000  # calls of each function per replay (its samples cycled)


@dataclass
class Calls:
    """What :func:`count` saw: per function name, the number of calls and sampled
    ``(args, kwargs)``; ``steps`` the periods run."""

    counts: dict = field(default_factory=dict)
    samples: dict = field(default_factory=dict)
    steps: int = 0

    def per_step(self) -> dict:
        """Calls per period of each function."""
        return {name: n / max(self.steps, 1) for name, n in sorted(self.counts.items())}


def _copied(x):
    return np.copy(x, order="K") if isinstance(x, np.ndarray) else x


def _functions() -> dict:
    """Every Boost.Python function of the ``pinocchio`` module, by name."""
    return {name: obj for name in dir(pin)
            if type(obj := getattr(pin, name)).__name__ == "function"
            and type(obj).__module__ == "Boost.Python"}


def count(run) -> Calls:
    """Run ``run()`` with Pinocchio's functions counted inside the lockstep's periods."""
    calls, inside = Calls(), [False]
    real = _functions()

    def wrapped(name, fn):
        def call(*args, **kwargs):
            if inside[0]:
                n = calls.counts.get(name, 0)
                calls.counts[name] = n + 1
                if n % SAMPLE_EVERY == 0:
                    calls.samples.setdefault(name, []).append(
                        (fn, tuple(_copied(a) for a in args),
                         {k: _copied(v) for k, v in kwargs.items()}))
            return fn(*args, **kwargs)
        return call

    real_run = simulator._Lockstep.run

    def counted_run(self, times):
        inside[0] = True
        try:
            return real_run(self, times)
        finally:
            inside[0] = False
            calls.steps += len(times)

    wrappers = {name: wrapped(name, fn) for name, fn in real.items()}
    by_id = {id(fn): wrappers[name] for name, fn in real.items()}
    # the module and robocheck's own module-level aliases of its functions (``_fk = pin.x``)
    patched = [(pin, name, fn, wrappers[name]) for name, fn in real.items()]
    for mod_name, mod in list(sys.modules.items()):
        if mod_name.startswith("robocheck.") and mod is not None:
            patched += [(mod, key, value, by_id[id(value)]) for key, value in vars(mod).items()
                        if id(value) in by_id and value is real.get(getattr(value, "__name__", ""))]
    for owner, key, _, new in patched:
        setattr(owner, key, new)
    simulator._Lockstep.run = counted_run
    try:
        run()
    finally:
        for owner, key, old, _ in patched:
            setattr(owner, key, old)
        simulator._Lockstep.run = real_run
    return calls


def replay(calls: Calls) -> float:
    """The wall time [us] of every call :func:`count` counted: each function's sampled
    calls replayed ``REPLAYS`` times in a loop, its mean time per call times its count."""
    total = 0.0
    idle = [(id, (0,), {})] * REPLAYS  # the loop's own cost per call, taken off
    t0 = time.perf_counter()
    for fn, args, kwargs in idle:
        fn(*args, **kwargs)
    loop = (time.perf_counter() - t0) / REPLAYS
    for name, n in calls.counts.items():
        samples = calls.samples[name]
        todo = [samples[i % len(samples)] for i in range(REPLAYS)]
        t0 = time.perf_counter()
        for fn, args, kwargs in todo:
            fn(*args, **kwargs)
        total += n * max((time.perf_counter() - t0) / REPLAYS - loop, 0.0)
    return 1e6 * total
