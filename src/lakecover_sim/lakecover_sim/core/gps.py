"""What the WitMotion GPS/IMU sends along a track: the bytes of each serial read, stamped.

IMU epochs every track step (50 Hz), GPS epochs every ``GPS_EVERY`` steps (10 Hz), encoded
with wit_gps_driver's own packet encoder. The GPS position error is a first-order
Gauss–Markov process (a slowly wandering offset, ``sigma`` m, correlation ``tau`` s) plus white
noise; :class:`GpsFaults` adds a dropout (no GPS packets at all) and an outage (the module
repeats the last position with too few satellites). All noise comes from one seeded
``random.Random``, so a drive is the same on every machine.
"""

from __future__ import annotations

import math
import random
from dataclasses import dataclass

from lakecover_common.geodesy import EnuFrame
from lakecover_sim.core.drive import STEP_S, Track
from wit_gps_driver.core.protocol import encode_record
from wit_gps_driver.simulate import gps_records, imu_records, utc_time

GPS_EVERY = 5  # track steps per GPS epoch: 10 Hz
GRAVITY = 9.80665
NS = 1_000_000_000


@dataclass(frozen=True)
class GpsNoise:
    """Position error: wandering offset (m, s) and white noise (m); satellites in view."""

    sigma: float = 0.8
    tau: float = 60.0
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


def wit_reads(
    track: Track,
    enu: EnuFrame,
    t0_ns: int,
    *,
    noise: GpsNoise = GpsNoise(),
    faults: GpsFaults = GpsFaults(),
    seed: int = 1,
    yaw_zero_deg: float = 90.0,
) -> list[tuple[int, bytes]]:
    """(stamp ns, bytes) of every serial read along ``track`` (one read per IMU epoch). The
    module yaw is the ENU yaw less ``yaw_zero_deg`` (the driver's default mounting)."""
    rng = random.Random(seed)
    decay = math.exp(-GPS_EVERY * STEP_S / noise.tau)
    kick = noise.sigma * math.sqrt(1.0 - decay * decay)
    ox, oy = rng.gauss(0.0, noise.sigma), rng.gauss(0.0, noise.sigma)
    last: tuple[float, float] | None = None
    zero = math.radians(yaw_zero_deg)
    reads = []
    for k in range(len(track.t)):
        t = float(track.t[k])
        stamp = t0_ns + round(t * NS)
        yaw = float(track.yaw[k]) - zero
        accel = (float(track.accel[k]), float(track.yaw_rate[k]) * math.hypot(track.vx[k], track.vy[k]), GRAVITY)
        recs = imu_records(utc_time(stamp), 0.0, 0.0, yaw, float(track.yaw_rate[k]), accel)
        if k % GPS_EVERY == 0:
            ox, oy = decay * ox + rng.gauss(0.0, kick), decay * oy + rng.gauss(0.0, kick)
            wx, wy = rng.gauss(0.0, noise.white), rng.gauss(0.0, noise.white)
            if not _inside(t, faults.dropout):
                speed = math.hypot(track.vx[k], track.vy[k])
                course = math.degrees(math.atan2(track.vx[k], track.vy[k])) % 360.0
                if _inside(t, faults.outage) and last is not None:
                    position, sats = last, faults.outage_satellites
                else:
                    glon, glat, _ = enu.to_geodetic(track.x[k] + ox + wx, track.y[k] + oy + wy, 0.0)
                    position, sats = (float(glon), float(glat)), noise.satellites
                    last = position
                recs += gps_records(position[0], position[1], noise.height, course, float(speed), sats)
        reads.append((stamp, b''.join(encode_record(r) for r in recs)))
    return reads
