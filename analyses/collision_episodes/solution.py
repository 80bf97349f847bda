"""collision-episodes read as a worked solution of Exercise 2: the control law of each state
and the transition conditions (the answer), derived in textbook order, one independent check,
the official statements beside them and a verdict with its conditions in one sentence; and
what goes to the appendix (per-episode detail, sweeps, parameters).

Nothing here computes: it arranges what the run found (the Result's checks and claims).
"""

from __future__ import annotations

from collections import Counter

import sympy as sp

from robocheck.analyses.collision_episodes.maths import STATE_DIAGRAM
from robocheck.analyses.core.result import Answer, Quantity, Verdict
from robocheck.analyses.exams.method import method

#: the exam question this analysis answers (with threshold-roc)
QUESTION = "2"
#: the independent check beside the answer: the simulator's laws, observer and transition
#: function evaluated against the exam pack's declaration of them at random states
CHECK = "kernels-follow-the-method"
#: the official statements set beside the answer (those of the run that exist), in the
#: order of the derivation
CLAIMS = ["eq9-initial-momentum", "eq10-first-order", "eq11-linear", "eq12-projector",
          "eq12-null-space", "b-redundancy", "eq13-stop", "c-moves-away", "hysteresis",
          "direct-severe", "b-to-c", "severity-spread"]
#: what a statement that does not hold (or holds only approximately) is, in a few words
SHORT = {
    "eq12-projector": "(12)'s projector as printed (its sizes do not match)",
    "eq12-null-space": "(12)'s null space as printed (nothing compensates gravity there)",
    "severity-spread": "telling mild from severe contacts by ‖r‖ alone (‖r‖ = ‖J_cᵀ F‖ depends "
                       "on where and how the force acts)",
    "eq9-initial-momentum": "(9) without the initial momentum (a start in motion)",
    "eq10-first-order": "(10) in discrete time (a discretisation error)",
    "eq11-linear": "(11)'s exact linearisation (the zero-order hold of the sampled law)",
    "direct-severe": "a direct A → C (only when ‖r‖ jumps the band within one period)",
    "jacobian-nonsingular": "a nonsingular J along the studies",
    "r-low-floor": "r_low above the noise floor (not for every sensing draw)",
}
#: the figures kept in the solution: the state diagram and the two decisive episodes (the
#: hysteresis of B ⇄ A, the severe impact to C)
SOLUTION_FIGURES = (STATE_DIAGRAM, "episode-hover-hysteresis", "episode-severe-ee-impact")
#: the sections kept in the solution (the robot and task: the verdict's conditions)
SOLUTION_SECTIONS = ("robot",)


#: the first sentence of a long finding, by claim and verdict: what the verdict box shows of
#: it (the finding's own numbers follow); each says only what that verdict already means
LEADS = {
    ("eq9-initial-momentum", Verdict.HOLDS_APPROXIMATELY):
        "Exact from a start at rest; from a start in motion (9) as printed begins with the "
        "transient of the omitted K M(q(0)) q̇(0).",
    ("eq10-first-order", Verdict.HOLDS_APPROXIMATELY):
        "Holds up to the discretisation error of the sampled residual and the noise of "
        "differentiated encoder signals.",
    ("direct-severe", Verdict.HOLDS_APPROXIMATELY):
        "A severe collision goes A → C directly only when ‖r‖ crosses the band [r_mild, "
        "r_severe) within one control period; otherwise it goes A → B → C.",
    ("jacobian-nonsingular", Verdict.HOLDS_APPROXIMATELY):
        "J is nonsingular along the suite's motions; runs of the studies came close to a "
        "singularity.",
    ("r-low-floor", Verdict.HOLDS_APPROXIMATELY):
        "r_low clears the floor of ‖r‖ without contact for the suite's sensing, not for every "
        "sensing draw or motion of the studies.",
    ("eq11-linear", Verdict.HOLDS_APPROXIMATELY):
        "Exact for the continuous law; the sampled law departs from ë + K_D ė + K_P e = 0 "
        "by the error of its zero-order hold.",
}


def lead_findings(claims) -> None:
    """Put the sentence of :data:`LEADS` before the finding it leads, where one is written."""
    for c in claims:
        lead = LEADS.get((c.id, c.verdict))
        if lead and not c.finding.startswith(lead):
            c.finding = f"{lead} {c.finding[:1].upper()}{c.finding[1:]}"


def threshold_quantities(ev) -> list[Quantity]:
    """The thresholds most of the suite's episodes ran with, as typeset quantities [N m]."""
    sets = Counter((ep.thresholds.r_low, ep.thresholds.r_mild, ep.thresholds.r_severe)
                   for ep in ev.episodes)
    (values, count), = sets.most_common(1) or [((float("nan"),) * 3, 0)]
    share = "every episode" if count == len(ev.episodes) else f"{count} of {len(ev.episodes)} episodes"
    names = ("r_low", "r_mild", "r_severe")
    m = method()  # what each threshold is for: the pack's rules that name it
    what = [m.rules_naming(n) or "named by no rule of the pack" for n in names]
    return [Quantity(n, float(f"{v:.3g}"), f"threshold on ‖r‖ ({w}), as {share} ran (to 3 "
                     "significant digits)", "N m", sp.Symbol(n)) for n, v, w in zip(names, values, what)]


def derivation(ev) -> list[str]:
    """The answer derived in textbook order: the residual, the law of each state, the
    conditions.  Every paragraph is the pack's (:class:`~.exams.method.Method`): the worked
    answer's reasoning for the residual and each law where the pack gives it, else their
    meanings; the rules said from the pack (:meth:`~.exams.method.Method.rules_text`),
    with the thresholds the episodes ran with."""
    m = method()
    th = {q.key: q.value for q in threshold_quantities(ev)}
    res = m.residual
    out = [res.derivation or f"The residual r of {res.source}: {res.meaning}."]
    for state, law in m.laws.items():
        said = law.derivation or f"{law.meaning}."
        out.append(f"State {state}, {law.source}: {said}"
                   + (f" {state} is final." if m.final(state) else ""))
    names = [n for n in m.thresholds if n in th]
    out.append(f"Transitions: ‖r‖ against the thresholds {', '.join(names)}: {m.rules_text()}. "
               "The episodes ran with " + ", ".join(f"{n} = {th[n]:.3g}" for n in names)
               + " N m.")
    return out


def verdict(ev, claims) -> str:
    """The verdict with its conditions, one sentence, from the claims' verdicts."""
    from robocheck.analyses.collision_episodes.narrative import robot_name

    recs = ev.records
    ok = sum(1 for r in recs if r["audit"].get("passed"))
    matched = sum(1 for r in recs if r["audit"].get("expected_states_matched"))
    by_id = {c.id: c for c in claims}
    wrong = [SHORT.get(i, by_id[i].source) for i in CLAIMS + list(SHORT)
             if i in by_id and by_id[i].verdict is Verdict.DOES_NOT_HOLD]
    approx = [SHORT.get(i, by_id[i].source) for i in CLAIMS
              if i in by_id and by_id[i].verdict is Verdict.HOLDS_APPROXIMATELY]
    wrong = list(dict.fromkeys(wrong))
    rate = ev.params["control_rate"]
    laws = ", ".join(law.source for law in method().laws.values())
    out = (f"The laws of {laws} with the conditions of the exam's state diagram give the "
           f"behaviour asked on {len(recs)} episodes of the {robot_name(ev)} arm at {rate:g} Hz "
           f"(states as expected in {matched}, every audit passed in {ok})")
    if wrong:
        out += "; what does not hold: " + "; ".join(wrong)
    if approx:
        out += "; what holds only approximately: " + "; ".join(approx)
    return out + "."


def answers(ev, claims, formulas) -> list[Answer]:
    """The worked solution: one :class:`Answer`, question 2; ``formulas`` the method's
    quantities (:func:`.maths.quantities`), of which the answer lists those as implemented
    and the conditions, then the thresholds."""
    from robocheck.analyses.collision_episodes.maths import answer_keys

    present = {c.id for c in claims}
    keys = answer_keys(formulas) + [q.key for q in threshold_quantities(ev)]
    return [Answer(QUESTION, keys, derivation(ev), CHECK,
                   [i for i in CLAIMS if i in present], verdict(ev, claims),
                   figures=[STATE_DIAGRAM])]


def mark_appendix(res) -> None:
    """Evidence rather than solution to the appendix: every table (the suite's per-episode
    rows, the profile, the home pose, the claims' sweeps), every episode figure but the
    decisive two, the sections of what was built and of each episode."""
    for t in res.tables:
        t.appendix = True
    for f in res.figures:
        f.appendix = f.id not in SOLUTION_FIGURES
    for s in res.sections:
        s.appendix = s.id not in SOLUTION_SECTIONS
