"""--scheduler: a Dask cluster gives the same campaign as the local pool, and survives a lost worker."""

import json
import os
import signal
import socket
import sys

import numpy as np
import pytest
from click.testing import CliRunner

from robocheck.analyses.core.registry import RunContext
from robocheck.analyses.threshold_roc.compute import chunks
from robocheck.analyses.threshold_roc.runs import run_chunk
from robocheck.analyses.threshold_roc.scenarios import draw_campaign
from robocheck.cli.main import cli

distributed = pytest.importorskip("distributed")


@pytest.fixture(scope="module")
def cluster():
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None, silence_logs=50) as c:
        with distributed.Client(c) as client:
            yield c, client


def invoke(*args):
    return CliRunner().invoke(cli, list(args), catch_exceptions=False)


def small_jobs(n_contacts=8, per_chunk=2):
    scen = [s for s in draw_campaign(1, 11) if s.kind == "contact"][::2][:n_contacts]
    return chunks(scen, per_chunk, 250.0, 2, True)


def flat(outs):
    return [(r.name, r.t.tolist(), r.norm_r.tolist(), r.peak_force, r.contact_end, r.stayed_in_a,
             r.error) for out in outs for r in out]


def test_campaign_on_dask_is_the_local_pools_to_the_bit(cluster, tmp_path):
    c, _ = cluster
    common = ["run", "threshold-roc", "-p", "control_rate=250", "-p", "grid_points=4",
              "-f", "json", "-q"]
    dask_run = invoke(*common, "--scheduler", c.scheduler_address, "-o", str(tmp_path / "dask"))
    local_run = invoke(*common, "--scheduler", "local:2", "-o", str(tmp_path / "local"))
    assert dask_run.exit_code == 0 and local_run.exit_code == 0, (dask_run.output, local_run.output)
    a = (tmp_path / "dask" / "threshold-roc.json").read_bytes()
    b = (tmp_path / "local" / "threshold-roc.json").read_bytes()
    assert a == b
    runs = json.loads(a)["data"]["runs"]
    assert runs["contact"] + len([n for n in runs["failed"] if not n.startswith("free")]) == 30


def test_a_worker_killed_mid_campaign_is_replaced_and_nothing_counted_twice(cluster):
    _, client = cluster
    jobs = small_jobs(12)
    expected = flat(RunContext().map(run_chunk, jobs))
    seen, finished, killed = [], [], []

    def progress(message, done, total, **extra):
        seen.append(done)
        if done and not killed:  # once a chunk is in: kill a worker busy with another one
            busy = [w for w, keys in client.processing().items() if keys]
            if busy:
                pids = client.run(os.getpid, workers=busy[:1])
                os.kill(next(iter(pids.values())), signal.SIGKILL)
                killed.append(busy)

    ctx = RunContext(executor=client.get_executor(pure=False), progress=progress, workers=2)
    got = ctx.map(run_chunk, jobs, weights=[len(j.scenarios) for j in jobs], unit="episodes",
                  on_result=lambda i, r: finished.append(i))
    assert killed, "no worker was busy when one was to be killed"
    assert sorted(finished) == list(range(len(jobs)))          # each chunk once
    assert seen == sorted(seen) and len(set(seen)) == len(seen) and seen[-1] == 12
    assert flat(got) == expected


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_unreachable_scheduler_is_one_line_exit_2_and_writes_nothing(tmp_path):
    r = invoke("run", "threshold-roc", "--scheduler", f"tcp://127.0.0.1:{free_port()}",
               "-o", str(tmp_path / "o"))
    assert r.exit_code == 2 and len(r.stderr.strip().splitlines()) == 1, r.output
    assert "no Dask scheduler" in r.stderr and "Traceback" not in r.output
    assert not (tmp_path / "o" / "threshold-roc.json").exists()


def test_missing_dask_is_one_line_exit_2(tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "distributed", None)   # import distributed -> ImportError
    r = invoke("run", "threshold-roc", "--scheduler", "tcp://127.0.0.1:8786", "-o", str(tmp_path))
    assert r.exit_code == 2 and "pip install 'robocheck[dask]'" in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1


@pytest.mark.parametrize("spec", ["local:0", "local:x", "udp://a:1", "tcp://a", "tcp://a:1;rm",
                                  "local:300"])
def test_bad_scheduler_spec_is_usage(spec, tmp_path):
    r = invoke("report", "--scheduler", spec, "-o", str(tmp_path / "o"))
    assert r.exit_code == 2 and "--scheduler" in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1


def test_jobs_and_scheduler_exclude_each_other(tmp_path):
    r = invoke("run", "threshold-roc", "-j", "2", "--scheduler", "local:2", "-o", str(tmp_path))
    assert r.exit_code == 2 and "exclude" in r.stderr


def test_dask_is_not_imported_without_tcp():
    import subprocess

    code = ("import sys; from robocheck.cli.main import _executor\n"
            "with _executor(None, scheduler=('local', 2)) as ex: ex.submit(abs, -1).result()\n"
            "print('distributed' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
