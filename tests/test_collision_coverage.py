"""The claims of the statements issue 10 item 2 covers: each verdict rule can come out
false (a planted defect flips it), the spread's ||J_c^T F|| against an independent
route, and short studies run end to end."""

from types import SimpleNamespace

import numpy as np
import pytest

from robocheck.analyses import collision_episodes as ce
from robocheck.analyses.arm6r.robot import HOME, joint_axes, load_robot
from robocheck.analyses.arm6r.statemachine import Thresholds
from robocheck.analyses.collision_episodes import coverage_claims as cc
from robocheck.analyses.core.registry import RunContext, resolve_params
from robocheck.analyses.core.result import Verdict

TH = Thresholds(1.0, 2.0, 6.0)

IMPACT = """name: short-impact
duration: 0.4
expected_states: [A, C]
thresholds: {r_low: 1.0, r_mild: 2.0, r_severe: 6.0}
control: {damping: 10.0}
contacts:
  - {link: tool0, profile: ramp, force: [-322.5, 0.0, -382.0], start: 0.05, rise: 0.00025, hold: 0.001, fall: 0.00025}
"""

QUIET = """name: quiet
duration: 0.3
expected_states: [A]
thresholds: {{r_low: {r_low}, r_mild: 2.0, r_severe: 6.0}}
sensors: {{noise_std: 5.0e-7, velocity_filter_hz: 100}}
"""


def run_file(tmp_path, text, name, **options):
    f = tmp_path / f"{name}.yaml"
    f.write_text(text)
    return ce.run(resolve_params(ce, options={"episodes": str(f), "study_seeds": "1", **options}),
                  RunContext())


def studies_only(tmp_path, text, name, studies, **options):
    """Only the named studies of a one-episode run, as the evidence the claim builders read."""
    from robocheck.analyses.collision_episodes.plan import load_inputs, plan_jobs
    from robocheck.analyses.collision_episodes.worker import run_item

    f = tmp_path / f"{name}.yaml"
    f.write_text(text)
    params = resolve_params(ce, options={"episodes": str(f), "study_seeds": "1", **options})
    _, eps = load_inputs(params)
    plan = plan_jobs(params, eps)
    results = [run_item(s) for s in plan.studies if s.study in studies]
    return SimpleNamespace(
        params=params, episodes=eps,
        studies={st: [r for r in results if r["study"] == st] for st in studies},
        study_bases={st: (None if ep is None else ep.name, d) for st, (ep, d) in plan.study_bases.items()})


def test_severity_verdict_can_hold_and_fail():
    # thresholds (1, 2, 6): separable and inside the bands: holds.  A mild case detected only
    # (1.5) or undetected (0.5) is the exam's detect-and-continue band, no error; a mild case
    # in C (7) or a severe one short of C (5.5) is misclassified; a severe case below a
    # detected mild one (the ranges overlap): does not hold
    assert cc.severity_verdict([(3.0, "mild"), (9.0, "severe")], TH)[0] is Verdict.HOLDS
    assert cc.severity_verdict([(3.0, "mild"), (1.5, "mild"), (0.5, "mild"), (9.0, "severe")],
                               TH)[0] is Verdict.HOLDS
    v, bad, overlap = cc.severity_verdict([(3.0, "mild"), (7.0, "mild"), (9.0, "severe")], TH)
    assert v is Verdict.HOLDS_APPROXIMATELY and bad == [(7.0, "mild")] and not overlap
    v, bad, overlap = cc.severity_verdict([(1.5, "mild"), (0.5, "severe"), (9.0, "severe")], TH)
    assert v is Verdict.HOLDS_APPROXIMATELY and bad == [(0.5, "severe")] and not overlap
    assert cc.severity_verdict([(3.0, "mild"), (2.5, "severe")], TH)[0] is Verdict.DOES_NOT_HOLD


def test_contact_torque_against_the_joint_axes():
    """tau_i = (z_i x (p - o_i)) . F for the revolute joints up to the link, from the axes."""
    robot = load_robot()
    q = np.array(HOME) + 0.1
    F = np.array([1.0, -2.0, 3.0])
    import pinocchio as pin

    data = robot.new_data()
    pin.framesForwardKinematics(robot.model, data, q)
    f = robot.model.getFrameId("forearm_link")
    p = data.oMf[f].act(np.array([0.06, 0.0, 0.1]))
    axes = joint_axes(robot, q)
    tau = [np.cross(z, p - o).dot(F) if i < 3 else 0.0 for i, (o, z) in enumerate(axes)]
    got = cc.contact_torque_norm(robot, q, "forearm_link", (0.06, 0.0, 0.1), F)
    assert got == pytest.approx(np.linalg.norm(tau), rel=1e-12)


def test_kinetic_energy_against_pinocchio():
    """0.5 qdot^T M qdot from the CRBA against Pinocchio's own kinetic energy (RNEA-side)."""
    import pinocchio as pin

    from robocheck.analyses.collision_episodes.claims import kinetic_energies

    robot = load_robot()
    rng = np.random.default_rng(7)
    q = np.array(HOME) + rng.uniform(-1, 1, (5, 6))
    v = rng.uniform(-2, 2, (5, 6))
    data = robot.model.createData()
    ref = [pin.computeKineticEnergy(robot.model, data, qi, vi) for qi, vi in zip(q, v)]
    assert np.allclose(kinetic_energies(robot, q, v), ref, rtol=1e-10, atol=0)


def test_projector_rank_and_a_planted_wrong_projector():
    robot = load_robot()
    q = np.array(HOME)
    trace = SimpleNamespace(state=np.ones(3, np.int8), q=np.array([q, q + 0.05, q - 0.05]))
    out = SimpleNamespace(trace=trace)
    ev = SimpleNamespace(robot=robot, simulated=lambda: [(0, SimpleNamespace(name="b"), {}, out)])
    assert cc.redundancy(ev, every=1).verdict is Verdict.HOLDS

    def full_j(J, M):  # the printed reading with the 6x6 J: I - J^T (J M^-1 J^T)^-1 J M^-1
        Minv = np.linalg.inv(M)
        return np.eye(6) - J.T @ np.linalg.inv(J @ Minv @ J.T) @ J @ Minv

    bad = cc.redundancy(ev, projector=full_j, every=1)
    assert bad.verdict is Verdict.DOES_NOT_HOLD and bad.evidence["ranks"] == [0]


def test_large_k_verdict():
    falling = [(10, 0.6), (50, 0.25), (200, 0.07)]
    assert cc.large_k_verdict(falling, [(100, 0.08)]) == (Verdict.HOLDS, 200)
    assert cc.large_k_verdict(falling, [(100, 0.3)])[0] is Verdict.HOLDS_APPROXIMATELY
    # a residual that ignores K (a planted defect): the gap does not fall
    assert cc.large_k_verdict([(10, 0.3), (50, 0.3), (200, 0.3)], [])[0] is Verdict.DOES_NOT_HOLD


def test_b_to_c_rule():
    ev = SimpleNamespace(studies={"b-to-c": [
        {"ok": True, "factor": "ideal", "value": "exact", "seed": 0, "outcomes": {"metrics": {
            "visited_B": True, "reached_C_from_B": False, "grew_past_r_severe_in_B": True}}},
        {"ok": True, "factor": "stiffness", "value": 10.0, "seed": 0, "outcomes": {"metrics": {
            "visited_B": True, "reached_C_from_B": False, "grew_past_r_severe_in_B": False}}}]})
    rows = cc.b_to_c_rows(ev)
    # grew past r_severe in B and stayed: fails; never grew that far: decides nothing
    assert [r["holds"] for r in rows] == [False, None]
    # reached C from B: a pass only if the true tau_c's response had come up to r_severe
    # (else the switch is spurious: a blow-up, a singularity), and only if the run is valid
    reached = {"visited_B": True, "reached_C_from_B": True, "grew_past_r_severe_in_B": True}
    ev = SimpleNamespace(studies={"b-to-c": [
        {"ok": True, "factor": "ideal", "value": "exact", "seed": 0,
         "outcomes": {"metrics": dict(reached, caused_by_contact=True)}},
        {"ok": True, "factor": "stiffness", "value": 100.0, "seed": 0,
         "outcomes": {"metrics": dict(reached, caused_by_contact=False)}},
        {"ok": True, "factor": "stiffness", "value": 250.0, "seed": 0, "valid": False,
         "violations": ["joint_5 velocity 4.4 rad/s beyond its limit 1.9 at t = 1.013 s"],
         "outcomes": {"metrics": dict(reached, caused_by_contact=True)}}]})
    assert [r["holds"] for r in cc.b_to_c_rows(ev)] == [True, False, None]


def test_law_13_studies_and_a_planted_law_without_g_or_damping(tmp_path, monkeypatch):
    from robocheck.analyses.arm6r import control

    res = run_file(tmp_path, IMPACT, "short-impact")
    g, d, react = res.claim("eq13-gravity"), res.claim("eq13-damping"), res.claim("eq13-reaction")
    assert g.verdict is Verdict.HOLDS and g.evidence["ideal_sensing"]["bias"] > cc.BIAS_MIN
    # 0.35 s in C is too short for d = 2 or 5 to stop: approximately, the ideal run holds
    assert d.verdict in (Verdict.HOLDS, Verdict.HOLDS_APPROXIMATELY)
    # the stronger blows push a joint past its URDF speed limit: those runs do not count, and
    # with fewer than two left the reaction's scaling is undecided, saying why
    assert react.verdict is Verdict.HOLDS or (react.verdict is Verdict.UNDECIDED
                                              and "valid region" in react.finding)
    ideal = next(r for r in d.evidence["runs"] if r["factor"] == "ideal")
    assert ideal.get("holds_if_valid", ideal["holds"]) is True
    assert {t.id for t in res.tables} >= {"robustness-eq13-gravity", "robustness-eq13-damping"}
    # direct-severe: the widened force sweep shows both sides of the one-period condition
    runs = res.claim("direct-severe").evidence["sweeps"]["force_scale"]
    sweep = {r["value"]: r.get("holds_if_valid", r["holds"]) for r in runs}
    assert sweep[3.0] is True and False in sweep.values()

    class NoGravity(control.ToolController):
        def law_c(self, g, r, qdot, M):  # law (13) without g, passed off as the printed law
            return control.law_c(0 * g, r, self.reaction_gain, qdot, self.damping, M)

    class NoDamping(control.ToolController):
        def law_c(self, g, r, qdot, M):  # the damping knob ignored
            return control.law_c(g, r, self.reaction_gain, qdot, 0.0, M)

    monkeypatch.setitem(control.CONTROLLERS, "tool", NoGravity)
    bad = cc.gravity_cancelled(studies_only(tmp_path, IMPACT, "short-impact", ("eq13", "eq13-nog")))
    assert bad.verdict is Verdict.DOES_NOT_HOLD and bad.evidence["ideal_sensing"]["bias"] < 0.01
    monkeypatch.setitem(control.CONTROLLERS, "tool", NoDamping)
    bad = cc.damping_tradeoff(studies_only(tmp_path, IMPACT, "short-impact", ("damping",)))
    assert bad.verdict is Verdict.DOES_NOT_HOLD


def test_floor_and_linearisation_with_planted_defects(tmp_path, monkeypatch):
    from robocheck.analyses.arm6r import control

    ok = studies_only(tmp_path, QUIET.format(r_low=1.0), "quiet", ("floor", "linear"))
    floor = cc.r_low_floor(ok)
    # smooth free motion stays below r_low; a step of the desired pose (the linearisation
    # study, no contact) is judged against the same r_low, run by run
    steps = floor.evidence["pose_steps"]
    assert steps and all(r["peak_norm_r"] > 0 for r in steps)
    over = [r for r in steps if r["peak_norm_r"] >= 1.0]
    assert floor.verdict is (Verdict.HOLDS_APPROXIMATELY if over else Verdict.HOLDS)
    assert ("holds for smooth motion only" in floor.finding) == bool(over)
    assert all(r["floor"] < 1.0 for r in floor.evidence["runs"] if r["factor"] in ("ideal", "realistic"))
    lin = cc.exact_linearisation(ok)
    assert lin.evidence["ideal_sensing"]["relative_deviation"] < cc.LINEAR_TOL
    assert lin.evidence["order_in_dt"] > 0.8  # the gap is the sampling's: it shrinks with dt
    # r_low below the measured noise floor: the claim fails
    low = cc.r_low_floor(studies_only(tmp_path, QUIET.format(r_low=0.02), "quiet", ("floor",)))
    assert low.verdict is Verdict.DOES_NOT_HOLD

    class HalfInertia(control.ToolController):
        def law_a(self, M, n, tau_f, J, jdqd, e, edot, xd_ddot):
            return control.law_a(0.5 * M, n, tau_f, J, jdqd, e, edot, xd_ddot, self.kp, self.kd)

    monkeypatch.setitem(control.CONTROLLERS, "tool", HalfInertia)
    bad = cc.exact_linearisation(studies_only(tmp_path, QUIET.format(r_low=1.0), "quiet", ("linear",)))
    assert bad.verdict is Verdict.DOES_NOT_HOLD


def test_studies_zero_leaves_the_studied_coverage_claims_undecided(tmp_path):
    res = run_file(tmp_path, IMPACT, "short-impact", studies="0")
    for cid in ("eq13-gravity", "eq13-damping", "eq13-reaction", "r-low-floor", "eq11-linear",
                "b-to-c", "eq10-large-k"):
        c = res.claim(cid)
        assert c.verdict is Verdict.UNDECIDED, cid


def test_null_space_claim_tells_a_reaction_from_a_gravity_collapse():
    """eq12-null-space: the printed law against tau_0 = 0.  Drift that goes away without
    tau_0 is the reaction (holds); drift that stays, or a run that leaves its limits in B,
    is not (does not hold), read at the moment the region was left."""
    def result(law, drift, valid=True, t_invalid=None):
        curve = [[1.0 + 0.1 * i, drift * i / 10, 0.2 * i] for i in range(11)]
        m = {"states": "A B A", "visited_B": True, "t_enter_B": 1.0, "drift_curve": curve,
             "orientation_drift_B_rad": drift, "peak_speed_B": 2.0, "position_error_B_m": 1e-3,
             "elbow_travel_B_rad": 0.1}
        return {"study": "drift", "factor": "law", "value": law, "seed": 0, "ok": True,
                "outcomes": {"metrics": m}, "valid": valid, "t_invalid": t_invalid,
                "violations": [] if valid else ["joint_5 position -2.41 rad beyond its limit -2 at t = 1.5 s"]}

    def claim(*results):
        ev = SimpleNamespace(params={"studies": 1}, studies={"drift": list(results)},
                             study_bases={"drift": ("hover", 3.0)})
        return cc.null_space_behaviour(ev)

    reaction = claim(result("printed", 0.5), result("tau_0 = 0", 0.05))
    assert reaction.verdict is Verdict.HOLDS and reaction.evidence["gravity_share"] == pytest.approx(0.1)
    sag = claim(result("printed", 0.5), result("tau_0 = 0", 0.45))
    assert sag.verdict is Verdict.DOES_NOT_HOLD and "gravity collapse" in sag.finding
    out = claim(result("printed", 2.0, False, 1.5), result("tau_0 = 0", 0.05))
    p = next(n for n in out.evidence["runs"] if n["law"] == "printed")
    assert out.verdict is Verdict.DOES_NOT_HOLD and p["after_entering_B_s"] == pytest.approx(0.5)
    assert p["whole_B_drift_rad"] == 2.0 and "beyond its limit" in p["violations"][0] and p["valid"] is False
    assert p["drift_rad"] == pytest.approx(1.0)  # the drift when it left the region, not after
    before = claim(result("printed", 2.0, False, 0.5), result("tau_0 = 0", 0.05))
    assert before.verdict is Verdict.UNDECIDED


def test_retreat_of_an_arm_that_does_not_move_or_moves_along_the_push():
    """The contact point's retreat after entering C: zero for an arm held still; for a
    motion of joint 1 alone, the tool point's displacement by the joint's own kinematics."""
    import pinocchio as pin

    from robocheck.analyses.arm6r.episodes import ContactSpec
    from robocheck.analyses.collision_episodes.claims import retreat

    robot = load_robot()
    n, dt = 400, 1e-3
    q = np.tile(np.array(HOME, float), (n, 1))
    state = np.zeros(n, dtype=np.int8)
    state[100:] = 2
    c = ContactSpec(link="tool0", profile="ramp", force=(0.0, 10.0, 0.0))
    still = retreat(robot, SimpleNamespace(t=np.arange(n) * dt, dt=dt, state=state, q=q), c)
    assert still["away_at_window_m"] == 0.0 and still["max_away_m"] == 0.0
    q = q.copy()
    q[100:, 0] += np.linspace(0.0, 0.2, n - 100)  # joint 1 turns 0.2 rad in C
    moved = retreat(robot, SimpleNamespace(t=np.arange(n) * dt, dt=dt, state=state, q=q), c)
    data = robot.model.createData()
    f = robot.model.getFrameId("tool0")
    ends = []
    for k in (100, n - 1):
        pin.framesForwardKinematics(robot.model, data, q[k])
        ends.append(data.oMf[f].translation.copy())
    assert moved["away_at_end_m"] == pytest.approx((ends[1] - ends[0])[1], abs=1e-12)


def test_law_independence_and_jacobian_claims_can_fail():
    """r-law-independent fails when one law's residual leaves (10) by more than the
    tolerance; jacobian-nonsingular fails when an episode's own motion nears a singularity."""
    from robocheck.analyses.arm6r.episodes import parse_episode

    ep = parse_episode({"name": "e", "duration": 1.0, "expected_states": ["A"],
                        "thresholds": {"r_low": 1.0, "r_mild": 2.0, "r_severe": 6.0}}, "test")

    def drift(law, gap):
        m = {"states": "A B A", "visited_B": True, "t_enter_B": 0.5, "drift_curve": [[0.5, 0.1, 1.0]],
             "orientation_drift_B_rad": 0.1, "peak_speed_B": 1.0, "residual_gap_curve": [[0.0, 0.0], [1.0, gap]],
             "peak_tau_c": 2.0}
        return {"study": "drift", "factor": "law", "value": law, "seed": 0, "ok": True,
                "outcomes": {"metrics": m}, "valid": True, "t_invalid": None, "violations": [],
                "min_sigma": 0.2, "min_sigma_p": 0.3}

    def ev(gaps, sigma=0.2):
        rec = {"audit": {"singularity": {"watched": True, "min_sigma": sigma, "min_sigma_t": 0.3,
                                         "max_abs_pitch": 0.5, "pitch_margin_rad": 1.07}}}
        out = SimpleNamespace(ok=True)
        return SimpleNamespace(params={"studies": 1}, episodes=[ep], study_bases={"drift": ("e", None)},
                               studies={"drift": [drift(f"law {i}", g) for i, g in enumerate(gaps)]},
                               simulated=lambda: [(0, ep, rec, out)])

    tol = ep.audit.residual_tolerance
    assert cc.law_independence(ev([1e-4, 0.5 * tol])).verdict is Verdict.HOLDS
    assert cc.law_independence(ev([1e-4, 2 * tol])).verdict is Verdict.DOES_NOT_HOLD
    assert cc.jacobian_nonsingular(ev([1e-4])).verdict is Verdict.HOLDS
    assert cc.jacobian_nonsingular(ev([1e-4], sigma=0.001)).verdict is Verdict.DOES_NOT_HOLD


def test_spherical_wrist_claim_on_a_spherical_and_an_offset_wrist():
    """The built-in arm's wrist axes meet at one point; a UR5's do not (its wrist_2 axis is
    offset from wrist_1's by the link length d5 ~ 0.09 m): the claim says so for each."""
    from robocheck.analyses.arm6r.robot import robot_file, wrist_centre_distance
    from robocheck.analyses.collision_episodes.claims import spherical_wrist

    lwr = spherical_wrist(SimpleNamespace(spherical_distance=wrist_centre_distance(load_robot(), HOME)))
    assert lwr.verdict is Verdict.HOLDS
    ur5 = load_robot(robot_file("ur5")[0])
    d = wrist_centre_distance(ur5, np.zeros(6))
    assert d > 0.01
    assert spherical_wrist(SimpleNamespace(spherical_distance=d)).verdict is Verdict.DOES_NOT_HOLD
