"""Progress lines for long jobs, on stderr so stdout stays machine-readable."""

from __future__ import annotations

import sys
import time
from typing import TextIO


class Progress:
    """Reports ``label: done/total`` at most every ``interval`` seconds (and at the end)."""

    def __init__(
        self, label: str, total: int, *, stream: TextIO | None = None, interval: float = 1.0, enabled: bool = True
    ) -> None:
        self.label, self.total, self.interval, self.enabled = label, max(int(total), 1), interval, enabled
        self.stream = stream if stream is not None else sys.stderr
        self._last = 0.0
        self._start = time.monotonic()

    def update(self, done: int, note: str = '') -> None:
        """Say how far the job is, if enough time has passed since the last line."""
        now = time.monotonic()
        if not self.enabled or (now - self._last < self.interval and done < self.total):
            return
        self._last = now
        pct = 100.0 * min(done, self.total) / self.total
        extra = f' {note}' if note else ''
        self.stream.write(f'{self.label}: {pct:5.1f}% ({now - self._start:.1f} s){extra}\n')
        self.stream.flush()

    def stage(self, text: str) -> None:
        """Say which stage a job has reached."""
        if self.enabled:
            self.stream.write(f'{self.label}: {text} ({time.monotonic() - self._start:.1f} s)\n')
            self.stream.flush()
