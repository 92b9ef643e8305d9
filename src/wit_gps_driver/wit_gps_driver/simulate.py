"""A deterministic simulated drive, as the module would send it: for tests, bags and benchmarks.

:func:`imu_records` and :func:`gps_records` give the packets of one IMU or GPS epoch; the
drive simulator (lakecover_sim) sends them for its own track.
"""

from __future__ import annotations

import math
from datetime import datetime, timezone

from wit_gps_driver.core import protocol as p

LAKE_MURRAY = (34.05, -81.2)  # deg N, deg E


def utc_time(epoch_ns: int) -> p.UtcTime:
    """The module's UTC time packet for an instant (ns since the Unix epoch)."""
    t = datetime.fromtimestamp(epoch_ns // 1_000_000_000, tz=timezone.utc)
    ms = (epoch_ns % 1_000_000_000) // 1_000_000
    return p.UtcTime(t.year, t.month, t.day, t.hour, t.minute, t.second, ms)


def imu_records(
    utc: p.UtcTime,
    roll: float,
    pitch: float,
    yaw: float,
    yaw_rate: float,
    accel: tuple[float, float, float],
) -> list[p.Packet]:
    """One IMU epoch: time, acceleration (m/s²), rates (rad/s), angles and quaternion (rad,
    module yaw), and a magnetometer reading that follows the yaw."""
    return [
        utc,
        p.Acceleration(*accel, 24.5),
        p.AngularVelocity(0.0, 0.0, yaw_rate, 24.5),
        p.Angles(roll, pitch, math.atan2(math.sin(yaw), math.cos(yaw)), 0x1234),
        p.MagneticField(2.0e-5 * math.cos(yaw), -2.0e-5 * math.sin(yaw), -4.0e-5, 24.5),
        p.Quaternion(math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)),
    ]


def gps_records(
    longitude: float, latitude: float, height: float, course_deg: float, speed: float, satellites: int
) -> list[p.Packet]:
    """One GPS epoch: the position (deg), height (m), course (deg clockwise from north) and
    speed (m/s), satellites and DOPs."""
    return [
        p.LonLat(longitude, latitude),
        p.GpsMotion(height, course_deg, speed),
        p.Satellites(satellites, 1.8, 0.9, 1.5),
    ]


def epoch_bytes(records: list[p.Packet]) -> bytes:
    """The packets of one epoch encoded in the module's order (ascending packet type)."""
    return b''.join(p.encode_record(rec) for rec in sorted(records, key=lambda rec: p.PACKET_TYPES[type(rec)]))


def drive_capture(seconds: float = 20.0, rate_hz: float = 10.0, *, glitches: bool = True) -> bytes:
    """Bytes of a boat circling on Lake Murray: IMU packets at ``rate_hz``, GPS at half that.

    With ``glitches``: leading garbage, a corrupted packet, a lost byte, and a 3 s stretch
    with 2 satellites (no fix) half-way through.
    """
    out = bytearray(b'\x00\x13\x55\xff' if glitches else b'')
    lat0, lon0 = LAKE_MURRAY
    steps = int(seconds * rate_hz)
    for k in range(steps):
        t = k / rate_hz
        heading = 0.1 * t  # rad, CCW from the module's yaw zero
        ms = round((t % 1.0) * 1000)
        sec = int(t)
        utc = p.UtcTime(2026, 6, 1, 14, sec // 60, sec % 60, ms)
        pkts = imu_records(utc, 0.02 * math.sin(t), -0.01, heading, 0.1, (0.1 * math.cos(t), 0.05, 9.80665))
        if k % 2 == 0:
            no_fix = glitches and seconds * 0.4 <= t < seconds * 0.4 + 3.0
            radius = 100.0  # m circle
            north, east = radius * math.sin(0.05 * t), radius * (1 - math.cos(0.05 * t))
            lat = lat0 + north / 111_000.0
            lon = lon0 + east / (111_000.0 * math.cos(math.radians(lat0)))
            pkts += gps_records(lon, lat, 110.0, math.degrees(0.05 * t) % 360.0, 5.0, 2 if no_fix else 9)
        out += epoch_bytes(pkts)
        if glitches and k == steps // 4:
            bad = bytearray(p.encode_record(p.LonLat(0.0, 0.0)))
            bad[5] ^= 0x40  # a bit flip: the checksum no longer holds
            out += bad
        if glitches and k == steps // 3:
            pkt = p.encode_record(p.Pressure(101325.0, 12.0))
            out += pkt[:4] + pkt[5:]  # a lost byte
    return bytes(out)
