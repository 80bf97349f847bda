"""A hard time limit for judging one answer: a worker process that is killed on timeout.

A hanging sympy simplification cannot be interrupted from a thread, so
:class:`Sandbox` runs each call in a separate worker *process* and waits
for its reply at most ``timeout`` seconds; past that the worker (and its
process group) is killed with SIGKILL and the call gives a ``timeout``
:class:`Outcome`.  A worker that dies (segfault, out of memory, ``os._exit``)
gives ``crashed``; an exception in the judged function gives ``error`` with
its type and message.  The caller is never affected; the next call starts a
fresh worker.

The worker is reused across calls (one start, about the import time of
sympy, then only a pipe round trip per call: see the measures in the
closing report of issue 9 and ``benchmarks``), and it may be limited in
memory (``RLIMIT_AS``).

**Inside a process pool.**  The worker is started with :mod:`subprocess`
(``python -m robocheck.analyses.grading.sandbox``), not
:mod:`multiprocessing`, and talks over two pipes with
:class:`multiprocessing.connection.Connection`.  So it starts from inside
a daemonic process -- a ``multiprocessing.Pool`` worker, a
``ProcessPoolExecutor`` worker handed in by the CLI, a Dask worker -- where
``multiprocessing`` refuses to create children.  Each process that judges
uses its own sandbox: :func:`shared_sandbox` gives one per process and thread (made on
first use, closed at exit), so a pool of N judging processes runs N sandbox
workers, one per pool worker, with no sharing across processes.

The judged function and its arguments are pickled, so the function must be
importable by its module name in the worker; the worker's ``sys.path``
starts with the caller's.

>>> with Sandbox(timeout=5.0, preload=()) as box:
...     box.call(divmod, 7, 2).value
(3, 1)
>>> judge_in_sandbox(_sleep_judge, "M", 5.0, timeout=0.5, sandbox=None).verdict.value
'undecided'
"""

from __future__ import annotations

import atexit
import os
import signal
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import dataclass
from multiprocessing.connection import Connection
from typing import Any, Callable

from robocheck.analyses.grading.verdict import AnswerJudgement

#: default hard limit per judged answer, in seconds
DEFAULT_TIMEOUT = 10.0
#: default address-space limit of the worker, in MiB (None: no limit)
DEFAULT_MEMORY_MB = 4096


class SandboxError(RuntimeError):
    """The worker process could not be started."""


@dataclass(frozen=True)
class Outcome:
    """What one sandboxed call gave.

    ``status`` is ``"ok"`` (``value`` holds the result), ``"error"`` (the
    function raised: ``error_type`` is its qualified name, ``message`` its
    text, ``error_classes`` the qualified names of its classes), ``"timeout"``
    or ``"crashed"`` (``message`` says how);
    ``elapsed`` is the wall-clock time of the call in seconds.
    """

    status: str
    value: Any = None
    error_type: str = ""
    message: str = ""
    elapsed: float = 0.0
    #: the qualified names of the error's classes, itself first (its MRO)
    error_classes: tuple = ()

    @property
    def ok(self) -> bool:
        return self.status == "ok"


class Sandbox:
    """One reusable worker process with a hard wall-clock limit per call.

    Parameters
    ----------
    timeout : float
        Default limit of :meth:`call`, seconds.
    startup_timeout : float
        Limit on starting the worker (importing ``preload``), seconds.
    preload : tuple of str
        Modules the worker imports before its first call, so their import
        time does not count against a call's limit.  Include the module of
        the judge: unpickling the first call imports it otherwise, inside
        the limit.
    memory_mb : int or None
        Address-space limit of the worker (``RLIMIT_AS``), MiB.

    Not thread-safe across threads of one process beyond a lock per call:
    calls are serialised.
    """

    def __init__(self, timeout: float = DEFAULT_TIMEOUT, startup_timeout: float = 120.0,
                 preload: tuple[str, ...] = ("sympy", "robocheck.analyses.grading.parse"),
                 memory_mb: int | None = DEFAULT_MEMORY_MB):
        self.timeout = timeout
        self.startup_timeout = startup_timeout
        self.preload = tuple(preload)
        self.memory_mb = memory_mb
        self._proc: subprocess.Popen | None = None
        self._send: Connection | None = None
        self._recv: Connection | None = None
        self._stderr = None
        self._lock = threading.Lock()
        #: workers started so far (a timeout or a crash costs one start)
        self.starts = 0

    def __enter__(self) -> "Sandbox":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def call(self, func: Callable, *args, timeout: float | None = None, **kwargs) -> Outcome:
        """Run ``func(*args, **kwargs)`` in the worker, at most ``timeout`` seconds."""
        limit = self.timeout if timeout is None else timeout
        with self._lock:
            if self._proc is None or self._proc.poll() is not None:
                self._start()
            start = time.perf_counter()
            try:
                self._send.send((func, args, kwargs))
            except (OSError, EOFError, ValueError):
                return self._crashed(start)
            except Exception as exc:  # the call cannot be pickled: the caller's mistake
                return Outcome("error", None, type(exc).__name__, f"cannot send the call: {exc}")
            try:
                ready = self._recv.poll(limit)
            except (OSError, EOFError):
                return self._crashed(start)
            if not ready:
                self._stop()
                return Outcome("timeout", message=f"no result within {limit:g} s",
                               elapsed=time.perf_counter() - start)
            try:
                reply = self._recv.recv()
            except (OSError, EOFError):
                return self._crashed(start)
            elapsed = time.perf_counter() - start
            if reply[0] == "ok":
                return Outcome("ok", reply[1], elapsed=elapsed)
            return Outcome("error", None, reply[1], reply[2], elapsed,
                           tuple(reply[3]) if len(reply) > 3 else (reply[1],))

    def close(self) -> None:
        """Stop the worker (a later :meth:`call` starts a new one)."""
        with self._lock:
            if self._proc is not None and self._proc.poll() is None:
                try:
                    self._send.send(None)
                    self._proc.wait(timeout=2)
                except (OSError, ValueError, subprocess.TimeoutExpired):
                    pass
            self._stop()

    # -- the worker's life ------------------------------------------------

    def _start(self) -> None:
        self._stop()
        to_child_r, to_child_w = os.pipe()
        from_child_r, from_child_w = os.pipe()
        env = {**os.environ, "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1",
               "MKL_NUM_THREADS": "1"}
        self._stderr = tempfile.TemporaryFile()
        try:
            self._proc = subprocess.Popen(
                [sys.executable, "-m", "robocheck.analyses.grading.sandbox",
                 str(to_child_r), str(from_child_w)],
                pass_fds=(to_child_r, from_child_w), stdin=subprocess.DEVNULL,
                stdout=subprocess.DEVNULL, stderr=self._stderr, env=env,
                start_new_session=True)
        finally:
            os.close(to_child_r)
            os.close(from_child_w)
        self.starts += 1
        self._send = Connection(to_child_w, readable=False)
        self._recv = Connection(from_child_r, writable=False)
        hello = {"sys_path": list(sys.path), "preload": self.preload, "memory_mb": self.memory_mb}
        try:
            self._send.send(hello)
            ready = self._recv.poll(self.startup_timeout) and self._recv.recv() == "ready"
        except (OSError, EOFError):
            ready = False
        if not ready:
            detail = self._last_stderr_line()
            self._stop()
            raise SandboxError(f"the judging worker did not start{': ' + detail if detail else ''}")

    def _crashed(self, start: float) -> Outcome:
        code = self._proc.wait(timeout=5) if self._proc is not None else None
        detail = self._last_stderr_line()
        how = f"signal {-code}" if code is not None and code < 0 else f"exit status {code}"
        self._stop()
        message = f"the judging process stopped ({how}{'; ' + detail if detail else ''})"
        return Outcome("crashed", message=message, elapsed=time.perf_counter() - start)

    def _last_stderr_line(self) -> str:
        if self._stderr is None:
            return ""
        try:
            self._stderr.seek(0, os.SEEK_END)
            size = self._stderr.tell()
            self._stderr.seek(max(0, size - 400))
            lines = self._stderr.read().decode("utf-8", "replace").strip().splitlines()
            return lines[-1][:200] if lines else ""
        except (OSError, ValueError):
            return ""

    def _stop(self) -> None:
        """Kill the worker and its process group; close the pipes."""
        if self._proc is not None:
            if self._proc.poll() is None:
                try:
                    os.killpg(self._proc.pid, signal.SIGKILL)
                except (ProcessLookupError, PermissionError):
                    self._proc.kill()
            self._proc.wait()
        for handle in (self._send, self._recv, self._stderr):
            if handle is not None:
                try:
                    handle.close()
                except OSError:
                    pass
        self._proc = self._send = self._recv = self._stderr = None


_SHARED: dict[tuple[int, int, str], Sandbox] = {}
_SHARED_LOCK = threading.Lock()


def shared_sandbox() -> Sandbox:
    """This thread's sandbox, made on first use and closed at exit.

    One per (process, thread): a Dask worker runs tasks on several threads, and two
    calls must never share one pipe.  A forked child gets its own (the parent's entries
    are not its workers).  And one per exam pack in use: the sandbox's worker reads the
    pack when it starts, so a command with another ``--exam`` in the same process (a
    test, a notebook) gets a new one, and the old one is closed."""
    from robocheck.analyses.exams import EXAM_ENV

    pid, thread = os.getpid(), threading.get_ident()
    key = (pid, thread, os.environ.get(EXAM_ENV) or "")
    with _SHARED_LOCK:
        if key not in _SHARED:
            for k in [k for k in _SHARED if k[0] != pid]:
                del _SHARED[k]
            for k in [k for k in _SHARED if k[:2] == (pid, thread)]:
                _SHARED.pop(k).close()
            _SHARED[key] = Sandbox()
            atexit.register(_SHARED[key].close)
        return _SHARED[key]


def judge_in_sandbox(judge: Callable[..., AnswerJudgement], key: str, answer: Any, *,
                     sandbox: Sandbox | None = None, timeout: float = DEFAULT_TIMEOUT,
                     max_score: float = 1.0, **kwargs) -> AnswerJudgement:
    """``judge(key, answer, max_score=..., **kwargs)`` in a sandbox, as an :class:`AnswerJudgement`.

    A :class:`~robocheck.analyses.grading.parse.ParseError` raised by the judge
    gives ``unreadable`` with the parser's reason (meant for the student); a
    timeout gives ``undecided`` saying so.  Anything else -- another exception
    of the judge, a worker that stopped, a judge that returned no judgement, a
    worker that could not start -- is a failure of the tool, not of the answer:
    :meth:`AnswerJudgement.failed <robocheck.analyses.grading.verdict.AnswerJudgement.failed>`,
    a neutral sentence for the student and the exception in ``evidence["detail"]``
    for the teacher.  ``sandbox=None`` uses :func:`shared_sandbox`.

    >>> j = judge_in_sandbox(_failing_judge, "M", "x", sandbox=None)
    >>> j.verdict.value, j.feedback, j.evidence["detail"]
    ('undecided', "could not be judged automatically; listed for the teacher's review", "KeyError: 'x'")
    """
    box = sandbox if sandbox is not None else shared_sandbox()
    try:
        outcome = box.call(judge, key, answer, timeout=timeout, max_score=max_score, **kwargs)
    except SandboxError as exc:
        return AnswerJudgement.failed(key, str(exc), max_score)
    if outcome.ok:
        if isinstance(outcome.value, AnswerJudgement):
            return outcome.value
        return AnswerJudgement.failed(key, f"the judge returned {type(outcome.value).__name__}, "
                                      "not a judgement", max_score)
    if outcome.status == "error" and any(c.endswith("grading.parse.ParseError") for c in outcome.error_classes):
        return AnswerJudgement.unreadable(key, outcome.message, max_score)
    if outcome.status == "timeout":
        return AnswerJudgement.undecided(key, outcome.message, max_score)
    detail = (outcome.message if outcome.status != "error"
              else f"{outcome.error_type.rsplit('.', 1)[-1]}: {outcome.message}")
    return AnswerJudgement.failed(key, detail, max_score)


def _failing_judge(key: str, answer: Any, max_score: float = 1.0) -> AnswerJudgement:
    """A judge that fails inside (for the examples and tests)."""
    raise KeyError(answer)


def _sleep_judge(key: str, answer: float, max_score: float = 1.0) -> AnswerJudgement:
    """A judge that sleeps ``answer`` seconds (for the examples and tests)."""
    time.sleep(answer)
    return AnswerJudgement.undecided(key, "slept", max_score)


# ---------------------------------------------------------------------------
# the worker


def _worker(fd_in: int, fd_out: int) -> None:
    """The worker loop: receive ``(func, args, kwargs)``, reply ``("ok", value)`` or ``("error", type, text)``."""
    import importlib

    receive, reply = Connection(fd_in, writable=False), Connection(fd_out, readable=False)
    hello = receive.recv()
    sys.path[:0] = [p for p in hello["sys_path"] if p not in sys.path]
    if hello["memory_mb"]:
        import resource

        limit = hello["memory_mb"] * 2**20
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    for module in hello["preload"]:
        importlib.import_module(module)
    reply.send("ready")
    while True:
        try:
            message = receive.recv()
        except EOFError:
            return
        except Exception as exc:  # the call could not be unpickled here (function not importable)
            reply.send(("error", type(exc).__name__, f"cannot load the call: {exc}"))
            continue
        if message is None:
            return
        func, args, kwargs = message
        try:
            answer = ("ok", func(*args, **kwargs))
        except Exception as exc:
            names = [f"{k.__module__}.{k.__qualname__}" for k in type(exc).__mro__]
            answer = ("error", names[0], str(exc)[:500], names)
        try:
            reply.send(answer)
        except Exception as exc:  # an unpicklable result
            reply.send(("error", type(exc).__name__, f"cannot return the result: {exc}"))


if __name__ == "__main__":
    _worker(int(sys.argv[1]), int(sys.argv[2]))
