"""Fast on-water checks (core/lines/onwater.py): the same answers as the point-by-point checks
they stand in for (chords_on_water, Survey.over_water), on polylines near and across shores; and
the probe points of Dubins paths by which a path is proved off water without sampling it."""

import math

import numpy as np

from lakecover_planner.core.bathymetry import Bathymetry
from lakecover_planner.core.lines.dubins import PROBES, all_paths, probe_points
from lakecover_planner.core.lines.onwater import SPARE, WaterCheck
from lakecover_planner.core.lines.tour import chords_on_water
from lakecover_planner.core.survey import make_survey


def _pond(dx: float, dy: float, rocks: bool = True):
    """A 40 × 30 cell pond with an island and a spit of land and rocks, cells dx × dy (dy < 0: north up), so
    cell edges fall on many of the points tried."""
    depth = np.full((30, 40), 4.0)
    depth[:2, :] = depth[:, :3] = np.nan  # a shore along two sides (and the grid's edge along the others)
    depth[12:16, 18:23] = np.nan  # an island
    depth[22:, 30:34] = np.nan  # a spit of land from the south edge
    if rocks:
        depth[4::5, 6::7] = np.nan  # rocks of one cell, which chords between wet vertices cross
    return make_survey(Bathymetry(depth, 0.5 * dx, 29.5 * abs(dy), dx, dy, None, 'pond'), half_angle_deg=30.0)


def _polylines(rng: np.random.Generator, survey, count: int) -> list[np.ndarray]:
    """Random polylines of 2-12 points, chords 0.1-9 cells long, starting anywhere on or off the grid
    (some snapped to cell edges, where rounding picks the cell), and as many again whose vertices
    all lie on water (so only their chords decide)."""
    b = survey.bathy
    xmin, ymin, xmax, ymax = b.bounds()
    size = np.array([abs(b.dx), abs(b.dy)])
    out = []
    while len(out) < 2 * count:
        wet = len(out) >= count
        n = int(rng.integers(2, 13))
        start = rng.uniform([xmin - 2, ymin - 2], [xmax + 2, ymax + 2])
        steps = rng.uniform(0.1, 9.0, n - 1)[:, None] * size.min()
        turn = np.cumsum(rng.normal(0.0, 0.6, n - 1)) + rng.uniform(0, 2 * math.pi)
        pts = np.vstack([start, start + np.cumsum(steps * np.column_stack([np.cos(turn), np.sin(turn)]), axis=0)])
        if rng.random() < 0.3:  # vertices on cell edges
            pts = np.round(pts / size) * size
        if wet:
            pts = pts[: np.argmin(np.append(survey.over_water(pts), False))]  # up to the first vertex off water
            if len(pts) < 2:
                continue
        out.append(pts)
    return out


def test_a_polyline_is_clear_exactly_when_every_chord_is_on_water_point_by_point():
    rng = np.random.default_rng(7)
    for dx, dy in ((1.0, -1.0), (2.0, -0.5), (0.5, 1.5)):
        survey = _pond(dx, dy)
        nav = survey.station_water
        check = WaterCheck(survey, nav)
        polys = _polylines(rng, survey, 1500)
        got = [check.clear(p) for p in polys]
        want = [bool(chords_on_water(survey, nav, p).all()) for p in polys]
        assert got == want
        assert 100 < sum(want[:1500]) < 400 and 900 < sum(want[1500:]) < 1300  # both answers well represented
        assert check.clear(np.array([[-50.0, -50.0]]))  # one point: no chord, as chords_on_water says
        pts = np.vstack(polys)
        assert np.array_equal(check.wet(pts), survey.over_water(pts, nav))


def test_points_round_a_pose_are_proved_on_water_only_where_they_are():
    survey = _pond(1.0, -1.0)
    nav = survey.station_water
    check = WaterCheck(survey, nav)
    rng = np.random.default_rng(3)
    proved = 0
    for _ in range(3000):
        centre = rng.uniform([0.0, 0.0], [40.0, 30.0])
        reach = float(rng.uniform(0.0, 8.0))
        if check.around(centre, reach):
            proved += 1
            a = rng.uniform(0, 2 * math.pi, 200)
            rim = centre + reach * np.column_stack([np.cos(a), np.sin(a)]) * np.sqrt(rng.uniform(0, 1, 200))[:, None]
            corners = centre + reach * np.array([[1, 0], [-1, 0], [0, 1], [0, -1]])  # its extremes along the axes
            assert survey.over_water(np.vstack([rim, corners, centre[None, :]]), nav).all()
    assert proved > 200
    # without the rocks, (10.2, 21.8) is 6.2 from the land north of it (y 28) and further from all else:
    # the points 5.5 round it are proved on water; 1 from the island, those 2 round it are not
    check = WaterCheck(survey := _pond(1.0, -1.0, rocks=False), survey.station_water)
    assert check.around(np.array([10.2, 21.8]), 5.5)
    assert not check.around(np.array([17.0, 16.0]), 2.0)


def test_probe_points_are_the_sample_poses_they_stand_for():
    """probe_points finds, for many paths at once, the poses sample puts PROBES eighths of the way
    along each path (to far within the margin surely_off keeps), the empty path included."""
    rng = np.random.default_rng(5)
    paths = [all_paths((1.0, 2.0, 0.3), (1.0, 2.0, 0.3), 3.0)[0]]
    for _ in range(300):
        a, b = rng.uniform([-50, -50, -7], [150, 120, 7], (2, 3))
        paths += all_paths(tuple(a), tuple(b), float(rng.choice([0.5, 3.0, 30.0])))
    for step in (0.75, 7.5):
        pts, owner = probe_points(paths, step)
        for j, path in enumerate(paths):
            sampled = path.sample(step)
            n = len(sampled) - 1
            at = [round(n * f / 8) for f in PROBES]
            assert np.abs(pts[owner == j] - sampled[at, :2]).max() < 1e-9


def test_points_surely_off_water_are_off_water_after_any_small_move():
    for dx, dy in ((1.0, -1.0), (2.0, -0.5)):
        survey = _pond(dx, dy)
        nav = survey.station_water
        check = WaterCheck(survey, nav)
        rng = np.random.default_rng(11)
        xmin, ymin, xmax, ymax = survey.bathy.bounds()
        pts = rng.uniform([xmin - 3, ymin - 3], [xmax + 3, ymax + 3], (20000, 2))
        size = np.array([abs(dx), abs(dy)])
        pts[::3] = np.round(pts[::3] / size) * size + rng.choice([-1, 0, 1], (len(pts[::3]), 2)) * 1e-7 * size
        off = check.surely_off(pts)
        assert not (off & survey.over_water(pts, nav)).any()  # never a point on water
        for _ in range(4):  # nor one moved by a little less than SPARE cells
            moved = pts + rng.uniform(-1, 1, pts.shape) * 0.99 * SPARE * size
            assert not (off & survey.over_water(moved, nav)).any()
        loose = np.ones(len(pts), dtype=bool)
        loose[::3] = False  # not put within SPARE of a cell edge: nearly all of those off water are found
        assert off[loose].sum() > 0.99 * (~survey.over_water(pts[loose], nav)).sum()
