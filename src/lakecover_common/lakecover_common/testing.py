"""Helpers for the packages' tests (threads, devices, graphs that take a moment)."""

from __future__ import annotations

import contextlib
import os
import select
import time
import tty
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


class PtyDevice:
    """A serial device played on a pseudo-terminal behind a stable path, like /dev/serial/by-id/...

    :meth:`plug` opens a new pty and points ``link`` at it; :meth:`unplug` closes it and removes
    the link, as pulling the USB adapter would. The test writes what the device sends with
    :meth:`send` and reads what the driver wrote with :meth:`read`.
    """

    def __init__(self, link: str | os.PathLike[str], *, plugged: bool = True) -> None:
        self.link = os.fspath(link)
        self.master: int | None = None
        if plugged:
            self.plug()

    @property
    def plugged(self) -> bool:
        return self.master is not None

    def plug(self) -> None:
        master, slave = os.openpty()
        tty.setraw(slave)  # no echo, no line discipline: bytes pass as they are
        os.symlink(os.ttyname(slave), self.link)
        os.close(slave)
        self.master = master

    def unplug(self) -> None:
        if self.master is not None:
            os.unlink(self.link)
            os.close(self.master)
            self.master = None

    def send(self, data: bytes) -> None:
        """Bytes from the device to the driver (dropped while unplugged)."""
        if self.master is not None:
            with contextlib.suppress(OSError):  # unplugged meanwhile by another thread
                os.write(self.master, data)

    def read(self, timeout: float = 0.1) -> bytes:
        """Bytes the driver wrote to the device within ``timeout`` s (b'' if none or unplugged)."""
        master = self.master
        if master is None:
            return b''
        try:
            ready, _, _ = select.select([master], [], [], timeout)
            return os.read(master, 4096) if ready else b''
        except OSError:
            return b''
