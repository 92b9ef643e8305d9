"""Navigation depth, reachable basins, the cell-centre bound and water-distance ordering,
against hand-computed answers."""

import math

import numpy as np
import pytest

from lakecover_common.errors import LakecoverError
from lakecover_planner.core.bathymetry import Bathymetry
from lakecover_planner.core.coverage import centre_bound, most_centres, n_star, report
from lakecover_planner.core.planner import order_on_water, resolve_options
from lakecover_planner.core.reservoir import RESERVOIR_ISOLATED_POND, RESERVOIR_ORIGIN, reservoir
from lakecover_planner.core.survey import make_survey
from lakecover_planner.core.waterdist import water_distances


def grid(depth, step=1.0):
    depth = np.asarray(depth, dtype=float)
    d = np.where(depth > 0, depth, np.nan)
    return Bathymetry(d, step / 2, step * (d.shape[0] - 0.5), step, -step, None, 'test')


def sill_lake():
    """Two 6 m basins (cols 0–24 and 27–39, rows 1–29) split by a 1 m sill at cols 25–26."""
    depth = np.full((30, 40), 6.0)
    depth[:, 25:27] = 1.0
    depth[0, :] = 0.0
    return grid(depth)


def test_nav_depth_defaults_to_draft_plus_margin_and_decides_where_the_boat_goes():
    s = make_survey(sill_lake(), half_angle_deg=30, draft=0.3, min_depth=2)
    assert s.nav_depth == pytest.approx(0.8)
    assert s.navigable.sum() == 29 * 40 and s.station_water.sum() == 29 * 40
    assert s.surveyed.sum() == 29 * 38 and s.unreachable_area == 0  # the sill: navigable, not surveyed


def test_a_basin_behind_water_shallower_than_nav_depth_is_unreachable():
    s = make_survey(sill_lake(), half_angle_deg=30, min_depth=2, nav_depth=2)
    assert s.station_water.sum() == 29 * 25  # the larger basin, no start given
    assert s.surveyed.sum() == 29 * 25 and s.unreachable_surveyed.sum() == 29 * 13
    east = make_survey(sill_lake(), half_angle_deg=30, min_depth=2, nav_depth=2, start=(30.5, 10.5))
    assert east.surveyed.sum() == 29 * 13 and east.unreachable_surveyed.sum() == 29 * 25


def test_shallow_cells_count_when_a_reachable_station_can_see_them():
    # min depth 0.5 < nav depth 2: the 1 m sill must be seen, but a station may not sit on it.
    # At θ = 60° the sill's footprint radius is tan 60° = 1.73 cells: its west column (1 cell
    # from the west basin) can be seen, its east column (2 cells) cannot.
    s = make_survey(sill_lake(), half_angle_deg=60, min_depth=0.5, nav_depth=2)
    assert s.surveyed[1:, 25].all() and not s.surveyed[:, 26].any()
    assert s.unreachable_surveyed.sum() == 29 * 13 + 29


def test_a_dock_in_shallows_joins_the_basin_beside_it():
    s = make_survey(sill_lake(), half_angle_deg=30, min_depth=2, nav_depth=2, start=(26.5, 10.5))
    assert s.station_water[10, 27] and not s.station_water[10, 24]


@pytest.mark.parametrize(
    ('kwargs', 'message'),
    [
        ({'start': (5.5, 29.5)}, 'on land'),
        ({'start': (-3.0, 10.0)}, 'off the grid'),
        ({'nav_depth': 7.0}, 'nothing to survey is reachable'),
        ({'nav_depth': 0.1, 'draft': 0.5}, 'nav depth must be'),
    ],
)
def test_no_reachable_water_is_an_error(kwargs, message):
    with pytest.raises(LakecoverError, match=message):
        make_survey(sill_lake(), half_angle_deg=30, min_depth=2, **kwargs)


def test_centre_bound_on_cells_coarser_than_the_footprint():
    # r = 2·tan 8.53° = 0.3 cells, raised to what the grid resolves, √½ cell: a disc that small
    # holds at most the 4 centres round one cell corner, so 10 × 10 cells need 25 stations, and a
    # station on every other corner is optimal; N* = (2π/√27)·100/(π·½) = 77.0 says it is better
    # than the thinnest covering.
    depth = np.full((12, 12), 2.0)
    depth[0, :] = depth[-1, :] = depth[:, 0] = depth[:, -1] = 0.0
    s = make_survey(grid(depth), half_angle_deg=math.degrees(math.atan(0.15)), nav_depth=0.0)
    assert s.r_min == pytest.approx(math.sqrt(0.5)) and s.raised_cells == 100
    assert n_star(s) == pytest.approx(2 * math.pi / math.sqrt(27) * 100 / (math.pi * 0.5))
    assert centre_bound(s) == 25
    corners = np.array([[x, y] for x in range(2, 11, 2) for y in range(2, 11, 2)], dtype=float)
    rep = report(s, corners)
    assert rep.coverage == 1.0 and rep.stations == 25
    assert rep.stations_per_n_star < 1  # N* would say the plan beats the thinnest covering
    assert rep.bound_kind == 'cell_centres' and rep.stations_per_bound == 1.0  # the plan is optimal


@pytest.mark.parametrize(
    ('rho', 'most'),
    [(0.3, 1), (0.5, 2), (0.6, 2), (0.72, 4), (1.0, 5), (1.2, 6), (1.45, 9)],
)
def test_most_centres_in_a_disc(rho, most):
    # unit lattice: radius 0.5 holds 2 points (an edge), √½ holds 4 (a square), 1 holds 5
    # (a plus), √(1.25) holds 6 (a 2 × 3 block), √2 holds 9 (3 × 3); δ = √2/64 = 0.022 is added.
    assert most_centres(np.array([rho]), 1.0, 1.0)[0] == most


def test_water_distances_go_round_an_island():
    # a 20 × 20 lake with a wall of land at col 10 from row 0 to row 14: from (5.5, 15.5) to
    # (15.5, 15.5) (row 4) the boat goes round the wall's end below row 14.
    depth = np.full((20, 20), 5.0)
    depth[:15, 10] = 0.0
    s = make_survey(grid(depth), half_angle_deg=30)
    pts = np.array([[5.5, 15.5], [15.5, 15.5], [5.5, 2.5]])
    d = water_distances(s, pts)
    assert d[0, 2] == pytest.approx(13.0)  # open water: the straight line
    # round the wall's end without cutting its corner: (row 4, col 5) → (row 15, col 9) is
    # 11 + 4(√2 − 1), two steps along row 15, and the same up to (row 4, col 15)
    assert d[0, 1] == pytest.approx(2 * (11 + 4 * (math.sqrt(2) - 1)) + 2, rel=1e-6)
    assert d[0, 1] > 2 * math.hypot(4.5, 10.5) + 1  # the taut way round is no shorter than this
    assert np.allclose(d, d.T)


def test_reservoir_has_an_unreachable_pond_and_orders_on_water():
    s = make_survey(reservoir(30.0), half_angle_deg=30, min_depth=15)
    px, py = RESERVOIR_ISOLATED_POND
    ox, oy = RESERVOIR_ORIGIN
    r, c = s.bathy.cell_of(np.array([ox + px]), np.array([oy + py]))
    assert s.unreachable_surveyed[r[0], c[0]] and not s.station_water[r[0], c[0]]
    # two stations either side of the big island: the straight line crosses it
    a, b = np.array([[ox + 1900.0, oy + 850.0], [ox + 1900.0, oy + 1350.0]])
    opts = resolve_options({'sample': 'lake'})
    stations = np.array([a, b, [ox + 1500.0, oy + 1100.0]])
    _, route, _ = order_on_water(s, stations, None, opts, lambda _t: None)
    assert route.length > 500.0


def test_centre_bound_follows_the_local_footprint_size():
    # 10 × 10 shallow cells (r = 0.3, raised to √½) and 10 × 10 deep ones (r = 3), 4 cells of land
    # apart, joined by a shallow channel along row 11. A station seeing a shallow cell more than
    # √½ + 3 + 1 cells from the deep block sees no deep cell, so at most the 4 centres round a
    # corner; with the largest radius anywhere (3) every one of these cells would count only 1/29
    # (a disc of radius 3 holds up to 29 centres).
    tan = 0.15
    depth = np.zeros((13, 26))
    depth[1:11, 1:11] = 2.0  # r = 0.3
    depth[1:11, 15:25] = 20.0  # r = 3
    depth[11, 1:25] = 2.0  # the channel that makes one basin
    s = make_survey(grid(depth), half_angle_deg=math.degrees(math.atan(tan)), nav_depth=0.0)
    assert s.surveyed.sum() == 224 and s.r_max == pytest.approx(3.0)
    far_shallow = 10 * 5  # columns 1–5: at least 10 cells from the deep block (column 15)
    assert centre_bound(s) >= far_shallow / 4
    assert centre_bound(s) <= 224  # a station on every centre sees them all


def test_coverage_margin_sees_the_bed_near_every_centre():
    # 4 m deep, θ = 45°: footprints of 4 cells; a margin of 0.4 cells plans with 3.6.
    from scipy.spatial import cKDTree

    from lakecover_planner.core.stations.uniform import plan_uniform

    depth = np.full((32, 32), 4.0)
    depth[0, :] = 0.0
    plain = make_survey(grid(depth), half_angle_deg=45, nav_depth=0.0)
    strict = make_survey(grid(depth), half_angle_deg=45, nav_depth=0.0, margin_cells=0.4)
    assert strict.r_min == pytest.approx(3.6) and n_star(strict) == pytest.approx(n_star(plain))
    stations = plan_uniform(strict)
    rep = report(strict, stations)
    assert rep.coverage == 1.0 and 'within 0.4 cells of every centre' in rep.criterion
    # every point within 0.4 cells of a surveyed centre lies within 4 cells of a station
    rows, cols = np.nonzero(strict.surveyed)
    centres = strict.bathy.centres(rows, cols)
    angles = np.linspace(0, 2 * np.pi, 16, endpoint=False)
    ring = np.column_stack([np.cos(angles), np.sin(angles)]) * 0.4
    near = (centres[:, None, :] + ring[None, :, :]).reshape(-1, 2)
    d, _ = cKDTree(stations).query(near)
    assert d.max() <= 4.0 + 1e-9
    with pytest.raises(LakecoverError, match='coverage margin'):
        make_survey(grid(depth), half_angle_deg=45, margin_cells=0.8)


def test_snapping_goes_to_the_nearest_reachable_centre():
    # the snapping tree holds only the edge of the reachable water; check against every centre
    s = make_survey(reservoir(60.0), half_angle_deg=30, min_depth=15)
    rng = np.random.default_rng(7)
    xmin, ymin, xmax, ymax = s.bathy.bounds()
    pts = np.column_stack([rng.uniform(xmin - 100, xmax + 100, 400), rng.uniform(ymin - 100, ymax + 100, 400)])
    snapped = s.snap_to_navigable(pts)
    centres = s.bathy.centres(*np.nonzero(s.station_water))
    best = np.min(np.hypot(pts[:, None, 0] - centres[None, :, 0], pts[:, None, 1] - centres[None, :, 1]), axis=1)
    off = ~s.over_water(pts)
    assert off.sum() > 100 and np.allclose(np.hypot(*(snapped - pts).T)[off], best[off])
    assert np.array_equal(snapped[~off], pts[~off])
