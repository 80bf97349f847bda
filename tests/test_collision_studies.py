"""The studies behind the Exercise 2 verdicts: the deciding rule, the closed form of
(11)'s error dynamics, a planted defect the study must find, and claims that are
never dropped."""

import math
from types import SimpleNamespace

import numpy as np
import pytest

from robocheck.analyses import collision_episodes as ce
from robocheck.analyses.collision_episodes import studies
from robocheck.analyses.core.registry import RunContext, resolve_params
from robocheck.analyses.core.result import Verdict

SHORT = """name: short-study
duration: 0.5
expected_states: [A, B, A]
thresholds: {r_low: 1.0, r_mild: 2.0, r_severe: 6.0}
sensors: {noise_std: 5.0e-7, velocity_filter_hz: 300}
contacts:
  - {link: forearm_link, point: [0.06, 0, 0.1], profile: ramp, force: [0, 0, -10], start: 0.05, rise: 0.05, hold: 0.1, fall: 0.05}
"""


def rows(*pairs):
    return [{"factor": f, "value": v, "holds": h} for f, v, h in pairs]


def test_decide_states_the_verdict_with_its_conditions():
    v, cond, _ = studies.decide(rows(("ideal", "exact", True), ("realistic", "as given", True),
                                     ("seed", 0, True), ("seed", 1, True)))
    assert v is Verdict.HOLDS and "holds in 2 of 2 noise seeds" in cond
    v, cond, _ = studies.decide(rows(("ideal", "exact", True), ("seed", 0, False), ("seed", 1, True),
                                     ("velocity_filter_hz", 50.0, False),
                                     ("velocity_filter_hz", 300.0, True)))
    assert v is Verdict.HOLDS_APPROXIMATELY
    assert cond == ("holds with ideal sensing; holds in 1 of 2 noise seeds; velocity filter [Hz]: "
                    "holds for 300, fails for 50")
    v, cond, _ = studies.decide(rows(("ideal", "exact", False), ("speed_scale", 0.0, True)))
    assert v is Verdict.DOES_NOT_HOLD and cond.startswith("fails with ideal sensing")
    assert studies.decide(rows(("ideal", "exact", None)))[0] is Verdict.UNDECIDED
    assert studies.decide([])[0] is Verdict.UNDECIDED


def test_closed_form_error_against_hand_solutions():
    t = np.linspace(0, 2, 9)
    # e'' + e = 0 from e(0) = 1, e'(0) = 0: cos t;  e'' + 4 e' + 4 e = 0 from 1, 0: (1 + 2t) e^-2t
    got = studies.closed_form_error(np.array([1.0, 1.0]), np.array([0.0, 0.0]),
                                    np.array([1.0, 4.0]), np.array([0.0, 4.0]), t)
    assert got[:, 0] == pytest.approx(np.cos(t), abs=1e-12)
    assert got[:, 1] == pytest.approx((1 + 2 * t) * np.exp(-2 * t), abs=1e-12)


@pytest.mark.parametrize("kp, kd", [((400.0, 100.0), (40.0, 20.0)),   # the episodes' (critical)
                                     ((400.0, 100.0), (10.0, 60.0)),   # under- and overdamped
                                     ((1600.0, 2.0), (79.999, 2.0 * math.sqrt(2.0) + 1e-9))])
def test_closed_form_error_is_the_matrix_exponential(kp, kd):
    """The closed form against scipy's expm of the companion matrix, per time."""
    from scipy.linalg import expm

    rng = np.random.default_rng(1)
    e0, edot0 = rng.normal(size=2) * 0.01, rng.normal(size=2) * 0.1
    t = np.arange(0, 50) * 0.01
    want = np.array([[(expm(np.array([[0.0, 1.0], [-kp[i], -kd[i]]]) * s)
                       @ np.array([e0[i], edot0[i]]))[0] for i in range(2)] for s in t])
    got = studies.closed_form_error(e0, edot0, np.array(kp), np.array(kd), t)
    assert np.max(np.abs(got - want)) <= 1e-12 * (np.max(np.abs(e0)) + np.max(np.abs(edot0)))


def test_study_plan_has_ideal_realistic_seeds_and_one_factor_sweeps(tmp_path):
    f = tmp_path / "short-study.yaml"
    f.write_text(SHORT)
    params = resolve_params(ce, options={"episodes": str(f), "study_seeds": "4"})
    from robocheck.analyses.collision_episodes.plan import load_inputs, plan_jobs

    _, eps = load_inputs(params)
    plan = plan_jobs(params, eps)
    eq12 = [s for s in plan.studies if s.study == "eq12"]
    factors = [s.factor for s in eq12]
    assert factors.count("ideal") == 1 and factors.count("realistic") == 1 and factors.count("seed") == 4
    # the method's factors are swept with ideal sensing (the exam's continuous-time statement
    # first); the sensing's own factors, the realistic run and the seeds with the episode's
    sensing = ("velocity_filter_hz", "noise_std", "realistic", "seed")
    assert all(s.job.ideal_sensors == (s.factor not in sensing) for s in eq12)
    assert {s.factor for s in eq12 if s.job.ideal_sensors} == {"ideal", "observer_gain", "r_low", "law"}
    assert len({s.job.seed for s in eq12 if s.factor == "seed"}) == 4
    # one factor at a time: a filter run differs from the base only in its filter
    base = next(s for s in eq12 if s.factor == "realistic").job.episode
    f50 = next(s for s in eq12 if s.factor == "velocity_filter_hz" and s.value == 50.0).job.episode
    assert f50.sensors.velocity_filter_hz == 50.0 and f50.control == base.control
    assert base.control.law_b == "printed"
    # no study where the suite lacks its event: no start in motion, no A -> C here
    assert not [s for s in plan.studies if s.study in ("eq9", "direct")]


def test_shared_runs_give_what_each_job_gives_alone(tmp_path):
    """The plan's jobs that simulate the same run share one simulation (cut to each one's
    length): every study result and episode outcome is the one its own run gives."""
    from robocheck.analyses.collision_episodes.plan import load_inputs, plan_jobs, share_runs
    from robocheck.analyses.collision_episodes.plan import Batch
    from robocheck.analyses.collision_episodes.worker import run_batch, run_item

    f = tmp_path / "short-study.yaml"
    f.write_text(SHORT)
    params = resolve_params(ce, options={"episodes": str(f), "study_seeds": "2"})
    _, eps = load_inputs(params)
    plan = plan_jobs(params, eps)
    items = list(plan.jobs) + list(plan.studies)
    runs = share_runs(items)
    assert sorted(i for r in runs for i in r.index) == list(range(len(items)))
    assert len(runs) < len(items)  # e.g. the study's realistic run is the episode's own
    # longest first; within a run, one episode, seed, sensing, controller
    assert [r.steps for r in runs] == sorted((r.steps for r in runs), reverse=True)
    shared = [s for s in runs if len(s.items) > 1]
    assert shared
    for run in shared:
        for item, got in zip(run.items, run_batch(Batch((run,), 0.0))[0]):
            alone = run_item(item)
            if isinstance(alone, dict):  # a study job: its outcomes
                assert got == alone
            else:  # an episode: its audit, metrics and figure
                assert (got.audit, got.metrics, got.figure_svg) == (alone.audit, alone.metrics,
                                                                   alone.figure_svg)
                assert np.array_equal(got.trace.q, alone.trace.q)


def _short_run(tmp_path, **options):
    f = tmp_path / "short-study.yaml"
    f.write_text(SHORT)
    return ce.run(resolve_params(ce, options={"episodes": str(f), "study_seeds": "2", **options}),
                  RunContext())


def test_a_planted_defect_in_law_b_is_found_by_the_study(tmp_path, monkeypatch):
    """The printed law B replaced by one that applies no torque at all (the arm falls
    under gravity, 1/2 g t^2 = 5 cm in 0.1 s): the study must find the position lost in B
    with ideal sensing, so eq12-task-space-compensation cannot hold; the printed law keeps
    the position but its runs leave the joint limits, and the claim says so (undecided)."""
    from robocheck.analyses.arm6r import control

    res = _short_run(tmp_path)
    good = res.claim("eq12-task-space-compensation")
    # the printed law keeps the position but its self-motion leaves the URDF's joint limits
    # (the null space has no gravity compensation): that run decides nothing, and says why
    ideal = good.evidence["ideal_sensing"]
    assert ideal["holds"] is None and ideal["holds_if_valid"] is True and ideal["valid"] is False
    assert any("beyond its limit" in v for v in ideal["violations"])
    assert good.verdict is Verdict.UNDECIDED and "left the valid region" in good.evidence["conditions"]
    # the law with both of the tool's departures stays inside, and keeps the position
    both = next(r for r in good.evidence["sweeps"]["law"] if r["value"] == "tool (both)")
    assert both["valid"] is True and both["holds"] is True
    assert len(good.evidence["seeds"]) == 2 and good.evidence["sweeps"]["velocity_filter_hz"]
    assert any(t.id == "robustness-eq12-task-space-compensation" for t in res.tables)

    class Limp(control.PrintedController):
        def law_b(self, M, n, tau_f, Jp, jpdqd, ep, epdot, pd_ddot, r, p):
            zero = np.zeros(6)
            return control.LawB(zero, zero, np.linalg.inv(M), np.eye(3))

    monkeypatch.setitem(control.CONTROLLERS, "printed", Limp)
    bad = _short_run(tmp_path).claim("eq12-task-space-compensation")
    assert bad.verdict not in (Verdict.HOLDS, Verdict.HOLDS_APPROXIMATELY)
    limp = bad.evidence["ideal_sensing"]
    assert limp.get("holds_if_valid", limp["holds"]) is False
    assert bad.evidence["ideal_sensing"]["position_error_B_m"] > \
        good.evidence["ideal_sensing"]["position_error_B_m"]


def test_the_decay_study_finds_eq10_exact_with_ideal_sensing(tmp_path):
    """(9) => (10) is exact in continuous time: with exact signals the decay rate after the
    contact is K = 50 /s (the default observer gain) to within 1 %."""
    decay = _short_run(tmp_path).claim("eq10-decay")
    rates = decay.evidence["ideal_sensing"]["decay_rates"]
    assert rates == pytest.approx([50.0] * 3, rel=0.01)
    assert {r["value"] for r in decay.evidence["sweeps"]["observer_gain"]} == {20.0, 50.0, 100.0}
    k100 = next(r for r in decay.evidence["sweeps"]["observer_gain"] if r["value"] == 100.0)
    assert k100["max_relative_rate_error"] is not None


def test_claims_without_evidence_are_undecided_and_listed(tmp_path):
    f = tmp_path / "quiet.yaml"
    f.write_text("name: quiet\nduration: 0.2\nexpected_states: [A]\n"
                 "thresholds: {r_low: 1.0, r_mild: 2.0, r_severe: 6.0}\n")
    res = ce.run(resolve_params(ce, options={"episodes": str(f), "studies": "0"}), RunContext())
    ids = [c.id for c in res.claims]
    for cid in ("eq12-task-space-compensation", "eq12-reflex-cycle", "eq9-initial-momentum",
                "eq10-decay", "eq11-recovery", "direct-severe", "hysteresis", "eq13-stop",
                "detect-before-switch", "eq10-first-order", "eq12-projector"):
        assert cid in ids, cid
    undecided = {c.id: c.finding for c in res.claims if c.verdict is Verdict.UNDECIDED}
    assert "studies = 0" in undecided["eq10-decay"] and undecided["hysteresis"]
    assert not math.isnan(len(undecided))


def _close(got, want, path="") -> list:
    """Where two study results differ: numbers beyond 1e-6 relative (1e-9 absolute), any
    other value at all."""
    if isinstance(want, dict):
        if set(got) != set(want):
            return [f"{path}: keys {sorted(set(got) ^ set(want))}"]
        return [d for k in want for d in _close(got[k], want[k], f"{path}.{k}")]
    if isinstance(want, (list, tuple)):
        if len(got) != len(want):
            return [f"{path}: length {len(got)} != {len(want)}"]
        return [d for i, (g, w) in enumerate(zip(got, want)) for d in _close(g, w, f"{path}[{i}]")]
    if isinstance(want, float) and not isinstance(want, bool):
        ok = (math.isnan(want) and math.isnan(got)) or abs(got - want) <= 1e-9 + 1e-6 * abs(want)
        return [] if ok else [f"{path}: {got!r} != {want!r}"]
    return [] if got == want else [f"{path}: {got!r} != {want!r}"]


def test_batched_runs_give_what_each_run_gives_alone():
    """The study runs the report simulates in lockstep batches: every study's outcomes
    from a batch are the ones each run gives alone (a batch of one), one batch per study of the built-in suite (A B A cycles, a blow to C,
    springs, controller variants, ideal sensing, cut durations)."""
    from robocheck.analyses.collision_episodes.plan import (batch_runs, load_inputs,
                                                            plan_jobs, share_runs)
    from robocheck.analyses.collision_episodes.plan import Batch
    from robocheck.analyses.collision_episodes.worker import run_batch

    params = resolve_params(ce, options={"study_seeds": "2"})
    _, eps = load_inputs(params)
    plan = plan_jobs(params, eps)
    items = list(plan.jobs) + list(plan.studies)
    batches = batch_runs(share_runs(items), size=3)
    assert sorted(i for b in batches for r in b.runs for i in r.index) == list(range(len(items)))
    audited = {id(j) for j in plan.jobs if j.audit}

    def n_audited(b):
        return sum(id(it) in audited for r in b.runs for it in r.items)

    # the cheapest batches that between them run every study and an audited episode,
    # so the test stays short
    chosen, seen = [], set()
    for b in sorted((b for b in batches if len(b.runs) > 1), key=lambda b: b.cost):
        studies_in = {it.study for r in b.runs for it in r.items if hasattr(it, "study")}
        if studies_in - seen or (n_audited(b) and not any(n_audited(c) for c in chosen)):
            chosen.append(b)
            seen |= studies_in
    assert {"eq12", "decay", "direct", "floor", "b-to-c", "damping"} <= seen
    assert any(n_audited(b) for b in chosen)
    # runs of several lengths share a batch
    assert any(len({r.job.samples() for r in b.runs}) > 1 for b in chosen)
    for b in chosen:
        for run, got in zip(b.runs, run_batch(b)):
            want = run_batch(Batch((run,), 0.0))[0]
            assert len(got) == len(want)
            for g, w in zip(got, want):
                g, w = _outcome(g), _outcome(w)
                assert not _close(g, w), (run.job.episode.name, _close(g, w))


def _outcome(out):
    """A study's result as it is; an episode's outcome as its audits, metrics and whether
    it was drawn (the trace itself: tests/test_batch_trace.py)."""
    if isinstance(out, dict):
        return out
    if not out.ok:
        return {"ok": False, "error": out.error}
    return {"ok": True, "audit": out.audit, "metrics": out.metrics,
            "drawn": out.figure_svg is not None}


def test_an_invalid_run_never_decides():
    # a sweep run that failed but left the valid region: it neither fails the claim nor
    # counts in the seeds; the conditions say how many runs left and why
    rows = [{"factor": "ideal", "value": "exact", "holds": True, "valid": True},
            {"factor": "seed", "value": 0, "seed": 0, "holds": True, "valid": True},
            {"factor": "seed", "value": 1, "seed": 1, "holds": False, "valid": False,
             "violations": ["joint_2 velocity 3 rad/s beyond its limit 1.9 at t = 1.000 s"]},
            {"factor": "velocity_filter_hz", "value": 50.0, "holds": False, "valid": False,
             "violations": ["joint_5 position -2.4 rad beyond its limit -2 at t = 1.200 s"]}]
    v, cond, _ = studies.decide(rows)
    assert v is Verdict.HOLDS  # counting the two invalid failures would make it approximate
    assert "holds in 1 of 1 noise seeds" in cond and "2 of 4 runs left the valid region" in cond
    assert "joint_2 velocity" in cond
    # the ideal run itself invalid: undecided, with its reason
    rows[0].update(valid=False, violations=["near a kinematic singularity at t = 0.500 s"])
    v, cond, _ = studies.decide(rows)
    assert v is Verdict.UNDECIDED and "ideal-sensing run left the valid region" in cond
    # rows_of keeps an invalid run's numbers but voids its outcome
    res = [{"factor": "ideal", "value": "exact", "seed": 0, "ok": True, "valid": False,
            "violations": ["x"], "outcomes": {"c": {"holds": True, "metric": 1.5}}}]
    row = studies.rows_of(res, "c")[0]
    assert row["holds"] is None and row["holds_if_valid"] is True and row["metric"] == 1.5


def test_run_validity_reads_the_urdf_limits_and_the_singularity():
    from dataclasses import replace

    import pinocchio as pin

    from robocheck.analyses.arm6r.audit import SINGULAR_SIGMA, run_validity
    from robocheck.analyses.arm6r.episodes import BUILTIN_DIR, load_episode
    from robocheck.analyses.arm6r.plant import Plant
    from robocheck.analyses.arm6r.robot import load_robot
    from robocheck.analyses.arm6r.simulator import simulate

    robot = load_robot()
    ep = load_episode(BUILTIN_DIR / "mild-forearm-contact.yaml")
    tr = simulate(Plant.for_episode(robot, ep), ep, duration=0.3, watch_every=0)
    assert run_validity(tr, robot)["valid"] is True
    # a joint twice as fast as its URDF limit (Pinocchio's reading of the file) at one sample
    limit = float(robot.model.velocityLimit[2])
    qdot = tr.qdot.copy()
    qdot[100, 2] = 2 * limit
    out = run_validity(replace(tr, qdot=qdot), robot)
    assert out["valid"] is False and len(out["violations"]) == 1
    assert f"{2 * limit:.3g} rad/s beyond its limit {limit:.3g}" in out["violations"][0]
    # a configuration where J_p loses rank (found here with Pinocchio): the run is invalid
    data = robot.model.createData()
    best = min((float(np.linalg.svd(pin.computeFrameJacobian(
        robot.model, data, np.array([0, q2, q3, 0, q5, 0]), robot.ee_id,
        pin.LOCAL_WORLD_ALIGNED)[:3], compute_uv=False)[-1]), q2, q3, q5)
        for q2 in np.linspace(-1.5, 1.5, 31) for q3 in np.linspace(-1.5, 1.5, 31) for q5 in (0.0, 0.5))
    assert best[0] < SINGULAR_SIGMA
    q = tr.q.copy()
    q[50:] = [0, best[1], best[2], 0, best[3], 0]
    out = run_validity(replace(tr, q=q, qdot=0 * tr.qdot, tau=0 * tr.tau), robot)
    assert out["valid"] is False and "kinematic singularity" in out["violations"][-1]
    assert out["min_sigma_p"] < SINGULAR_SIGMA


def _decay_trace(r0, floor, K=50.0, dt=1e-3):
    """A synthetic run: quiet ||r|| (noise up to ``floor``), a contact, then r0 e^(-K t)
    on top of the same noise."""
    rng = np.random.default_rng(3)
    n, k1, k2 = 800, 300, 400
    t = np.arange(n) * dt
    tau_c = np.zeros((n, 6))
    tau_c[k1:k2, 0] = 1.0
    norm_r = floor * rng.uniform(0.0, 1.0, n)
    norm_r[k1:k2] = r0
    norm_r[k2:] += r0 * np.exp(-K * (t[k2:] - t[k2]))
    ep = SimpleNamespace(control=SimpleNamespace(observer_gain=np.full(6, K)))
    return SimpleNamespace(t=t, dt=dt, tau_c=tau_c, norm_r=norm_r), ep


def test_the_decay_is_measured_above_the_noise_floor_only():
    """Far above the floor all three time constants give the rate K; a decay that starts
    nearer the floor keeps only the time constants where the floor moves the rate by less
    than half the tolerance, and one too close to it decides nothing (and says why)."""
    from robocheck.analyses.collision_episodes.studies import decay_outcome

    high = decay_outcome(*_decay_trace(100.0, 0.01))["eq10-decay"]
    assert high["time_constants"] == [1, 2, 3] and high["holds"] is True
    assert high["decay_rates"] == pytest.approx([50.0] * 3, rel=0.01)
    assert 0.009 < high["noise_floor"] <= 0.01
    # the floor 0.1 may move the rate over m time constants by 0.1 / (m y): within half the
    # 5 % tolerance needs y = 20 e^-m >= 0.1 / (m 0.025): m = 1 (7.4 >= 4), 2 (2.7 >= 2), not 3
    mid = decay_outcome(*_decay_trace(20.0, 0.1))["eq10-decay"]
    assert mid["time_constants"] == [1, 2]
    low = decay_outcome(*_decay_trace(0.4, 0.1))["eq10-decay"]
    assert low["holds"] is None and "noise floor" in low["reason"]
