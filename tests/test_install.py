"""robocheck as a new user gets it: a wheel, installed non-editable, run from another folder.

The wheel is built from the checkout and installed into a fresh virtual
environment with ``--no-deps``; the dependencies (sympy, Pinocchio, ...)
come from the test environment's site-packages through a ``.pth`` line, so
the test needs no network and takes seconds.  A path added by a ``.pth``
line is searched but its own ``.pth`` files are not run (those of the
dependencies are copied; the checkout's editable install is not), so the
checkout cannot leak in: every robocheck module must come from the wheel.
"""

import json
import os
import shutil
import subprocess
import sys
import sysconfig
import venv
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _run(args, cwd, timeout=600):
    env = {k: v for k, v in os.environ.items() if not k.startswith(("PYTHON", "VIRTUAL_ENV"))}
    return subprocess.run([str(a) for a in args], cwd=cwd, env=env, capture_output=True, text=True,
                          timeout=timeout)


#: what a build must not see: setuptools reuses an old build/ folder, whose stale
#: modules would end up in the wheel
NOT_SOURCE = shutil.ignore_patterns(".git", ".venv", "build", "dist", "out", "*.egg-info",
                                    "__pycache__", ".hypothesis", ".pytest_cache")


@pytest.fixture(scope="module")
def wheel(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("wheel")
    src = tmp / "src"
    shutil.copytree(ROOT, src, ignore=NOT_SOURCE)
    built = _run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", src, "-w", tmp / "dist"], tmp)
    assert built.returncode == 0, built.stderr[-2000:]
    return next((tmp / "dist").glob("robocheck-*.whl"))


def test_the_wheel_holds_exactly_the_sources(wheel):
    with zipfile.ZipFile(wheel) as z:
        shipped = {n for n in z.namelist() if n.endswith(".py")}
    # the installed name of each folder, from pyproject's package-dir (robocheck.cli -> cli)
    import tomllib

    mapping = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["package-dir"]
    sources = {f"{name.replace('.', '/')}/{p.relative_to(ROOT / folder).as_posix()}"
               for name, folder in mapping.items() for p in (ROOT / folder).rglob("*.py")
               if "__pycache__" not in p.parts}
    assert shipped == sources


@pytest.fixture(scope="module")
def installed(tmp_path_factory, wheel):
    tmp = tmp_path_factory.mktemp("install")
    env_dir = tmp / "venv"
    venv.EnvBuilder(with_pip=False).create(env_dir)
    py = env_dir / "bin" / "python"
    site = Path(_run([py, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"], tmp)
                .stdout.strip())
    deps = Path(sysconfig.get_paths()["purelib"])
    (site / "_test_dependencies.pth").write_text(f"{deps}\n")
    # dependencies that hook themselves in by a .pth of their own (Pinocchio's cmeel
    # prefix), but not the checkout's editable install
    for pth in deps.glob("*.pth"):
        if not pth.name.startswith(("__editable__", "distutils-precedence")):
            (site / pth.name).write_text(pth.read_text())
    done = _run([sys.executable, "-m", "pip", "--python", py, "install", "--no-deps", "-q", wheel], tmp)
    assert done.returncode == 0, done.stderr[-2000:]
    work = tmp / "elsewhere"
    work.mkdir()
    return {"py": py, "bin": env_dir / "bin" / "robocheck", "site": site, "work": work}


def test_one_import_root_and_nothing_generic(installed):
    names = sorted(p.name for p in installed["site"].iterdir()
                   if not p.name.startswith(("_", ".")) and not p.name.endswith((".pth", ".dist-info")))
    assert names == ["robocheck"]
    probe = _run([installed["py"], "-c",
                  "import robocheck.analyses.core.data as d, importlib.util as u; "
                  "print(d.__file__); print(u.find_spec('analyses'), u.find_spec('cli'))"],
                 installed["work"])
    where, generic = probe.stdout.splitlines()
    assert where.startswith(str(installed["site"])), where
    assert generic == "None None"


def test_collision_episodes_and_report_run_from_another_folder(installed):
    work = installed["work"]
    run = _run([installed["bin"], "run", "collision-episodes", "-f", "json", "-o", "ce", "-j", "2", "-q"], work)
    assert run.returncode == 0, run.stderr[-2000:]
    data = json.loads((work / "ce" / "collision-episodes.json").read_text())
    assert data["data"]["robot"]["file"] == "examples/robots/lwr6r.urdf"
    shipped = sorted(p.name for p in (ROOT / "examples" / "episodes").glob("*.yaml"))
    assert sorted(Path(e["source"]).name for e in data["data"]["episodes"]) == shipped
    assert all(e["source"].startswith("examples/episodes/") for e in data["data"]["episodes"])
    report = _run([installed["bin"], "report", "-o", "out", "-q"], work)
    assert report.returncode == 0, report.stderr[-2000:]
    for name in ("rp-model", "h-extrema", "collision-episodes"):
        for ext in ("html", "pdf", "json"):
            assert (work / "out" / f"{name}.{ext}").stat().st_size > 1000
    assert (work / "out" / "index.html").exists()


def test_examples_copies_the_shipped_data(installed):
    work = installed["work"]
    done = _run([installed["bin"], "examples", "mine"], work)
    assert done.returncode == 0, done.stderr
    copied = sorted(p.relative_to(work / "mine").as_posix() for p in (work / "mine").rglob("*") if p.is_file())
    shipped = sorted(p.relative_to(ROOT / "examples").as_posix() for p in (ROOT / "examples").rglob("*")
                     if p.suffix in (".yaml", ".urdf"))
    assert copied == shipped and len(shipped) >= 9
    again = _run([installed["bin"], "examples", "mine"], work)
    assert again.returncode == 2 and len(again.stderr.strip().splitlines()) == 1
    assert "not empty" in again.stderr
