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
for _name in ("GITHUB_ACTIONS", "GITHUB_STEP_SUMMARY", "ROBOCHECK_JUNIT"):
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
