"""The built-in suite, unchanged, on third-party arms (UR3, UR5, UR10, Kinova Jaco2 from
example-robot-data): the states that physics predicts, first on shortened runs, then the
whole suite with every audit.

Free motion with encoder noise stays in A (no contact: nothing to detect); a blow on the
end effector reaches C (its momentum, delivered within half a control period, lifts the
residual past r_severe at the next sample); a 6 N push on the forearm reaches B and, once
released, returns to A (the residual follows the contact torque, which the thresholds'
scale puts between r_mild and r_severe on each arm).
"""

from dataclasses import replace

import numpy as np
import pytest

from robocheck.analyses.arm6r.episodes import BUILTIN_DIR
from robocheck.analyses.collision_episodes.plan import load_inputs, plan_jobs
from robocheck.analyses.collision_episodes.worker import run_item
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
        res = run_item(replace(job, audit=False, duration=EPISODES[job.episode.name]))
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


#: the arms of the issue's "done when": every episode, every audit passed, nothing excused
DONE_WHEN = ["lwr6r", "ur5", "ur10", "jaco"]


def suite_outcomes(robot):
    """Every episode of the built-in suite on ``robot``, whole and audited:
    ``(profile, {name: (expected, visited)} of wrong states, {name: failed audits}, {name:
    limits audit} where it was not decided, {name: result})``."""
    from robocheck.analyses.collision_episodes.plan import robot_setup

    params = resolve_params(load("collision-episodes"), options={"robot": robot, "studies": "0"})
    _, episodes = load_inputs(params)
    plan = plan_jobs(params, episodes, quantities_only=True)
    assert len(plan.jobs[:plan.n_episodes]) == len(list(BUILTIN_DIR.glob("*.yaml")))
    wrong, failed, undecided, results = {}, {}, {}, {}
    for job in plan.jobs[:plan.n_episodes]:
        res = results[job.episode.name] = run_item(replace(job, audit=True))
        seq = visited(res.trace) if res.ok else [res.error]
        if not expected_states_hold(job.episode.expected_states, seq):
            wrong[job.episode.name] = (job.episode.expected_states, seq)
        if not (res.ok and res.audit["passed"]):
            failed[job.episode.name] = res.error if not res.ok else \
                [k for k, v in res.audit.items() if isinstance(v, dict) and v.get("passed") is False]
        elif res.audit["limits"]["passed"] is not True:  # the limits are always exercised
            undecided[job.episode.name] = res.audit["limits"]
    return robot_setup(params)[1], wrong, failed, undecided, results


@pytest.mark.parametrize("robot", DONE_WHEN)
def test_the_whole_built_in_suite_gives_its_expected_states_with_honest_audits(robot):
    """Every episode at full length: A; A B A; A B C; A C; the hysteresis pair; the
    mismatch and the start in motion, each with every audit passed (limits, singularity
    watch, residual, control, replay), none declared not applicable (a few s per robot)."""
    profile, wrong, failed, undecided, _ = suite_outcomes(robot)
    assert profile.not_applicable == {}
    assert not wrong, wrong
    assert not failed and not undecided, (failed, undecided)


def test_the_ur3_passes_every_audit_but_its_wrist_speed_after_the_growing_contact():
    """The UR3 (not in the issue's list): every state as expected and every audit passed,
    the blow included, but growing-contact's: when the wall's push reaches r_severe (24 N),
    about 1.4 N m of it is on wrist_2, whose inverse inertia is ~300 1/(kg m^2); the C
    reaction K_r r alone adds K_r r_5 / K of momentum to it, ~4 rad/s against a 3.2 rad/s
    limit, and the wall's release more.  Known and reported, not excused: the profile
    declares nothing not applicable, so the episode fails its limits audit."""
    import pinocchio as pin

    from robocheck.analyses.arm6r.robot import robot_file

    profile, wrong, failed, undecided, results = suite_outcomes("ur3")
    assert profile.not_applicable == {} and not wrong and not undecided, (wrong, undecided)
    assert failed == {"growing-contact": ["limits"]}, failed
    res = results["growing-contact"]
    m = pin.buildModelFromUrdf(str(robot_file("ur3")[0]))
    over = np.abs(res.trace.qdot) > m.velocityLimit
    joints = {m.names[int(j) + 1] for j in np.nonzero(over.any(axis=0))[0]}
    assert joints <= {"wrist_1_joint", "wrist_2_joint", "wrist_3_joint"} and joints
    # past the limit only in C, after the wall's push reached r_severe
    t_c = next(t.t for t in res.trace.transitions if t.to_state == "C")
    assert res.trace.t[over.any(axis=1)].min() > t_c


# --- honest audits: the fixes of the reference blow and the amplitudes ----------------

def audited(robot, name, duration, **options):
    """One built-in episode on ``robot``, audited, cut to ``duration`` [s] (None: whole)."""
    params = resolve_params(load("collision-episodes"),
                            options={**({"robot": robot} if robot else {}), "studies": "0", **options,
                                     "episodes": [str(BUILTIN_DIR / f"{name}.yaml")]})
    _, episodes = load_inputs(params)
    job = plan_jobs(params, episodes, quantities_only=True).jobs[0]
    res = run_item(replace(job, audit=True, duration=duration))
    assert res.ok, res.error
    return job.episode, res


@pytest.mark.parametrize("robot", ["ur3", "ur5", "ur10", "jaco"])
def test_the_blow_goes_straight_to_C_within_every_limit(robot):
    """The blow, turned onto this arm's derived direction with its derived impulse, delivered
    within half a control period, jumps the band in one period (A -> C) and leaves every
    joint within its velocity limit (along the built-in arm's direction it spun the UR10's
    wrist_1 to 4.1 rad/s, limit 3.2; the 1.25 ms blow the Jaco2 needed for C drove its joint
    5 to 2.3 times its limit)."""
    ep, res = audited(robot, "severe-ee-impact", None)  # the whole 3 s: it comes to rest
    tr = res.trace
    assert visited(tr) == ["A", "C"]
    # the jump: below r_mild at one sample, at r_severe or above at the next, in the period
    # after the blow began
    th, c = ep.thresholds, ep.contacts[0]
    k = int(np.argmax(tr.norm_r >= th.r_mild))
    assert tr.norm_r[k - 1] < th.r_mild and tr.norm_r[k] >= th.r_severe
    assert c.start < tr.t[k] <= c.start + tr.dt + 1e-12 and c.t_end - c.start <= tr.dt / 2
    assert res.audit["passed"], res.audit
    assert res.audit["limits"]["passed"] and res.audit["residual"]["passed"]
    assert res.audit["control"]["passed_C"]  # it comes to rest
    # the speeds and torques against Pinocchio's own model's limits, not the audit's reading
    import pinocchio as pin

    from robocheck.analyses.arm6r.robot import robot_file
    m = pin.buildModelFromUrdf(str(robot_file(robot)[0]))
    assert np.all(np.abs(tr.qdot) <= m.velocityLimit + 1e-9)
    assert np.all(np.abs(tr.tau) <= m.effortLimit + 1e-9)


def test_the_direct_severe_study_sees_a_blow_that_falls_between_two_samples():
    """The Jaco2's blow lasts half a period and may start and end between two samples, so
    the sampled contact torque can be 0 throughout; the study's peak reads the period means.
    Going A -> C in one period needs (1 - exp(-K dt)) ||mean tau_c|| >= r_severe - r_mild,
    so the peak is at least the study's own (r_severe - r_mild) / (K dt)."""
    from robocheck.analyses.collision_episodes.studies import direct_outcome

    ep, res = audited("jaco", "severe-ee-impact", 1.0)
    out = direct_outcome(res.trace, ep)["direct-severe"]
    assert out["holds"] is True and out["states"] == "A C"
    assert out["peak_tau_c_N_m"] >= out["tau_c_needed_N_m"] > 0


@pytest.mark.parametrize("robot", ["ur3", "ur5", "ur10", "jaco"])
def test_the_blow_keeps_the_profiles_impulse_in_half_a_control_period(robot):
    """The file's blow (500 N, a 0.25 ms rise, 1 ms hold, 0.25 ms fall: 0.625 N s), on this
    robot: turned onto the profile's direction, ``scale`` times the impulse, over within
    0.5 ms; its force integrated here from the contact's own time course."""
    from robocheck.analyses.arm6r.contact import ramp_level
    from robocheck.analyses.arm6r.episodes import load_episode
    from robocheck.analyses.arm6r.profile import load_profile_for

    p = load_profile_for(robot)
    u, scale, duration = p.impact
    c = load_episode(BUILTIN_DIR / "severe-ee-impact.yaml", p).contacts[0]
    assert c.site == "ee" and c.profile == "ramp" and duration == 0.5e-3
    assert c.t_end - c.start == pytest.approx(0.5e-3, rel=1e-9)
    t = np.linspace(c.start, c.t_end, 20001)
    level = np.array([ramp_level(x, c.start, c.rise, c.hold, c.fall) for x in t])
    impulse = np.linalg.norm(c.force) * np.sum((level[1:] + level[:-1]) / 2 * np.diff(t))
    written = np.linalg.norm([-322.5, 0.0, -382.0]) * 1.25e-3  # the file's force (499.9 N)
    assert impulse == pytest.approx(scale * written, rel=1e-6)
    f = np.array(c.force)
    assert f / np.linalg.norm(f) == pytest.approx(np.array(u) / np.linalg.norm(u), abs=1e-9)


@pytest.mark.parametrize("robot", ["ur10", "jaco"])
def test_the_peak_force_is_the_blow_that_was_applied(robot):
    """Issue 26: the 0.5 ms blow falls between two control samples, which read 0 N; the
    metric is the profile's peak: the file's 499.9 N times the profile's impulse scale,
    times 3 for the 1.5 ms of the file's ramp compressed into 0.5 ms (a peak level of 1)."""
    from robocheck.analyses.arm6r.profile import load_profile_for

    scale = load_profile_for(robot).impact[1]
    ep, res = audited(robot, "severe-ee-impact", 1.0)
    written = float(np.linalg.norm([-322.5, 0.0, -382.0]))
    assert res.metrics["peak_force"] == pytest.approx(scale * written * 1.5e-3 / 0.5e-3, rel=1e-6)
    # the caption's "as run" names that force and the compressed timing, not the file's
    assert f"{scale * written * 3:.3g} N" in ep.contacts[0].describe()
    assert "held 0.333 ms" in ep.contacts[0].describe()


def test_the_suite_constants_are_the_blow_the_file_writes():
    """The derivation's reference blow (profile.SUITE_*) is the one in severe-ee-impact.yaml."""
    import yaml

    from robocheck.analyses.arm6r.profile import (SUITE_IMPACT, SUITE_IMPACT_START, SUITE_IMPACT_TIMES,
                                                  SUITE_IMPULSE)
    c = yaml.safe_load((BUILTIN_DIR / "severe-ee-impact.yaml").read_text())["contacts"][0]
    assert tuple(c["force"]) == SUITE_IMPACT and c["start"] == SUITE_IMPACT_START
    assert (c["rise"], c["hold"], c["fall"]) == pytest.approx(SUITE_IMPACT_TIMES)
    assert SUITE_IMPULSE == pytest.approx(500.0 * 1.25e-3, rel=1e-3)


def test_the_blow_on_the_built_in_arm_is_as_written():
    from robocheck.analyses.arm6r.episodes import load_episode
    from robocheck.analyses.arm6r.profile import load_profile_for

    lwr = load_episode(BUILTIN_DIR / "severe-ee-impact.yaml", load_profile_for("lwr6r"))
    c = lwr.contacts[0]
    assert c.force == (-322.5, 0.0, -382.0)  # the built-in arm's, as written
    assert (c.rise, c.hold, c.fall) == (0.00025, 0.001, 0.00025)


@pytest.mark.parametrize("robot", DONE_WHEN[1:] + ["ur3"])
def test_the_derivation_finds_every_episode_applicable(robot):
    """Derived afresh from the URDF (not read from the shipped file), the blow has room on
    each arm: a residual past r_severe two samples on, and joint speeds -- with the C
    reaction's share and the task's own speed -- inside the limits."""
    from robocheck.analyses.arm6r.profile import derive_profile, load_profile_for

    p = load_profile_for(robot)
    d = derive_profile(p.robot, p.name, p, ["impact", "not_applicable"])
    assert d.not_applicable == {} == p.not_applicable
    assert d.impact == p.impact and "window" in d.evidence["impact"]


def test_a_blow_with_no_room_is_still_declared_not_applicable(tmp_path):
    """The mechanism stays for other arms: the Jaco2 with thresholds 3 times higher needs
    3 times the momentum for C, more than its 0.63 rad/s joints take: the derived profile
    says so, the simulation agrees (a limit is passed), and its checks are undecided."""
    from types import SimpleNamespace

    from robocheck.analyses.collision_episodes import narrative
    from robocheck.analyses.collision_episodes.checks import episode_checks
    from robocheck.analyses.collision_episodes.compute import episode_record
    from robocheck.analyses.collision_episodes.plan import robot_setup

    f = tmp_path / "heavy.profile.yaml"
    f.write_text("urdf: jaco\nthreshold_scale: 2.1\n")
    params = resolve_params(load("collision-episodes"), options={"robot_profile": str(f)})
    reason = robot_setup(params)[1].not_applicable["severe-ee-impact"]
    assert "velocity limit" in reason
    ep, res = audited(None, "severe-ee-impact", 0.6, robot_profile=str(f))
    assert not res.audit["limits"]["passed"]
    rec = episode_record(ep, res, 10, reason)
    checks = episode_checks(rec, res)
    assert any(c.passed is False for c in checks)
    marked = narrative.not_applicable_checks(checks, SimpleNamespace(records=[rec]))
    assert all(c.passed is None and c.evidence["reason"].startswith("not applicable on this robot")
               for c in marked)
    assert {c.evidence["measured_passed"] for c in marked} == {c.passed for c in checks}


def test_start_in_motion_on_the_jaco_stays_within_its_velocity_limits():
    """The episode's own amplitudes are scaled by the Jaco's amplitude scale (0.5): at the
    file's amplitudes joint 6 started at 1.02 rad/s, past its 0.84 rad/s limit."""
    ep, res = audited("jaco", "start-in-motion", 1.2)
    assert ep.trajectory.amplitude == pytest.approx((0.03, 0.025, -0.02, 0.0, 0.075, 0.075))
    assert visited(res.trace) == ["A"] and res.audit["limits"]["passed"], res.audit["limits"]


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


def test_an_arm_whose_link_and_joint_share_a_name_gets_one_line(tmp_path):
    """example-robot-data's SO-100 names a link and a joint "gripper": asking for that
    frame as the end effector is one line and exit 2 (it was a traceback), saying why."""
    import importlib.metadata as md

    from click.testing import CliRunner

    from robocheck.analyses.arm6r.robot import _ERD_ROOT
    from robocheck.cli.main import cli

    urdf = md.distribution("example-robot-data").locate_file(
        f"{_ERD_ROOT}/so_arm_description/urdf/so100.urdf")
    result = CliRunner().invoke(cli, ["run", "collision-episodes", "--robot", str(urdf),
                                      "--ee-frame", "gripper", "-f", "json", "-o", str(tmp_path / "o")])
    lines = result.stderr.strip().splitlines()
    assert result.exit_code == 2 and len(lines) == 1, result.output
    assert "frame 'gripper' is moved by joints 1..5 only" in lines[0]
    assert not (tmp_path / "o").exists()                    # nothing written
