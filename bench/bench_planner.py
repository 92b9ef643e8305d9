"""Planner benchmark: every method side by side on the thesis lakebed and the sample lake,
then growth of time and memory with lake size, and the 4 km² scale target.

    .venv/bin/python bench/bench_planner.py [--skip-scale]

Each run is a fresh subprocess so its peak memory (ru_maxrss) is its own.
"""

from __future__ import annotations

import argparse
import json
import resource
import subprocess
import sys
import time

METHODS = ('adaptive', 'uniform', 'sigma1d', 'sigma2d', 'sigma2d-sqrt')
CASES = {'thesis': {'half_angle_deg': 2.3}, 'lake': {'half_angle_deg': 30.0, 'min_depth': 3.0}}


def one(
    case: str, method: str, zoom: float, half_angle: float | None, cell: float | None = None, extra: str = '{}'
) -> dict:
    """Plan one case in this process; report figures and this process's peak memory.

    ``extra``: more make_survey options as JSON (e.g. '{"nav_depth": 3.0}')."""
    import numpy as np
    from scipy import ndimage

    from lakecover_planner.core.bathymetry import Bathymetry
    from lakecover_planner.core.coverage import report
    from lakecover_planner.core.passage import water_route
    from lakecover_planner.core.planner import place_stations
    from lakecover_planner.core.route import order_stations
    from lakecover_planner.core.samples import load_sample
    from lakecover_planner.core.survey import make_survey

    opts = dict(CASES[case], **json.loads(extra))
    if half_angle is not None:
        opts['half_angle_deg'] = half_angle
    bathy = load_sample(case)
    if zoom != 1.0:
        d = ndimage.zoom(np.nan_to_num(bathy.depth, nan=-1.0), zoom, order=1)
        step = cell or abs(bathy.dx)
        bathy = Bathymetry(np.where(d > 0, d, np.nan), step / 2, step * (d.shape[0] - 0.5), step, -step, None, case)
    t0, c0 = time.perf_counter(), time.process_time()
    survey = make_survey(bathy, **opts)
    stations = place_stations(survey, method, 0, lambda _t: None)
    t_place = time.perf_counter() - t0
    tour = order_stations(stations)
    route = water_route(survey, stations[tour.order], np.ones(len(stations), dtype=bool))
    elapsed, cpu = time.perf_counter() - t0, time.process_time() - c0
    rep = report(survey, stations)
    return {
        'case': case,
        'method': method,
        'cells': int(survey.surveyed.sum()),
        'coverage': rep.coverage,
        'overlap': rep.overlap,
        'redundancy': rep.redundancy,
        'stations': rep.stations,
        'per_n_star': rep.stations_per_n_star,
        'subgrid_coverage': rep.subgrid_coverage,
        'tour': route.length,
        'place_s': t_place,
        'time_s': elapsed,
        'cpu_s': cpu,  # CPU time of the same span, every thread (less swayed by a shared machine's load)
        'peak_mb': resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
    }


def run(
    case: str,
    method: str,
    zoom: float = 1.0,
    half_angle: float | None = None,
    cell: float | None = None,
    extra: str = '{}',
) -> dict:
    cmd = [sys.executable, __file__, '--one', case, method, str(zoom), str(half_angle or ''), str(cell or '')]
    cmd += ['--extra', extra]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def table(rows: list[dict], baseline: str = 'uniform') -> None:
    base = {r['case']: r for r in rows if r['method'] == baseline}
    head = (
        f'{"case":7} {"method":13} {"cells":>8} {"cover%":>7} {"overlap%":>8} {"redund%":>8} {"stations":>8} '
        f'{"/N*":>6} {"vs unif":>7} {"tour":>10} {"time s":>7} {"peak MB":>8}'
    )
    print(head)
    print('-' * len(head))
    for r in rows:
        ratio = r['stations'] / base[r['case']]['stations'] if r['case'] in base else float('nan')
        print(
            f'{r["case"]:7} {r["method"]:13} {r["cells"]:8d} {100 * r["coverage"]:7.2f} {100 * r["overlap"]:8.1f} '
            f'{100 * r["redundancy"]:8.1f} {r["stations"]:8d} {r["per_n_star"]:6.3f} {ratio:7.2f} {r["tour"]:10.1f} '
            f'{r["time_s"]:7.1f} {r["peak_mb"]:8.0f}'
        )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--one', nargs=5, help=argparse.SUPPRESS)
    ap.add_argument('--extra', default='{}', help=argparse.SUPPRESS)
    ap.add_argument('--skip-scale', action='store_true', help='skip the 4 km² scale run')
    args = ap.parse_args()
    if args.one:
        case, method, zoom, half, cell = args.one
        half_angle, step = float(half) if half else None, float(cell) if cell else None
        print(json.dumps(one(case, method, float(zoom), half_angle, step, args.extra)))
        return
    print('== methods side by side (targets for adaptive: coverage 100 %, <= 1.15 N*, overlap <= 30 %)')
    rows = [run(case, m) for case in CASES for m in METHODS]
    table(rows)
    for r in rows:
        if r['method'] == 'adaptive':
            met = r['coverage'] == 1.0 and r['per_n_star'] <= 1.15 and r['overlap'] <= 0.30
            print(f'{r["case"]}: adaptive targets {"met" if met else "NOT met"}')
    print('\n== growth with lake size (sample lake zoomed, adaptive)')
    rows = [run('lake', 'adaptive', zoom) for zoom in (1.0, 2.0, 4.0)]
    t1, m1 = rows[0]['time_s'], rows[0]['peak_mb']
    for r, k in zip(rows, (1, 4, 16), strict=True):
        print(
            f'x{k:<3} cells {r["cells"]:8d}  stations {r["stations"]:6d}  time {r["time_s"]:7.1f} s '
            f'(x{r["time_s"] / t1:5.1f})  peak {r["peak_mb"]:7.0f} MB (x{r["peak_mb"] / m1:4.1f})'
        )
    if not args.skip_scale:
        print('\n== scale target: 4 km² on a 2 m grid (~1 M cells), ~10^4 stations: < 60 s, < 4 GB')
        # the sample lake zoomed 3.4× on its 1 m grid and read as 2 m cells: 3.3 km × 2.4 km of
        # grid, 4 km² of water; θ = 64° brings the station count to about 10^4
        r = run('lake', 'adaptive', 3.4, 64.0, 2.0)
        verdict = 'met' if r['time_s'] < 60 and r['peak_mb'] < 4096 else 'NOT met'
        print(
            f'cells {r["cells"]}, stations {r["stations"]} ({r["per_n_star"]:.3f} N*), coverage '
            f'{100 * r["coverage"]:.2f} %, time {r["time_s"]:.1f} s ({r["cpu_s"]:.1f} s CPU), '
            f'peak {r["peak_mb"]:.0f} MB: target {verdict}'
        )
        print('   the same with the 4x4 sub-grid judged (target: < 1.5x the CPU time above, < 1 GB)')
        s = run('lake', 'adaptive', 3.4, 64.0, 2.0, '{"subgrid": 4}')
        verdict = 'met' if s['cpu_s'] < 1.5 * r['cpu_s'] and s['peak_mb'] < 1024 else 'NOT met'
        print(
            f'stations {s["stations"]} ({s["per_n_star"]:.3f} N*), sub-grid seen {100 * s["subgrid_coverage"]:.3f} %, '
            f'time {s["time_s"]:.1f} s, {s["cpu_s"]:.1f} s CPU (x{s["cpu_s"] / r["cpu_s"]:.2f}), '
            f'peak {s["peak_mb"]:.0f} MB: target {verdict}'
        )


if __name__ == '__main__':
    main()
