"""One expression comparator: is a derived expression the printed one?

:func:`equivalent` decides whether two sympy expressions (scalars, vectors
or matrices, Piecewise/Min/Max included) are the same function over a
declared :class:`Domain`, in three layers, cheapest first:

1. **structural**: identical after ``sympify`` and ``expand`` -- "equal";
2. **numeric**: both sides evaluated at seeded random points of the domain
   (numpy, vectorised); a point where they differ beyond the tolerance, and
   still differ when re-evaluated with 30-digit arithmetic, decides "not
   equivalent" and is reported as the counterexample.  Points where either
   side is not finite are skipped and counted;
3. **symbolic**: if every point agrees, a proof that ``a - b`` is zero:
   ``expand``, then a trigonometric normal form (numerator reduced modulo
   ``sin(x)**2 + cos(x)**2 - 1`` for every angle ``x``), then ``cancel``,
   then ``simplify`` -- each under the sign assumptions the domain implies
   (``q2 in [0, L2]`` makes ``q2`` nonnegative, so ``sqrt(q2**2) = q2``).
   If no stage reaches 0 within the time budget the verdict is "agrees
   numerically, not proved".

The budget
----------
The budget (seconds, for the proof layer of one call; its clock starts when
the numeric layer has agreed) is enforced *cooperatively*: before each stage
of each matrix entry the time spent on the proof is checked, and a stage is
only started while time remains.  A stage that has started is not
interrupted (sympy cannot be), so one stage may overrun: the normal form of a
large expanded trigonometric difference can take a second; ``simplify``, the
only open-ended stage, is attempted only on differences of at most
:data:`SIMPLIFY_MAX_OPS` operations.  The exam's comparisons are decided in
milliseconds, well inside the default budget.  Callers that
need a hard wall-clock limit pass ``hard_limit=True``: the whole proof layer
then runs in a forked child process that is killed at the deadline (POSIX
only; one fork per call, some tens of milliseconds).
Elapsed time is in :attr:`Evidence.elapsed` but not in :meth:`Evidence.as_dict`,
so that results stay byte-for-byte reproducible.

Examples
--------
>>> import sympy as sp
>>> x = sp.Symbol("x", real=True)
>>> equivalent(sp.sin(x)**2, 1 - sp.cos(x)**2).verdict
<Outcome.PROVED: 'proved'>
>>> ev = equivalent(x**3, x, Domain({x: (-2, 2)}), seed=1)
>>> ev.verdict.value, ev.layer, ev.equivalent
('not equivalent', 'numeric', False)
>>> equivalent(sp.sqrt(x**2), x, Domain({x: (0, 3)})).verdict.value
'proved'
>>> equivalent(sp.sqrt(x**2), x, Domain({x: (-3, 3)})).equivalent
False
"""

from __future__ import annotations

import collections
import enum
import math
import time
from dataclasses import dataclass, field
from typing import Any, Mapping

import numpy as np
import sympy as sp

#: default relative and absolute tolerance of the numeric layer
RTOL = 1e-9
ATOL = 1e-12
#: default number of random points and proof budget (seconds)
POINTS = 32
BUDGET = 2.0
#: simplify is only attempted on differences with at most this many operations
SIMPLIFY_MAX_OPS = 400
#: digits of the re-evaluation that confirms a numeric counterexample
CONFIRM_DIGITS = 30


class Outcome(str, enum.Enum):
    """The comparator's verdict."""

    EQUAL = "equal"                      # structurally identical
    PROVED = "proved"                    # a - b reduced to 0 symbolically
    NOT_EQUIVALENT = "not equivalent"    # counterexample or shape mismatch
    NUMERIC_ONLY = "agrees numerically, not proved"
    UNDECIDED = "undecided"              # no point could be evaluated, no proof

    def __str__(self) -> str:
        return self.value


# ---------------------------------------------------------------------------
# the domain


@dataclass(frozen=True)
class Range:
    """Where one symbol is drawn: ``[lo, hi]``, uniformly or log-uniformly.

    ``lo`` and ``hi`` may be numbers or sympy expressions of other symbols of
    the same :class:`Domain` (``q2`` in ``[-L2, L2]``).
    """

    lo: Any
    hi: Any
    log: bool = False


def log_uniform(lo, hi) -> Range:
    """A log-uniform :class:`Range` (for scales: masses, lengths, inertias)."""
    return Range(lo, hi, log=True)


@dataclass(frozen=True)
class Domain:
    """The declared domain of the test points.

    ``ranges`` maps a symbol to a :class:`Range` or a ``(lo, hi)`` tuple,
    whose bounds may depend on other declared symbols (drawn first; a cycle
    is an error).  ``conditions`` are sympy relations a point must satisfy
    (points are redrawn until they do, up to 50 times the count).  A free
    symbol without a range is drawn from its assumptions: positive in
    ``[0.1, 10]`` log-uniformly, nonnegative in ``[0, 10]``, otherwise in
    ``[-10, 10]``; such symbols are listed in the evidence.

    >>> x, y = sp.symbols("x y", real=True)
    >>> pts = Domain({x: (0, y), y: (1, 2)}).sample([x, y], 5, seed=0)
    >>> bool(((0 <= pts[x]) & (pts[x] <= pts[y])).all())
    True
    """

    ranges: Mapping[sp.Symbol, Any] = field(default_factory=dict)
    conditions: tuple = ()

    def range_of(self, symbol) -> Range:
        r = self.ranges.get(symbol)
        if r is None:
            if symbol.is_positive:
                return log_uniform(0.1, 10)
            return Range(0, 10) if symbol.is_nonnegative else Range(-10, 10)
        return r if isinstance(r, Range) else Range(*r)

    def _order(self, symbols) -> list:
        """The symbols and the range symbols they depend on, dependencies first."""
        order, visiting = [], set()

        def visit(s):
            if s in order:
                return
            if s in visiting:
                raise ValueError(f"the ranges of the domain depend on each other at {s}")
            visiting.add(s)
            r = self.range_of(s)
            for bound in (r.lo, r.hi):
                for dep in sorted(sp.sympify(bound).free_symbols, key=str):
                    visit(dep)
            visiting.discard(s)
            order.append(s)

        for s in sorted(symbols, key=str):
            visit(s)
        for cond in self.conditions:
            for s in sorted(cond.free_symbols, key=str):
                visit(s)
        return order

    def sample(self, symbols, count: int, seed: int = 0) -> dict:
        """``count`` points (a dict symbol -> array) of the symbols, seeded."""
        rng = np.random.default_rng(seed)
        order = self._order(symbols)
        kept: dict = {s: np.empty(0) for s in order}
        for _ in range(50):
            batch = self._draw(order, count, rng)
            mask = np.ones(count, bool)
            for cond in self.conditions:
                f = sp.lambdify(order, cond, "numpy")
                mask &= np.broadcast_to(np.asarray(f(*[batch[s] for s in order]), bool),
                                        (count,))
            for s in order:
                kept[s] = np.concatenate([kept[s], batch[s][mask]])
            if not order or len(kept[order[0]]) >= count:
                break
        return {s: v[:count] for s, v in kept.items()}

    def _draw(self, order, count, rng) -> dict:
        values: dict = {}
        for s in order:
            r = self.range_of(s)
            lo, hi = (self._bound(b, values, count) for b in (r.lo, r.hi))
            u = rng.uniform(0.0, 1.0, count)
            if r.log:
                values[s] = np.exp(np.log(lo) + u * (np.log(hi) - np.log(lo)))
            else:
                values[s] = lo + u * (hi - lo)
        return values

    @staticmethod
    def _bound(bound, values, count):
        expr = sp.sympify(bound)
        if not expr.free_symbols:
            return np.full(count, float(expr))
        deps = sorted(expr.free_symbols, key=str)
        f = sp.lambdify(deps, expr, "numpy")
        return np.broadcast_to(np.asarray(f(*[values[d] for d in deps]), float), (count,))

    def assumed(self, symbols) -> dict:
        """Replacements of ``symbols`` by symbols of the same name that also
        carry the signs the ranges imply (a constant bound >= 0 or > 0)."""
        out = {}
        for s in symbols:
            if s not in self.ranges or not s.is_real:
                continue
            r = self.range_of(s)
            lo, hi = sp.sympify(r.lo), sp.sympify(r.hi)
            extra = {}
            if lo.is_nonnegative:
                extra["positive" if lo.is_positive else "nonnegative"] = True
            elif hi.is_nonpositive:
                extra["negative" if hi.is_negative else "nonpositive"] = True
            if extra:
                assumptions = {k: v for k, v in s.assumptions0.items()
                               if k in ("real", "positive", "nonnegative", "negative",
                                        "nonpositive", "integer")}
                out[s] = sp.Symbol(s.name, **{**assumptions, **extra})
        return out


#: the empty domain: every symbol drawn from its assumptions
ANYWHERE = Domain()


# ---------------------------------------------------------------------------
# the evidence


@dataclass(frozen=True)
class Evidence:
    """What :func:`equivalent` found.

    ``layer`` is the layer that decided: ``"structural"``, ``"numeric"``,
    ``"symbolic"`` or ``"shape"``; ``proof`` the symbolic stage that reached
    0 (or ``""``).  ``max_deviation`` is the largest relative difference
    ``|a - b| / max(|a|, |b|)`` over the tested points; ``counterexample``
    the first point where they differ, as ``{"point": {name: value},
    "entry": flat index, "a": value, "b": value}`` (the point includes the
    symbols its bounds depend on).  ``residual`` is ``a - b`` in the last
    canonical form reached (0 when proved, None when no stage ran).
    """

    verdict: Outcome
    layer: str
    points_tested: int = 0
    points_skipped: int = 0
    max_deviation: float = 0.0
    counterexample: dict | None = None
    seed: int = 0
    proof: str = ""
    residual: Any = None
    reason: str = ""
    defaulted_symbols: tuple = ()
    budget: float = BUDGET
    elapsed: float = 0.0

    @property
    def equivalent(self) -> bool | None:
        """True (equal or proved), False (not equivalent), None (not decided)."""
        if self.verdict in (Outcome.EQUAL, Outcome.PROVED):
            return True
        return False if self.verdict is Outcome.NOT_EQUIVALENT else None

    @property
    def proved(self) -> bool:
        return self.equivalent is True

    def as_dict(self) -> dict[str, Any]:
        """Plain data for a Check's or Claim's evidence (no elapsed time, so
        the same inputs give the same bytes).

        >>> x = sp.Symbol("x")
        >>> sorted(equivalent(x, x).as_dict())[:4]
        ['budget_s', 'counterexample', 'defaulted_symbols', 'layer']
        """
        return {"verdict": self.verdict.value, "layer": self.layer, "proof": self.proof,
                "points_tested": self.points_tested, "points_skipped": self.points_skipped,
                "max_deviation": self.max_deviation, "counterexample": self.counterexample,
                "seed": self.seed, "residual": self.residual, "reason": self.reason,
                "defaulted_symbols": list(self.defaulted_symbols), "budget_s": self.budget}


def claim_verdict(evidence: Evidence):
    """The verdict on a printed statement "derived = printed" that ``evidence``
    supports: equal or proved -> holds, not equivalent -> does not hold, agreement
    without a proof (or no evaluable point) -> undecided.

    >>> x = sp.Symbol("x")
    >>> claim_verdict(equivalent(x, x)).value
    'holds'
    """
    from robocheck.analyses.core.result import Verdict

    if evidence.proved:
        return Verdict.HOLDS
    return Verdict.DOES_NOT_HOLD if evidence.equivalent is False else Verdict.UNDECIDED


# ---------------------------------------------------------------------------
# the comparator


def _entries(x):
    """(shape, flat list of entries) of a scalar, vector, matrix or array."""
    if isinstance(x, sp.MatrixBase):
        return tuple(x.shape), [sp.sympify(e) for e in x]
    if isinstance(x, (list, tuple)):
        x = sp.Array(x)
    if isinstance(x, sp.NDimArray):
        return tuple(x.shape), [sp.sympify(e) for e in sp.flatten(x.tolist())]
    return (), [sp.sympify(x)]


#: the proof attempts of this process that ran every stage to its end: (entries of a, of
#: b, the sign assumptions) -> (the stage that reduced a - b to 0 or "", the residual).
#: The stages are pure functions of a - b: the outcome does not depend on the test points
#: (the seed), so a class of answers that parse to one expression from many texts (many
#: seeds) is tried once.  An attempt cut short by the budget is not kept (the clock
#: decided it) and is tried again.
_PROVED: collections.OrderedDict = collections.OrderedDict()
#: the most attempts kept (the oldest go first)
PROVED_KEPT = 1024


def equivalent(a, b, domain: Domain = ANYWHERE, *, seed: int = 0, points: int = POINTS,
               budget: float = BUDGET, rtol: float = RTOL, atol: float = ATOL,
               hard_limit: bool = False) -> Evidence:
    """Decide whether ``a`` and ``b`` are the same function on ``domain``.

    Parameters
    ----------
    a, b : sympy expression, Matrix, Array, or nested list of expressions
    domain : Domain
        Where the test points are drawn and which signs the proof may use.
    seed : int
        Seed of the test points: the same seed gives the same evidence.
    points : int
        Number of random points of the numeric layer.
    budget : float
        Seconds for the symbolic proof, counted from its start (see the module
        notes on how it is enforced); 0 skips the proof.
    rtol, atol : float
        A point disagrees when ``|a - b| > atol + rtol * max(|a|, |b|)``.
    hard_limit : bool
        Run the proof in a forked process killed at the deadline.

    Returns
    -------
    Evidence

    Examples
    --------
    >>> x, y = sp.symbols("x y", positive=True)
    >>> equivalent(sp.Matrix([x, y]), sp.Matrix([[x, y]])).reason
    'shape (2, 1) vs (1, 2)'
    >>> equivalent((x + y)**2, x**2 + 2*x*y + y**2).layer
    'structural'
    >>> equivalent(sp.Min(x, y), sp.Piecewise((x, x <= y), (y, True))).equivalent
    True
    """
    t0 = time.perf_counter()
    shape_a, ea = _entries(a)
    shape_b, eb = _entries(b)
    common = dict(seed=seed, budget=budget)
    if shape_a != shape_b:
        return Evidence(Outcome.NOT_EQUIVALENT, "shape", reason=f"shape {shape_a} vs {shape_b}",
                        elapsed=time.perf_counter() - t0, **common)
    if all(x == y or sp.expand(x) == sp.expand(y) for x, y in zip(ea, eb)):
        return Evidence(Outcome.EQUAL, "structural", residual=sp.S.Zero,
                        elapsed=time.perf_counter() - t0, **common)
    symbols = sorted(set().union(*(e.free_symbols for e in ea + eb)), key=str)
    defaulted = tuple(s.name for s in symbols if s not in domain.ranges)
    common["defaulted_symbols"] = defaulted
    tested, skipped, worst, counter = _numeric_layer(ea, eb, symbols, domain, seed, points,
                                                     rtol, atol)
    common.update(points_tested=tested, points_skipped=skipped, max_deviation=worst)
    if counter is not None:
        return Evidence(Outcome.NOT_EQUIVALENT, "numeric", counterexample=counter,
                        reason="the two sides differ at a test point",
                        elapsed=time.perf_counter() - t0, **common)
    # the budget is the proof's alone: it starts now, after the numbers
    assumed = domain.assumed(symbols)
    key = (tuple(ea), tuple(eb), tuple(sorted(assumed.items(), key=str)))
    if budget > 0 and key in _PROVED:  # (a budget of 0 skips the proof, known or not)
        _PROVED.move_to_end(key)
        proof, residual = _PROVED[key]
    else:
        proof, residual, whole = _symbolic_layer(ea, eb, assumed, time.perf_counter(), budget,
                                                 hard_limit)
        if whole:  # every stage ran to its end: the outcome is the stages', not the clock's
            _PROVED[key] = (proof, residual)
            if len(_PROVED) > PROVED_KEPT:
                _PROVED.popitem(last=False)
    if proof:
        return Evidence(Outcome.PROVED, "symbolic", proof=proof, residual=sp.S.Zero,
                        elapsed=time.perf_counter() - t0, **common)
    verdict = Outcome.NUMERIC_ONLY if tested else Outcome.UNDECIDED
    reason = ("no test point could be evaluated and no proof was found" if not tested else
              "the proof was cut off at the hard limit" if residual is None else
              "no stage of the proof reduced a - b to 0 within the budget")
    return Evidence(verdict, "numeric" if tested else "none", residual=residual,
                    reason=reason, elapsed=time.perf_counter() - t0, **common)


# ---------------------------------------------------------------------------
# layer 2: numbers


def _numeric_layer(ea, eb, symbols, domain, seed, count, rtol, atol):
    """(tested, skipped, max relative deviation, counterexample or None)."""
    if count <= 0:
        return 0, 0, 0.0, None
    pts = domain.sample(symbols, count, seed)
    n = len(pts[symbols[0]]) if symbols else count
    args = [pts[s] for s in symbols]
    va, vb = _evaluate(ea, symbols, args, n), _evaluate(eb, symbols, args, n)
    finite = np.isfinite(va).all(axis=0) & np.isfinite(vb).all(axis=0)
    scale = np.maximum(np.abs(va), np.abs(vb))
    gap = np.abs(va - vb)
    with np.errstate(invalid="ignore", divide="ignore"):
        rel = np.where(scale > 0, gap / np.where(scale > 0, scale, 1.0), 0.0)
    bad = (gap > atol + rtol * scale).any(axis=0) & finite
    worst = float(rel[:, finite].max()) if finite.any() else 0.0
    skipped = int((~finite).sum())
    for k in np.flatnonzero(bad):
        point = {s: float(v[k]) for s, v in pts.items()}
        confirmed = _confirm(ea, eb, point, rtol, atol)
        if confirmed is not None:
            return int(finite.sum()), skipped, worst, confirmed
        # float64 rounding, not a difference: the point proves nothing either way
        finite[k] = False
        skipped += 1
    tested = int(finite.sum())
    worst = float(rel[:, finite].max()) if finite.any() else 0.0
    return tested, skipped, worst, None


def _evaluate(entries, symbols, args, n) -> np.ndarray:
    """Entries (rows) at the points (columns), complex, non-finite where undefined."""
    f = sp.lambdify(symbols, entries, modules="numpy")
    with np.errstate(all="ignore"):
        try:
            values = f(*args)
        except (ZeroDivisionError, ValueError, TypeError, OverflowError):
            return np.full((len(entries), n), np.nan, complex)
    return np.array([np.broadcast_to(np.asarray(v, dtype=complex), (n,)) for v in values])


def _confirm(ea, eb, point, rtol, atol):
    """The counterexample at ``point`` if it survives 30-digit evaluation."""
    subs = {s: sp.Float(v, CONFIRM_DIGITS) for s, v in point.items()}
    for i, (x, y) in enumerate(zip(ea, eb)):
        xa = complex(x.evalf(CONFIRM_DIGITS, subs=subs))
        xb = complex(y.evalf(CONFIRM_DIGITS, subs=subs))
        if not (np.isfinite(xa) and np.isfinite(xb)):
            continue
        if abs(xa - xb) > atol + rtol * max(abs(xa), abs(xb)):
            return {"point": {s.name: v for s, v in sorted(point.items(), key=str)},
                    "entry": i, "a": _real_or_text(xa), "b": _real_or_text(xb)}
    return None


def _real_or_text(z: complex):
    return z.real if z.imag == 0 else str(z)


# ---------------------------------------------------------------------------
# layer 3: proof


def trig_normal_form(expr, angles=None) -> sp.Expr:
    """``numerator / denominator`` of ``expr`` with the numerator expanded and
    reduced modulo ``sin(x)**2 + cos(x)**2 - 1`` for each angle ``x``.

    The remainders by these relations (one per angle, in distinct variables)
    form a canonical form of polynomials in ``sin(x), cos(x)`` and the other
    symbols: the result is 0 exactly when ``expr`` is identically 0, for
    rational functions of the symbols and of sines and cosines of the
    ``angles`` (default: every symbol appearing as ``sin(x)`` or ``cos(x)``).

    >>> x, y = sp.symbols("x y", real=True)
    >>> trig_normal_form(sp.sin(x)**2 * sp.cos(y)**2 + sp.cos(x)**2 * sp.cos(y)**2
    ...                  + sp.sin(y)**2 - 1)
    0
    >>> trig_normal_form(sp.sin(x)**3 + sp.cos(x), angles=[x])
    -sin(x)*cos(x)**2 + sin(x) + cos(x)
    """
    num, den = sp.fraction(sp.together(expr))
    if angles is None:
        angles = sorted({f.args[0] for f in num.atoms(sp.sin, sp.cos)
                         if f.args[0].is_Symbol}, key=str)
    pairs = [(x, sp.Dummy("s"), sp.Dummy("c")) for x in angles]
    subs = {f(x): d for x, s, c in pairs for f, d in ((sp.sin, s), (sp.cos, c))}
    back = {d: f(x) for x, s, c in pairs for f, d in ((sp.sin, s), (sp.cos, c))}
    poly = sp.expand(num.subs(subs)) if subs else sp.expand(num)
    if poly == 0:
        return sp.S.Zero
    for _, s, c in pairs:
        if poly.has(s):
            poly = sp.expand(sp.rem(poly, s**2 + c**2 - 1, s))
    if poly == 0:
        return sp.S.Zero
    return poly.subs(back) / den if den != 1 else poly.subs(back)


def _cancel(d):
    """``cancel``, after Min/Max are rewritten as Piecewise and folded."""
    if d.has(sp.Min, sp.Max, sp.Piecewise):
        d = sp.piecewise_fold(d.rewrite(sp.Piecewise))
        if isinstance(d, sp.Piecewise):
            return sp.Piecewise(*[(sp.cancel(e), c) for e, c in d.args])
    return sp.cancel(d)


#: the proof stages, cheapest first: (name, function of a - b)
STAGES = (("expand", sp.expand), ("normal form", trig_normal_form),
          ("cancel", _cancel), ("simplify", sp.simplify))


def _symbolic_layer(ea, eb, assumed, t0, budget, hard_limit):
    """(name of the last stage needed, or "" when unproved; residual or None; whether every
    stage tried ran to its end, no budget or deadline cutting it short)."""
    if hard_limit:
        # the child runs every stage with no soft budget of its own: only the kill at the
        # deadline stops it (a soft check racing the kill made the outcome depend on timing)
        outcome = _in_child(_symbolic_layer, (ea, eb, assumed, t0, math.inf, False),
                            t0 + budget - time.perf_counter())
        return outcome if outcome is not None else ("", None, False)
    used, residual = [], sp.S.Zero
    for x, y in zip(ea, eb):
        d = (x - y).xreplace(assumed) if assumed else x - y
        stage, residual, whole = _prove_zero(d, t0, budget)
        if not stage:
            return "", residual.xreplace({v: k for k, v in assumed.items()}), whole
        used.append(stage)
    names = [name for name, _ in STAGES]
    return max(used, key=names.index), sp.S.Zero, True


def _prove_zero(d, t0, budget):
    """(the stage that reduced ``d`` to 0 or "", the residual, whether no stage was left
    out for want of time)."""
    residual = d
    for name, stage in STAGES:
        if time.perf_counter() - t0 >= budget:
            return "", residual, False
        if name == "simplify":
            # the cheap stages may have grown the difference: simplify the smaller form
            residual = min((d, residual), key=sp.count_ops)
            if sp.count_ops(residual) > SIMPLIFY_MAX_OPS:
                break
        try:
            reduced = stage(residual)
        except (sp.PolynomialError, NotImplementedError, TypeError):
            continue
        if reduced == 0:
            return name, sp.S.Zero, True
        if name != "simplify" or sp.count_ops(reduced) <= sp.count_ops(residual):
            residual = reduced
    return "", residual, True


def _in_child(fn, args, seconds: float):
    """``fn(*args)`` in a forked process killed after ``seconds``; None if cut off."""
    import multiprocessing as mp

    if seconds <= 0:
        return None
    ctx = mp.get_context("fork")
    parent, child = ctx.Pipe(duplex=False)
    proc = ctx.Process(target=_child_run, args=(fn, args, child), daemon=True)
    proc.start()
    child.close()
    try:
        return parent.recv() if parent.poll(seconds) else None
    except EOFError:  # the child died without an answer
        return None
    finally:
        if proc.is_alive():
            proc.kill()
        proc.join()
        parent.close()


def _child_run(fn, args, conn) -> None:  # pragma: no cover - runs in the child
    conn.send(fn(*args))
    conn.close()


__all__ = ["ANYWHERE", "Domain", "Evidence", "Outcome", "Range", "claim_verdict", "equivalent",
           "log_uniform", "trig_normal_form"]
