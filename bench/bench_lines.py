"""Survey-lines benchmark: the lines mode side by side with a constant-spacing lawnmower and
the station tour, on the thesis lakebed, the sample lake and a lake with islands, then the
4 km² scale target.

    .venv/bin/python bench/bench_lines.py [--skip-scale]
    .venv/bin/python bench/bench_lines.py --pond [--baseline OTHER/src] [--limit S]

Targets (issue 13): coverage 100 % of the surveyed cells at the swath model; path length
≤ 1.10 L*, L* = Σ cell_area / (2r) (a sweep that sees every cell exactly once); every turn
radius ≥ --turn-radius; 4 km² on a 2 m grid in under 60 s. Each run is a fresh subprocess.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import resource
import subprocess
import sys
import time
from pathlib import Path

from bench_reservoir import sources  # beside this script: the same PYTHONPATH of a tree's sources

TREE = Path(__file__).resolve().parents[1]
PARTS = ('line', 'ring', 'turn', 'transit', 'repair', 'nudge')  # as lakecover_planner.core.lines.tour.PARTS

CASES = {
    'thesis': {'sample': 'thesis', 'half_angle_deg': 2.3, 'turn_radius': 0.01},
    'lake': {'sample': 'lake', 'half_angle_deg': 30.0, 'min_depth': 3.0, 'turn_radius': 5.0},
    'islands': {'half_angle_deg': 30.0, 'min_depth': 2.0, 'turn_radius': 5.0},
}


def islands_lake():
    """A 600 m × 400 m bowl, 18 m deep, with five islands of different sizes (1 m grid, no CRS)."""
    import numpy as np

    from lakecover_planner.core.bathymetry import Bathymetry

    xs = np.arange(0.5, 600.0, 1.0)
    ys = np.arange(399.5, 0.0, -1.0)
    x, y = np.meshgrid(xs, ys)
    rho = np.hypot((x - 300.0) / 280.0, (y - 200.0) / 185.0)
    depth = 18.0 * (1.0 - rho**2) + 2.0 * np.sin(x / 37.0) * np.cos(y / 29.0)
    for ix, iy, radius in ((150, 120, 25), (420, 260, 35), (300, 300, 15), (470, 110, 18), (200, 280, 12)):
        depth -= 30.0 * np.exp(-((x - ix) ** 2 + (y - iy) ** 2) / (2.0 * radius**2))
    depth = np.where(depth > 0, depth, np.nan)
    return Bathymetry(depth, 0.5, 399.5, 1.0, -1.0, None, 'islands')


def pond_survey():
    """120 m × 80 m of 2.2–3.2 m water (footprints 1.3–1.8 m at θ = 30°): the large-turning-radius case (ρ = 30 m)."""
    import numpy as np

    from lakecover_planner.core.bathymetry import Bathymetry
    from lakecover_planner.core.survey import make_survey

    x, y = np.meshgrid(np.arange(0.5, 124.0), np.arange(83.5, 0.0, -1.0))
    inside = (x > 2) & (x < 122) & (y > 2) & (y < 82)
    rho = np.maximum(np.abs(x - 62) / 60, np.abs(y - 42) / 40)
    depth = np.where(inside, 2.2 + 1.0 * (1 - rho**2), np.nan)
    return make_survey(Bathymetry(depth, 0.5, 83.5, 1.0, -1.0, None, 'pond'), half_angle_deg=30.0)


def run_pond() -> dict:
    """The pond at ρ = 30 m: time, coverage, cells reported unreachable, path/L* and searches run (−1: not counted)."""
    from lakecover_planner.core.lines.plan import plan_lines_path
    from lakecover_planner.core.lines.sweep import l_star, sweep_report

    t0 = time.perf_counter()
    survey = pond_survey()
    opts = {'turn_radius': 30.0, 'overlap': 0.1, 'path_spacing': 0.0, 'closed': False}
    drv, seen, _, _ = plan_lines_path(opts, survey, None, lambda _t: None)
    return {
        'time_s': time.perf_counter() - t0,
        'coverage': sweep_report(survey, seen).coverage,
        'unreachable': int(drv.unreachable.sum()),
        'per_l_star': drv.drive.length() / l_star(survey),
        'searches': getattr(drv, 'searches', -1),
    }


def pond(baseline: str | None, limit: float) -> None:
    """The pond case with these sources and (if given) a baseline's, side by side (each stopped after ``limit`` s)."""
    print('== large turning radius: 120 m x 80 m pond, footprints 1.3-1.8 m, rho 30 m (target: well under a minute)')
    for name, src in (('baseline', baseline), ('this', None)):
        if name == 'baseline' and not src:
            continue
        env = dict(os.environ, PYTHONPATH=sources(TREE))  # this tree's sources, not what is installed
        if src:
            env['PYTHONPATH'] = os.pathsep.join(str(p) for p in sorted(Path(src).glob('*/')))
        try:
            done = subprocess.run(
                [sys.executable, __file__, '--one', 'pond', '', '0.1'], env=env, check=True, capture_output=True,
                text=True, timeout=limit,
            )  # fmt: skip
        except subprocess.TimeoutExpired:
            print(f'{name:8} stopped after {limit:.0f} s')
            continue
        r = json.loads(done.stdout.strip().splitlines()[-1])
        print(
            f'{name:8} {r["time_s"]:7.1f} s  coverage {100 * r["coverage"]:6.2f} %  unreachable {r["unreachable"]:5d} '
            f'cells  path {r["per_l_star"]:6.3f} L*  searches {r["searches"]}'
        )


def survey_of(case: str):
    from lakecover_planner.core.samples import load_sample
    from lakecover_planner.core.survey import make_survey

    o = CASES[case]
    bathy = islands_lake() if case == 'islands' else load_sample(o['sample'])
    return make_survey(bathy, half_angle_deg=o['half_angle_deg'], min_depth=o.get('min_depth', 0.0))


def run_lines(case: str, overlap: float) -> dict:
    import numpy as np

    from lakecover_planner.core.lines import polyline
    from lakecover_planner.core.lines.dubins import shortest_length
    from lakecover_planner.core.lines.plan import min_turn_radius, plan_lines_path
    from lakecover_planner.core.lines.sweep import l_star, sweep_report

    o = CASES[case]
    t0 = time.perf_counter()
    survey = survey_of(case)
    opts = {'turn_radius': o['turn_radius'], 'overlap': overlap, 'path_spacing': 0.0, 'closed': False}
    drv, seen, before, _ = plan_lines_path(opts, survey, None, lambda _t: None)
    elapsed = time.perf_counter() - t0
    xy = drv.drive.arrays()[0]
    length = drv.drive.length()
    rep = sweep_report(survey, seen)
    # the least the kept lines' turns can cost: the shortest Dubins path between each line end and the
    # next line's start, in the order driven, as planned (no pull-back, water ignored)
    least_turns = sum(shortest_length(tuple(a), tuple(b), o['turn_radius']) for a, b in drv.joins)
    return {
        'coverage': rep.coverage,
        'least_turns': least_turns / l_star(survey),
        'parts': {k: v / l_star(survey) for k, v in drv.drive.parts.items()},
        'holidays_before_repair': len(before),
        'lines': len(drv.drive.lines),
        'length': length,
        'per_l_star': length / l_star(survey),
        'turning_share': drv.drive.turning_length / length,
        'min_turn_radius': min_turn_radius(xy),
        'sharp_corners': int(np.sum(polyline.bend_radii(xy) < o['turn_radius'] * (1 - 1e-6))),
        'unreachable': int(drv.unreachable.sum()),
        'time_s': elapsed,
    }


def run_mower(case: str, overlap: float) -> dict:
    """Straight lines at one spacing, 2·r_min·(1 − overlap), best direction per cell, driven with Dubins turns."""
    from dataclasses import replace

    import numpy as np

    from lakecover_planner.core.lines.pattern import plan_lines
    from lakecover_planner.core.lines.sweep import l_star, sweep_report, swept
    from lakecover_planner.core.lines.tour import drive_lines

    o = CASES[case]
    survey = survey_of(case)
    flat = replace(survey, radius=np.where(survey.surveyed, survey.r_min, np.nan))
    cells = plan_lines(flat, overlap, o['turn_radius'], band_ratio=math.inf)
    step = max(o['turn_radius'] / 4, abs(survey.bathy.dx))
    drv = drive_lines(survey, cells, None, o['turn_radius'], step)
    rep = sweep_report(survey, swept(survey, drv.drive.arrays()[0]))
    lines_only = float(survey.surveyed.sum() * survey.bathy.cell_area / (2 * survey.r_min * (1 - overlap)))
    return {
        'coverage': rep.coverage,
        'length': drv.drive.length(),
        'per_l_star': drv.drive.length() / l_star(survey),
        'lines_only_per_l_star': lines_only / l_star(survey),
    }


def run_stations(case: str) -> dict:
    """The adaptive station tour (default options): boat time = tour / speed + dwell per station."""
    from lakecover_planner.core.planner import make_plan

    o = CASES[case]
    if case == 'islands':
        import tempfile
        from pathlib import Path

        import numpy as np

        path = Path(tempfile.mkdtemp()) / 'islands.npy'
        np.save(path, np.nan_to_num(islands_lake().depth, nan=0.0))
        values = {'bathymetry': str(path), 'cell_size': 1.0}
    else:
        values = {'sample': o['sample']}
    values |= {'half_angle_deg': o['half_angle_deg'], 'min_depth': o.get('min_depth', 0.0)}
    plan = make_plan(values)
    return {'stations': len(plan.stations), 'tour': plan.tour_length, 'time_s': plan.survey_time_s}


def run_scale() -> dict:
    """The sample lake zoomed 3.4× and read as 2 m cells (~1 M cells, ~4 km² of water), θ = 45°."""
    import numpy as np
    from scipy import ndimage

    from lakecover_planner.core.bathymetry import Bathymetry
    from lakecover_planner.core.lines.plan import plan_lines_path
    from lakecover_planner.core.lines.sweep import l_star, sweep_report
    from lakecover_planner.core.samples import load_sample
    from lakecover_planner.core.survey import make_survey

    b = load_sample('lake')
    d = ndimage.zoom(np.nan_to_num(b.depth, nan=-1.0), 3.4, order=1)
    bathy = Bathymetry(np.where(d > 0, d, np.nan), 1.0, 2.0 * (d.shape[0] - 0.5), 2.0, -2.0, None, 'lake x3.4')
    t0 = time.perf_counter()
    survey = make_survey(bathy, half_angle_deg=45.0, min_depth=3.0)
    opts = {'turn_radius': 5.0, 'overlap': 0.1, 'path_spacing': 0.0, 'closed': False}
    drv, seen, _, _ = plan_lines_path(opts, survey, None, lambda _t: None)
    elapsed = time.perf_counter() - t0
    return {
        'cells': int(survey.surveyed.sum()),
        'area_km2': float(survey.surveyed.sum() * survey.bathy.cell_area / 1e6),
        'coverage': sweep_report(survey, seen).coverage,
        'per_l_star': drv.drive.length() / l_star(survey),
        'time_s': elapsed,
    }


def one(what: str, case: str, overlap: float) -> dict:
    out = {
        'lines': lambda: run_lines(case, overlap),
        'mower': lambda: run_mower(case, overlap),
        'stations': lambda: run_stations(case),
        'scale': run_scale,
        'pond': run_pond,
    }[what]()
    out['peak_mb'] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    return out


def run(what: str, case: str = '', overlap: float = 0.1) -> dict:
    cmd = [sys.executable, __file__, '--one', what, case, str(overlap)]
    env = dict(os.environ, PYTHONPATH=sources(TREE))
    done = subprocess.run(cmd, check=True, capture_output=True, text=True, env=env).stdout
    return json.loads(done.strip().splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--one', nargs=3, help=argparse.SUPPRESS)
    ap.add_argument('--skip-scale', action='store_true', help='skip the 4 km² scale run')
    ap.add_argument('--pond', action='store_true', help='only the large-turning-radius pond case')
    ap.add_argument('--baseline', help='with --pond: a src/ directory (another checkout) to run side by side')
    ap.add_argument('--limit', type=float, default=900.0, help='with --pond: stop a run after this many s')
    args = ap.parse_args()
    if args.one:
        what, case, overlap = args.one
        print(json.dumps(one(what, case, float(overlap))))
        return
    if args.pond:
        pond(args.baseline, args.limit)
        return
    print('== survey lines side by side (targets: coverage 100 %, path <= 1.10 L*, every turn radius >= --turn-radius)')
    print(
        'NOTE: with overlap o the spacing alone gives a sweep of 1/(1 - o) L* (1.111 L* at the default 0.1) before\n'
        'any turn, so "path <= 1.10 L*" can only be met at overlap 0; "/floor" = path / (L* / (1 - o)) judges each\n'
        'run against its own floor. Breakdown: path per L* in survey lines, shore rings, turns from line to line,\n'
        'transits (start, between cells, water-path detours) and repair (runs to holidays, detours spliced in).'
    )
    head = (
        f'{"case":8} {"overlap":>7} {"cover%":>7} {"lines":>5} {"path/L*":>7} {"/floor":>6} {"turn%":>6} {"min R":>7} '
        f'{"unreach":>7} '
        f'{"sharp":>5} {"holid.":>6} {"bound":>6} '
        f'{"mower/L*":>8} {"(lines)":>7} {"lines h":>8} {"stations h":>10} {"ratio":>6} '
        f'{"time s":>6}'
    )
    print(head)
    print('-' * len(head))
    verdicts = []
    breakdown = []
    for case, o in CASES.items():
        stations = run('stations', case)
        for overlap in (0.1, 0.0):
            r = run('lines', case, overlap)
            m = run('mower', case, overlap)
            speed = 1.5  # the planner's default survey speed (grid units / s)
            hours = r['length'] / speed / 3600
            bound = r['parts'].get('line', 0.0) + r['parts'].get('ring', 0.0) + r['least_turns']
            st_hours = stations['time_s'] / 3600
            print(
                f'{case:8} {overlap:7.1f} {100 * r["coverage"]:7.2f} {r["lines"]:5d} {r["per_l_star"]:7.3f} '
                f'{r["per_l_star"] * (1 - overlap):6.3f} '
                f'{100 * r["turning_share"]:6.1f} {r["min_turn_radius"]:7.3g} {r["unreachable"]:7d} '
                f'{r["sharp_corners"]:5d} '
                f'{r["holidays_before_repair"]:6d} {bound:6.3f} '
                f'{m["per_l_star"]:8.3f} {m["lines_only_per_l_star"]:7.3f} '
                f'{hours:8.3f} {st_hours:10.3f} {hours / st_hours:6.3f} {r["time_s"]:6.1f}'
            )
            breakdown.append(f'{case:8} {overlap:7.1f} ' + ' '.join(f'{r["parts"].get(k, 0.0):7.3f}' for k in PARTS))
            met = {
                'coverage': r['coverage'] == 1.0,
                'length': r['per_l_star'] <= 1.10,
                'length against its overlap floor (<= 1.10)': r['per_l_star'] * (1 - overlap) <= 1.10,
                f'1.10 L* within reach of these lines (bound {bound:.3f})': bound <= 1.10,
                'turns': r['min_turn_radius'] >= o['turn_radius'] * (1 - 1e-6),
            }
            verdicts.append(
                f'{case} overlap {overlap}: ' + ', '.join(f'{k} {"met" if v else "NOT met"}' for k, v in met.items())
            )
    print('\n'.join(verdicts))
    print(f'\n-- path per L*, by part\n{"case":8} {"overlap":>7} ' + ' '.join(f'{k:>7}' for k in PARTS))
    print('\n'.join(breakdown))
    print(
        'columns: path/L* ours; mower/L*: constant spacing 2 r_min (1 - overlap) driven with Dubins turns, '
        '(lines): its straight lines alone; lines h / stations h: boat time at 1.5 units/s '
        '(stations: adaptive tour + 10 s dwell each); ratio = lines / stations; min R: smallest radius through three '
        'consecutive path samples; unreach: surveyed cells no drivable path reaches at the turning radius (left '
        'unseen); sharp: path samples bending tighter than the turning radius (0 by construction); '
        '/floor: path / (L* / (1 - overlap)); bound: the kept lines as driven plus the least their '
        "turns can cost (the shortest Dubins path from each line end to the next line's start in the order driven, "
        'no pull-back, water ignored), per L*: what this pattern costs with ideal turns and no holiday to repair; not '
        'a proof that no other pattern is shorter (fewer, longer lines turn less), but the turning radius forces it '
        'on these lines'
    )
    if not args.skip_scale:
        print('\n== scale target: 4 km² on a 2 m grid (~1 M cells): < 60 s')
        r = run('scale')
        print(
            f'{r["cells"]} cells, {r["area_km2"]:.2f} km², coverage {100 * r["coverage"]:.2f} %, '
            f'path {r["per_l_star"]:.3f} L*, {r["time_s"]:.1f} s, peak {r["peak_mb"]:.0f} MB: '
            f'{"met" if r["time_s"] < 60 else "NOT met"} (on the shared 2-core machine, under load)'
        )


if __name__ == '__main__':
    main()
