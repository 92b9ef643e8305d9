"""CAN input through python-can (socketcan, slcan, canalystii, virtual), reopened when lost."""

from __future__ import annotations

import time
from collections.abc import Callable

import can

from lakecover_common.reader import OnStatus, ReconnectingReader

OnFrame = Callable[[int, bytes, int], None]  # can id, data, receive time (ns)


def open_bus(interface: str, channel: str, bitrate: int, tty_baudrate: int = 115200) -> can.BusABC:
    """A python-can bus; SLCAN adapters also get their serial rate."""
    kwargs: dict[str, object] = {'interface': interface, 'channel': channel, 'bitrate': bitrate}
    if interface == 'slcan':
        kwargs.update(tty_baudrate=tty_baudrate, sleep_after_open=0.2)
    return can.Bus(**kwargs)


class CanReader(ReconnectingReader[can.BusABC]):
    """Receives classic data frames in its own thread; reopens the bus every ``reconnect_interval`` s."""

    def __init__(
        self,
        interface: str,
        channel: str,
        bitrate: int,
        on_frame: OnFrame,
        on_status: OnStatus,
        *,
        tty_baudrate: int = 115200,
        reconnect_interval: float = 1.0,
        clock: Callable[[], int] = time.time_ns,
    ) -> None:
        def read(bus: can.BusABC) -> tuple[int, bytes, int] | None:
            msg = bus.recv(0.1)
            if msg is None or msg.is_error_frame or msg.is_remote_frame or msg.is_extended_id:
                return None
            return msg.arbitration_id, bytes(msg.data), clock()

        super().__init__(
            f'{interface}:{channel}',
            lambda: open_bus(interface, channel, bitrate, tty_baudrate),
            read,
            lambda item: on_frame(*item),
            on_status,
            errors=(can.CanError, OSError, ValueError),
            reconnect_interval=reconnect_interval,
        )
