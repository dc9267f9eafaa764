"""A one-line progress display on stderr for long batches of simulations.

Shown only when the stream is a terminal (a log file or a pipe gets nothing), redrawn in place
with a carriage return at most every ``min_interval_s`` and ended with a newline by
:meth:`ProgressLine.close`. :func:`lfbullet.system.parallel.evaluate` and the tuner draw their lines
with it, so every study reports runs done / total, elapsed time and ETA the same way.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from typing import TextIO


def clock(seconds: float) -> str:
    """``m:ss`` (or ``h:mm:ss``) for a duration in seconds; ``?`` when unknown."""
    if not seconds >= 0.0 or seconds == float("inf"):
        return "?"
    s = int(round(seconds))
    h, rest = divmod(s, 3600)
    m, s = divmod(rest, 60)
    return f"{h}:{m:02d}:{s:02d}" if h else f"{m}:{s:02d}"


def eta_s(done: float, total: float, elapsed_s: float) -> float:
    """Remaining time at the mean rate so far (inf before the first unit of work is done)."""
    if done <= 0:
        return float("inf")
    return elapsed_s * (total - done) / done


class ProgressLine:
    """A status line redrawn in place on ``stream`` (stderr), silent unless it is a terminal."""

    def __init__(
        self, stream: TextIO | None = None, min_interval_s: float = 0.5, enabled: bool | None = None
    ) -> None:
        self.stream = stream if stream is not None else sys.stderr
        isatty = getattr(self.stream, "isatty", None)
        self.enabled = bool(isatty and isatty()) if enabled is None else enabled
        self.min_interval_s = min_interval_s
        self.start = time.perf_counter()
        self._last_draw = -float("inf")
        self._width = 0

    def elapsed_s(self) -> float:
        return time.perf_counter() - self.start

    def show(self, text: str, force: bool = False) -> None:
        """Redraw the line with ``text`` (skipped if the last draw is too recent, unless forced)."""
        if not self.enabled:
            return
        now = time.perf_counter()
        if not force and now - self._last_draw < self.min_interval_s:
            return
        self._last_draw = now
        pad = " " * max(0, self._width - len(text))
        self.stream.write("\r" + text + pad)
        self.stream.flush()
        self._width = len(text)

    def close(self) -> None:
        """End the line (newline) if anything was drawn."""
        if self.enabled and self._width:
            self.stream.write("\n")
            self.stream.flush()
            self._width = 0


class RunCounter:
    """``label: 12/40 runs, 0:35 elapsed, ETA 1:10`` for a batch of ``total`` runs, or, when
    ``label`` is a callable, ``label(done, total)`` after each run (a caller that draws its own
    line, such as the tuner's)."""

    def __init__(
        self,
        label: str | Callable[[int, int], None] | None,
        total: int,
        stream: TextIO | None = None,
    ) -> None:
        self.label, self.total, self.done = label, total, 0
        self.line = ProgressLine(stream, enabled=None if isinstance(label, str) else False)

    def advance(self, k: int = 1) -> None:
        self.done += k
        if callable(self.label):
            self.label(self.done, self.total)
            return
        elapsed = self.line.elapsed_s()
        self.line.show(
            f"{self.label}: {self.done}/{self.total} runs, {clock(elapsed)} elapsed, "
            f"ETA {clock(eta_s(self.done, self.total, elapsed))}",
            force=self.done == self.total,
        )

    def close(self) -> None:
        self.line.close()
