"""Helpers for the packages' tests (threads, devices, graphs that take a moment)."""

from __future__ import annotations

import contextlib
import os
import select
import threading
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


class Every:
    """Calls ``action`` every ``period`` s in a thread, from ``with`` entry to exit: a device
    that keeps talking (a module's epochs, a radar's cycles) while the test does its part."""

    def __init__(self, period: float, action: Callable[[], object]) -> None:
        self.period, self.action = period, action
        self._done = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)

    def _run(self) -> None:
        while not self._done.wait(self.period):
            self.action()

    def __enter__(self) -> Every:
        self._thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self._done.set()
        self._thread.join()


def status_levels(arrays: list[Any], name_prefix: str) -> list[bytes]:
    """The levels of every diagnostic status whose name starts with ``name_prefix``, in the
    DiagnosticArray messages received so far."""
    return [s.level for a in arrays for s in a.status if s.name.startswith(name_prefix)]
