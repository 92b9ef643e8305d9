"""``lakecover-sim``: simulate a survey drive on the sample lake and record it as a rosbag2 MCAP bag.

    lakecover-sim --out BAG [--mode stations] [--seed N] [--current E N] [--compress]

The bag holds the planner's path, datum and navigable grid, the WitMotion bytes
(/gps/raw) and the DragonFly CAN frames (/radar/can_frames) of the drive; replay it with
``lakecover-replay`` or ``ros2 bag play``.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
from collections.abc import Sequence
from pathlib import Path

from lakecover_common import cli
from lakecover_sim.core.scenario import DRIVES
from lakecover_sim.record import write_drive_bag
from lakecover_sim.run import simulate

PROG = 'lakecover-sim'


def _main(argv: Sequence[str] | None) -> int:
    ap = argparse.ArgumentParser(prog=PROG, description=__doc__.splitlines()[0].split(': ', 1)[1])
    ap.add_argument('--out', type=Path, required=True, metavar='BAG', help='output bag directory (must not exist)')
    ap.add_argument('--mode', choices=tuple(DRIVES), default='stations', help='survey mode of the plan driven')
    ap.add_argument('--seed', type=int, default=DRIVES['stations'].seed, help='GPS noise seed')
    ap.add_argument('--current', nargs=2, type=float, metavar=('E', 'N'), help='water current (m/s east, north)')
    ap.add_argument('--compress', action='store_true', help='zstd-compress the bag file (as the committed bags are)')
    args = ap.parse_args(argv)
    scenario = dataclasses.replace(DRIVES[args.mode], seed=args.seed)
    if args.current:
        scenario = dataclasses.replace(scenario, boat=dataclasses.replace(scenario.boat, current=tuple(args.current)))
    print(f'lakecover-sim: planning and driving the sample lake ({args.mode})', file=sys.stderr, flush=True)
    drive = simulate(scenario)
    write_drive_bag(drive, args.out, compress=args.compress)
    print(
        f'lakecover-sim: {drive.track.duration:.1f} s drive (plan estimate {drive.plan.survey_time_s:.1f} s), '
        f'{drive.plan.summary()}; {len(drive.wit)} serial reads, {len(drive.radar)} radar cycles',
        file=sys.stderr,
    )
    print(args.out)
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    return cli.run(_main, argv, prog=PROG)


if __name__ == '__main__':
    sys.exit(main())
