"""The Pinocchio floor of a simulation run: its own Pinocchio calls, counted and replayed.

A simulator's step can be no cheaper than the Pinocchio calls it makes; the speed table
divides each row by that floor, measured at the same moment of a shared machine's load
(issue 22).  The floor is not a list written here of what the step is believed to call:
:func:`count` runs the simulation once with every function of the ``pinocchio`` module
wrapped (and robocheck's module-level aliases of them), and keeps, for the calls made
inside the lockstep's periods (``_Lockstep.run``: not the setup, not the audits after the
run), how many of each function there were, and every call of one period in
``SAMPLE_EVERY``, in order, with its arguments (arrays copied, their memory layout kept).
:func:`replay` calls those sampled periods again, in their order (the calls of a step
interleave, as they do in the run: a function replayed alone in a tight loop keeps its
code and data in cache and would understate the floor), less the replay loop's own cost.
A changed step (a call added, dropped or replaced) changes its floor with it.

Examples
--------
>>> calls = count(lambda: simulate(plant, episode))       # doctest: +SKIP
>>> replay(calls) / 1                                     # us per episode-step  # doctest: +SKIP
"""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from robocheck.analyses.arm6r import simulator

SAMPLE_EVERY = 10  # keep the calls of one period in this many (spread over the run)
REPEATS = 3  # replays of the sampled periods; the fastest counts


@dataclass
class Calls:
    """What :func:`count` saw: per function name, the number of calls in ``steps``
    periods; ``samples`` the calls of ``sampled`` of those periods, in order, each
    ``(function, args, kwargs)``."""

    counts: dict = field(default_factory=dict)
    samples: list = field(default_factory=list)
    steps: int = 0
    sampled: int = 0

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
    calls = Calls()
    inside, keep = [False], [False]
    real = _functions()

    def wrapped(name, fn):
        def call(*args, **kwargs):
            if inside[0]:
                calls.counts[name] = calls.counts.get(name, 0) + 1
                if keep[0]:
                    calls.samples.append((fn, tuple(_copied(a) for a in args),
                                          {k: _copied(v) for k, v in kwargs.items()}))
            return fn(*args, **kwargs)
        return call

    real_run, real_read = simulator._Lockstep.run, simulator._ControllerSide.read

    def counted_run(self, times):
        inside[0] = True
        try:
            return real_run(self, times)
        finally:
            inside[0] = keep[0] = False

    def counted_read(self, k):  # a period starts with its sensor reading
        calls.steps += 1
        keep[0] = k % SAMPLE_EVERY == 0
        calls.sampled += keep[0]
        return real_read(self, k)

    wrappers = {name: wrapped(name, fn) for name, fn in real.items()}
    by_id = {id(fn): wrappers[name] for name, fn in real.items()}
    # the module's functions, and robocheck's own module-level aliases of them (``_fk = pin.x``)
    patched = [(pin, name, fn, wrappers[name]) for name, fn in real.items()]
    for mod_name, mod in list(sys.modules.items()):
        if mod_name.startswith("robocheck.") and mod is not None:
            patched += [(mod, key, value, by_id[id(value)]) for key, value in vars(mod).items()
                        if id(value) in by_id and value is real.get(getattr(value, "__name__", ""))]
    for owner, key, _, new in patched:
        setattr(owner, key, new)
    simulator._Lockstep.run, simulator._ControllerSide.read = counted_run, counted_read
    try:
        run()
    finally:
        for owner, key, old, _ in patched:
            setattr(owner, key, old)
        simulator._Lockstep.run, simulator._ControllerSide.read = real_run, real_read
    return calls


def replay(calls: Calls) -> float:
    """The Pinocchio time [us] of one period: the sampled periods' calls replayed in order
    (the fastest of ``REPEATS``), less the replay loop's own cost, per sampled period."""
    if not calls.sampled:
        return 0.0
    todo = calls.samples
    idle = [(id, (0,), {})] * len(todo)
    best = np.inf
    for _ in range(REPEATS):
        t0 = time.perf_counter()
        for fn, args, kwargs in idle:
            fn(*args, **kwargs)
        t1 = time.perf_counter()
        for fn, args, kwargs in todo:
            fn(*args, **kwargs)
        best = min(best, (time.perf_counter() - t1) - (t1 - t0))
    return 1e6 * max(best, 0.0) / calls.sampled
