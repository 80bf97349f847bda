"""The simulator's kernels held to the exam pack's declared method (laws, observer, rules).

Expected values are the declaration itself, evaluated by the law-tree evaluator at
seeded random states of the real arm (Pinocchio); a kernel that drifts, or a
declaration edited without its kernel, must show as a deviation, never as a pass.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from robocheck.analyses.arm6r import control, declared, statemachine
from robocheck.analyses.exams import EXAM_ENV, copy_pack, exam


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_every_kernel_equals_the_declaration_at_random_states(seed):
    rows = declared.kernel_deviations(seed)
    assert {r["declared"] for r in rows} == {"eq. (9)", "eq. (11)", "eq. (12)", "eq. (13)"}
    assert len(rows) == 9 and all(r["states"] >= declared.STATES for r in rows)
    for r in rows:
        assert r["deviation"] < declared.TOLERANCE, r


def test_a_kernel_that_drifts_is_caught(monkeypatch):
    # law (13) without its gravity term: the check must see it
    monkeypatch.setattr(control, "law_c", lambda g, r, Kr, qdot, damping, M: Kr * r)
    rows = {r["kernel"]: r["deviation"] for r in declared.kernel_deviations(0, 2)}
    assert rows["law C (13), one episode"] > 1e-3
    assert rows["law C (13), batched"] < declared.TOLERANCE


def _edited_pack(tmp_path, old, new):
    dest = tmp_path / "pack"
    copy_pack(exam().id, dest)
    path = dest / "method.yaml"
    text = path.read_text()
    assert old in text
    path.write_text(text.replace(old, new, 1))
    return dest


def test_a_declaration_edited_without_its_kernel_is_caught(tmp_path, monkeypatch):
    pack = _edited_pack(tmp_path, "tau: g + K_r @ r", "tau: g + 2 * K_r @ r")
    monkeypatch.setenv(EXAM_ENV, str(pack))
    rows = {r["kernel"]: r["deviation"] for r in declared.kernel_deviations(0, 2)}
    assert rows["law C (13), one episode"] > 1e-3 and rows["law A (11), one episode"] < declared.TOLERANCE


def test_the_observer_kernels_follow_an_edited_residual(tmp_path, monkeypatch):
    # a residual whose integrand drops the Coriolis term: the kernels (which keep it) differ
    pack = _edited_pack(tmp_path, "integrand: tau + C.T @ dq - g - tau_f + r",
                        "integrand: tau - g - tau_f + r")
    monkeypatch.setenv(EXAM_ENV, str(pack))
    rows = {r["kernel"]: r["deviation"] for r in declared.kernel_deviations(0, 1)}
    assert rows["residual (9), one episode"] > 1e-6


@pytest.mark.parametrize("seed", [0, 5])
def test_the_transition_function_is_the_declared_rules(seed):
    out = declared.transition_disagreements(seed, 3000)
    assert out["disagreements"] == 0, out["first"]


def test_the_transition_function_follows_an_edited_rule(tmp_path, monkeypatch):
    # B -> A at ||r|| <= r_low (closed): the compiled bands follow the edit, case by case
    pack = _edited_pack(tmp_path, 'when: "norm_r < r_low"', 'when: "norm_r <= r_low"')
    monkeypatch.setenv(EXAM_ENV, str(pack))
    th = statemachine.Thresholds(1.0, 2.0, 6.0)
    assert statemachine.next_state("B", 1.0, th) == ("A", "||r|| <= r_low")
    assert declared.transition_disagreements(1, 1000)["disagreements"] == 0
    monkeypatch.delenv(EXAM_ENV)
    assert statemachine.next_state("B", 1.0, th) == ("B", None)


def test_a_transition_function_that_drifts_is_caught(monkeypatch):
    real = statemachine._table

    def shifted(m, th, rule):  # every band a little off: B -> A fires up to r_mild
        return real(m, dataclasses.replace(th, r_low=th.r_mild - 1e-9) if th.r_mild - 1e-9 > th.r_low
                    else th, rule)

    monkeypatch.setattr(statemachine, "_table", shifted)
    assert declared.transition_disagreements(0, 2000)["disagreements"] > 0


def test_the_compiled_bands_keep_a_state_exactly_where_no_rule_fires():
    from robocheck.analyses.exams.method import keep_band

    th = statemachine.Thresholds(1.0, 2.0, 6.0)
    for rule in statemachine.rules():
        table = statemachine.table(th, rule)
        step = statemachine.transition_function(th, rule)
        for state, rows in table.items():
            lo, hi = keep_band(rows)
            for n in np.linspace(0, 8, 801).tolist() + [1.0, 2.0, 6.0]:
                if lo <= n < hi:  # the batch skips the table inside the band
                    assert step(state, n) == (state, None), (state, n)


def test_the_derivations_say_the_rules_the_pack_declares(tmp_path, monkeypatch):
    # Exercise 2's derivations read the transition rules from the pack: with B -> A moved to
    # r_mild (no hysteresis left) both reports say so, and no longer call it a hysteresis
    from types import SimpleNamespace

    from robocheck.analyses.collision_episodes.solution import derivation
    from robocheck.analyses.exams.method import method

    said = method().rules_text()
    assert "B → A when ‖r‖ < r_low (a hysteresis" in said and "A → B when r_mild <= ‖r‖ < r_severe" in said
    pack = _edited_pack(tmp_path, '{key: trans_BA, from: B, to: A, when: "norm_r < r_low", rule: r_low}',
                        '{key: trans_BA, from: B, to: A, when: "norm_r < r_mild", rule: r_low}')
    monkeypatch.setenv(EXAM_ENV, str(pack))
    said = method().rules_text()
    assert "B → A when ‖r‖ < r_mild" in said and "hysteresis" not in said
    ep = SimpleNamespace(thresholds=SimpleNamespace(r_low=1.0, r_mild=2.0, r_severe=6.0))
    text = derivation(SimpleNamespace(episodes=[ep]))[-1]
    assert "B → A when ‖r‖ < r_mild" in text and "hysteresis" not in text


def test_the_threshold_quantities_say_the_rules_the_pack_declares(tmp_path, monkeypatch):
    # threshold-roc's r_low, r_mild, r_severe are described by the rules that name them, read
    # from the pack in use: with B -> A moved to r_mild, r_low no longer claims it
    from robocheck.analyses.threshold_roc.quantities import quantity_table

    meaning = {k: m for k, m, _, _ in quantity_table()}
    assert "B → A when ‖r‖ < r_low" in meaning["r_low"]
    assert "A → C and B → C when ‖r‖ >= r_severe" in meaning["r_severe"]
    pack = _edited_pack(tmp_path, '{key: trans_BA, from: B, to: A, when: "norm_r < r_low", rule: r_low}',
                        '{key: trans_BA, from: B, to: A, when: "norm_r < r_mild", rule: r_low}')
    monkeypatch.setenv(EXAM_ENV, str(pack))
    meaning = {k: m for k, m, _, _ in quantity_table()}
    assert "B → A" not in meaning["r_low"] and "detection threshold" in meaning["r_low"]
    assert "B → A when ‖r‖ < r_mild" in meaning["r_mild"]


def test_the_collision_answer_says_the_laws_and_thresholds_the_pack_declares(tmp_path, monkeypatch):
    # collision-episodes' derivation and threshold meanings are the pack's: a pack that says
    # its own reasoning for law (13) (and none for law (12)) is quoted, law (12) falls back
    # to its declared meaning, and r_low's rule is the one the pack declares
    from types import SimpleNamespace

    from robocheck.analyses.collision_episodes.solution import derivation, threshold_quantities

    ep = SimpleNamespace(thresholds=SimpleNamespace(r_low=1.0, r_mild=2.0, r_severe=6.0))
    ev = SimpleNamespace(episodes=[ep])
    before = derivation(ev)
    assert before[3].startswith("State C, eq. (13): the task is abandoned")
    pack = _edited_pack(tmp_path, "      the task is abandoned: gravity is cancelled",
                        "      stop the arm where it is: gravity is cancelled")
    text = (pack / "method.yaml").read_text()
    start = text.index("    derivation: >-\n      the 3-D position task")
    end = text.index("  C:\n", start)
    (pack / "method.yaml").write_text(text[:start] + text[end:].replace(
        '{key: trans_BA, from: B, to: A, when: "norm_r < r_low", rule: r_low}',
        '{key: trans_BA, from: B, to: A, when: "norm_r < r_mild", rule: r_low}'))
    monkeypatch.setenv(EXAM_ENV, str(pack))
    after = derivation(ev)
    assert after[3].startswith("State C, eq. (13): stop the arm where it is") and after[0] == before[0]
    assert after[2] == ("State B, eq. (12): position task through J_p, tau_0 = K_r r projected by "
                        "the dynamically consistent null-space projector.")
    meaning = {q.key: q.meaning for q in threshold_quantities(ev)}
    assert "B → A" not in meaning["r_low"] and "B → A when ‖r‖ < r_mild" in meaning["r_mild"]


def test_the_claims_are_the_statements_the_pack_declares(tmp_path, monkeypatch):
    # the official solution's Exercise 2 statements are the pack's (method.yaml statements):
    # a statement the pack drops leaves its study's claim out, an edited one is said as
    # edited, and one no study decides stands undecided, said so
    from robocheck.analyses.core.result import Claim, Verdict
    from robocheck.analyses.exams.method import declared_claims, said

    source, says = said("eq13-gravity")
    assert source == "text before eq. (13)" and says.startswith("in state C gravity must be cancelled")
    built = [Claim(cid, *said(cid), Verdict.HOLDS, "m") for cid in ("eq13-gravity", "hysteresis")]
    assert [c.id for c in declared_claims(built)] == ["eq13-gravity", "hysteresis"]
    pack = _edited_pack(tmp_path, "  - id: eq13-gravity\n", "  - id: eq13-gravity-gone\n")
    text = (pack / "method.yaml").read_text()
    head = '  - id: hysteresis\n    source: "text after the switching conditions"\n    says: >-\n'
    assert head in text
    (pack / "method.yaml").write_text(text.replace(head, head + "      as edited,\n", 1))
    monkeypatch.setenv(EXAM_ENV, str(pack))
    assert said("eq13-gravity") == ("", "")
    assert said("hysteresis")[1].startswith("as edited, using r_low for B → A")
    from robocheck.analyses.collision_episodes.claims import unstudied
    from robocheck.analyses.exams.method import method

    out = declared_claims([Claim(cid, *said(cid), Verdict.HOLDS, "m") for cid in ("eq13-gravity", "hysteresis")],
                          unstudied(method()))
    ids = [c.id for c in out]
    assert "eq13-gravity" not in ids and ids[0] == "hysteresis"
    assert out[0].statement.startswith("as edited")
    gone = next(c for c in out if c.id == "eq13-gravity-gone")
    assert gone.verdict is Verdict.UNDECIDED and "No study" in gone.finding
    assert gone.source == "text before eq. (13)"


@pytest.mark.parametrize("old, new, message", [
    ("  - id: eq13-gravity\n", "  - id: Eq 13!\n", "statements.22.id: a statement id is a short name"),
    ("  - id: eq13-damping\n", "  - id: eq13-gravity\n", "statement 'eq13-gravity' declared twice"),
    ("    source: \"text after eq. (13)\"\n    says: >-\n      joint velocity",
     "    where: \"text after eq. (13)\"\n    says: >-\n      joint velocity", "statements.24.where: unknown key"),
])
def test_a_malformed_statement_is_refused_at_its_line(tmp_path, old, new, message):
    from robocheck.analyses.core.errors import InputError
    from robocheck.analyses.exams import load_exam

    with pytest.raises(InputError) as err:
        load_exam(_edited_pack(tmp_path, old, new)).method  # noqa: B018
    line = str(err.value)
    assert "method.yaml" in line and message in line and "\n" not in line, line


def test_the_collision_answer_lists_the_pack_s_laws_and_conditions(tmp_path, monkeypatch):
    # the answer's formulas are the pack's laws by their own sources, whatever they are
    # numbered, and B -> A is called a hysteresis only where the pack's rule is one
    from robocheck.analyses.collision_episodes.maths import answer_keys, conditions, quantities

    keys = answer_keys(quantities())
    assert keys[:3] == ["residual_eq9_with_p0", "residual_dynamics_eq10", "law_A_eq11"]
    assert "law_B_eq12" in keys and "law_B_eq12_printed" not in keys and "residual_eq9" not in keys
    assert "hysteresis" in {q.key: q.meaning for q in conditions()}["condition_B_to_A"]
    monkeypatch.setenv(EXAM_ENV, str(_renumbered_without_hysteresis(tmp_path)))
    keys = answer_keys(quantities())
    assert "law_A_eq5" in keys and "law_A_eq11" not in keys
    assert "hysteresis" not in {q.key: q.meaning for q in conditions()}["condition_B_to_A"]


def test_a_study_whose_statements_the_pack_drops_is_not_run(tmp_path, monkeypatch):
    # the decay study decides eq10-decay alone: a pack without that statement plans none
    # of its runs, and the other studies stay
    from robocheck.analyses.collision_episodes.studies import STUDY_CLAIMS, plan_studies

    assert STUDY_CLAIMS["decay"] == ("eq10-decay",)
    params = {"study_seeds": 1, "seed": 0}
    base = {s: (_study_episode(), 0.1) for s in STUDY_CLAIMS}

    def planned():
        return {j.study for j in plan_studies(params, base, lambda ep, seed, ideal, d: (ep.name, seed))}

    assert planned() == set(STUDY_CLAIMS)
    pack = _edited_pack(tmp_path, "  - id: eq10-decay\n", "  - id: eq10-decay-unstudied\n")
    monkeypatch.setenv(EXAM_ENV, str(pack))
    assert planned() == set(STUDY_CLAIMS) - {"decay"}


def _study_episode():
    from robocheck.analyses.arm6r.episodes import BUILTIN_DIR, load_episode

    return load_episode(BUILTIN_DIR / "mild-forearm-contact.yaml")


def test_the_state_diagram_draws_the_pack_s_laws_and_rules(tmp_path, monkeypatch):
    # the diagram's circles name the pack's laws and its edges carry the pack's conditions
    # (read from the SVG's text comments, as matplotlib writes each label)
    import re

    from robocheck.analyses.collision_episodes.maths import state_diagram

    def labels():
        return re.findall(r"<!-- ([^>]{1,80}) -->", state_diagram().svg)

    before = labels()
    assert "law (11)" in before and r"$\|r\| &lt; r_{\mathrm{low}}$" in before
    assert r"$r_{\mathrm{mild}} \leq \|r\| &lt; r_{\mathrm{severe}}$" in before
    monkeypatch.setenv(EXAM_ENV, str(_renumbered_without_hysteresis(tmp_path)))
    after = labels()
    assert "law (5)" in after and "law (11)" not in after
    assert r"$\|r\| &lt; r_{\mathrm{mild}}$" in after and not any("low" in x for x in after)


def _renumbered_without_hysteresis(tmp_path):
    """A copy of the pack whose law A is eq. (5) and whose B -> A waits for r_mild."""
    pack = _edited_pack(tmp_path, "    source: eq. (11)\n", "    source: eq. (5)\n")
    text = (pack / "method.yaml").read_text()
    (pack / "method.yaml").write_text(text.replace(
        '{key: trans_BA, from: B, to: A, when: "norm_r < r_low", rule: r_low}',
        '{key: trans_BA, from: B, to: A, when: "norm_r < r_mild", rule: r_low}'))
    return pack
