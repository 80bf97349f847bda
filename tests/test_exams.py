"""The exam pack: its questions quoted from the exam's own text, its answer keys the
grader's, its identity the reports', and a malformed pack refused at its line.

The quoted texts are held to the exam's text the pack keeps (``exam.txt``), and that to
the exam as given (``../shared/seed/``) wherever it lies beside the checkout.
"""

import dataclasses
import re
import shutil
from pathlib import Path

import pytest

from robocheck.analyses.core.errors import InputError
from robocheck.analyses.exams import BUILTIN_PACKS, Kind, exam, load_exam

ROOT = Path(__file__).resolve().parents[1]
SEED = ROOT.parent / "shared" / "seed"
PACK = BUILTIN_PACKS["robotics2-2017-09-21"] / "exam.yaml"


def _words(text: str) -> str:
    return re.sub(r"\s+", " ", text).strip()


@pytest.fixture(scope="module")
def seed_text():
    """The exam as the pack holds it (exam.txt), without its solution."""
    text = exam().source.read_text(encoding="utf-8")
    return _words(text[:text.index("\nSolution\n")])


def test_the_pack_s_text_is_the_exam_as_given():
    seed = SEED / "robotics2-exam-2017-09-21.txt"
    if not seed.exists():
        pytest.skip(f"the exam's text as given is not beside the checkout ({seed})")
    assert exam().source.read_bytes() == seed.read_bytes()


def test_every_question_is_quoted_word_for_word_from_the_exam(seed_text):
    e = exam()
    texts = [q.text for q in e.questions] + [x.statement for x in e.exercises]
    assert len(texts) == 8
    for text in texts:
        assert _words(text) in seed_text, text[:80]
    # and together they cover the exam's questions: every bullet the exam asks
    for asked in ("Provide the symbolic expression of the inertia matrix", "Determine the symbolic",
                  "Provide the expression of the squared norm", "Analyze at least qualitatively",
                  "Specify the control laws and the transition conditions"):
        assert sum(asked in q.text for q in e.questions) == 1, asked


def test_the_sub_questions_carry_their_conditions():
    e = exam()
    b = next(q for q in e.questions if q.id == "1.3.b")
    assert len(b.context) == 2 and "uniform thin rod" in b.context[1]
    assert b.context[0] == e.exercises[0].statement and b.context[0].startswith("Consider the RP")
    assert [q.id for q in e.answered_by("rp-model")] == ["1.1", "1.2", "1.3.a"]


def test_the_grader_s_keys_are_the_pack_s():
    from robocheck.analyses.grading import keys, submission

    e = exam()
    assert keys.KEYS is e.keys
    other = submission.parse_submission(b"student: x\nexam: other\nanswers: {}\n", "s.yaml")
    assert "exam must be robotics2-2017-09-21" in other.reason
    # each key asked for by exactly one question, in the exam's order
    asked = [k for q in e.questions for k in q.keys]
    assert asked == list(e.keys) and len(set(asked)) == len(asked)
    assert {k.exercise for k in e.keys.values() if k.kind in (Kind.LAW, Kind.CONDITION)} == {2}


def test_the_report_pages_name_the_exam_from_its_pack(monkeypatch):
    from robocheck.analyses import exams
    from robocheck.reports import base, html

    renamed = dataclasses.replace(exam(), title="Robotics II, <b>3 June 2031</b>")
    monkeypatch.setattr(exams, "exam", lambda: renamed)
    html._environment.cache_clear()  # made once per process, with the pack of that moment
    try:
        page = html.render_index([], {}).decode()
    finally:
        html._environment.cache_clear()
    assert "Robotics II, &lt;b&gt;3 June 2031&lt;/b&gt;: every analysis" in page
    assert "21 September 2017" not in page
    assert base.template_environment("typst", autoescape=False).globals["exam"]() is renamed


def _edited(tmp_path, old: str, new: str, name: str = "exam.yaml") -> Path:
    """A copy of the built-in pack in ``tmp_path`` with ``old`` replaced by ``new`` in its
    file ``name``."""
    shutil.copytree(PACK.parent, tmp_path, dirs_exist_ok=True)
    path = tmp_path / name
    text = path.read_text()
    assert old in text, old
    path.write_text(text.replace(old, new, 1))
    return tmp_path


def _line_of(folder: Path, fragment: str) -> int:
    lines = (folder / "exam.yaml").read_text().splitlines()
    return next(i for i, line in enumerate(lines, 1) if fragment in line)


@pytest.mark.parametrize("old, new, at, message", [
    ("course: Robotics II", "corse: Robotics II", "corse:", "corse: unknown key"),
    ("        answered_by: [rp-model]\n", "        answered_by: [rp-modl]\n", None,
     "answered by 'rp-modl', which is not an analysis"),
    ("{name: q2_min, kind: expression,", "{name: q2_min, kind: scalar,", "name: q2_min",
     "answer_keys.6.kind: must be one of expression, vector, matrix, law, condition, got 'scalar'"),
    ('"\\\\ddot{q}(0)"], shape: [2, 1],', '"\\\\ddot{q}(0)"],', "name: qdd0",
     "a vector or matrix key needs its shape"),
    ("keys: [qdd0]", "keys: [qdd0, M]", None, "'M' is asked for by questions 1.1 and 1.2"),
    ("keys: [qdd0]", "keys: [qdd1]", None, "question 1.2 asks for 'qdd1', which is not declared"),
    ("keys: [qdd0]", "keys: []", "name: qdd0", "answer key 'qdd0' is asked for by no question"),
    ('      - id: "1.2"', '      - id: "1.1"', None, "two questions have the same id"),
    ("title: A planar RP robot", "title: [A, list]", "title: [A, list]",
     "exercises.0.title: must be a non-empty text"),
    ("rubric: rubric.yaml", "rubric: ../../etc/passwd", "rubric:",
     "rubric: must be the name of a file beside exam.yaml"),
    ("rubric: rubric.yaml", "rubric: marks.yaml", "rubric:", "marks.yaml is not in the pack's folder"),
    ('{id: eq-5, source: "eq. (5)", question: "1.2",', '{id: eq-5, source: "eq. (5)", question: "9.9",',
     "id: eq-5", "statements.6.question: no question '9.9'"),
    ("{id: U2, source:", "{id: c, source:", '"text before eq. (4)"', "statement 'c' declared twice"),
])
def test_a_malformed_pack_is_refused_at_its_line(tmp_path, old, new, at, message):
    folder = _edited(tmp_path, old, new)
    with pytest.raises(InputError) as err:
        load_exam(folder)
    text = str(err.value)
    assert text.startswith(f"{folder / 'exam.yaml'}:") and message in text, text
    assert "\n" not in text
    if at:
        assert text.split(":")[1] == str(_line_of(folder, at)), text


def test_the_pack_holds_its_rubric_and_the_grader_reads_it(tmp_path):
    from robocheck.analyses.grading.rubric import default_rubric

    assert exam().rubric == PACK.parent / "rubric.yaml"
    r = default_rubric()
    # every key a question asks for is scored (C as c), and the points are the pack file's
    assert set(r.keys) | {"C"} == set(exam().keys)
    assert "  tau_B:\n    points: 3\n" in exam().rubric.read_text() and r.points("tau_B") == 3


def test_a_pack_that_is_not_yaml_or_not_there_is_one_line(tmp_path):
    with pytest.raises(InputError, match="exam pack not found"):
        load_exam(tmp_path)
    (tmp_path / "exam.yaml").write_text("id: [unclosed\n")
    with pytest.raises(InputError, match="exam.yaml:"):
        load_exam(tmp_path)


@pytest.mark.parametrize("old, new, message", [
    ("      - tau: g + K_r @ r - D @ dq\n", "      - tau: g + K_r @ r - D @ q2\n",
     "laws.C.accepted.0.tau:"),
    ("      - tau: g + K_r @ r - K_D @ dq\n", "      - tau: g + K_r @ r - J_p @ dq\n",
     "laws.C.accepted.1.tau: g + K_r @ r - J_p @ dq: the sizes do not match"),
    ("        rename: {K_P: K_Pp, K_D: K_Dp}\n",
     "        rename: {K_P: K_Ppp}\n", "laws.B.slips.gains_of_6d_task.rename: must name declared symbols"),
    # an error the pack recognises names a term the law has, in the law syntax, with its words
    ("        drop: g\n", "        drop: tau_f\n",
     "laws.C.errors.gravity_missing_13.drop: 'tau_f' is not a term of a sum of the law"),
    ("        drop: g\n", "        drop: __import__('os')\n", "laws.C.errors.gravity_missing_13.drop:"),
    ("      replace: [tau_c - r, r - tau_c]\n", "      replace: [r - tau_c]\n",
     "dynamics.errors.sign_error_10.replace: must be a list of two"),
    ("      replace: [tau_c - r, r - tau_c]\n", "      swap: [tau_c - r, r - tau_c]\n",
     "dynamics.errors.sign_error_10: must be one of {drop"),
    ("      missing_projector:\n", "      missing projector:\n",
     "laws.B.errors.missing projector: an id is a name"),
    ("      transposed_jacobian: {transpose: [J_p]}\n", "      transposed_jacobian: {flip: [J_p]}\n",
     "laws.B.slips.transposed_jacobian: must be one of"),
])
def test_the_method_s_allowances_and_slips_are_checked_at_their_line(tmp_path, old, new, message):
    from robocheck.analyses.exams.method import method

    with pytest.raises(InputError) as err:
        load_exam(_edited(tmp_path, old, new, "method.yaml")).method  # noqa: B018
    line = str(err.value)
    assert "method.yaml:" in line and message in line and "\n" not in line, line
    # the declared allowance and slips of the built-in pack, as the exam's text says them
    m = method()
    assert [t for t, _ in m.laws["C"].accepted] == ["g + K_r @ r - D @ dq", "g + K_r @ r - K_D @ dq"]
    assert dict((i, n) for i, _, n in m.laws["B"].slips)["projector_full_J"] == (("J", "J_p"),)


@pytest.mark.parametrize("old, new, message", [
    ("  q2_min: {d_c2: default, I2: default}\n", "  q2_min: {d_c3: default}\n",
     "fixed.q2_min.d_c3: 'd_c3' is not a symbol of the exam's notation"),
    ("  q2_min: {d_c2: default, I2: default}\n", "  q2_min: {q2: default}\n",
     "fixed.q2_min.q2: default: q2 has no parameter formula above"),
    ("  q2_min: {d_c2: default, I2: default}\n", "  q2_min: {d_c2: __import__}\n",
     "fixed.q2_min.d_c2:"),
])
def test_what_a_question_fixes_is_checked_at_its_line(tmp_path, old, new, message):
    from robocheck.analyses.exams.exercise1 import load_exercise1

    with pytest.raises(InputError) as err:
        load_exam(_edited(tmp_path, old, new, "exercise1.yaml")).exercise1  # noqa: B018
    line = str(err.value)
    assert "exercise1.yaml:" in line and message in line and "\n" not in line, line


def test_a_report_runs_the_analyses_that_answer_the_packs_questions():
    """The built-in pack's report runs every analysis; a pack that asks none of the
    built-in exam's questions runs those answering its own, and the ones bound to no exam
    question (dynamic-model answers none of the built-in pack's)."""
    from robocheck.analyses.core.registry import available
    from robocheck.analyses.exams import BUILTIN_PACKS, reported, using

    names = list(available())
    assert reported(names) == names
    with using(BUILTIN_PACKS["robotics2-2017-09-21-2r"]):
        assert reported(names) == ["dynamic-model"]
