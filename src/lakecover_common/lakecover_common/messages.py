"""Builders for the standard messages several packages publish (REP 103/105 conventions).

Each takes a :class:`~lakecover_common.backend.MessageBackend`, so the same code serves rclpy
and rosbags. Stamps are integer nanoseconds since the epoch.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from lakecover_common.backend import MessageBackend

NS_PER_S = 1_000_000_000

# diagnostic_msgs/DiagnosticStatus levels
DIAG_OK, DIAG_WARN, DIAG_ERROR, DIAG_STALE = 0, 1, 2, 3
# sensor_msgs/NavSatStatus and NavSatFix constants
STATUS_NO_FIX, STATUS_FIX, STATUS_SBAS_FIX, STATUS_GBAS_FIX = -1, 0, 1, 2
SERVICE_GPS = 1
COVARIANCE_TYPE_UNKNOWN, COVARIANCE_TYPE_APPROXIMATED = 0, 1
COVARIANCE_TYPE_DIAGONAL_KNOWN, COVARIANCE_TYPE_KNOWN = 2, 3


def time_msg(backend: MessageBackend, stamp_ns: int) -> Any:
    """builtin_interfaces/Time from nanoseconds."""
    sec, nanosec = divmod(int(stamp_ns), NS_PER_S)
    return backend.new('builtin_interfaces/msg/Time', sec=sec, nanosec=nanosec)


def stamp_ns(stamp: Any) -> int:
    """Nanoseconds from a builtin_interfaces/Time of either runtime."""
    return int(stamp.sec) * NS_PER_S + int(stamp.nanosec)


def header(backend: MessageBackend, stamp: int, frame_id: str) -> Any:
    """std_msgs/Header."""
    return backend.new('std_msgs/msg/Header', stamp=time_msg(backend, stamp), frame_id=str(frame_id))


def yaw_quaternion(backend: MessageBackend, yaw: float) -> Any:
    """geometry_msgs/Quaternion for a rotation of ``yaw`` rad about +z (ENU, CCW from east)."""
    half = 0.5 * float(yaw)
    return backend.new('geometry_msgs/msg/Quaternion', x=0.0, y=0.0, z=math.sin(half), w=math.cos(half))


def quaternion_yaw(q: Any) -> float:
    """Yaw (rad, about +z) of a geometry_msgs/Quaternion of either runtime."""
    x, y, z, w = float(q.x), float(q.y), float(q.z), float(q.w)
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


@dataclass(frozen=True)
class Pose2D:
    """A planar pose in a frame: metres east/north (x, y) and yaw in rad (CCW from x)."""

    x: float
    y: float
    yaw: float


def path_msg(backend: MessageBackend, stamp: int, frame_id: str, poses: Sequence[Pose2D]) -> Any:
    """nav_msgs/Path of PoseStamped at z = 0, every pose stamped like the path."""
    items = [
        backend.new(
            'geometry_msgs/msg/PoseStamped',
            header=header(backend, stamp, frame_id),
            pose=backend.new(
                'geometry_msgs/msg/Pose',
                position=backend.new('geometry_msgs/msg/Point', x=float(p.x), y=float(p.y), z=0.0),
                orientation=yaw_quaternion(backend, p.yaw),
            ),
        )
        for p in poses
    ]
    return backend.new('nav_msgs/msg/Path', header=header(backend, stamp, frame_id), poses=items)


def path_poses(msg: Any) -> list[Pose2D]:
    """The planar poses of a nav_msgs/Path of either runtime."""
    return [
        Pose2D(float(p.pose.position.x), float(p.pose.position.y), quaternion_yaw(p.pose.orientation))
        for p in msg.poses
    ]


def navsatfix_msg(
    backend: MessageBackend,
    stamp: int,
    frame_id: str,
    *,
    latitude: float,
    longitude: float,
    altitude: float,
    status: int = STATUS_FIX,
    service: int = SERVICE_GPS,
    covariance: Sequence[float] = (0.0,) * 9,
    covariance_type: int = COVARIANCE_TYPE_UNKNOWN,
) -> Any:
    """sensor_msgs/NavSatFix (degrees, metres above the WGS 84 ellipsoid, covariance in m²)."""
    return backend.new(
        'sensor_msgs/msg/NavSatFix',
        header=header(backend, stamp, frame_id),
        status=backend.new('sensor_msgs/msg/NavSatStatus', status=int(status), service=int(service)),
        latitude=float(latitude),
        longitude=float(longitude),
        altitude=float(altitude),
        position_covariance=backend.array('float64', covariance),
        position_covariance_type=int(covariance_type),
    )


def fix_fields(msg: Any) -> tuple[int, float, float, bool]:
    """(stamp ns, latitude, longitude, valid) of a NavSatFix of either runtime: valid means
    STATUS_FIX or better."""
    return stamp_ns(msg.header.stamp), float(msg.latitude), float(msg.longitude), int(msg.status.status) >= 0


def imu_orientation(msg: Any) -> tuple[int, tuple[float, float, float, float] | None]:
    """(stamp ns, orientation quaternion x, y, z, w) of an Imu of either runtime; None for the
    orientation when the IMU gives none (REP 145: orientation_covariance[0] = −1)."""
    if float(msg.orientation_covariance[0]) == -1.0:
        return stamp_ns(msg.header.stamp), None
    o = msg.orientation
    return stamp_ns(msg.header.stamp), (float(o.x), float(o.y), float(o.z), float(o.w))


def diagnostic_array_msg(
    backend: MessageBackend,
    stamp: int,
    statuses: Sequence[tuple[str, str, int, str, Mapping[str, object]]],
) -> Any:
    """diagnostic_msgs/DiagnosticArray from (name, hardware_id, level, message, values)."""
    items = [
        backend.new(
            'diagnostic_msgs/msg/DiagnosticStatus',
            level=backend.byte(level),
            name=str(name),
            message=str(message),
            hardware_id=str(hardware_id),
            values=[backend.new('diagnostic_msgs/msg/KeyValue', key=str(k), value=str(v)) for k, v in values.items()],
        )
        for name, hardware_id, level, message, values in statuses
    ]
    return backend.new('diagnostic_msgs/msg/DiagnosticArray', header=header(backend, stamp, ''), status=items)
