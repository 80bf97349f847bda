"""robocheck grade --scheduler: a Dask cluster grades a class exactly as the local pool does.

The grading jobs carry each file's bytes, read once by the caller, so a worker on
another machine needs no shared disk; a Dask worker running tasks on several threads
gives each thread its own sandbox.
"""

import json
import shutil
from concurrent.futures import Future
from pathlib import Path

import pytest
import yaml
from click.testing import CliRunner

from robocheck.analyses.core.registry import RunContext
from robocheck.analyses.grading.grade import grade_batch
from robocheck.cli.main import cli

distributed = pytest.importorskip("distributed")

ROOT = Path(__file__).resolve().parents[1]
SUBMISSIONS = ROOT / "examples" / "submissions"


def invoke(*args):
    return CliRunner().invoke(cli, [str(a) for a in args], catch_exceptions=False)


@pytest.fixture(scope="module")
def class_folder(tmp_path_factory):
    """The shipped submissions, one broken file and one with wrong answers."""
    folder = tmp_path_factory.mktemp("class")
    for f in SUBMISSIONS.glob("*.yaml"):
        shutil.copy(f, folder / f.name)
    (folder / "zz-broken.yaml").write_text("student: [unclosed\nanswers: {M: 1\n")
    (folder / "zz-wrong.yaml").write_text(yaml.safe_dump(
        {"student": "Wrong Answers", "exam": "robotics2-2017-09-21",
         "answers": {"M": "[[I1 + I2, 0], [0, m2]]", "g": "[0, m2*g0]", "q2_min": "d_c2"}}))
    return folder


def relative(submissions: list, folder) -> list:
    """Submission records with the folder's path taken out of every file name and message."""
    return json.loads(json.dumps(submissions).replace(str(folder) + "/", ""))


def graded_json(out: Path, folder) -> tuple:
    """The per-submission records of a grades.json (paths made relative) and its summary."""
    doc = json.loads((out / "grades.json").read_text())
    return relative(doc["submissions"], folder), doc["summary"]


@pytest.fixture(scope="module")
def by_local_pool(class_folder, tmp_path_factory):
    out = tmp_path_factory.mktemp("local")
    result = invoke("grade", class_folder, "-o", out, "-f", "json", "--scheduler", "local:2", "-q")
    assert result.exit_code == 1, result.output  # the broken file
    return graded_json(out, class_folder)


def test_a_two_worker_dask_cluster_grades_exactly_as_the_local_pool(class_folder, by_local_pool,
                                                                     tmp_path):
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None, silence_logs=50) as c:
        result = invoke("grade", class_folder, "-o", tmp_path, "-f", "json",
                        "--scheduler", c.scheduler_address, "-q")
    assert result.exit_code == 1, result.output
    subs, summary = graded_json(tmp_path, class_folder)
    assert (subs, summary) == by_local_pool
    status = {s["file"]: s["status"] for s in subs}
    assert status["zz-broken.yaml"] == "unreadable" and status["zz-wrong.yaml"] == "graded"
    wrong = next(s for s in subs if s["file"] == "zz-wrong.yaml")
    assert 0 < wrong["score"] < summary["max_score"]


def test_a_worker_with_two_threads_gives_each_its_own_sandbox(class_folder, by_local_pool, tmp_path):
    """Two tasks judged at once in one Dask worker process must not share a sandbox pipe."""
    with distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=True,
                                  dashboard_address=None, silence_logs=50) as c:
        result = invoke("grade", class_folder, "-o", tmp_path, "-f", "json",
                        "--scheduler", c.scheduler_address, "-q")
    assert result.exit_code == 1, result.output
    assert graded_json(tmp_path, class_folder) == by_local_pool


class _DiskGoneExecutor:
    """An executor on "another machine": the submission folder is gone before any job
    runs, so a job that reads its file by path finds nothing."""

    def __init__(self, folder: Path):
        self.folder, self.gone = folder, False

    def submit(self, fn, item):
        if not self.gone:
            shutil.rmtree(self.folder)
            self.gone = True
        f = Future()
        f.set_result(fn(item))
        return f


def test_grading_jobs_carry_the_files_bytes_not_their_paths(class_folder, by_local_pool, tmp_path):
    copy = tmp_path / "class"
    shutil.copytree(class_folder, copy)
    batch = grade_batch([copy], ctx=RunContext(executor=_DiskGoneExecutor(copy), workers=2))
    assert not copy.exists()
    assert relative(batch.as_json()["submissions"], copy) == by_local_pool[0]


@pytest.mark.parametrize("args, message", [
    (["--scheduler", "mpi://x"], "--scheduler 'mpi://x': expected local:N"),
    (["--scheduler", "local:0"], "--scheduler 'local:0': expected local:N"),
    (["--scheduler", "tcp://127.0.0.1:99999"], "--scheduler 'tcp://127.0.0.1:99999': expected local:N"),
    (["--scheduler", "local:2", "-j", "2"], "--jobs and --scheduler exclude each other"),
    (["--scheduler", "tcp://127.0.0.1:1"], "--scheduler tcp://127.0.0.1:1: no Dask scheduler answers"),
])
def test_a_bad_scheduler_is_one_line_and_exit_2_before_any_file_is_written(args, message, tmp_path):
    out = tmp_path / "grades"
    result = invoke("grade", SUBMISSIONS, "-o", out, *args)
    assert result.exit_code == 2, result.output
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0], result.stderr
    assert not out.exists() or not any(out.iterdir())
