"""``dragonfly-radar-decode``: decode a candump -L log (or a bag's can_msgs/Frame topic) offline.

One /radar/scan and one /radar/targets message per closed cycle, stamped with the closing
frame's time.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import sys
from collections.abc import Iterator, Sequence
from pathlib import Path

import can

from dragonfly_radar_driver.core.pipeline import assembler, config_from
from dragonfly_radar_driver.messages import FRAMES_TOPIC, cycle_json, cycle_messages, frame_fields
from lakecover_common import cli
from lakecover_common.backend import RosbagsBackend
from lakecover_common.bag import BagWriter, read_bag
from lakecover_common.errors import LakecoverError
from lakecover_common.params import load_ros_params
from lakecover_common.types import typestore

PROG = 'dragonfly-radar-decode'

NODE_NAME = 'dragonfly_radar_driver'


def candump_frames(path: Path) -> Iterator[tuple[int, bytes, int]]:
    """(id, data, stamp ns) of the classic data frames of a candump -L log (µs timestamps)."""
    try:
        for msg in can.CanutilsLogReader(str(path)):
            if not (msg.is_error_frame or msg.is_remote_frame or msg.is_extended_id):
                yield msg.arbitration_id, bytes(msg.data), round(msg.timestamp * 1e6) * 1000
    except (ValueError, IndexError) as exc:
        raise LakecoverError(f'{path}: not a candump -L log ({exc})') from exc


def bag_frames(path: Path, topic: str) -> Iterator[tuple[int, bytes, int]]:
    """(id, data, receive stamp) of the can_msgs/Frame messages on ``topic`` of a bag."""
    for m in read_bag(path, [topic]):
        fields = frame_fields(m.msg)
        if fields is not None:
            yield fields[0], fields[1], m.stamp


def _main(argv: Sequence[str] | None) -> int:
    ap = argparse.ArgumentParser(prog=PROG, description=__doc__.splitlines()[0].split(': ', 1)[1])
    ap.add_argument('log', type=Path, help='candump -L log, or a bag directory with --bag')
    ap.add_argument('--bag', action='store_true', help='LOG is a rosbag2 bag with can_msgs/Frame messages')
    ap.add_argument('--topic', default=FRAMES_TOPIC, help=f'frame topic of --bag (default {FRAMES_TOPIC})')
    out = ap.add_mutually_exclusive_group(required=True)
    out.add_argument('--out', type=Path, metavar='BAG', help='write a rosbag2 MCAP bag')
    out.add_argument('--jsonl', action='store_true', help='print one JSON object per cycle')
    ap.add_argument('--params', type=Path, metavar='YAML', help=f'ROS 2 parameters file (node {NODE_NAME})')
    args = ap.parse_args(argv)
    config, _ = config_from(load_ros_params(args.params, NODE_NAME) if args.params else {})
    if not args.log.exists():
        raise LakecoverError(f'{args.log} does not exist')
    frames = bag_frames(args.log, args.topic) if args.bag else candump_frames(args.log)
    asm = assembler(config)
    backend = RosbagsBackend(typestore())
    bag = None if args.jsonl else BagWriter(args.out)
    with bag if bag is not None else contextlib.nullcontext():
        for can_id, data, stamp in frames:
            cycle = asm.feed(can_id, data, stamp)
            if cycle is None:
                continue
            if bag is None:
                print(json.dumps(cycle_json(cycle, config.scan)))
            else:
                for topic, msg in cycle_messages(backend, cycle, config.scan, config.frame_id):
                    bag.write(topic, msg, cycle.stamp, qos='sensor')
    print(
        f'dragonfly-radar-decode: {asm.cycles} cycles, {asm.incomplete} incomplete, {asm.foreign} foreign frames',
        file=sys.stderr,
    )
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    return cli.run(_main, argv, prog=PROG)


if __name__ == '__main__':
    sys.exit(main())
