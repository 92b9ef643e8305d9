"""Progress for long jobs: lines, warnings and counted tasks, to a terminal, a pipe or a log.

Core code takes a plain ``say(text)`` callable; when it is a :class:`Reporter`, counted work
(:func:`task`) also shows as a tqdm bar on a terminal, or as a plain line every few seconds
when piped or logged. Warnings are never silenced: ``quiet`` hides progress only.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any, TextIO

Say = Callable[[str], None]
PLAIN_EVERY_S = 5.0  # seconds between the plain progress lines of one task


class Reporter:
    """Progress lines, warnings and counted tasks for one command or node.

    ``line`` and ``warning`` print (or log) one line each; ``bars``: draw tqdm bars on
    ``stream`` (a terminal) instead of plain lines; ``quiet``: no progress at all.
    """

    def __init__(
        self,
        line: Say,
        warning: Say | None = None,
        *,
        bars: bool = False,
        quiet: bool = False,
        stream: TextIO | None = None,
        every_s: float = PLAIN_EVERY_S,
    ) -> None:
        self._line, self._warning = line, warning or line
        self.bars, self.quiet, self.every_s = bars, quiet, every_s
        self.stream = stream or sys.stderr
        self._bar: Any = None

    @classmethod
    def for_terminal(cls, prog: str, *, quiet: bool = False, stream: TextIO | None = None) -> Reporter:
        """Lines prefixed with ``prog:`` on ``stream`` (stderr); bars when it is a terminal."""
        out = stream or sys.stderr
        bars = out.isatty()

        def emit(text: str) -> None:
            if bars:
                from tqdm import tqdm

                tqdm.write(f'{prog}: {text}', file=out)
            else:
                print(f'{prog}: {text}', file=out, flush=True)

        return cls(emit, lambda text: emit(f'warning: {text}'), bars=bars, quiet=quiet, stream=out)

    def __call__(self, text: str) -> None:
        """A progress line (hidden when quiet)."""
        if not self.quiet:
            self._line(text)

    def warn(self, text: str) -> None:
        """A warning line, shown even when quiet."""
        self._warning(text)

    @contextmanager
    def task(self, label: str, total: int) -> Iterator[Callable[[int], None]]:
        """Counted work of ``total`` steps; yields ``advance(n)``."""
        if self.quiet or total <= 0:
            yield lambda _n=1: None
            return
        if self.bars:
            from tqdm import tqdm

            with tqdm(total=total, desc=label, file=self.stream, leave=False, dynamic_ncols=True) as bar:
                yield bar.update
            return
        done, last = 0, time.monotonic()

        def advance(n: int = 1) -> None:
            nonlocal done, last
            done += n
            now = time.monotonic()
            if now - last >= self.every_s:
                last = now
                self._line(f'{label}: {done}/{total} ({100 * done / total:.0f} %)')

        yield advance


@contextmanager
def task(say: Say | None, label: str, total: int) -> Iterator[Callable[[int], None]]:
    """:meth:`Reporter.task` when ``say`` is a Reporter, else a no-op ``advance``."""
    if isinstance(say, Reporter):
        with say.task(label, total) as advance:
            yield advance
    else:
        yield lambda _n=1: None


def warn(say: Say | None, text: str) -> None:
    """A warning through ``say``: :meth:`Reporter.warn` (never hidden), else a ``warning:`` line."""
    if isinstance(say, Reporter):
        say.warn(text)
    elif say is not None:
        say(f'warning: {text}')
