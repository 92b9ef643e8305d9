"""``wit-gps-decode``: decode a raw WitMotion byte capture (or a bag's gps/raw topic) offline.

A plain capture has no timestamps: each byte is stamped at its offset on the line
(``--baud``/10 bytes per second) from ``--start-time``.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Iterator, Sequence
from pathlib import Path

from lakecover_common import cli
from lakecover_common.backend import RosbagsBackend
from lakecover_common.bag import BagWriter, read_bag
from lakecover_common.errors import LakecoverError
from lakecover_common.params import load_ros_params
from lakecover_common.types import typestore
from wit_gps_driver.core.pipeline import WitPipeline, config_from
from wit_gps_driver.messages import RAW_TOPIC, raw_bytes, reading_json, reading_message

PROG = 'wit-gps-decode'

NODE_NAME = 'wit_gps_driver'
CHUNK = 64  # bytes per synthetic read of a capture


def capture_chunks(path: Path, baud: int, start_ns: int) -> Iterator[tuple[bytes, int]]:
    """(bytes, stamp) chunks of a capture file, stamped at the time their last byte arrived."""
    data = path.read_bytes()
    ns_per_byte = 10 * 1_000_000_000 / baud  # 8N1: 10 bits a byte
    for i in range(0, len(data), CHUNK):
        chunk = data[i : i + CHUNK]
        yield chunk, start_ns + round((i + len(chunk)) * ns_per_byte)


def bag_chunks(path: Path) -> Iterator[tuple[bytes, int]]:
    """(bytes, receive stamp) of every message on the raw topic of a recorded bag."""
    for m in read_bag(path, [RAW_TOPIC]):
        yield raw_bytes(m.msg), m.stamp


def _main(argv: Sequence[str] | None) -> int:
    ap = argparse.ArgumentParser(prog=PROG, description=__doc__.splitlines()[0].split(': ', 1)[1])
    ap.add_argument('capture', type=Path, help='raw byte capture, or a bag directory with --bag')
    ap.add_argument('--bag', action='store_true', help=f'CAPTURE is a rosbag2 bag: decode its {RAW_TOPIC} topic')
    out = ap.add_mutually_exclusive_group(required=True)
    out.add_argument('--out', type=Path, metavar='BAG', help='write a rosbag2 MCAP bag')
    out.add_argument('--jsonl', action='store_true', help='print one JSON object per reading')
    ap.add_argument('--params', type=Path, metavar='YAML', help=f'ROS 2 parameters file (node {NODE_NAME})')
    ap.add_argument('--baud', type=int, default=None, help='line rate for stamping a capture (default: parameter baud)')
    ap.add_argument('--start-time', type=float, default=0.0, help='capture start, seconds since the epoch')
    args = ap.parse_args(argv)
    values = load_ros_params(args.params, NODE_NAME) if args.params else {}
    config, checked = config_from(values)
    if not args.capture.exists():
        raise LakecoverError(f'{args.capture} does not exist')
    baud = args.baud or checked['baud']
    if args.bag:
        chunks = bag_chunks(args.capture)
    else:
        chunks = capture_chunks(args.capture, baud, round(args.start_time * 1e9))
    pipeline = WitPipeline(config, baud)
    if args.jsonl:
        for r in pipeline.decode(chunks):
            print(json.dumps(reading_json(r)))
    else:
        backend = RosbagsBackend(typestore())
        with BagWriter(args.out) as bag:
            for r in pipeline.decode(chunks):
                topic, msg = reading_message(backend, r, config.frames)
                bag.write(topic, msg, r.stamp, qos='sensor')
    s = pipeline.stream
    print(f'wit-gps-decode: {s.good} packets, {s.bad} rejected candidates, {s.skipped} bytes skipped', file=sys.stderr)
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    return cli.run(_main, argv, prog=PROG)


if __name__ == '__main__':
    sys.exit(main())
