"""What the WitMotion GPS/IMU sends along a track: the bytes of each serial read, stamped.

IMU epochs every track step (50 Hz), GPS epochs every ``GPS_EVERY`` steps (10 Hz), encoded
with wit_gps_driver's own packet encoder. The GPS position is the true one plus the wandering
offset the autopilot steered on (kept in the track) plus white noise; :class:`GpsFaults` adds
a dropout (no GPS packets at all) and an outage (the module repeats the last position with
too few satellites). All noise comes from seeded ``random.Random`` generators, so a drive is
the same on every machine.
"""

from __future__ import annotations

import math
import random
from dataclasses import dataclass

from lakecover_common.geodesy import EnuFrame
from lakecover_sim.core.drive import STEP_S, BoatState
from wit_gps_driver.simulate import epoch_bytes, gps_records, imu_records, utc_time

GPS_EVERY = 5  # track steps per GPS epoch: 10 Hz
GRAVITY = 9.80665
NS = 1_000_000_000


@dataclass(frozen=True)
class GpsNoise:
    """White position noise (m) on top of the track's offset; satellites in view; height."""

    white: float = 0.3
    satellites: int = 11
    height: float = 110.0  # m, the module's GPS height


@dataclass(frozen=True)
class GpsFaults:
    """Intervals (s from the start, [from, to)) with no GPS packets, and with the last
    position repeated under ``outage_satellites`` satellites (a lost fix)."""

    dropout: tuple[float, float] | None = None
    outage: tuple[float, float] | None = None
    outage_satellites: int = 3


def _inside(t: float, span: tuple[float, float] | None) -> bool:
    return span is not None and span[0] <= t < span[1]


class WitSensor:
    """The module on the boat: one serial read (stamp ns, bytes) per boat step (IMU epoch),
    with a GPS epoch every GPS_EVERY steps. The module yaw is the ENU yaw less
    ``yaw_zero_deg`` (the driver's default mounting)."""

    def __init__(
        self,
        enu: EnuFrame,
        t0_ns: int,
        *,
        noise: GpsNoise | None = None,
        faults: GpsFaults | None = None,
        seed: int = 1,
        yaw_zero_deg: float = 90.0,
    ) -> None:
        self.enu, self.t0_ns = enu, t0_ns
        self.noise, self.faults = noise or GpsNoise(), faults or GpsFaults()
        self._rng = random.Random(seed)
        self._zero = math.radians(yaw_zero_deg)
        self._last: tuple[float, float] | None = None

    def read(self, s: BoatState) -> tuple[int, bytes]:
        """The bytes the module sends at the boat state ``s``."""
        noise, faults = self.noise, self.faults
        k = round(s.t / STEP_S)
        stamp = self.t0_ns + round(s.t * NS)
        speed = math.hypot(s.vx, s.vy)
        accel = (s.accel, s.yaw_rate * speed, GRAVITY)
        recs = imu_records(utc_time(stamp), 0.0, 0.0, s.yaw - self._zero, s.yaw_rate, accel)
        if k % GPS_EVERY == 0:
            wx, wy = self._rng.gauss(0.0, noise.white), self._rng.gauss(0.0, noise.white)
            if not _inside(s.t, faults.dropout):
                course = math.degrees(math.atan2(s.vx, s.vy)) % 360.0
                if _inside(s.t, faults.outage) and self._last is not None:
                    position, sats = self._last, faults.outage_satellites
                else:
                    lon, lat, _ = self.enu.to_geodetic(s.x + s.ex + wx, s.y + s.ey + wy, 0.0)
                    position, sats = (float(lon), float(lat)), noise.satellites
                    self._last = position
                recs += gps_records(position[0], position[1], noise.height, course, speed, sats)
        return stamp, epoch_bytes(recs)
