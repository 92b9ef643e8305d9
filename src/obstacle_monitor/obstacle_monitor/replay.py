"""``obstacle-monitor-replay``: run the monitor over a bag in timestamp order, outputs to a new bag.

    obstacle-monitor-replay IN_BAG --out OUT_BAG [--params FILE]

FILE is the node's ROS 2 parameters YAML (``obstacle_monitor: ros__parameters: ...``).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from lakecover_common import cli
from lakecover_common.backend import RosbagsBackend
from lakecover_common.bag import BagMessage, BagWriter, QosName, read_bag
from lakecover_common.gridmap import water_grid
from lakecover_common.messages import DIAG_OK, DIAG_WARN, diagnostic_array_msg, path_poses, stamp_ns
from lakecover_common.params import load_ros_params
from lakecover_common.types import typestore
from obstacle_monitor.core.monitor import Monitor
from obstacle_monitor.messages import (
    DATUM_TOPIC,
    FIX_TOPIC,
    IMU_TOPIC,
    MARKERS_TOPIC,
    NAVIGABLE_TOPIC,
    PATH_TOPIC,
    SAFE_TOPIC,
    SCAN_TOPIC,
    STOP_TOPIC,
    TF_STATIC_TOPIC,
    TF_TOPIC,
    VEL_TOPIC,
    apply_input,
    boat_tf_msg,
    bool_msg,
    map_frame,
    markers_msg,
    mount_tf_msg,
    safe_path_msg,
)

PROG = 'obstacle-monitor-replay'

NODE_NAME = 'obstacle_monitor'
INPUTS = (PATH_TOPIC, NAVIGABLE_TOPIC, DATUM_TOPIC, SCAN_TOPIC, FIX_TOPIC, IMU_TOPIC, VEL_TOPIC)


Output = tuple[str, Any, int, QosName]  # topic, message, receive stamp, QoS


class MonitorReplay:
    """The monitor over recorded messages in time order: what the node would publish, each
    with the receive stamp of the message that caused it."""

    def __init__(self, monitor: Monitor) -> None:
        self.monitor = monitor
        self.backend = RosbagsBackend(typestore())
        self.plan: Any = None  # the lakecover/path message the safe path is made from
        self.static_written = False
        self.stop_state: bool | None = None
        self.last_diag = 0
        self.scans = 0
        self.changes = 0

    def feed(self, m: BagMessage) -> list[Output]:
        """The outputs one input message (any topic of :data:`INPUTS`) causes."""
        backend, monitor = self.backend, self.monitor
        out: list[Output] = []
        if not self.static_written:
            out.append((TF_STATIC_TOPIC, mount_tf_msg(backend, monitor, m.stamp), m.stamp, 'latched'))
            self.static_written = True
        if m.topic == PATH_TOPIC:
            self.plan = m.msg
            monitor.on_path(path_poses(self.plan))
            safe = safe_path_msg(backend, monitor, self.plan, stamp_ns(self.plan.header.stamp))
            return [*out, (SAFE_TOPIC, safe, m.stamp, 'latched')]
        if m.topic == NAVIGABLE_TOPIC:
            if monitor.on_water(water_grid(m.msg)) is None:
                return out
            safe = safe_path_msg(backend, monitor, self.plan, stamp_ns(m.msg.header.stamp))
            return [*out, (SAFE_TOPIC, safe, m.stamp, 'latched')]
        up = apply_input(monitor, m.topic, m.msg)
        if up is None:
            return out
        self.scans += 1
        stamp = stamp_ns(m.msg.header.stamp)
        frame = map_frame(self.plan)
        if up.pose is not None:
            out.append((TF_TOPIC, boat_tf_msg(backend, monitor, stamp, frame, up.pose), m.stamp, 'default'))
        if up.path_safe is not None:
            self.changes += 1
            out.append((SAFE_TOPIC, safe_path_msg(backend, monitor, self.plan, stamp), m.stamp, 'latched'))
            skipped = [monitor.path[i] for i in up.skipped]
            markers = markers_msg(backend, stamp, frame, up.obstacles, monitor.options['clearance'], skipped)
            out.append((MARKERS_TOPIC, markers, m.stamp, 'default'))
        if up.stop != self.stop_state:
            self.stop_state = up.stop
            out.append((STOP_TOPIC, bool_msg(backend, up.stop), m.stamp, 'default'))
        if m.stamp - self.last_diag >= 1_000_000_000:
            self.last_diag = m.stamp
            ok, text, values = monitor.status(up)
            status = ('obstacle_monitor', NODE_NAME, DIAG_OK if ok else DIAG_WARN, text, values)
            out.append(('/diagnostics', diagnostic_array_msg(backend, m.stamp, [status]), m.stamp, 'default'))
        return out


def _main(argv: Sequence[str] | None) -> int:
    ap = argparse.ArgumentParser(prog=PROG, description=__doc__.splitlines()[0].split(': ', 1)[1])
    ap.add_argument('bag', type=Path, help='input rosbag2 bag')
    ap.add_argument('--out', type=Path, required=True, metavar='OUT_BAG', help='output bag (must not exist)')
    ap.add_argument('--params', type=Path, metavar='FILE', help=f'ROS 2 parameters file (node {NODE_NAME})')
    args = ap.parse_args(argv)
    replay = MonitorReplay(Monitor.from_params(load_ros_params(args.params, NODE_NAME) if args.params else {}))
    with BagWriter(args.out) as out:
        for m in read_bag(args.bag, INPUTS):
            for topic, msg, stamp, qos in replay.feed(m):
                out.write(topic, msg, stamp, qos)
    print(
        f'obstacle-monitor-replay: {replay.scans} scans, {replay.changes} path changes, '
        f'{replay.monitor.stale_scans} scans without a pose',
        file=sys.stderr,
    )
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    return cli.run(_main, argv, prog=PROG)


if __name__ == '__main__':
    sys.exit(main())
