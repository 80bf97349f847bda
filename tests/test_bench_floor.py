"""The speed table's Pinocchio floor counts the calls the run itself makes
(``benchmarks/pinocchio_floor.py``): a floor that lists calls the step does not make
flatters every ratio."""

import sys
from dataclasses import replace
from pathlib import Path

import pinocchio as pin
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
import pinocchio_floor  # noqa: E402

from robocheck.analyses.arm6r import contact  # noqa: E402
from robocheck.analyses.arm6r.episodes import BUILTIN_DIR, load_episode, parse_episode  # noqa: E402
from robocheck.analyses.arm6r.plant import Plant  # noqa: E402
from robocheck.analyses.arm6r.robot import load_robot  # noqa: E402
from robocheck.analyses.arm6r.simulator import simulate, simulate_batch  # noqa: E402

FREE = parse_episode({"name": "free", "duration": 0.02, "expected_states": ["A"],
                      "thresholds": {"r_low": 1e8, "r_mild": 2e8, "r_severe": 3e8}}, "free")


@pytest.fixture(scope="module")
def robot():
    return load_robot()


def test_one_episode_makes_one_model_evaluation_and_four_aba_per_period(robot):
    plant = Plant.for_episode(robot, FREE)
    calls = pinocchio_floor.count(lambda: simulate(plant, FREE, watch_every=0))
    per = calls.per_step()
    assert calls.steps == 21  # 0.02 s at 1 kHz, both ends
    # classical RK4: four accelerations per period, none after the last sample
    assert calls.counts["aba"] == 4 * (calls.steps - 1)
    assert per["crba"] == pytest.approx(1.0, abs=0.1)
    assert per["computeCoriolisMatrix"] == pytest.approx(1.0, abs=0.1)
    # nothing outside the periods (the model copy, the audits) is counted
    assert "computeFrameJacobian" not in per  # no contact, no singularity watch inside the run
    assert pinocchio_floor.replay(calls) > 0.0


def test_the_functions_are_restored(robot):
    before = (pin.aba, pin.crba, contact._frame_jacobian)
    pinocchio_floor.count(lambda: simulate(Plant.for_episode(robot, FREE), FREE, watch_every=0))
    assert (pin.aba, pin.crba, contact._frame_jacobian) == before


def test_a_batch_counts_its_contact_jacobians_and_skips_task_terms_in_c(robot):
    ep = replace(load_episode(BUILTIN_DIR / "severe-ee-impact.yaml"), duration=0.3)
    ep = replace(ep, contacts=tuple(replace(c, start=0.05) for c in ep.contacts))
    calls = pinocchio_floor.count(lambda: simulate_batch(robot, [ep, FREE], [0, 1], aba="pool",
                                                         record=()))
    out = simulate_batch(robot, [ep, FREE], [0, 1], aba="pool", record=())
    assert 2 in out[0].state  # the impact reaches C
    assert calls.counts["computeFrameJacobian"] > 0  # the contact's Jacobian, every acting stage
    # once in C an episode's law needs M, C, g only: fewer frame Jacobians than models
    assert calls.counts["getFrameJacobian"] < calls.counts["crba"]
