"""``ros2 run lakecover_bringup recorder``: every drive recorded into size-rotated rosbag2 MCAP bags.

Subscribes each topic of :data:`~lakecover_bringup.core.recording.RECORDED` with the QoS it is
published with and ``raw=True`` (the CDR bytes go to the bag unchanged), and publishes its
state on ``/diagnostics`` every second: ERROR once the disk-space floor has stopped it, WARN
when a message type is not installed (that topic is not recorded). Parameters are read at
start-up.
"""

from __future__ import annotations

from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from lakecover_bringup.core.recording import DIAGNOSTIC_NAME, NODE_NAME, PARAMS, RECORDED, DriveRecorder, RecordedTopic
from lakecover_common import ros
from lakecover_common.backend import RclpyBackend
from lakecover_common.errors import LakecoverError
from lakecover_common.messages import DIAG_ERROR, diagnostic_array_msg


def _qos(topic: RecordedTopic) -> QoSProfile:
    if topic.qos == 'latched':
        return ros.LATCHED_QOS
    reliability = ReliabilityPolicy.BEST_EFFORT if topic.qos == 'sensor' else ReliabilityPolicy.RELIABLE
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST,
        depth=topic.depth,
        reliability=reliability,
        durability=DurabilityPolicy.VOLATILE,
    )


class RecorderNode(Node):
    """Thin wrapper: raw subscriptions → :class:`DriveRecorder`; its status → /diagnostics."""

    def __init__(self) -> None:
        super().__init__(NODE_NAME)
        self._backend = RclpyBackend()
        values = ros.declare(self, PARAMS)
        self._recorder = DriveRecorder.from_params(values)
        self.missing: list[str] = []
        for topic in RECORDED:
            try:
                cls = self._backend.msg_class(topic.msgtype)
            except (ImportError, AttributeError, ValueError, LakecoverError) as exc:
                self.missing.append(topic.name)
                self.get_logger().warning(f'not recording {topic.name}: {topic.msgtype} unavailable ({exc})')
                continue
            self.create_subscription(
                cls,
                topic.name,
                lambda data, t=topic: self._on_message(t, data),
                _qos(topic),
                raw=True,
            )
        self._diag_pub = self.create_publisher(
            self._backend.msg_class('diagnostic_msgs/msg/DiagnosticArray'), '/diagnostics', ros.DEFAULT_QOS
        )
        ros.fixed_after_start(self, 'recorder')
        self._reported_stop = False
        self.create_timer(1.0, self._publish_diagnostics)
        self.get_logger().info(f'recording {len(RECORDED) - len(self.missing)} topics into {self._recorder.folder}')

    def _on_message(self, topic: RecordedTopic, data: bytes) -> None:
        self._recorder.write(topic.name, topic.msgtype, data, self.get_clock().now().nanoseconds)

    def _publish_diagnostics(self) -> None:
        st = self._recorder.status(self.missing)
        if st.level == DIAG_ERROR and not self._reported_stop:
            self._reported_stop = True
            self.get_logger().error(st.message)
        stamp = self.get_clock().now().nanoseconds
        status = (DIAGNOSTIC_NAME, str(self._recorder.folder), st.level, st.message, st.values)
        self._diag_pub.publish(diagnostic_array_msg(self._backend, stamp, [status]))

    def destroy_node(self) -> None:
        self._recorder.close()
        super().destroy_node()


def main(args: list[str] | None = None) -> int:
    return ros.spin(RecorderNode, NODE_NAME, args)


if __name__ == '__main__':
    raise SystemExit(main())
