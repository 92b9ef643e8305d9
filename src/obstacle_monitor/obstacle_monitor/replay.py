"""``obstacle-monitor-replay``: run the monitor over a bag in timestamp order, outputs to a new bag.

    obstacle-monitor-replay IN_BAG --out OUT_BAG [--params FILE]

FILE is the node's ROS 2 parameters YAML (``obstacle_monitor: ros__parameters: ...``).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

from lakecover_common import cli
from lakecover_common.backend import RosbagsBackend
from lakecover_common.bag import BagWriter, read_bag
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

NODE_NAME = 'obstacle_monitor'
INPUTS = (PATH_TOPIC, NAVIGABLE_TOPIC, DATUM_TOPIC, SCAN_TOPIC, FIX_TOPIC, IMU_TOPIC, VEL_TOPIC)


def _main(argv: Sequence[str] | None) -> int:
    ap = argparse.ArgumentParser(prog='obstacle-monitor-replay', description=__doc__.splitlines()[0].split(': ', 1)[1])
    ap.add_argument('bag', type=Path, help='input rosbag2 bag')
    ap.add_argument('--out', type=Path, required=True, metavar='OUT_BAG', help='output bag (must not exist)')
    ap.add_argument('--params', type=Path, metavar='FILE', help=f'ROS 2 parameters file (node {NODE_NAME})')
    args = ap.parse_args(argv)
    monitor = Monitor.from_params(load_ros_params(args.params, NODE_NAME) if args.params else {})
    backend = RosbagsBackend(typestore())
    plan = None
    static_written = False
    stop_state, last_diag, scans, changes = None, 0, 0, 0
    with BagWriter(args.out) as out:
        for m in read_bag(args.bag, INPUTS):
            if not static_written:
                out.write(TF_STATIC_TOPIC, mount_tf_msg(backend, monitor, m.stamp), m.stamp, 'latched')
                static_written = True
            if m.topic == PATH_TOPIC:
                plan = m.msg
                monitor.on_path(path_poses(plan))
                safe = safe_path_msg(backend, monitor, plan, stamp_ns(plan.header.stamp))
                out.write(SAFE_TOPIC, safe, m.stamp, 'latched')
                continue
            if m.topic == NAVIGABLE_TOPIC:
                if monitor.on_water(water_grid(m.msg)) is not None:
                    stamp = stamp_ns(m.msg.header.stamp)
                    out.write(SAFE_TOPIC, safe_path_msg(backend, monitor, plan, stamp), m.stamp, 'latched')
                continue
            up = apply_input(monitor, m.topic, m.msg)
            if up is not None:
                scans += 1
                stamp = stamp_ns(m.msg.header.stamp)
                frame = map_frame(plan)
                if up.pose is not None:
                    out.write(TF_TOPIC, boat_tf_msg(backend, monitor, stamp, frame, up.pose), m.stamp)
                if up.path_safe is not None:
                    changes += 1
                    out.write(SAFE_TOPIC, safe_path_msg(backend, monitor, plan, stamp), m.stamp, 'latched')
                    skipped = [monitor.path[i] for i in up.skipped]
                    out.write(
                        MARKERS_TOPIC,
                        markers_msg(backend, stamp, frame, up.obstacles, monitor.options['clearance'], skipped),
                        m.stamp,
                    )
                if up.stop != stop_state:
                    stop_state = up.stop
                    out.write(STOP_TOPIC, bool_msg(backend, up.stop), m.stamp)
                if m.stamp - last_diag >= 1_000_000_000:
                    last_diag = m.stamp
                    ok, text, values = monitor.status(up)
                    status = ('obstacle_monitor', NODE_NAME, DIAG_OK if ok else DIAG_WARN, text, values)
                    out.write('/diagnostics', diagnostic_array_msg(backend, m.stamp, [status]), m.stamp)
    print(
        f'obstacle-monitor-replay: {scans} scans, {changes} path changes, {monitor.stale_scans} scans without a pose',
        file=sys.stderr,
    )
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    return cli.run(_main, argv)


if __name__ == '__main__':
    sys.exit(main())
