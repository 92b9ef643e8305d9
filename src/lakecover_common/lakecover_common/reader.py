"""A device reader thread that survives the device going away: open, read, reopen.

Used by the serial (GPS) and CAN (radar) drivers; ROS-free, so both are tested without ROS.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from contextlib import AbstractContextManager
from typing import Any, Generic, TypeVar

Link = TypeVar('Link', bound=AbstractContextManager)
OnStatus = Callable[[bool, str], None]  # connected?, why


class ReconnectingReader(Generic[Link]):
    """Calls ``read(link)`` in a thread and hands every non-empty result to ``on_item``.

    ``open_link()`` opens the device (a context manager closes it); any of ``errors`` while
    opening or reading marks the link lost, and it is reopened every ``reconnect_interval`` s.
    """

    def __init__(
        self,
        name: str,
        open_link: Callable[[], Link],
        read: Callable[[Link], Any],
        on_item: Callable[[Any], None],
        on_status: OnStatus,
        *,
        errors: tuple[type[BaseException], ...],
        reconnect_interval: float = 1.0,
    ) -> None:
        self.name = name
        self._open, self._read, self._on_item, self._on_status = open_link, read, on_item, on_status
        self._errors = errors
        self.reconnect_interval = reconnect_interval
        self.connected = False
        self._reported: bool | None = None  # so the first failure to open is reported too
        self.reconnects = 0
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name=name, daemon=True)

    def start(self) -> None:
        self._thread.start()

    def stop(self, timeout: float = 2.0) -> None:
        self._stop.set()
        self._thread.join(timeout)

    def _set(self, connected: bool, why: str) -> None:
        self.connected = connected
        if connected != self._reported:
            self._reported = connected
            self._on_status(connected, why)

    def _run(self) -> None:
        while not self._stop.is_set():
            try:
                link = self._open()
            except self._errors as exc:
                self._set(False, f'cannot open {self.name}: {exc}')
                self._stop.wait(self.reconnect_interval)
                continue
            self.reconnects += 1
            self._set(True, f'{self.name} open')
            try:
                with link:
                    while not self._stop.is_set():
                        item = self._read(link)
                        if item:
                            self._on_item(item)
            except self._errors as exc:
                self._set(False, f'{self.name} lost: {exc}')
                self._stop.wait(self.reconnect_interval)
