"""Bounded, safe YAML reading for every file a user gives robocheck.

Config, episode, profile, rubric and submission files all come through
:func:`load`.  Before anything is built from a file it is bounded three ways:

- **size**: at most :data:`MAX_BYTES` are read, and only from a regular file
  (``/dev/zero`` or a FIFO is refused, not read until memory runs out);
- **shape**: the event stream (PyYAML's parser keeps its own stack, so this
  pass cannot overflow Python's) is walked once, refusing nesting deeper than
  :data:`MAX_DEPTH` and documents whose aliases expand to more than
  :data:`MAX_NODES` values (the "billion laughs" bomb is 345 bytes);
- **meaning**: a mapping that gives the same key twice is refused, naming the
  line, instead of silently keeping the last value.

Only then is the document composed and constructed with ``SafeLoader`` (no
language tags, no code).

>>> import tempfile, os
>>> d = tempfile.mkdtemp()
>>> bomb = os.path.join(d, "bomb.yaml")
>>> rows = ["a0: &a0 [x, x, x, x, x, x, x, x, x, x]"]
>>> rows += [f"a{i}: &a{i} [" + ", ".join([f"*a{i-1}"] * 10) + "]" for i in range(1, 9)]
>>> _ = open(bomb, "w").write("\\n".join(rows))
>>> load(bomb, "config file")
Traceback (most recent call last):
...
robocheck.analyses.core.errors.InputError: ...bomb.yaml:5: aliases expand to more than 100000 values (a YAML alias bomb?)
>>> twice = os.path.join(d, "twice.yaml")
>>> _ = open(twice, "w").write("seed: 1\\nseed: 2\\n")
>>> load(twice, "config file")
Traceback (most recent call last):
...
robocheck.analyses.core.errors.InputError: ...twice.yaml:2: key 'seed' is given twice (first on line 1)
"""

from __future__ import annotations

import os
import stat
from pathlib import Path

from robocheck.analyses.core.errors import InputError

#: largest file read, in bytes
MAX_BYTES = 1_000_000
#: deepest nesting of sequences and mappings
MAX_DEPTH = 64
#: most values a document may expand to, aliases counted as often as they are used
MAX_NODES = 100_000

__all__ = ["load", "load_text", "read_text", "MAX_BYTES", "MAX_DEPTH", "MAX_NODES"]


def read_text(path: str | Path, kind: str, where: str | None = None,
              max_bytes: int = MAX_BYTES) -> str:
    """The UTF-8 text of a regular file of at most ``max_bytes``, or InputError."""
    path = Path(path)
    where = where or str(path)
    try:
        mode = os.stat(path).st_mode
    except FileNotFoundError:
        raise InputError(f"{where}: {kind} not found") from None
    except OSError as exc:
        raise InputError(f"{where}: cannot read {kind} ({exc.__class__.__name__})") from None
    if stat.S_ISDIR(mode):
        raise InputError(f"{where}: {kind} is a folder, expected a file")
    if not stat.S_ISREG(mode):
        raise InputError(f"{where}: {kind} is not a regular file (a device or pipe?)")
    try:
        with open(path, "rb") as fh:
            data = fh.read(max_bytes + 1)
    except OSError as exc:
        raise InputError(f"{where}: cannot read {kind} ({exc.__class__.__name__})") from None
    if len(data) > max_bytes:
        raise InputError(f"{where}: {kind} larger than {max_bytes // 1_000_000} MB")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        raise InputError(f"{where}: cannot read {kind} (UnicodeDecodeError: not UTF-8 text)") from None


def _malformed(where: str, exc) -> InputError:
    mark = getattr(exc, "problem_mark", None)
    line = f":{mark.line + 1}" if mark is not None else ""
    problem = getattr(exc, "problem", None) or "invalid YAML"
    return InputError(f"{where}{line}: malformed YAML: {problem}")


def check_shape(text: str, where: str) -> None:
    """Refuse nesting deeper than MAX_DEPTH and alias expansion past MAX_NODES."""
    import yaml
    from yaml import events as ev

    stack: list[list] = []          # [expanded size so far, anchor] per open collection
    anchors: dict[str, int] = {}
    total = 0
    for event in yaml.parse(text, Loader=yaml.SafeLoader):
        line = event.start_mark.line + 1
        if isinstance(event, (ev.SequenceStartEvent, ev.MappingStartEvent)):
            stack.append([1, event.anchor])
            if len(stack) > MAX_DEPTH:
                raise InputError(f"{where}:{line}: nested deeper than {MAX_DEPTH} levels")
            continue
        if isinstance(event, (ev.SequenceEndEvent, ev.MappingEndEvent)):
            size, anchor = stack.pop()
        elif isinstance(event, ev.ScalarEvent):
            size, anchor = 1, event.anchor
        elif isinstance(event, ev.AliasEvent):
            size, anchor = anchors.get(event.anchor, 1), None
        else:
            continue
        if anchor is not None:
            anchors[anchor] = size
        if stack:
            stack[-1][0] += size
            grown = stack[-1][0]
        else:
            total += size
            grown = total
        if grown > MAX_NODES:
            raise InputError(f"{where}:{line}: aliases expand to more than {MAX_NODES} "
                             "values (a YAML alias bomb?)")


def check_unique_keys(node, where: str) -> None:
    """Refuse a mapping that gives the same (scalar) key twice, naming both lines."""
    import yaml

    seen_nodes: set[int] = set()
    todo = [node]
    while todo:
        n = todo.pop()
        if n is None or id(n) in seen_nodes:
            continue
        seen_nodes.add(id(n))
        if isinstance(n, yaml.MappingNode):
            first: dict = {}
            for key, value in n.value:
                if isinstance(key, yaml.ScalarNode) and key.value != "<<":
                    k = (key.tag, key.value)
                    if k in first:
                        raise InputError(
                            f"{where}:{key.start_mark.line + 1}: key {key.value[:60]!r} is "
                            f"given twice (first on line {first[k]})")
                    first[k] = key.start_mark.line + 1
                todo += [key, value]
        elif isinstance(n, yaml.SequenceNode):
            todo += n.value


def load(path: str | Path, kind: str, where: str | None = None):
    """``(data, root node)`` of a bounded, safe YAML file; InputError on any problem."""
    where = where or str(path)
    return load_text(read_text(path, kind, where), where)


def load_text(text_: str, where: str):
    """``(data, root node)`` of YAML text already read (bounded by the caller); InputError
    on any problem, naming ``where`` and the line."""
    import yaml

    try:
        check_shape(text_, where)
    except yaml.YAMLError as exc:
        raise _malformed(where, exc) from None
    loader = yaml.SafeLoader(text_)
    try:
        # what yaml.safe_load does, keeping the node tree for line numbers: one parse
        node = loader.get_single_node()
        if node is not None:
            check_unique_keys(node, where)
        data = loader.construct_document(node) if node is not None else None
    except yaml.YAMLError as exc:
        raise _malformed(where, exc) from None
    finally:
        loader.dispose()
    return data, node
