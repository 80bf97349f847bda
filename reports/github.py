"""GitHub Actions: a job summary in Markdown and workflow-command annotations.

* :func:`job_summary` -- the Markdown appended to ``$GITHUB_STEP_SUMMARY``:
  the status, the counts, the findings on the official solution, a table of
  checks per analysis and the artifacts written.
* :func:`annotations` -- ``::error`` / ``::warning`` / ``::notice`` lines
  (printed on stdout, where the runner reads them) for every failed check,
  every claim that does not hold and every check not exercised; a check of an
  episode points at the episode's YAML file and the line of the field it is
  about.  :func:`error_annotation` turns a bad-input message that names
  ``FILE:LINE`` (a config, an episode, a submission) into an ``::error`` at
  that place.

Escaping follows the runner's rules (``@actions/core``): in the message
``%``, CR and LF become ``%25 %0D %0A``; in a property also ``:`` and ``,``
(``%3A %2C``), so no text of a run can end a command early or forge another.

>>> workflow_command("error", "50% done\\nnext", file="a,b.yaml", line=3)
'::error file=a%2Cb.yaml,line=3::50%25 done%0Anext'
"""

from __future__ import annotations

import os
import re
from pathlib import Path
from typing import Mapping, Sequence

from robocheck.analyses.core.result import Result, Verdict

from robocheck.reports.junit import undecided_reason
from robocheck.reports.markdown import md_escape
from robocheck.reports.present import check_counts, check_status, verdict_counts

#: bytes of a YAML file read to find a field's line (episode files are far smaller)
MAX_LOCATE = 1 << 20
#: characters of a message or title in one annotation
MAX_ANNOTATION = 1000


def escape_data(text) -> str:
    """A workflow command's message, escaped.

    >>> escape_data("a%b\\r\\nc")
    'a%25b%0D%0Ac'
    """
    return str(text).replace("%", "%25").replace("\r", "%0D").replace("\n", "%0A")


def escape_property(text) -> str:
    """A workflow command's property value, escaped.

    >>> escape_property("t: a, b")
    't%3A a%2C b'
    """
    return escape_data(text).replace(":", "%3A").replace(",", "%2C")


def _cut(text: str) -> str:
    text = str(text)
    return text if len(text) <= MAX_ANNOTATION else text[:MAX_ANNOTATION - 1] + "…"


def workflow_command(kind: str, message: str, *, file: str | None = None,
                     line: int | None = None, title: str | None = None) -> str:
    """One ``::kind props::message`` line; properties that are None are left out."""
    file = _relative(file) if file is not None else None
    props = [(k, v) for k, v in (("file", file), ("line", line), ("title", title)) if v is not None]
    head = ",".join(f"{k}={escape_property(_cut(v) if k == 'title' else v)}" for k, v in props)
    return f"::{kind}{' ' + head if head else ''}::{escape_data(_cut(message))}"


def _relative(file: str) -> str:
    """A path relative to the working folder (the checkout) when it lies inside it,
    since the runner links annotations by path in the repository."""
    try:
        return Path(file).resolve().relative_to(Path.cwd().resolve()).as_posix()
    except (ValueError, OSError):
        return str(file)


# -- where a finding comes from -------------------------------------------------

#: the episode field a check of an episode is about (the check id's suffix)
_EPISODE_FIELD = {
    "expected-states": "expected_states", "replay": "thresholds", "residual": "thresholds",
    "control-A": "control", "control-B": "control", "control-C": "control",
    "null-space": "control", "joint-limits": "trajectory",
}


def field_line(path: str | os.PathLike, key: str) -> int | None:
    """The 1-based line of the top-level ``key:`` of a YAML file, or None.

    Read as text (at most :data:`MAX_LOCATE` bytes, never parsed), so a
    hostile file costs no more than its first megabyte.
    """
    try:
        with open(path, "rb") as fh:
            text = fh.read(MAX_LOCATE).decode("utf-8", "replace")
    except OSError:
        return None
    pattern = re.compile(rf"^{re.escape(key)}\s*:")
    for number, line in enumerate(text.splitlines(), start=1):
        if pattern.match(line):
            return number
    return None


def check_location(result: Result, check_id: str) -> tuple[str | None, int | None]:
    """(file, line) that a check is about: an episode file for ``EPISODE:KIND``."""
    episode, sep, kind = check_id.partition(":")
    if not sep:
        return None, None
    for record in result.data.get("episodes", []) or []:
        if isinstance(record, Mapping) and record.get("name") == episode and record.get("source"):
            source = str(record["source"])
            key = _EPISODE_FIELD.get(kind)
            line = field_line(source, key) if key else None
            if line is None:
                line = field_line(source, "name")
            return source, line
    return None, None


_WHERE = re.compile(r"(?P<file>[^\s:()'\"]+\.(?:ya?ml|json|urdf))(?::(?P<line>\d+))?")


def error_annotation(message: str) -> str:
    """An ``::error`` for a bad-input message, at the ``FILE[:LINE]`` it names.

    >>> error_annotation("parameter m2 (my.yaml:3): must be > 0, got -1")
    '::error file=my.yaml,line=3,title=robocheck%3A bad input::parameter m2 (my.yaml:3): must be > 0, got -1'
    """
    match = _WHERE.search(message)
    file = match.group("file") if match else None
    line = int(match.group("line")) if match and match.group("line") else None
    return workflow_command("error", message, file=file, line=line, title="robocheck: bad input")


def annotations(results: Sequence[Result], strict_claims: bool = False) -> list[str]:
    """The workflow commands of a run: errors for failed checks (and, with
    ``strict_claims``, claims that do not hold), warnings for claims that do
    not hold, notices for checks not exercised or undecided."""
    lines = []
    for r in results:
        for c in r.checks:
            if c.passed is True:
                continue
            file, line = check_location(r, c.id)
            finding = c.passed is False and c.kind == "behaviour"  # about the method, not the tool
            kind = ("warning" if finding and not strict_claims else "error" if c.passed is False
                    else "notice")
            what = ("finding" if finding else "failed") if c.passed is False else "not exercised or undecided"
            why = "" if c.passed is False else f": {undecided_reason(c)}"
            lines.append(workflow_command(kind, f"{c.statement} ({c.method}){why}", file=file,
                                          line=line, title=f"{r.analysis}.check.{c.id} {what}"))
        for c in r.failed_claims:
            lines.append(workflow_command(
                "error" if strict_claims else "warning", c.finding or c.statement,
                title=f"{r.analysis}.claim.{c.id}: {c.source} does not hold"))
    return lines


# -- the job summary ---------------------------------------------------------

def _row(cells) -> str:
    return "| " + " | ".join(md_escape(c) for c in cells) + " |"


def _table(headings, rows) -> list[str]:
    return [_row(headings), "|" + "---|" * len(headings)] + [_row(r) for r in rows] + [""]


def run_link(env: Mapping[str, str]) -> str | None:
    """The URL of this workflow run (where its artifacts are listed), if known."""
    keys = ("GITHUB_SERVER_URL", "GITHUB_REPOSITORY", "GITHUB_RUN_ID")
    if not all(env.get(k) for k in keys):
        return None
    server, repo, run = (env[k] for k in keys)
    if not re.fullmatch(r"https://[\w.-]+(:\d+)?", server) or not re.fullmatch(r"[\w.-]+/[\w.-]+", repo) \
            or not (run.isascii() and run.isdigit()):
        return None
    return f"{server}/{repo}/actions/runs/{run}"


def _status(results, strict_claims) -> str:
    failed = any(r.failed_checks for r in results)
    claims = strict_claims and any(r.failed_claims for r in results)
    return "failed" if failed or claims else "passed"


def job_summary(results: Sequence[Result], written: Sequence[Path] = (),
                strict_claims: bool = False, env: Mapping[str, str] | None = None) -> str:
    """The Markdown job summary of a run."""
    env = os.environ if env is None else env
    status = _status(results, strict_claims)
    out = [f"## robocheck: {'✅' if status == 'passed' else '❌'} {status}", ""]
    checks = [c for r in results for c in r.checks]
    counts = check_counts(checks)
    claims = verdict_counts([c for r in results for c in r.claims])
    out += [f"{len(results)} analys{'is' if len(results) == 1 else 'es'}; checks: {counts['pass']} pass, {counts['FAIL']} FAIL, "
            f"{counts['undecided']} not exercised or undecided; claims of the official solution: "
            + ", ".join(f"{n} {v}" for v, n in claims.items()), ""]
    out += _table(["analysis", "status", "checks pass", "FAIL", "undecided"]
                  + [f"claims {v.value}" for v in Verdict],
                  [[r.analysis, r.status, *(str(check_counts(r.checks)[k])
                                            for k in ("pass", "FAIL", "undecided")),
                    *(str(n) for n in verdict_counts(r.claims).values())] for r in results])
    findings = [(r.analysis, c) for r in results for c in r.claims if c.verdict is not Verdict.HOLDS]
    if findings:
        out += ["### Findings on the official solution", ""]
        out += _table(["analysis", "claim", "source", "verdict", "finding"],
                      [[a, c.id, c.source, c.verdict.value, c.finding] for a, c in findings])
    out += ["### Checks", ""]
    for r in results:
        c = check_counts(r.checks)
        out += [f"<details><summary>{md_escape(r.analysis)}: {c['pass']} of {len(r.checks)} "
                f"pass, {c['FAIL']} FAIL, {c['undecided']} undecided</summary>", ""]
        out += _table(["check", "status", "method", "statement"],
                      [[k.id, check_status(k), k.method,
                        k.statement + (f" ({undecided_reason(k)})" if k.passed is None else "")]
                       for k in r.checks])
        out += ["</details>", ""]
    out += _artifacts(written, env)
    return "\n".join(out).rstrip() + "\n"


def _artifacts(written: Sequence[Path], env: Mapping[str, str]) -> list[str]:
    out = ["### Artifacts", ""]
    link = run_link(env)
    if link:
        out += [f"Download them from the [run's artifacts]({link}#artifacts).", ""]
    out += [f"- {md_escape(p)}" for p in written]
    return out + [""]


def append_summary(text: str, env: Mapping[str, str] | None = None) -> Path | None:
    """Append ``text`` to the file ``$GITHUB_STEP_SUMMARY`` names (None if unset)."""
    env = os.environ if env is None else env
    target = env.get("GITHUB_STEP_SUMMARY")
    if not target:
        return None
    with open(target, "a", encoding="utf-8") as fh:
        fh.write(text)
    return Path(target)
