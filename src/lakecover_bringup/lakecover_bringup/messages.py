"""Messages of either runtime (rclpy live, rosbags from a bag) → the preflight's observations."""

from __future__ import annotations

import math
from typing import Any

from dragonfly_radar_driver.messages import SCAN_TOPIC
from lakecover_bringup.core.preflight import Diagnostic, Fix, Observations
from lakecover_bringup.core.recording import DIAGNOSTICS_TOPIC
from lakecover_common.geodesy import Datum
from lakecover_common.gridmap import water_grid
from lakecover_common.messages import COVARIANCE_TYPE_UNKNOWN, path_poses, stamp_ns
from obstacle_monitor.messages import DATUM_TOPIC, NAVIGABLE_TOPIC, PATH_TOPIC, fix_data, imu_yaw, velocity
from wit_gps_driver.messages import FIX_TOPIC, IMU_TOPIC, VEL_TOPIC

# topic → message type the preflight listens to
TOPICS: dict[str, str] = {
    DIAGNOSTICS_TOPIC: 'diagnostic_msgs/msg/DiagnosticArray',
    FIX_TOPIC: 'sensor_msgs/msg/NavSatFix',
    VEL_TOPIC: 'geometry_msgs/msg/TwistStamped',
    IMU_TOPIC: 'sensor_msgs/msg/Imu',
    SCAN_TOPIC: 'sensor_msgs/msg/LaserScan',
    PATH_TOPIC: 'nav_msgs/msg/Path',
    DATUM_TOPIC: 'sensor_msgs/msg/NavSatFix',
    NAVIGABLE_TOPIC: 'nav_msgs/msg/OccupancyGrid',
}
LATCHED = (PATH_TOPIC, DATUM_TOPIC, NAVIGABLE_TOPIC)


def _level(value: Any) -> int:
    """A DiagnosticStatus level: rclpy gives ``bytes``, rosbags an ``int``."""
    return int.from_bytes(value, 'little') if isinstance(value, (bytes, bytearray)) else int(value)


def hdop(msg: Any, uere: float) -> float | None:
    """Horizontal DOP of a NavSatFix whose covariance is (HDOP·UERE)² (the WIT driver's), else None."""
    if int(msg.position_covariance_type) == COVARIANCE_TYPE_UNKNOWN:
        return None
    var = float(msg.position_covariance[0])
    return math.sqrt(var) / uere if var > 0 else None


def observe(obs: Observations, topic: str, msg: Any, stamp: int, uere: float) -> None:
    """Add one message received on ``topic`` at ``stamp`` ns; ``uere`` (m) is the GPS driver's."""
    obs.seen(stamp)
    if topic == DIAGNOSTICS_TOPIC:
        for s in msg.status:
            values = {str(kv.key): str(kv.value) for kv in s.values}
            obs.on_diagnostic(Diagnostic(str(s.name), _level(s.level), str(s.message), values, stamp))
    elif topic == FIX_TOPIC:
        fix_stamp, lat, lon, _valid = fix_data(msg)
        obs.on_fix(Fix(fix_stamp, lat, lon, int(msg.status.status), hdop(msg, uere)))
    elif topic == VEL_TOPIC:
        obs.velocities.append(velocity(msg))
    elif topic == IMU_TOPIC:
        yaw = imu_yaw(msg)
        if yaw is not None:
            obs.imu.append(yaw)
    elif topic == SCAN_TOPIC:
        obs.scans.append(stamp_ns(msg.header.stamp))
    elif topic == PATH_TOPIC:
        obs.path = path_poses(msg)
    elif topic == DATUM_TOPIC:
        altitude = float(msg.altitude)
        obs.datum = Datum(float(msg.latitude), float(msg.longitude), altitude if math.isfinite(altitude) else 0.0)
    elif topic == NAVIGABLE_TOPIC:
        obs.water = water_grid(msg)
