"""The transition rules of Fig. 2 and the official solution, property-based."""

import pytest
from hypothesis import given, strategies as st

from robocheck.analyses.arm6r import statemachine as sm

positive = st.floats(1e-3, 1e3, allow_nan=False)


@st.composite
def thresholds(draw):
    a = draw(positive)
    b = a + draw(positive)
    c = b + draw(positive)
    return sm.Thresholds(a, b, c)


norms = st.lists(st.floats(0, 2e3, allow_nan=False), min_size=1, max_size=200)


@given(thresholds(), norms, st.sampled_from(sm.rules()))
def test_rules_of_the_official_solution(th, ns, rule):
    state = "A"
    for n in ns:
        new, cond = sm.next_state(state, n, th, rule)
        # the exam's conditions, written out independently
        if state == "A":
            want = "C" if n >= th.r_severe else ("B" if th.r_mild <= n < th.r_severe else "A")
        elif state == "B":
            release = th.r_low if rule == "r_low" else th.r_mild
            want = "C" if n >= th.r_severe else ("A" if n < release else "B")
        else:
            want = "C"
        assert new == want
        assert (cond is None) == (new == state)
        if cond is not None:
            assert sm.condition_holds(cond, n, th)
        state = new


@given(thresholds(), norms, st.sampled_from(sm.rules()))
def test_replay_agrees_with_stepping_and_c_is_final(th, ns, rule):
    states = sm.replay(ns, th, rule)
    if "C" in states:
        assert set(states[states.index("C"):]) == {"C"}
    seq = sm.visited(states)
    assert all(a != b for a, b in zip(seq, seq[1:]))


@given(thresholds(), norms)
def test_hysteresis_never_switches_more(th, ns):
    def switches(rule):
        s = ["A"] + sm.replay(ns, th, rule)
        return sum(1 for a, b in zip(s, s[1:]) if a != b)
    assert switches("r_low") <= switches("r_mild")


def test_hovering_between_r_low_and_r_mild():
    th = sm.Thresholds(1.0, 2.0, 6.0)
    ns = [0.5, 2.1, 1.9, 2.1, 1.9, 2.1, 0.5]
    assert sm.visited(sm.replay(ns, th, "r_low")) == ["A", "B", "A"]
    assert sm.visited(sm.replay(ns, th, "r_mild")) == ["A", "B", "A", "B", "A", "B", "A"]


@pytest.mark.parametrize("args, field", [
    ((0.0, 1.0, 2.0), "r_low"), ((-1.0, 1.0, 2.0), "r_low"), ((1.0, 1.0, 2.0), "r_mild"),
    ((1.0, 0.5, 2.0), "r_mild"), ((1.0, 2.0, 2.0), "r_severe"), ((1.0, 2.0, float("nan")), "r_severe"),
])
def test_bad_thresholds(args, field):
    with pytest.raises(ValueError, match=f"^{field}:"):
        sm.Thresholds(*args)


def test_matches_expected():
    assert sm.matches_expected(["A", "B", "A"], ["A", "B", "A"])
    assert not sm.matches_expected(["A", "B"], ["A", "B", "A"])
    assert sm.matches_expected(list("ABABA"), ["A", "B", "A", "B", "..."])
    assert not sm.matches_expected(list("ABA"), ["A", "B", "A", "B", "..."])
    assert not sm.matches_expected(list("ABABC"), ["A", "B", "A", "..."])
