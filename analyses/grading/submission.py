"""Submission files: read safely, every field type-checked, never an exception out of a batch.

A submission is YAML (issue 9)::

    student: "Ada Example"
    exam: robotics2-2017-09-21
    answers:
      M: "[[I1 + I2 + m2*q2**2, 0], [0, m2]]"
      q2_min: {latex: "-d_{c2}"}
      trans_BA: "norm_r < r_low"

:func:`read_submission` returns a :class:`Submission` or, for a file that
cannot be read as one (missing, not UTF-8, over :data:`MAX_BYTES`, malformed
YAML, aliases, nesting, wrong types, another exam), an :class:`Unreadable`
with a one-line reason naming the file and line.  The file is read with the
project's safe YAML reader (:func:`robocheck.analyses.core.yamlsafe.load_text`:
no language tags); YAML aliases are refused (a submission has no use for
them, and an alias bomb is then harmless), and so is nesting deeper than a
submission needs.

An answer is text, ``{latex: text}`` (:class:`Latex`), or a plain YAML
number (``crossover_ratio: 23`` reads as the text ``"23"``).  An answer of
another type makes that entry a *problem* (judged ``unreadable`` with the
reason), not the file; an unknown key is listed in ``unknown_keys`` and
ignored.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Union

from robocheck.analyses.core.errors import InputError
from robocheck.analyses.core.yamlsafe import load_text
from robocheck.analyses.exams import exam as current_exam
from robocheck.analyses.grading.keys import KEYS
from robocheck.analyses.grading.parse import MAX_TEXT, echo

#: largest submission file accepted, in bytes
MAX_BYTES = 256_000
#: deepest YAML node nesting accepted (answers -> key -> {latex: text} is 3)
MAX_YAML_DEPTH = 6
#: most YAML nodes accepted
MAX_YAML_NODES = 2_000
#: longest student name accepted
MAX_NAME = 200


@dataclass(frozen=True)
class Latex:
    """An answer given in LaTeX: ``{latex: "..."}`` in the file."""

    latex: str


Answer = Union[str, Latex]


@dataclass(frozen=True)
class Submission:
    """A submission file read and type-checked.

    ``answers`` maps each known key answered to its raw answer (text or
    :class:`Latex`); ``unknown_keys`` are keys not in the exam (ignored);
    ``problems`` maps a key whose answer has a wrong type to the reason (with
    the line).
    """

    file: str
    student: str
    exam: str
    answers: dict[str, Answer]
    unknown_keys: tuple[str, ...] = ()
    problems: dict[str, str] = field(default_factory=dict)


@dataclass(frozen=True)
class Unreadable:
    """A file that could not be read as a submission, and why (``file:line: reason``)."""

    file: str
    reason: str


def read_submission(path: str | Path) -> Submission | Unreadable:
    """Read one submission file; never raises for anything the file contains.

    >>> import tempfile, os
    >>> d = tempfile.mkdtemp()
    >>> p = os.path.join(d, "ada.yaml")
    >>> _ = open(p, "w").write('student: Ada\\nexam: robotics2-2017-09-21\\nanswers:\\n  M: "m2"\\n  Q: "1"\\n')
    >>> s = read_submission(p)
    >>> s.student, s.answers, s.unknown_keys
    ('Ada', {'M': 'm2'}, ('Q',))
    >>> _ = open(p, "w").write("student: [1, 2]\\n")
    >>> read_submission(p).reason  # doctest: +ELLIPSIS
    '...ada.yaml:1: student must be text, got a list'
    """
    where = str(path)
    try:
        raw = submission_bytes(path, where)
    except InputError as exc:
        return Unreadable(where, str(exc))
    return parse_submission(raw, where)


def submission_bytes(path: str | Path, where: str | None = None) -> bytes:
    """The bytes of a submission file (a regular file of at most :data:`MAX_BYTES`), read
    once; InputError naming the file otherwise.  What a grading job carries to a worker,
    which may be on another machine (``--scheduler tcp://``)."""
    path, where = Path(path), where or str(path)
    try:
        if not path.is_file():
            raise InputError(f"{where}: not a file" if path.exists() else f"{where}: no such file")
        size = path.stat().st_size
        if size <= MAX_BYTES:
            with open(path, "rb") as fh:
                raw = fh.read(MAX_BYTES + 1)
            size = max(size, len(raw))
    except OSError as exc:
        raise InputError(f"{where}: cannot read ({exc.strerror or exc})") from None
    if size > MAX_BYTES:
        raise InputError(f"{where}: larger than {MAX_BYTES // 1000} kB ({size} bytes)")
    return raw


def parse_submission(raw: bytes, where: str) -> Submission | Unreadable:
    """A submission from its file's bytes (see :func:`read_submission`); never raises for
    anything the bytes contain."""
    try:
        return _parse(raw, where)
    except InputError as exc:
        return Unreadable(where, str(exc))
    except RecursionError:
        return Unreadable(where, f"{where}: nested too deeply to be a submission")


def _parse(raw: bytes, where: str) -> Submission:
    import yaml

    if len(raw) > MAX_BYTES:
        raise InputError(f"{where}: larger than {MAX_BYTES // 1000} kB ({len(raw)} bytes)")
    _check_flow_depth(raw, where)
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        raise InputError(f"{where}: cannot read submission (UnicodeDecodeError: not UTF-8 text)") from None
    data, node = load_text(text, where)
    _check_nodes(node, where)
    if not isinstance(data, dict):
        raise InputError(f"{where}:1: expected a mapping with student, exam and answers")
    lines = _lines(node)
    student = _text_field(data, "student", where, lines, MAX_NAME)
    exam = _text_field(data, "exam", where, lines, 100)
    expected = current_exam().id  # the pack in use
    if exam != expected:
        raise InputError(f"{where}:{lines.get('exam', 1)}: exam must be {expected}, got {echo(exam)}")
    answers_node = next((v for k, v in node.value if k.value == "answers"), None)
    raw = data.get("answers")
    if raw is None:
        raise InputError(f"{where}: no answers (a mapping of key: answer)")
    if not isinstance(raw, dict) or not isinstance(answers_node, yaml.MappingNode):
        raise InputError(f"{where}:{lines.get('answers', 1)}: answers must be a mapping of key: answer")
    answer_lines = _lines(answers_node)
    answers, unknown, problems = {}, [], {}
    for key, value in raw.items():
        if not isinstance(key, str):
            raise InputError(f"{where}: an answer key must be text, got {echo(repr(key))}")
        line = f"{where}:{answer_lines.get(key, '?')}"
        if key not in KEYS:
            unknown.append(key)
            continue
        try:
            answers[key] = _answer(value)
        except ValueError as exc:
            problems[key] = f"{line}: {exc}"
    return Submission(where, student, exam, answers, tuple(unknown), problems)


#: deepest nesting of [ and { in the text (quoted or not) before YAML sees it
MAX_FLOW_DEPTH = 100


def _check_flow_depth(raw: bytes, where: str) -> None:
    """Refuse ``[[[[...`` before the YAML composer recurses into it (slow, then RecursionError)."""
    depth = line = 0
    for k, byte in enumerate(raw):
        depth += (byte in b"[{") - (byte in b"]}")
        if depth > MAX_FLOW_DEPTH:
            line = raw.count(b"\n", 0, k) + 1
            raise InputError(f"{where}:{line}: nested too deeply to be a submission")


def _check_nodes(root, where: str) -> None:
    """Refuse aliases (a node reached twice), deep nesting and too many nodes, without recursion."""
    if root is None:
        return
    seen, stack = set(), [(root, 1)]
    while stack:
        node, depth = stack.pop()
        if id(node) in seen:
            raise InputError(f"{where}:{node.start_mark.line + 1}: YAML aliases are not allowed in a submission")
        seen.add(id(node))
        if depth > MAX_YAML_DEPTH:
            raise InputError(f"{where}:{node.start_mark.line + 1}: nested too deeply to be a submission")
        if len(seen) > MAX_YAML_NODES:
            raise InputError(f"{where}: more than {MAX_YAML_NODES} YAML nodes")
        if isinstance(node.value, list):
            for item in node.value:
                children = item if isinstance(item, tuple) else (item,)
                stack.extend((c, depth + 1) for c in children)


def _lines(mapping_node) -> dict:
    """key -> line number (1-based) of a mapping node's keys."""
    import yaml

    if not isinstance(mapping_node, yaml.MappingNode):
        return {}
    return {k.value: k.start_mark.line + 1 for k, _ in mapping_node.value}


def _text_field(data: dict, name: str, where: str, lines: dict, limit: int) -> str:
    value = data.get(name)
    line = lines.get(name, 1)
    if value is None:
        raise InputError(f"{where}: no {name} (text)")
    if not isinstance(value, str):
        raise InputError(f"{where}:{line}: {name} must be text, got {_type_name(value)}")
    if not value.strip() or len(value) > limit:
        raise InputError(f"{where}:{line}: {name} must be 1 to {limit} characters")
    return value


def _answer(value) -> Answer:
    """The raw answer of one entry, or ``ValueError`` saying what type it has."""
    if isinstance(value, str):
        if len(value) > MAX_TEXT:
            raise ValueError(f"answer longer than {MAX_TEXT} characters")
        return value
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return repr(value)
    if isinstance(value, dict) and set(value) == {"latex"} and isinstance(value["latex"], str):
        if len(value["latex"]) > MAX_TEXT:
            raise ValueError(f"answer longer than {MAX_TEXT} characters")
        return Latex(value["latex"])
    if isinstance(value, dict):
        raise ValueError("an answer mapping must be {latex: text}")
    raise ValueError(f"an answer must be text or {{latex: text}}, got {_type_name(value)}")


def _type_name(value) -> str:
    return {list: "a list", dict: "a mapping", bool: "true/false", type(None): "nothing",
            int: "a number", float: "a number"}.get(type(value), type(value).__name__)
