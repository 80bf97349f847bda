import os
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
TESTS = Path(__file__).resolve().parent
if str(TESTS) not in sys.path:
    sys.path.insert(0, str(TESTS))

os.environ.setdefault("MPLBACKEND", "Agg")
# the suite may itself run on GitHub Actions: the CLI must not annotate that job or write
# its summary (tests of --github set these variables themselves)
# nor may a pack named in the developer's shell (--exam's variable) replace the built-in one
for _name in ("GITHUB_ACTIONS", "GITHUB_STEP_SUMMARY", "ROBOCHECK_JUNIT", "ROBOCHECK_EXAM"):
    os.environ.pop(_name, None)

#: strings that would break out of a naive template in some format
HOSTILE = [
    '<script>alert("x")</script>',
    '#import "evil.typ": *',
    '$ x $ ] [ *bold* _it_ `code`',
    '"\\ back\\slash',
    '{{ 7*7 }} {% raw %}',
    'line\nbreak | pipe',
    '#sys.inputs <!-- --> &amp;',
]


@pytest.fixture
def demo_registered(monkeypatch):
    """Register tests/demo_analysis.py as the analysis 'demo'."""
    from robocheck.analyses.core import registry

    monkeypatch.setitem(registry.ANALYSES, "demo", "demo_analysis")
    return "demo"


@pytest.fixture(scope="session")
def installed(tmp_path_factory):
    """robocheck's wheel installed into a fresh venv (report_run.installed), once per run."""
    from report_run import installed

    return installed(tmp_path_factory)


@pytest.fixture(scope="session")
def built_reports(tmp_path_factory):
    """(out folder, how it ended) of one default report by the installed wheel, once per run."""
    from report_run import built_reports

    return built_reports(tmp_path_factory)


@pytest.fixture(scope="session")
def reports(built_reports):
    """The folder of that report's files; a report that could not be made fails its readers."""
    out, ended = built_reports
    assert ended["returncode"] in (0, 1), ended["stderr"]
    return out
