"""Progress on stderr: a live line on a terminal, plain lines with --verbose.

Decide what to say first, then how: on a terminal the line is redrawn in
place (and shows a bar when the total is known); in a pipe or CI log nothing
is printed unless --verbose, so logs stay clean.
"""

from __future__ import annotations

import sys
import time


class Progress:
    """Receives ``update(message, done, total)`` calls from analyses."""

    def __init__(self, enabled: bool = True, verbose: bool = False, stream=None):
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = enabled
        self.verbose = verbose
        self.live = enabled and hasattr(self.stream, "isatty") and self.stream.isatty()
        self.name = ""
        self.t0 = time.monotonic()

    def start(self, name: str) -> None:
        self.name, self.t0 = name, time.monotonic()
        self._say(f"{name} ...")

    def update(self, message: str, done: int | None = None, total: int | None = None) -> None:
        text = f"{self.name}: {message}"
        if done is not None and total:
            width = 20
            filled = int(width * done / total)
            text += f" [{'#' * filled}{'.' * (width - filled)}] {done}/{total}"
        self._say(text)

    def done(self, name: str, status: str) -> None:
        elapsed = time.monotonic() - self.t0
        if self.live:
            self.stream.write("\r\033[K")
            self.stream.flush()
        if self.verbose:
            self.stream.write(f"{name}: {status} in {elapsed:.1f} s\n")
            self.stream.flush()

    def _say(self, text: str) -> None:
        if not self.enabled:
            return
        elapsed = time.monotonic() - self.t0
        if self.live:
            self.stream.write(f"\r\033[K{text} ({elapsed:.0f} s)")
            self.stream.flush()
        elif self.verbose:
            self.stream.write(text + "\n")
            self.stream.flush()
