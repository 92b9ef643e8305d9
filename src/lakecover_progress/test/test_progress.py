"""Progress from hand-made tracks, against cells counted by hand; the remainder replanned."""

import math

import numpy as np
import pytest

from lakecover_common.geodesy import Datum
from lakecover_common.messages import Pose2D
from lakecover_planner.core.bathymetry import load_bathymetry, write_depth_geotiff
from lakecover_planner.core.coverage import seen_counts
from lakecover_progress.core.frames import GridFrames
from lakecover_progress.core.progress import Progress
from lakecover_sim.core.scenario import SAMPLE_DRIVE

NS = 1_000_000_000
ORIGIN = (481_500.0, 3_767_600.0)  # UTM 17N, lower-left corner
SIZE = 40  # cells of 1 m
DEPTH = 2.5  # m: at θ = 45° every footprint has a 2.5 m radius


@pytest.fixture
def flat_lake(tmp_path):
    """(path of a 40 m × 40 m, 2.5 m deep lake GeoTIFF, its datum at the centre, its Bathymetry)."""
    path = tmp_path / 'flat.tif'
    write_depth_geotiff(path, np.full((SIZE, SIZE), DEPTH), 'EPSG:32617', (ORIGIN[0], ORIGIN[1] + SIZE), 1.0)
    bathy = load_bathymetry(path, all_water=True)
    lon, lat = bathy.to_lonlat(ORIGIN[0] + SIZE / 2, ORIGIN[1] + SIZE / 2)
    return path, Datum(float(lat), float(lon), 0.0), bathy


T0 = 1_781_000_000 * NS


def options(path, **kw):
    return dict(bathymetry=str(path), all_water=True, half_angle_deg=45.0, dwell=4.0, speed=1.0, **kw)


def disc(cx, cy, r=2.5):
    """Hand count: cells (row, col) whose centre is within r of (cx, cy), grid offset from the corner."""
    cells = set()
    for row in range(SIZE):
        for col in range(SIZE):
            x, y = col + 0.5, SIZE - row - 0.5  # row 0 is the top
            if (x - cx) ** 2 + (y - cy) ** 2 <= r * r:
                cells.add((row, col))
    return cells


class Feeder:
    def __init__(self, progress, frames):
        self.p, self.frames, self.t = progress, frames, T0

    def at(self, x, y, seconds, valid=True, step=0.1):
        """Fixes at corner-relative (x, y) m for ``seconds`` at 10 Hz."""
        for _ in range(round(seconds / step)):
            lon, lat = self.frames.bathy.to_lonlat(ORIGIN[0] + x, ORIGIN[1] + y)
            self.p.on_fix(self.t, float(lat), float(lon), valid)
            self.t += round(step * NS)

    def line(self, a, b, speed=1.0, step=0.1):
        n = round(math.hypot(b[0] - a[0], b[1] - a[1]) / (speed * step))
        for i in range(n + 1):
            f = i / n
            self.at(a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]), step)


def start(path, datum, poses_xy, **kw):
    p = Progress(options(path, **kw))
    p.on_datum(datum.latitude, datum.longitude)
    frames = GridFrames(p.survey.bathy, datum)
    m = frames.grid_to_map([ORIGIN[0] + x for x, _ in poses_xy], [ORIGIN[1] + y for _, y in poses_xy])
    p.on_path([Pose2D(float(x), float(y), 0.0) for x, y in m])
    return p, Feeder(p, frames)


def seen_cells(p):
    return {(int(r), int(c)) for r, c in zip(*np.nonzero(p.counts), strict=True)}


def test_stations_seen_while_dwelling_match_the_hand_count(flat_lake):
    path, datum, _ = flat_lake
    a, b, c, d, e = (10.5, 10.5), (20.5, 10.5), (30.5, 10.5), (30.5, 30.5), (10.5, 30.5)
    p, feed = start(path, datum, [a, b, c, d, e])
    assert len(disc(*a)) == 21  # 5 + 2·5 + 2·3 cells within 2.5 m of a cell centre
    feed.at(*a, 2.0)
    feed.at(*a, 0.5, valid=False)  # a short stretch without a fix does not break the dwell
    feed.at(*a, 2.5)
    feed.line(a, b, speed=3.0)
    feed.line(b, (25.5, 20.5), speed=3.0)  # passes b without stopping (1.3 s near it), never comes near c
    feed.line((25.5, 20.5), d, speed=3.0)
    for dx, dy in [(0.5, 0.0), (-0.5, 0.0), (0.0, 0.5), (0.0, -0.5)] * 12:
        feed.at(d[0] + dx, d[1] + dy, 0.1)  # 4.8 s wandering ±0.5 m: the mean is d
    assert seen_cells(p) == disc(*a) | disc(*d)
    assert p.counts.max() == 1
    s = p.summary()
    assert (s.visited, s.passed, s.skipped, s.pending) == (2, 1, 1, 1)
    assert p.reasons == {2: 'not reached within tolerance'}
    assert s.seen_cells == 42 and s.fraction_seen == pytest.approx(42 / SIZE**2)
    # what is left: e, 20 m from the boat's last fix near d, at 1 m/s, plus the 4 s dwell
    left = p.remaining()
    assert len(left) == 1 and s.remaining_time_s == pytest.approx(20.0 + 4.0, abs=0.6)
    assert left[0].x == pytest.approx(p.poses[4].x)


def test_a_station_the_monitor_dropped_is_skipped_for_it(flat_lake):
    path, datum, _ = flat_lake
    a, b, c = (10.5, 10.5), (20.5, 10.5), (30.5, 10.5)
    p, feed = start(path, datum, [a, b, c])
    p.on_safe_path([p.poses[0], p.poses[2]])
    feed.at(*a, 4.5)
    feed.line(a, c, speed=4.0)  # the dwell at c is the mean of its fixes: a fast approach hardly moves it
    feed.at(*c, 4.5)
    assert p.reasons == {1: 'dropped by the obstacle monitor'}
    assert seen_cells(p) == disc(*a) | disc(*c)


def test_lines_mode_sees_the_swath_once_per_pass(flat_lake):
    path, datum, _ = flat_lake
    p, feed = start(path, datum, [(5.5, 20.5), (25.5, 20.5)], mode='lines')
    feed.line((5.5, 20.5), (25.5, 20.5), speed=1.5)
    # a 5-row band over the segment (5 rows × 21 columns) and two end caps of 5 + 3 cells
    swath = {
        (row, col)
        for row in range(SIZE)
        for col in range(SIZE)
        if math.dist((min(max(col + 0.5, 5.5), 25.5), 20.5), (col + 0.5, SIZE - row - 0.5)) <= 2.5
    }
    assert len(swath) == 5 * 21 + 2 * (5 + 3)
    assert seen_cells(p) == swath and p.counts.max() == 1
    feed.line((25.5, 20.5), (5.5, 20.5), speed=1.5)  # back along the same line: a second pass
    assert p.counts.max() == 2 and seen_cells(p) == swath
    assert p.summary().visited == 2  # both ends reached


def test_remainder_plus_seen_covers_everything(flat_lake):
    path, datum, _ = flat_lake
    a, d = (10.5, 10.5), (30.5, 30.5)
    p, feed = start(path, datum, [a, d])
    feed.at(*a, 4.5)
    feed.line(a, (20.5, 20.5))
    plan = p.replan()
    assert plan.start == pytest.approx(p.position)
    assert plan.coverage.surveyed_cells == SIZE**2 - 21  # only the unseen cells were planned
    planned = seen_counts(p.survey, plan.stations) > 0
    assert (p.seen() | planned)[p.survey.surveyed].all()
    p.on_path([Pose2D(float(x), float(y), 0.0) for x, y in plan.map_route])
    assert len(p.remaining()) == len(plan.map_route)


def test_a_few_scattered_unseen_cells_are_replanned():
    """The planner's adaptive method starts from one cell when its lattice misses a sliver of lakebed."""
    p = Progress(SAMPLE_DRIVE.plan_options)
    p.on_datum(34.0505632, -81.1978478)
    p.on_path([Pose2D(0.0, 0.0, 0.0)])
    p.position = (481_720.0, 3_767_810.0)
    rows, cols = np.nonzero(p.survey.surveyed)
    p.counts[p.survey.surveyed] = 1
    for i in (0, 500, 1000):  # three lone cells left unseen
        p.counts[rows[i], cols[i]] = 0
    plan = p.replan()
    assert plan.coverage.surveyed_cells == 3 and plan.coverage.coverage == 1.0
    assert (p.seen() | (seen_counts(p.survey, plan.stations) > 0))[p.survey.surveyed].all()


def test_a_replan_keeps_out_of_where_the_monitor_skipped_a_station(flat_lake):
    path, datum, _ = flat_lake
    a, b, c = (5.5, 20.5), (20.5, 20.5), (35.5, 20.5)
    p, feed = start(path, datum, [a, b, c], keep_out=7.7)
    p.on_safe_path([p.poses[0], p.poses[2]])  # an obstacle at b
    feed.at(*a, 4.5)
    feed.line(a, (20.5, 10.5), speed=4.0)  # round b, 10 m off it
    feed.line((20.5, 10.5), c, speed=4.0)
    feed.at(*c, 4.5)
    assert p.reasons == {1: 'dropped by the obstacle monitor'}
    # boat at c, 15 m from b: the whole 7.7 m disc round b's cell centre is kept out
    keep = p.keep_out()
    assert {(int(r), int(col)) for r, col in zip(*np.nonzero(keep), strict=True)} == disc(*b, r=7.7)
    plan = p.replan()
    grid_b = np.array([ORIGIN[0] + b[0], ORIGIN[1] + b[1]])
    assert np.hypot(*(plan.grid_route - grid_b).T).min() > 7.7 - 0.5  # no station or leg in the disc
    planned = seen_counts(p.survey, plan.stations) > 0
    # what is under the disc beyond a footprint (2.5 m) from its edge cannot be seen: left, and only that
    left = p.survey.surveyed & ~(p.seen() | planned)
    assert {(int(r), int(col)) for r, col in zip(*np.nonzero(left), strict=True)} <= disc(*b, r=7.7 - 2.5 + 1.0)
    assert left.sum() >= len(disc(*b, r=7.7 - 2.5 - 1.0))


def test_a_keep_out_stops_short_of_the_boat(flat_lake):
    path, datum, _ = flat_lake
    p, _ = start(path, datum, [(20.5, 20.5)], keep_out=8.0)
    p.obstacles = [(ORIGIN[0] + 20.5, ORIGIN[1] + 20.5)]
    p.position = (ORIGIN[0] + 25.5, ORIGIN[1] + 20.5)  # 5 m off: the disc shrinks to 5 m − 1 cell
    keep = p.keep_out()
    assert {(int(r), int(col)) for r, col in zip(*np.nonzero(keep), strict=True)} == disc(20.5, 20.5, r=4.0)


def test_a_rest_only_an_obstacle_hides_is_a_clear_error(flat_lake):
    from lakecover_progress.core.progress import ObstructedRest

    path, datum, _ = flat_lake
    p, _ = start(path, datum, [(20.5, 20.5)], keep_out=8.0)
    p.counts[:] = 1
    p.counts[19:22, 19:22] = 0  # 9 cells under the obstacle, more than 2.5 m inside its 8 m disc
    p.obstacles = [(ORIGIN[0] + 20.5, ORIGIN[1] + 19.5)]
    p.position = (ORIGIN[0] + 5.5, ORIGIN[1] + 5.5)
    with pytest.raises(ObstructedRest, match=r'the 9 unseen cells lie within 8\.0 m of obstacles') as err:
        p.replan()
    assert err.value.cells == 9


def test_lines_mode_replans_the_rest_as_lines(flat_lake):
    path, datum, _ = flat_lake
    p, feed = start(path, datum, [(2.5, 2.5), (37.5, 2.5)], mode='lines', turn_radius=2.0)
    feed.line((2.5, 2.5), (37.5, 2.5), speed=1.5)
    plan = p.replan()
    assert plan.report()['mode'] == 'lines' and plan.coverage.unseen_cells == 0
    assert plan.grid_route[0] == pytest.approx(p.position)
    assert not plan.dwells.any()


def test_a_transit_past_a_later_station_skips_nothing(flat_lake):
    path, datum, _ = flat_lake
    a, b, c, d = (5.5, 5.5), (5.5, 20.5), (20.5, 20.5), (35.5, 20.5)
    p, feed = start(path, datum, [a, b, c, d])
    feed.line((35.5, 5.5), c, speed=3.0)  # from the ramp past c (no dwell) toward the first station
    feed.line(c, a, speed=3.0)
    assert p.summary().skipped == 0 and p.summary().passed == 0  # c is still pending
    for station, nxt in ((a, b), (b, c), (c, d)):
        feed.at(*station, 4.5)
        feed.line(station, nxt, speed=3.0)
    feed.at(*d, 4.5)
    s = p.summary()
    assert (s.visited, s.passed, s.skipped, s.pending) == (4, 0, 0, 0)
    assert seen_cells(p) == disc(*a) | disc(*b) | disc(*c) | disc(*d)


def test_a_scattered_rest_in_lines_mode_is_run_to_from_the_boat(flat_lake):
    path, datum, _ = flat_lake
    p, _ = start(path, datum, [(2.5, 2.5), (37.5, 2.5)], mode='lines', turn_radius=2.0)
    p.counts[:] = 1
    for row, col in ((5, 5), (20, 30), (35, 12)):  # three lone cells: no survey line fits
        p.counts[row, col] = 0
    p.position = (ORIGIN[0] + 20.0, ORIGIN[1] + 20.0)
    plan = p.replan()
    assert len(plan.lines) == 0 and plan.coverage.unseen_cells == 0
    assert plan.grid_route[0] == pytest.approx(p.position)


def quaternion(roll=0.0, pitch=0.0, yaw=0.0):
    """(x, y, z, w) of R = Rz(yaw)·Ry(pitch)·Rx(roll)."""
    cr, sr, cp, sp, cy, sy = (f(a / 2) for a in (roll, pitch, yaw) for f in (math.cos, math.sin))
    return (
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
        cr * cp * cy + sr * sp * sy,
    )


@pytest.mark.parametrize(
    ('roll', 'pitch', 'yaw', 'shift'),
    [
        (math.atan(0.4), 0.0, 0.0, (0.0, 1.0)),  # facing east, rolled left side up: looks 2.5·0.4 m north
        (0.0, math.atan(0.4), 0.0, (-1.0, 0.0)),  # bow down (+pitch, y left): the down axis tips aft, west
        (0.0, math.atan(0.8), math.pi / 2, (0.0, -2.0)),  # facing north, bow down: looks south
    ],
)
def test_the_imu_tilts_the_footprint_by_depth_times_tan_tilt(flat_lake, roll, pitch, yaw, shift):
    path, datum, _ = flat_lake
    p, feed = start(path, datum, [(5.5, 5.5), (35.5, 5.5)], mode='lines')
    p.on_imu(feed.t, quaternion(roll, pitch, yaw))
    feed.at(20.5, 20.5, 0.1)  # one fix, 2.5 m over the bed
    assert seen_cells(p) == disc(20.5 + shift[0], 20.5 + shift[1])


def test_an_old_or_missing_orientation_leaves_the_footprint_under_the_boat(flat_lake):
    path, datum, _ = flat_lake
    p, feed = start(path, datum, [(5.5, 5.5), (35.5, 5.5)], mode='lines')
    p.on_imu(feed.t - 600_000_000, quaternion(roll=0.3))  # 0.6 s before the fix
    feed.at(20.5, 20.5, 0.1)
    assert seen_cells(p) == disc(20.5, 20.5)
    p, feed = start(path, datum, [(5.5, 5.5), (35.5, 5.5)], mode='lines', imu_tilt=False)
    p.on_imu(feed.t, quaternion(roll=0.3))
    feed.at(20.5, 20.5, 0.1)
    assert seen_cells(p) == disc(20.5, 20.5)
    p.on_imu(feed.t, quaternion(roll=math.radians(50.0)))  # past 45°: the cone grazes the bed
    p.options['imu_tilt'] = True
    feed.at(10.5, 10.5, 0.1)
    assert seen_cells(p) == disc(20.5, 20.5)


def test_a_dwell_sees_from_the_mean_of_its_tilted_footprints(flat_lake):
    path, datum, _ = flat_lake
    p, feed = start(path, datum, [(20.5, 20.5)])
    p.on_imu(feed.t, quaternion(roll=math.atan(0.4)))  # steady list to port: 1 m north
    for _ in range(45):
        p.on_imu(feed.t, quaternion(roll=math.atan(0.4)))
        feed.at(20.5, 20.5, 0.1)
    assert p.summary().visited == 1
    assert seen_cells(p) == disc(20.5, 21.5)
