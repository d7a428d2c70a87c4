# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""The terminal feedback of a run: a progress bar (done, rate, ETA) and the summary."""

import sys
import time
from dataclasses import dataclass, field

BAR_WIDTH = 30


def _duration(seconds: float) -> str:
    if seconds < 60:
        return f"{seconds:.1f} s"
    minutes, seconds = divmod(int(seconds), 60)
    hours, minutes = divmod(minutes, 60)
    return f"{hours}:{minutes:02d}:{seconds:02d}" if hours else f"{minutes}:{seconds:02d}"


class ProgressBar:
    """``frames 12/48 [#######.......] 3.1 frames/s, ETA 11.6 s`` on ``stream``.

    On a terminal the line is redrawn in place; elsewhere (a log file) a line is written
    at every tenth of the work, so logs stay short."""

    def __init__(self, total: int, unit: str, stream=None):
        self.total, self.unit = max(0, int(total)), unit
        self.stream = sys.stderr if stream is None else stream
        self.done = 0
        self.started = time.perf_counter()
        self._tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self._last_tenth = -1

    def line(self) -> str:
        elapsed = time.perf_counter() - self.started
        fraction = self.done / self.total if self.total else 1.0
        filled = round(BAR_WIDTH * fraction)
        rate = self.done / elapsed if elapsed > 0 else 0.0
        eta = (self.total - self.done) / rate if rate > 0 else float("nan")
        eta_text = _duration(eta) if eta == eta else "?"
        return (
            f"{self.unit} {self.done:,}/{self.total:,} [{'#' * filled}{'.' * (BAR_WIDTH - filled)}]"
            f" {rate:,.1f} {self.unit}/s, ETA {eta_text}"
        )

    def advance(self, count: int) -> None:
        self.done += int(count)
        tenth = (10 * self.done) // self.total if self.total else 10
        if self._tty:
            self.stream.write("\r" + self.line())
        elif tenth != self._last_tenth:
            self.stream.write(self.line() + "\n")
        self._last_tenth = tenth
        self.stream.flush()

    def close(self) -> None:
        if self._tty:
            self.stream.write("\n")
            self.stream.flush()


@dataclass
class Summary:
    """What a run did: ``count`` units (frames or rays) in ``seconds`` from the first task
    submitted to the last written, ``total_seconds`` with the start (cluster, checks),
    over ``workers``."""

    unit: str
    count: int = 0
    skipped: int = 0
    seconds: float = 0.0
    total_seconds: float = 0.0
    retried: int = 0
    hits: int = 0
    workers: set = field(default_factory=set)
    backend: str = ""

    def text(self) -> str:
        per = f"{self.seconds / self.count:.3f} s per {self.unit.rstrip('s')}" if self.count else ""
        parts = [
            f"{self.count:,} {self.unit} in {_duration(self.seconds)}"
            f" ({_duration(self.total_seconds)} with the start)"
        ]
        if per and self.unit == "frames":
            parts.append(per)
        elif self.count and self.seconds > 0:
            parts.append(f"{self.count / self.seconds:,.0f} {self.unit}/s")
        if self.unit == "rays":
            parts.append(f"{self.hits:,} hit")
        if self.skipped:
            parts.append(f"{self.skipped:,} already done")
        parts.append(f"{self.retried} retried after a lost worker")
        parts.append(f"{len(self.workers)} worker{'s' if len(self.workers) != 1 else ''}")
        if self.backend:
            parts.append(f"{self.backend} backend")
        return "; ".join(parts)
