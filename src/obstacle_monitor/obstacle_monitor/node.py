"""``ros2 run obstacle_monitor monitor``: fuse radar and GPS/IMU, republish the path around obstacles.

Subscribes lakecover/path and lakecover/datum (transient-local), radar/scan, gps/fix, imu/data
and gps/vel (sensor-data QoS); publishes lakecover/path_safe (transient-local) whenever it
changes, obstacle_monitor/stop (std_msgs/Bool), obstacle_monitor/markers, /diagnostics, the
boat in the map frame on /tf (each scan with a pose) and the radar mount on /tf_static.
"""

from __future__ import annotations

from typing import Any

from rclpy.node import Node

from lakecover_common import ros
from lakecover_common.backend import RclpyBackend
from lakecover_common.errors import LakecoverError
from lakecover_common.gridmap import water_grid
from lakecover_common.messages import DIAG_OK, DIAG_WARN, diagnostic_array_msg, path_poses, stamp_ns
from obstacle_monitor import messages as om
from obstacle_monitor.core.monitor import PARAMS, Monitor, Update

NODE_NAME = 'obstacle_monitor'


class MonitorNode(Node):
    """Thin wrapper around :class:`Monitor`."""

    def __init__(self) -> None:
        super().__init__(NODE_NAME)
        self._b = RclpyBackend()
        self._monitor = Monitor.from_params(ros.declare(self, PARAMS))
        self._plan: Any = None  # the lakecover/path message the safe path is made from
        self._update: Update | None = None
        cls = self._b.msg_class

        def topic(name: str) -> str:
            return name.lstrip('/')

        self.create_subscription(cls('nav_msgs/msg/Path'), topic(om.PATH_TOPIC), self._on_path, ros.LATCHED_QOS)
        self.create_subscription(
            cls('nav_msgs/msg/OccupancyGrid'), topic(om.NAVIGABLE_TOPIC), self._on_water, ros.LATCHED_QOS
        )
        inputs = [
            (om.DATUM_TOPIC, 'sensor_msgs/msg/NavSatFix', ros.LATCHED_QOS),
            (om.SCAN_TOPIC, 'sensor_msgs/msg/LaserScan', ros.SENSOR_QOS),
            (om.FIX_TOPIC, 'sensor_msgs/msg/NavSatFix', ros.SENSOR_QOS),
            (om.IMU_TOPIC, 'sensor_msgs/msg/Imu', ros.SENSOR_QOS),
            (om.VEL_TOPIC, 'geometry_msgs/msg/TwistStamped', ros.SENSOR_QOS),
        ]
        for name, msgtype, qos in inputs:
            ros.overridable_subscription(
                self, cls(msgtype), topic(name), lambda msg, name=name: self._on_input(name, msg), qos
            )
        self._safe_pub = self.create_publisher(cls('nav_msgs/msg/Path'), topic(om.SAFE_TOPIC), ros.LATCHED_QOS)
        self._stop_pub = self.create_publisher(cls('std_msgs/msg/Bool'), topic(om.STOP_TOPIC), ros.DEFAULT_QOS)
        self._markers_pub = self.create_publisher(
            cls('visualization_msgs/msg/MarkerArray'), topic(om.MARKERS_TOPIC), ros.DEFAULT_QOS
        )
        self._diag_pub = self.create_publisher(
            cls('diagnostic_msgs/msg/DiagnosticArray'), '/diagnostics', ros.DEFAULT_QOS
        )
        tf = 'tf2_msgs/msg/TFMessage'
        self._tf_pub = ros.optional_publisher(self, self._b, tf, om.TF_TOPIC, ros.TF_QOS)
        static = ros.optional_publisher(self, self._b, tf, om.TF_STATIC_TOPIC, ros.LATCHED_QOS)
        if static is not None:
            static.publish(om.mount_tf_msg(self._b, self._monitor, self.get_clock().now().nanoseconds))
        self.create_timer(1.0, self._publish_diagnostics)

    def _on_path(self, msg: Any) -> None:
        self._plan = msg
        self._monitor.on_path(path_poses(msg))
        self._publish_safe(stamp_ns(msg.header.stamp))

    def _publish_safe(self, stamp: int) -> None:
        self._safe_pub.publish(om.safe_path_msg(self._b, self._monitor, self._plan, stamp))

    def _on_water(self, msg: Any) -> None:
        try:
            safe = self._monitor.on_water(water_grid(msg))
        except LakecoverError as exc:
            self.get_logger().error(f'navigable grid ignored: {exc}')
            return
        if safe is not None:
            self._publish_safe(stamp_ns(msg.header.stamp))

    def _on_input(self, topic: str, msg: Any) -> None:
        try:
            up = om.apply_input(self._monitor, topic, msg)
        except LakecoverError as exc:
            self.get_logger().error(str(exc))
            return
        if up is None:
            return
        stamp = stamp_ns(msg.header.stamp)
        self._update = up
        if up.pose is not None and self._tf_pub is not None:
            self._tf_pub.publish(om.boat_tf_msg(self._b, self._monitor, stamp, om.map_frame(self._plan), up.pose))
        if up.path_safe is not None:
            self._publish_safe(stamp)
            skipped = [self._monitor.path[i] for i in up.skipped]
            self._markers_pub.publish(
                om.markers_msg(
                    self._b, stamp, om.map_frame(self._plan), up.obstacles, self._monitor.options['clearance'], skipped
                )
            )
        self._stop_pub.publish(om.bool_msg(self._b, up.stop))

    def _publish_diagnostics(self) -> None:
        if self._update is None:
            status = (NODE_NAME, NODE_NAME, DIAG_WARN, 'no radar scan yet', {})
        else:
            ok, text, values = self._monitor.status(self._update)
            status = (NODE_NAME, NODE_NAME, DIAG_OK if ok else DIAG_WARN, text, values)
        stamp = self.get_clock().now().nanoseconds
        self._diag_pub.publish(diagnostic_array_msg(self._b, stamp, [status]))


def main(args: list[str] | None = None) -> int:
    return ros.spin(MonitorNode, NODE_NAME, args)


if __name__ == '__main__':
    raise SystemExit(main())
