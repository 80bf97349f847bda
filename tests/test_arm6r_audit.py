"""The audits can fail: a synthetic trace, then the same trace corrupted."""


from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, strategies as st

from robocheck.analyses.arm6r import audit
from robocheck.analyses.arm6r.episodes import parse_episode
from robocheck.analyses.arm6r.trace import Trace, Transition
from robocheck.analyses.core.errors import InputError

DT = 1e-3
K = np.full(6, 50.0)


def make_trace():
    """A residual that is exactly the first-order response to a tau_c pulse."""
    n = 600
    t = np.arange(n) * DT
    tau_c = np.zeros((n, 6))
    tau_c[100:300, 0] = 3.0                       # a mild contact on joint 1
    r = audit.first_order_response(tau_c, K, DT)  # what an exact observer gives
    norm = np.linalg.norm(r, axis=1)
    spec = parse_episode({"name": "syn", "duration": (n - 1) * DT, "expected_states": ["A", "B", "A"],
                          "thresholds": {"r_low": 1.0, "r_mild": 2.0, "r_severe": 6.0},
                          "contacts": [{"link": "forearm_link", "profile": "ramp", "force": [0, 0, -1],
                                        "start": 0.1, "rise": 0.001, "hold": 0.198, "fall": 0.001}]},
                         "syn.yaml")
    from robocheck.analyses.arm6r.statemachine import Thresholds, next_state
    th = Thresholds(1.0, 2.0, 6.0)
    state, states, trans = "A", [], []
    for k, x in enumerate(norm):
        new, cond = next_state(state, x, th)
        if new != state:
            trans.append(Transition(k, t[k], state, new, x, cond))
            state = new
        states.append("ABC".index(state))
    z = np.zeros((n, 6))
    out = Trace(name="syn", dt=DT, t=t, state=np.array(states, np.int8), norm_r=norm,
                norm_r_no_initial_momentum=norm, norm_r_euler=None, p0=np.zeros(6),
                force=(np.abs(tau_c[:, 0]) > 0) * 1.0,
                null_space_accel=np.where(np.array(states) == 1, 1e-15, np.nan),
                transitions=tuple(trans), t_stop=None, integration_error=0.0, integration_probes=0,
                observer_gain=K, r=r, tau_c=tau_c, q=z, qdot=z, qdot_m=z, e=np.zeros((n, 6)), tau=z)
    return out, spec


def test_a_consistent_trace_passes():
    out, spec = make_trace()
    a = audit.audit_episode(out, spec)
    assert a["passed"] and a["replay"]["transitions_checked"] == 2
    m = audit.episode_metrics(out, spec)
    assert m["switches"] == 2 and m["false_alarms"] == 0
    assert m["detection_delay"] == pytest.approx(
        -np.log(1 - 1.0 / 3.0) / 50.0, abs=2 * DT)   # 3 (1 - e^{-Kt}) = r_low


def test_replay_audit_catches_a_wrong_state():
    out, spec = make_trace()
    out.state[400] = 1
    rep = audit.replay_audit(out, spec)
    assert not rep["passed"] and rep["mismatched_samples"] == 1
    assert rep["first_mismatch_t"] == pytest.approx(0.4)


def test_replay_audit_catches_a_wrong_condition():
    out, spec = make_trace()
    bad = replace(out.transitions[0], condition="||r|| >= r_severe")
    out = replace(out, transitions=(bad,) + out.transitions[1:])
    assert not audit.replay_audit(out, spec)["passed"]


def test_residual_audit_catches_a_biased_residual():
    out, spec = make_trace()
    out = replace(out, r=out.r + np.array([1.0, 0, 0, 0, 0, 0]))   # tolerance 0.5 + 0.05 * 3
    res = audit.residual_audit(out, spec)
    assert not res["passed"] and res["max_error"] == pytest.approx(1.0)
    assert res["tolerance"] == pytest.approx(0.65)


def test_null_space_audit_catches_a_violation():
    out, spec = make_trace()
    out.null_space_accel[200] = 1e-6
    assert not audit.control_audit(out, spec)["passed_null_space"]


def test_c_without_stop_fails():
    out, spec = make_trace()
    out.state[500:] = 2
    assert not audit.control_audit(out, spec)["passed_C"]


@given(st.floats(-5, 5), st.floats(-5, 5), st.floats(-5, 5))
def test_threshold_validation_accepts_exactly_the_ordered_positive(a, b, c):
    data = {"expected_states": ["A"], "thresholds": {"r_low": a, "r_mild": b, "r_severe": c}}
    ok = 0 < a < b < c
    if ok:
        th = parse_episode(data, "h.yaml").thresholds
        assert (th.r_low, th.r_mild, th.r_severe) == (a, b, c)
    else:
        with pytest.raises(InputError, match=r"^h\.yaml: thresholds\.r_"):
            parse_episode(data, "h.yaml")


def test_coriolis_skew_property_holds_and_catches_a_wrong_C(monkeypatch):
    """Mdot = C + C^T for Pinocchio's C; a C scaled by 1.1 must break it."""
    import numpy as np

    from robocheck.analyses.arm6r import robot as robot_module
    from robocheck.analyses.arm6r.audit import model_crosscheck
    from robocheck.analyses.arm6r.robot import load_robot

    arm = load_robot(None, None)
    rng = np.random.default_rng(3)
    qs, vs = rng.uniform(-2, 2, (3, 6)), rng.uniform(-2, 2, (3, 6))
    assert model_crosscheck(arm, qs, vs)["mdot_c_ct_fd"] < 1e-6
    real = robot_module.coriolis_matrix
    monkeypatch.setattr(robot_module, "coriolis_matrix", lambda *a: 1.1 * real(*a))
    assert model_crosscheck(arm, qs, vs)["mdot_c_ct_fd"] > 1e-3
