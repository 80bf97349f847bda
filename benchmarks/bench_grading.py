"""Speed of the grading foundations: ``make bench`` (or ``.venv/bin/python benchmarks/run.py grading``).

- a sandbox worker's start (Python + sympy + the parser imported once);
- 200 sandboxed calls of a trivial function (the pipe round trip per call);
- 200 hostile condition answers judged ``unreadable`` through the sandbox (``9**9**9``,
  ``__import__('os')``, deep nesting ...): the issue's target is under 1 s each;
- a timeout: a 10 s sleep stopped at 0.5 s, and the fresh worker after it;
- 200 generated submissions (answers drawn from the four examples, each text
  written in one of a few equivalent ways, so not every comparison is cached)
  graded with 1 job and with 2 (a process pool handed in through ``RunContext``,
  as the CLI does): the issue's target is under 60 s with 2 jobs.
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

        sources = [yaml.safe_load(p.read_text())["answers"]
                   for p in sorted(builtin_path("submissions").glob("*.yaml"))]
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


BENCHMARKS = [
    ("grading: sandbox worker start (sympy and the parser imported)", None, start),
    ("grading: 200 sandboxed calls of a trivial function", None, round_trips),
    ("grading: 200 hostile answers judged unreadable in the sandbox", 200 * 1.0, hostile),
    ("grading: a 10 s sleep stopped at 0.5 s, then a fresh worker", 0.5 + 2.0, timeout),
    ("grading: 200 generated submissions, 1 job", None, class_1_job),
    ("grading: 200 generated submissions, 2 jobs", 60.0, class_2_jobs),
]
