"""Judging Exercise 2 laws numerically at seeded random states of the built-in 6R arm.

An answer to ``rdot``, ``tau_A``, ``tau_B`` or ``tau_C`` is parsed into a
law tree (:mod:`~robocheck.analyses.grading.laws`) and evaluated, like the
reference law of the official solution (:func:`reference`, the exam pack's declaration,
with the projector of (12) corrected to the 3x6 ``J_p``), at :data:`STATES` random
states of the collision-episodes arm (``lwr6r``): ``q`` within 0.4 rad of
the home pose and away from singularities, ``dq`` within 1 rad/s;
``M, C, g`` from Pinocchio, ``x = f(q)``, ``J = (J_p; J_phi)`` from the task
kernel, ``Jdot`` (a matrix, by a central difference of ``J`` along ``dq``;
``Jdot dq`` agrees with the kernel's), ``Lambda = (J_p M^-1 J_p^T)^-1``,
random positive diagonal or symmetric positive definite gains, random
desired values and ``tau_0 = K_r r`` -- so ``tau_0`` may be left symbolic or
written as ``K_r @ r``.

Law B is compared through two parts: its task-space part ``J_p M^-1 tau``
(what the end effector feels) and its null-space part, the change of
``tau`` with ``tau_0``.  So the dynamically consistent projector in any
correct algebraic form is accepted, and so is a law that also compensates
``C dq + g + tau_f`` in the null space (the tool's own law B).

The solution's allowances are part of the reference: the pack declares the
variants a law's solution allows (``method.yaml`` ``accepted``: law (13) with
the joint velocity damping ``- D dq`` or ``- K_D dq`` the text after (13)
allows), and an answer matching one is correct, with the pack's note.

Credit that follows the error -- the rules, as a teacher would apply them:

1. *A slip earns credit only as the answer's one difference.*  The pack
   declares the slips of each law (``slips``: ``projector_full_J``, the
   printed (12)'s 6x6 ``J`` where the projector needs ``J_p``;
   ``gains_of_6d_task``, the 6x6 ``K_P, K_D`` of (11) where (12) has its
   3x3 ``K_Pp, K_Dp``; ``transposed_jacobian``, ``J_p`` for ``J_p.T`` or
   the reverse).  The answer with the slip corrected is judged like any
   answer; only when it then agrees with the law (or an allowed variant)
   is the slip ``recognised`` -- the id a rubric rule may credit.  So the
   printed (12) copied as printed earns the rubric's share, because the
   solution itself makes that slip and nothing else is wrong; the printed
   (12) read with its misplaced parenthesis (``J_p M^-1 (C dq + g +
   tau_f)``, a 3-vector, added to 6-vectors) is a second error, and scores
   what the same grouping with ``J_p`` scores: 0.
2. *Two slips together* are both said ("two slips together: ..."), with no
   recognised id: neither is the answer's only difference.
3. *A slip beside another error* ("two or more errors: ..."): the slip is
   said, the rest judged on the corrected law, nothing recognised.
4. *One error in an evaluable law* is named when the law with exactly that
   error reproduces the answer at every state: the errors the pack declares
   (``method.yaml`` ``errors``, each with its words: a term dropped, as
   ``gravity_missing_13``, or a sub-expression written as another, as
   ``sign_error_10`` and ``missing_projector``, ``tau_0`` added without the
   projector); else one term of
   one of the law's sums missing (``missing_term``) or with its sign flipped
   (``sign_error``), the term named (the Coriolis term of (11) ``C dq`` with
   its sign flipped, say); for law B, a null-space torque that still reaches
   the end effector (``projector_not_dynamically_consistent``).  An answer
   with two errors gets the first disagreement in numbers and no cause.
5. A law that cannot be evaluated, and no declared slip repairs, is said as
   such (the operands and their shapes), naming a slip's name where it
   appears (``J is written where the law has J_p``), with no credit.

>>> judge_exercise2("tau_C", "g + K_r @ r").verdict.value
'correct'
>>> judge_exercise2("tau_C", "K_r @ r").evidence["recognised"]
['gravity_missing_13']
"""

from __future__ import annotations

import functools
from typing import Any

import numpy as np

from robocheck.analyses.grading.exercise1 import answer_seed
from robocheck.analyses.grading.laws import (LawEvaluationError, children, count_nodes, evaluate,
                                             law_text, parse_law, rewrite)
from robocheck.analyses.grading.parse import ParseError, parse_answer
from robocheck.analyses.grading.rubric import recognised_ids
from robocheck.analyses.grading.verdict import AnswerJudgement, Verdict

#: random states per answer
STATES = 4
#: relative tolerance of a match, on the norm of the difference
RTOL = 1e-7


def reference(key: str) -> str:
    """The reference law of an answer key: the exam pack's declaration (``method.yaml``:
    (10)-(13), (12) with the 3x6 ``J_p`` in the projector), as text in the law syntax.

    >>> reference("tau_C")
    'g + K_r @ r'
    """
    from robocheck.analyses.exams.method import method

    return method().reference(key)


def accepted(key: str) -> tuple:
    """The variants of ``key``'s law that the solution allows, as ``(text, note)`` pairs
    (the pack's ``accepted``: law (13) with joint damping).

    >>> [text for text, _ in accepted("tau_C")]
    ['g + K_r @ r - D @ dq', 'g + K_r @ r - K_D @ dq']
    """
    from robocheck.analyses.exams.method import method

    law = method().law_of(key)
    return law.accepted if law is not None else ()


def slips(key: str) -> tuple:
    """The recognised slips of ``key``'s answers, ``(id, kind, names)`` (the pack's ``slips``)."""
    from robocheck.analyses.exams.method import method

    law = method().law_of(key)
    return law.slips if law is not None else ()


def mutations(key: str) -> list[tuple[str, object]]:
    """``(error id, law tree)``: the reference law of ``key`` and each accepted variant with
    one of the errors the pack declares for it (``errors``: a term dropped, a sub-expression
    written as another) -- law (13) without gravity, with or without the damping.

    >>> [(e, law_text(t)) for e, t in mutations("tau_C")]
    [('gravity_missing_13', 'K_r @ r'), ('gravity_missing_13', 'K_r @ r - D @ dq'), ('gravity_missing_13', 'K_r @ r - K_D @ dq')]
    """
    from robocheck.analyses.exams.method import method
    from robocheck.analyses.grading.laws import dropped

    law = method().law_of(key)
    if law is None:
        return []
    out: list[tuple[str, object]] = []
    for ref in (reference(key), *(text for text, _ in accepted(key))):
        tree = _law(ref)
        for eid, kind, term, new in law.errors:
            wrong = (dropped(tree, term) if kind == "drop"
                     else rewrite(tree, lambda t, term=term, new=new: new if t == term else None))
            if wrong != tree:
                out.append((eid, wrong))
    return out


#: what the judges' own errors are, in the feedback's words (the pack's slips and errors say
#: their own: :func:`_words`)
RECOGNISED = {
    "projector_not_dynamically_consistent": "the null-space projector is not dynamically "
                                            "consistent: tau_0 still accelerates the end effector "
                                            "(J_p M^-1 N^T tau_0 != 0); use N^T = I - J_p^T Lambda J_p M^-1",
}


def _words(key: str, eid: str) -> str:
    """An error's or slip's words: the pack's (``says``), else the judges' own, else its id."""
    return _pack_words(key).get(eid) or RECOGNISED.get(eid) or eid.replace("_", " ")


def _pack_words(key: str) -> dict:
    """What the pack says each slip and error of ``key``'s law is (``says``), by id."""
    from robocheck.analyses.exams.method import method

    law = method().law_of(key)
    return dict(law.words) if law is not None else {}


@functools.lru_cache(maxsize=1)
def _robot():
    from robocheck.analyses.arm6r.robot import load_robot

    return load_robot()


def random_states(seed: int, count: int = STATES) -> list[dict[str, np.ndarray]]:
    """``count`` consistent states of the 6R arm with random gains and desired values.

    >>> s = random_states(1, 1)[0]
    >>> s["J_p"].shape, s["Lambda"].shape, bool(np.allclose(s["Jdot"] @ s["dq"], s["jdqd"], atol=1e-5))
    ((3, 6), (3, 3), True)
    """
    from robocheck.analyses.arm6r.robot import HOME, coriolis_matrix, gravity_torques, inertia_matrix
    from robocheck.analyses.arm6r.task import analytic_jacobian, task_terms

    robot = _robot()
    data = robot.new_data()
    rng = np.random.default_rng(seed)
    states = []
    while len(states) < count:
        q = np.array(HOME) + rng.uniform(-0.4, 0.4, 6)
        dq = rng.uniform(-1.0, 1.0, 6)
        x, J, jdqd, _ = task_terms(robot, data, q, dq)
        J = J.copy()
        if np.linalg.cond(J) > 1e4:
            continue  # near a singularity: redraw
        h = 1e-6
        Jdot = (analytic_jacobian(robot, data, q + h * dq) - analytic_jacobian(robot, data, q - h * dq)) / (2 * h)
        M = inertia_matrix(robot, data, q).copy()
        C = coriolis_matrix(robot, data, q, dq)
        g = gravity_torques(robot, data, q)
        J_p = J[:3]
        s = {"q": q, "dq": dq, "M": M, "C": C, "g": g, "J": J, "J_p": J_p, "J_phi": J[3:],
             "Jdot": Jdot, "Jdot_p": Jdot[:3], "jdqd": jdqd, "f": x, "f_p": x[:3], "I": np.eye(6),
             "K": np.diag(rng.uniform(5, 50, 6)), "K_r": np.diag(rng.uniform(0.5, 2, 6)),
             "K_P": _spd(rng, 6), "K_D": _spd(rng, 6), "K_Pp": _spd(rng, 3), "K_Dp": _spd(rng, 3)}
        for name, n in (("x_d", 6), ("dx_d", 6), ("ddx_d", 6), ("p_d", 3), ("dp_d", 3),
                        ("ddp_d", 3), ("tau_c", 6), ("r", 6), ("tau_f", 6)):
            s[name] = rng.uniform(-1, 1, n)
        # from its own stream, so that the states drawn before D was declared stay the same
        s["D"] = _spd(np.random.default_rng((seed, len(states))), 6)
        states.append(with_definitions(s))
    return states


def with_definitions(s: dict, m=None) -> dict:
    """The state ``s`` with the pack's definitions evaluated on it, in their order (``Lambda
    = inv(J_p @ inv(M) @ J_p.T)``, ``tau_0 = K_r @ r``, ``x = f``, ``dx = J @ dq`` ...): an
    answer may use a defined name, and its value is the definition's (``m``: the method;
    default the pack in use's)."""
    from robocheck.analyses.exams.method import method

    values = dict(s)
    for name, law in (method() if m is None else m).definitions.items():
        value = evaluate(law.tree, values)
        # a vector as the state's vectors are, (n,) -- the evaluator's columns are (n, 1)
        values[name] = value[:, 0] if value.ndim == 2 and value.shape[1] == 1 else value
    return values


def _spd(rng, n: int) -> np.ndarray:
    A = rng.uniform(-1, 1, (n, n))
    return A @ A.T + n * np.eye(n)


@functools.lru_cache(maxsize=16)
def _law(text: str):
    return parse_law(text)


def _values(law, states) -> list[np.ndarray]:
    return [evaluate(law, s) for s in states]


def _close(a: np.ndarray, b: np.ndarray) -> bool:
    if a.shape != b.shape:
        return False
    scale = max(np.linalg.norm(a), np.linalg.norm(b), 1e-12)
    return bool(np.linalg.norm(a - b) <= RTOL * scale)


def _first_difference(a: list, b: list) -> dict:
    for k, (x, y) in enumerate(zip(a, b)):
        if not _close(x, y):
            i = int(np.argmax(np.abs(x - y).ravel())) if x.shape == y.shape else 0
            return {"state": k + 1, "component": i + 1, "answer": float(x.ravel()[i]),
                    "reference": float(y.ravel()[i])}
    return {}


def _describe(d: dict, what: str = "") -> str:
    return (f"at test state {d['state']}{what}, component {d['component']}: your answer gives "
            f"{d['answer']:.6g}, the reference {d['reference']:.6g}")


def judge_exercise2(key: str, answer: Any, max_score: float = 1.0) -> AnswerJudgement:
    """Judge one Exercise 2 law (raw text) for ``key`` at seeded random states.

    ``method`` is ``"numeric"`` (or ``"shape"`` when the law cannot be
    evaluated); ``evidence`` holds the seed, the number of states, the first
    disagreement (state, component, both values), ``recognised`` (the ids a rubric
    may credit: the answer's one error) and ``named`` (every error the feedback
    names, credited or not); an
    answer matching a variant the solution allows has ``outcome``
    ``"accepted_variant"`` and the ``variant``.
    """
    try:
        law = parse_answer(key, answer)
    except ParseError as exc:
        return AnswerJudgement.unreadable(key, exc.reason, max_score)
    seed = answer_seed(key, answer)
    states = random_states(seed)
    evidence: dict[str, Any] = {"seed": seed, "states": len(states), "reference": reference(key),
                                "recognised": []}
    targets = _targets(key, states)
    values = _try_values(law, states)
    if values is not None:
        hit = _matching_target(key, law, values, targets, states)
        if hit is not None:
            text, note = hit
            if not note:
                feedback = "correct (task-space and null-space parts)" if key == "tau_B" else "correct"
                return AnswerJudgement(key, Verdict.CORRECT, max_score, max_score, "numeric",
                                       feedback, evidence)
            return AnswerJudgement(key, Verdict.CORRECT, max_score, max_score, "numeric", note,
                                   {**evidence, "outcome": "accepted_variant", "variant": text})
    found, repaired = _slips_of(key, law, values is not None, targets, states)
    if found:
        message = "" if values is not None else _evaluation_error(law, states)
        return _slipped(key, found, message, max_score, evidence)
    if values is None:
        message = _evaluation_error(law, states)
        if repaired is None:
            return _unevaluable(key, law, message, max_score, evidence)
        # a slip made it evaluable, but it is wrong besides: both are said, no single cause
        ids, tree = repaired
        j = _judge_values(key, tree, _values(tree, states), states, max_score, dict(evidence))
        said = "; ".join(_slip_words(key, i, law) for i in ids)
        extra = j.evidence.get("recognised") or []
        feedback = (f"two or more errors: {said}; corrected for that, the law is still wrong: "
                    f"{j.feedback}" if not extra else
                    f"two or more errors: {said}; and {j.feedback}")
        evidence.update({k: v for k, v in j.evidence.items() if k != "recognised"},
                        error=message, slips=list(ids), also=list(extra),
                        named=list(ids) + [e for e in extra if e not in ids])
        return AnswerJudgement(key, Verdict.INCORRECT, 0.0, max_score, "shape", feedback, evidence)
    return _judge_values(key, law, values, states, max_score, evidence)


def _targets(key, states) -> list:
    """``(text, note, tree, values)`` of the reference (note "") and each accepted variant."""
    out = []
    for text, note in ((reference(key), ""), *accepted(key)):
        tree = _law(text)
        out.append((text, note, tree, _values(tree, states)))
    return out


def _try_values(law, states):
    try:
        return _values(law, states)
    except LawEvaluationError:
        return None


def _evaluation_error(law, states) -> str:
    try:
        _values(law, states)
    except LawEvaluationError as exc:
        return str(exc)
    return ""


def _agree(key, law, values, target_tree, target_values, states) -> bool:
    """Whether a law agrees with a target at every state (law B: through its two parts)."""
    if values[0].shape != target_values[0].shape:
        return False
    if key != "tau_B":
        return all(_close(a, b) for a, b in zip(values, target_values))
    task_ok, null_ok = _b_parts(law, values, target_tree, target_values, states)[:2]
    return task_ok and null_ok


def _matching_target(key, law, values, targets, states):
    for text, note, tree, target_values in targets:
        if _agree(key, law, values, tree, target_values, states):
            return text, note
    return None


def _slip_trees(law, kind: str, names: tuple) -> list:
    """The answer with one slip corrected: every occurrence renamed (``rename``), or one
    occurrence's transpose undone or added (``transpose``: one tree per occurrence); empty
    when the answer does not use the names."""
    from robocheck.analyses.grading import laws as L

    if kind == "rename":
        mapping = dict(names)
        if not any(n in mapping for n in _names_in(law)):
            return []
        return [rewrite(law, lambda t: L.Name(mapping[t.name])
                         if isinstance(t, L.Name) and t.name in mapping else None)]
    out = []
    count = count_nodes(law, lambda t: (isinstance(t, L.Transpose) and isinstance(t.arg, L.Name)
                                   and t.arg.name in names)
                   or (isinstance(t, L.Name) and t.name in names))
    for k in range(count):
        out.append(_toggle(law, names, k))
    return out


def _names_in(law) -> set:
    from robocheck.analyses.grading import laws as L

    found = set()

    def visit(t):
        if isinstance(t, L.Name):
            found.add(t.name)
        for child in children(t):
            visit(child)
    visit(law)
    return found


def _toggle(law, names, which: int):
    """``law`` with occurrence ``which`` of a name of ``names`` transposed (or ``X.T`` untransposed)."""
    from robocheck.analyses.grading import laws as L

    seen = [0]

    def change(t):
        if isinstance(t, L.Transpose) and isinstance(t.arg, L.Name) and t.arg.name in names:
            hit, seen[0] = seen[0] == which, seen[0] + 1
            return t.arg if hit else t
        if isinstance(t, L.Name) and t.name in names:
            hit, seen[0] = seen[0] == which, seen[0] + 1
            return L.Transpose(t) if hit else t
        return None
    return rewrite(law, change)


def _slips_of(key, law, evaluable: bool, targets, states):
    """``(ids, None)`` when correcting the slips ``ids`` (one, or two together) makes the
    answer agree with the law or an accepted variant, else ``((), repaired)``: ``repaired``
    ``(ids, tree)`` the first correction that makes an unevaluable answer evaluable (or None)."""
    from itertools import combinations

    singles = [(sid, _slip_trees(law, kind, names)) for sid, kind, names in slips(key)]
    singles = [(sid, trees) for sid, trees in singles if trees]
    candidates = [((sid,), tree) for sid, trees in singles for tree in trees]
    by_id = {sid: (kind, names) for sid, kind, names in slips(key)}
    for (a, trees), (b, _) in combinations(singles, 2):
        candidates += [((a, b), t2) for t1 in trees for t2 in _slip_trees(t1, *by_id[b])]
    repaired = None
    for ids, tree in candidates[:64]:
        values = _try_values(tree, states)
        if values is None:
            continue
        if _matching_target(key, tree, values, targets, states) is not None:
            return (ids, tree, law), None
        if not evaluable and repaired is None:
            repaired = (ids, tree)
    return (), repaired


def _slip_words(key, sid, law, tree=None) -> str:
    """What a slip is, in words: a transpose by the factor it toggles; a slip the pack gives
    words (``says``) by them; a rename it does not by the names written for others."""
    kind, names = next(((k, n) for s_id, k, n in slips(key) if s_id == sid), ("", ()))
    if kind == "transpose" and (tree is not None or sid not in _pack_words(key)):
        before, after = _toggled_names(law, tree) if tree is not None else ("", "")
        return (f"transposed Jacobian: {before} is written where the law has {after}"
                if before else "transposed Jacobian")
    if kind == "rename" and sid not in _pack_words(key):
        return "; ".join(f"{a} written where the law has {b}" for a, b in names)
    return _words(key, sid)


def _toggled_names(law, tree) -> tuple[str, str]:
    """The first factor where ``law`` and its corrected ``tree`` differ, as text of both."""
    from robocheck.analyses.grading import laws as L

    if law == tree:
        return "", ""
    a, b = children(law), children(tree)
    if type(law) is not type(tree) or len(a) != len(b) or not a:
        return law_text(law), law_text(tree)
    if isinstance(law, L.Transpose) != isinstance(tree, L.Transpose):
        return law_text(law), law_text(tree)
    for x, y in zip(a, b):
        if x != y:
            return _toggled_names(x, y)
    return "", ""


def _slipped(key, found, message, max_score, evidence):
    """An answer whose only difference from the law is the slip(s) ``found``; ``message``
    why it cannot be evaluated as written ("" if it can)."""
    ids, tree, law = found
    words = [_slip_words(key, i, law, tree) for i in ids]
    evidence["slips"] = evidence["named"] = list(ids)
    if len(ids) == 1:
        # the one difference: recognised, so a rubric rule may credit it
        evidence["recognised"] = list(ids)
        feedback = f"{words[0]}; that is the answer's only slip: corrected, the law is right"
    else:
        # two slips together: both said, neither is the answer's only difference
        feedback = "two slips together: " + "; and ".join(words)
    if message:
        evidence["error"] = message
        feedback += f" (as written: {message})"
    return AnswerJudgement(key, Verdict.INCORRECT, 0.0, max_score, "shape" if message else "numeric",
                           feedback, evidence)


def _unevaluable(key, law, message, max_score, evidence):
    evidence["error"] = message
    also = [f"{a} is written where the law has {b}" for sid, kind, names in slips(key)
            if kind == "rename" for a, b in names
            if a in _names_in(law) and a not in _names_in(_law(reference(key)))]
    feedback = f"the law cannot be evaluated: {message}"
    if also:
        feedback += f" (also, {'; '.join(also)})"
    return AnswerJudgement(key, Verdict.INCORRECT, 0.0, max_score, "shape", feedback, evidence)


def _judge_values(key, law, values, states, max_score, evidence):
    """An evaluable answer that matches neither the law nor a variant, nor a slip of it."""
    expected = _values(_law(reference(key)), states)
    if values[0].shape != expected[0].shape:
        shapes = f"{values[0].shape} against {expected[0].shape}"
        evidence["shape"] = shapes
        return AnswerJudgement(key, Verdict.INCORRECT, 0.0, max_score, "shape",
                               f"the law has shape {shapes} of the reference", evidence)
    detail = ""
    if key == "tau_B":
        task_ok, null_ok, task, task_ref, null, null_ref = _b_parts(
            law, values, _law(reference(key)), expected, states)
        evidence.update(task_space_part=task_ok, null_space_part=null_ok)
        if task_ok:
            detail = _describe(_first_difference(null, null_ref),
                               " (null-space part, the torque from tau_0)")
        else:
            detail = _describe(_first_difference(task, task_ref), " (task-space part J_p M^-1 tau)")
    found = _mutation_of(key, values, states)
    if found:
        error, words = found
        evidence["recognised"] = [error] if error in recognised_ids() else []
        evidence["error_class"] = error
        evidence["named"] = [error]
    elif key == "tau_B" and not _null_space_only(null, states):
        # tau_0 reaches the end effector: the projector is not dynamically consistent
        error = "projector_not_dynamically_consistent"
        evidence["recognised"] = evidence["named"] = [error]
        words = _words(key, error)
    else:
        words = ""
    first = _first_difference(values, expected)
    evidence["first_disagreement"] = first
    feedback = "; ".join([w for w in (words,) if w] + [detail or _describe(first)])
    return AnswerJudgement(key, Verdict.INCORRECT, 0.0, max_score, "numeric", feedback, evidence)


def _null_space_only(null, states) -> bool:
    leak = _parts(null, states)
    return all(np.linalg.norm(t) <= 1e-6 * max(1.0, np.linalg.norm(n)) for t, n in zip(leak, null))


def _mutation_of(key, values, states):
    """``(id, words)`` when the answer is the law (or a variant) with one recognised error:
    a named one of :func:`mutations`, else one term of the law missing (``missing_term``)
    or with its sign flipped (``sign_error``), the term named; None otherwise."""
    for error, tree in mutations(key):
        if all(_close(a, b) for a, b in zip(values, _values(tree, states))):
            return error, _words(key, error)
    for text, _ in ((reference(key), ""), *accepted(key)):
        for kind, term, tree in _term_mutations(_law(text)):
            other = _try_values(tree, states)
            if other is not None and all(_close(a, b) for a, b in zip(values, other)):
                shown = law_text(term)
                if kind == "missing_term":
                    return kind, f"missing term: the term {shown} is missing"
                return kind, f"sign error: the term {shown} has the wrong sign"
    return None


def _term_mutations(law):
    """``(kind, term, tree)``: ``law`` with one term of one of its sums dropped
    (``missing_term``) or negated (``sign_error``), and the whole law negated."""
    from robocheck.analyses.grading import laws as L

    sums = []

    def visit(t):
        if isinstance(t, L.Add):
            sums.append(t)
        for c in children(t):
            visit(c)
    visit(law)
    for s in sums:
        for k, term in enumerate(s.terms):
            rest = s.terms[:k] + s.terms[k + 1:]
            dropped = rest[0] if len(rest) == 1 else L.Add(rest)
            flipped = term.arg if isinstance(term, L.Neg) else L.Neg(term)
            negated = L.Add(s.terms[:k] + (flipped,) + s.terms[k + 1:])
            shown = term.arg if isinstance(term, L.Neg) else term
            for kind, new in (("missing_term", dropped), ("sign_error", negated)):
                yield kind, (term if kind == "missing_term" else shown), \
                    rewrite(law, lambda t, s=s, new=new: new if t is s else None)
    yield "sign_error", law, L.Neg(law)


def _parts(values, states):
    """The task-space part ``J_p M^-1 tau`` of each state's torque."""
    return [s["J_p"] @ np.linalg.solve(s["M"], v) for v, s in zip(values, states)]


def _b_parts(law, values, target_tree, target_values, states):
    """Law B's two parts against a target: ``(task_ok, null_ok, task, task_ref, null, null_ref)``."""
    without = [{**s, "tau_0": np.zeros(6), "r": np.zeros(6)} for s in states]
    null = [v - w for v, w in zip(values, _values(law, without))]
    null_ref = [v - w for v, w in zip(target_values, _values(target_tree, without))]
    task, task_ref = _parts(values, states), _parts(target_values, states)
    task_ok = all(_close(a, b) for a, b in zip(task, task_ref))
    null_ok = all(_close(a, b) for a, b in zip(null, null_ref))
    return task_ok, null_ok, task, task_ref, null, null_ref
