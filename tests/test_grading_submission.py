"""Submission files: a bad file is an Unreadable with file and line, never an exception."""

import os
import time

import pytest

from robocheck.analyses.grading.submission import (MAX_BYTES, MAX_YAML_DEPTH, Latex, Submission,
                                                   Unreadable, read_submission)
from robocheck.analyses.grading.verdict import exception_names

#: the built-in pack's id, which a submission names
EXAM = "robotics2-2017-09-21"

GOOD = f"""\
student: "Ada Example"
exam: {EXAM}
answers:
  M: "[[I1 + I2 + m2*q2**2, 0], [0, m2]]"
  c: "[2*m2*q2*dq1*dq2, -m2*q2*dq1**2]"
  q2_min: {{latex: "-d_{{c2}}"}}
  crossover_ratio: 23
  trans_BA: "norm_r < r_low"
  not_a_key: "1"
"""


def _write(tmp_path, text, name="s.yaml", mode="w"):
    path = tmp_path / name
    if mode == "wb":
        path.write_bytes(text)
    else:
        path.write_text(text)
    return path


def test_a_good_submission_is_read(tmp_path):
    s = read_submission(_write(tmp_path, GOOD))
    assert isinstance(s, Submission)
    assert s.student == "Ada Example" and s.exam == EXAM
    assert s.answers == {"M": "[[I1 + I2 + m2*q2**2, 0], [0, m2]]",
                         "c": "[2*m2*q2*dq1*dq2, -m2*q2*dq1**2]",
                         "q2_min": Latex("-d_{c2}"), "crossover_ratio": "23",
                         "trans_BA": "norm_r < r_low"}
    assert s.unknown_keys == ("not_a_key",) and s.problems == {}


def test_an_answer_of_the_wrong_type_is_a_problem_of_that_entry_with_its_line(tmp_path):
    text = f"student: Bo\nexam: {EXAM}\nanswers:\n  M: m2\n  c: [1, 2]\n  g: {{tex: x}}\n  qdd0: true\n"
    s = read_submission(_write(tmp_path, text))
    assert isinstance(s, Submission) and s.answers == {"M": "m2"}
    assert set(s.problems) == {"c", "g", "qdd0"}
    assert s.problems["c"].endswith(":5: an answer must be text or {latex: text}, got a list")
    assert ":6: an answer mapping must be {latex: text}" in s.problems["g"]


ALIAS_BOMB = "a: &a [x, x, x, x, x, x, x, x, x]\nb: &b [*a, *a, *a, *a, *a, *a, *a, *a, *a]\n" \
             "c: &c [*b, *b, *b, *b, *b, *b, *b, *b, *b]\nd: &d [*c, *c, *c, *c, *c, *c, *c, *c, *c]\n" \
             "e: [*d, *d, *d, *d, *d, *d, *d, *d, *d]\n"

UNREADABLE = {
    "malformed YAML": ("student: Ada\nanswers:\n  M: [unclosed\n", ":4: malformed YAML"),
    "tab indentation": ("student: Ada\nanswers:\n\tM: x\n", "malformed YAML"),
    "a Python tag": ('!!python/object/apply:os.system ["touch /tmp/robocheck-pwned"]\n', "malformed YAML"),
    "not a mapping": ("- a\n- b\n", ":1: expected a mapping"),
    "empty": ("", ":1: expected a mapping"),
    "student a list": (f"student: [1]\nexam: {EXAM}\nanswers: {{}}\n", ":1: student must be text, got a list"),
    "student a number": (f"student: 12\nexam: {EXAM}\nanswers: {{}}\n", ":1: student must be text, got a number"),
    "no student": (f"exam: {EXAM}\nanswers: {{}}\n", "no student"),
    "student too long": (f"student: {'x' * 300}\nexam: {EXAM}\nanswers: {{}}\n", "1 to 200 characters"),
    "another exam": ("student: Ada\nexam: robotics2-2018-01-01\nanswers: {}\n", ":2: exam must be"),
    "no answers": (f"student: Ada\nexam: {EXAM}\n", "no answers"),
    "answers a list": (f"student: Ada\nexam: {EXAM}\nanswers: [1, 2]\n", ":3: answers must be a mapping"),
    "a key not text": (f"student: Ada\nexam: {EXAM}\nanswers:\n  1: x\n", "an answer key must be text"),
    "aliases": (f"student: &s Ada\nexam: {EXAM}\nanswers:\n  M: *s\n", "aliases are not allowed"),
    "an alias bomb": (ALIAS_BOMB, "submission"),
    "deep nesting": ("student: " + "[" * 5000 + "]" * 5000 + "\n", "nested too deeply"),
    "huge file": ("student: " + "x" * (MAX_BYTES + 10) + "\n", "larger than"),
}


@pytest.mark.parametrize("text, reason", UNREADABLE.values(), ids=UNREADABLE.keys())
def test_a_bad_file_is_unreadable_with_a_reason(tmp_path, text, reason):
    path = _write(tmp_path, text)
    start = time.perf_counter()
    out = read_submission(path)
    assert time.perf_counter() - start < 2.0
    assert isinstance(out, Unreadable), out
    assert out.file == str(path) and out.reason.startswith(str(path)) and reason in out.reason
    assert "\n" not in out.reason
    assert exception_names(out.reason) == [], out.reason  # the student page shows it


def test_not_utf8_missing_and_a_folder_are_unreadable(tmp_path):
    out = read_submission(_write(tmp_path, b"student: Ad\xff\xfe\n", mode="wb"))
    # a student may read this line on the feedback page: what is wrong, not Python's name for it
    assert isinstance(out, Unreadable) and "not UTF-8" in out.reason
    assert exception_names(out.reason) == []
    assert "no such file" in read_submission(tmp_path / "none.yaml").reason
    assert "not a file" in read_submission(tmp_path).reason


def test_an_alias_bomb_is_refused_without_expanding_it(tmp_path):
    out = read_submission(_write(tmp_path, ALIAS_BOMB))
    assert isinstance(out, Unreadable)
    flat = "a: &a [x, x]\nb: [*a, *a]\n"
    assert "aliases are not allowed" in read_submission(_write(tmp_path, flat, "flat.yaml")).reason


# -- per-answer limits (issue 24, item 5): one answer is refused alone, the file is read --------

#: the official solution's sixteen answers (examples/submissions/official.yaml), as text
OFFICIAL = {
    "M": "[[I1 + I2 + m2*q2**2, 0], [0, m2]]",
    "c": "[2*m2*q2*dq1*dq2, -m2*q2*dq1**2]",
    "g": "[m2*g0*sin(alpha)*q2*cos(q1), m2*g0*sin(alpha)*sin(q1)]",
    "qdd0": "[(tau - m2*g0*sin(alpha)*q2*cos(q1))/(I1 + I2 + m2*q2**2), (F - m2*g0*sin(alpha)*sin(q1))/m2]",
    "pdd0_norm2": "F**2/m2**2 + (q2 + d_c2)**2/(I1 + I2 + m2*q2**2)**2*tau**2",
    "q2_min": "-d_c2",
    "q2_max": "-L2/2 + sqrt((L2/2)**2 + I1/m2 + L2**2/12)",
    "crossover_ratio": "23",
    "rdot": "K @ (tau_c - r)",
    "tau_A": "M @ inv(J) @ (ddx_d + K_D @ (dx_d - J @ dq) + K_P @ (x_d - f) - Jdot @ dq) + C @ dq + g + tau_f",
    "tau_B": "J_p.T @ Lambda @ (ddp_d + K_Dp @ (dp_d - J_p @ dq) + K_Pp @ (p_d - f_p) - Jdot_p @ dq "
             "+ J_p @ inv(M) @ (C @ dq + g + tau_f)) + (I - J_p.T @ Lambda @ J_p @ inv(M)) @ tau_0",
    "tau_C": "g + K_r @ r",
    "trans_AB": "r_mild <= norm_r < r_severe",
    "trans_AC": "norm_r >= r_severe",
    "trans_BC": "norm_r >= r_severe",
    "trans_BA": "norm_r < r_low",
}


def _file(answers, replaced=None):
    """A submission text: each answer a double-quoted YAML line, or its raw YAML from ``replaced``."""
    import json

    rows = [f"student: Dora\nexam: {EXAM}\nanswers:"]
    for key, text in answers.items():
        raw = (replaced or {}).get(key)
        rows.append(f"  {key}: {raw if raw is not None else json.dumps(text)}")
    return "\n".join(rows) + "\n"


@pytest.mark.parametrize("bracket", ["[", "{", "(", "[{"])
@pytest.mark.parametrize("depth", [100, 300, 5000])
def test_a_deep_quoted_answer_is_text_and_the_file_is_read(tmp_path, bracket, depth):
    """The issue's case: one quoted answer of ~300 brackets sank the file. In quotes it is a
    string, which YAML reads as one; what it means is the answer parser's business."""
    closing = bracket.translate(str.maketrans("[{(", "]})"))[::-1]
    deep = (bracket * depth + "q1" + closing * depth)[:1990]  # an answer is at most 2000 characters
    text = _file(OFFICIAL, {"M": '"' + deep + '"'})
    start = time.perf_counter()
    s = read_submission(_write(tmp_path, text))
    assert time.perf_counter() - start < 2.0
    assert isinstance(s, Submission), s
    assert s.answers["M"] == deep and s.problems == {}
    assert {k: v for k, v in s.answers.items() if k != "M"} == {k: v for k, v in OFFICIAL.items() if k != "M"}


def _deep_flow(depth):
    return "[" * depth + "q1" + "]" * depth


def _deep_block(depth, indent):
    """A block sequence ``depth`` levels deep under a key at ``indent``."""
    rows = [""]
    for level in range(depth):
        rows.append(" " * (indent + 2 + 2 * level) + "-")
    rows[-1] += " q1"
    return "\n".join(rows)


DEEP_ANSWERS = {
    "flow 7 deep": _deep_flow(MAX_YAML_DEPTH + 1),
    "flow 300 deep": _deep_flow(300),
    "flow 999 deep": _deep_flow(999),
    "flow 5000 deep": _deep_flow(5000),  # past libyaml's own limit of 1000
    "flow 5000 deep over lines": "[" * 2500 + "\n    " + "[" * 2500 + "q1" + "]" * 5000,
    "mapping 400 deep": "{a: " * 400 + "1" + "}" * 400,
    "latex holding a deep list": "{latex: " + _deep_flow(2000) + "}",
    "block 12 deep": _deep_block(12, 2),
    "block holding a 3000-deep flow": "\n    - " + _deep_flow(3000),
    "quoted brackets inside a deep flow": "['a]]'' ]', \"b]]\\\" ]\", " + _deep_flow(1500) + "]",
    "a comment inside a deep flow": "[ # ]]]\n    " + _deep_flow(1500) + "]",
}


@pytest.mark.parametrize("key", ["M", "tau_B", "trans_BA"])
@pytest.mark.parametrize("raw", DEEP_ANSWERS.values(), ids=DEEP_ANSWERS.keys())
def test_a_deep_yaml_structure_under_one_key_is_that_answers_problem(tmp_path, raw, key):
    text = _file(OFFICIAL, {key: raw})
    start = time.perf_counter()
    s = read_submission(_write(tmp_path, text))
    assert time.perf_counter() - start < 2.0
    assert isinstance(s, Submission), s
    line = next(n for n, row in enumerate(text.splitlines(), 1) if row.startswith(f"  {key}:"))
    assert set(s.problems) == {key}
    assert s.problems[key].startswith(f"{tmp_path / 's.yaml'}:{line}: "), s.problems[key]
    assert "nested too deeply" in s.problems[key]
    assert "\n" not in s.problems[key] and exception_names(s.problems[key]) == []
    # the fifteen others are read as written
    assert s.answers == {k: v for k, v in OFFICIAL.items() if k != key}


def test_a_deep_answer_in_a_flow_mapping_of_answers_over_lines(tmp_path):
    text = (f"student: Dora\nexam: {EXAM}\nanswers: {{\n  q2_min: \"-d_c2\",\n"
            f"  M: {_deep_flow(3000)},\n  trans_BA: 'norm_r < r_low' }}\n")
    s = read_submission(_write(tmp_path, text))
    assert isinstance(s, Submission), s
    assert set(s.problems) == {"M"} and ":5: " in s.problems["M"]
    assert s.answers == {"q2_min": "-d_c2", "trans_BA": "norm_r < r_low"}


def test_two_deep_answers_are_two_problems(tmp_path):
    s = read_submission(_write(tmp_path, _file(OFFICIAL, {"M": _deep_flow(4000), "g": _deep_flow(20)})))
    assert isinstance(s, Submission), s
    assert set(s.problems) == {"M", "g"} and len(s.answers) == 14


def test_an_answer_with_too_many_values_is_refused_alone(tmp_path):
    many = "[" + ", ".join(["q1"] * 5000) + "]"
    s = read_submission(_write(tmp_path, _file(OFFICIAL, {"c": many})))
    assert isinstance(s, Submission), s
    assert set(s.problems) == {"c"} and "more than" in s.problems["c"] and "values" in s.problems["c"]
    assert len(s.answers) == 15


def test_an_answer_longer_than_the_limit_is_refused_alone(tmp_path):
    s = read_submission(_write(tmp_path, _file(OFFICIAL, {"q2_max": '"' + "q1+" * 1000 + 'q1"'})))
    assert isinstance(s, Submission), s
    assert set(s.problems) == {"q2_max"} and "longer than 2000 characters" in s.problems["q2_max"]
    assert len(s.answers) == 15


def test_a_value_yaml_cannot_build_is_that_answers_problem(tmp_path):
    # YAML reads 2017-13-45 as a date, of a month 13, which it cannot build
    s = read_submission(_write(tmp_path, _file(OFFICIAL, {"crossover_ratio": "2017-13-45"})))
    assert isinstance(s, Submission), s
    assert set(s.problems) == {"crossover_ratio"} and "cannot be read" in s.problems["crossover_ratio"]
    assert exception_names(s.problems["crossover_ratio"]) == []


FILE_LEVEL = {
    "deep under student": ("student: " + _deep_flow(5000) + f"\nexam: {EXAM}\nanswers: {{}}\n",
                           ":1: nested too deeply"),
    "deep under student, within libyaml's limit": (
        "student: " + _deep_flow(50) + f"\nexam: {EXAM}\nanswers: {{}}\n", ":1: nested too deeply"),
    "the answers mapping itself too deep": (
        f"student: A\nexam: {EXAM}\nanswers: " + _deep_flow(3000) + "\n", ":3: nested too deeply"),
    "unclosed deep answer": (f"student: A\nexam: {EXAM}\nanswers:\n  M: " + "[" * 300 + "\n",
                             "malformed YAML"),
    "two documents": (f"student: A\nexam: {EXAM}\nanswers: {{}}\n---\nstudent: B\n", "malformed YAML"),
    "too many values in the file": (
        f"student: A\nexam: {EXAM}\nanswers:\n" + "".join(f"  k{i}: x\n" for i in range(3000)),
        "YAML nodes"),
}


@pytest.mark.parametrize("text, reason", FILE_LEVEL.values(), ids=FILE_LEVEL.keys())
def test_what_makes_the_file_unreadable_refuses_the_file(tmp_path, text, reason):
    start = time.perf_counter()
    out = read_submission(_write(tmp_path, text))
    assert time.perf_counter() - start < 2.0
    assert isinstance(out, Unreadable), out
    assert reason in out.reason and "\n" not in out.reason and exception_names(out.reason) == []


@pytest.mark.parametrize("make, fragment", [
    (os.mkfifo, "named pipe"),
    (lambda p: os.symlink("/dev/zero", p), "/dev/zero"),
    (os.mkdir, "folder"),
], ids=["fifo", "dev-zero-link", "folder"])
def test_a_path_that_is_not_a_file_is_refused_unread(tmp_path, make, fragment):
    path = tmp_path / "x.yaml"
    make(path)
    start = time.perf_counter()
    out = read_submission(path)  # a FIFO opened for reading would block here
    assert time.perf_counter() - start < 2.0
    assert isinstance(out, Unreadable) and fragment in out.reason and "not read" in out.reason


def test_a_gap_of_the_reader_is_a_listed_unreadable_file_never_an_exception(tmp_path, monkeypatch):
    import robocheck.analyses.grading.submission as submission

    def broken(text, where):
        raise AttributeError("'MappingNode' object has no attribute 'x'")

    monkeypatch.setattr(submission, "_compose", broken)
    out = read_submission(_write(tmp_path, GOOD))
    assert isinstance(out, Unreadable) and "teacher's review" in out.reason
    assert exception_names(out.reason) == []
