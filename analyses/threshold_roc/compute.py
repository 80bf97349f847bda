"""The run's evidence: draw the campaign, run it through ``ctx.map``, judge the grid.

:func:`compute` returns one :class:`Evidence`; checks, claims, narrative and
figures are functions of it.  No Check, Claim or prose here.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from robocheck.analyses.threshold_roc import grid as gr
from robocheck.analyses.threshold_roc import metrics as mt
from robocheck.analyses.threshold_roc.runs import Chunk, episode_of, run_chunk, simulate_one
from robocheck.analyses.threshold_roc.scenarios import MISMATCH, SENSING, draw_campaign, force_class



def suite_set() -> tuple[float, float, float]:
    """The thresholds of the episode suite: the exam pack's setting (``method.yaml``) [N m]."""
    from robocheck.analyses.arm6r.episodes import default_thresholds

    th = default_thresholds()
    return th["r_low"], th["r_mild"], th["r_severe"]


#: r_mild / r_low ratios of the grid; the exam's "only slightly above" is <= SLIGHTLY
RATIOS = (1.05, 1.1, 1.25, 1.5, 2.0, 3.0, 4.0)
SLIGHTLY = 1.25
R_LOW_RANGE = (0.2, 5.0)
R_SEVERE_RANGE = (2.0, 60.0)


@dataclass
class Evidence:
    """Everything the campaign found.

    ``contact`` and ``free`` are the :class:`.runs.RunRecord` s of the runs that
    finished, with ``classes`` and ``starts`` [s] of the contact runs; ``failed`` the
    runs that did not; ``metrics`` the grid (:class:`.metrics.Metrics`); ``best`` the
    recommended set's index, ``best_slight`` the best with ``r_mild <= SLIGHTLY r_low``,
    ``suite`` the index of :func:`suite_set`; ``first_transition`` the closed-loop
    re-runs (:func:`first_transition_reruns`); ``noise`` the free-motion peak of
    ``||r||`` per sensing x mismatch draw.
    """

    params: Any
    scenarios: list
    contact: list
    free: list
    classes: list
    starts: list
    failed: list
    metrics: Any
    pareto: np.ndarray
    best: int
    best_slight: int | None
    suite: int
    first_transition: list = field(default_factory=list)
    noise: dict = field(default_factory=dict)
    batch_check: dict = field(default_factory=dict)
    budget: dict = field(default_factory=dict)
    stride_dt: float = 0.001


def grid_sets(points: int) -> np.ndarray:
    """The candidate sets (G, 3): ``points`` r_low and r_severe values (log-spaced over
    :data:`R_LOW_RANGE`, :data:`R_SEVERE_RANGE`) x :data:`RATIOS`, plus :func:`suite_set`."""
    rl = np.geomspace(*R_LOW_RANGE, points)
    rs = np.geomspace(*R_SEVERE_RANGE, points)
    sets = gr.threshold_grid(np.round(rl, 4), RATIOS, np.round(rs, 4))
    return np.vstack([sets, [suite_set()]])


def chunks(scenarios, size: int, control_rate: float, stride: int, batch: bool):
    """The scenarios as :class:`.runs.Chunk` s of at most ``size`` runs of one duration."""
    out = []
    for kind in ("contact", "free"):
        group = [s for s in scenarios if s.kind == kind]
        for i in range(0, len(group), size):
            out.append(Chunk(tuple(group[i:i + size]), control_rate, stride, batch))
    return out


def compute(params, ctx) -> Evidence:
    """Draw, run, judge (see the module docstring)."""
    budget, pilot = {}, None
    if float(params["budget"]) > 0:
        from robocheck.analyses.threshold_roc.budget import fit_budget

        params, budget, pilot = fit_budget(params, ctx)
    scenarios = draw_campaign(int(params["size"]), int(params["seed"]))
    rate, stride = float(params["control_rate"]), int(params["stride"])
    jobs = chunks(scenarios, int(params["chunk"]), rate, stride, bool(params["batch"]))
    known = {0: pilot[1]} if pilot is not None and pilot[0] == jobs[0] else {}
    outs = run_jobs(jobs, ctx, params["cache"] or ctx.cache_dir, known)
    records = [r for out in outs for r in out]
    by_name = {s.name: s for s in scenarios}
    ok = [r for r in records if not r.error]
    contact = [r for r in ok if by_name[r.name].kind == "contact"]
    free = [r for r in ok if by_name[r.name].kind == "free"]
    classes = [force_class(r.peak_force) for r in contact]
    starts = [by_name[r.name].start for r in contact]
    sets = grid_sets(int(params["grid_points"]))
    m = mt.evaluate(sets, contact, classes, starts, free)
    best = mt.recommend(m)
    slight = m.sets[:, 1] <= SLIGHTLY * m.sets[:, 0] + 1e-12
    ev = Evidence(params, scenarios, contact, free, classes, starts,
                  [r for r in records if r.error], m, gr.pareto_mask(mt.objectives(m)), best,
                  mt.best_within(m, slight), len(sets) - 1, stride_dt=stride / rate)
    ev.budget = budget
    ev.noise = noise_table(free, by_name)
    if params["batch"]:
        ev.batch_check = batch_against_reference(jobs[0], ok, rate, stride)
    ev.first_transition = first_transition_reruns(ev, by_name, rate)
    return ev


def run_jobs(jobs, ctx, cache_dir=None, known=None) -> list:
    """The records of every chunk through ``ctx.map``; with ``cache_dir`` the chunks found
    there are not run again and each finished chunk is stored as it arrives
    (:mod:`.cache`), so a campaign stopped half-way resumes where it was.  ``known``:
    ``{index: records}`` of chunks already run here (the budget's pilot).

    The chunks are handed out longest first (simulated seconds; the free-motion chunks
    are the long ones), so that no long chunk is left to run alone at the end; the
    records come back in the order of ``jobs`` whatever ran first.
    """
    cost = [sum(s.duration for s in c.scenarios) for c in jobs]
    order = sorted(range(len(jobs)), key=lambda i: (-cost[i], i))
    place = {i: p for p, i in enumerate(order)}
    todo = [jobs[i] for i in order]
    labels = [f"{c.scenarios[0].name} .. {c.scenarios[-1].name}" for c in todo]
    known = {place[i]: r for i, r in (known or {}).items()}
    on_result = None
    if cache_dir:
        from robocheck.analyses.threshold_roc.cache import ChunkCache

        store = ChunkCache(cache_dir)
        for p, job in enumerate(todo):
            got = None if p in known else store.load(job)
            if got is not None:
                known[p] = got
            elif p in known:
                store.save(job, known[p])

        def on_result(p, records):
            store.save(todo[p], records)
    outs = ctx.map(run_chunk, todo, labels, weights=[len(c.scenarios) for c in todo],
                   unit="episodes", known=known, on_result=on_result)
    return [outs[place[i]] for i in range(len(jobs))]


def noise_table(free, by_name) -> dict:
    """``{(sensing, mismatch): max ||r||}`` over the free-motion runs [N m]."""
    out: dict = {}
    for rec in free:
        s = by_name[rec.name]
        key = (s.sensing, s.mismatch)
        out[key] = max(out.get(key, 0.0), float(np.max(rec.norm_r)) if len(rec.norm_r) else 0.0)
    order = {lab[0]: i for i, lab in enumerate(SENSING)}, {lab[0]: i for i, lab in enumerate(MISMATCH)}
    return dict(sorted(out.items(), key=lambda kv: (order[0][kv[0][0]], order[1][kv[0][1]])))


def predicted_first(ev, g: int) -> list:
    """The offline first transition of every contact run under set ``g``, one replay for all
    of them: ``[(time [s] or None, state)]`` in the order of ``ev.contact``."""
    if not ev.contact:
        return []
    Y, Trel = gr.windows(ev.contact, ev.starts)
    rl, rm, rs = ev.metrics.sets[g]
    rp = gr.replay_grid(Y, [rl], [rm], [rs])
    out = []
    for j, (k, code) in enumerate(zip(rp.first_k[0].tolist(), rp.first_state[0].tolist())):
        out.append((None, "A") if k < 0 else (float(ev.starts[j] + Trel[j, k]), "ABC"[code]))
    return out


def first_transition_reruns(ev, by_name, rate: float, per_class: int = 1) -> list:
    """Closed-loop re-runs of a few contact runs under the recommended thresholds: each
    ``{name, class, predicted (t, state), closed-loop (t, state)}`` -- the first transition
    must agree (the approximation of :mod:`.grid` is exact up to it)."""
    from dataclasses import replace

    from robocheck.analyses.arm6r.plant import Plant
    from robocheck.analyses.arm6r.simulator import simulate
    from robocheck.analyses.arm6r.statemachine import Thresholds
    from robocheck.analyses.threshold_roc.runs import robot

    g = ev.best
    th = Thresholds(*(float(x) for x in ev.metrics.sets[g]))
    predicted = predicted_first(ev, g)
    out = []
    for cls in ("mild", "severe", "touch"):
        runs = [j for j, c in enumerate(ev.classes) if c == cls]
        # prefer runs that switch under the set (the transition is what is checked)
        switching = [j for j in runs if predicted[j][1] != "A"]
        picks = (switching if cls != "touch" and switching else runs)[:per_class]
        for j in picks:
            s = by_name[ev.contact[j].name]
            t_pred, s_pred = predicted[j]
            ep = replace(episode_of(s), thresholds=th)
            tr = simulate(Plant.for_episode(robot(), ep), ep, control_rate=rate, seed=s.seed,
                          watch_every=0)
            first = next((x for x in tr.transitions if x.from_state == "A"), None)
            t_cl = None if first is None else float(first.t)
            out.append({"name": s.name, "class": cls, "predicted": [t_pred, s_pred],
                        "closed_loop": [t_cl, "A" if first is None else first.to_state]})
    return out


def batch_against_reference(chunk, records, rate: float, stride: int, count: int = 2) -> dict:
    """The first ``count`` runs of a batched chunk re-run one episode at a time: the largest
    difference of the recorded ``||r||`` [N m]."""
    got = {r.name: r for r in records}
    worst, names = 0.0, []
    for s in chunk.scenarios[:count]:
        if s.name not in got:
            continue
        ref = simulate_one(s, rate, stride)
        if ref.error or len(ref.norm_r) != len(got[s.name].norm_r):
            return {"runs": len(names), "max_difference": math.inf, "names": names + [s.name]}
        worst = max(worst, float(np.max(np.abs(ref.norm_r - got[s.name].norm_r))))
        names.append(s.name)
    return {"runs": len(names), "max_difference": worst, "names": names}


def hours(seconds: float) -> float:
    """Seconds as hours."""
    return seconds / 3600.0


def rule_of_three(free_time: float) -> float:
    """The 95 % upper bound of a rate with no event in ``free_time`` [s], per hour."""
    return 3.0 / free_time * 3600.0 if free_time > 0 else math.inf


__all__ = ["Evidence", "compute", "run_jobs", "grid_sets", "chunks", "simulate_one"]
