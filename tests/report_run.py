"""The suite's heavy end-to-end runs, made once per test run and shared.

robocheck as a new user gets it (a wheel, installed non-editable into a fresh virtual
environment) and one default ``robocheck report`` made with it from another folder: the
install tests check both, and the tests that read the reports (HTML in a browser, PDF
text and page images) read that same report, so the suite pays for one report.

Made once per run even with ``pytest -n 2``: the first worker to ask builds under a
file lock in the folder the workers share (pytest's base temporary folder), the other
waits and reuses it. A build that failed is not reused: the next test to ask tries
again and shows its error.
"""

from __future__ import annotations

import fcntl
import json
import os
import shutil
import subprocess
import sys
import sysconfig
import venv
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

#: what a build must not see: setuptools reuses an old build/ folder, whose stale
#: modules would end up in the wheel
NOT_SOURCE = shutil.ignore_patterns(".git", ".venv", "build", "dist", "out", "*.egg-info",
                                    "__pycache__", ".hypothesis", ".pytest_cache")


def run(args, cwd, timeout=600) -> subprocess.CompletedProcess:
    """A command as a user's shell runs it: none of this test process's Python variables."""
    env = {k: v for k, v in os.environ.items() if not k.startswith(("PYTHON", "VIRTUAL_ENV"))}
    return subprocess.run([str(a) for a in args], cwd=cwd, env=env, capture_output=True, text=True,
                          timeout=timeout)


def shared_folder(tmp_path_factory) -> Path:
    """The folder every worker of this test run sees (pytest's base temp; its parent under xdist)."""
    base = tmp_path_factory.getbasetemp()
    return base.parent if os.environ.get("PYTEST_XDIST_WORKER") else base


def once(tmp_path_factory, name: str, build) -> Path:
    """``build(folder)`` run once per test run into ``shared/name``, which is returned."""
    shared = shared_folder(tmp_path_factory)
    folder, done = shared / name, shared / f"{name}.done"
    with open(shared / f"{name}.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        try:
            if not done.exists():
                shutil.rmtree(folder, ignore_errors=True)
                folder.mkdir()
                build(folder)
                done.touch()
        finally:
            fcntl.flock(lock, fcntl.LOCK_UN)
    return folder


def build_wheel(tmp: Path) -> Path:
    """The wheel of the checkout's sources (copied first, so no stale build/ leaks in)."""
    src = tmp / "src"
    shutil.copytree(ROOT, src, ignore=NOT_SOURCE)
    built = run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", src, "-w", tmp / "dist"], tmp)
    assert built.returncode == 0, built.stderr[-2000:]
    return next((tmp / "dist").glob("robocheck-*.whl"))


def install(tmp: Path, wheel: Path) -> None:
    """A fresh venv holding the wheel (``--no-deps``), the dependencies seen through a .pth.

    A path added by a ``.pth`` line is searched but its own ``.pth`` files are not run
    (those of the dependencies are copied; the checkout's editable install is not), so
    the checkout cannot leak in: every robocheck module must come from the wheel.
    """
    env_dir = tmp / "venv"
    venv.EnvBuilder(with_pip=False).create(env_dir)
    py = env_dir / "bin" / "python"
    site = Path(run([py, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"], tmp)
                .stdout.strip())
    deps = Path(sysconfig.get_paths()["purelib"])
    (site / "_test_dependencies.pth").write_text(f"{deps}\n")
    # dependencies that hook themselves in by a .pth of their own (Pinocchio's cmeel
    # prefix), but not the checkout's editable install
    for pth in deps.glob("*.pth"):
        if not pth.name.startswith(("__editable__", "distutils-precedence")):
            (site / pth.name).write_text(pth.read_text())
    done = run([sys.executable, "-m", "pip", "--python", py, "install", "--no-deps", "-q", wheel], tmp)
    assert done.returncode == 0, done.stderr[-2000:]


def installed(tmp_path_factory) -> dict:
    """The wheel and its install: {"wheel", "py", "bin", "site"}, made once per test run."""
    folder = once(tmp_path_factory, "install", lambda d: install(d, build_wheel(d)))
    env_dir = folder / "venv"
    return {"wheel": next((folder / "dist").glob("robocheck-*.whl")), "py": env_dir / "bin" / "python",
            "bin": env_dir / "bin" / "robocheck",
            "site": next(env_dir.glob("lib/python*/site-packages"))}


def built_reports(tmp_path_factory) -> tuple[Path, subprocess.CompletedProcess]:
    """A default ``robocheck report -f html,pdf,json`` made by the installed wheel from a
    folder outside the checkout (once per test run): its output folder, and how it ended
    ({"returncode", "stderr"})."""
    robocheck = installed(tmp_path_factory)["bin"]

    def report(folder: Path) -> None:
        done = run([robocheck, "report", "-o", "out", "-f", "html,pdf,json", "-q", "-j", "2"], folder)
        (folder / "ended.json").write_text(json.dumps({"returncode": done.returncode,
                                                        "stderr": done.stderr[-2000:]}))

    folder = once(tmp_path_factory, "elsewhere", report)
    return folder / "out", json.loads((folder / "ended.json").read_text())
