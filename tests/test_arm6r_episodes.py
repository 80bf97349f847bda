"""Episode files: the built-in suite loads, and every bad input is one line
naming the file and the field."""

import pytest
import yaml

from robocheck.analyses.arm6r import episodes as ep
from robocheck.analyses.arm6r.robot import load_robot
from robocheck.analyses.core.errors import InputError

GOOD = {"name": "x", "duration": 1.0, "expected_states": ["A", "B", "A"],
        "thresholds": {"r_low": 1.0, "r_mild": 2.0, "r_severe": 6.0},
        "contacts": [{"link": "forearm_link", "profile": "ramp", "force": [0, 0, -5], "start": 0.2}]}


def write(tmp_path, data, name="x.yaml"):
    p = tmp_path / name
    p.write_text(data if isinstance(data, str) else yaml.safe_dump(data))
    return p


def test_builtin_suite_covers_the_issue():
    specs = [ep.load_episode(p) for p in ep.builtin_paths()]
    names = {s.name for s in specs}
    assert len(specs) >= 8
    seqs = {s.name: list(s.expected_states) for s in specs}
    assert ["A"] in seqs.values()                      # free motion / mismatch / start in motion
    assert ["A", "B", "A"] in seqs.values()
    assert ["A", "C"] in seqs.values()
    assert ["A", "B", "C"] in seqs.values()
    assert any(s.trajectory.mode == "moving" for s in specs)
    assert any(s.mismatch.mass_scale != 1.0 for s in specs)
    assert {s.b_to_a for s in specs} == {"r_low", "r_mild"}
    links = {c.link for s in specs for c in s.contacts}
    assert {"forearm_link", "wrist2_link", "tool0"} <= links
    robot = load_robot()
    for s in specs:
        ep.check_links(s, robot)
        assert s.duration <= 4.0        # keep tests and the suite quick
    assert len(names) == len(specs)


def test_defaults_and_text_numbers(tmp_path):
    data = dict(GOOD, duration="pi/2")
    s = ep.load_episode(write(tmp_path, data))
    assert abs(s.duration - 1.5707963) < 1e-6
    assert s.control.observer_gain == (50.0,) * 6
    # half of min(r_low, r_mild - r_low, r_severe - r_mild) = min(1, 1, 4) / 2
    assert s.audit.residual_tolerance == 0.5 and s.audit.residual_tolerance_reason == ""
    s = ep.parse_episode(dict(GOOD, thresholds={"r_low": 1.0, "r_mild": 1.2, "r_severe": 6.0}), "t.yaml")
    assert s.audit.residual_tolerance == pytest.approx(0.1)   # the band [r_low, r_mild) is 0.2 wide
    s = ep.parse_episode(dict(GOOD, audit={"residual_tolerance": 0.3,
                                           "residual_tolerance_reason": " tighter on purpose "}), "t.yaml")
    assert (s.audit.residual_tolerance, s.audit.residual_tolerance_reason) == (0.3, "tighter on purpose")
    assert s.contacts[0].hold == 0.5 and s.contacts[0].point == (0.0, 0.0, 0.0)  # the documented defaults
    s = ep.parse_episode(dict(GOOD, control={"observer_gain": 80}), "y.yaml")
    assert s.control.observer_gain == (80.0,) * 6


@pytest.mark.parametrize("change, field", [
    ({"thresholds": {"r_low": 1.0, "r_mild": 0.5, "r_severe": 6.0}}, "thresholds.r_mild: must be > r_low (1), got 0.5"),
    ({"thresholds": {"r_low": 0.0, "r_mild": 0.5, "r_severe": 6.0}}, "thresholds.r_low: must be > 0 and <= 1e+09, got 0 [N m]"),
    ({"thresholds": {"r_low": -1, "r_mild": 0.5, "r_severe": 6.0}}, "thresholds.r_low: must be > 0"),
    ({"thresholds": {"r_low": 1, "r_mild": 2, "r_severe": 2}}, "thresholds.r_severe: must be > r_mild (2), got 2"),
    ({"thresholds": {"r_low": 1, "r_mild": 2}}, "thresholds.r_severe: missing"),
    ({"thresholds": {"r_low": "__import__('os')", "r_mild": 2, "r_severe": 3}}, "thresholds.r_low: expected a number"),
    ({"thresholds": {"r_low": 1, "r_mild": 2, "r_severe": 3, "r_huge": 9}}, "thresholds.r_huge: unknown key"),
    ({"expected_states": ["A", "D"]}, "expected_states[1]: expected A, B or C"),
    ({"expected_states": ["B"]}, "expected_states[0]: episodes start in state A"),
    ({"expected_states": []}, "expected_states: expected a non-empty list"),
    # sequences that cannot happen: C is final, a visited sequence never repeats a state
    ({"expected_states": ["A", "C", "A"]}, "expected_states[2]: cannot happen: C is final"),
    ({"expected_states": ["A", "B", "C", "B"]}, "expected_states[3]: cannot happen: C is final"),
    ({"expected_states": ["A", "C", "..."]}, "expected_states[2]: cannot happen: C is final"),
    ({"expected_states": ["A", "B", "B"]}, "expected_states[2]: cannot happen"),
    # a residual tolerance wider than half the narrowest band (1 N m here) can flip a state
    ({"audit": {"residual_tolerance": 0.95, "residual_tolerance_reason": "noise"}},
     "audit.residual_tolerance: must be <= 0.5 N m, half the narrowest threshold band"),
    ({"audit": {"residual_tolerance": 17}}, "audit.residual_tolerance: must be <= 0.5 N m"),
    ({"audit": {"residual_tolerance": 0.4}}, "audit.residual_tolerance_reason: missing"),
    ({"audit": {"residual_relative_tolerance": 0.05}}, "audit.residual_relative_tolerance: unknown key"),
    ({"duration": -1}, "duration: must be > 0"),
    ({"b_to_a": "r_severe"}, "b_to_a: expected r_low or r_mild"),
    ({"durations": 2}, "durations: unknown key"),
    ({"name": "../etc"}, "name: expected letters"),
    ({"initial": {"q": [0, 1]}}, "initial.q: expected a list of 6 numbers"),
    ({"contacts": [{"link": "forearm_link", "profile": "slap", "force": [1, 0, 0]}]}, "contacts[0].profile: expected one of ramp, pulse, spring"),
    ({"contacts": [{"link": "forearm_link", "profile": "ramp"}]}, "contacts[0].force: a ramp contact needs a nonzero force"),
    ({"contacts": [{"link": "tool0", "profile": "spring", "normal": [1, 0, 0]}]}, "contacts[0].stiffness: a spring contact needs stiffness > 0"),
    ({"contacts": [{"link": "tool0", "profile": "pulse", "force": [1, 0, 0], "start": 5}]}, "contacts[0].start: must be < duration (1), got 5"),
    ({"contacts": [{"link": "tool0", "profile": "pulse", "force": [1, 0, 0], "ripple": 1.5}]}, "contacts[0].ripple: must be >= 0 and < 1, got 1.5"),
    ({"mismatch": {"mass_scale": 0}}, "mismatch.mass_scale: must be > 0"),
    ({"sensors": {"noise_std": -1e-6}}, "sensors.noise_std: must be >= 0"),
    ({"control": {"kp": [1, 2]}}, "control.kp: expected a list of 6 numbers"),
    # issue 26, item 3: impossible values are refused with their range, not simulated
    ({"contacts": [{"link": "tool0", "profile": "pulse", "force": [0, 0, 1e9]}]},
     "contacts[0].force[2]: must be >= -2000 and <= 2000, got 1e+09 [N]"),
    ({"contacts": [{"link": "tool0", "profile": "pulse", "force": [1e300, 0, 0]}]},
     "contacts[0].force[0]: must be >= -2000 and <= 2000"),
    ({"sensors": {"noise_std": 1e12}}, "sensors.noise_std: must be >= 0 and <= 0.0001, got 1e+12 [rad]"),
    ({"sensors": {"velocity_filter_hz": 1e9}}, "sensors.velocity_filter_hz: must be >= 0 and <= 10000"),
    ({"contacts": [{"link": "tool0", "profile": "spring", "normal": [1, 0, 0], "stiffness": 1e12}]},
     "contacts[0].stiffness: must be >= 0 and <= 1e+06, got 1e+12 [N/m]"),
    ({"control": {"kp": 1e12}}, "control.kp: must be > 0 and <= 100000"),
    ({"control": {"observer_gain": 1e9}}, "control.observer_gain: must be > 0 and <= 1000"),
    ({"duration": 1e6}, "duration: must be > 0 and <= 60, got 1e+06 [s]"),
    ({"contacts": [{"link": "tool0", "profile": "ramp", "force": [1, 0, 0], "rise": 1e5}]},
     "contacts[0].rise: must be > 0 and <= 60"),
])
def test_bad_fields_name_file_and_field(tmp_path, change, field):
    p = write(tmp_path, dict(GOOD, **change), "bad.yaml")
    with pytest.raises(InputError) as err:
        ep.load_episode(p)
    msg = str(err.value)
    assert "\n" not in msg
    assert msg.startswith(str(p) + ": ") or msg.startswith("bad.yaml") or "bad.yaml: " in msg
    assert field in msg, msg


@pytest.mark.parametrize("text, words", [
    ("thresholds: {r_low: 1\n  bad: [", "malformed YAML"),
    ("- just\n- a list\n", "(top): expected a mapping"),
    ("", "(top): empty file"),
    ("thresholds: {r_low: 1, r_mild: 2, r_severe: 3}\n", "expected_states: missing"),
])
def test_malformed_files(tmp_path, text, words):
    with pytest.raises(InputError) as err:
        ep.load_episode(write(tmp_path, text, "m.yaml"))
    assert "m.yaml" in str(err.value) and words in str(err.value)


def test_unknown_link_names_file_field_and_links(tmp_path):
    data = dict(GOOD, contacts=[{"link": "elbow", "profile": "ramp", "force": [1, 0, 0]}])
    s = ep.load_episode(write(tmp_path, data, "l.yaml"))
    with pytest.raises(InputError) as err:
        ep.check_links(s, load_robot())
    msg = str(err.value)
    assert "l.yaml: contacts[0].link: unknown link 'elbow'" in msg and "forearm_link" in msg


def test_missing_file(tmp_path):
    with pytest.raises(InputError, match="episode file not found"):
        ep.load_episode(tmp_path / "none.yaml")


def test_episodes_are_frozen_picklable_and_varied_by_replace():
    import pickle
    from dataclasses import FrozenInstanceError, replace

    s = ep.parse_episode(GOOD, "x.yaml")
    assert pickle.loads(pickle.dumps(s)) == s
    with pytest.raises(FrozenInstanceError):
        s.duration = 3.0
    v = replace(s, name="x-printed", control=replace(s.control, law_b="printed"))
    assert v.control.law_b == "printed" and s.control.law_b == "tool" and v.contacts == s.contacts
    assert isinstance(s.contacts[0], ep.ContactSpec) and isinstance(s.sensors, ep.SensorSpec)
    assert isinstance(s.control, ep.ControlSpec) and isinstance(s.audit, ep.AuditSpec)
    # a ramp's end: start + rise + hold + fall (the defaults 0.05, 0.5, 0.05)
    assert s.contacts[0].t_end == pytest.approx(0.2 + 0.05 + 0.5 + 0.05)
