"""GPS/IMU state: decoded packets in, ROS-ready readings out (SI units, ENU, REP 103/145).

Orientation: the module reports roll, pitch (about its x and y axes) and a yaw whose sign
and zero are module settings. ``yaw_enu = yaw_zero − declination + yaw_sign · yaw_module``
turns it into REP 103 yaw (0 = east, counter-clockwise): with the defaults the module's
yaw 0 is magnetic north (``yaw_zero_deg = 90``) and ``declination_deg`` (east positive)
moves that to true north. Body axes are taken as x forward, y left, z up.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from wit_gps_driver.core import protocol as p

NO_FIX, FIX = -1, 0  # sensor_msgs/NavSatStatus
COV_UNKNOWN, COV_APPROXIMATED = 0, 1  # sensor_msgs/NavSatFix covariance types


@dataclass(frozen=True)
class Settings:
    """How packets become readings (see the node's parameters for each one's meaning)."""

    min_satellites: int = 4
    satellite_timeout_s: float = 3.0
    uere_m: float = 5.0  # user-equivalent range error: σ = DOP · UERE
    geoid_separation_m: float = 0.0  # added to the module's (mean-sea-level) height
    yaw_sign: float = 1.0
    yaw_zero_deg: float = 90.0
    declination_deg: float = 0.0
    orientation_source: str = 'angles'  # or 'quaternion'
    orientation_stddev: float = math.radians(2.0)  # rad
    angular_velocity_stddev: float = 0.01  # rad/s
    linear_acceleration_stddev: float = 0.1  # m/s²


Vec3 = tuple[float, float, float]
Cov = tuple[float, ...]


def _diag(var: Vec3) -> Cov:
    return (var[0], 0.0, 0.0, 0.0, var[1], 0.0, 0.0, 0.0, var[2])


@dataclass(frozen=True)
class FixReading:
    stamp: int
    latitude: float
    longitude: float
    altitude: float  # m above the WGS 84 ellipsoid (NaN if unknown)
    status: int
    covariance: Cov
    covariance_type: int


@dataclass(frozen=True)
class ImuReading:
    stamp: int
    orientation: tuple[float, float, float, float]  # x, y, z, w (ENU)
    orientation_covariance: Cov
    angular_velocity: Vec3
    angular_velocity_covariance: Cov
    linear_acceleration: Vec3
    linear_acceleration_covariance: Cov


@dataclass(frozen=True)
class VelocityReading:
    stamp: int
    east: float  # m/s
    north: float  # m/s


@dataclass(frozen=True)
class MagReading:
    stamp: int
    field: Vec3  # T


@dataclass(frozen=True)
class TimeReading:
    stamp: int
    time_ref: int  # ns since the epoch, UTC from the GPS


Reading = FixReading | ImuReading | VelocityReading | MagReading | TimeReading


def quaternion_from_euler(roll: float, pitch: float, yaw: float) -> tuple[float, float, float, float]:
    """(x, y, z, w) of the intrinsic z-y-x rotation yaw, then pitch, then roll (rad)."""
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return (
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
        cr * cp * cy + sr * sp * sy,
    )


def euler_from_quaternion(w: float, x: float, y: float, z: float) -> tuple[float, float, float]:
    """(roll, pitch, yaw) rad of a quaternion (z-y-x convention)."""
    roll = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x))))
    yaw = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return roll, pitch, yaw


@dataclass
class GpsImuState:
    """Keeps the latest of each packet and emits readings as packets complete them.

    The module sends each epoch's packets in ascending type order, so the satellites and DOP
    (0x5A) and the GPS height (0x58) of an epoch arrive after its position (0x57). A position is
    therefore held until its epoch is over and judged on that epoch's own satellites: the epoch
    ends with a 0x5A, with the type that ended the last complete epoch holding a position (a
    module set not to send 0x5A), when a type repeats or falls (the next epoch began), or when
    the line goes quiet (:meth:`flush`).
    """

    settings: Settings = field(default_factory=Settings)
    satellites: p.Satellites | None = None
    satellites_stamp: int = 0
    motion: p.GpsMotion | None = None
    accel: p.Acceleration | None = None
    gyro: p.AngularVelocity | None = None
    fix_status: int = NO_FIX
    counts: dict[str, int] = field(default_factory=dict)
    held: tuple[p.LonLat, int] | None = None  # a position (and its receive stamp) awaiting its epoch
    epoch_end: int | None = None  # type of the last packet of an epoch with a position, once seen
    _last_type: int = 0
    _epoch_has_position: bool = False

    def update(self, rec: p.Packet, stamp: int) -> list[Reading]:
        """Readings completed by ``rec`` received at ``stamp`` (ns)."""
        name = type(rec).__name__
        self.counts[name] = self.counts.get(name, 0) + 1
        kind = p.PACKET_TYPES[type(rec)]
        out: list[Reading] = []
        if kind <= self._last_type:  # a new epoch began
            if self._epoch_has_position:
                self.epoch_end = self._last_type
            out += self._release()
        self._last_type = kind
        if isinstance(rec, p.LonLat):
            self._epoch_has_position = True
            self.held = (rec, stamp)
        else:
            out += self._reading(rec, stamp)
        if kind in (p.PacketType.SATELLITES, self.epoch_end):
            out += self._release()
        return out

    def flush(self) -> list[Reading]:
        """The line went quiet: the held position as a fix, judged on what its epoch brought.
        An epoch cut short like this teaches nothing about where epochs end."""
        out = self._release()
        self._last_type = 0
        return out

    def _release(self) -> list[Reading]:
        self._epoch_has_position = False
        if self.held is None:
            return []
        rec, stamp = self.held
        self.held = None
        return [self._fix(rec, stamp)]

    def _reading(self, rec: p.Packet, stamp: int) -> list[Reading]:
        s = self.settings
        if isinstance(rec, p.Satellites):
            self.satellites, self.satellites_stamp = rec, stamp
        elif isinstance(rec, p.GpsMotion):
            self.motion = rec
            c = math.radians(rec.course)
            return [VelocityReading(stamp, rec.speed * math.sin(c), rec.speed * math.cos(c))]
        elif isinstance(rec, p.Acceleration):
            self.accel = rec
        elif isinstance(rec, p.AngularVelocity):
            self.gyro = rec
        elif isinstance(rec, p.Angles) and s.orientation_source == 'angles':
            return [self._imu(rec.roll, rec.pitch, rec.yaw, stamp)]
        elif isinstance(rec, p.Quaternion) and s.orientation_source == 'quaternion':
            return [self._imu(*euler_from_quaternion(rec.w, rec.x, rec.y, rec.z), stamp)]
        elif isinstance(rec, p.MagneticField):
            return [MagReading(stamp, (rec.x, rec.y, rec.z))]
        elif isinstance(rec, p.UtcTime):
            t = rec.epoch_ns()
            return [] if t is None else [TimeReading(stamp, t)]
        return []

    def _fix(self, rec: p.LonLat, stamp: int) -> FixReading:
        s = self.settings
        sats = self.satellites
        recent = sats is not None and stamp - self.satellites_stamp <= s.satellite_timeout_s * 1e9
        enough = (sats.count >= s.min_satellites) if (recent and sats is not None) else sats is None
        valid = enough and not (rec.latitude == 0.0 and rec.longitude == 0.0)
        self.fix_status = FIX if valid else NO_FIX
        altitude = self.motion.height + s.geoid_separation_m if self.motion is not None else math.nan
        if recent and sats is not None and sats.hdop > 0:
            h, v = (sats.hdop * s.uere_m) ** 2, (sats.vdop * s.uere_m) ** 2
            cov, kind = _diag((h, h, v)), COV_APPROXIMATED
        else:
            cov, kind = (0.0,) * 9, COV_UNKNOWN
        return FixReading(stamp, rec.latitude, rec.longitude, altitude, self.fix_status, cov, kind)

    def _imu(self, roll: float, pitch: float, yaw_module: float, stamp: int) -> ImuReading:
        s = self.settings
        yaw = math.radians(s.yaw_zero_deg - s.declination_deg) + s.yaw_sign * yaw_module
        yaw = math.atan2(math.sin(yaw), math.cos(yaw))
        unknown = (-1.0,) + (0.0,) * 8  # REP 145: no such data
        gyro = (self.gyro.x, self.gyro.y, self.gyro.z) if self.gyro else (0.0, 0.0, 0.0)
        accel = (self.accel.x, self.accel.y, self.accel.z) if self.accel else (0.0, 0.0, 0.0)
        ov, gv, av = s.orientation_stddev**2, s.angular_velocity_stddev**2, s.linear_acceleration_stddev**2
        return ImuReading(
            stamp,
            quaternion_from_euler(roll, pitch, yaw),
            _diag((ov, ov, ov)),
            gyro,
            _diag((gv, gv, gv)) if self.gyro else unknown,
            accel,
            _diag((av, av, av)) if self.accel else unknown,
        )
