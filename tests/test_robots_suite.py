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


@pytest.mark.parametrize("robot", ["ur5", "jaco"])
def test_the_whole_built_in_suite_gives_its_expected_states(robot):
    """Every episode at full length: A; A B A; A B C; A C; the hysteresis pair; the
    mismatch and the start in motion (about 6 s of compute per robot)."""
    params = resolve_params(load("collision-episodes"), options={"robot": robot, "studies": "0"})
    _, episodes = load_inputs(params)
    plan = plan_jobs(params, episodes, quantities_only=True)
    wrong = {}
    for job in plan.jobs[:plan.n_episodes]:
        res = run_job(replace(job, audit=False))
        seq = visited(res.trace) if res.ok else [res.error]
        if not expected_states_hold(job.episode.expected_states, seq):
            wrong[job.episode.name] = (job.episode.expected_states, seq)
    assert len(plan.jobs[:plan.n_episodes]) == 9 and not wrong, wrong
