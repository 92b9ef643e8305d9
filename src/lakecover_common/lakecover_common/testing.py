"""Helpers for the packages' tests (threads, devices, graphs that take a moment)."""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any


def wait_for(condition: Callable[[], object], timeout: float = 5.0, poll: float = 0.02) -> bool:
    """Poll ``condition`` until it is true or ``timeout`` s pass; whether it became true."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if condition():
            return True
        time.sleep(poll)
    return bool(condition())


def spin_until(
    executor: Any, condition: Callable[[], object], timeout: float = 20.0, each: Callable[[], None] | None = None
) -> bool:
    """Spin an rclpy executor until ``condition`` holds or ``timeout`` s pass, calling ``each``
    (e.g. to feed a device) before every spin; whether the condition became true."""
    end = time.monotonic() + timeout
    while not condition() and time.monotonic() < end:
        if each is not None:
            each()
        executor.spin_once(timeout_sec=0.1)
    return bool(condition())
