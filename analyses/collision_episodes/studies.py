"""Studies: the runs that decide the contested Exercise 2 verdicts (issue 10).

A verdict on the official solution rests on a study, never on one run:

* ``ideal`` -- exact ``q`` and ``qdot`` (no quantisation, noise or
  differentiation): isolates the law or the observer from the sensing;
* ``realistic`` -- the episode's own sensing, its own seed;
* ``seed`` -- ``study_seeds`` noise seeds at the episode's noise level (or
  :data:`SEED_NOISE` if the episode has none);
* one-factor-at-a-time sweeps of the knobs the statement depends on
  (:data:`SWEEPS`: velocity-filter cut-off, K, thresholds, noise, the law's
  departures, impact force, start speed, PD gains).

Each run is a :class:`StudyJob`; the worker simulates it and reduces its
trace to small outcomes by :data:`OUTCOMES` (so only numbers travel back).
:func:`decide` turns the rows of one claim into a verdict with its
conditions and a robustness table.  The jobs go through ``ctx.map`` with
the episodes; nothing here creates a pool.

>>> rows = [{"factor": "ideal", "value": "exact", "holds": True},
...         {"factor": "velocity_filter_hz", "value": 50, "holds": False},
...         {"factor": "velocity_filter_hz", "value": 300, "holds": True}]
>>> v, cond = decide(rows)[:2]
>>> str(v), cond
('holds approximately', 'holds with ideal sensing; velocity filter [Hz]: holds for 300, fails for 50')
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

#: the noise std [rad] of the seed runs when the episode itself has none
SEED_NOISE = 5e-7
#: relative error of the decay rate, and of the recovery against its closed form, that still holds
DECAY_TOL = 0.05
#: a decay rate is measured over m time constants only where the run's noise floor
#: (:func:`noise_floor`) can move it by at most this share of DECAY_TOL: an additive floor
#: delta on the expected value y shifts the rate measured over m time constants by about
#: delta / (m y) of K, so the expected value must be at least delta / (m NOISE_SHARE DECAY_TOL)
NOISE_SHARE = 0.5
RECOVERY_TOL = 0.1
#: the one-factor-at-a-time sweeps of each study: (factor, values)
SWEEPS = {
    "eq12": (("velocity_filter_hz", (0.0, 50.0, 100.0, 300.0, 1000.0)),
             ("observer_gain", (10.0, 20.0, 50.0, 100.0)),
             ("r_low", (0.25, 0.5, 1.0, 1.5)),
             ("noise_std", (0.0, 5e-7, 2e-6)),
             ("law", ("printed", "printed + null damping", "printed + null gravity compensation",
                      "tool (both)"))),
    "decay": (("velocity_filter_hz", (0.0, 100.0, 300.0, 1000.0)),
              ("observer_gain", (20.0, 50.0, 100.0)),
              ("noise_std", (0.0, 5e-7, 2e-6))),
    "eq9": (("speed_scale", (0.0, 0.02, 0.1, 0.3, 1.0)),
            ("observer_gain", (10.0, 50.0, 100.0))),
    "direct": (("force_scale", (0.3, 0.35, 0.5, 0.7, 1.0, 1.5, 2.0, 3.0)),
               ("observer_gain", (20.0, 50.0, 100.0))),
    "recovery": (("velocity_filter_hz", (0.0, 100.0, 300.0)),
                 ("noise_std", (0.0, 5e-7, 2e-6)),
                 ("gain_scale", (0.5, 1.0, 2.0))),
}
#: the claims each study decides
STUDY_CLAIMS = {"eq12": ("eq12-reflex-cycle", "eq12-task-space-compensation"),
                "decay": ("eq10-decay",), "eq9": ("eq9-initial-momentum",),
                "direct": ("direct-severe",), "recovery": ("eq11-recovery",)}
#: how a factor reads in conditions and tables
FACTOR_NAMES = {"velocity_filter_hz": "velocity filter [Hz]", "observer_gain": "K [1/s]",
                "r_low": "r_low [N m]", "noise_std": "encoder noise [rad]", "law": "law B",
                "speed_scale": "start speed (x the episode's)", "force_scale": "impact force (x the episode's)",
                "gain_scale": "K_P, K_D (x s^2, x s)", "seed": "noise seed", "ideal": "ideal sensing",
                "realistic": "the episode's sensing", "damping": "damping d of law (13) [1/s]",
                "stiffness": "wall stiffness [N/m]", "control_rate": "control rate [Hz]",
                "step_scale": "desired-pose step (x 1 cm, 0.02 rad)",
                "mismatch_part": "model error"}
_LAWS = {"printed": ("printed", 0.0, 0.0), "printed + null damping": ("tool", 20.0, 0.0),
         "printed + null gravity compensation": ("tool", 0.0, 1.0), "tool (both)": ("tool", 20.0, 1.0)}


@dataclass(frozen=True)
class StudyJob:
    """One run of a study: ``factor`` set to ``value`` on the study's base episode."""

    study: str
    factor: str
    value: Any
    job: Any  # a plan.Job, simulated unaudited (its ``duration`` may cut the episode short)


def variant(ep, factor: str, value):
    """The episode with one factor changed (see :data:`SWEEPS`)."""
    from robocheck.analyses.arm6r.statemachine import Thresholds

    s, c = ep.sensors, ep.control
    if factor == "seed":
        return replace(ep, sensors=replace(s, noise_std=s.noise_std or SEED_NOISE))
    if factor in ("velocity_filter_hz", "noise_std"):
        return replace(ep, sensors=replace(s, **{factor: float(value)}))
    if factor == "observer_gain":
        return replace(ep, control=replace(c, observer_gain=(float(value),) * 6))
    if factor == "r_low":
        th = ep.thresholds
        return replace(ep, thresholds=Thresholds(float(value), max(th.r_mild, 1.01 * value), th.r_severe))
    if factor == "law":
        law, damping, comp = _LAWS[value]
        return replace(ep, control=replace(c, law_b=law, null_damping=damping,
                                           null_gravity_compensation=comp))
    if factor == "speed_scale":
        tr = ep.trajectory
        if value == 0:
            return replace(ep, trajectory=replace(tr, mode="rest"))
        return replace(ep, trajectory=replace(tr, amplitude=tuple(value * a for a in tr.amplitude)))
    if factor == "force_scale":
        return replace(ep, contacts=tuple(replace(x, force=tuple(value * f for f in x.force))
                                          for x in ep.contacts))
    if factor == "gain_scale":
        return replace(ep, control=replace(c, kp=tuple(value ** 2 * k for k in c.kp),
                                           kd=tuple(value * k for k in c.kd)))
    return ep  # ideal, realistic


def plan_studies(params, base: dict, job_for) -> list[StudyJob]:
    """The study jobs: for each study whose base episode exists (``base[study]``, an
    episode and a duration) and one of whose claims the exam pack states
    (:data:`STUDY_CLAIMS`), the ideal run, the realistic run, the seeds, the sweeps.

    ``job_for(episode, seed, ideal, duration)`` makes the :class:`.plan.Job`.
    """
    from robocheck.analyses.collision_episodes.plan import episode_seed
    from robocheck.analyses.exams.method import method

    stated = method().statements
    n_seeds = int(params["study_seeds"])
    out = []
    for study, (ep, duration) in base.items():
        if ep is None or not any(c in stated for c in STUDY_CLAIMS.get(study, ())):
            continue
        seed0 = episode_seed(params["seed"], ep.name)
        out.append(StudyJob(study, "ideal", "exact", job_for(ep, seed0, True, duration)))
        out.append(StudyJob(study, "realistic", "as given", job_for(ep, seed0, False, duration)))
        for i in range(n_seeds):
            out.append(StudyJob(study, "seed", i, job_for(
                variant(ep, "seed", i), episode_seed(params["seed"] + 1 + i, ep.name), False, duration)))
        for factor, values in SWEEPS[study]:
            for v in values:
                out.append(StudyJob(study, factor, v, job_for(
                    variant(ep, factor, v), seed0, sweep_sensing(factor) == "ideal", duration)))
    return out


#: the factors that are the sensing itself: swept with the episode's sensing
SENSING_FACTORS = ("velocity_filter_hz", "noise_std")


def sweep_sensing(factor: str) -> str:
    """The sensing a sweep of ``factor`` runs with: a factor of the method (a gain, a force,
    a threshold, the law) with ideal sensing, so it is judged on the exam's continuous-time
    statement first; a factor of the sensing with the episode's sensing.  (The ideal,
    realistic and seed runs say what the sensing changes.)"""
    return "episode" if factor in SENSING_FACTORS else "ideal"


# -- outcomes: a trace reduced to the numbers of each claim ------------------------


def _visited(trace):
    from robocheck.analyses.arm6r.statemachine import visited

    return visited(trace.states())


def eq12_outcome(trace, ep) -> dict:
    """The A-B-A cycle, and the position kept in B while the orientation drifts."""
    import numpy as np

    from robocheck.analyses.collision_episodes.plan import POSITION_TOLERANCE_B

    seq = _visited(trace)
    inB = trace.state == 1
    ep_err = np.linalg.norm(trace.e[:, :3], axis=1)
    eo = np.max(np.abs(trace.e[:, 3:]), axis=1)
    pos = float(ep_err[inB].max()) if inB.any() else None
    drift = float(eo[inB].max()) if inB.any() else None
    # how far the arm moved in the null space while in B: the elbow (joint 3) travel
    elbow = float(np.ptp(trace.q[inB, 2])) if inB.any() else None
    return {
        "eq12-reflex-cycle": {"holds": seq == ["A", "B", "A"], "states": " ".join(seq[:8])
                              + (f" ... ({len(seq) - 1} switches)" if len(seq) > 8 else ""),
                              "switches": len(seq) - 1},
        "eq12-task-space-compensation": {"holds": None if pos is None else pos < POSITION_TOLERANCE_B,
                                         "position_error_B_m": pos, "orientation_drift_B_rad": drift,
                                         "elbow_travel_B_rad": elbow},
    }


def end_of_contact(trace) -> int:
    """The first sample with tau_c = 0 after the last contact."""
    import numpy as np

    tc = np.linalg.norm(trace.tau_c, axis=1)
    nz = np.nonzero(tc > 1e-9)[0]
    return int(nz[-1]) + 1 if nz.size else 0


def noise_floor(trace, K: float) -> float:
    """The quiet ``||r||`` of a run [N m]: the 95th percentile before its first contact,
    past the start's transient (5 time constants 1/K); 0 with fewer than 10 such samples."""
    import numpy as np

    tc = np.linalg.norm(trace.tau_c, axis=1)
    touch = np.nonzero(tc > 1e-9)[0]
    k1 = int(touch[0]) if touch.size else len(trace.t)
    k0 = int(round(5.0 / (K * trace.dt)))
    quiet = trace.norm_r[k0:k1]
    return float(np.percentile(quiet, 95)) if quiet.size >= 10 else 0.0


def decay_outcome(trace, ep) -> dict:
    """||r|| 1, 2, 3 time constants after the contact ends, against e^-K t: each only where
    the run's noise floor moves the rate by at most ``NOISE_SHARE`` of the tolerance (below
    that the ratio measures the sensing, not eq. (10)); undecided if none does."""
    import numpy as np

    K = float(np.min(ep.control.observer_gain))
    k_end = end_of_contact(trace)
    lag = int(round(1.0 / (K * trace.dt)))
    if k_end == 0 or k_end + 3 * lag >= len(trace.t):
        return {"eq10-decay": {"holds": None, "reason": "too few samples after the contact"}}
    r0 = float(trace.norm_r[k_end])
    floor = noise_floor(trace, K)
    ms = [m for m in (1, 2, 3) if r0 * math.exp(-m) * m * NOISE_SHARE * DECAY_TOL >= floor]
    base = {"K": K, "norm_r_at_end": r0, "noise_floor": floor,
            "t_contact_end": float(trace.t[k_end]), "time_constants": ms}
    if not ms:
        return {"eq10-decay": {"holds": None, **base, "decay_rates": [],
                               "reason": f"‖r‖ at the contact's end ({r0:.2g} N m) is too close "
                                         f"to the noise floor ({floor:.2g} N m) to measure a "
                                         f"decay rate within {100 * DECAY_TOL:g} %"}}
    ratios = [float(trace.norm_r[k_end + m * lag]) / r0 for m in ms]
    rates = [-math.log(max(x, 1e-300)) / (m / K) for m, x in zip(ms, ratios)]
    err = max(abs(rate - K) / K for rate in rates)
    return {"eq10-decay": {"holds": err <= DECAY_TOL, **base, "decay_rates": rates,
                           "max_relative_rate_error": err}}


def eq9_outcome(trace, ep) -> dict:
    """The printed residual (no p(0)) at t = 0 against r_low: a false collision or not."""
    from robocheck.analyses.arm6r.statemachine import replay, visited

    th = ep.thresholds
    shadow = trace.norm_r_no_initial_momentum
    seq = visited(["A"] + replay(shadow, th, ep.b_to_a))
    r0 = float(shadow[0])
    return {"eq9-initial-momentum": {"holds": r0 < th.r_low, "norm_r0_without_p0": r0,
                                     "states_without_p0": " ".join(seq[:6]),
                                     "states_with_p0": " ".join(_visited(trace))}}


def direct_outcome(trace, ep) -> dict:
    """The first switch out of A: straight to C, or through B; and the one-period prediction.

    The prediction replays the state machine on the first-order response (10) of the
    true contact torque (each period's mean, so a pulse shorter than a period counts
    whole): direct if that response leaves A for C, i.e. it rises across
    [r_mild, r_severe) within one period.  ``holds`` is None when the run never
    reaches C (not a severe collision).
    """
    import numpy as np

    from robocheck.analyses.arm6r.audit import period_mean_response
    from robocheck.analyses.arm6r.statemachine import replay

    th = ep.thresholds
    first = next((x for x in trace.transitions if x.from_state == "A"), None)
    K = float(np.min(ep.control.observer_gain))
    needed = (th.r_severe - th.r_mild) / (K * trace.dt)
    mean = trace.tau_c_mean if trace.tau_c_mean is not None else trace.tau_c
    # the peak of the sampled torque or of its period means: a blow shorter than a period
    # may fall between two samples and still deliver its whole momentum
    peak = float(max(np.linalg.norm(trace.tau_c, axis=1).max(), np.linalg.norm(mean, axis=1).max()))
    ref = np.linalg.norm(period_mean_response(mean, trace.observer_gain, trace.dt), axis=1)
    rise = float(np.max(np.diff(ref))) if len(ref) > 1 else 0.0
    predicted = next((s for s in replay(ref, th, ep.b_to_a) if s != "A"), None) == "C"
    reached_c = any(x.to_state == "C" for x in trace.transitions)
    holds = None if not reached_c else (first.to_state == "C")
    return {"direct-severe": {"holds": holds, "states": " ".join(_visited(trace)),
                              "peak_tau_c_N_m": peak, "tau_c_needed_N_m": needed,
                              "largest_one_period_rise_N_m": rise,
                              "predicted_direct": predicted}}


def closed_form_error(e0, edot0, kp, kd, t):
    """``e(t)`` of ``e'' + K_D e' + K_P e = 0`` per component from ``e(0), e'(0)``
    (shapes (m,), (m,), (m,), (m,), (n,) -> (n, m)).

    The first row of the matrix exponential of each 2x2 companion matrix
    ``A = [[0, 1], [-k_P, -k_D]]``, in closed form: with ``l = -k_D / 2`` and
    ``d = k_D^2 / 4 - k_P``, ``e(t) = e^(l t) (c(t) e0 + s(t) (e'0 - l e0))`` where
    ``c, s = cosh(m t), sinh(m t) / m`` (``m = sqrt(d)``, overdamped), ``cos(w t),
    sin(w t) / w`` (``w = sqrt(-d)``, underdamped) or ``1, t`` (critically damped,
    ``d = 0``: the gains of every episode); the same numbers as ``scipy.linalg.expm``
    to rounding (a test holds them to 1e-12), in a few array operations instead of a
    matrix exponential per time.

    >>> import numpy as np
    >>> closed_form_error(np.array([1.0]), np.array([0.0]), np.array([4.0]), np.array([4.0]),
    ...                   np.array([0.5])).round(6).tolist()   # critically damped: (1 + 2t) e^-2t
    [[0.735759]]
    >>> closed_form_error(np.array([1.0, 1.0]), np.array([0.0, 0.0]), np.array([1.0, 2.0]),
    ...                   np.array([0.0, 3.0]), np.array([np.pi])).round(6).tolist()
    [[-1.0, 0.08456]]

    (undamped: ``cos t``; overdamped with roots -1, -2: ``2 e^-t - e^-2t``).
    """
    import numpy as np

    e0, edot0 = np.asarray(e0, float), np.asarray(edot0, float)
    kp, kd = np.asarray(kp, float), np.asarray(kd, float)
    t = np.asarray(t, float)[:, None]
    lam = -0.5 * kd
    d = 0.25 * kd * kd - kp
    root = np.sqrt(np.abs(d))
    safe = np.where(root > 0, root, 1.0)
    with np.errstate(over="ignore", invalid="ignore"):
        x = root * t
        c = np.where(d > 0, np.cosh(x), np.where(d < 0, np.cos(x), 1.0))
        s = np.where(d > 0, np.sinh(x) / safe, np.where(d < 0, np.sin(x) / safe, t))
    return np.exp(lam * t) * (c * e0 + s * (edot0 - lam * e0))


def recovery_outcome(trace, ep) -> dict:
    """After B -> A, the task error against the closed form of (11)'s error dynamics."""
    import numpy as np

    from robocheck.analyses.collision_episodes.plan import RECOVERY_WINDOW

    ks = [x.k for x in trace.transitions if x.from_state == "B" and x.to_state == "A"]
    window = int(round(RECOVERY_WINDOW / trace.dt))
    if not ks or ks[-1] + window >= len(trace.t) or np.any(trace.state[ks[-1]:ks[-1] + window] != 0):
        return {"eq11-recovery": {"holds": None, "reason": "no B → A followed by a stay in A"}}
    k = ks[-1]
    e = trace.e[k:k + window]
    edot0 = (trace.e[k + 1] - trace.e[k - 1]) / (2 * trace.dt)
    idx = np.arange(0, window, 10)
    cf = closed_form_error(e[0], edot0, np.asarray(ep.control.kp), np.asarray(ep.control.kd),
                           idx * trace.dt)
    scale = float(np.max(np.abs(e[0]))) or 1.0
    dev = float(np.max(np.abs(e[idx] - cf))) / scale
    return {"eq11-recovery": {"holds": dev <= RECOVERY_TOL, "relative_deviation": dev,
                              "error_at_switch": float(np.linalg.norm(e[0])),
                              "error_after_window": float(np.linalg.norm(e[-1])),
                              "t_B_to_A": float(trace.t[k])}}


OUTCOMES = {"eq12": eq12_outcome, "decay": decay_outcome, "eq9": eq9_outcome,
            "direct": direct_outcome, "recovery": recovery_outcome}


# -- deciding -----------------------------------------------------------------------


def _fmt(v) -> str:
    if isinstance(v, float):
        return f"{v:g}"
    return str(v)


def decide(rows: list[dict]):
    """``(verdict, conditions, table rows)`` of one claim's study rows.

    Each row has ``factor``, ``value``, ``holds`` (True, False or None) and ``valid``: a run
    that left the valid region (``valid`` False) counts as undecided, and the conditions
    say how many did.  Undecided if the ideal run is (or is invalid); does not hold if the
    ideal run fails;
    holds if every decided run holds; else holds approximately, with the
    conditions: the seeds' count and, per swept factor, the values where it
    holds and where it fails.
    """
    from robocheck.analyses.core.result import Verdict

    invalid = [r for r in rows if r.get("valid") is False]
    rows = void_invalid([dict(r) for r in rows])  # (a copy: the caller's rows stay as they are)
    ideal = next((r for r in rows if r["factor"] == "ideal"), None)
    parts = []
    if ideal is not None and ideal.get("valid") is False:
        verdict = Verdict.UNDECIDED
        parts.append("undecided: the ideal-sensing run left the valid region ("
                     + "; ".join(ideal.get("violations", [])[:2]) + ")")
    elif ideal is None or ideal["holds"] is None:
        verdict = Verdict.UNDECIDED
        parts.append("undecided with ideal sensing")
    else:
        parts.append(("holds" if ideal["holds"] else "fails") + " with ideal sensing")
        decided = [r["holds"] for r in rows if r["holds"] is not None]
        verdict = (Verdict.DOES_NOT_HOLD if not ideal["holds"] else
                   Verdict.HOLDS if all(decided) else Verdict.HOLDS_APPROXIMATELY)
    real = next((r for r in rows if r["factor"] == "realistic"), None)
    if real is not None and real["holds"] is not None:
        parts.append(("holds" if real["holds"] else "fails") + " with the episode's sensing")
    elif real is not None and real.get("valid") is not False and real.get("reason"):
        parts.append(f"undecided with the episode's sensing ({real['reason']})")
    seeds = [r for r in rows if r["factor"] == "seed" and r.get("valid") is not False]
    if seeds:
        ok = sum(1 for r in seeds if r["holds"])
        n = sum(1 for r in seeds if r["holds"] is not None)
        parts.append(f"undecided in all {len(seeds)} noise seeds" if n == 0 else
                     f"holds in {ok} of {n} noise seeds" + (
                         f" ({len(seeds) - n} undecided)" if n < len(seeds) else ""))
    table = []
    for r in rows:
        if r["factor"] == "seed":
            continue
        table.append(r)
    factors = []
    for r in rows:
        if r["factor"] not in ("ideal", "realistic", "seed") and r["factor"] not in factors:
            factors.append(r["factor"])
    for f in factors:
        fr = [r for r in rows if r["factor"] == f]
        good = [_fmt(r["value"]) for r in fr if r["holds"]]
        bad = [_fmt(r["value"]) for r in fr if r["holds"] is False]
        open_ = [_fmt(r["value"]) for r in fr if r["holds"] is None and r.get("valid") is not False
                 and r.get("reason")]
        label = FACTOR_NAMES.get(f, f) + (" (ideal sensing)" if all(
            r.get("ideal_sensors") for r in fr) else "")
        text = label + ": " + ", ".join(
            x for x in ((f"holds for {', '.join(good)}" if good else ""),
                        (f"fails for {', '.join(bad)}" if bad else ""),
                        (f"undecided for {', '.join(open_)}" if open_ else "")) if x)
        if good or bad or open_:
            parts.append(text)
    if invalid:
        first = invalid[0]
        parts.append(f"{len(invalid)} of {len(rows)} runs left the valid region and do not count "
                     f"(first: {FACTOR_NAMES.get(first['factor'], first['factor'])} "
                     f"{_fmt(first['value'])}: {(first.get('violations') or ['?'])[0]})")
    return verdict, "; ".join(parts), table


def void_invalid(rows: list[dict]) -> list[dict]:
    """``rows`` with the outcome of every invalid run (``valid`` False) set to undecided
    (``holds`` None), the outcome it would have had kept as ``holds_if_valid``: what its row
    shows, never what decides (in place; returns ``rows``)."""
    for r in rows:
        if r.get("valid") is False:
            if r.get("holds") is not None or "holds_if_valid" not in r:
                r["holds_if_valid"] = r.get("holds")
            r["holds"] = None
    return rows


def valid_rows(rows: list[dict]) -> list[dict]:
    """The rows of runs that stayed in the valid region (the ones that may decide)."""
    return [r for r in rows if r.get("valid") is not False]


def rows_of(results: list[dict], claim: str) -> list[dict]:
    """One claim's rows (factor, value, holds, ``valid`` and ``violations``, and its numbers)
    from the study results.  An invalid run keeps its numbers (shown in its row) but never
    decides: :func:`decide` and :func:`valid_rows` leave it out."""
    out = []
    for res in results:
        o = res["outcomes"].get(claim) if res["ok"] else None
        row = {"factor": res["factor"], "value": res["value"], "seed": res["seed"],
               "holds": None if o is None else o.get("holds"),
               "valid": res.get("valid", res["ok"]), "violations": list(res.get("violations", ())),
               "ideal_sensors": bool(res.get("ideal_sensors", False)), "t_invalid": res.get("t_invalid")}
        if o:
            row.update({k: v for k, v in o.items() if k != "holds"})
        else:
            row["error"] = res.get("error", "")
        out.append(row)
    return void_invalid(out)


def robustness_table(claim: str, rows: list[dict], metric: str, heading: str):
    """The Table of one claim: factor, value, outcome, and one metric per run;
    the seeds folded into one row (count holding, range of the metric)."""
    from robocheck.analyses.core.result import Table

    def outcome(h):
        return {True: "holds", False: "fails", None: "undecided"}[h]

    out = []
    for r in rows:
        if r["factor"] == "seed":
            continue
        m = r.get(metric)
        out.append({"factor": FACTOR_NAMES.get(r["factor"], r["factor"]), "value": _fmt(r["value"]),
                    "outcome": outcome(r["holds"]), "metric": _metric(m)})
    seeds = [r for r in rows if r["factor"] == "seed"]
    if seeds:
        vals = [r.get(metric) for r in seeds if isinstance(r.get(metric), (int, float))]
        ok = sum(1 for r in seeds if r["holds"])
        out.insert(2 if len(out) >= 2 else len(out), {
            "factor": FACTOR_NAMES["seed"], "value": f"{len(seeds)} seeds",
            "outcome": f"holds in {ok}/{len(seeds)}",
            "metric": (f"{_metric(min(vals))} .. {_metric(max(vals))}" if vals else "")})
    return Table(f"robustness-{claim}", f"Robustness of {claim}",
                 [("factor", "factor"), ("value", "value"), ("outcome", "outcome"), ("metric", heading)],
                 out, f"One factor at a time from the study's base episode; {heading}.")


def _metric(m) -> str:
    if m is None:
        return ""
    if isinstance(m, bool):
        return str(m)
    if isinstance(m, float):
        return f"{m:.3g}"
    return str(m)
