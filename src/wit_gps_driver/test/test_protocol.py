"""Hand-computed packets, the lon/lat fix against both old behaviours, every packet type."""

import math
import struct

import numpy as np
import pytest

from wit_gps_driver.core import protocol as p

# 81°12.34567' W, 34°03.00000' N: lon raw −(81·10⁷ + 1 234 567), lat raw 34·10⁷ + 300 000,
# little-endian int32s, checksum 0x6F = (0x55+0x57+0xF9+0x8A+0xA5+0xCF+0xE0+0x90+0x48+0x14) & 0xFF.
LONLAT_PACKET = bytes.fromhex('55 57 f9 8a a5 cf e0 90 48 14 6f')
# 2026-06-01 14:30:45.500 UTC: YY MM DD hh mm ss, ms = 500 = 0x01F4; checksum 532 & 0xFF = 0x14.
TIME_PACKET = bytes.fromhex('55 50 1a 06 01 0e 1e 2d f4 01 14')


def test_lonlat_hand_vector():
    assert p.checksum(LONLAT_PACKET) == 0x6F
    rec = p.decode(LONLAT_PACKET)
    assert rec.longitude == pytest.approx(-(81 + 12.34567 / 60), abs=1e-9)
    assert rec.latitude == pytest.approx(34.05, abs=1e-12)


@pytest.mark.parametrize(
    'raw, degrees',
    [
        (-811_234_567, -81.205761166667),  # west (Lake Murray)
        (811_234_567, 81.205761166667),  # east
        (340_300_000, 34.05),  # north
        (-340_300_000, -34.05),  # south
        (-1_795_999_999, -(179 + 59.99999 / 60)),  # near the antimeridian
        (0, 0.0),
        (-12_345, -0.12345 / 60),  # less than a degree west
    ],
)
def test_ddmm_all_hemispheres(raw, degrees):
    assert p.ddmm_to_degrees(raw) == pytest.approx(degrees, abs=1e-9)
    assert p.degrees_to_ddmm(p.ddmm_to_degrees(raw)) == raw


def old_bits_as_float(raw: int) -> float:
    """The ROS 1 driver: the int32's bytes read as a float32."""
    return struct.unpack('<f', struct.pack('<i', raw))[0]


def old_fix_bits(raw: int) -> float:
    """Its later fixBits(): float32 arithmetic and the degrees not floored."""
    f = np.float32
    degrees = f(raw) / f(1e7)
    minutes = f(raw % 10_000_000) / f(1e5)
    return float(degrees + minutes / f(60.0))


def test_old_behaviours_are_wrong_where_ours_is_right():
    raw = 810_250_000  # 81°02.5'
    assert old_fix_bits(raw) == pytest.approx(81.0667, abs=1e-4)  # the reference's wrong answer
    assert p.ddmm_to_degrees(raw) == pytest.approx(81.0 + 2.5 / 60, abs=1e-12)  # 81.0416667
    garbage = old_bits_as_float(-811_234_567)
    assert abs(garbage - -81.2057611) > 1.0
    # float32 alone cannot even hold 1e-7° steps at these magnitudes
    assert abs(float(np.float32(81.2057611)) - 81.2057611) > 1e-7


def test_time_hand_vector():
    rec = p.decode(TIME_PACKET)
    assert rec == p.UtcTime(2026, 6, 1, 14, 30, 45, 500)
    assert rec.epoch_ns() == 1_780_324_245_500_000_000
    assert p.UtcTime(2000, 0, 0, 0, 0, 0, 0).epoch_ns() is None  # no GPS time yet


def body(*fmt_values):
    fmt, *values = fmt_values
    return struct.pack(fmt, *values)


def test_scaled_readings_by_hand():
    acc = p.decode(p.encode(p.PacketType.ACCEL, body('<4h', 2048, -2048, 0, 2512)))
    assert (acc.x, acc.y, acc.z, acc.temperature) == pytest.approx((9.80665, -9.80665, 0.0, 25.12))  # 2048/32768·16 g
    gyro = p.decode(p.encode(p.PacketType.GYRO, body('<4h', 16384, 0, -16384, 0)))
    assert gyro.x == pytest.approx(math.radians(1000.0)) and gyro.z == pytest.approx(-math.radians(1000.0))
    ang = p.decode(p.encode(p.PacketType.ANGLES, body('<4h', 16384, -8192, 32767, 7)))
    assert (ang.roll, ang.pitch) == pytest.approx((math.pi / 2, -math.pi / 4)) and ang.version == 7
    pres = p.decode(p.encode(p.PacketType.PRESSURE, body('<2i', 101325, -1234)))
    assert (pres.pressure, pres.height) == (101325.0, -12.34)
    q = p.decode(p.encode(p.PacketType.QUATERNION, body('<4h', 16384, 0, 0, -16384)))
    assert (q.w, q.z) == (0.5, -0.5)
    mag = p.decode(p.encode(p.PacketType.MAG, body('<4h', 300, -200, 100, 0)), p.Scaling(mag_tesla_per_count=1e-7))
    assert (mag.x, mag.y, mag.z) == pytest.approx((3e-5, -2e-5, 1e-5))


def test_ambiguous_scalings_both_ways():
    gps = p.encode(p.PacketType.GPS, body('<hhi', 1105, -900, 36000))
    datasheet = p.decode(gps)
    assert datasheet.height == 110.5 and datasheet.course == 270.0  # int16 −900 / 10 = −90° → 270°
    assert datasheet.speed == pytest.approx(10.0)  # 36000 / 1000 km/h = 36 km/h = 10 m/s
    sdk = p.decode(gps, p.Scaling(course='unsigned100'))
    assert sdk.course == pytest.approx((64636 / 100.0) % 360.0)  # 0xFC7C read unsigned
    sats = p.encode(p.PacketType.SATELLITES, body('<4H', 9, 180, 90, 150))
    assert p.decode(sats) == p.Satellites(9, 1.8, 0.9, 1.5)
    q15 = p.decode(sats, p.Scaling(dop='q15'))
    assert q15.hdop == pytest.approx(90 / 32768)


@pytest.mark.parametrize(
    'rec',
    [
        p.UtcTime(2026, 12, 31, 23, 59, 59, 999),
        p.Acceleration(1.5, -2.25, 9.8, 21.0),
        p.AngularVelocity(0.5, -0.25, 1.0, 21.0),
        p.Angles(0.1, -0.2, 3.0, 0x1234),
        p.MagneticField(2e-5, -1e-5, 4e-5, 20.0),
        p.PortStatus(1, -2, 3, -4),
        p.Pressure(99000.0, 150.25),
        p.LonLat(-81.2057611, 34.0512345),
        p.GpsMotion(110.5, 123.4, 4.5),
        p.Quaternion(0.5, 0.5, -0.5, 0.5),
        p.Satellites(12, 1.1, 0.8, 1.3),
    ],
)
def test_encode_decode_round_trip(rec):
    back = p.decode(p.encode_record(rec))
    assert type(back) is type(rec)
    for a, b in zip(vars(back).values(), vars(rec).values(), strict=True):
        assert a == pytest.approx(b, rel=2e-3, abs=2e-4)


def test_stream_resynchronises_and_counts():
    good = p.encode_record(p.LonLat(-81.2, 34.05))
    flipped = bytearray(good)
    flipped[4] ^= 0x01
    lost = good[:6] + good[7:]
    stream = b'\xff\x55\x00' + good + bytes(flipped) + lost + good + TIME_PACKET
    dec = p.StreamDecoder()
    out = []
    for i in range(0, len(stream), 5):  # arbitrary chunking
        out += dec.feed(stream[i : i + 5])
    assert [type(r).__name__ for r in out] == ['LonLat', 'LonLat', 'UtcTime']
    assert dec.good == 3 and dec.bad >= 2


def test_unknown_type_with_valid_sum_is_not_accepted():
    dec = p.StreamDecoder()
    assert dec.feed(p.encode(0x61, bytes(8))) == []
    assert dec.good == 0 and dec.bad == 1
