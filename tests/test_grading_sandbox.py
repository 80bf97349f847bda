"""The sandbox: a hard wall-clock limit in a worker process; nothing escapes into the caller."""

import concurrent.futures
import multiprocessing
import os
import signal
import time

import pytest

from robocheck.analyses.grading.parse import parse_expression
from robocheck.analyses.grading.sandbox import Sandbox, judge_in_sandbox
from robocheck.analyses.grading.verdict import NOT_JUDGED, AnswerJudgement, Verdict, exception_names


def sleeper(seconds):
    time.sleep(seconds)
    return "woke"


def crash(code):
    os._exit(code)


def kill_self():
    os.kill(os.getpid(), signal.SIGKILL)


def boom():
    raise ZeroDivisionError("by design")


def parse_judge(key, answer, max_score=1.0):
    parse_expression(answer)
    return AnswerJudgement(key, Verdict.CORRECT, max_score, max_score, "test")


def sleep_judge(key, answer, max_score=1.0):
    time.sleep(answer)
    return AnswerJudgement(key, Verdict.CORRECT, max_score, max_score, "test")


@pytest.fixture(scope="module")
def box():
    with Sandbox(timeout=5.0) as sandbox:
        yield sandbox


def test_results_come_back(box):
    out = box.call(divmod, 17, 5)
    assert out.ok and out.value == (3, 2)
    assert box.call(parse_expression, "m2*q2^2").value == parse_expression("m2*q2**2")


def test_a_ten_second_sleep_is_stopped_at_the_limit(box):
    start = time.perf_counter()
    out = box.call(sleeper, 10, timeout=1.0)
    elapsed = time.perf_counter() - start
    assert out.status == "timeout" and "1 s" in out.message
    assert elapsed < 1.0 + 2.0
    # and the next call works, in a fresh worker
    assert box.call(sleeper, 0).value == "woke"


def test_a_crashing_worker_does_not_kill_the_caller(box):
    out = box.call(crash, 7)
    assert out.status == "crashed" and "exit status 7" in out.message
    out = box.call(kill_self)
    assert out.status == "crashed" and "signal 9" in out.message
    assert box.call(divmod, 1, 1).value == (1, 0)


def test_an_exception_comes_back_as_an_error(box):
    out = box.call(boom)
    assert out.status == "error" and out.error_type == "builtins.ZeroDivisionError"
    assert out.message == "by design"


def test_the_worker_is_reused(box):
    starts = box.starts
    for _ in range(20):
        box.call(divmod, 1, 1)
    assert box.starts == starts


def test_cost_per_call_is_small(box):
    box.call(divmod, 1, 1)
    start = time.perf_counter()
    for _ in range(100):
        box.call(parse_judge, "M", "__import__('os')")
    per_call = (time.perf_counter() - start) / 100
    assert per_call < 0.05, f"{per_call * 1e3:.2f} ms per sandboxed call"


def test_judge_in_sandbox_maps_outcomes_to_verdicts(box):
    ok = judge_in_sandbox(parse_judge, "M", "m2", sandbox=box, max_score=2.0)
    assert ok.verdict is Verdict.CORRECT and ok.score == 2.0
    invalid = judge_in_sandbox(parse_judge, "M", "9**9**9", sandbox=box)
    assert invalid.verdict is Verdict.UNREADABLE and "exponent" in invalid.evidence["reason"]
    slow = judge_in_sandbox(sleep_judge, "M", 10, sandbox=box, timeout=0.5)
    assert slow.verdict is Verdict.UNDECIDED and "within 0.5 s" in slow.feedback
    crashed = judge_in_sandbox(crash_judge, "M", 3, sandbox=box)
    assert crashed.verdict is Verdict.UNDECIDED and "stopped" in crashed.evidence["detail"]
    failed = judge_in_sandbox(failing_judge, "M", "x", sandbox=box)
    assert failed.verdict is Verdict.UNDECIDED and failed.evidence["detail"] == "KeyError: 'x'"


@pytest.mark.parametrize("judge, answer", [
    ("failing_judge", "x"), ("attribute_judge", "x"), ("crash_judge", 3), ("none_judge", "x"),
    ("recursing_judge", "x"), ("memory_judge", "x")])
def test_a_failure_of_the_tool_is_undecided_with_no_exception_name_for_the_student(box, judge, answer):
    """The issue's leak: 'judging failed: AttributeError: ...' reached the student. The student
    reads a neutral sentence; the teacher gets the detail."""
    j = judge_in_sandbox(globals()[judge], "tau_B", answer, sandbox=box, max_score=3.0)
    assert j.verdict is Verdict.UNDECIDED and j.score == 0.0 and j.needs_review
    assert j.feedback == NOT_JUDGED and exception_names(j.feedback) == []
    assert j.evidence["detail"] and exception_names(j.evidence["reason"]) == []
    if judge == "attribute_judge":
        assert j.evidence["detail"] == "AttributeError: 'Latex' object has no attribute 'left'"


def test_a_parse_refusal_is_unreadable_with_the_parsers_reason(box):
    j = judge_in_sandbox(parse_judge, "M", "q1 +* q2", sandbox=box)
    assert j.verdict is Verdict.UNREADABLE and "could not be read" in j.feedback
    assert exception_names(j.feedback) == []


def test_a_worker_that_cannot_start_is_undecided_not_a_crash_of_the_batch():
    with Sandbox(timeout=1.0, preload=("robocheck.no_such_module",), startup_timeout=30) as broken:
        j = judge_in_sandbox(parse_judge, "M", "m2", sandbox=broken)
    assert j.verdict is Verdict.UNDECIDED and j.feedback == NOT_JUDGED
    assert "did not start" in j.evidence["detail"]


class Latex:
    pass


def attribute_judge(key, answer, max_score=1.0):
    return Latex().left  # the crash: 'Latex' object has no attribute 'left'


def none_judge(key, answer, max_score=1.0):
    return None


def recursing_judge(key, answer, max_score=1.0):
    return recursing_judge(key, answer, max_score)


def memory_judge(key, answer, max_score=1.0):
    raise MemoryError("out of memory")


def crash_judge(key, answer, max_score=1.0):
    os._exit(answer)


def failing_judge(key, answer, max_score=1.0):
    raise KeyError(answer)


def _judge_in_a_pool_worker(seconds):
    # a fresh sandbox in a (daemonic) pool worker: multiprocessing could not start a child here
    daemon = multiprocessing.current_process().daemon
    # preload this module: unpickling the first call would import it (and sympy) inside the limit
    with Sandbox(timeout=1.0, preload=(__name__,)) as box:
        fast = box.call(divmod, 9, 4)
        slow = box.call(sleeper, seconds)
    return daemon, fast.value, slow.status


def test_it_works_inside_a_daemonic_multiprocessing_pool():
    with multiprocessing.get_context("spawn").Pool(1) as pool:
        daemon, fast, slow = pool.apply(_judge_in_a_pool_worker, (10,))
    assert daemon and fast == (2, 1) and slow == "timeout"


def test_it_works_inside_a_process_pool_executor():
    ctx = multiprocessing.get_context("spawn")
    with concurrent.futures.ProcessPoolExecutor(2, mp_context=ctx) as pool:
        results = list(pool.map(_judge_in_a_pool_worker, [0, 10]))
    assert [r[1:] for r in results] == [((2, 1), "ok"), ((2, 1), "timeout")]
