"""Reservoir benchmark, side by side in one run:

1. the reservoir test lake (core/reservoir.py: islands, a long arm, basins split by a sill, a
   pond land cuts off; 2.7 km² of water on 15 m cells, to 90 m), θ = 30°, min depth 15 m, from a
   dock at the end of the arm, with the 4×4 sub-grid judged (coverage_subgrid 4, the planner's
   default): every reachable surveyed cell seen, the sub-grid share seen, stations against N* and
   the cell-centre bound (cells are coarser than the 8.7 m smallest footprint), under 60 s;
2. the tour ordered on straight lines (then repaired with pass points) against the tour ordered
   on water distances, on the same stations, at θ = 30° and at a wide 75° cone (long legs);
3. holidays between cells: the thesis lakebed with coverage margins 0 and 0.3 cells (cell centres
   judged), and with the 4×4 sub-grid judged, checked on a 4× finer grid; the sample lake (as
   scripts/demo.sh plans it) judged at cell centres and with the 4×4 sub-grid;
4. the 1 M-cell case of bench_planner.py planned by another tree's code (``--baseline``: a
   folder, or a git revision such as 5a937d8, the last before the sub-grid criterion) at its
   defaults and by this tree's at the planner's (the 4×4 sub-grid), also with nav depth = min
   depth (the baseline's problem), taken in turn for ``--rounds`` rounds (default 2) so load
   sways both alike: the target is no more CPU time or memory than the baseline.

    .venv/bin/python bench/bench_reservoir.py [--baseline DIR|REV] [--rounds N]
        [--skip-scale | --only-holidays | --only-scale]

Each run is a fresh subprocess so its peak memory (ru_maxrss) is its own.
"""

from __future__ import annotations

import argparse
import io
import json
import os
import resource
import subprocess
import sys
import tarfile
import tempfile
import time
from collections.abc import Iterator
from contextlib import ExitStack, contextmanager
from pathlib import Path

HERE = Path(__file__).resolve().parent
DOCK = (150.0, 850.0)  # m from the grid's lower-left corner: the far end of the arm
SPARSE_HALF_ANGLE = 75.0  # a wide cone: a few hundred stations, long legs that islands and the arm bend
HOLIDAY_CASES = ((0.0, 0), (0.3, 0), (0.0, 4))  # (coverage margin in cells, sub-grid) planned on the thesis lakebed
SUBGRID = 4  # the planner's default coverage_subgrid
LAKE_START = {'start_x': 481700.0, 'start_y': 3767700.0}  # scripts/demo.sh's dock on the sample lake
SCALE_ARGS = ['--one', 'lake', 'adaptive', '3.4', '64.0', '2.0']  # bench_planner.py's 1 M-cell case


def reservoir_case(half_angle: float = 30.0) -> dict:
    """Plan the reservoir in this process: figures, both tour orderings, peak memory."""
    import numpy as np

    from lakecover_planner.core.coverage import centre_bound, report
    from lakecover_planner.core.planner import order_on_water, place_stations, resolve_options
    from lakecover_planner.core.reservoir import RESERVOIR_ORIGIN, reservoir
    from lakecover_planner.core.survey import make_survey

    t0 = time.perf_counter()
    bathy = reservoir()
    start = (RESERVOIR_ORIGIN[0] + DOCK[0], RESERVOIR_ORIGIN[1] + DOCK[1])
    survey = make_survey(bathy, half_angle_deg=half_angle, min_depth=15.0, start=start, subgrid=SUBGRID)
    stations = place_stations(survey, 'adaptive', 0, lambda _t: None)
    t_place = time.perf_counter() - t0
    opts = resolve_options({'sample': 'lake', 'closed': True})
    tours = {}
    for water in (False, True):
        t1 = time.perf_counter()
        _, route, ordering = order_on_water(survey, stations, start, opts, lambda _t: None, water=water)
        passes = int(len(route.xy) - route.is_station.sum() - 2)
        tours['water' if water else 'straight'] = (route.length, time.perf_counter() - t1, ordering, passes)
    elapsed = t_place + tours['water'][1]
    rep = report(survey, stations)
    return {
        'water_km2': float(bathy.water.sum() * bathy.cell_area / 1e6),
        'cells': rep.surveyed_cells,
        'unreachable_m2': survey.unreachable_area,
        'coverage': rep.coverage,
        'subgrid_coverage': rep.subgrid_coverage,
        'overlap': rep.overlap,
        'stations': rep.stations,
        'n_star': rep.n_star,
        'centre_bound': centre_bound(survey),
        'place_s': t_place,
        'time_s': elapsed,
        'tours': tours,
        'deepest': float(np.nanmax(bathy.depth)),
        'peak_mb': resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
    }


def holidays_case(margin: float, subgrid: int) -> dict:
    """The thesis lakebed (300² grid, θ = 2.3°) planned with a coverage margin and sub-grid, checked
    on a 4× finer grid with the true footprints (the analytic depth at each fine point)."""
    import numpy as np
    from scipy.spatial import cKDTree

    from lakecover_planner.core.coverage import report
    from lakecover_planner.core.planner import place_stations
    from lakecover_planner.core.samples import thesis_lakebed
    from lakecover_planner.core.survey import make_survey

    t0 = time.perf_counter()
    survey = make_survey(thesis_lakebed(), half_angle_deg=2.3, margin_cells=margin, subgrid=subgrid)
    stations = place_stations(survey, 'adaptive', 0, lambda _t: None)
    elapsed = time.perf_counter() - t0
    rep = report(survey, stations)
    fine = make_survey(thesis_lakebed(4 * 300), half_angle_deg=2.3)
    gx, gy = np.meshgrid(fine.bathy.xs(), fine.bathy.ys())
    d, _ = cKDTree(stations).query(np.column_stack([gx.ravel(), gy.ravel()]), k=12)
    seen = np.count_nonzero(d <= fine.radius.ravel()[:, None] * (1 + 1e-9), axis=1)
    return {
        'margin': margin,
        'subgrid': subgrid,
        'stations': rep.stations,
        'per_n_star': rep.stations_per_n_star,
        'coverage': rep.coverage,
        'overlap': rep.overlap,
        'fine_coverage': float(np.mean(seen > 0)),
        'fine_overlap': float(np.mean(seen > 1)),
        'time_s': elapsed,
    }


def lake_case(subgrid: int) -> dict:
    """The sample lake as scripts/demo.sh plans it (its own θ and min depth, the dock), judged at
    cell centres or with a sub-grid; the sub-grid share is measured on a 4×4 sub-grid either way."""
    from lakecover_planner.core.coverage import report
    from lakecover_planner.core.planner import load_input, place_stations, resolve_options, survey_for
    from lakecover_planner.core.samples import SAMPLES
    from lakecover_planner.core.stations import between

    t0 = time.perf_counter()
    opts = resolve_options({**SAMPLES['lake'].defaults, 'sample': 'lake', 'coverage_subgrid': subgrid, **LAKE_START})
    survey = survey_for(opts, load_input(opts), None)
    stations = place_stations(survey, 'adaptive', 0, lambda _t: None)
    elapsed = time.perf_counter() - t0
    rep = report(survey, stations)
    judged = between.Judged(survey, SUBGRID)
    return {
        'subgrid': subgrid,
        'stations': rep.stations,
        'per_n_star': rep.stations_per_n_star,
        'coverage': rep.coverage,
        'overlap': rep.overlap,
        'subgrid_coverage': judged.coverage(stations),
        'reported': rep.subgrid_coverage,
        'time_s': elapsed,
    }


def sources(tree: Path) -> str:
    """PYTHONPATH that puts a tree's package sources first."""
    return os.pathsep.join(str(p) for p in sorted((tree / 'src').iterdir()) if p.is_dir())


def scale_case(tree: Path, extra: str | None = None) -> dict:
    """The 1 M-cell case planned by ``tree``'s package sources, timed by this tree's bench_planner
    (so every tree is measured alike, CPU time included)."""
    env = dict(os.environ, PYTHONPATH=sources(tree))
    cmd = [sys.executable, str(HERE / 'bench_planner.py'), *SCALE_ARGS, *(['--extra', extra] if extra else [])]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True, env=env, cwd=tree).stdout
    return json.loads(out.strip().splitlines()[-1])


@contextmanager
def baseline_tree(given: str) -> Iterator[Path]:
    """``given`` as a tree: a folder as it is, else a git revision of this repository unpacked."""
    if Path(given).is_dir():
        yield Path(given).resolve()
        return
    archive = subprocess.run(['git', 'archive', given, 'src'], capture_output=True, cwd=HERE.parent)
    if archive.returncode != 0:
        raise SystemExit(f'bench_reservoir: --baseline {given} is neither a folder nor a git revision')
    with tempfile.TemporaryDirectory(prefix='baseline-') as tmp:
        with tarfile.open(fileobj=io.BytesIO(archive.stdout)) as tar:
            tar.extractall(tmp, filter='data')
        yield Path(tmp)


def scale(tree: Path, baseline: str | None, rounds: int) -> None:
    """Section 4: the 1 M-cell case, this tree against the baseline, in turn."""
    print('\n== 1 M-cell case (bench_planner.py scale run), this tree and the baseline, taken in turn')
    # with the default nav depth (draft + 0.5 m) the boat may also cross the 0.5-3 m band that
    # min depth 3 m leaves out; nav depth 3 m is the baseline's problem (navigable = surveyed)
    runs = [
        ('this tree', tree, f'{{"subgrid": {SUBGRID}}}'),
        ('this, nav 3', tree, f'{{"subgrid": {SUBGRID}, "nav_depth": 3.0}}'),
    ]
    with ExitStack() as stack:
        if baseline:
            runs.insert(0, ('baseline', stack.enter_context(baseline_tree(baseline)), None))
        met = True
        for k in range(rounds):
            rows = [(name, scale_case(t, extra)) for name, t, extra in runs]
            for name, c in rows:
                sub = 'not judged' if c['subgrid_coverage'] is None else f'{100 * c["subgrid_coverage"]:.3f} %'
                print(
                    f'round {k + 1} {name:11} cells {c["cells"]}, stations {c["stations"]} ({c["per_n_star"]:.3f} N*), '
                    f'sub-grid seen {sub}, time {c["time_s"]:.1f} s, '
                    f'{c["cpu_s"]:.1f} s CPU, peak {c["peak_mb"]:.0f} MB'
                )
            if baseline:
                base = rows[0][1]
                for name, c in rows[1:]:
                    cpu, peak = c['cpu_s'] / base['cpu_s'], c['peak_mb'] / base['peak_mb']
                    met &= name != 'this tree' or (cpu <= 1.0 and peak <= 1.0)
                    print(f'  {name}: CPU x{cpu:.2f}, time x{c["time_s"] / base["time_s"]:.2f}, peak x{peak:.2f}')
    if baseline:
        verdict = 'met' if met else 'NOT met'
        print(f'target (this tree at its defaults: CPU time and peak memory no more than the baseline): {verdict}')


def holidays(env: dict) -> None:
    """The holidays table: each case planned in its own subprocess."""
    print('\n== holidays between cells: thesis lakebed, checked on a 4x finer grid (target >= 99.99 %)')
    for margin, subgrid in HOLIDAY_CASES:
        cmd = [sys.executable, __file__, '--holidays', str(margin), str(subgrid)]
        h = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True, env=env).stdout.splitlines()[-1])
        judged = f'{subgrid}x{subgrid} sub-grid' if subgrid else 'cell centres'
        print(
            f'margin {margin:4.2f} cells, {judged:13}: {h["stations"]} stations ({h["per_n_star"]:.3f} N*), grid '
            f'coverage {100 * h["coverage"]:.2f} %, overlap {100 * h["overlap"]:.2f} %; 4x check: coverage '
            f'{100 * h["fine_coverage"]:.3f} %, overlap {100 * h["fine_overlap"]:.2f} %; {h["time_s"]:.0f} s'
        )
    print('sample lake (scripts/demo.sh), 4x4 sub-grid points checked:')
    for subgrid in (0, SUBGRID):
        cmd = [sys.executable, __file__, '--lake', str(subgrid)]
        h = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True, env=env).stdout.splitlines()[-1])
        judged = f'{subgrid}x{subgrid} sub-grid' if subgrid else 'cell centres'
        seen = f'coverage {100 * h["coverage"]:.2f} %, overlap {100 * h["overlap"]:.2f} %'
        sub = f'sub-grid coverage {100 * h["subgrid_coverage"]:.3f} % (report: {h["reported"]})'
        print(f'  {judged:13}: {h["stations"]} stations ({h["per_n_star"]:.3f} N*), {seen}; {sub}; {h["time_s"]:.0f} s')


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--one', type=float, help=argparse.SUPPRESS)
    ap.add_argument('--holidays', type=float, nargs=2, help=argparse.SUPPRESS)
    ap.add_argument('--lake', type=int, help=argparse.SUPPRESS)
    ap.add_argument('--baseline', help='another tree (a folder, or a git revision) to run the 1 M-cell case with')
    ap.add_argument('--rounds', type=int, default=2, help='rounds of the 1 M-cell comparison (default 2)')
    ap.add_argument('--skip-scale', action='store_true', help='skip the 1 M-cell comparison')
    ap.add_argument('--only-holidays', action='store_true', help='run only the holidays table')
    ap.add_argument('--only-scale', action='store_true', help='run only the 1 M-cell comparison')
    args = ap.parse_args()
    if args.one:
        print(json.dumps(reservoir_case(args.one)))
        return
    if args.holidays is not None:
        print(json.dumps(holidays_case(args.holidays[0], int(args.holidays[1]))))
        return
    if args.lake is not None:
        print(json.dumps(lake_case(args.lake)))
        return
    tree = HERE.parent
    env = dict(os.environ, PYTHONPATH=sources(tree))

    def case(half_angle: float) -> dict:
        cmd = [sys.executable, __file__, '--one', str(half_angle)]
        out = subprocess.run(cmd, check=True, capture_output=True, text=True, env=env)
        return json.loads(out.stdout.strip().splitlines()[-1])

    if args.only_holidays:
        holidays(env)
        return
    if args.only_scale:
        scale(tree, args.baseline, args.rounds)
        return
    r = case(30.0)
    where = 'θ = 30°, min depth 15 m, 15 m cells, dock at the end of the arm, closed tour'
    print(f'== reservoir: {where}, {SUBGRID}x{SUBGRID} sub-grid')
    print(
        f'water {r["water_km2"]:.2f} km², deepest {r["deepest"]:.1f} m; {r["cells"]} reachable cells to survey, '
        f'{r["unreachable_m2"]:.0f} m² unreachable (the pond)'
    )
    print(
        f'{r["stations"]} stations: {r["stations"] / r["n_star"]:.3f} N* (N* {r["n_star"]:.0f}), '
        f'{r["stations"] / r["centre_bound"]:.2f} × the cell-centre bound ({r["centre_bound"]:.0f}); '
        f'coverage {100 * r["coverage"]:.2f} %, overlap {100 * r["overlap"]:.1f} %, sub-grid coverage '
        f'{100 * r["subgrid_coverage"]:.3f} %'
    )
    met = r['coverage'] == 1.0 and r['stations'] <= 1.15 * r['n_star'] and r['time_s'] < 60.0
    print(
        f'planned in {r["time_s"]:.1f} s (stations {r["place_s"]:.1f} s), peak {r["peak_mb"]:.0f} MB: '
        f'target (every reachable cell seen, <= 1.15 N*, < 60 s) {"met" if met else "NOT met"}'
    )
    print('\n== tour: straight-line ordering + pass points vs water-distance ordering (same stations)')
    sparse = case(SPARSE_HALF_ANGLE)
    for title, c in (('θ = 30°', r), (f'θ = {SPARSE_HALF_ANGLE:g}° (fewer, farther stations)', sparse)):
        print(f'{title}: {c["stations"]} stations')
        for name, (length, seconds, ordering, passes) in c['tours'].items():
            km = length / 1000
            print(f'  {name:9} {km:8.2f} km  {passes:4d} pass points  ordered in {seconds:5.1f} s  ({ordering})')
        s, w = c['tours']['straight'][0], c['tours']['water'][0]
        print(f'  water-distance tour is {100 * (s - w) / s:.1f} % shorter')
    holidays(env)
    if args.skip_scale:
        return
    scale(tree, args.baseline, args.rounds)


if __name__ == '__main__':
    main()
