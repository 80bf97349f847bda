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
    _run("report", "--format", "html,pdf,json")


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
    ("robocheck report --format html,pdf,json (make report, venv built)", None, report_all),
]
