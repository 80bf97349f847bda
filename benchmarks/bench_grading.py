"""Speed of the grading foundations: ``make bench`` (or ``.venv/bin/python benchmarks/run.py grading``).

- a sandbox worker's start (Python + sympy + the parser imported once);
- 200 sandboxed calls of a trivial function (the pipe round trip per call);
- 200 hostile condition answers judged ``unreadable`` through the sandbox (``9**9**9``,
  ``__import__('os')``, deep nesting ...): the issue's target is under 1 s each;
- a timeout: a 10 s sleep stopped at 0.5 s, and the fresh worker after it;
- 200 generated submissions (answers drawn from the four examples and, in a checkout,
  the examiner's 14 of ``tests/data/examiner``: text, LaTeX on every key, unicode; each
  Exercise 1 text written in one of a few equivalent ways, so not every comparison is
  cached) graded with 1 job and with 2 (a process pool handed in through ``RunContext``,
  as the CLI does): the issue's target is under 60 s with 2 jobs;
- the same 200 through ``robocheck grade -j 2`` with every format (csv, json, html, pdf,
  gradescope: the class report and a feedback page per student in HTML and PDF), as a
  teacher runs it (issue 24, item 7: under 60 s).
"""

from robocheck.analyses.grading.conditions import judge_condition
from robocheck.analyses.grading.sandbox import Sandbox, judge_in_sandbox
from robocheck.analyses.grading.verdict import Verdict

HOSTILE = ["9**9**9", "__import__('os').system('true')", "(" * 900 + "q1" + ")" * 900,
           "2^99999", "().__class__", "q1+" * 1000]
_BOX = None


def _box() -> Sandbox:
    global _BOX
    if _BOX is None:
        _BOX = Sandbox(timeout=5.0, preload=("sympy", "robocheck.analyses.grading.conditions"))
        _BOX.call(divmod, 1, 1)
    return _BOX


def start():
    with Sandbox(preload=("sympy", "robocheck.analyses.grading.parse")) as box:
        box.call(divmod, 1, 1)


def round_trips():
    box = _box()
    for _ in range(200):
        box.call(divmod, 7, 2)
    return {"calls": 200}


def hostile():
    box = _box()
    for k in range(200):
        # a library judge (this file is loaded by path, so the worker could not import a judge of its own)
        j = judge_in_sandbox(judge_condition, "trans_BA", HOSTILE[k % len(HOSTILE)], sandbox=box)
        if j.verdict is not Verdict.UNREADABLE:
            raise AssertionError(f"{HOSTILE[k % len(HOSTILE)][:20]!r} was not unreadable")
    return {"answers": 200}


def timeout():
    box = _box()
    out = box.call(__import__("time").sleep, 10, timeout=0.5)
    if out.status != "timeout":
        raise AssertionError(out)
    box.call(divmod, 1, 1)


_CLASS: list = []


def _class_folder() -> str:
    """200 generated submissions in a temporary folder (made once)."""
    if not _CLASS:
        import random
        import tempfile
        from pathlib import Path

        import yaml

        from robocheck.analyses.core.data import builtin_path
        from robocheck.analyses.grading.keys import KEYS

        examiner = Path(__file__).resolve().parents[1] / "tests" / "data" / "examiner"
        files = sorted(builtin_path("submissions").glob("*.yaml")) + sorted(
            p for p in examiner.glob("*.yaml") if p.name != "marks.yaml")
        sources = [yaml.safe_load(p.read_text())["answers"] for p in files]
        rng = random.Random(2017)
        folder = Path(tempfile.mkdtemp(prefix="robocheck-bench-"))
        for n in range(200):
            answers = {}
            for key in KEYS:
                pick = rng.choice(sources).get(key)
                if isinstance(pick, str) and KEYS[key].exercise == 1 and rng.random() < 0.5:
                    pick = rng.choice(["({}) + 0", "1*({})", "({})*1"]).format(pick)
                if pick is not None:
                    answers[key] = pick
            doc = {"student": f"Student {n:03d}", "exam": "robotics2-2017-09-21", "answers": answers}
            (folder / f"s{n:03d}.yaml").write_text(yaml.safe_dump(doc, sort_keys=False))
        _CLASS.append(str(folder))
    return _CLASS[0]


def class_1_job():
    from robocheck.analyses.grading.grade import grade_batch

    result = grade_batch([_class_folder()])
    return {"submissions": len(result.submissions), "mean score": result.summary()["mean_score"]}


def class_2_jobs():
    from concurrent.futures import ProcessPoolExecutor

    from robocheck.analyses.core.registry import RunContext
    from robocheck.analyses.grading.grade import grade_batch

    with ProcessPoolExecutor(2) as pool:
        result = grade_batch([_class_folder()], ctx=RunContext(executor=pool))
    return {"submissions": len(result.submissions), "mean score": result.summary()["mean_score"]}


def class_every_format():
    """``robocheck grade FOLDER -j 2 -f csv,json,html,pdf,gradescope`` in a fresh process."""
    import shutil
    import subprocess
    import sys
    import tempfile
    from pathlib import Path

    out = Path(tempfile.mkdtemp(prefix="robocheck-bench-grades-"))
    try:
        exe = Path(sys.executable).with_name("robocheck")
        done = subprocess.run([str(exe), "grade", _class_folder(), "-o", str(out), "-j", "2", "-q",
                               "-f", "csv,json,html,pdf,gradescope"], capture_output=True, text=True)
        if done.returncode not in (0, 1):  # 1: a submission below --min-score or unreadable
            raise AssertionError(done.stderr[-500:])
        pages = len(list((out / "students").glob("*")))
        return {"student files": pages}
    finally:
        shutil.rmtree(out, ignore_errors=True)


BENCHMARKS = [
    ("grading: sandbox worker start (sympy and the parser imported)", None, start),
    ("grading: 200 sandboxed calls of a trivial function", None, round_trips),
    ("grading: 200 hostile answers judged unreadable in the sandbox", 200 * 1.0, hostile),
    ("grading: a 10 s sleep stopped at 0.5 s, then a fresh worker", 0.5 + 2.0, timeout),
    ("grading: 200 generated submissions, 1 job", None, class_1_job),
    ("grading: 200 generated submissions, 2 jobs", 60.0, class_2_jobs),
    ("grading: 200 submissions, every format (robocheck grade -j 2)", 60.0, class_every_format),
]
