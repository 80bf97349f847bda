"""Progress on stderr: a live line on a terminal, plain lines with --verbose.

Decide what to say first, then how: on a terminal the line is redrawn in
place (and shows a bar when the total is known); in a pipe or CI log nothing
is printed unless --verbose, so logs stay clean.

When the total is known the line also carries the rate and the time left,
computed from the updates themselves (no analysis measures anything)::

    threshold-roc: mild-0016 .. mild-0031 [######..............] 96/304 runs, 19.1 runs/s, ~11 s left

>>> clock = iter([0.0, 0.0, 2.0, 4.0]).__next__
>>> p = Progress(enabled=False, clock=clock)
>>> p.start("demo")
>>> p.line("chunk", 10, 100), p.line("chunk", 30, 100, unit="runs")
('demo: chunk [##..................] 10/100, 5/s, ~18 s left', 'demo: chunk [######..............] 30/100 runs, 10 runs/s, ~7 s left')
"""

from __future__ import annotations

import sys
import time


class Progress:
    """Receives ``update(message, done, total)`` calls from analyses."""

    def __init__(self, enabled: bool = True, verbose: bool = False, stream=None, clock=None):
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = enabled
        self.verbose = verbose
        self.live = enabled and hasattr(self.stream, "isatty") and self.stream.isatty()
        self.clock = clock or time.monotonic
        self.name = ""
        self.t0 = self.clock()
        self._base = None  # (total, time, done) of the first update towards this total

    def start(self, name: str) -> None:
        self.name, self.t0, self._base = name, self.clock(), None
        self._say(f"{name} ...")

    def update(self, message: str, done: int | None = None, total: int | None = None,
               unit: str = "") -> None:
        self._say(self.line(message, done, total, unit))

    def line(self, message: str, done: int | None = None, total: int | None = None,
             unit: str = "") -> str:
        """The text of one update: message, bar, count, rate and time left."""
        text = f"{self.name}: {message}"
        if done is None or not total:
            return text
        width = 20
        filled = int(width * min(done, total) / total)
        text += f" [{'#' * filled}{'.' * (width - filled)}] {done}/{total}" + (f" {unit}" if unit else "")
        rate = self.rate(done, total)
        if rate is not None and rate > 0:
            text += f", {rate:.3g}{' ' + unit if unit else ''}/s"
            if done < total:
                text += f", ~{_duration((total - done) / rate)} left"
        return text

    def rate(self, done: int, total: int) -> float | None:
        """Units per second since the first update towards ``total`` (a caller that
        reports the work found done before it starts, e.g. in a cache, keeps it out of
        the rate); until a second update, since :meth:`start`."""
        now = self.clock()
        if self._base is None or self._base[0] != total:
            self._base = (total, now, done)
            elapsed = now - self.t0
            return done / elapsed if elapsed > 0 else None
        _, t_base, d_base = self._base
        if now > t_base and done > d_base:
            return (done - d_base) / (now - t_base)
        return None

    def done(self, name: str, status: str) -> None:
        elapsed = self.clock() - self.t0
        if self.live:
            self.stream.write("\r\033[K")
            self.stream.flush()
        if self.verbose:
            self.stream.write(f"{name}: {status} in {elapsed:.1f} s\n")
            self.stream.flush()

    def _say(self, text: str) -> None:
        if not self.enabled:
            return
        elapsed = self.clock() - self.t0
        if self.live:
            self.stream.write(f"\r\033[K{text} ({elapsed:.0f} s)")
            self.stream.flush()
        elif self.verbose:
            self.stream.write(text + "\n")
            self.stream.flush()


def _duration(seconds: float) -> str:
    """``42 s``, ``3 min 5 s``, ``2 h 10 min``.

    >>> _duration(41.6), _duration(185), _duration(7800)
    ('42 s', '3 min 5 s', '2 h 10 min')
    """
    s = int(round(seconds))
    if s < 60:
        return f"{s} s"
    if s < 3600:
        return f"{s // 60} min {s % 60} s"
    return f"{s // 3600} h {s % 3600 // 60} min"
