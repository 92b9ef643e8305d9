"""``lakecover-progress``: how much of the lakebed a recorded drive saw, and what is left.

    lakecover-progress BAG (--bathymetry FILE | --sample lake) --out DIR [--params-file YAML] [options]

BAG is a drive bag: decoded (gps/fix, the planner's path and datum, the monitor's safe path)
or raw (gps/raw and radar CAN frames, replayed through the drivers and the monitor first).
DIR gets progress.json (fraction seen, stations visited and skipped and why, boat time
against the plan's estimate), seen.png, holes.geojson (the unseen cells) and seen.tif, which
``lakecover-plan --seen DIR/seen.tif`` takes as the area already covered. Options are the
planner's (the same sensor model, from the same parameters file) and the progress node's.
With ``--state FILE`` the replay carries on from FILE when it holds the progress of the same
plan and survey (the node's state file, or a replay of the drive's earlier bags), and writes
its own progress there at the end: a drive replayed bag by bag ends as one replay of it all.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from lakecover_common import cli
from lakecover_common.errors import LakecoverError
from lakecover_common.params import validate
from lakecover_planner.cli import add_param_flags, options_from_args
from lakecover_planner.core.samples import SAMPLES
from lakecover_progress.bagfeed import apply, drive_messages
from lakecover_progress.core.progress import NODE_PARAMS, PARAMS, Progress
from lakecover_progress.core.state import StateFile, state_path
from lakecover_progress.export import check_out_dir, write_outputs
from lakecover_sim.replay import node_params

PROG = 'lakecover-progress'

NODE_NAME = 'lakecover_progress'
_SPECIAL = {'bathymetry', 'sample', 'start_x', 'start_y', 'seen'}


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog=PROG, description=__doc__.splitlines()[0].split(': ', 1)[1])
    p.add_argument('bag', type=Path, help='drive bag (decoded or raw)')
    p.add_argument('--bathymetry', help='bathymetry file the drive was planned on')
    p.add_argument('--sample', choices=sorted(SAMPLES), help='or the bundled sample lakebed it was planned on')
    p.add_argument('--out', type=Path, required=True, metavar='DIR', help='output directory')
    p.add_argument('--params-file', type=Path, metavar='YAML', help=f'ROS 2 parameters file (node {NODE_NAME})')
    p.add_argument('--no-plot', action='store_true', help='skip seen.png')
    p.add_argument(
        '--state',
        type=Path,
        metavar='FILE',
        help='carry on from this state file if it is of the same plan, and write the progress to it at the end',
    )
    add_param_flags(p, PARAMS, _SPECIAL)
    return p


def options(args: argparse.Namespace) -> dict[str, Any]:
    """The progress options of the command line and the parameters file's section; the live
    node's own parameters there (publish period, replan on skip) mean nothing offline."""
    values = options_from_args(args, PARAMS, NODE_NAME, _SPECIAL)
    return {k: v for k, v in values.items() if k not in {s.name for s in NODE_PARAMS}}


def _main(argv: Sequence[str] | None) -> int:
    args = build_parser().parse_args(argv)
    if not args.bag.exists():
        raise LakecoverError(f'{args.bag} does not exist')
    values = options(args)
    checked = validate(PARAMS, values)  # before the inputs are looked at as paths (a params file's `bathymetry: 7`)
    path = state_path(str(args.state or ''))
    files = [args.bag, path, args.params_file, checked['bathymetry'], checked['boundary']]
    check_out_dir(args.out, [f for f in files if f])
    progress = Progress(values)
    state = None if path is None else StateFile(path, print, lambda text: print(f'warning: {text}', file=sys.stderr))
    estimate = None
    replay = node_params(args.params_file) if args.params_file else None
    for m in drive_messages(args.bag, replay):
        apply(progress, m)
        if estimate is None and progress.poses and progress.frames is not None:
            estimate = progress.remaining_time()  # of the whole plan (before a resume)
        if state is not None:
            state.resume(progress)
    if progress.frames is None:
        raise LakecoverError(f'{args.bag} has no datum (/lakecover/datum): the track cannot be placed on the map')
    if not progress.track:
        raise LakecoverError(f'{args.bag} has no valid GPS fix')
    if progress.repeated:
        print(f'{progress.repeated} fixes the state file held already were not counted again')
    if state is not None and not state.save(progress):
        print(f'warning: {args.bag} has no plan: {state.path} is left as it was', file=sys.stderr)
    written = write_outputs(args.out, progress, estimate, plot=not args.no_plot)
    s = progress.summary()
    print(
        f'{100 * s.fraction_seen:.2f} % of the surveyed lakebed seen ({s.seen_cells} of {s.surveyed_cells} cells); '
        f'{s.visited} stations visited, {s.passed} passed, {s.skipped} skipped, {s.pending} left'
    )
    est = 'no plan estimate' if estimate is None else f'plan estimate {estimate:.0f} s'
    print(f'boat time {s.boat_time_s:.0f} s ({est}), {s.distance_m:.0f} m driven, {s.remaining_time_s:.0f} s left')
    for h in progress.history:
        where = f'({h["pose"].x:.1f}, {h["pose"].y:.1f})'
        if h['state'] == 'skipped':
            print(f'skipped {where}: {h["reason"]}')
        elif h['state'] == 'passed':
            print(f'passed {where} without the dwell ({h.get("dwelt_s", 0.0):.1f} s of valid fixes within tolerance)')
    for path in written:
        print(path)
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    return cli.run(_main, argv, prog=PROG)


if __name__ == '__main__':
    sys.exit(main())
