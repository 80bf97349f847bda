"""Whole-command timings: interpreter start included, as a user waits."""

import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
ROBOCHECK = str(Path(sys.executable).with_name("robocheck"))


def _run(*args):
    with tempfile.TemporaryDirectory() as out:
        proc = subprocess.run([ROBOCHECK, *args, "--out", out, "-q"], cwd=ROOT,
                              capture_output=True, text=True)
        if proc.returncode not in (0, 1):
            raise RuntimeError(proc.stderr.strip())


def rp_model_json():
    _run("run", "rp-model", "--format", "json")


def report_all():
    """``make report`` (every analysis, HTML, PDF and JSON), with its breakdown as notes:
    the CPU time of the whole command (its pool included), the load of the machine
    before it, and each analysis's own time from ``--verbose`` (an analysis run whole in
    a worker: its time there; collision-episodes: until its last run; the rendering
    of its files after that)."""
    import os
    import re
    import resource

    load = os.getloadavg()[0]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    with tempfile.TemporaryDirectory() as out:
        proc = subprocess.run([ROBOCHECK, "report", "--format", "html,pdf,json", "--out", out, "-v"],
                              cwd=ROOT, capture_output=True, text=True)
    if proc.returncode not in (0, 1):
        raise RuntimeError(proc.stderr.strip()[-400:])
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    notes = {"CPU s": (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime),
             "load before": load}
    for name, seconds in re.findall(r"^([\w-]+(?: [\w-]+)?): (?:passed|failed|rendered) in ([\d.]+) s",
                                    proc.stderr, re.M):
        notes[f"{name} s"] = float(seconds)
    return notes


_RESULT = []


def _rp_result():
    if not _RESULT:
        from robocheck.analyses.core import registry
        from robocheck.analyses.core.registry import RunContext

        module = registry.load("rp-model")
        _RESULT.append(module.run(registry.resolve_params(module), RunContext()))
    return _RESULT[0]


def _renderer(fmt):
    def render():
        from robocheck.reports.base import exporter

        result = _rp_result()
        size = len(exporter(fmt).render(result))
        return {"bytes": size}

    return render


BENCHMARKS = [
    ("robocheck run rp-model --format json (with interpreter start)", 3.0, rp_model_json),
    ("render json (rp-model result)", None, _renderer("json")),
    ("render md (rp-model result)", None, _renderer("md")),
    ("render html (rp-model result)", None, _renderer("html")),
    ("render pdf (rp-model result)", 0.5, _renderer("pdf")),
    # issue 12: make report under 10 s on this machine (2 cores, idle)
    ("make report: robocheck report --format html,pdf,json (venv built)", 10.0, report_all),
]
