"""Campaign plumbing of threshold-roc: the progress line, -p budget, the chunk cache and resume."""

import io
import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from robocheck.analyses.core.registry import RunContext
from robocheck.analyses.threshold_roc.cache import ChunkCache
from robocheck.analyses.threshold_roc.compute import chunks, run_jobs
from robocheck.analyses.threshold_roc.runs import run_chunk
from robocheck.analyses.threshold_roc.scenarios import draw_campaign
from robocheck.cli.main import cli
from robocheck.cli.progress import Progress

ROOT = Path(__file__).resolve().parents[1]


class Clock:
    def __init__(self):
        self.t = 0.0

    def __call__(self):
        return self.t


class Tty(io.StringIO):
    def isatty(self):
        return True


def test_progress_rate_and_time_left_ignore_work_found_done():
    clock, out = Clock(), Tty()
    p = Progress(stream=out, clock=clock)
    p.start("threshold-roc")
    clock.t = 0.1
    p.update("from cache", 50, 100, unit="episodes")   # half of it was in the cache
    clock.t = 2.1
    p.update("chunk", 70, 100, unit="episodes")         # 20 episodes in 2 s
    last = out.getvalue().split("\r\033[K")[-1]
    assert "70/100 episodes" in last and "10 episodes/s" in last and "~3 s left" in last, last
    clock.t = 5.1
    p.update("chunk", 100, 100, unit="episodes")
    assert "left" not in out.getvalue().split("\r\033[K")[-1]


def test_progress_says_nothing_in_a_pipe_without_verbose():
    out = io.StringIO()
    p = Progress(stream=out, clock=Clock())
    p.start("x")
    p.update("chunk", 1, 2)
    assert out.getvalue() == ""


def test_map_counts_weights_skips_known_items_and_reports_each_once():
    seen, calls, results = [], [], []

    def progress(message, done, total, **extra):
        seen.append((done, total, extra.get("unit")))

    ctx = RunContext(progress=progress)
    out = ctx.map(lambda x: calls.append(x) or x * 10, [1, 2, 3, 4], weights=[2, 2, 3, 3],
                  unit="episodes", known={1: "cached"}, on_result=lambda i, r: results.append(i))
    assert out == [10, "cached", 30, 40]
    assert calls == [1, 3, 4] and results == [0, 2, 3]
    assert seen == [(2, 10, "episodes"), (4, 10, "episodes"), (7, 10, "episodes"),
                    (10, 10, "episodes")]


# -- budget ------------------------------------------------------------------


def _fit(monkeypatch, pilot_seconds, budget, workers):
    """fit_budget with a pilot that takes exactly ``pilot_seconds`` (a fake clock)."""
    from robocheck.analyses import threshold_roc
    from robocheck.analyses.core import registry
    from robocheck.analyses.threshold_roc import budget as bd
    from robocheck.analyses.threshold_roc import runs

    clock = Clock()
    monkeypatch.setattr(bd.time, "perf_counter", clock)
    monkeypatch.setattr(runs, "run_chunk", lambda chunk: setattr(clock, "t", clock.t + pilot_seconds))
    params = registry.resolve_params(threshold_roc, options={"budget": str(budget)})
    return bd.fit_budget(params, RunContext(workers=workers))


def test_budget_scales_the_size_with_time_and_workers(monkeypatch):
    # the pilot: the first chunk, 128 touch runs of 0.8 s = 102.4 simulated s; a unit of size
    # is 30 * 0.8 + 8 * 2 = 40 simulated s (the campaign's own definition, README)
    p1, ev1, _ = _fit(monkeypatch, 10.24, 110.25, 1)  # 0.1 s a simulated s -> 4 s a unit, 100 s left
    assert p1["size"] == 20 and p1.sources["size"] == "budget"   # 80 % of 100 s / 4 s
    assert ev1["pilot_runs"] == 128 and ev1["size"] == 20
    p2, _, _ = _fit(monkeypatch, 10.24, 110.25, 2)
    assert p2["size"] == 40
    p3, _, _ = _fit(monkeypatch, 10.24, 10.5, 1)       # nothing fits: the smallest campaign
    assert p3["size"] == 1
    p4, _, _ = _fit(monkeypatch, 1e-6, 6e5, 2)
    assert p4["size"] == 500                         # the parameter's upper bound


def test_budget_and_size_exclude_each_other(tmp_path):
    r = CliRunner().invoke(cli, ["run", "threshold-roc", "-p", "size=2", "-p", "budget=5",
                                 "-o", str(tmp_path / "o")], catch_exceptions=False)
    assert r.exit_code == 2 and "not both" in r.stderr and len(r.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "o").exists()


# -- cache and resume ------------------------------------------------------------


def small_jobs():
    scen = draw_campaign(1, 5)
    picked = [s for s in scen if s.kind == "contact"][:6:2] + [s for s in scen if s.kind == "free"][:1]
    return chunks(picked, 2, 250.0, 2, True)


def same_records(a, b):
    assert [r.name for r in a] == [r.name for r in b]
    for x, y in zip(a, b):
        assert np.array_equal(x.t, y.t) and np.array_equal(x.norm_r, y.norm_r)
        assert (x.peak_force, x.contact_end, x.stayed_in_a, x.error) == \
               (y.peak_force, y.contact_end, y.stayed_in_a, y.error)


def test_resume_after_half_the_chunks_is_bit_for_bit_the_uninterrupted_run(tmp_path):
    jobs = small_jobs()
    assert len(jobs) == 3
    fresh = run_jobs(jobs, RunContext())
    run_jobs(jobs[:1], RunContext(), tmp_path)           # "killed" after the first chunk
    ran = []

    class Counting(RunContext):
        def map(self, fn, items, labels=None, **kw):
            return super().map(lambda c: ran.append(c) or fn(c), items, labels, **kw)

    resumed = run_jobs(jobs, Counting(), tmp_path)
    # the cached chunk was not run again (the others run longest first: any order)
    assert len(ran) == 2 and all(job in ran for job in jobs[1:])
    for a, b in zip(fresh, resumed):
        same_records(a, b)
    ran.clear()
    run_jobs(jobs, Counting(), tmp_path)
    assert ran == []                                      # all cached now


@pytest.mark.parametrize("spoil", ["garbage", "truncated", "pickled", "other key", "bad lengths"])
def test_a_spoiled_cache_file_is_recomputed_never_trusted(tmp_path, spoil):
    job = small_jobs()[0]
    store = ChunkCache(tmp_path)
    good = run_chunk(job)
    store.save(job, good)
    path = store.path(job)
    if spoil == "garbage":
        path.write_bytes(b"\x00not an npz" * 10)
    elif spoil == "truncated":
        path.write_bytes(path.read_bytes()[:200])
    else:
        with np.load(path, allow_pickle=False) as z:
            arrays = {k: z[k] for k in z.files}
        if spoil == "pickled":
            arrays["names"] = np.array([object(), object()], dtype=object)
        elif spoil == "other key":
            arrays["key"] = np.array("0" * 64)
        else:
            arrays["lengths"] = arrays["lengths"] + 1
        with open(path, "wb") as f:
            np.savez(f, **arrays)
    assert store.load(job) is None
    again = run_jobs([job], RunContext(), tmp_path)[0]   # recomputed and stored anew
    same_records(again, good)
    same_records(store.load(job), good)


@pytest.mark.parametrize("stop", [KeyboardInterrupt, OSError])
def test_a_write_stopped_half_way_leaves_no_part_file(tmp_path, monkeypatch, stop):
    """SIGTERM or Ctrl-C inside np.savez (what CI once caught): the half-written file
    goes, the interruption goes on up; a disk error is only a lost cache entry."""
    from robocheck.analyses.threshold_roc import cache as cache_mod

    job = small_jobs()[0]
    store = ChunkCache(tmp_path)
    records = run_chunk(job)

    def half_written(f, **arrays):
        f.write(b"PK\x03\x04 half")
        raise stop()

    monkeypatch.setattr(cache_mod.np, "savez", half_written)
    if stop is OSError:
        store.save(job, records)
    else:
        with pytest.raises(stop):
            store.save(job, records)
    assert list(store.root.iterdir()) == []
    monkeypatch.undo()
    store.save(job, records)
    same_records(store.load(job), records)


def test_cache_folder_that_cannot_be_made_is_one_line(tmp_path):
    (tmp_path / "f").write_text("a file")
    r = CliRunner().invoke(cli, ["run", "threshold-roc", "--cache", str(tmp_path / "f" / "c"),
                                 "-o", str(tmp_path / "o"), "-f", "json"], catch_exceptions=False)
    assert r.exit_code == 2 and "cache folder" in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1


def test_killed_campaign_resumes_to_the_same_json(tmp_path):
    """A real interruption: SIGTERM once some chunks are cached, then --resume."""
    runner = [sys.executable, "-c", "from robocheck.cli.main import main; main()", "run",
              "threshold-roc", "-p", "control_rate=250", "-p", "chunk=4", "-p", "grid_points=4",
              "-j", "1", "-f", "json", "-q"]
    out = tmp_path / "out"
    cache = out / ".cache" / "threshold-roc"
    proc = subprocess.Popen(runner + ["-o", str(out), "--resume"], cwd=ROOT)
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and len(list(cache.glob("*.npz"))) < 2 and proc.poll() is None:
        time.sleep(0.05)
    proc.send_signal(signal.SIGTERM)
    assert proc.wait(30) in (143, 0)
    kept = len(list(cache.glob("*.npz")))
    assert 2 <= kept < 10 and not list(cache.glob("*.part"))   # stopped half-way
    subprocess.run(runner + ["-o", str(out), "--resume"], cwd=ROOT, check=True)
    subprocess.run(runner + ["-o", str(tmp_path / "fresh")], cwd=ROOT, check=True)
    resumed = json.loads((out / "threshold-roc.json").read_text())
    fresh = json.loads((tmp_path / "fresh" / "threshold-roc.json").read_text())
    assert resumed == fresh
    assert len(list(cache.glob("*.npz"))) == 10            # 8 contact and 2 free-motion chunks


def test_a_budget_run_is_the_run_of_the_size_it_chose(monkeypatch):
    """The pilot (reused as the first chunk) only picks the size: same evidence as -p size=N."""
    from robocheck.analyses import threshold_roc
    from robocheck.analyses.core import registry
    from robocheck.analyses.threshold_roc import budget as bd

    ticks = iter(range(100))
    monkeypatch.setattr(bd.time, "perf_counter", lambda: float(next(ticks)))  # the pilot: 1 s
    common = {"control_rate": "250", "chunk": "4", "grid_points": "3"}
    ran = []

    class Counting(RunContext):
        def map(self, fn, items, labels=None, **kw):
            return super().map(lambda c: ran.append(c) or fn(c), items, labels, **kw)

    by_budget = threshold_roc.run(registry.resolve_params(
        threshold_roc, options=dict(common, budget="10")), Counting())
    by_size = threshold_roc.run(registry.resolve_params(threshold_roc, options=dict(common, size="1")))
    size = next(p for p in by_budget.params if p.name == "size")
    assert (size.value, size.source) == (1, "budget")
    assert by_budget.data["budget"]["size"] == 1
    assert len(ran) == 9                                  # 10 chunks, the pilot was the first
    assert {k: v for k, v in by_budget.data.items() if k != "budget"} == by_size.data
    assert [(q.key, q.value) for q in by_budget.quantities] == \
           [(q.key, q.value) for q in by_size.quantities]


def test_chunks_run_longest_first_and_come_back_in_order():
    scen = draw_campaign(1, 5)
    contact = [s for s in scen if s.kind == "contact"][:4]
    free = [s for s in scen if s.kind == "free"][:2]
    jobs = chunks(contact + free, 2, 250.0, 4, True)   # 2 contact chunks (1.6 s), 1 free (4 s)
    ran = []

    class Counting(RunContext):
        def map(self, fn, items, labels=None, **kw):
            return super().map(lambda c: ran.append(c) or fn(c), items, labels, **kw)

    got = run_jobs(jobs, Counting())
    assert ran[0] == jobs[-1] and sorted(map(jobs.index, ran)) == [0, 1, 2]
    for a, job in zip(got, jobs):
        assert [r.name for r in a] == [s.name for s in job.scenarios]
        same_records(a, run_chunk(job))
