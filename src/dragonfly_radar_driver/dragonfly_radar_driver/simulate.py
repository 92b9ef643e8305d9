"""A deterministic simulated radar recording, as candump -L lines, and an SLCAN adapter on a
pty: for tests, bags and benchmarks."""

from __future__ import annotations

import os
import threading

from dragonfly_radar_driver.core.protocol import Target, cycle_frames
from lakecover_common.testing import PtyDevice

START_S = 1_700_000_000.0


def scene(k: int) -> list[Target]:
    """Cycle k of a 20 Hz scene: a moored buoy, a boat crossing from right to left, faint clutter."""
    t = k / 20.0
    targets = [Target(0, 15.0, 0.0, 0.0, -10.0, -5.0)]  # buoy ahead-right
    boat_az = -50.0 + 5.0 * t  # deg, crosses in 20 s
    if abs(boat_az) <= 60.0:
        targets.append(Target(1, 30.0, -1.2, 0.05, boat_az, 2.5))
    targets.append(Target(2, 8.0 + (k % 5), 0.3, 0.0, 25.0 - 3.0 * (k % 7), -55.0))  # below -40 dB
    return targets


def candump_lines(cycles: int = 200, *, glitches: bool = True) -> list[str]:
    """candump -L lines of ``cycles`` cycles; with ``glitches``: foreign ids interleaved and one
    cycle that never closes (its slot 63 lost)."""
    lines = []
    for k in range(cycles):
        frames = cycle_frames(scene(k))
        if glitches and k == cycles // 2:
            frames = frames[:-1]  # the closing frame is lost
        for i, (can_id, data) in enumerate(frames):
            t = START_S + k * 0.05 + i * 0.0002
            lines.append(f'({t:.6f}) can0 {can_id:03X}#{data.hex().upper()}')
            if glitches and i == 0:
                lines.append(f'({t + 0.0001:.6f}) can0 123#DEADBEEF')  # another node on the bus
    return lines


class SlcanAdapter:
    """An SLCAN (Lawicel) USB-CAN adapter played on a pty behind ``link``, for tests: it answers
    every command with CR (``commands`` keeps them: ``S6``, ``O``, ...) and sends frames as
    ``tIIILDD…``; :meth:`unplug` and :meth:`plug` pull it out and put it back at the same path."""

    def __init__(self, link: str | os.PathLike[str], *, plugged: bool = True) -> None:
        self.device = PtyDevice(link, plugged=False)
        self.commands: list[str] = []
        self._thread: threading.Thread | None = None
        self._stop = threading.Event()
        if plugged:
            self.plug()

    @property
    def link(self) -> str:
        return self.device.link

    def plug(self) -> None:
        self.device.plug()
        self._stop.clear()
        self._thread = threading.Thread(target=self._answer, daemon=True)
        self._thread.start()

    def unplug(self) -> None:
        self._stop.set()
        if self._thread is not None:
            self._thread.join()
        self.device.unplug()

    def send(self, can_id: int, data: bytes) -> None:
        self.device.send(f't{can_id:03X}{len(data)}{data.hex().upper()}\r'.encode())

    def _answer(self) -> None:
        buf = b''
        while not self._stop.is_set():
            buf += self.device.read(0.05)
            while b'\r' in buf:
                cmd, buf = buf.split(b'\r', 1)
                self.commands.append(cmd.decode(errors='replace'))
                self.device.send(b'\r')
