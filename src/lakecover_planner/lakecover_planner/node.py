"""``ros2 run lakecover_planner plan``: plans on start-up and whenever a parameter changes.

Publishes ``lakecover/path`` (nav_msgs/Path), ``lakecover/datum`` (sensor_msgs/NavSatFix,
the geodetic origin of the map frame) and ``lakecover/navigable`` (nav_msgs/OccupancyGrid,
where the boat may go), all transient-local, and the coverage report on
``/diagnostics``. Planning runs in a worker thread so parameter services stay responsive; a
parameter change while planning abandons that plan (at its next progress line) and plans
again with the new values, so a stale plan is never published.
"""

from __future__ import annotations

import threading
from typing import Any

from rclpy.node import Node

from lakecover_common import ros
from lakecover_common.backend import RclpyBackend
from lakecover_common.errors import LakecoverError
from lakecover_common.messages import DIAG_ERROR, diagnostic_array_msg
from lakecover_common.progress import Reporter
from lakecover_planner.core.lines.plan import LinesPlan
from lakecover_planner.core.planner import PARAMS, Plan, make_plan
from lakecover_planner.messages import DIAGNOSTIC_NAME, plan_datum, plan_diagnostics, plan_navigable, plan_path

NODE_NAME = 'lakecover_planner'


PLAN_STOP_WAIT = 3.0  # s the teardown waits for a plan to give up (ros2 launch: SIGTERM at 5 s, SIGKILL at 10 s)


class _Abandoned(Exception):
    """Raised inside a plan whose parameters changed meanwhile, or whose node is stopping."""


class PlannerNode(Node):
    """Thin wrapper: parameters in, plan messages out; all planning is in the core."""

    def __init__(self) -> None:
        super().__init__(NODE_NAME)
        self._backend = RclpyBackend()
        ros.declare(self, PARAMS)
        cls = self._backend.msg_class
        self._path_pub = self.create_publisher(cls('nav_msgs/msg/Path'), 'lakecover/path', ros.LATCHED_QOS)
        self._datum_pub = self.create_publisher(cls('sensor_msgs/msg/NavSatFix'), 'lakecover/datum', ros.LATCHED_QOS)
        self._water_pub = self.create_publisher(
            cls('nav_msgs/msg/OccupancyGrid'), 'lakecover/navigable', ros.LATCHED_QOS
        )
        self._diag_pub = self.create_publisher(
            cls('diagnostic_msgs/msg/DiagnosticArray'), '/diagnostics', ros.DEFAULT_QOS
        )
        self._lock = threading.Lock()
        self._pending = True
        self._generation = 0  # counts parameter changes; a plan of an older one is abandoned
        self._stopping = threading.Event()
        self._worker: threading.Thread | None = None
        self._diagnostics: Any = None
        self.add_post_set_parameters_callback(self._on_parameters_set)
        self.create_timer(1.0, self._tick)

    def _on_parameters_set(self, _params: list[Any]) -> None:
        with self._lock:
            self._pending = True
            self._generation += 1

    def _tick(self) -> None:
        with self._lock:
            if self._pending and (self._worker is None or not self._worker.is_alive()):
                self._pending = False
                values = ros.current(self, PARAMS)
                self._worker = threading.Thread(target=self._plan, args=(values, self._generation), daemon=True)
                self._worker.start()
            diagnostics = self._diagnostics
        if diagnostics is not None:
            diagnostics.header.stamp = self.get_clock().now().to_msg()
            self._diag_pub.publish(diagnostics)

    def _say(self, generation: int, text: str) -> None:
        """The planner's progress lines: logged, and the point where an outdated plan stops."""
        if self._stopping.is_set() or generation != self._generation:
            raise _Abandoned
        self.get_logger().info(text)

    def _plan(self, values: dict[str, Any], generation: int) -> None:
        stamp = self.get_clock().now().nanoseconds
        try:
            # progress lines (every few s in long steps) are where an outdated plan stops; warnings as WARN
            reporter = Reporter(lambda text: self._say(generation, text), self.get_logger().warning)
            plan = make_plan(values, reporter)
        except _Abandoned:
            if not self._stopping.is_set():
                self.get_logger().info('parameters changed while planning: planning again')
            return
        except (LakecoverError, OSError) as exc:
            self.get_logger().error(f'planning failed: {exc}')
            status = (DIAGNOSTIC_NAME, NODE_NAME, DIAG_ERROR, str(exc), {})
            with self._lock:
                self._diagnostics = diagnostic_array_msg(self._backend, stamp, [status])
            return
        with self._lock:
            current = generation == self._generation
        if current:
            with ros.unless_shut_down(self):
                self._publish(plan, stamp)

    def _publish(self, plan: Plan | LinesPlan, stamp: int) -> None:
        self._path_pub.publish(plan_path(self._backend, plan, stamp))
        self._water_pub.publish(plan_navigable(self._backend, plan, stamp))
        datum = plan_datum(self._backend, plan, stamp)
        if datum is not None:
            self._datum_pub.publish(datum)
        self.get_logger().info(f'published {plan.summary()}')
        with self._lock:
            self._diagnostics = plan_diagnostics(self._backend, plan, stamp)

    def destroy_node(self) -> None:
        self._stopping.set()
        if self._worker is not None:
            self._worker.join(PLAN_STOP_WAIT)  # a daemon: one still planning goes with the process
        super().destroy_node()


def main(args: list[str] | None = None) -> int:
    return ros.spin(PlannerNode, NODE_NAME, args)


if __name__ == '__main__':
    raise SystemExit(main())
