"""Submission files: a bad file is an Unreadable with file and line, never an exception."""

import time

import pytest

from robocheck.analyses.grading.submission import (MAX_BYTES, Latex, Submission, Unreadable,
                                                   read_submission)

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


def test_not_utf8_missing_and_a_folder_are_unreadable(tmp_path):
    out = read_submission(_write(tmp_path, b"student: Ad\xff\xfe\n", mode="wb"))
    assert isinstance(out, Unreadable) and "UnicodeDecodeError" in out.reason
    assert "no such file" in read_submission(tmp_path / "none.yaml").reason
    assert "not a file" in read_submission(tmp_path).reason


def test_an_alias_bomb_is_refused_without_expanding_it(tmp_path):
    out = read_submission(_write(tmp_path, ALIAS_BOMB))
    assert isinstance(out, Unreadable)
    flat = "a: &a [x, x]\nb: [*a, *a]\n"
    assert "aliases are not allowed" in read_submission(_write(tmp_path, flat, "flat.yaml")).reason
