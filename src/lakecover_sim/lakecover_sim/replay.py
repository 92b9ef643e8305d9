"""``lakecover-replay``: both drivers and the obstacle monitor over a drive bag's raw topics, offline.

    lakecover-replay BAG --out OUT [--params FILE]

In receive-time order: ``/gps/raw`` goes through wit_gps_driver's pipeline (gps/fix,
imu/data, gps/vel, imu/mag, gps/time_reference), ``/radar/can_frames`` through
dragonfly_radar_driver's cycle assembler (radar/scan, radar/targets), and the planner's
topics and the decoded fix, IMU, velocity and scan through the obstacle monitor
(lakecover/path_safe, the stop flag, markers, diagnostics). OUT gets every decoded and
monitor topic, and the planner's topics as they were. FILE is a ROS 2 parameters YAML
with a section for any of the three nodes (the others keep their defaults).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from dragonfly_radar_driver.cli import NODE_NAME as RADAR_NODE
from dragonfly_radar_driver.core.pipeline import assembler
from dragonfly_radar_driver.core.pipeline import config_from as radar_config
from dragonfly_radar_driver.messages import FRAMES_TOPIC, cycle_messages, frame_fields
from lakecover_common import cli
from lakecover_common.backend import RosbagsBackend
from lakecover_common.bag import BagMessage, BagWriter, QosName, read_bag
from lakecover_common.errors import LakecoverError
from lakecover_common.params import load_ros_params
from lakecover_common.types import typestore
from obstacle_monitor.core.monitor import Monitor
from obstacle_monitor.replay import INPUTS as MONITOR_INPUTS
from obstacle_monitor.replay import NODE_NAME as MONITOR_NODE
from obstacle_monitor.replay import MonitorReplay
from wit_gps_driver.cli import NODE_NAME as WIT_NODE
from wit_gps_driver.core.pipeline import WitPipeline
from wit_gps_driver.core.pipeline import config_from as wit_config
from wit_gps_driver.messages import RAW_TOPIC, raw_bytes

PROG = 'lakecover-replay'

PLANNER_TOPICS = ('/lakecover/path', '/lakecover/datum', '/lakecover/navigable')


@dataclass(frozen=True)
class Out:
    """One output message: topic, message (rosbags), receive stamp (ns), QoS."""

    topic: str
    msg: Any
    stamp: int
    qos: QosName


def node_params(path: Path | None) -> dict[str, dict[str, Any]]:
    """Each node's parameters from one ROS 2 parameters file (nodes without a section: none)."""
    if path is None:
        return {WIT_NODE: {}, RADAR_NODE: {}, MONITOR_NODE: {}}
    try:
        doc = yaml.safe_load(path.read_text()) or {}
    except (OSError, yaml.YAMLError) as exc:
        raise LakecoverError(f'cannot read parameters file {path}: {exc}') from exc
    keys = {str(k).lstrip('/') for k in doc} if isinstance(doc, dict) else set()
    return {n: load_ros_params(path, n) if keys & {n, '**'} else {} for n in (WIT_NODE, RADAR_NODE, MONITOR_NODE)}


class PipelineReplay:
    """The three nodes' offline paths composed: feed recorded messages in time order."""

    def __init__(self, params: dict[str, dict[str, Any]]) -> None:
        self.backend = RosbagsBackend(typestore())
        wit, _ = wit_config(params.get(WIT_NODE, {}))
        self.wit = WitPipeline(wit)
        self.radar, _ = radar_config(params.get(RADAR_NODE, {}))
        self.cycles = assembler(self.radar)
        self.monitor = MonitorReplay(Monitor.from_params(params.get(MONITOR_NODE, {})))

    def feed(self, m: BagMessage) -> list[Out]:
        """What the graph publishes in answer to one recorded message."""
        if m.topic == RAW_TOPIC:
            decoded = [
                Out(t, msg, m.stamp, 'sensor') for t, msg in self.wit.messages(self.backend, raw_bytes(m.msg), m.stamp)
            ]
        elif m.topic == FRAMES_TOPIC:
            fields = frame_fields(m.msg)
            cycle = None if fields is None else self.cycles.feed(fields[0], fields[1], m.stamp)
            if cycle is None:
                return []
            r = self.radar
            decoded = [
                Out(t, msg, cycle.stamp, 'sensor') for t, msg in cycle_messages(self.backend, cycle, r.scan, r.frame_id)
            ]
        elif m.topic in PLANNER_TOPICS:
            decoded = [Out(m.topic, m.msg, m.stamp, 'latched')]
        else:
            return []
        out = []
        for d in decoded:
            out.append(d)
            if d.topic in MONITOR_INPUTS:
                msgtype = d.msg.__msgtype__
                out += [Out(*o) for o in self.monitor.feed(BagMessage(d.topic, msgtype, d.stamp, d.msg))]
        return out

    def run(self, bag: Path) -> Iterator[Out]:
        """Every output of a bag, in order."""
        for m in read_bag(bag, (RAW_TOPIC, FRAMES_TOPIC, *PLANNER_TOPICS)):
            yield from self.feed(m)


def replay_bag(bag: Path, out: Path, params: dict[str, dict[str, Any]], *, compress: bool = False) -> PipelineReplay:
    """Replay ``bag`` into the new bag ``out``; the replay (for its counters)."""
    replay = PipelineReplay(params)
    with BagWriter(out, compress=compress) as writer:
        for o in replay.run(bag):
            writer.write(o.topic, o.msg, o.stamp, o.qos)
    return replay


def _main(argv: Sequence[str] | None) -> int:
    ap = argparse.ArgumentParser(prog=PROG, description=__doc__.splitlines()[0].split(': ', 1)[1])
    ap.add_argument('bag', type=Path, help='drive bag with /gps/raw and /radar/can_frames')
    ap.add_argument('--out', type=Path, required=True, metavar='OUT', help='output bag (must not exist)')
    ap.add_argument('--params', type=Path, metavar='FILE', help='ROS 2 parameters file for the drivers and monitor')
    ap.add_argument('--compress', action='store_true', help='zstd-compress the output bag file')
    args = ap.parse_args(argv)
    if not args.bag.exists():
        raise LakecoverError(f'{args.bag} does not exist')
    r = replay_bag(args.bag, args.out, node_params(args.params), compress=args.compress)
    s, c, m = r.wit.stream, r.cycles, r.monitor
    print(
        f'lakecover-replay: {s.good} GPS/IMU packets ({s.bad} rejected), {c.cycles} radar cycles '
        f'({c.incomplete} incomplete), {m.scans} scans monitored, {m.changes} path changes',
        file=sys.stderr,
    )
    print(args.out)
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    return cli.run(_main, argv, prog=PROG)


if __name__ == '__main__':
    sys.exit(main())
