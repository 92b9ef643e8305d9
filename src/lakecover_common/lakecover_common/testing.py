"""Helpers for the packages' tests (threads, devices, graphs that take a moment)."""

from __future__ import annotations

import time
from collections.abc import Callable


def wait_for(condition: Callable[[], object], timeout: float = 5.0, poll: float = 0.02) -> bool:
    """Poll ``condition`` until it is true or ``timeout`` s pass; whether it became true."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if condition():
            return True
        time.sleep(poll)
    return bool(condition())
