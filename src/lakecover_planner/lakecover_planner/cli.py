"""``lakecover-plan``: plan a survey offline and write plan.json, .geojson, .png, .html, a bag and a mission.

Exit codes: 0 done, 2 bad input, 3 surveyed cells left unseen with ``--strict``, 130
interrupted (nothing written). Warnings go to stderr (even with ``--quiet``), plan.json and
the diagnostics. Options mirror the ``plan`` node's parameters (one table, :data:`~core.planner.PARAMS`);
``--params-file`` reads the node's ROS 2 parameters YAML, and options given on the command
line win over it. A sample brings its own defaults (θ, min depth) for options left unset.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Collection, Sequence
from typing import Any

from lakecover_common import cli
from lakecover_common.params import ParamSpec, load_ros_params, validate
from lakecover_common.progress import Reporter

PROG = 'lakecover-plan'

# numpy, scipy and the planner are imported inside the functions, so that a Ctrl-C while they
# load is handled by cli.run like any other (a clean "interrupted", exit 130).
NODE_NAME = 'lakecover_planner'
_SPECIAL = {'bathymetry', 'sample', 'start_x', 'start_y'}
INPUT_FILES = ('bathymetry', 'boundary', 'seen')  # options naming files the plan reads (never inside --out)
EXIT_UNSEEN = 3


def build_parser() -> argparse.ArgumentParser:
    from lakecover_planner.core.planner import PARAMS
    from lakecover_planner.core.samples import SAMPLES

    p = argparse.ArgumentParser(
        prog=PROG,
        description=__doc__.splitlines()[0].split(': ', 1)[1],
        epilog='exit codes: 0 done, 2 bad input, 3 unseen cells with --strict, 130 interrupted (nothing written)',
    )
    p.add_argument('bathymetry', nargs='?', help=PARAMS[0].description)
    p.add_argument(
        '--sample',
        choices=sorted(SAMPLES),
        help='plan a bundled sample lakebed: ' + '; '.join(f'{s.name}: {s.description}' for s in SAMPLES.values()),
    )
    p.add_argument('--out', required=True, metavar='DIR', help='output directory')
    p.add_argument('--start', nargs=2, type=float, metavar=('X', 'Y'), help='start (dock) position, grid units')
    p.add_argument('--params-file', metavar='YAML', help=f'ROS 2 parameters file (node {NODE_NAME})')
    p.add_argument('--no-plot', action='store_true', help='skip plan.png and plan.html')
    p.add_argument('--quiet', action='store_true', help='no progress (warnings are still shown)')
    p.add_argument('--strict', action='store_true', help=f'exit {EXIT_UNSEEN} if any surveyed cell is left unseen')
    add_param_flags(p, PARAMS, _SPECIAL)
    return p


def add_param_flags(p: argparse.ArgumentParser, params: Sequence[ParamSpec], special: Collection[str]) -> None:
    """A ``--flag`` for every parameter but the ``special`` ones (given their own arguments)."""
    for spec in params:
        if spec.name in special:
            continue
        flag = '--' + spec.name.replace('_', '-')
        shown = spec.default != '' and not isinstance(spec.default, bool) and spec.default == spec.default  # not NaN
        text = spec.description + (f' (default {spec.default})' if shown else '')
        if isinstance(spec.default, bool):
            p.add_argument(flag, action='store_true', default=None, help=spec.description)
        elif spec.choices:
            p.add_argument(flag, choices=spec.choices, help=text)
        else:
            p.add_argument(flag, type=type(spec.default), help=text)


def options_from_args(
    args: argparse.Namespace,
    params: Sequence[ParamSpec] | None = None,
    node_name: str = NODE_NAME,
    special: Collection[str] = _SPECIAL,
) -> dict[str, Any]:
    """Options of ``params`` (default: the planner's): sample defaults < the parameters file's
    section for ``node_name`` < command line (``--start`` where the parser has it)."""
    from lakecover_planner.core.planner import PARAMS
    from lakecover_planner.core.samples import SAMPLES

    values: dict[str, Any] = {}
    if args.sample:
        values.update(SAMPLES[args.sample].defaults)
    if args.params_file:
        values.update(load_ros_params(args.params_file, node_name))
    for spec in PARAMS if params is None else params:
        given = getattr(args, spec.name, None)
        if spec.name not in special and given is not None:
            values[spec.name] = given
    if args.bathymetry:
        values['bathymetry'] = args.bathymetry
    if args.sample:
        values['sample'] = args.sample
    if getattr(args, 'start', None):
        values['start_x'], values['start_y'] = args.start
    return values


def _main(argv: Sequence[str] | None) -> int:
    from lakecover_planner.core.lines.plan import LinesPlan
    from lakecover_planner.core.planner import PARAMS, make_plan
    from lakecover_planner.export import check_out_dir, write_outputs
    from lakecover_planner.layers import length_text

    args = build_parser().parse_args(argv)
    options = options_from_args(args)
    checked = validate(PARAMS, options)  # before the inputs are looked at as paths (a params file's `boundary: 1`)
    inputs = [checked[k] for k in INPUT_FILES if checked.get(k)] + ([args.params_file] if args.params_file else [])
    check_out_dir(args.out, inputs)
    say = Reporter.for_terminal(PROG, quiet=args.quiet)
    plan = make_plan(options, say)
    say('writing outputs')
    written = write_outputs(plan, args.out, plot=not args.no_plot)
    rep = plan.report()
    if isinstance(plan, LinesPlan):
        print(plan.summary())
        print(f'survey time {rep["survey_time_s"] / 3600:.2f} h, planned in {rep["planning_time_s"]:.1f} s')
    else:
        print(
            f'{rep["stations"]} stations ({_against_bound(rep)}), coverage {100 * rep["coverage"]:.2f} %, '
            f'overlap {100 * rep["overlap"]:.1f} %, redundancy {100 * rep["redundancy"]:.1f} %'
        )
        print(
            f'tour {length_text(rep["tour_length"], rep["units"])}, survey time {rep["survey_time_s"] / 3600:.2f} h, '
            f'planned in {rep["planning_time_s"]:.1f} s'
        )
    for path in written:
        print(path)
    if plan.warnings:
        print(f'lakecover-plan: {len(plan.warnings)} warning(s), listed above and in plan.json', file=sys.stderr)
    if args.strict and plan.coverage.unseen_cells:
        print(f'lakecover-plan: --strict: {plan.coverage.unseen_cells} surveyed cells unseen', file=sys.stderr)
        return EXIT_UNSEEN
    return 0


def _against_bound(rep: dict[str, Any]) -> str:
    """The station count against the report's lower bound, named."""
    if rep['bound_kind'] == 'cell_centres':
        return f'{rep["stations_per_bound"]:.3f} x the cell-centre bound; cells coarser than footprints'
    return f'{rep["stations_per_n_star"]:.3f} N*'


def main(argv: Sequence[str] | None = None) -> int:
    return cli.run(_main, argv, prog=PROG)


if __name__ == '__main__':
    sys.exit(main())
