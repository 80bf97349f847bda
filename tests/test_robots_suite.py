"""The built-in suite, unchanged, on third-party arms (UR5, UR10, Kinova Jaco2 from
example-robot-data): the states that physics predicts, on shortened runs.

Free motion with encoder noise stays in A (no contact: nothing to detect); a 500 N
blow on the end effector reaches C (its joint torque is tens of N m, far above
r_severe); a 6 N push on the forearm reaches B and, once released, returns to A
(the residual follows the contact torque, which the thresholds' scale puts
between r_mild and r_severe on each arm).
"""

from dataclasses import replace

import numpy as np
import pytest

from robocheck.analyses.arm6r.episodes import BUILTIN_DIR
from robocheck.analyses.collision_episodes.plan import load_inputs, plan_jobs
from robocheck.analyses.collision_episodes.worker import run_job
from robocheck.analyses.core.registry import load, resolve_params

# episode -> simulated time [s]: past the contact (and the return to A) only
EPISODES = {"free-motion-noise": 0.6, "severe-ee-impact": 0.7, "mild-forearm-contact": 1.3}


def run_suite(robot):
    paths = [str(BUILTIN_DIR / f"{name}.yaml") for name in EPISODES]
    params = resolve_params(load("collision-episodes"),
                            options={"robot": robot, "episodes": paths, "studies": "0"})
    rob, episodes = load_inputs(params)
    plan = plan_jobs(params, episodes, quantities_only=True)
    out = {}
    for job in plan.jobs[:plan.n_episodes]:
        res = run_job(replace(job, audit=False, duration=EPISODES[job.episode.name]))
        assert res.ok, res.error
        out[job.episode.name] = (job.episode, res.trace)
    return rob, out


def visited(trace):
    return ["A"] + [t.to_state for t in trace.transitions]


@pytest.fixture(scope="module", params=["ur5", "ur10", "jaco"])
def suite(request):
    return request.param, *run_suite(request.param)


def test_the_suite_runs_on_the_arm_with_its_own_links_and_home(suite):
    name, robot, runs = suite
    ep, trace = runs["mild-forearm-contact"]
    assert ep.contacts[0].link in robot.links and ep.contacts[0].site == "forearm"
    m = robot.model
    q = trace.q
    assert np.all(q >= m.lowerPositionLimit - 1e-9) and np.all(q <= m.upperPositionLimit + 1e-9)


def test_free_motion_stays_in_A(suite):
    _, _, runs = suite
    ep, trace = runs["free-motion-noise"]
    assert visited(trace) == ["A"]
    assert trace.norm_r.max() < ep.thresholds.r_low


def test_a_severe_impact_reaches_C(suite):
    _, _, runs = suite
    ep, trace = runs["severe-ee-impact"]
    seq = visited(trace)
    assert seq[-1] == "C" and seq[:1] == ["A"]
    assert trace.norm_r.max() > ep.thresholds.r_severe


def test_a_mild_contact_reaches_B_and_returns_to_A(suite):
    _, _, runs = suite
    ep, trace = runs["mild-forearm-contact"]
    assert visited(trace) == ["A", "B", "A"]
    # B while the push holds, only then: the switch to B is inside the contact's window
    to_b = trace.transitions[0]
    c = ep.contacts[0]
    assert c.start < to_b.t < c.t_end


def expected_states_hold(expected, seq) -> bool:
    """The visited sequence against an episode's ``expected_states`` (a final '...': a prefix)."""
    if expected[-1] == "...":
        return seq[:len(expected) - 1] == list(expected[:-1]) and len(seq) > len(expected) - 1
    return seq == list(expected)


@pytest.mark.parametrize("robot", ["lwr6r", "ur5", "ur10", "jaco"])
def test_the_whole_built_in_suite_gives_its_expected_states_with_honest_audits(robot):
    """Every episode at full length: A; A B A; A B C; A C; the hysteresis pair; the
    mismatch and the start in motion, each with every audit passed (limits, singularity
    watch, residual, control, replay) -- or, where the robot's profile says the episode's
    premise cannot be met, failing an audit and named with a reason (a few s per robot)."""
    from robocheck.analyses.collision_episodes.plan import robot_setup

    params = resolve_params(load("collision-episodes"), options={"robot": robot, "studies": "0"})
    _, episodes = load_inputs(params)
    not_applicable = robot_setup(params)[1].not_applicable
    plan = plan_jobs(params, episodes, quantities_only=True)
    wrong, failed = {}, {}
    for job in plan.jobs[:plan.n_episodes]:
        res = run_job(replace(job, audit=True))
        seq = visited(res.trace) if res.ok else [res.error]
        if not expected_states_hold(job.episode.expected_states, seq):
            wrong[job.episode.name] = (job.episode.expected_states, seq)
        if not (res.ok and res.audit["passed"]):
            failed[job.episode.name] = res.error if not res.ok else \
                [k for k, v in res.audit.items() if isinstance(v, dict) and v.get("passed") is False]
    assert len(plan.jobs[:plan.n_episodes]) == 9 and not wrong, wrong
    # only the episodes the profile declares not applicable fail an audit, and they do
    assert set(failed) == set(not_applicable), failed
    assert robot != "jaco" or set(not_applicable) == {"severe-ee-impact"}


# --- honest audits: the fixes of the reference blow and the amplitudes ----------------

def audited(robot, name, duration):
    """One built-in episode on ``robot``, audited, cut to ``duration`` [s]."""
    params = resolve_params(load("collision-episodes"),
                            options={"robot": robot, "studies": "0",
                                     "episodes": [str(BUILTIN_DIR / f"{name}.yaml")]})
    _, episodes = load_inputs(params)
    job = plan_jobs(params, episodes, quantities_only=True).jobs[0]
    res = run_job(replace(job, audit=True, duration=duration))
    assert res.ok, res.error
    return job.episode, res


@pytest.mark.parametrize("robot", ["ur5", "ur10"])
def test_the_blow_goes_straight_to_C_within_every_limit(robot):
    """The blow, turned onto this arm's derived direction, jumps the band (A -> C) and
    leaves every joint within its velocity limit (it spun the UR10's wrist_1 to 4.1 rad/s,
    limit 3.2, along the built-in arm's direction)."""
    ep, res = audited(robot, "severe-ee-impact", 0.7)
    assert visited(res.trace) == ["A", "C"]
    assert res.audit["limits"]["passed"], res.audit["limits"]["violations"]
    assert res.audit["residual"]["passed"]
    # the speeds against Pinocchio's own model's limits, not the audit's reading of them
    import pinocchio as pin

    from robocheck.analyses.arm6r.robot import robot_file
    vmax = pin.buildModelFromUrdf(str(robot_file(robot)[0])).velocityLimit
    assert np.all(np.abs(res.trace.qdot) <= vmax + 1e-9)


def test_the_blow_on_ur10_is_the_profile_direction_and_scale():
    from robocheck.analyses.arm6r.episodes import load_episode
    from robocheck.analyses.arm6r.profile import load_profile_for

    p = load_profile_for("ur10")
    (u, scale) = p.impact
    f = np.array(load_episode(BUILTIN_DIR / "severe-ee-impact.yaml", p).contacts[0].force)
    # the file's 500 N blow, turned onto u and scaled
    assert np.linalg.norm(f) == pytest.approx(500.0 * scale, rel=1e-3)
    assert f / np.linalg.norm(f) == pytest.approx(np.array(u) / np.linalg.norm(u), abs=1e-9)
    lwr = load_episode(BUILTIN_DIR / "severe-ee-impact.yaml", load_profile_for("lwr6r"))
    assert lwr.contacts[0].force == (-322.5, 0.0, -382.0)  # the built-in arm's, as written


def test_start_in_motion_on_the_jaco_stays_within_its_velocity_limits():
    """The episode's own amplitudes are scaled by the Jaco's amplitude scale (0.5): at the
    file's amplitudes joint 6 started at 1.02 rad/s, past its 0.84 rad/s limit."""
    ep, res = audited("jaco", "start-in-motion", 1.2)
    assert ep.trajectory.amplitude == pytest.approx((0.03, 0.025, -0.02, 0.0, 0.075, 0.075))
    assert visited(res.trace) == ["A"] and res.audit["limits"]["passed"], res.audit["limits"]


def test_the_jaco_blow_is_not_applicable_and_says_why():
    """No blow meets the premise within the Jaco's velocity limits: the profile says so,
    and the simulation agrees (the blow itself exceeds a limit); its checks are undecided."""
    from types import SimpleNamespace

    from robocheck.analyses.arm6r.profile import load_profile_for
    from robocheck.analyses.collision_episodes import narrative
    from robocheck.analyses.collision_episodes.checks import episode_checks
    from robocheck.analyses.collision_episodes.compute import episode_record

    reason = load_profile_for("jaco").not_applicable["severe-ee-impact"]
    assert "velocity limit" in reason
    ep, res = audited("jaco", "severe-ee-impact", 0.6)
    assert not res.audit["limits"]["passed"]
    rec = episode_record(ep, res, 10, reason)
    checks = episode_checks(rec, res)
    assert any(c.passed is False for c in checks)
    marked = narrative.not_applicable_checks(checks, SimpleNamespace(records=[rec]))
    assert all(c.passed is None and c.evidence["reason"].startswith("not applicable on this robot")
               for c in marked)
    assert {c.evidence["measured_passed"] for c in marked} == {c.passed for c in checks}


@pytest.mark.parametrize("name,duration", [("push-below-mild", 1.7), ("hover-hysteresis", 2.6)])
def test_the_ur10_residual_stays_within_half_its_band(name, duration):
    """The UR10's encoder noise, weighted by its inertia, through the 300 Hz filter of these
    episodes, reached 0.65-0.71 N m against a tolerance of 0.59 (half the band at scale 1.18);
    with the thresholds following that noise floor (scale 1.74, forces raised with them) the
    residual audit passes and the states are the expected ones."""
    ep, res = audited("ur10", name, duration)
    rs = res.audit["residual"]
    assert rs["passed"] and rs["tolerance"] == pytest.approx(0.5 * 1.74)
    assert visited(res.trace) == list(ep.expected_states)
    assert res.trace.norm_r.max() > ep.thresholds.r_low  # the contact is detected


def test_the_derived_ur10_scale_follows_its_fast_noise_floor():
    from robocheck.analyses.arm6r import derive
    from robocheck.analyses.arm6r.profile import BAND_NOISE_MARGIN, load_profile_for

    p = load_profile_for("ur10")
    scale, note = derive.threshold_scale(p.robot, p)
    floor_fast = derive.noise_floor(p.robot, p, derive.NOISE_RUN_FAST)
    # half the scaled 1 N m band is BAND_NOISE_MARGIN noise floors; the shipped profile agrees
    assert 0.5 * scale >= BAND_NOISE_MARGIN * floor_fast * (1 - 5e-3)
    assert scale == p.threshold_scale == 1.74 and "300 Hz" in note


def test_the_jaco_self_motion_damping_keeps_hover_hysteresis_within_its_limits():
    """In B the forearm push drove the Jaco2's self-motion (0.5 rad of orientation error by
    B -> A, then 1.6 rad/s, limit 0.63, to correct it); the self-motion damping scaled by the
    velocity limits (the built-in arm's 1.9 rad/s over the Jaco2's slowest) keeps every
    audit, the limits and the residual, passing."""
    import pinocchio as pin

    from robocheck.analyses.arm6r.profile import load_profile_for
    from robocheck.analyses.arm6r.robot import robot_file

    vj = pin.buildModelFromUrdf(str(robot_file("jaco")[0])).velocityLimit
    assert load_profile_for("jaco").null_damping == pytest.approx(20.0 * 1.9 / vj.min(), rel=2e-3)
    assert load_profile_for("ur10").null_damping == 20.0  # faster joints than the built-in arm
    ep, res = audited("jaco", "hover-hysteresis", 2.9)
    assert ep.control.null_damping == load_profile_for("jaco").null_damping
    assert visited(res.trace) == ["A", "B", "A"]
    assert res.audit["limits"]["passed"], res.audit["limits"]["violations"]
    assert res.audit["residual"]["passed"] and res.audit["control"]["passed_A"]


def test_the_ur3_thresholds_sit_above_its_mismatched_model_floor():
    """On the UR3 the suite's 20 % friction and 1 % mass error raised ||r|| to 0.96 N m,
    above r_mild at the torque-ratio scale 0.452 (A B A B ...); the derived scale keeps r_low
    MISMATCH_MARGIN times that floor up, and model-mismatch stays in A with its audits."""
    from robocheck.analyses.arm6r.profile import MISMATCH_MARGIN, load_profile_for

    ep, res = audited("ur3", "model-mismatch", 2.0)
    assert load_profile_for("ur3").threshold_scale == 1.16
    assert visited(res.trace) == ["A"] and res.audit["passed"]
    assert res.trace.norm_r.max() * MISMATCH_MARGIN <= ep.thresholds.r_low * 1.05
