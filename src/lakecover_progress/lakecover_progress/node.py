"""``ros2 run lakecover_progress progress``: coverage progress along the real track, and replanning.

Subscribes gps/fix and imu/data (sensor-data QoS; the IMU tilts the footprint),
lakecover/path, lakecover/datum and lakecover/path_safe (transient-local). Publishes,
transient-local, lakecover/seen (nav_msgs/OccupancyGrid in map: times each cell was seen, −1
where there is no lakebed to survey), lakecover/progress (std_msgs/String, one JSON line) and lakecover/path_remaining
(nav_msgs/Path), and /diagnostics, at most every ``publish_period`` s and only when they
changed. The service ``~/replan`` (std_srvs/Trigger) plans the still-unseen cells from the
boat's position with the planner core and the planner's options (this node declares the
planner's parameters too), and publishes the new remainder; with ``replan_on_skip`` the same
happens once the boat has left behind a station the obstacle monitor dropped. Remap the
monitor's ``lakecover/path`` to ``lakecover/path_remaining`` and it follows the remainder.

With ``state_file`` the progress is written there every ``state_period`` s (when it changed)
and on shutdown, and a node that restarts carries on from it once it has the same plan, datum
and survey again (core/state.py); the same plan again from a restarted planner changes nothing.
"""

from __future__ import annotations

import sys
import threading
from typing import Any

from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy

from lakecover_common import ros
from lakecover_common.backend import RclpyBackend
from lakecover_common.errors import LakecoverError
from lakecover_common.messages import Pose2D, fix_fields, imu_orientation, path_poses
from lakecover_common.progress import Reporter
from lakecover_progress.core.mapgrid import MapGrid
from lakecover_progress.core.progress import NODE_PARAMS, PARAMS, Progress
from lakecover_progress.core.state import StateFile, capture, state_path, write
from lakecover_progress.messages import (
    DATUM_TOPIC,
    FIX_TOPIC,
    IMU_TOPIC,
    PATH_TOPIC,
    PROGRESS_TOPIC,
    REMAINING_TOPIC,
    SAFE_TOPIC,
    SEEN_TOPIC,
    diagnostics_msg,
    progress_msg,
    progress_text,
    remaining_msg,
    seen_msg,
)

NODE_NAME = 'lakecover_progress'
# sensor data (best effort), but a deeper queue: every fix counts toward a dwell; the
# qos_overrides parameters may make it reliable, for a driver or replay that offers that
FIX_QOS = QoSProfile(depth=100, reliability=ReliabilityPolicy.BEST_EFFORT)


def _topic(name: str) -> str:
    return name.lstrip('/')


REPLAN_STOP_WAIT = 3.0  # s the node's teardown waits for a running replan to give up (launch: SIGTERM at 5 s)


class _Stopping(Exception):
    """Raised inside a replan once the node's context is shut down: its plan would not be followed."""


class ProgressNode(Node):
    """Thin wrapper around :class:`Progress`."""

    def __init__(self) -> None:
        super().__init__(NODE_NAME)
        self._b = RclpyBackend()
        values = ros.declare(self, PARAMS + NODE_PARAMS)
        self._node_opts = {s.name: values.pop(s.name) for s in NODE_PARAMS}
        self._progress = Progress(values)
        self._frame = values['frame_id']
        self._grid: MapGrid | None = None
        self._lock = threading.Lock()
        self._write_lock = threading.Lock()  # the state file's writes, in the order of their snapshots
        self._replanning = False
        self._replan_done = threading.Condition(self._lock)  # notified when a replan ends
        self._published: tuple[Any, ...] | None = None
        self._seen_version = self._published_seen = -1
        self._skips_seen = 0
        path = state_path(self._node_opts['state_file'])
        log = self.get_logger()
        self._state = None if path is None else StateFile(path, log.info, log.warning)
        self._dirty = False  # something changed since the state file was written
        self._write_failed = False  # the last write failed (said once, until one succeeds)
        cls = self._b.msg_class
        ros.overridable_subscription(self, cls('sensor_msgs/msg/NavSatFix'), _topic(FIX_TOPIC), self._on_fix, FIX_QOS)
        ros.overridable_subscription(self, cls('sensor_msgs/msg/Imu'), _topic(IMU_TOPIC), self._on_imu, FIX_QOS)
        self.create_subscription(cls('nav_msgs/msg/Path'), _topic(PATH_TOPIC), self._on_path, ros.LATCHED_QOS)
        self.create_subscription(cls('nav_msgs/msg/Path'), _topic(SAFE_TOPIC), self._on_safe, ros.LATCHED_QOS)
        self.create_subscription(cls('sensor_msgs/msg/NavSatFix'), _topic(DATUM_TOPIC), self._on_datum, ros.LATCHED_QOS)
        self._seen_pub = self.create_publisher(cls('nav_msgs/msg/OccupancyGrid'), _topic(SEEN_TOPIC), ros.LATCHED_QOS)
        self._progress_pub = self.create_publisher(cls('std_msgs/msg/String'), _topic(PROGRESS_TOPIC), ros.LATCHED_QOS)
        self._remaining_pub = self.create_publisher(cls('nav_msgs/msg/Path'), _topic(REMAINING_TOPIC), ros.LATCHED_QOS)
        self._diag_pub = self.create_publisher(
            cls('diagnostic_msgs/msg/DiagnosticArray'), '/diagnostics', ros.DEFAULT_QOS
        )
        from std_srvs.srv import Trigger

        self.create_service(Trigger, '~/replan', self._on_replan, callback_group=MutuallyExclusiveCallbackGroup())
        self.create_timer(self._node_opts['publish_period'], self._publish)
        if self._state is not None:
            group = MutuallyExclusiveCallbackGroup()  # a write does not hold up the fixes
            self.create_timer(self._node_opts['state_period'], self._save, callback_group=group)

    def _on_datum(self, msg: Any) -> None:
        try:
            with self._lock:
                self._progress.on_datum(msg.latitude, msg.longitude, msg.altitude)
                self._grid = MapGrid.of(self._progress.frames)
                self._seen_version += 1
                self._changed()
        except LakecoverError as exc:
            self.get_logger().error(f'datum ignored: {exc}')

    def _on_path(self, msg: Any) -> None:
        with self._lock:
            self._frame = msg.header.frame_id or self._frame
            self._progress.on_path(path_poses(msg))
            self._changed()

    def _on_safe(self, msg: Any) -> None:
        with self._lock:
            self._progress.on_safe_path(path_poses(msg))
            self._dirty = True

    def _on_imu(self, msg: Any) -> None:
        with self._lock:
            self._progress.on_imu(*imu_orientation(msg))

    def _on_fix(self, msg: Any) -> None:
        with self._lock:
            p = self._progress
            before = p.totals['visited']
            p.on_fix(*fix_fields(msg))
            if p.options['mode'] == 'lines' or p.totals['visited'] != before:
                self._seen_version += 1
            dropped = p.totals['dropped']
            self._dirty = True
        if dropped > self._skips_seen and self._node_opts['replan_on_skip']:
            self._skips_seen = dropped
            threading.Thread(target=self._replan, name='replan', daemon=True).start()

    def _replan(self) -> tuple[bool, str]:
        """Plan the unseen rest and follow it; (success, message)."""
        with self._lock:
            if self._replanning:
                return False, 'a replan is already running'
            self._replanning = True
        try:
            with self._lock:
                request = self._progress.replan_request()
            plan = request.run(Reporter(self._say, self.get_logger().warning))  # counted steps: a line every few s
            poses = [Pose2D(float(x), float(y), 0.0) for x, y in plan.map_route]
            with self._lock:
                if not self.context.ok():
                    raise _Stopping
                self._progress.follow(poses)
                self._dirty = True
        except _Stopping:
            self.get_logger().info('replan abandoned: the node is stopping')
            return False, 'the node is stopping: replan abandoned'
        except LakecoverError as exc:
            return False, str(exc)
        finally:
            with self._lock:
                self._replanning = False
                self._replan_done.notify_all()
        text = f'replanned {plan.coverage.surveyed_cells} unseen cells: {plan.summary()}, {plan.survey_time_s:.0f} s'
        self.get_logger().info(text)
        with ros.unless_shut_down(self):
            self._publish()
        return True, text

    def _say(self, text: str) -> None:
        """A replan's progress lines: logged, and where a replan stops once the node is stopping."""
        if not self.context.ok():
            raise _Stopping
        self.get_logger().info(text)

    def _on_replan(self, _request: Any, response: Any) -> Any:
        """~/replan: the replan runs in a thread of its own, so that a stop answers at once
        instead of waiting the replan out (it gives up at its next progress line)."""
        answer: list[tuple[bool, str]] = []
        worker = threading.Thread(target=lambda: answer.append(self._replan()), name='replan', daemon=True)
        worker.start()
        while worker.is_alive() and self.context.ok():
            worker.join(0.1)
        if answer:
            response.success, response.message = answer[0]
        else:  # still running as the node stops, or raised (its traceback is in the log)
            stopping = not self.context.ok()
            response.success = False
            response.message = 'the node is stopping: replan abandoned' if stopping else 'the replan failed'
        return response

    def _changed(self) -> None:
        """After the plan or datum changed (under the lock): carry on from the state file the
        first time both are known; the skips done before then are not replanned again."""
        self._dirty = True
        if self._state is not None and self._state.resume(self._progress):
            self._skips_seen = self._progress.totals['dropped']
            self._seen_version += 1

    def _save(self, final: bool = False) -> None:
        """Write the state file if something changed (taken under the lock, written outside it);
        never before the file was looked at for a resume (it would be lost). One write at a time,
        each of a snapshot taken after the one before: the timer's write (its own thread) and the
        final one could otherwise finish in the other order and leave the older on disk."""
        with self._write_lock:
            with self._lock:
                if self._state is None or not self._state.tried or not (self._dirty or final):
                    return
                snap = capture(self._progress)
                self._dirty = False
            try:
                write(self._state.path, snap)
            except LakecoverError as exc:
                self._dirty = True
                if not self._write_failed:
                    self.get_logger().warning(f'{exc} (the progress goes on; tried again every state_period)')
                self._write_failed = True
                return
        if self._write_failed or final:
            self.get_logger().info(f'progress state written to {self._state.path}')
        self._write_failed = False

    def destroy_node(self) -> None:
        self._save(final=True)  # first: ros2 launch sends SIGTERM 5 s after SIGINT and SIGKILL 5 s later
        with self._lock:  # a replan sees the shut-down context at its next progress line
            self._replan_done.wait_for(lambda: not self._replanning, timeout=REPLAN_STOP_WAIT)
        self._save()  # again if a replan was followed meanwhile
        super().destroy_node()

    def _publish(self) -> None:
        with self._lock:
            p = self._progress
            if p.frames is None or not p.poses:
                return
            stamp = self.get_clock().now().nanoseconds
            remaining = p.remaining()
            state = (progress_text(p), tuple((q.x, q.y) for q in remaining))
            if state != self._published:
                self._published = state
                self._progress_pub.publish(progress_msg(self._b, p))
                self._remaining_pub.publish(remaining_msg(self._b, p, stamp, self._frame))
            if self._grid is not None and self._seen_version != self._published_seen:
                self._published_seen = self._seen_version
                self._seen_pub.publish(seen_msg(self._b, p, self._grid, stamp, self._frame))
            self._diag_pub.publish(diagnostics_msg(self._b, p, stamp))


def main(args: list[str] | None = None) -> int:
    return ros.spin(ProgressNode, NODE_NAME, args, threads=2)


if __name__ == '__main__':
    sys.exit(main())
