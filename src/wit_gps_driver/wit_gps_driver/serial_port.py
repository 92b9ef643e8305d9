"""The serial link: a reader thread that survives the device being unplugged (pyserial).

ROS-free, so the node's serial path is tested against a pseudo-terminal playing the module.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable

import serial

OnData = Callable[[bytes, int], None]  # bytes read, receive time (ns, time.time_ns clock)
OnStatus = Callable[[bool, str], None]  # connected?, why


class SerialReader:
    """Reads ``port`` in its own thread; reopens it every ``reconnect_interval`` s when lost."""

    def __init__(
        self,
        port: str,
        baud: int,
        on_data: OnData,
        on_status: OnStatus,
        *,
        reconnect_interval: float = 1.0,
        clock: Callable[[], int] = time.time_ns,
    ) -> None:
        self.port, self.baud = port, baud
        self.on_data, self.on_status = on_data, on_status
        self.reconnect_interval = reconnect_interval
        self.clock = clock
        self.connected = False
        self.reconnects = 0
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name=f'serial:{port}', daemon=True)

    def start(self) -> None:
        self._thread.start()

    def stop(self, timeout: float = 2.0) -> None:
        self._stop.set()
        self._thread.join(timeout)

    def _set(self, connected: bool, why: str) -> None:
        if connected != self.connected:
            self.connected = connected
            self.on_status(connected, why)

    def _run(self) -> None:
        while not self._stop.is_set():
            try:
                link = serial.Serial(self.port, self.baud, timeout=0.1)
            except (serial.SerialException, OSError) as exc:
                self._set(False, f'cannot open {self.port}: {exc}')
                self._stop.wait(self.reconnect_interval)
                continue
            self.reconnects += 1
            self._set(True, f'{self.port} open at {self.baud} baud')
            try:
                with link:
                    while not self._stop.is_set():
                        data = link.read(max(1, link.in_waiting))
                        if data:
                            self.on_data(data, self.clock())
            except (serial.SerialException, OSError) as exc:
                self._set(False, f'{self.port} lost: {exc}')
                self._stop.wait(self.reconnect_interval)
