"""Readings → ROS messages for both runtimes (rclpy live, rosbags for bags and tests)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from lakecover_common.backend import MessageBackend
from lakecover_common.messages import header, navsatfix_msg, time_msg
from wit_gps_driver.core.state import FixReading, ImuReading, MagReading, Reading, TimeReading, VelocityReading

FIX_TOPIC = '/gps/fix'
IMU_TOPIC = '/imu/data'
VEL_TOPIC = '/gps/vel'
MAG_TOPIC = '/imu/mag'
TIME_TOPIC = '/gps/time_reference'
RAW_TOPIC = '/gps/raw'


@dataclass(frozen=True)
class Frames:
    """Frame ids of the published messages (REP 105: sensors in their own link frames)."""

    gps: str = 'gps'
    imu: str = 'imu_link'
    time_source: str = 'gps'


def _vec(backend: MessageBackend, v: tuple[float, float, float]) -> Any:
    return backend.new('geometry_msgs/msg/Vector3', x=float(v[0]), y=float(v[1]), z=float(v[2]))


def reading_message(backend: MessageBackend, r: Reading, frames: Frames) -> tuple[str, Any]:
    """(topic, message) of one reading."""
    if isinstance(r, FixReading):
        msg = navsatfix_msg(
            backend,
            r.stamp,
            frames.gps,
            latitude=r.latitude,
            longitude=r.longitude,
            altitude=r.altitude,
            status=r.status,
            covariance=r.covariance,
            covariance_type=r.covariance_type,
        )
        return FIX_TOPIC, msg
    if isinstance(r, ImuReading):
        x, y, z, w = r.orientation
        msg = backend.new(
            'sensor_msgs/msg/Imu',
            header=header(backend, r.stamp, frames.imu),
            orientation=backend.new('geometry_msgs/msg/Quaternion', x=float(x), y=float(y), z=float(z), w=float(w)),
            orientation_covariance=backend.array('float64', r.orientation_covariance),
            angular_velocity=_vec(backend, r.angular_velocity),
            angular_velocity_covariance=backend.array('float64', r.angular_velocity_covariance),
            linear_acceleration=_vec(backend, r.linear_acceleration),
            linear_acceleration_covariance=backend.array('float64', r.linear_acceleration_covariance),
        )
        return IMU_TOPIC, msg
    if isinstance(r, VelocityReading):
        twist = backend.new(
            'geometry_msgs/msg/Twist',
            linear=_vec(backend, (r.east, r.north, 0.0)),
            angular=_vec(backend, (0.0, 0.0, 0.0)),
        )
        return VEL_TOPIC, backend.new(
            'geometry_msgs/msg/TwistStamped', header=header(backend, r.stamp, frames.gps), twist=twist
        )
    if isinstance(r, MagReading):
        return MAG_TOPIC, backend.new(
            'sensor_msgs/msg/MagneticField',
            header=header(backend, r.stamp, frames.imu),
            magnetic_field=_vec(backend, r.field),
            magnetic_field_covariance=backend.array('float64', (0.0,) * 9),
        )
    if isinstance(r, TimeReading):
        return TIME_TOPIC, backend.new(
            'sensor_msgs/msg/TimeReference',
            header=header(backend, r.stamp, ''),
            time_ref=time_msg(backend, r.time_ref),
            source=frames.time_source,
        )
    raise TypeError(type(r).__name__)


def raw_message(backend: MessageBackend, data: bytes) -> Any:
    """The bytes read from the port, as std_msgs/UInt8MultiArray (for re-decoding later)."""
    return backend.new('std_msgs/msg/UInt8MultiArray', data=backend.array('uint8', data))


def raw_bytes(msg: Any) -> bytes:
    """The bytes of a raw message of either runtime."""
    return bytes(bytearray(msg.data))


def reading_json(r: Reading) -> dict[str, Any]:
    """A reading as a JSON-able dict (for ``--jsonl``)."""
    out: dict[str, Any] = {'type': type(r).__name__}
    out.update({k: (list(v) if isinstance(v, tuple) else v) for k, v in vars(r).items()})
    return out


def diagnostics_values(
    good: int, bad: int, skipped: int, rate_hz: float, fix_status: int, satellites: int | None, connected: bool
) -> Mapping[str, object]:
    """Key/values of the driver's diagnostic status."""
    return {
        'connected': connected,
        'packets': good,
        'checksum_errors': bad,
        'bytes_skipped': skipped,
        'packet_rate_hz': f'{rate_hz:.1f}',
        'fix': 'yes' if fix_status >= 0 else 'no',
        'satellites': '?' if satellites is None else satellites,
    }
