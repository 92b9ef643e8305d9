"""The serial link: a :class:`ReconnectingReader` over pyserial, stamping what it reads."""

from __future__ import annotations

import time
from collections.abc import Callable

import serial

from lakecover_common.reader import OnStatus, ReconnectingReader

OnData = Callable[[bytes, int], None]  # bytes read, receive time (ns)


class SerialReader(ReconnectingReader[serial.Serial]):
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
        def read(link: serial.Serial) -> tuple[bytes, int] | None:
            data = link.read(max(1, link.in_waiting))
            return (data, clock()) if data else None

        super().__init__(
            f'{port} at {baud} baud',
            lambda: serial.Serial(port, baud, timeout=0.1),
            read,
            lambda item: on_data(*item),
            on_status,
            errors=(serial.SerialException, OSError),
            reconnect_interval=reconnect_interval,
        )
