"""Ctrl-C held back where an interrupt would do harm, in an offline command's main thread.

A handler, not a signal mask: a process-directed signal reaches whichever thread does not
block it (numerical libraries start their own), and Python then raises in the main thread
regardless of the main thread's mask. Other threads get no KeyboardInterrupt anyway.
"""

from __future__ import annotations

import signal
import threading
from collections.abc import Iterator
from contextlib import contextmanager


@contextmanager
def sigint_deferred() -> Iterator[list[int]]:
    """SIGINT only recorded (in the yielded list) for the duration, in the main thread."""
    if threading.current_thread() is not threading.main_thread():
        yield []
        return
    caught: list[int] = []
    previous = signal.signal(signal.SIGINT, lambda signum, _frame: caught.append(signum))
    try:
        yield caught
    finally:
        signal.signal(signal.SIGINT, previous)


@contextmanager
def finish_then_interrupt() -> Iterator[None]:
    """Run the block to its end whatever Ctrl-C does meanwhile, then raise KeyboardInterrupt if
    one came: for native calls with worker threads of their own, which an interrupted
    interpreter must not leave running (scipy's parallel KD-tree queries did, and crashed its exit)."""
    with sigint_deferred() as caught:
        yield
    if caught:
        raise KeyboardInterrupt
