"""DragonFly CAN target protocol: 64 identifiers per radar, one target per slot, slot 63 closes.

Radar ``k`` uses ids ``0x500 + 64k`` … ``+ 63``. Slot data (8 bytes, little-endian words):
``w0 = u16[0:2]``, ``w1 = u16[2:4]``, ``d1 = u32[4:8]``, ``w3 = u16[6:8]``:

====================  =========================  ==========================
range                 ``w0 & 0x7FFF`` × 0.01       m (0 = empty slot)
radial velocity       s14(``w1 & 0x3FFF``) × 0.01  m/s
radial acceleration   s10(``d1 & 0x3FF``) × 0.05   m/s²
azimuth               s11(``d1 >> 10 & 0x7FF``) × 0.1   deg (vendor sign)
power                 s10(``w3 >> 5 & 0x3FF``) × 0.1 − 40   dB
====================  =========================  ==========================
"""

from __future__ import annotations

import struct
from dataclasses import dataclass, field

BASE_ID = 0x500
SLOTS = 64
CLOSE_SLOT = 63
CYCLE_TIMEOUT_S = 0.150  # the vendor library's "Frame_500 receive overtime!"


@dataclass(frozen=True)
class Target:
    """One radar return: slot, range (m), radial velocity (m/s), radial acceleration (m/s²),
    azimuth (deg, the vendor's sign) and power (dB)."""

    slot: int
    range: float
    velocity: float
    acceleration: float
    azimuth_deg: float
    power_db: float


@dataclass(frozen=True)
class Cycle:
    """The targets of one closed cycle, stamped with the closing frame's time (ns)."""

    stamp: int
    targets: tuple[Target, ...]


def _signed(value: int, bits: int) -> int:
    return value - (1 << bits) if value & (1 << (bits - 1)) else value


def decode_slot(slot: int, data: bytes) -> Target | None:
    """The target in one slot's 8 data bytes, or None for an empty slot (range 0)."""
    if len(data) < 8:
        return None
    w0, w1, d1 = struct.unpack_from('<HHI', data)
    w3 = d1 >> 16
    rng = (w0 & 0x7FFF) * 0.01
    if rng == 0.0:
        return None
    return Target(
        slot,
        rng,
        _signed(w1 & 0x3FFF, 14) * 0.01,
        _signed(d1 & 0x3FF, 10) * 0.05,
        _signed((d1 >> 10) & 0x7FF, 11) * 0.1,
        _signed((w3 >> 5) & 0x3FF, 10) * 0.1 - 40.0,
    )


def encode_slot(t: Target) -> bytes:
    """The 8 data bytes that decode to ``t`` (to the protocol's resolution)."""

    def field_bits(value: float, step: float, bits: int) -> int:
        lo, hi = -(1 << (bits - 1)), (1 << (bits - 1)) - 1
        return max(lo, min(hi, round(value / step))) & ((1 << bits) - 1)

    w0 = max(0, min(0x7FFF, round(t.range / 0.01)))
    w1 = field_bits(t.velocity, 0.01, 14)
    d1 = (
        field_bits(t.acceleration, 0.05, 10)
        | field_bits(t.azimuth_deg, 0.1, 11) << 10
        | field_bits(t.power_db + 40.0, 0.1, 10) << 21
    )
    return struct.pack('<HHI', w0, w1, d1)


def cycle_frames(targets: list[Target], radar_id: int = 0) -> list[tuple[int, bytes]]:
    """(can_id, data) frames of one cycle: each target in its slot, then the closing slot."""
    base = BASE_ID + SLOTS * radar_id
    frames = [(base + t.slot, encode_slot(t)) for t in targets if t.slot != CLOSE_SLOT]
    frames.append((base + CLOSE_SLOT, bytes(8)))
    return frames


@dataclass
class CycleAssembler:
    """Collects slots of radar ``radar_id`` until slot 63 closes the cycle.

    Frames of other ids are ignored (and counted). A cycle is dropped as incomplete when one
    of its slots comes again before slot 63 (the next cycle has begun) or when it is still open
    ``timeout_s`` after its first frame; :meth:`overdue` tells when no cycle has closed for
    ``timeout_s``.
    """

    radar_id: int = 0
    timeout_s: float = CYCLE_TIMEOUT_S
    cycles: int = 0
    incomplete: int = 0
    foreign: int = 0
    frames: int = 0
    _slots: dict[int, bytes] = field(default_factory=dict)
    _first: int | None = None
    _last_close: int | None = None

    def slot_of(self, can_id: int) -> int | None:
        """This radar's slot of a CAN id, or None if the id is not its own."""
        slot = can_id - BASE_ID - SLOTS * self.radar_id
        return slot if 0 <= slot < SLOTS else None

    def feed(self, can_id: int, data: bytes, stamp: int) -> Cycle | None:
        """Add one frame received at ``stamp`` (ns); the cycle it closes, if any."""
        slot = self.slot_of(can_id)
        if slot is None:
            self.foreign += 1
            return None
        self.frames += 1
        stale = self._first is not None and stamp - self._first > self.timeout_s * 1e9
        if stale or slot in self._slots:
            self.incomplete += 1  # the previous cycle never closed: its slot 63 was lost
            self._slots.clear()
            self._first = None
        if slot != CLOSE_SLOT:
            if self._first is None:
                self._first = stamp
            self._slots[slot] = bytes(data)
            return None
        targets = tuple(t for s, d in sorted(self._slots.items()) if (t := decode_slot(s, d)) is not None)
        self._slots.clear()
        self._first = None
        self._last_close = stamp
        self.cycles += 1
        return Cycle(stamp, targets)

    def overdue(self, now: int) -> bool:
        """No cycle closed within the timeout before ``now`` (ns)."""
        return self._last_close is None or now - self._last_close > self.timeout_s * 1e9
