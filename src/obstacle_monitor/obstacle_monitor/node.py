"""``ros2 run obstacle_monitor monitor``: fuse radar and GPS/IMU, republish the path around obstacles.

Subscribes lakecover/path and lakecover/datum (transient-local), radar/scan, gps/fix, imu/data
and gps/vel (sensor-data QoS); publishes lakecover/path_safe (transient-local) whenever it
changes, obstacle_monitor/stop (std_msgs/Bool), obstacle_monitor/markers and /diagnostics.
"""

from __future__ import annotations

from typing import Any

from rclpy.node import Node

from lakecover_common import ros
from lakecover_common.backend import RclpyBackend
from lakecover_common.errors import LakecoverError
from lakecover_common.messages import DIAG_OK, DIAG_WARN, diagnostic_array_msg, path_msg, path_poses, stamp_ns
from obstacle_monitor.core.monitor import PARAMS, Monitor
from obstacle_monitor.messages import (
    DATUM_TOPIC,
    FIX_TOPIC,
    IMU_TOPIC,
    MARKERS_TOPIC,
    PATH_TOPIC,
    SAFE_TOPIC,
    SCAN_TOPIC,
    STOP_TOPIC,
    VEL_TOPIC,
    bool_msg,
    fix_data,
    imu_yaw,
    markers_msg,
    scan_data,
    velocity,
)

NODE_NAME = 'obstacle_monitor'


class MonitorNode(Node):
    """Thin wrapper around :class:`Monitor`."""

    def __init__(self) -> None:
        super().__init__(NODE_NAME)
        self._b = RclpyBackend()
        self._monitor = Monitor.from_params(ros.declare(self, PARAMS))
        self._frame = 'map'
        self._stale = True
        cls = self._b.msg_class

        def topic(name: str) -> str:
            return name.lstrip('/')

        self.create_subscription(cls('nav_msgs/msg/Path'), topic(PATH_TOPIC), self._on_path, ros.LATCHED_QOS)
        self.create_subscription(cls('sensor_msgs/msg/NavSatFix'), topic(DATUM_TOPIC), self._on_datum, ros.LATCHED_QOS)
        self.create_subscription(cls('sensor_msgs/msg/LaserScan'), topic(SCAN_TOPIC), self._on_scan, ros.SENSOR_QOS)
        self.create_subscription(cls('sensor_msgs/msg/NavSatFix'), topic(FIX_TOPIC), self._on_fix, ros.SENSOR_QOS)
        self.create_subscription(cls('sensor_msgs/msg/Imu'), topic(IMU_TOPIC), self._on_imu, ros.SENSOR_QOS)
        self.create_subscription(cls('geometry_msgs/msg/TwistStamped'), topic(VEL_TOPIC), self._on_vel, ros.SENSOR_QOS)
        self._safe_pub = self.create_publisher(cls('nav_msgs/msg/Path'), topic(SAFE_TOPIC), ros.LATCHED_QOS)
        self._stop_pub = self.create_publisher(cls('std_msgs/msg/Bool'), topic(STOP_TOPIC), ros.DEFAULT_QOS)
        self._markers_pub = self.create_publisher(
            cls('visualization_msgs/msg/MarkerArray'), topic(MARKERS_TOPIC), ros.DEFAULT_QOS
        )
        self._diag_pub = self.create_publisher(
            cls('diagnostic_msgs/msg/DiagnosticArray'), '/diagnostics', ros.DEFAULT_QOS
        )
        self.create_timer(1.0, self._publish_diagnostics)

    def _on_datum(self, msg: Any) -> None:
        try:
            self._monitor.on_datum(msg.latitude, msg.longitude, msg.altitude)
        except LakecoverError as exc:
            self.get_logger().error(str(exc))

    def _on_path(self, msg: Any) -> None:
        self._frame = msg.header.frame_id or self._frame
        safe = self._monitor.on_path(path_poses(msg))
        self._safe_pub.publish(path_msg(self._b, stamp_ns(msg.header.stamp), self._frame, safe))

    def _on_fix(self, msg: Any) -> None:
        self._monitor.tracker.on_fix(*fix_data(msg))

    def _on_imu(self, msg: Any) -> None:
        yaw = imu_yaw(msg)
        if yaw is not None:
            self._monitor.tracker.on_imu_yaw(*yaw)

    def _on_vel(self, msg: Any) -> None:
        self._monitor.tracker.on_velocity(*velocity(msg))

    def _on_scan(self, msg: Any) -> None:
        scan = scan_data(msg)
        up = self._monitor.on_scan(scan)
        self._stale = up.pose_stale
        if up.path_safe is not None:
            self._safe_pub.publish(path_msg(self._b, scan.stamp, self._frame, up.path_safe))
            skipped = [self._monitor.path[i] for i in up.skipped]
            self._markers_pub.publish(
                markers_msg(self._b, scan.stamp, self._frame, up.obstacles, self._monitor.options['clearance'], skipped)
            )
        self._stop_pub.publish(bool_msg(self._b, up.stop))

    def _publish_diagnostics(self) -> None:
        m = self._monitor
        values = {
            'pose_stale': self._stale,
            'path_poses': len(m.path),
            'safe_poses': len(m.safe),
            'skipped_stations': len(m.result.skipped),
            'scans_without_pose': m.stale_scans,
        }
        level, text = (DIAG_WARN, 'pose stale: holding the path') if self._stale else (DIAG_OK, 'tracking')
        stamp = self.get_clock().now().nanoseconds
        self._diag_pub.publish(diagnostic_array_msg(self._b, stamp, [(NODE_NAME, NODE_NAME, level, text, values)]))


def main(args: list[str] | None = None) -> None:
    ros.spin(MonitorNode, args)


if __name__ == '__main__':
    main()
