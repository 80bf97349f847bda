"""One ``robocheck report`` run shared by the tests that read its files (HTML in a
browser, PDF text and page images), so the whole suite pays for it once."""

import atexit
import functools
import shutil
import tempfile
from pathlib import Path


@functools.lru_cache(maxsize=1)
def built_reports() -> Path:
    """The folder of a default ``robocheck report -f html,pdf`` (made on first use)."""
    from click.testing import CliRunner

    from robocheck.cli.main import cli

    out = Path(tempfile.mkdtemp(prefix="robocheck-reports-"))
    atexit.register(shutil.rmtree, out, ignore_errors=True)
    result = CliRunner().invoke(cli, ["report", "-o", str(out), "-f", "html,pdf", "-q", "-j", "2"])
    assert result.exit_code in (0, 1), result.output
    return out
