"""The named analyses and how to find them.

Every analysis is one subpackage of :mod:`robocheck.analyses` with one
shape, so a reader finds any behaviour by following one path::

    analyses/<name>/__init__.py   NAME, SUMMARY, PARAMS, validate(params),
                                  run(params, ctx) -> Result, reference(params) -> dict
    analyses/<name>/compute.py    the science: params -> one evidence object
    analyses/<name>/checks.py     evidence -> [Check]   (the tool's own verifications)
    analyses/<name>/claims.py     evidence -> [Claim]   (the official solution's statements)
    analyses/<name>/narrative.py  evidence -> summary, sections, tables (prose from numbers)
    analyses/<name>/figures.py    evidence -> [Figure]

* ``NAME`` (str) and ``SUMMARY`` (one line);
* ``PARAMS``: a tuple of :class:`~robocheck.analyses.core.params.ParamSpec`;
* ``validate(params)`` (optional): relations between parameters and checks of
  the files they name, raising :class:`~robocheck.analyses.core.errors.InputError`
  (for a single parameter, its subclass ``ParamError``);
* ``run(params, ctx) -> Result``;
* ``FANS_OUT`` (optional, default False): True if ``run`` spreads its work over
  ``ctx.executor`` (:func:`fans_out`);
* ``reference(params) -> dict``: the quantities only (sympy objects and
  numbers, under the keys the JSON uses), without checks, claims or
  figures: what grading compares a submission with.

Adding an analysis is one subpackage of that shape and one line in
:data:`ANALYSES`.  The ``__init__`` modules import nothing heavy (sympy,
Pinocchio, matplotlib load inside ``run`` and ``reference``), so listing
analyses stays fast.
"""

from __future__ import annotations

import importlib
import importlib.util
from dataclasses import dataclass
from types import ModuleType
from typing import Any, Callable

from robocheck.analyses.core.errors import UnknownNameError
from robocheck.analyses.core.params import Params, resolve

#: analysis name -> module path, in report order
ANALYSES: dict[str, str] = {
    "rp-model": "robocheck.analyses.rp_model",
    "h-extrema": "robocheck.analyses.h_extrema",
    "collision-episodes": "robocheck.analyses.collision_episodes",
    "threshold-roc": "robocheck.analyses.threshold_roc",
    "dynamic-model": "robocheck.analyses.dynamic_model",
}


def available() -> list[str]:
    """Names of the analyses whose module is present, in report order."""
    names = []
    for name, module in ANALYSES.items():
        if importlib.util.find_spec(module) is not None:
            names.append(name)
    return names


def load(name: str) -> ModuleType:
    """The module of analysis ``name``; unknown names list the valid ones."""
    if name not in available():
        raise UnknownNameError("analysis", name, available())
    return importlib.import_module(ANALYSES[name])


def reference(name: str, params=None, *, config=None, options=None) -> dict[str, Any]:
    """The reference quantities of analysis ``name``, keyed as in its JSON output.

    ``params`` is a resolved :class:`~robocheck.analyses.core.params.Params`;
    without it the parameters are resolved from ``config`` and ``options``
    over the defaults, exactly as ``robocheck run`` does.

    >>> sorted(reference("rp-model"))[:3]
    ['C', 'M', 'T']
    """
    module = load(name)
    if params is None:
        params = resolve_params(module, config, options)
    return module.reference(params)


def fans_out(module: ModuleType) -> bool:
    """Whether analysis ``module`` spreads its own work over ``ctx.executor``: its module
    sets ``FANS_OUT = True`` (default False).  A caller with a pool may run an analysis
    that does not fan out whole in one worker, beside the jobs of those that do; one that
    fans out runs where the executor can be handed to it.

    >>> fans_out(load("collision-episodes")), fans_out(load("rp-model"))
    (True, False)
    """
    return bool(getattr(module, "FANS_OUT", False))


def resolve_params(module: ModuleType, config=None, options=None, config_where=None) -> Params:
    """Validated parameters for ``module`` from config and options."""
    return resolve(module.PARAMS, config, options, config_where=config_where,
                   validate=getattr(module, "validate", None))


def _no_progress(message: str, done: int | None = None, total: int | None = None,
                 **extra) -> None:
    return None


@dataclass
class RunContext:
    """What the caller hands an analysis besides its parameters.

    ``executor`` is a :class:`concurrent.futures.Executor` for parallel work
    (episodes, submissions) -- a local process pool or a Dask cluster's
    (``robocheck --scheduler``) -- or None to work serially; analyses never
    create pools of their own.  ``workers`` is how many items it runs at once
    (for sizing work to a time budget).  ``progress(message, done, total)``
    reports progress; analyses call it instead of printing.  ``cache_dir``:
    a folder where an analysis may keep results of finished work to resume
    from (None: no cache).  ``queued`` (the caller's; analyses never call it) hears
    when :meth:`map` has queued its items.
    """

    executor: Any = None
    progress: Callable[..., None] = _no_progress
    workers: int = 1
    cache_dir: str | None = None
    #: called (no arguments) each time :meth:`map` has handed all its items to the
    #: executor, before it waits for them: a caller sharing the pool with other work
    #: may queue that work behind them
    queued: Callable[[], None] | None = None

    def map(self, fn, items, labels=None, *, weights=None, unit: str = "", known=None,
            on_result=None):
        """``fn`` over ``items``, results in item order.

        With an executor the items run in parallel; either way ``progress``
        hears of each one as it completes (``labels[i]`` names item ``i``),
        counted in ``weights[i]`` units (default 1 each; ``unit`` names them, and with a
        unit ``progress`` first hears of the work already done before anything runs,
        so that a rate can be measured from that moment on).
        ``known`` maps an index to a result already at hand (a cache): that item
        is not run.  ``on_result(i, result)`` is called in this process as each
        item finishes, exactly once per item run.  ``fn`` and the items must be
        picklable for a process pool.
        """
        items = list(items)
        total = len(items)
        labels = list(labels) if labels is not None else [f"item {i + 1}" for i in range(total)]
        weights = list(weights) if weights is not None else [1] * total
        out = [None] * total
        known = dict(known or {})
        for i, res in known.items():
            out[i] = res
        todo = [i for i in range(total) if i not in known]
        count = [sum(weights[i] for i in known), sum(weights)]

        extra = {"unit": unit} if unit else {}
        if unit:
            self.progress("from cache" if known else "starting", count[0], count[1], **extra)

        def finished(i, res):
            out[i] = res
            if on_result is not None:
                on_result(i, res)
            count[0] += weights[i]
            self.progress(labels[i], count[0], count[1], **extra)

        if self.executor is None or len(todo) <= 1:
            if self.queued is not None:
                self.queued()
            for i in todo:
                finished(i, fn(items[i]))
            return out
        from concurrent.futures import as_completed

        futures = {self.executor.submit(fn, items[i]): i for i in todo}
        if self.queued is not None:
            self.queued()
        try:
            for future in as_completed(futures):
                finished(futures[future], future.result())
        except BaseException:
            for future in futures:
                future.cancel()
            raise
        return out
