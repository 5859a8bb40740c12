"""A progress line for long runs: physical time, current value, elapsed and time left."""
from __future__ import annotations

import sys
import time


def _hms(seconds: float) -> str:
    seconds = int(max(seconds, 0))
    return f"{seconds // 3600:d}:{seconds // 60 % 60:02d}:{seconds % 60:02d}"


class Progress:
    def __init__(self, total: float, label: str, stream=None, every: float = 10.0,
                 quiet: bool = False):
        self.quiet = quiet
        self.total = total
        self.label = label
        self.stream = stream or sys.stderr
        self.tty = hasattr(self.stream, "isatty") and self.stream.isatty()
        self.every = every  # seconds between lines when not on a terminal
        self.start = time.monotonic()
        self._last = -1e9

    def update(self, t: float, info: str = "", force: bool = False) -> None:
        now = time.monotonic()
        if self.quiet or not (self.tty or force or now - self._last >= self.every):
            return
        self._last = now
        elapsed = now - self.start
        frac = min(t / self.total, 1.0) if self.total > 0 else 1.0
        left = elapsed * (1.0 - frac) / frac if frac > 0 else float("nan")
        line = (f"{self.label}: t = {t:7.3f} / {self.total:.3f} s  {info}  "
                f"elapsed {_hms(elapsed)}  left {_hms(left) if left == left else '?'}")
        if self.tty:
            self.stream.write("\r" + line + "\x1b[K")
        else:
            self.stream.write(line + "\n")
        self.stream.flush()

    def done(self, message: str) -> None:
        if self.quiet:
            return
        if self.tty:
            self.stream.write("\n")
        self.stream.write(f"{self.label}: {message} ({_hms(time.monotonic() - self.start)})\n")
        self.stream.flush()
