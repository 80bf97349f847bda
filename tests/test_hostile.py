"""Hostile input, as the command line meets it: every row must end in one line on
stderr (at most 300 characters, no traceback) and exit status 2 -- or in a clean
run -- within bounded time and memory, leaving no file and no process behind.

Each case runs ``robocheck`` in a subprocess under ``resource`` limits (address
space and CPU time), so a case that regresses to reading ``/dev/zero`` whole or
expanding an alias bomb fails here instead of taking the machine down.
"""

from __future__ import annotations

import os
import resource
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROBOCHECK = [str(Path(sys.executable).with_name("robocheck"))]
#: address-space limit of each case (Pinocchio and NumPy reserve a lot of it)
MEMORY = 6 * 1024**3
CPU_SECONDS = 120


def _limits():
    resource.setrlimit(resource.RLIMIT_AS, (MEMORY, MEMORY))
    resource.setrlimit(resource.RLIMIT_CPU, (CPU_SECONDS, CPU_SECONDS))
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def robocheck(*args, cwd=None, timeout=90):
    start = time.monotonic()
    proc = subprocess.run(ROBOCHECK + list(args), capture_output=True, text=True,
                          timeout=timeout, preexec_fn=_limits, cwd=cwd,
                          env={**os.environ, "COLUMNS": "100"})
    return proc, time.monotonic() - start


def _alias_bomb(levels: int) -> str:
    """``levels`` anchors, each a list of ten aliases of the one before: 10**levels leaves."""
    rows = ["a0: &a0 [x, x, x, x, x, x, x, x, x, x]"]
    rows += [f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 10) + "]" for i in range(1, levels)]
    return "\n".join(rows) + "\n"


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    d = tmp_path_factory.mktemp("hostile")
    f = {}

    def put(name, data):
        p = d / name
        p.write_bytes(data if isinstance(data, bytes) else data.encode())
        f[name] = str(p)

    put("bomb.yaml", _alias_bomb(9))
    # the bomb hidden inside a valid key: seed is a list of mappings that alias each other
    rows = ["seed:", "  - &a0 [x, x, x, x, x, x, x, x, x, x]"]
    rows += [f"  - &a{i} [" + ", ".join([f"*a{i - 1}"] * 10) + "]" for i in range(1, 9)]
    put("seed-bomb.yaml", "\n".join(rows) + "\n")
    put("deep-flow.yaml", "seed: " + "[" * 10_000 + "]" * 10_000 + "\n")
    put("deep-block.yaml", "".join("  " * i + "a:\n" for i in range(200)) + "  " * 200 + "1\n")
    put("twice.yaml", "m2: 1\nL2: 0.5\nm2: 2\n")
    put("tag.yaml", 'seed: !!python/object/apply:os.system ["touch /tmp/robocheck-pwned"]\n')
    put("binary.yaml", bytes(range(256)) * 64)
    put("huge.yaml", "# " + "x" * 1_100_000 + "\nseed: 1\n")
    put("list.yaml", "- 1\n- 2\n")
    put("episode-deep.yaml", "name: x\nduration: " + "[" * 5000 + "]" * 5000 + "\n")
    put("broken.urdf", '<robot name="x"><link name="a"')
    put("binary.urdf", bytes(range(256)) * 20)
    ents = ['<!ENTITY l0 "lol">'] + [f'<!ENTITY l{i} "' + f"&l{i - 1};" * 10 + '">'
                                     for i in range(1, 10)]
    put("entity-bomb.urdf", '<?xml version="1.0"?>\n<!DOCTYPE r [' + "".join(ents) + ']>\n'
        '<robot name="&l9;"><link name="base"/></robot>\n')
    fifo = d / "fifo.yaml"
    os.mkfifo(fifo)
    f["fifo.yaml"] = str(fifo)
    put("a-file", "not a folder\n")
    f["dir"] = str(d)
    return f


#: (id, arguments, a fragment the one line must hold); ``{name}`` is a file above
REFUSED = [
    ("config-dev-zero", ["run", "rp-model", "-c", "/dev/zero"], "not a regular file"),
    ("config-dev-urandom", ["run", "rp-model", "-c", "/dev/urandom"], "not a regular file"),
    ("config-fifo", ["run", "rp-model", "-c", "{fifo.yaml}"], "not a regular file"),
    ("config-folder", ["run", "rp-model", "-c", "{dir}"], "directory"),
    ("alias-bomb", ["run", "rp-model", "-c", "{bomb.yaml}"], "alias"),
    ("alias-bomb-in-seed", ["run", "rp-model", "-c", "{seed-bomb.yaml}"], "alias"),
    ("deep-flow", ["run", "rp-model", "-c", "{deep-flow.yaml}"], "nested deeper"),
    ("deep-block", ["run", "rp-model", "-c", "{deep-block.yaml}"], "nested deeper"),
    ("duplicate-key", ["run", "rp-model", "-c", "{twice.yaml}"], "'m2' is given twice"),
    ("python-tag", ["run", "rp-model", "-c", "{tag.yaml}"], "malformed YAML"),
    ("binary", ["run", "rp-model", "-c", "{binary.yaml}"], "not UTF-8"),
    ("over-1-MB", ["run", "rp-model", "-c", "{huge.yaml}"], "larger than 1 MB"),
    ("not-a-mapping", ["run", "rp-model", "-c", "{list.yaml}"], "expected a mapping"),
    ("episode-deep", ["run", "collision-episodes", "-p", "episodes={episode-deep.yaml}"],
     "nested deeper"),
    ("long-value", ["run", "rp-model", "-p", "m2=" + "1" * 100_000], "100000 characters"),
    ("m2-huge", ["run", "rp-model", "-p", "m2=1e308"], "parameter m2"),
    ("m2-subnormal", ["run", "rp-model", "-p", "m2=1e-320"], "parameter m2"),
    ("I2-subnormal", ["run", "h-extrema", "-p", "I2=1e-320"], "parameter I2"),
    ("I1-huge", ["run", "rp-model", "-p", "I1=1e308"], "parameter I1"),
    ("ratio-huge", ["run", "h-extrema", "-p", "ratios=1e300"], "parameter ratios"),
    ("nan", ["run", "rp-model", "-p", "tau=nan"], "parameter tau"),
    ("unicode-digits", ["run", "rp-model", "-p", "seed=\u0661\u0662\u0663"], "expected an integer"),
    ("superscript-digit", ["run", "rp-model", "-p", "seed=\u00b2"], "expected an integer"),
    ("code-as-number", ["run", "rp-model", "-p", "m2=__import__('os').getpid()"],
     "expected a number"),
    ("unknown-analysis", ["run", "rp-modle"], "did you mean 'rp-model'"),
    ("unknown-parameter", ["run", "rp-model", "-p", "m3=1"], "unknown parameter 'm3'"),
    ("no-equals", ["run", "rp-model", "-p", "m2"], "expected key=value"),
    ("unknown-format", ["run", "rp-model", "-f", "docx"], "docx"),
    ("work-bound", ["run", "collision-episodes", "-p", "control_rate=20000", "-p", "substeps=32"],
     "plant steps"),
    ("allow-long-elsewhere", ["run", "rp-model", "--allow-long"], "--allow-long applies"),
    ("too-many-episodes", ["run", "collision-episodes", "-p",
                           "episodes=" + ",".join(["{twice.yaml}"] * 101)], "at most 100 files"),
    ("urdf-broken", ["run", "collision-episodes", "--robot", "{broken.urdf}"], "not a readable URDF"),
    ("urdf-binary", ["run", "collision-episodes", "--robot", "{binary.urdf}"], "not a readable URDF"),
    ("urdf-entity-bomb", ["run", "collision-episodes", "--robot", "{entity-bomb.urdf}"],
     "not a 6-DOF arm"),
    ("urdf-device", ["run", "collision-episodes", "--robot", "/dev/zero"], "/dev/zero"),
    ("out-under-a-file", ["run", "rp-model", "-o", "{a-file}/out"], "--out"),
]


@pytest.mark.parametrize("case", REFUSED, ids=[c[0] for c in REFUSED])
def test_refused_in_one_line(case, files, tmp_path):
    _, args, fragment = case
    for name, path in files.items():
        args = [a.replace("{" + name + "}", path) for a in args]
    if "-o" not in args:
        args += ["-o", str(tmp_path / "out")]
    proc, seconds = robocheck(*args)
    lines = proc.stderr.strip().splitlines()
    assert proc.returncode == 2, proc.stderr[-2000:]
    assert len(lines) == 1 and lines[0].startswith("robocheck: error: "), proc.stderr[-2000:]
    assert len(lines[0]) <= 300, lines[0][:400]
    assert fragment in lines[0], lines[0]
    assert "Traceback" not in proc.stderr and not proc.stdout.strip()
    assert seconds < 60
    assert not (tmp_path / "out").exists()
    assert not Path("/tmp/robocheck-pwned").exists()


@pytest.mark.parametrize("analysis, options", [
    ("rp-model", ["m2=1e4", "I1=1e-9", "I2=1e-9", "L2=1e-3", "tau=1e6", "F=-1e6", "g0=100"]),
    ("h-extrema", ["m2=1e-3", "I2=1e-9", "L2=100", "ratios=1e-6,1e6", "family_ratio=1e-6"]),
], ids=["rp-model-corner", "h-extrema-corner"])
def test_extreme_but_allowed_values_run_cleanly(analysis, options, tmp_path):
    """At the corners of the documented ranges the run passes with nothing on stderr
    (no overflow warning, no traceback)."""
    args = ["run", analysis, "-f", "json", "-o", str(tmp_path)]
    for o in options:
        args += ["-p", o]
    proc, _ = robocheck(*args, timeout=300)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert proc.stderr == "", proc.stderr[-2000:]
    assert (tmp_path / f"{analysis}.json").is_file()


def _children(pid: int) -> list[int]:
    out = subprocess.run(["pgrep", "-P", str(pid)], capture_output=True, text=True).stdout
    return [int(x) for x in out.split()]


@pytest.mark.parametrize("signum, code, last", [
    (signal.SIGTERM, 143, "robocheck: terminated"),
    (signal.SIGINT, 130, "robocheck: aborted"),
], ids=["SIGTERM", "SIGINT"])
def test_signal_stops_the_pool_and_leaves_nothing(signum, code, last, tmp_path):
    out = tmp_path / "out"
    proc = subprocess.Popen(ROBOCHECK + ["run", "collision-episodes", "-j", "2", "-p", "studies=0",
                                         "-f", "json", "-o", str(out)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=_limits)
    deadline = time.monotonic() + 60
    kids: list[int] = []
    while time.monotonic() < deadline and len(kids) < 2 and proc.poll() is None:
        time.sleep(0.2)
        kids = _children(proc.pid)
    assert len(kids) >= 2, "the pool never started"
    time.sleep(1.0)
    proc.send_signal(signum)
    _, err = proc.communicate(timeout=30)
    assert proc.returncode == code, err[-2000:]
    assert err.rstrip().splitlines()[-1] == last and "Traceback" not in err
    if signum == signal.SIGINT:
        assert err.rstrip().splitlines()[-2].strip() == ""  # a blank line before "aborted"
    time.sleep(0.5)
    assert not [k for k in kids if Path(f"/proc/{k}").exists()
                and "zombie" not in Path(f"/proc/{k}/status").read_text().lower()]
    assert not out.exists()


# -- grading: hostile folders and files are listed, never read whole, never a traceback ---------

def test_grade_a_hostile_folder_lists_what_it_skips_and_judges_the_rest(tmp_path):
    """A FIFO, a link to /dev/zero and a folder named x.yaml among the submissions, and a file
    whose one answer is a YAML structure 5000 deep: the command returns (no blocking read),
    exit 1, lists every one in the JSON, and judges the deep file's other answers."""
    import json

    root = Path(__file__).resolve().parents[1]
    official = (root / "examples" / "submissions" / "official.yaml").read_text()
    subs = tmp_path / "subs"
    subs.mkdir()
    (subs / "a.yaml").write_text(official)
    line = next(r for r in official.splitlines() if r.startswith("  tau_B: "))
    (subs / "deep.yaml").write_text(official.replace(line, "  tau_B: " + "[" * 5000 + "]" * 5000))
    os.mkfifo(subs / "pipe.yaml")
    os.symlink("/dev/zero", subs / "zero.yaml")
    (subs / "dir.yaml").mkdir()
    out = tmp_path / "out"
    proc, seconds = robocheck("grade", str(subs), "-o", str(out), "-f", "json,csv", "-j", "1",
                              timeout=300)
    assert proc.returncode == 1, proc.stderr[-2000:]
    assert "Traceback" not in proc.stderr
    doc = json.loads((out / "grades.json").read_text())
    skipped = {Path(s["file"]).name for s in doc["summary"]["skipped"]}
    assert skipped == {"pipe.yaml", "zero.yaml", "dir.yaml"}
    assert sum("warning: skipped" in x for x in proc.stderr.splitlines()) == 3
    deep = next(s for s in doc["submissions"] if s["file"].endswith("deep.yaml"))
    verdicts = {e["key"]: e["verdict"] for e in deep["entries"]}
    assert deep["status"] == "graded" and verdicts.pop("tau_B") == "unreadable"
    assert set(verdicts.values()) == {"correct"} and len(verdicts) == 15
    assert [(Path(r["file"]).name, r["key"]) for r in doc["summary"]["review"]] == [("deep.yaml", "tau_B")]
