"""The WitMotion serial protocol: 11-byte packets ``0x55, TYPE, D0..D7, SUM``.

``SUM = (sum of bytes 0..9) & 0xFF``; multi-byte fields are little-endian. Every packet type
0x50–0x5A decodes to a record in SI units (m, m/s, m/s², rad, rad/s, Pa, °C, deg for
geodetic coordinates). Where WitMotion's sources disagree the choice is a
:class:`Scaling` option, with the datasheet's reading as default.
"""

from __future__ import annotations

import math
import struct
from dataclasses import dataclass
from datetime import datetime, timezone

HEADER = 0x55
PACKET_LEN = 11
STANDARD_GRAVITY = 9.80665  # m/s²
KMH = 1000.0 / 3600.0  # m/s per km/h


class PacketType:
    TIME, ACCEL, GYRO, ANGLES, MAG, PORT, PRESSURE, LONLAT, GPS, QUATERNION, SATELLITES = range(0x50, 0x5B)


@dataclass(frozen=True)
class Scaling:
    """Readings on which WitMotion's sources disagree (defaults: the datasheet)."""

    course: str = 'signed10'  # 'signed10': int16 / 10 deg (datasheet); 'unsigned100': uint16 / 100 (C# SDK)
    dop: str = 'hundredths'  # 'hundredths': v / 100 (SDKs, vendor app); 'q15': v / 32768 (one datasheet)
    mag_tesla_per_count: float = 1.0e-7  # module dependent; 1e-7 T = 1 mG per count


@dataclass(frozen=True)
class UtcTime:
    """0x50: the GPS's UTC date and time."""

    year: int
    month: int
    day: int
    hour: int
    minute: int
    second: int
    millisecond: int

    def epoch_ns(self) -> int | None:
        """Nanoseconds since the Unix epoch, or None if the fields are no valid date."""
        try:
            t = datetime(self.year, self.month, self.day, self.hour, self.minute, self.second, tzinfo=timezone.utc)
        except ValueError:
            return None
        return int(t.timestamp()) * 1_000_000_000 + self.millisecond * 1_000_000


@dataclass(frozen=True)
class Acceleration:
    """0x51: linear acceleration (m/s², module axes) and temperature (°C)."""

    x: float
    y: float
    z: float
    temperature: float


@dataclass(frozen=True)
class AngularVelocity:
    """0x52: angular velocity (rad/s, module axes) and temperature (°C)."""

    x: float
    y: float
    z: float
    temperature: float


@dataclass(frozen=True)
class Angles:
    """0x53: roll, pitch, yaw (rad) as the module reports them, and its version word."""

    roll: float
    pitch: float
    yaw: float
    version: int


@dataclass(frozen=True)
class MagneticField:
    """0x54: magnetic field (T, module axes, scaled by :attr:`Scaling.mag_tesla_per_count`)."""

    x: float
    y: float
    z: float
    temperature: float


@dataclass(frozen=True)
class PortStatus:
    """0x55: the four port words, raw."""

    d0: int
    d1: int
    d2: int
    d3: int


@dataclass(frozen=True)
class Pressure:
    """0x56: barometric pressure (Pa) and barometric height (m)."""

    pressure: float
    height: float


@dataclass(frozen=True)
class LonLat:
    """0x57: longitude and latitude (deg, WGS 84; west and south negative)."""

    longitude: float
    latitude: float


@dataclass(frozen=True)
class GpsMotion:
    """0x58: GPS height (m), course over ground (deg clockwise from north) and speed (m/s)."""

    height: float
    course: float
    speed: float


@dataclass(frozen=True)
class Quaternion:
    """0x59: orientation quaternion as the module reports it (w is the scalar part)."""

    w: float
    x: float
    y: float
    z: float


@dataclass(frozen=True)
class Satellites:
    """0x5A: satellites in use and the dilutions of precision."""

    count: int
    pdop: float
    hdop: float
    vdop: float


Packet = (
    UtcTime
    | Acceleration
    | AngularVelocity
    | Angles
    | MagneticField
    | PortStatus
    | Pressure
    | LonLat
    | GpsMotion
    | Quaternion
    | Satellites
)


PACKET_TYPES: dict[type, int] = {
    UtcTime: PacketType.TIME,
    Acceleration: PacketType.ACCEL,
    AngularVelocity: PacketType.GYRO,
    Angles: PacketType.ANGLES,
    MagneticField: PacketType.MAG,
    PortStatus: PacketType.PORT,
    Pressure: PacketType.PRESSURE,
    LonLat: PacketType.LONLAT,
    GpsMotion: PacketType.GPS,
    Quaternion: PacketType.QUATERNION,
    Satellites: PacketType.SATELLITES,
}


def checksum(data: bytes) -> int:
    """The packet checksum of bytes 0..9."""
    return sum(data[:10]) & 0xFF


def ddmm_to_degrees(raw: int) -> float:
    """Signed int32 ``ddmm.mmmmm`` (dd·10⁷ + mm.mmmmm·10⁵) to decimal degrees, in float64.

    The degrees are the integer part of |raw| / 10⁷ (floored), the remainder is minutes
    ×10⁵; the sign of raw gives the hemisphere (negative = west or south).
    """
    a = abs(int(raw))
    degrees, minutes = divmod(a, 10_000_000)
    value = degrees + (minutes / 100_000.0) / 60.0
    return -value if raw < 0 else value


def degrees_to_ddmm(value: float) -> int:
    """Inverse of :func:`ddmm_to_degrees` (rounded to 10⁻⁵ minute)."""
    a = abs(value)
    degrees = math.floor(a)
    minutes = round((a - degrees) * 60.0 * 100_000.0)
    if minutes >= 6_000_000:
        degrees, minutes = degrees + 1, minutes - 6_000_000
    raw = degrees * 10_000_000 + minutes
    return -raw if value < 0 else raw


def decode(packet: bytes, scaling: Scaling = Scaling()) -> Packet | None:
    """The record of one checked 11-byte packet (None for a type outside 0x50–0x5A)."""
    kind = packet[1]
    body = bytes(packet[2:10])
    if kind == PacketType.TIME:
        yy, mm, dd, hh, mi, ss, ms = struct.unpack('<6BH', body)
        return UtcTime(2000 + yy, mm, dd, hh, mi, ss, ms)
    if kind in (PacketType.ACCEL, PacketType.GYRO, PacketType.ANGLES, PacketType.MAG):
        a, b, c, t = struct.unpack('<4h', body)
        if kind == PacketType.ACCEL:
            k = 16.0 * STANDARD_GRAVITY / 32768.0
            return Acceleration(a * k, b * k, c * k, t / 100.0)
        if kind == PacketType.GYRO:
            k = math.radians(2000.0) / 32768.0
            return AngularVelocity(a * k, b * k, c * k, t / 100.0)
        if kind == PacketType.ANGLES:
            k = math.pi / 32768.0
            return Angles(a * k, b * k, c * k, struct.unpack('<H', body[6:8])[0])
        k = scaling.mag_tesla_per_count
        return MagneticField(a * k, b * k, c * k, t / 100.0)
    if kind == PacketType.PORT:
        return PortStatus(*struct.unpack('<4h', body))
    if kind == PacketType.PRESSURE:
        p, h = struct.unpack('<2i', body)
        return Pressure(float(p), h / 100.0)
    if kind == PacketType.LONLAT:
        lon, lat = struct.unpack('<2i', body)
        return LonLat(ddmm_to_degrees(lon), ddmm_to_degrees(lat))
    if kind == PacketType.GPS:
        height, course_s, speed = struct.unpack('<hhi', body)
        course = struct.unpack('<H', body[2:4])[0] / 100.0 if scaling.course == 'unsigned100' else course_s / 10.0
        return GpsMotion(height / 10.0, course % 360.0, speed / 1000.0 * KMH)
    if kind == PacketType.QUATERNION:
        w, x, y, z = (v / 32768.0 for v in struct.unpack('<4h', body))
        return Quaternion(w, x, y, z)
    if kind == PacketType.SATELLITES:
        n, p, h, v = struct.unpack('<4H', body)
        k = 0.01 if scaling.dop == 'hundredths' else 1.0 / 32768.0
        return Satellites(n, p * k, h * k, v * k)
    return None


def encode(kind: int, body: bytes) -> bytes:
    """An 11-byte packet of ``kind`` with an 8-byte body and its checksum."""
    if len(body) != 8:
        raise ValueError('a packet body has 8 bytes')
    head = bytes([HEADER, kind]) + body
    return head + bytes([checksum(head)])


def encode_record(rec: Packet, scaling: Scaling = Scaling()) -> bytes:
    """The packet that decodes to ``rec`` (to the protocol's resolution): for tests and simulation."""
    if isinstance(rec, UtcTime):
        body = struct.pack(
            '<6BH', rec.year - 2000, rec.month, rec.day, rec.hour, rec.minute, rec.second, rec.millisecond
        )
        return encode(PacketType.TIME, body)
    if isinstance(rec, Acceleration):
        k = 32768.0 / (16.0 * STANDARD_GRAVITY)
        return encode(PacketType.ACCEL, _i16(rec.x * k, rec.y * k, rec.z * k, rec.temperature * 100))
    if isinstance(rec, AngularVelocity):
        k = 32768.0 / math.radians(2000.0)
        return encode(PacketType.GYRO, _i16(rec.x * k, rec.y * k, rec.z * k, rec.temperature * 100))
    if isinstance(rec, Angles):
        k = 32768.0 / math.pi
        return encode(
            PacketType.ANGLES, _i16(rec.roll * k, rec.pitch * k, rec.yaw * k) + struct.pack('<H', rec.version)
        )
    if isinstance(rec, MagneticField):
        k = 1.0 / scaling.mag_tesla_per_count
        return encode(PacketType.MAG, _i16(rec.x * k, rec.y * k, rec.z * k, rec.temperature * 100))
    if isinstance(rec, PortStatus):
        return encode(PacketType.PORT, struct.pack('<4h', rec.d0, rec.d1, rec.d2, rec.d3))
    if isinstance(rec, Pressure):
        return encode(PacketType.PRESSURE, struct.pack('<2i', round(rec.pressure), round(rec.height * 100)))
    if isinstance(rec, LonLat):
        return encode(
            PacketType.LONLAT, struct.pack('<2i', degrees_to_ddmm(rec.longitude), degrees_to_ddmm(rec.latitude))
        )
    if isinstance(rec, GpsMotion):
        if scaling.course == 'unsigned100':
            course = struct.pack('<H', round(rec.course * 100) % 65536)
        else:
            c = rec.course if rec.course <= 180.0 else rec.course - 360.0
            course = struct.pack('<h', round(c * 10))
        body = struct.pack('<h', round(rec.height * 10)) + course + struct.pack('<i', round(rec.speed / KMH * 1000))
        return encode(PacketType.GPS, body)
    if isinstance(rec, Quaternion):
        return encode(PacketType.QUATERNION, _i16(rec.w * 32768, rec.x * 32768, rec.y * 32768, rec.z * 32768))
    if isinstance(rec, Satellites):
        k = 100.0 if scaling.dop == 'hundredths' else 32768.0
        return encode(
            PacketType.SATELLITES,
            struct.pack('<4H', rec.count, *(round(v * k) for v in (rec.pdop, rec.hdop, rec.vdop))),
        )
    raise TypeError(f'cannot encode {type(rec).__name__}')


def _i16(*values: float) -> bytes:
    return struct.pack(f'<{len(values)}h', *(max(-32768, min(32767, round(v))) for v in values))


class StreamDecoder:
    """Decodes a continuous byte stream; resynchronises after garbage, lost bytes and bad sums.

    A candidate packet starts at a 0x55 byte. It is accepted only when its checksum holds and
    its type is 0x50–0x5A; otherwise the search resumes one byte later, so a packet is never
    accepted with a bad checksum and one lost byte costs at most the packet it was in.
    """

    def __init__(self, scaling: Scaling = Scaling()) -> None:
        self.scaling = scaling
        self.good = 0  # packets accepted
        self.bad = 0  # candidates rejected (checksum or type)
        self.skipped = 0  # bytes discarded while searching for a header
        self._buf = bytearray()

    def feed(self, data: bytes) -> list[Packet]:
        """Records of every complete packet in the stream so far, in order."""
        buf = self._buf
        buf += data
        out: list[Packet] = []
        i, n = 0, len(buf)
        while True:
            j = buf.find(HEADER, i)
            if j < 0:
                self.skipped += n - i
                i = n
                break
            self.skipped += j - i
            if n - j < PACKET_LEN:
                i = j
                break
            if (sum(buf[j : j + 10]) & 0xFF) == buf[j + 10] and PacketType.TIME <= buf[j + 1] <= PacketType.SATELLITES:
                rec = decode(buf[j : j + PACKET_LEN], self.scaling)
                assert rec is not None
                out.append(rec)
                self.good += 1
                i = j + PACKET_LEN
            else:
                self.bad += 1
                self.skipped += 1
                i = j + 1
        del buf[:i]
        return out
