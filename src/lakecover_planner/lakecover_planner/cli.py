"""``lakecover-plan``: plan a survey offline and write plan.json, .geojson, .png, a bag and a mission.

Options mirror the ``plan`` node's parameters (one table, :data:`~core.planner.PARAMS`);
``--params-file`` reads the node's ROS 2 parameters YAML, and options given on the command
line win over it. A sample brings its own defaults (θ, min depth) for options left unset.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from typing import Any

from lakecover_common import cli
from lakecover_common.params import load_ros_params
from lakecover_planner.core.lines.plan import LinesPlan
from lakecover_planner.core.planner import PARAMS, make_plan
from lakecover_planner.core.samples import SAMPLES
from lakecover_planner.export import write_outputs

NODE_NAME = 'lakecover_planner'
_SPECIAL = {'bathymetry', 'sample', 'start_x', 'start_y'}


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog='lakecover-plan', description=__doc__.splitlines()[0].split(': ', 1)[1])
    p.add_argument('bathymetry', nargs='?', help=PARAMS[0].description)
    p.add_argument(
        '--sample',
        choices=sorted(SAMPLES),
        help='plan a bundled sample lakebed: ' + '; '.join(f'{s.name}: {s.description}' for s in SAMPLES.values()),
    )
    p.add_argument('--out', required=True, metavar='DIR', help='output directory')
    p.add_argument('--start', nargs=2, type=float, metavar=('X', 'Y'), help='start (dock) position, grid units')
    p.add_argument('--params-file', metavar='YAML', help=f'ROS 2 parameters file (node {NODE_NAME})')
    p.add_argument('--no-plot', action='store_true', help='skip plan.png')
    p.add_argument('--quiet', action='store_true', help='no progress lines')
    for spec in PARAMS:
        if spec.name in _SPECIAL:
            continue
        flag = '--' + spec.name.replace('_', '-')
        text = spec.description + (f' (default {spec.default!r})' if spec.default not in ('', False) else '')
        if isinstance(spec.default, bool):
            p.add_argument(flag, action='store_true', default=None, help=spec.description)
        elif spec.choices:
            p.add_argument(flag, choices=spec.choices, help=text)
        else:
            p.add_argument(flag, type=type(spec.default), help=text)
    return p


def options_from_args(args: argparse.Namespace) -> dict[str, Any]:
    """Planner options: sample defaults < parameters file < command line."""
    values: dict[str, Any] = {}
    if args.sample:
        values.update(SAMPLES[args.sample].defaults)
    if args.params_file:
        values.update(load_ros_params(args.params_file, NODE_NAME))
    for spec in PARAMS:
        given = getattr(args, spec.name, None)
        if spec.name not in _SPECIAL and given is not None:
            values[spec.name] = given
    if args.bathymetry:
        values['bathymetry'] = args.bathymetry
    if args.sample:
        values['sample'] = args.sample
    if args.start:
        values['start_x'], values['start_y'] = args.start
    return values


def _main(argv: Sequence[str] | None) -> int:
    args = build_parser().parse_args(argv)

    def say(text: str) -> None:
        if not args.quiet:
            print(f'lakecover-plan: {text}', file=sys.stderr, flush=True)

    plan = make_plan(options_from_args(args), say)
    say('writing outputs')
    written = write_outputs(plan, args.out, plot=not args.no_plot)
    rep = plan.report()
    u = rep['units']
    if isinstance(plan, LinesPlan):
        print(plan.summary())
        print(f'survey time {rep["survey_time_s"] / 3600:.2f} h, planned in {rep["planning_time_s"]:.1f} s')
        print(*written, sep='\n')
        return 0
    print(
        f'{rep["stations"]} stations ({_against_bound(rep)}), coverage {100 * rep["coverage"]:.2f} %, '
        f'overlap {100 * rep["overlap"]:.1f} %, redundancy {100 * rep["redundancy"]:.1f} %'
    )
    print(
        f'tour {rep["tour_length"]:.1f} {u}, survey time {rep["survey_time_s"] / 3600:.2f} h, '
        f'planned in {rep["planning_time_s"]:.1f} s'
    )
    for path in written:
        print(path)
    return 0


def _against_bound(rep: dict[str, Any]) -> str:
    """The station count against the report's lower bound, named."""
    if rep['bound_kind'] == 'cell_centres':
        return f'{rep["stations_per_bound"]:.3f} x the cell-centre bound; cells coarser than footprints'
    return f'{rep["stations_per_n_star"]:.3f} N*'


def main(argv: Sequence[str] | None = None) -> int:
    return cli.run(_main, argv)


if __name__ == '__main__':
    sys.exit(main())
