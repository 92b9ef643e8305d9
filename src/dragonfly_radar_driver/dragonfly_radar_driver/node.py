"""``ros2 run dragonfly_radar_driver driver``: DragonFly radar CAN frames → scan and targets.

Publishes radar/scan (sensor_msgs/LaserScan) and radar/targets (radar_msgs/RadarScan) with
sensor-data QoS, one each per closed cycle, optionally radar/can_frames (can_msgs/Frame), and
/diagnostics. Frames come from a python-can bus, or from a can_msgs/Frame topic (behind
ros2_socketcan) with ``interface: topic``. Parameters are read at start-up.

Without radar_msgs (or can_msgs) installed the driver still runs: it warns once and leaves out
radar/targets (or radar/can_frames); ``interface: topic`` needs can_msgs and stops with one error
line and exit code 2 without it.
"""

from __future__ import annotations

import threading
from typing import Any

from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy

from dragonfly_radar_driver.core.pipeline import PARAMS, assembler, config_from
from dragonfly_radar_driver.messages import (
    FRAMES_TOPIC,
    SCAN_TOPIC,
    TARGETS_TOPIC,
    frame_fields,
    frame_msg,
    scan_msg,
    targets_msg,
)
from lakecover_common import ros
from lakecover_common.backend import RclpyBackend
from lakecover_common.messages import DIAG_ERROR, DIAG_OK, DIAG_WARN, diagnostic_array_msg

NODE_NAME = 'dragonfly_radar_driver'
FRAME_QOS = QoSProfile(depth=256, reliability=ReliabilityPolicy.BEST_EFFORT)  # a cycle is 64 frames


class RadarNode(Node):
    """Thin wrapper: frames → :class:`CycleAssembler` → publishers."""

    def __init__(self) -> None:
        super().__init__(NODE_NAME)
        self._backend = RclpyBackend()
        self._config, values = config_from(ros.declare(self, PARAMS))
        self._asm = assembler(self._config)
        self._lock = threading.Lock()
        self._timeouts = 0
        self._bus_errors = 0
        self._was_overdue = False
        self._status = 'starting'
        self._last_cycles = 0
        cls = self._backend.msg_class
        self._scan_pub = ros.overridable_publisher(
            self, cls('sensor_msgs/msg/LaserScan'), SCAN_TOPIC.lstrip('/'), ros.SENSOR_QOS
        )
        b = self._backend
        self._targets_pub = ros.optional_publisher(self, b, 'radar_msgs/msg/RadarScan', TARGETS_TOPIC, ros.SENSOR_QOS)
        self._frames_pub = None
        if values['publish_frames']:
            self._frames_pub = ros.optional_publisher(self, b, 'can_msgs/msg/Frame', FRAMES_TOPIC, FRAME_QOS)
        self._diag_pub = self.create_publisher(
            cls('diagnostic_msgs/msg/DiagnosticArray'), '/diagnostics', ros.DEFAULT_QOS
        )
        ros.fixed_after_start(self, 'driver')  # after the publishers (see its docstring)
        self._reader = None
        if values['interface'] == 'topic':
            self.create_subscription(cls('can_msgs/msg/Frame'), values['frames_topic'], self._on_frame_msg, FRAME_QOS)
            self._status = f'listening on {values["frames_topic"]}'
        else:
            from dragonfly_radar_driver.can_bus import CanReader

            self._reader = CanReader(
                values['interface'],
                values['channel'],
                values['bitrate'],
                self._on_frame,
                self._on_status,
                tty_baudrate=values['tty_baudrate'],
                reconnect_interval=values['reconnect_interval'],
                clock=lambda: self.get_clock().now().nanoseconds,
            )
            self._reader.start()
        self.create_timer(self._config.cycle_timeout / 3, self._check_cycle)
        self.create_timer(1.0, self._publish_diagnostics)

    def _on_frame_msg(self, msg: Any) -> None:
        fields = frame_fields(msg)
        if fields is not None:
            self._on_frame(fields[0], fields[1], self.get_clock().now().nanoseconds)

    def _on_frame(self, can_id: int, data: bytes, stamp: int) -> None:
        with self._lock:
            cycle = self._asm.feed(can_id, data, stamp)
        frame_id = self._config.frame_id
        with ros.unless_shut_down(self):
            if self._frames_pub is not None and self._asm.slot_of(can_id) is not None:
                self._frames_pub.publish(frame_msg(self._backend, can_id, data, stamp, frame_id))
            if cycle is not None:
                self._scan_pub.publish(scan_msg(self._backend, cycle, self._config.scan, frame_id))
                if self._targets_pub is not None:
                    self._targets_pub.publish(targets_msg(self._backend, cycle, self._config.scan, frame_id))

    def _on_status(self, connected: bool, why: str) -> None:
        self._status = why
        if not connected:
            self._bus_errors += 1
        if connected:  # one severity per logging call site (rclpy insists)
            self.get_logger().info(why)
        else:
            self.get_logger().warning(why)

    def _check_cycle(self) -> None:
        with self._lock:
            overdue = self._asm.overdue(self.get_clock().now().nanoseconds)
        if overdue and not self._was_overdue:
            self._timeouts += 1
            self.get_logger().warning(f'no radar cycle within {self._config.cycle_timeout * 1000:.0f} ms')
        self._was_overdue = overdue

    def _publish_diagnostics(self) -> None:
        with self._lock:
            a = self._asm
            rate = float(a.cycles - self._last_cycles)
            self._last_cycles = a.cycles
            values = {
                'cycles': a.cycles,
                'cycle_rate_hz': f'{rate:.1f}',
                'incomplete_cycles': a.incomplete,
                'foreign_frames': a.foreign,
                'cycle_timeouts': self._timeouts,
                'bus_errors': self._bus_errors,
                'bus_connected': 'topic' if self._reader is None else self._reader.connected,
            }
        lost = self._reader is not None and not self._reader.connected
        level = DIAG_ERROR if lost else (DIAG_WARN if self._was_overdue else DIAG_OK)
        message = self._status if lost else ('no cycles' if self._was_overdue else f'{rate:.0f} cycles/s')
        stamp = self.get_clock().now().nanoseconds
        self._diag_pub.publish(
            diagnostic_array_msg(
                self._backend,
                stamp,
                [(f'{NODE_NAME}: radar {self._config.radar_id}', NODE_NAME, level, message, values)],
            )
        )

    def destroy_node(self) -> None:
        if self._reader is not None:
            self._reader.stop()
        super().destroy_node()


def main(args: list[str] | None = None) -> int:
    return ros.spin(RadarNode, NODE_NAME, args)


if __name__ == '__main__':
    raise SystemExit(main())
