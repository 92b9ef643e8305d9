"""Targets → an azimuth-ordered LaserScan (REP 117: +inf where nothing returned) and radar returns.

Each target goes to the reading whose angle is nearest its azimuth; the nearest target wins
a reading. Azimuths become REP 103 angles (counter-clockwise, x forward) through
``azimuth_sign`` and ``azimuth_offset``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from dragonfly_radar_driver.core.protocol import Target


@dataclass(frozen=True)
class ScanConfig:
    """Scan geometry (rad, m) and filters."""

    angle_min: float = math.radians(-60.0)
    angle_max: float = math.radians(60.0)
    angle_increment: float = math.radians(1.0)
    range_min: float = 0.2
    range_max: float = 100.0
    min_power_db: float = -40.0
    azimuth_sign: float = 1.0
    azimuth_offset: float = 0.0

    @property
    def readings(self) -> int:
        """Number of readings, angle_max included (121 for the defaults)."""
        return round((self.angle_max - self.angle_min) / self.angle_increment) + 1

    def angle(self, t: Target) -> float:
        """REP 103 bearing (rad) of a target."""
        return self.azimuth_sign * math.radians(t.azimuth_deg) + self.azimuth_offset


@dataclass(frozen=True)
class Scan:
    ranges: list[float]
    intensities: list[float]


def build_scan(targets: tuple[Target, ...] | list[Target], cfg: ScanConfig) -> Scan:
    """The LaserScan readings of one cycle's targets."""
    n = cfg.readings
    ranges = [math.inf] * n
    intensities = [0.0] * n
    for t in targets:
        if t.power_db < cfg.min_power_db or not cfg.range_min <= t.range <= cfg.range_max:
            continue
        i = round((cfg.angle(t) - cfg.angle_min) / cfg.angle_increment)
        if 0 <= i < n and t.range < ranges[i]:
            ranges[i] = t.range
            intensities[i] = t.power_db
    return Scan(ranges, intensities)
