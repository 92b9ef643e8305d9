"""A deterministic simulated drive, as the module would send it: for tests, bags and benchmarks."""

from __future__ import annotations

import math

from wit_gps_driver.core import protocol as p

LAKE_MURRAY = (34.05, -81.2)  # deg N, deg E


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
        pkts = [
            p.UtcTime(2026, 6, 1, 14, sec // 60, sec % 60, ms),
            p.Acceleration(0.1 * math.cos(t), 0.05, 9.80665, 24.5),
            p.AngularVelocity(0.0, 0.0, 0.1, 24.5),
            p.Angles(0.02 * math.sin(t), -0.01, math.atan2(math.sin(heading), math.cos(heading)), 0x1234),
            p.MagneticField(2.0e-5 * math.cos(heading), -2.0e-5 * math.sin(heading), -4.0e-5, 24.5),
            p.Quaternion(math.cos(heading / 2), 0.0, 0.0, math.sin(heading / 2)),
        ]
        if k % 2 == 0:
            no_fix = glitches and seconds * 0.4 <= t < seconds * 0.4 + 3.0
            radius = 100.0  # m circle
            north, east = radius * math.sin(0.05 * t), radius * (1 - math.cos(0.05 * t))
            lat = lat0 + north / 111_000.0
            lon = lon0 + east / (111_000.0 * math.cos(math.radians(lat0)))
            pkts += [
                p.LonLat(lon, lat),
                p.GpsMotion(110.0, math.degrees(0.05 * t) % 360.0, 5.0),
                p.Satellites(2 if no_fix else 9, 1.8, 0.9, 1.5),
            ]
        for rec in sorted(pkts, key=lambda rec: p.PACKET_TYPES[type(rec)]):  # the module's order
            out += p.encode_record(rec)
        if glitches and k == steps // 4:
            bad = bytearray(p.encode_record(p.LonLat(0.0, 0.0)))
            bad[5] ^= 0x40  # a bit flip: the checksum no longer holds
            out += bad
        if glitches and k == steps // 3:
            pkt = p.encode_record(p.Pressure(101325.0, 12.0))
            out += pkt[:4] + pkt[5:]  # a lost byte
    return bytes(out)
