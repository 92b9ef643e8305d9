"""Coverage progress and replanning: per-fix cost, replanning the rest, and a drive seen to the end.

1. The sample lake (θ = 30°, 3 m min depth, the planner's adaptive plan): the boat dwells 10 s
   at each of the first third of the stations in tour order, with 10 Hz fixes (0.3 m noise),
   and drives between them; the time of each progress update (target < 2 ms per fix).
2. Replanning the unseen two thirds from the boat's position with the same options (target < 5 s).
3. The simulated drive (lakecover_sim: the buoy on the route, a crossing boat, the shore, a
   current, GPS dropout and outage) in closed loop with both drivers and the monitor; its
   progress; the rest replanned and driven (the buoy still moored, kept out of) until every
   surveyed cell of the area is seen, only cells under the buoy's keep-out are left, or four
   replans have been tried. In station mode, in lines mode, and in lines mode cut short after
   60 s (a flat battery: the rest replanned as lines). Prints boat time against the plan's
   estimate.

    .venv/bin/python bench/bench_progress.py
"""

import dataclasses
import math
import random
import statistics
import time

from lakecover_common.bag import BagMessage
from lakecover_common.messages import Pose2D
from lakecover_planner.core.coverage import seen_counts
from lakecover_planner.core.planner import make_plan
from lakecover_planner.core.samples import SAMPLES
from lakecover_progress.bagfeed import INPUTS, apply
from lakecover_progress.core.progress import ObstructedRest, Progress
from lakecover_sim.core.radar import Scene
from lakecover_sim.core.scenario import DRIVES
from lakecover_sim.run import simulate

S = 1_000_000_000


def lake_progress() -> None:
    options = {'sample': 'lake', **SAMPLES['lake'].defaults, 'dwell': 10.0, 'speed': 1.5}
    t = time.perf_counter()
    plan = make_plan(options)
    print(
        f'sample lake: {len(plan.stations)} stations planned in {time.perf_counter() - t:.1f} s, '
        f'estimate {plan.survey_time_s / 3600:.2f} h'
    )
    p = Progress(options)
    d = plan.datum
    p.on_datum(d.latitude, d.longitude, d.altitude)
    p.on_path([Pose2D(float(x), float(y), 0.0) for x, y in plan.map_route])
    print(f'{int(p.survey.surveyed.sum())} surveyed cells of {p.survey.surveyed.size}')
    rng = random.Random(1)
    bathy = p.survey.bathy
    third = len(plan.route.xy) // 3
    stamp, costs = 0, []
    prev = plan.route.xy[0]
    for x, y in plan.route.xy[1:third]:
        n = max(1, math.ceil(math.hypot(x - prev[0], y - prev[1]) / 0.15))  # 1.5 m/s at 10 Hz
        pts = [(prev[0] + (x - prev[0]) * k / n, prev[1] + (y - prev[1]) * k / n) for k in range(1, n)]
        pts += [(x, y)] * 105  # 10.5 s at the station
        for px, py in pts:
            lon, lat = bathy.to_lonlat(px + rng.gauss(0, 0.3), py + rng.gauss(0, 0.3))
            t = time.perf_counter()
            p.on_fix(stamp, float(lat), float(lon), True)
            costs.append(time.perf_counter() - t)
            stamp += S // 10
        prev = (x, y)
    s = p.summary()
    costs.sort()
    print(
        f'progress per fix: mean {1000 * statistics.fmean(costs):.3f} ms, '
        f'p99 {1000 * costs[len(costs) * 99 // 100]:.3f} ms, max {1000 * costs[-1]:.2f} ms '
        f'over {len(costs)} fixes (target < 2 ms per fix)'
    )
    print(
        f'after a third of the route: {100 * s.fraction_seen:.1f} % seen, {s.visited} visited, '
        f'{s.remaining_time_s / 3600:.2f} h left'
    )
    t = time.perf_counter()
    rest = p.replan()
    took = time.perf_counter() - t
    verdict = 'met' if took < 5.0 else 'NOT met'
    rep = rest.report()
    print(
        f'replanning the unseen {rep["surveyed_cells"]} cells: {took:.1f} s (target < 5 s: {verdict}), '
        f'{rep["stations"]} stations, coverage of the rest {100 * rep["coverage"]:.2f} %'
    )
    planned = seen_counts(p.survey, rest.stations) > 0
    anew = Progress({**options, 'replan_method': ''})  # the planner's own method, placing afresh
    anew.on_datum(d.latitude, d.longitude, d.altitude)
    anew.counts, anew.position = p.counts, p.position
    t = time.perf_counter()
    fresh = anew.replan()
    print(
        f'the same planned anew (adaptive): {time.perf_counter() - t:.1f} s, {len(fresh.stations)} stations, '
        f"{fresh.survey_time_s / 3600:.2f} h against reusing the plan's stations: {len(rest.stations)} stations, "
        f'{rest.survey_time_s / 3600:.2f} h'
    )
    print(f'seen + the rest covers {100 * float((p.seen() | planned)[p.survey.surveyed].mean()):.2f} % of the lakebed')


def drive_to_the_end(mode: str, cut: float | None = None) -> None:
    """Drive the sample drive in ``mode`` (cut short after ``cut`` s if given: the battery), then
    replan and drive the rest until it is all seen."""
    sample = DRIVES[mode]
    progress = Progress({**sample.plan_options, 'dwell_tolerance': 2.0})

    def on_output(out):
        if out.topic in INPUTS:
            apply(progress, BagMessage(out.topic, out.msg.__msgtype__, out.stamp, out.msg))

    t = time.perf_counter()
    first = simulate(sample, on_output=on_output, **({} if cut is None else {'max_time': cut}))
    boat, estimate = first.track.duration, first.plan.survey_time_s
    s = progress.summary()
    print(
        f'\nsimulated drive in {mode} mode ({first.plan.summary()}; buoy on leg {sample.buoy_leg}'
        f'{"" if cut is None else f"; cut short after {cut:.0f} s"}): '
        f"{boat:.0f} s of boat time against the plan's {estimate:.0f} s; {100 * s.fraction_seen:.2f} % seen, "
        f'{s.skipped} waypoints skipped ({time.perf_counter() - t:.0f} s to simulate)'
    )
    scene = Scene(first.scene.buoys, (), first.scene.water, first.scene.range_max, first.scene.mount)
    t0 = sample.t0_ns + round(boat * S) + S
    total_boat, total_estimate, hidden = boat, estimate, 0
    for k in range(1, 5):
        if progress.summary().fraction_seen >= 1.0:
            break
        try:
            rest = progress.replan()
        except ObstructedRest as e:
            hidden = e.cells
            print(f'replan {k}: {e}')
            break
        scenario = dataclasses.replace(sample, t0_ns=t0, crossing=None, seed=sample.seed + k)
        drive = simulate(scenario, plan=rest, scene=scene, on_output=on_output)
        s = progress.summary()
        total_boat += drive.track.duration
        total_estimate += rest.survey_time_s
        t0 += round(drive.track.duration * S) + S
        print(
            f'replan {k}: {rest.summary()} for {rest.coverage.surveyed_cells} unseen cells, '
            f'{drive.track.duration:.0f} s (estimate {rest.survey_time_s:.0f} s); '
            f'now {100 * s.fraction_seen:.2f} % seen'
        )
    s = progress.summary()
    reachable = s.surveyed_cells - hidden
    verdict = 'met' if s.seen_cells >= reachable else 'NOT met'
    print(
        f"end: {100 * s.fraction_seen:.2f} % of the area's lakebed seen, {100 * s.seen_cells / reachable:.2f} % of "
        f'what the boat can see keeping {progress.options["keep_out"]} m from the buoy ({hidden} cells under it; '
        f"target 100 %: {verdict}); boat time {total_boat:.0f} s against the plans' estimates {total_estimate:.0f} s"
    )


if __name__ == '__main__':
    lake_progress()
    drive_to_the_end('stations')
    drive_to_the_end('lines')
    drive_to_the_end('lines', cut=60.0)
