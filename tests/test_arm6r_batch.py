"""Many episodes in lockstep against each alone (N = 1, :func:`simulate`), on the built-in arm:
the same episodes both ways, traces equal to 1e-9; and the stacked kernels of the step
against the per-episode ones."""

import numpy as np
import pytest

from robocheck.analyses.arm6r.episodes import BUILTIN_DIR, load_episode, parse_episode
from robocheck.analyses.arm6r.plant import Plant
from robocheck.analyses.arm6r.robot import load_robot
from robocheck.analyses.arm6r.simulator import simulate, simulate_batch

TOL = 1e-9
ROBOT = load_robot()


def _episode(name, duration, **extra):
    data = {"name": name, "duration": duration, "expected_states": ["A"],
            "thresholds": {"r_low": 1e8, "r_mild": 2e8, "r_severe": 3e8}, **extra}
    return parse_episode(data, name)


def _free_and_contacts(duration=0.4):
    ramp = {"link": "forearm_link", "point": [0.06, 0, 0.1], "profile": "ramp",
            "force": [0, 3, -8], "start": 0.1, "rise": 0.05, "hold": 0.1, "fall": 0.05}
    pulse = {"link": "tool0", "profile": "pulse", "force": [40, 0, -30], "start": 0.15, "width": 0.003}
    spring = {"link": "wrist1_link", "point": [0, 0, 0.09], "profile": "spring", "stiffness": 3000,
              "normal": [0, 0, 1], "offset": -0.002, "start": 0.12, "end": 0.3}
    noisy = {"noise_std": 2e-6, "velocity_filter_hz": 100}
    return [
        _episode("free", duration, sensors=noisy, trajectory={"mode": "moving"}),
        _episode("ramp", duration, contacts=[ramp], mismatch={"mass_scale": 1.02}),
        _episode("pulse", duration, contacts=[pulse], sensors={"encoder_resolution": 1e-6}),
        _episode("spring", duration, contacts=[spring], mismatch={"friction_scale": 0.8},
                 sensors={"encoder_resolution": 0.0}),
    ]


def _compare(episodes, seeds, **kw):
    out = simulate_batch(ROBOT, episodes, seeds, **kw)
    worst = 0.0
    for ep, seed, b in zip(episodes, seeds, out):
        ref = simulate(Plant.for_episode(ROBOT, ep), ep, seed=seed, watch_every=0)
        assert not b.error
        assert b.state.tolist() == ref.state.tolist(), ep.name
        assert [(x.k, x.to_state) for x in b.transitions] == [(x.k, x.to_state) for x in ref.transitions]
        for key, a, r in (("norm_r", b.norm_r, ref.norm_r), ("q", b.q, ref.q), ("r", b.r, ref.r),
                          ("force", b.force, ref.force), ("tau", b.tau, ref.tau)):
            d = float(np.max(np.abs(a - r)))
            assert d <= TOL * max(1.0, float(np.max(np.abs(r)))), (ep.name, key, d)
            worst = max(worst, d)
    return worst


def test_state_a_free_motion_and_contacts_match_the_reference():
    eps = _free_and_contacts()
    _compare(eps, [3, 4, 5, 6])


def test_states_b_and_c_as_masks_match_the_reference():
    # the built-in episodes that go A -> B -> A and A -> C, cut short, with their own thresholds
    from dataclasses import replace

    eps = [replace(load_episode(BUILTIN_DIR / f), duration=1.6)
           for f in ("mild-forearm-contact.yaml", "severe-ee-impact.yaml")]
    _compare(eps, [1, 2])


def test_the_parallel_aba_stays_close():
    eps = _free_and_contacts(0.2)[:2]
    _compare(eps, [0, 1], aba="pool")


def test_sub_steps_are_the_reference_s():
    # every episode sub-stepped (substeps=3), and the pulse's own finer sub-steps on top
    # (its 3 ms width asks for more than one RK4 step per period): batched per count
    eps = _free_and_contacts(0.25)
    out = simulate_batch(ROBOT, eps, [3, 4, 5, 6], substeps=3)
    for ep, seed, b in zip(eps, [3, 4, 5, 6], out):
        ref = simulate(Plant.for_episode(ROBOT, ep), ep, seed=seed, substeps=3, watch_every=0)
        assert b.state.tolist() == ref.state.tolist(), ep.name
        for key in ("q", "qdot", "r", "tau", "force"):
            a, r = getattr(b, key), getattr(ref, key)
            assert np.max(np.abs(a - r)) <= TOL * max(1.0, float(np.max(np.abs(r)))), (ep.name, key)


def test_episodes_of_different_durations_share_a_batch():
    # each episode gets its own run's samples (the batch runs as long as the longest)
    eps = [_episode("a", 0.1), _episode("b", 0.25), _episode("c", 0.17)]
    out = simulate_batch(ROBOT, eps, [0, 1, 2])
    assert [len(o.t) for o in out] == [101, 251, 171]
    for ep, seed, b in zip(eps, [0, 1, 2], out):
        ref = simulate(Plant.for_episode(ROBOT, ep), ep, seed=seed, watch_every=0)
        assert np.max(np.abs(b.q - ref.q)) <= TOL and np.max(np.abs(b.r - ref.r)) <= TOL
    with pytest.raises(ValueError, match="one per episode"):
        simulate_batch(ROBOT, eps, [0, 1, 2], duration=[0.1, 0.2])


def test_batched_task_terms_are_task_terms():
    from robocheck.analyses.arm6r.simulator import _Episodes, _model_terms
    from robocheck.analyses.arm6r.task import task_terms, task_terms_batch

    eps = _free_and_contacts(0.4)
    E = _Episodes(ROBOT, eps, [0] * len(eps), 1e-3, 401, np.arange(401) * 1e-3)
    rng = np.random.default_rng(2)
    q = np.array(eps[0].initial_q) + rng.uniform(-0.3, 0.3, (len(eps), 6))
    v = rng.normal(0, 1, (len(eps), 6))
    got = task_terms_batch(_model_terms(E, None, q, v)[3], v)
    for i in range(len(eps)):
        ref = task_terms(E.crobots[i], ROBOT.model.createData(), q[i], v[i])
        for a, b in zip(got, ref):
            np.testing.assert_allclose(a[i], b, rtol=0, atol=1e-12)


def test_one_episode_s_task_terms_are_its_row_of_a_stack_bit_for_bit():
    # at N = 1 the algebra runs on Python floats, for more on arrays: the same bits
    from robocheck.analyses.arm6r.simulator import _Episodes, _model_terms
    from robocheck.analyses.arm6r.task import task_terms_batch

    eps = _free_and_contacts(0.4)
    E = _Episodes(ROBOT, eps, [0] * len(eps), 1e-3, 401, np.arange(401) * 1e-3)
    E1 = _Episodes(ROBOT, eps[2:3], [0], 1e-3, 401, np.arange(401) * 1e-3)
    rng = np.random.default_rng(5)
    for _ in range(20):
        q = np.array(eps[0].initial_q) + rng.uniform(-0.5, 0.5, (len(eps), 6))
        v = rng.normal(0, 2, (len(eps), 6))
        many = task_terms_batch(_model_terms(E, None, q, v)[3], v)
        one = task_terms_batch(_model_terms(E1, None, q[2:3], v[2:3])[3], v[2:3])
        for a, b in zip(many, one):
            assert a[2:3].tobytes() == b.tobytes()


def test_an_episode_gives_the_same_bits_whatever_its_batch():
    # so that a campaign's numbers do not depend on its chunking or on the executor
    eps = _free_and_contacts(0.25)
    alone = simulate_batch(ROBOT, eps[1:2], [4], aba="pool")[0]
    together = simulate_batch(ROBOT, eps, [3, 4, 5, 6], aba="pool")[1]
    assert alone.norm_r.tobytes() == together.norm_r.tobytes()
    assert alone.q.tobytes() == together.q.tobytes()


def test_batched_law_b_is_law_b_for_both_controllers():
    # random but well-posed stacks: M symmetric positive definite, J_p of full rank
    from robocheck.analyses.arm6r.control import law_b_batch
    from robocheck.analyses.arm6r.control import PrintedController, ToolController
    from robocheck.analyses.arm6r.episodes import default_control

    rng = np.random.default_rng(7)
    n = 5
    A = rng.normal(size=(n, 6, 6))
    M = A @ np.swapaxes(A, 1, 2) + 6 * np.eye(6)
    Jp = rng.normal(size=(n, 3, 6))
    nvec, tf, r, p = (rng.normal(size=(n, 6)) for _ in range(4))
    jd, e, ed, xdd = (rng.normal(size=(n, 3)) for _ in range(4))
    for cls in (ToolController, PrintedController):
        c = cls.from_spec(default_control())
        printed = cls is PrintedController
        col = lambda x: np.full((n, 1), x)  # noqa: E731
        got = law_b_batch(M, nvec, tf, Jp, jd, e, ed, xdd, r, p, np.tile(c.kp_pos, (n, 1)),
                          np.tile(c.kd_pos, (n, 1)), col(c.reaction_gain),
                          col(0.0 if printed else c.null_damping),
                          col(not printed and c.compensate_null))
        for i in range(n):
            ref = c.law_b(M[i], nvec[i], tf[i], Jp[i], jd[i], e[i], ed[i], xdd[i], r[i], p[i]).tau
            np.testing.assert_allclose(got[i], ref, rtol=1e-11, atol=1e-11)


def test_batched_law_b_says_singular():
    from robocheck.analyses.arm6r.control import law_b_batch

    z3, z6 = np.zeros((1, 3)), np.zeros((1, 6))
    col = np.zeros((1, 1))
    assert law_b_batch(np.zeros((1, 6, 6)), z6, z6, np.zeros((1, 3, 6)), z3, z3, z3, z3, z6, z6,
                       z3, z3, col, col, col.astype(bool)) is None


def test_only_the_asked_records_are_kept():
    eps = [_episode("free", 0.02)]
    out = simulate_batch(ROBOT, eps, [0], record=("q",))[0]
    assert out.q.shape == (21, 6) and out.r is None and out.tau is None and out.qdot is None
    with pytest.raises(ValueError, match="record"):
        simulate_batch(ROBOT, eps, [0], record=("x",))


def test_tabulated_forces_are_the_contact_profiles():
    # the batch tabulates ramp and pulse levels once per run; they are the contact module's
    # own profiles at every time (rise, hold with a ripple, fall, zero widths, outside)
    from robocheck.analyses.arm6r.contact import pulse_levels as _pulse_levels, ramp_levels as _ramp_levels
    from robocheck.analyses.arm6r.contact import pulse_level, ramp_level

    t = np.linspace(0.0, 1.0, 2001)
    for args in [(0.1, 0.1, 0.3, 0.2, 0.0, 0.0), (0.1, 0.0, 0.3, 0.0, 0.0, 0.0),
                 (0.2, 0.05, 0.1, 0.05, 0.2, 7.0)]:
        ref = [ramp_level(x, *args) for x in t.tolist()]
        assert np.max(np.abs(_ramp_levels(t, *args) - ref)) <= 1e-15, args
    for args in [(0.2, 0.003), (0.5, 0.1), (0.3, 0.0)]:
        ref = [pulse_level(x, *args) for x in t.tolist()]
        assert np.max(np.abs(_pulse_levels(t, *args) - ref)) <= 1e-15, args
