"""The collision-episodes analysis end to end: the built-in suite, the JSON
records the issue asks for, the claims, the CSV traces, bad inputs, the
process pool, and a cheap import."""

import csv
import io
import json
import subprocess
import sys
from concurrent.futures import ProcessPoolExecutor

import pytest

from robocheck.analyses import collision_episodes as ce
from robocheck.analyses.core.errors import InputError
from robocheck.analyses.core.registry import RunContext, resolve_params
from robocheck.analyses.core.result import Verdict, plain

SHORT = """name: short-{n}
duration: 0.4
expected_states: [A, B, A]
thresholds: {{r_low: 1.0, r_mild: 2.0, r_severe: 6.0}}
sensors: {{noise_std: 5.0e-7, velocity_filter_hz: 100}}
contacts:
  - {{link: forearm_link, point: [0.06, 0, 0.1], profile: ramp, force: [0, 0, -10], start: 0.05, rise: 0.05, hold: 0.1, fall: 0.05}}
"""


#: the suite's studies with 3 noise seeds rather than 20 (the sweeps unchanged), in 2 processes
SUITE = {"study_seeds": "3"}
NO_STUDIES = {"studies": "0"}


@pytest.fixture(scope="module")
def suite():
    seen = []
    with ProcessPoolExecutor(2) as pool:
        ctx = RunContext(executor=pool, progress=lambda m, d=None, t=None: seen.append((m, d, t)))
        res = ce.run(resolve_params(ce, options=SUITE), ctx)
    return res, seen


def test_every_check_passes_and_every_expected_sequence_is_met(suite):
    res, _ = suite
    assert res.status == "passed", [c.id for c in res.failed_checks]
    for rec in res.data["episodes"]:
        assert rec["audit"]["expected_states_matched"], rec["name"]
        assert rec["audit"]["passed"], rec["name"]


def test_suite_level_checks_are_present(suite):
    res, _ = suite
    for cid in ("free-motion-residual", "integration-error", "kinematics-fd", "dynamics-rnea"):
        assert res.check(cid).passed, cid
    assert res.check("integration-error").evidence["max_abs_dq"] < 1e-6
    names = [e["name"] for e in res.data["episodes"]]
    for n in names:
        for kind in ("expected-states", "replay", "residual", "control"):
            assert res.check(f"{n}:{kind}").passed
    assert any(c.id.endswith(":null-space") for c in res.checks)


def test_episode_records_have_the_fields_of_the_issue(suite):
    res, _ = suite
    recs = res.data["episodes"]
    assert len(recs) >= 8
    for rec in recs:
        for key in ("name", "expected_states", "states", "transitions", "r_low", "r_mild",
                    "r_severe", "audit", "metrics", "trace"):
            assert key in rec, key
        assert rec["trace"] == f"collision-episodes/{rec['name']}.csv"
        assert "passed" in rec["audit"]
        for tr in rec["transitions"]:
            assert set(tr) == {"t", "from", "to", "norm_r", "condition"}
        for key in ("detection_delay", "transition_times", "peak_force", "false_alarms",
                    "switches", "noise_floor"):
            assert key in rec["metrics"]
    json.dumps(plain(res.data))  # JSON-ready


def test_transitions_fire_on_the_exam_conditions(suite):
    res, _ = suite
    for rec in res.data["episodes"]:
        for tr in rec["transitions"]:
            n = tr["norm_r"]
            if tr["to"] == "C":
                assert n >= rec["r_severe"]
            elif tr["to"] == "B":
                assert rec["r_mild"] <= n < rec["r_severe"]
            else:
                assert n < (rec["r_low"] if rec["b_to_a"] == "r_low" else rec["r_mild"])


def test_claims(suite):
    res, _ = suite
    assert res.claim("eq12-projector").verdict is Verdict.DOES_NOT_HOLD
    assert "mismatch" in res.claim("eq12-projector").evidence["numpy_error"]
    assert res.claim("eq12-projector").evidence["norm_projector_with_6x6_Lambda"] < 1e-9
    eq9 = res.claim("eq9-initial-momentum")
    assert eq9.verdict is Verdict.DOES_NOT_HOLD
    assert eq9.evidence["norm_r0_without_p0"] > eq9.evidence["r_severe"]
    assert eq9.evidence["norm_r0_with_p0"] == 0.0
    hy = res.claim("hysteresis")
    assert hy.verdict is Verdict.HOLDS
    pair = hy.evidence["pairs"][0]
    assert pair["switches_r_mild"] > pair["switches_r_low"] == 2
    assert res.claim("eq13-stop").verdict is Verdict.HOLDS
    assert res.claim("eq10-first-order").verdict is Verdict.HOLDS_APPROXIMATELY


def test_free_motion_residual_is_second_order_and_small(suite):
    res, _ = suite
    q = {x.key: x.value for x in res.quantities}
    assert q["free_motion_residual"] < 1e-2 * 1.0
    assert 1.6 < q["observer_order"] < 2.4 and 0.8 < q["observer_order_euler"] < 1.2
    assert q["free_motion_residual_euler"] > 10 * q["free_motion_residual"]
    assert q["wrist_axes_distance"] < 1e-9


def test_csv_traces(suite):
    res, _ = suite
    names = {a.name for a in res.attachments}
    assert names == {rec["trace"] for rec in res.data["episodes"]}
    att = res.attachments[0]
    rows = list(csv.reader(io.StringIO(att.text)))
    head = rows[0]
    assert head[:3] == ["t", "state", "norm_r"]
    for group in ("r", "tau_c", "q", "qdot", "tau"):
        assert [f"{group}_{i}" for i in range(1, 7)] == [h for h in head if h.rsplit("_", 1)[0] == group]
    assert "e_px" in head and "e_roll" in head
    assert all(len(r) == len(head) for r in rows[1:])
    assert {r[1] for r in rows[1:]} <= {"A", "B", "C"}


def test_figures_tables_sections_progress(suite):
    res, seen = suite
    assert len(res.figures) == len(res.data["episodes"])
    assert all(len(f.svg) < 400_000 for f in res.figures)
    rows = res.tables[0].rows
    assert [r["name"] for r in rows] == [e["name"] for e in res.data["episodes"]]
    assert any("spherical" in p for s in res.sections for p in s.paragraphs)
    assert seen[-1][1] == seen[-1][2] and any(m.startswith("episode ") for m, _, _ in seen)


def test_process_pool_gives_the_same_bytes(tmp_path):
    files = []
    for n in (1, 2):
        p = tmp_path / f"short-{n}.yaml"
        p.write_text(SHORT.format(n=n))
        files.append(str(p))
    params = resolve_params(ce, options={"episodes": ",".join(files), "study_seeds": "1"})
    serial = ce.run(params, RunContext())
    with ProcessPoolExecutor(2) as pool:
        parallel = ce.run(params, RunContext(executor=pool))
    assert json.dumps(plain(serial.data)) == json.dumps(plain(parallel.data))
    # the study runs went through the pool too, and decide the same verdicts
    assert [(c.id, c.verdict, plain(c.evidence)) for c in serial.claims] == \
        [(c.id, c.verdict, plain(c.evidence)) for c in parallel.claims]
    assert [a.text for a in serial.attachments] == [a.text for a in parallel.attachments]
    assert [f.svg for f in serial.figures] == [f.svg for f in parallel.figures]
    assert serial.data["episodes"][0]["states"] == ["A", "B", "A"]


@pytest.mark.parametrize("options, words", [
    ({"robot": "missing.urdf"}, "robot file not found"),
    ({"ee_frame": "gripper"}, "no frame 'gripper'"),
])
def test_bad_robot_inputs(options, words):
    with pytest.raises(InputError, match=words):
        resolve_params(ce, options=options)


def test_bad_episode_files(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(SHORT.format(n=1).replace("r_mild: 2.0", "r_mild: 0.3"))
    with pytest.raises(InputError) as err:
        resolve_params(ce, options={"episodes": str(bad)})
    assert "bad.yaml: thresholds.r_mild: must be > r_low (1), got 0.3" in str(err.value)
    link = tmp_path / "link.yaml"
    link.write_text(SHORT.format(n=1).replace("forearm_link", "elbow_link"))
    with pytest.raises(InputError, match=r"link.yaml: contacts\[0\].link: unknown link 'elbow_link'"):
        resolve_params(ce, options={"episodes": str(link)})
    twin = tmp_path / "twin.yaml"
    twin.write_text(SHORT.format(n=1))
    one = tmp_path / "one.yaml"
    one.write_text(SHORT.format(n=1))
    with pytest.raises(InputError, match="names must differ"):
        resolve_params(ce, options={"episodes": f"{twin},{one}"})


def test_import_is_cheap():
    code = ("import sys, analyses.collision_episodes; "
            "print(sorted(m for m in ('numpy', 'pinocchio', 'matplotlib', 'sympy') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_claims_on_the_text_around_the_switching_rules(suite):
    """Expected values from the episode files and the exam's eq. (10), not the code."""
    import math

    import yaml

    from robocheck.analyses.arm6r.episodes import BUILTIN_DIR

    res, _ = suite
    severe = yaml.safe_load((BUILTIN_DIR / "severe-ee-impact.yaml").read_text())
    th = severe["thresholds"]
    direct = res.claim("direct-severe")
    assert direct.verdict is Verdict.HOLDS and direct.evidence["episode"] == "severe-ee-impact"
    # (r_severe - r_mild) / (K dt) with K = 50 /s (the default observer gain) at 1 kHz
    assert direct.evidence["tau_c_needed_for_one_period_jump_N_m"] == pytest.approx(
        (th["r_severe"] - th["r_mild"]) / (50.0 * 1e-3))
    assert direct.evidence["norm_r_before"] < th["r_mild"] <= th["r_severe"] <= \
        direct.evidence["norm_r_at_switch"]

    decay = res.claim("eq10-decay")
    assert decay.verdict in (Verdict.HOLDS, Verdict.HOLDS_APPROXIMATELY)
    for m, ratio in zip((1, 2, 3), decay.evidence["ratios"]):
        assert ratio == pytest.approx(math.exp(-m), rel=0.8)  # eq. (10): e^(-K t)
    assert decay.evidence["ratios"][0] > decay.evidence["ratios"][1] > decay.evidence["ratios"][2]

    rec = res.claim("eq11-recovery")
    assert rec.verdict is Verdict.HOLDS
    assert rec.evidence["error_after_window"] < 0.1 * rec.evidence["error_at_switch"]

    det = res.claim("detect-before-switch")
    assert det.verdict is Verdict.HOLDS
    assert any(e["t_detect"] < e["t_first_transition"] for e in det.evidence["episodes"])

    # the printed law (12) keeps the position but not the A-B-A cycle in this set-up
    assert res.claim("eq12-task-space-compensation").verdict is Verdict.HOLDS
    cycle = res.claim("eq12-reflex-cycle")
    assert cycle.evidence["null_damping_default"] > 0
    assert (cycle.verdict is Verdict.HOLDS) == (
        cycle.evidence["states_literal"] == cycle.evidence["expected_states"])


def test_null_space_audit_catches_a_wrong_projector(tmp_path, monkeypatch):
    """With N^T = I - J_p^T Lambda J_p (no M^-1: not dynamically consistent) the
    null-space torque accelerates the end effector, and the audit -- which uses
    Pinocchio's forward dynamics, not the law's M^-1 -- must say so.  The wrong law
    is an injected controller, named in the episode file like any other."""
    import numpy as np

    from robocheck.analyses.arm6r import control

    class Inconsistent(control.ToolController):
        name = "inconsistent"

        def law_b(self, M, n, tau_f, Jp, jpdqd, ep, epdot, pd_ddot, r, p):
            good = super().law_b(M, n, tau_f, Jp, jpdqd, ep, epdot, pd_ddot, r, p)
            tau0 = self.reaction_gain * r - self.null_damping * p
            t0 = tau0 + n + tau_f if self.compensate_null else tau0
            bad_null = t0 - Jp.T.dot(good.Lambda).dot(Jp.dot(t0))
            return control.LawB(good.tau - good.tau_null + bad_null, bad_null, good.Minv,
                                good.Lambda, good.JMinv)

    monkeypatch.setitem(control.CONTROLLERS, "inconsistent", Inconsistent)
    f = tmp_path / "short-0.yaml"
    f.write_text(SHORT.format(n=0) + "control: {law_b: inconsistent}\n")
    res = ce.run(resolve_params(ce, options={"episodes": str(f), **NO_STUDIES}), RunContext())
    check = res.check("short-0:null-space")
    assert check.passed is False
    assert check.evidence["max"] > 1e-6 and np.isfinite(check.evidence["max"])


def test_reference_gives_the_run_s_quantities(suite):
    """reference() runs only what the quantities need, and gives the same numbers."""
    res, _ = suite
    seen = []
    ref = ce.reference(resolve_params(ce), RunContext(progress=lambda m, d=None, t=None: seen.append(m)))
    assert ref == {q.key: q.value for q in res.quantities}
    assert all(isinstance(v, float) for v in ref.values())
    assert not any(m.startswith("variant ") for m in seen)     # no claim re-runs
    assert len(seen) == len(res.data["episodes"]) + 2           # the episodes and two order runs


DIVERGING = """name: blow-up
duration: 0.1
expected_states: [A]
thresholds: {r_low: 1.0, r_mild: 2.0, r_severe: 6.0}
contacts:
  - {link: tool0, profile: spring, stiffness: 1.0e15, normal: [-1, 0, 0], start: 0.01, offset: 0.01}
"""


def test_a_failed_episode_is_a_failing_check_and_the_run_goes_on(tmp_path):
    """A simulation that diverges (a 1e15 N/m wall: explicit RK4 is unstable on it) is
    one failing check, NAME:simulation, with the one-line reason; the other episode is
    still simulated and audited."""
    bad, good = tmp_path / "blow-up.yaml", tmp_path / "short-1.yaml"
    bad.write_text(DIVERGING)
    good.write_text(SHORT.format(n=1))
    res = ce.run(resolve_params(ce, options={"episodes": f"{bad},{good}", **NO_STUDIES}), RunContext())
    check = res.check("blow-up:simulation")
    assert check.passed is False
    assert check.evidence["error"].startswith("episode blow-up: ") and "\n" not in check.evidence["error"]
    rec = res.data["episodes"][0]
    assert rec["audit"] == {"passed": False, "error": check.evidence["error"]} and rec["states"] == []
    assert res.check("short-1:replay").passed
    assert [f.id for f in res.figures] == ["episode-short-1"]
    assert any("blow-up: the simulation failed" in p for s in res.sections for p in s.paragraphs)
