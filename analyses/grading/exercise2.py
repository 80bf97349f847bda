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

Recognised errors (``evidence["recognised"]``): ``sign_error_10``,
``missing_jdot_dq``, ``projector_full_J`` (the printed (12) with the 6x6
``J``: the official solution's own slip), ``projector_not_dynamically_consistent``,
``gravity_missing_13``.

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
from robocheck.analyses.grading.laws import LawEvaluationError, evaluate, law_text, parse_law
from robocheck.analyses.grading.parse import ParseError, parse_answer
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


def mutations(key: str) -> dict[str, str]:
    """Recognised error id -> the reference law of ``key`` with that error."""
    ref = reference(key)
    out = {"rdot": {"sign_error_10": ref.replace("(tau_c - r)", "(r - tau_c)")},
           "tau_A": {"missing_jdot_dq": ref.replace(" - Jdot @ dq", "")},
           "tau_B": {"missing_jdot_dq": ref.replace(" - Jdot_p @ dq", "")},
           "tau_C": {"gravity_missing_13": ref.replace("g + ", "", 1)}}.get(key, {})
    return {e: text for e, text in out.items() if text != ref}


RECOGNISED = {
    "sign_error_10": "sign error in (10): the residual obeys rdot = K (tau_c - r), so that r "
                     "follows the collision torque tau_c with the stable first-order dynamics",
    "missing_jdot_dq": "the term -Jdot dq is missing: the task acceleration is J ddq + Jdot dq, "
                       "so the inverse has to subtract Jdot dq",
    "projector_full_J": "dimensions: J^T Lambda multiplies a 6x6 J^T by the 3x3 Lambda of the "
                        "position task; the projector needs the 3x6 J_p (I - J_p^T Lambda J_p M^-1). "
                        "The official solution's printed (12) has the same slip",
    "projector_not_dynamically_consistent": "the null-space projector is not dynamically "
                                            "consistent: tau_0 still accelerates the end effector "
                                            "(J_p M^-1 N^T tau_0 != 0); use N^T = I - J_p^T Lambda J_p M^-1",
    "gravity_missing_13": "the gravity term is missing from (13): tau = g + K_r r, so that the "
                          "robot does not fall while it reacts",
}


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
        Minv = np.linalg.inv(M)
        J_p = J[:3]
        s = {"q": q, "dq": dq, "M": M, "C": C, "g": g, "J": J, "J_p": J_p, "J_phi": J[3:],
             "Jdot": Jdot, "Jdot_p": Jdot[:3], "jdqd": jdqd, "f": x, "f_p": x[:3],
             "Lambda": np.linalg.inv(J_p @ Minv @ J_p.T), "I": np.eye(6),
             "K": np.diag(rng.uniform(5, 50, 6)), "K_r": np.diag(rng.uniform(0.5, 2, 6)),
             "K_P": _spd(rng, 6), "K_D": _spd(rng, 6), "K_Pp": _spd(rng, 3), "K_Dp": _spd(rng, 3)}
        for name, n in (("x_d", 6), ("dx_d", 6), ("ddx_d", 6), ("p_d", 3), ("dp_d", 3),
                        ("ddp_d", 3), ("tau_c", 6), ("r", 6), ("tau_f", 6)):
            s[name] = rng.uniform(-1, 1, n)
        s["tau_0"] = s["K_r"] @ s["r"]
        states.append(s)
    return states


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
    disagreement (state, component, both values) and ``recognised``.
    """
    try:
        law = parse_answer(key, answer)
    except ParseError as exc:
        return AnswerJudgement.unreadable(key, exc.reason, max_score)
    seed = answer_seed(key, answer)
    states = random_states(seed)
    evidence: dict[str, Any] = {"seed": seed, "states": len(states), "reference": reference(key),
                                "recognised": []}
    expected = _values(_law(reference(key)), states)
    try:
        values = _values(law, states)
    except LawEvaluationError as exc:
        return _unevaluable(key, law, str(exc), max_score, evidence)
    if key == "tau_B":
        return _judge_b(law, values, expected, states, max_score, evidence)
    if all(_close(a, b) for a, b in zip(values, expected)):
        return AnswerJudgement(key, Verdict.CORRECT, max_score, max_score, "numeric", "correct",
                               evidence)
    return _incorrect(key, values, expected, states, max_score, evidence)


def _unevaluable(key, law, message, max_score, evidence):
    text = law_text(law)
    if key == "tau_B" and "J.T @ Lambda" in text:
        evidence["recognised"] = ["projector_full_J"]
        feedback = f"{RECOGNISED['projector_full_J']} ({message})"
    else:
        feedback = f"the law cannot be evaluated: {message}"
    evidence["error"] = message
    return AnswerJudgement(key, Verdict.INCORRECT, 0.0, max_score, "shape", feedback, evidence)


def _incorrect(key, values, reference, states, max_score, evidence, detail=""):
    for error, text in mutations(key).items():
        if all(_close(a, b) for a, b in zip(values, _values(_law(text), states))):
            evidence["recognised"] = [error]
            break
    first = _first_difference(values, reference)
    if not first:  # shapes differ
        shapes = f"{values[0].shape} against {reference[0].shape}"
        evidence["shape"] = shapes
        return AnswerJudgement(key, Verdict.INCORRECT, 0.0, max_score, "shape",
                               f"the law has shape {shapes} of the reference", evidence)
    evidence["first_disagreement"] = first
    feedback = "; ".join([RECOGNISED[r] for r in evidence["recognised"]]
                         + [detail or _describe(first)])
    return AnswerJudgement(key, Verdict.INCORRECT, 0.0, max_score, "numeric", feedback, evidence)


def _parts(values, states):
    """The task-space part ``J_p M^-1 tau`` of each state's torque."""
    return [s["J_p"] @ np.linalg.solve(s["M"], v) for v, s in zip(values, states)]


def _judge_b(law, values, expected, states, max_score, evidence):
    if values[0].shape != expected[0].shape:
        return _incorrect("tau_B", values, expected, states, max_score, evidence)
    without = [{**s, "tau_0": np.zeros(6), "r": np.zeros(6)} for s in states]
    null = [v - w for v, w in zip(values, _values(law, without))]
    null_ref = [v - w for v, w in zip(expected, _values(_law(reference("tau_B")), without))]
    task, task_ref = _parts(values, states), _parts(expected, states)
    task_ok = all(_close(a, b) for a, b in zip(task, task_ref))
    null_ok = all(_close(a, b) for a, b in zip(null, null_ref))
    evidence.update(task_space_part=task_ok, null_space_part=null_ok)
    if task_ok and null_ok:
        return AnswerJudgement("tau_B", Verdict.CORRECT, max_score, max_score, "numeric",
                               "correct (task-space and null-space parts)", evidence)
    if task_ok:
        detail = _describe(_first_difference(null, null_ref), " (null-space part, the torque from tau_0)")
    else:
        detail = _describe(_first_difference(task, task_ref), " (task-space part J_p M^-1 tau)")
    leak = _parts(null, states)
    if not all(np.linalg.norm(t) <= 1e-6 * max(1.0, np.linalg.norm(n)) for t, n in zip(leak, null)):
        # tau_0 reaches the end effector: the projector is not dynamically consistent
        evidence["recognised"] = ["projector_not_dynamically_consistent"]
        feedback = f"{RECOGNISED['projector_not_dynamically_consistent']}; {detail}"
        return AnswerJudgement("tau_B", Verdict.INCORRECT, 0.0, max_score, "numeric", feedback,
                               evidence)
    return _incorrect("tau_B", values, expected, states, max_score, evidence, detail)
