"""``ros2 run wit_gps_driver driver``: WitMotion GPS/IMU on a serial port → ROS topics.

Publishes gps/fix (NavSatFix), imu/data (Imu, REP 145), gps/vel (TwistStamped: linear.x east,
linear.y north, m/s), imu/mag (MagneticField, T), gps/time_reference (TimeReference) with
sensor-data QoS, optionally gps/raw (the bytes read), and /diagnostics. Parameters are read
at start-up; restart the driver to change them.
"""

from __future__ import annotations

import threading
from typing import Any

from rclpy.node import Node

from lakecover_common import ros
from lakecover_common.backend import RclpyBackend
from lakecover_common.messages import DIAG_ERROR, DIAG_OK, DIAG_WARN, diagnostic_array_msg
from wit_gps_driver.core.pipeline import PARAMS, WitPipeline, config_from
from wit_gps_driver.core.state import Reading
from wit_gps_driver.messages import (
    FIX_TOPIC,
    IMU_TOPIC,
    MAG_TOPIC,
    RAW_TOPIC,
    TIME_TOPIC,
    VEL_TOPIC,
    diagnostics_values,
    raw_message,
    reading_message,
)
from wit_gps_driver.serial_port import SerialReader

NODE_NAME = 'wit_gps_driver'
TYPES = {
    FIX_TOPIC: 'sensor_msgs/msg/NavSatFix',
    IMU_TOPIC: 'sensor_msgs/msg/Imu',
    VEL_TOPIC: 'geometry_msgs/msg/TwistStamped',
    MAG_TOPIC: 'sensor_msgs/msg/MagneticField',
    TIME_TOPIC: 'sensor_msgs/msg/TimeReference',
}


class WitGpsNode(Node):
    """Thin wrapper: serial bytes → :class:`WitPipeline` → publishers."""

    def __init__(self) -> None:
        super().__init__(NODE_NAME)
        self._backend = RclpyBackend()
        values = ros.declare(self, PARAMS)
        self._config, _ = config_from(values)
        self._pipeline = WitPipeline(self._config, values['baud'])
        self._lock = threading.Lock()
        cls = self._backend.msg_class
        self._pubs = {
            t: ros.overridable_publisher(self, cls(m), t.lstrip('/'), ros.SENSOR_QOS) for t, m in TYPES.items()
        }
        self._raw_pub = (
            ros.overridable_publisher(self, cls('std_msgs/msg/UInt8MultiArray'), RAW_TOPIC.lstrip('/'), ros.SENSOR_QOS)
            if values['publish_raw']
            else None
        )
        self._diag_pub = self.create_publisher(
            cls('diagnostic_msgs/msg/DiagnosticArray'), '/diagnostics', ros.DEFAULT_QOS
        )
        ros.fixed_after_start(self, 'driver')  # after the publishers (see its docstring)
        self._status = 'starting'
        self._last_good = 0
        self._port = values['port']
        self._reader = SerialReader(
            values['port'],
            values['baud'],
            self._on_data,
            self._on_status,
            reconnect_interval=values['reconnect_interval'],
            clock=lambda: self.get_clock().now().nanoseconds,
        )
        self.create_timer(1.0, self._publish_diagnostics)
        self.create_timer(self._pipeline.hold_ns / 2e9, self._flush)
        self._reader.start()

    def _on_data(self, data: bytes, stamp: int) -> None:
        with ros.unless_shut_down(self):
            if self._raw_pub is not None:
                self._raw_pub.publish(raw_message(self._backend, data))
            with self._lock:
                readings = self._pipeline.feed(data, stamp)
            self._publish(readings)

    def _flush(self) -> None:
        """Let a held position go once its epoch has gone quiet (see WitPipeline.flush)."""
        with self._lock:
            readings = self._pipeline.flush(self.get_clock().now().nanoseconds)
        self._publish(readings)

    def _publish(self, readings: list[Reading]) -> None:
        for r in readings:
            topic, msg = reading_message(self._backend, r, self._config.frames)
            self._pubs[topic].publish(msg)

    def _on_status(self, connected: bool, why: str) -> None:
        self._status = why
        if connected:  # one severity per logging call site (rclpy insists)
            self.get_logger().info(why)
        else:
            self.get_logger().warning(why)

    def _publish_diagnostics(self) -> None:
        with self._lock:
            s, st = self._pipeline.stream, self._pipeline.state
            rate = float(s.good - self._last_good)
            self._last_good = s.good
            sats = None if st.satellites is None else st.satellites.count
            values: dict[str, Any] = dict(
                diagnostics_values(s.good, s.bad, s.skipped, rate, st.fix_status, sats, self._reader.connected)
            )
            fix = st.fix_status
        level = DIAG_ERROR if not self._reader.connected else (DIAG_OK if rate > 0 and fix >= 0 else DIAG_WARN)
        message = self._status if level == DIAG_ERROR else ('fix' if fix >= 0 else 'no fix') + f', {rate:.0f} packets/s'
        stamp = self.get_clock().now().nanoseconds
        self._diag_pub.publish(
            diagnostic_array_msg(
                self._backend, stamp, [(f'{NODE_NAME}: {self._port}', self._port, level, message, values)]
            )
        )

    def destroy_node(self) -> None:
        self._reader.stop()
        super().destroy_node()


def main(args: list[str] | None = None) -> int:
    return ros.spin(WitGpsNode, NODE_NAME, args)


if __name__ == '__main__':
    raise SystemExit(main())
