"""Survey lines (core/lines): Dubins lengths, adaptive spacing, decomposition, the sweep
evaluator and the whole lines plan against answers worked out by hand."""

import itertools
import math

import numpy as np
import pytest

from lakecover_planner.core.bathymetry import Bathymetry, load_bathymetry
from lakecover_planner.core.lines import polyline
from lakecover_planner.core.lines.decomposition import decompose, raster
from lakecover_planner.core.lines.detour import detours
from lakecover_planner.core.lines.dubins import all_paths, shortest_path
from lakecover_planner.core.lines.nudge import nudge
from lakecover_planner.core.lines.order import order_lines
from lakecover_planner.core.lines.pattern import plan_lines, plan_region
from lakecover_planner.core.lines.plan import repair_spots
from lakecover_planner.core.lines.spacing import line_offsets
from lakecover_planner.core.lines.sweep import holidays, l_star, sweep_report, swept
from lakecover_planner.core.lines.tour import LINE, TURN, Drive, Driver, drive_lines, free_to_turn
from lakecover_planner.core.passage import leg_is_clear
from lakecover_planner.core.planner import make_plan
from lakecover_planner.core.survey import make_survey

RHO = 2.0


@pytest.mark.parametrize(
    ('goal', 'length', 'words'),
    [
        ((7.0, 0.0, 0.0), 7.0, None),  # straight ahead
        ((RHO, RHO, math.pi / 2), math.pi * RHO / 2, None),  # a quarter circle to the left
        ((RHO, RHO + 3.0, math.pi / 2), math.pi * RHO / 2 + 3.0, None),  # quarter circle, then 3 straight
        ((0.0, 2 * RHO, math.pi), math.pi * RHO, None),  # half circle onto the neighbouring line
        ((0.0, 4 * RHO, 0.0), 2 * math.pi * RHO, None),  # S-bend: two half circles
        ((0.0, 0.0, math.pi), 7 * math.pi * RHO / 3, {'RLR', 'LRL'}),  # turn back on the spot: 7π/3, three arcs
        ((0.0, -10.0, math.pi), math.pi * RHO + 10.0 - 2 * RHO, {'RSR'}),  # half circle right, 6 m back
    ],
)
def test_dubins_lengths_between_known_poses(goal, length, words):
    path = shortest_path((0.0, 0.0, 0.0), goal, RHO)
    assert path.length == pytest.approx(length, rel=1e-9)
    if words is not None:
        assert path.word in words
    end = path.poses_at(np.array([path.length]))[0]
    assert end[:2] == pytest.approx(goal[:2], abs=1e-9)
    assert math.cos(end[2] - goal[2]) == pytest.approx(1.0)


def test_dubins_reaches_random_poses_and_never_bends_tighter_than_its_radius():
    rng = np.random.default_rng(7)
    for _ in range(300):
        q0, q1 = tuple(rng.uniform(-10, 10, 3)), tuple(rng.uniform(-10, 10, 3))
        path = shortest_path(q0, q1, RHO)
        poses = path.sample(0.05)
        assert poses[-1, :2] == pytest.approx(q1[:2], abs=1e-9)
        assert math.cos(poses[-1, 2] - q1[2]) == pytest.approx(1.0)
        assert np.all(polyline.bend_radii(poses[:, :2]) >= RHO * (1 - 1e-6))
        # no shorter than the straight line, no longer than turning on the spot and driving
        assert math.dist(q0[:2], q1[:2]) - 1e-9 <= path.length <= math.dist(q0[:2], q1[:2]) + 4 * math.pi * RHO


def test_spacing_on_a_linear_slope_follows_the_hand_worked_sequence():
    # ρ(v) = 2 + 0.1·v: line 0 at 0 + ρ(0) = 2; it sees up to e with e − 2 = 2 + 0.1e, e = 4/0.9;
    # the next line sits at e + ρ(e) = 1.1e + 2 = 6.8889, then (v + 2)·1.1/0.9 + 2 = 12.8642, 20.1674, ...
    v = np.arange(0.0, 60.0, 0.25)
    got = line_offsets(v, 2.0 + 0.1 * v)
    assert got[:4] == pytest.approx([2.0, 6.888889, 12.864198, 20.167353], abs=1e-6)
    hand = [2.0]
    while (hand[-1] + 2.0) / 0.9 < v[-1]:  # the last line's swath reaches the far edge
        hand.append((hand[-1] + 2.0) * 1.1 / 0.9 + 2.0)
    assert got == pytest.approx([*hand[:-1], min(hand[-1], v[-1])], abs=1e-9)


def _pond(depth: np.ndarray, cell: float = 1.0) -> Bathymetry:
    """Depths with row 0 at the top (north), land as NaN, cell centres from (cell/2, ...)."""
    rows = depth.shape[0]
    return Bathymetry(depth, cell / 2, cell * (rows - 0.5), cell, -cell, None, 'pond')


def test_constant_depth_gives_parallel_lines_spaced_2r_times_one_minus_overlap():
    depth = np.full((102, 202), 10.0)
    depth[[0, -1], :] = np.nan
    depth[:, [0, -1]] = np.nan
    survey = make_survey(_pond(depth), half_angle_deg=30.0)
    r = 10.0 * math.tan(math.radians(30.0))
    cells = plan_lines(survey, overlap=0.1, turn_radius=3.0)
    lines = [ln for c in cells for ln in c.lines]
    assert len(cells) == 1 and len({ln.phi for ln in lines}) == 1  # one direction: parallel lines
    offsets = np.array([ln.offset for ln in lines])
    assert np.diff(offsets)[:-1] == pytest.approx(2 * r * 0.9, rel=1e-12)  # the last one stops at the edge
    assert np.diff(offsets)[-1] <= 2 * r * 0.9
    (along_x,) = plan_region(survey, 0.0, 0.1, 3.0)[0]
    assert along_x.lines[0].offset == pytest.approx(1.5 + 0.9 * r)  # bottom row centre (y = 1.5) plus ρ
    assert np.diff([ln.offset for ln in along_x.lines])[:-1] == pytest.approx(2 * r * 0.9, rel=1e-12)
    seen = np.logical_or.reduce([swept(survey, ln.polyline()) for ln in along_x.lines])
    assert sweep_report(survey, seen).coverage == 1.0  # the lines alone, without their turns, see every cell


def test_slope_along_y_gives_the_hand_worked_offsets():
    rows = 122
    y = 1.0 * (rows - 0.5) - np.arange(rows)  # cell-centre y of every row (top row first)
    depth = np.repeat((2.0 + 0.25 * y)[:, None], 62, axis=1)
    depth[[0, -1], :] = np.nan
    depth[:, [0, -1]] = np.nan
    survey = make_survey(_pond(depth), half_angle_deg=45.0)  # r = depth
    (cell,) = plan_region(survey, 0.0, overlap=0.0, turn_radius=1.0)[0]  # lines along the depth contours
    a, b = 2.0, 0.25  # ρ(v) = a + b·v with v = y
    hand = [1.5 + (a + b * 1.5)]  # bottom row centre y = 1.5, seen from the first line
    while (hand[-1] + a) / (1 - b) < 120.5:
        hand.append((hand[-1] + a) * (1 + b) / (1 - b) + a)
    hand[-1] = min(hand[-1], 120.5)
    assert [ln.offset for ln in cell.lines] == pytest.approx(hand, abs=1e-9)


def test_an_island_splits_the_area_and_no_line_or_turn_crosses_land_or_shallows(tmp_path):
    depth = np.full((90, 120), 6.0)
    depth[[0, -1], :] = 0.0
    depth[:, [0, -1]] = 0.0
    depth[35:55, 50:70] = 0.0  # an island in the middle
    depth[10:16, 15:25] = 1.0  # a shoal shallower than the navigation depth
    np.save(tmp_path / 'pond.npy', depth)
    plan = make_plan(
        {
            'bathymetry': str(tmp_path / 'pond.npy'),
            'half_angle_deg': 30.0,
            'min_depth': 2.0,
            'nav_depth': 2.0,
            'mode': 'lines',
            'turn_radius': 3.0,
            'start_x': 3.0,
            'start_y': 3.0,
        }
    )
    survey = plan.survey
    # along x the island splits the water into a part below it, one on each side and one above
    assert len(decompose(raster(survey, 0.0).surveyed)) >= 4
    assert plan.coverage.coverage == 1.0 and plan.coverage.unseen_cells == 0
    assert plan.path[0] == pytest.approx([3.0, 3.0])
    for a, b in itertools.pairwise(plan.path):
        assert leg_is_clear(survey, survey.station_water, a, b)  # never over the island, the shoal or the shore
    rows, cols = survey.bathy.cell_of(plan.path[:, 0], plan.path[:, 1])
    assert np.all(survey.bathy.depth[rows, cols] >= 2.0)
    rep = plan.report()
    assert rep['path_length'] == pytest.approx(polyline.length(plan.path))
    assert rep['survey_time_s'] == pytest.approx(rep['path_length'] / 1.5)
    # every bend of the path is at least the turning radius: no sharp corner anywhere
    assert rep['min_turn_radius'] >= 3.0 * (1 - 1e-6) and rep['sharp_corners'] == 0
    assert rep['unreachable_at_turn_radius_cells'] == 0
    # the lines reported are the ones driven: the ends of each, and every vertex of one bent by a
    # nudge, are samples of the path (whose waypoints include every line end)
    from scipy.spatial import cKDTree

    on_path = cKDTree(plan.path)
    for poly in plan.lines:
        assert on_path.query(poly if len(poly) > 2 else poly[[0, -1]])[0].max() < 1e-9
    assert on_path.query(np.array([p[-1] for p in plan.lines]))[1].tolist() == sorted(
        on_path.query(np.array([p[-1] for p in plan.lines]))[1].tolist()
    )
    assert np.all(plan.waypoint[on_path.query(np.array([p[-1] for p in plan.lines]))[1]])


def test_sweep_evaluator_agrees_with_a_hand_computed_sweep():
    depth = np.full((11, 11), 1.5)
    bathy = Bathymetry(depth, 0.0, 10.0, 1.0, -1.0, None, 'flat')  # centres at integer x, y in 0..10
    survey = make_survey(bathy, half_angle_deg=45.0)  # r = 1.5 everywhere
    seen = swept(survey, np.array([[2.5, 5.0], [7.5, 5.0]]))
    # y = 5: distance to the segment is the distance past its ends, ≤ 1.5 for x = 1 … 9 (x = 1 on the rim);
    # y = 4, 6: (2.5 − x)² + 1 ≤ 2.25 needs x ≥ 1.38, and x ≤ 8.62, so x = 2 … 8; no other row is within 1.5
    hand = np.zeros_like(seen)
    rows = {5: range(1, 10), 4: range(2, 9), 6: range(2, 9)}
    for yy, xs in rows.items():
        for xx in xs:
            hand[10 - yy, xx] = True
    assert np.array_equal(seen, hand)
    rep = sweep_report(survey, seen)
    assert rep.unseen_cells == 121 - 23 and rep.coverage == pytest.approx(23 / 121)
    assert rep.l_star == pytest.approx(121 / 3.0) == l_star(survey)


def test_holiday_check_flags_the_gap_between_two_lines_too_far_apart():
    depth = np.full((11, 11), 1.5)
    survey = make_survey(Bathymetry(depth, 0.0, 10.0, 1.0, -1.0, None, 'flat'), half_angle_deg=45.0)
    # lines along y = 2 and y = 8 see rows within 1.5 of them: y = 1…3 and 7…9; rows 4, 5, 6 are a gap
    path = np.array([[0.0, 2.0], [10.0, 2.0], [10.0, 8.0], [0.0, 8.0]])
    gaps = holidays(survey, swept(survey, np.array([path[0], path[1]])) | swept(survey, path[2:]))
    assert [h.cells for h in gaps] == [33, 11, 11]  # y = 4…6 between the lines, y = 0 and y = 10 outside them
    assert gaps[0].y == pytest.approx(5.0)


def test_lines_mode_writes_every_output(tmp_path, capsys):
    from lakecover_common.bag import read_bag
    from lakecover_planner.cli import main
    from lakecover_planner.core.bathymetry import write_depth_geotiff

    d = np.full((40, 60), 4.0)
    d[:, :3] = 1.0
    d[0, :] = 0.0
    tif = tmp_path / 'pond.tif'
    write_depth_geotiff(tif, d, 'EPSG:32617', (481500.0, 3767680.0), 2.0, nodata=-1.0)
    out = tmp_path / 'plan'
    argv = [
        tif,
        '--mode',
        'lines',
        '--half-angle-deg',
        30,
        '--min-depth',
        2,
        '--turn-radius',
        4,
        '--start',
        481510,
        3767610,
    ]
    code = main([str(a) for a in [*argv, '--out', out, '--quiet']])
    stdout = capsys.readouterr().out
    assert code == 0 and 'coverage 100.00 %' in stdout
    import json

    doc = json.loads((out / 'plan.json').read_text())
    rep = doc['report']
    assert rep['mode'] == 'lines' and rep['coverage'] == 1.0 and rep['unseen_cells'] == 0
    assert len(doc['path']) == len(doc['path_lonlat']) and doc['path'][0] == pytest.approx(doc['start'])
    assert rep['survey_time_s'] == pytest.approx(rep['path_length'] / 1.5)
    assert rep['path_length'] == pytest.approx(polyline.length(np.asarray(doc['path'])))
    steps = np.hypot(*np.diff(np.asarray(doc['path']), axis=0).T)
    assert steps.max() <= rep['path_spacing'] + 1e-5  # sampled at the set spacing (plan.json rounds to 1e-6)
    survey = make_survey(load_bathymetry(tif), half_angle_deg=30.0, min_depth=2.0)
    for a, b in itertools.pairwise(np.asarray(doc['path'])):
        assert leg_is_clear(survey, survey.navigable, a, b)  # off the shelf shallower than 2 m and the shore
    gj = json.loads((out / 'plan.geojson').read_text())
    kinds = [f['properties']['kind'] for f in gj['features']]
    assert kinds.count('line') == kinds.count('swath') == rep['lines'] > 0 and kinds.count('path') == 1
    ring = next(f for f in gj['features'] if f['properties']['kind'] == 'swath')['geometry']['coordinates'][0]
    assert ring[0] == ring[-1] and -82 < ring[0][0] < -81 and 34 < ring[0][1] < 34.1
    mission = (out / 'mission.waypoints').read_text().splitlines()
    assert mission[0] == 'QGC WPL 110' and len(mission) == 2 + sum(doc_wp > 0 for doc_wp in doc['waypoints'])
    msgs = {m.topic: m.msg for m in read_bag(out / 'plan_bag')}
    assert len(msgs['/lakecover/path'].poses) == len(doc['path'])
    assert msgs['/diagnostics'].status[0].message.startswith(f'{rep["lines"]} survey lines')
    assert (out / 'plan.png').stat().st_size > 10_000


def test_dubins_words_the_other_way_round_reach_the_pose_too():
    # onto the neighbouring line 2ρ up: the half circle left (LSL, πρ) is shortest; turning right
    # instead takes 3/4 of a circle, the 4ρ between the right-hand circles, and 3/4 again: 3πρ + 4ρ
    paths = all_paths((0.0, 0.0, 0.0), (0.0, 2 * RHO, math.pi), RHO)
    assert paths[0].length == pytest.approx(math.pi * RHO)
    assert [p.length for p in paths] == sorted(p.length for p in paths)
    rsr = next(p for p in paths if p.word == 'RSR')
    assert rsr.length == pytest.approx(3 * math.pi * RHO + 4 * RHO)
    for p in paths:
        end = p.poses_at(np.array([p.length]))[0]
        assert end[:2] == pytest.approx([0.0, 2 * RHO], abs=1e-9) and math.cos(end[2] - math.pi) == pytest.approx(1.0)


def test_constant_depth_rectangle_is_n_lines_and_n_minus_1_half_circles():
    # r = 5 (45°, 5 m deep), overlap 0.1: lines 9 m = 2ρ apart for ρ = 4.5, so each turn is a half circle
    depth = np.full((80, 100), 5.0)
    inner = np.zeros(depth.shape, dtype=bool)
    inner[23:60, 20:80] = True  # surveyed: x 20..80, y 20..57 (cell centres 20.5..79.5, 20.5..56.5); water all round
    survey = make_survey(Bathymetry(depth, 0.5, 79.5, 1.0, -1.0, None, 'pond'), half_angle_deg=45.0, boundary=inner)
    rho, step = 4.5, 1.125
    (cell,) = plan_region(survey, 0.0, 0.1, rho)[0]
    # first line ρ above the bottom row centre, then every 2ρ; the fourth sees the top row (56.5 = 52 + 4.5)
    assert [ln.offset for ln in cell.lines] == pytest.approx([25.0, 34.0, 43.0, 52.0])
    assert all(ln.length == pytest.approx(59.0) for ln in cell.lines)  # centre to centre, 20.5 → 79.5
    drv = drive_lines(survey, [cell], None, rho, step)
    # a half circle sampled every ≤ step: 13 chords of π/13 each, 2ρ·sin(π/26) long
    half = 13 * 2 * rho * math.sin(math.pi / 26)
    parts = drv.drive.parts
    assert parts['line'] == pytest.approx(4 * 59.0) and parts['turn'] == pytest.approx(3 * half)
    assert drv.drive.length() == pytest.approx(4 * 59.0 + 3 * half) == sum(parts.values())
    assert drv.drive.turning_length == pytest.approx(3 * math.pi * rho)  # on the arcs themselves
    assert polyline.bend_radii(drv.drive.arrays()[0]).min() == pytest.approx(rho)  # the half circles
    assert sweep_report(survey, swept(survey, drv.drive.arrays()[0])).coverage == 1.0


def test_a_drive_given_an_order_drives_the_lines_in_it():
    # the rectangle above, top line first, westward: the given order is driven as it is (a second
    # drive that passes repair points over its turns numbers them in the first drive's order), the
    # same four lines and three half circles long, starting at the top line's east end
    depth = np.full((80, 100), 5.0)
    inner = np.zeros(depth.shape, dtype=bool)
    inner[23:60, 20:80] = True
    survey = make_survey(Bathymetry(depth, 0.5, 79.5, 1.0, -1.0, None, 'pond'), half_angle_deg=45.0, boundary=inner)
    rho, step = 4.5, 1.125
    (cell,) = plan_region(survey, 0.0, 0.1, rho)[0]
    order = [(3, False), (2, True), (1, False), (0, True)]
    drv = drive_lines(survey, [cell], None, rho, step, order=order)
    assert drv.order == order
    half = 13 * 2 * rho * math.sin(math.pi / 26)
    assert drv.drive.length() == pytest.approx(4 * 59.0 + 3 * half)
    xy = drv.drive.arrays()[0]
    assert xy[0] == pytest.approx([79.5, 52.0]) and xy[-1] == pytest.approx([79.5, 25.0])
    assert drive_lines(survey, [cell], None, rho, step, order=drv.order).drive.length() == drv.drive.length()


def test_the_tour_skips_lines_where_turning_onto_the_next_would_take_a_loop():
    # 8 lines 2.5 apart, ρ = 5: onto the neighbour takes a bulb (33.6); four lines on is 2ρ away, a half
    # circle πρ; five back is 12.5 away, πρ + 2.5. The skip order 3 7 2 6 1 5 0 4 costs 4·πρ + 3·(πρ + 2.5)
    rho, d, n, length = 5.0, 2.5, 8, 50.0
    ends = np.array([[[0.0, k * d], [length, k * d]] for k in range(n)])
    outward = np.array([[[-1.0, 0.0], [1.0, 0.0]]] * n)

    def turns(order):
        total = 0.0
        for (i, fi), (j, fj) in itertools.pairwise(order):
            a, ya = (ends[i][1], 0.0) if fi else (ends[i][0], math.pi)
            b, yb = (ends[j][0], 0.0) if fj else (ends[j][1], math.pi)
            total += shortest_path((a[0], a[1], ya), (b[0], b[1], yb), rho).length
        return total

    bulb = shortest_path((length, 0.0, 0.0), (length, d, math.pi), rho).length
    boustrophedon = [(k, k % 2 == 0) for k in range(n)]
    assert turns(boustrophedon) == pytest.approx(7 * bulb) and bulb > 2 * math.pi * rho
    skip = 7 * math.pi * rho + 3 * (5 * d - 2 * rho)
    assert turns([(3, True), (7, False), (2, True), (6, False), (1, True), (5, False), (0, True), (4, False)]) == (
        pytest.approx(skip)
    )
    got = order_lines(ends, outward, None, rho)
    assert sorted(i for i, _ in got) == list(range(n))
    assert turns(got) <= skip * (1 + 1e-9) < 0.5 * turns(boustrophedon)


def test_a_nudge_bends_the_line_toward_a_cell_just_beyond_its_swath():
    # r = 2 everywhere; a line along y = 10 sees the band y 10.5..11.5 above it, but not the cell at
    # (30.5, 12.5), 2.5 away: the nudge lifts the line there by the 0.5 it misses plus 0.1 cell
    depth = np.full((20, 60), 2.0)
    want = np.zeros(depth.shape, dtype=bool)
    want[8:10, 2:58] = True  # rows 8, 9: y = 11.5, 10.5
    want[7, 30] = True  # (30.5, 12.5)
    survey = make_survey(Bathymetry(depth, 0.5, 19.5, 1.0, -1.0, None, 'flat'), half_angle_deg=45.0, boundary=want)
    xy = np.column_stack([np.arange(2.0, 58.01, 0.5), np.full(113, 10.0)])
    kind = np.full(len(xy), LINE, dtype=np.int8)
    assert not swept(survey, xy)[7, 30] and swept(survey, xy)[8:10, 2:58].all()
    bent, bumps, seen = nudge(survey, survey.station_water, xy, kind, 2.0, 0.5)
    assert bumps == 1 and swept(survey, bent.xy)[want].all() and np.array_equal(seen, swept(survey, bent.xy))
    lift = bent.xy[:, 1] - 10.0
    assert lift.max() == pytest.approx(0.6) and bent.xy[np.argmax(lift), 0] == pytest.approx(30.5)
    w = math.pi * math.sqrt(1.0 * 2.0 / (2 * 0.5))  # half width π·√(max(miss, 1 cell)·ρ / (2·½)) = π√2
    far = np.abs(bent.xy[:, 0] - 30.5) >= w
    assert np.abs(lift[far]).max() < 1e-12 and np.abs(lift[np.abs(bent.xy[:, 0] - 30.5) < w - 0.5]).min() > 0
    # samples are added only inside the bump (where it would stretch a chord beyond the 0.5 spacing)
    assert np.all(bent.source[far & (np.abs(bent.xy[:, 0] - 30.5) > w + 0.5)] >= 0)
    assert np.array_equal(
        bent.xy[bent.source >= 0][far[bent.source >= 0]], xy[bent.source[bent.source >= 0]][far[bent.source >= 0]]
    )
    assert polyline.bend_radii(bent.xy).min() >= 2.0 and np.hypot(*np.diff(bent.xy, axis=0).T).max() <= 0.5


def test_a_detour_is_spliced_toward_a_cell_beyond_the_swath_where_it_costs_least():
    # r = 2 everywhere, ρ = 2; a path along y = 10 sampled every 0.5 sees rows y 10.5, 11.5 but not
    # the cell at (30.5, 12.5). The detour aims at P = the cell moved 0.95 r toward the path, (30.5, 10.6),
    # heading along the path; the longest window tried (6ρ = 12 either side, x 18.5 .. 42.5) costs least.
    # Each half is LSR from (0, 0, 0) to (12, 0.6, 0): circle centres (0, 2) and (12, -1.4), D = √155.56,
    # straight √(D² − 4²) = √139.56, both arcs turn by θ = atan2(−3.4, 12) + asin(4 / D).
    depth = np.full((20, 60), 2.0)
    want = np.zeros(depth.shape, dtype=bool)
    want[8:10, 2:58] = True
    want[7, 30] = True
    survey = make_survey(Bathymetry(depth, 0.5, 19.5, 1.0, -1.0, None, 'flat'), half_angle_deg=45.0, boundary=want)
    xy = np.column_stack([np.arange(2.0, 58.01, 0.5), np.full(113, 10.0)])
    seen = swept(survey, xy)
    assert not seen[7, 30]
    out, source, turning, made, got = detours(survey, survey.station_water, xy, 2.0, 0.5, seen)
    theta = math.atan2(-3.4, 12.0) + math.asin(4.0 / math.sqrt(155.56))
    half = math.sqrt(139.56) + 2 * 2.0 * theta
    assert made == 1 and swept(survey, out)[want].all() and np.array_equal(got, swept(survey, out))
    assert turning == pytest.approx(4 * 2.0 * theta)
    kept = source >= 0
    assert np.array_equal(out[kept], xy[source[kept]])  # the samples kept did not move ...
    assert set(range(113)) - set(source[kept]) == set(range(34, 81))  # ... and only x 19 .. 42 were replaced
    inner = out[~kept]
    assert inner[:, 0].min() > 18.5 and inner[:, 0].max() < 42.5
    assert inner[:, 1].max() == pytest.approx(10.6, abs=1e-9)
    assert polyline.length(out) - polyline.length(xy) == pytest.approx(2 * (half - 12.0), abs=2e-4)
    assert polyline.bend_radii(out).min() >= 2.0 * (1 - 1e-9) and np.hypot(*np.diff(out, axis=0).T).max() <= 0.5


def test_a_detour_that_would_lose_a_cell_the_path_saw_is_not_taken():
    # the same path and cell, but now the row y = 8.5, 1.5 below the path, is wanted too: every detour
    # passes a P at y >= 10.6 (0.95, 0.7, 0.4 or 0 of r below the cell), more than r = 2 from the cell
    # (30.5, 8.5), which nothing else sees: so none is taken
    depth = np.full((20, 60), 2.0)
    want = np.zeros(depth.shape, dtype=bool)
    want[8:12, 2:58] = True  # y 11.5, 10.5, 9.5, 8.5
    want[7, 30] = True
    survey = make_survey(Bathymetry(depth, 0.5, 19.5, 1.0, -1.0, None, 'flat'), half_angle_deg=45.0, boundary=want)
    xy = np.column_stack([np.arange(2.0, 58.01, 0.5), np.full(113, 10.0)])
    seen = swept(survey, xy)
    assert seen[11, 2:58].all() and not seen[7, 30]
    out, source, turning, made, got = detours(survey, survey.station_water, xy, 2.0, 0.5, seen)
    assert made == 0 and turning == 0.0 and np.array_equal(out, xy) and np.array_equal(source, np.arange(113))
    assert np.array_equal(got, seen)


def test_bending_the_drive_drops_a_piece_whose_samples_were_all_replaced():
    drive = Drive(1.0)
    line = np.column_stack([np.arange(0.0, 5.01), np.zeros(6), np.zeros(6)])
    turn = np.column_stack([np.full(3, 5.0), [0.0, 1.0, 2.0], np.full(3, math.pi / 2)])
    back = np.column_stack([np.arange(5.0, -0.01, -1.0), np.full(6, 2.0), np.full(6, math.pi)])
    drive.add(line, LINE, np.array([True, False, False, False, False, True]), 'line')
    drive.lines.append(line[:, :2])
    drive.add(turn, TURN, np.ones(3, dtype=bool))
    drive.add(back, LINE, np.array([True, False, False, False, False, True]), 'line')
    drive.lines.append(back[:, :2])
    xy = drive.arrays()[0]  # 6 + 2 + 5 samples: the turn's piece holds (5, 1), (5, 2)
    source = np.array([0, 1, 2, 3, 4, -1, 8, 9, 10, 11, 12])  # (5, 0) .. (5, 2) replaced by one point
    new = np.vstack([xy[:5], [[4.5, 1.0]], xy[8:]])
    drive.bend(new, source, 'repair', 2)
    assert [len(x) for x in drive.xy] == [5, 6]  # the first line lost its end, the turn is gone
    assert len(drive.lines) == 2 and np.array_equal(drive.arrays()[0], new)
    assert np.array_equal(drive.lines[1], np.vstack([[[4.0, 0.0]], new[5:]]))  # the next line starts at the cut
    assert drive.parts['repair'] == pytest.approx(polyline.length(new) - polyline.length(xy))


def test_a_repair_run_may_aim_anywhere_that_sees_the_same_unseen_cells():
    # r = 2 everywhere; the only unseen cell is (30.5, 10.5), the repair point its centre. Points
    # 0.3, 0.6 and 0.9 of r = 2 away from it in 8 directions all see it, all 25 are on water,
    # and the nearest to a boat at (40.5, 10.5) comes first: (30.5 + 1.8, 10.5)
    depth = np.full((20, 60), 2.0)
    survey = make_survey(Bathymetry(depth, 0.5, 19.5, 1.0, -1.0, None, 'flat'), half_angle_deg=45.0)
    seen = survey.surveyed.copy()
    seen[9, 30] = False
    drv = Driver(survey, 2.0, 0.5)
    drv.drive.add(np.array([[40.5, 10.5, 0.0]]), TURN, np.array([True]), 'transit')
    spots = repair_spots(survey, drv, np.array([30.5, 10.5]), seen)
    assert len(spots) == 25 and spots[0] == pytest.approx([32.3, 10.5])
    assert all(math.dist(q, (30.5, 10.5)) <= 2.0 + 1e-9 for q in spots)
    # a second unseen cell 1 away, (31.5, 10.5), narrows them to those within r of it too: |q − it|² =
    # 4f² − 4f·cos a + 1 < 4 holds for all 8 directions at f = 0.3, for cos a >= -0.65 (5) at 0.6, for
    # cos a >= 0.07 (3) at 0.9: with the repair point itself, 17
    seen[9, 31] = False
    narrowed = repair_spots(survey, drv, np.array([30.5, 10.5]), seen)
    assert len(narrowed) == 17 and all(math.dist(q, (31.5, 10.5)) < 2.0 for q in narrowed)


def test_free_to_turn_needs_a_whole_turning_circle_on_water():
    # water is the grid, x 0..60, y 0..20; ρ = 2. Heading east at (30, 1.5) the left circle (centre
    # (30, 3.5), y 1.5..5.5) is on water; heading north there both circles (centres (28, 1.5) and
    # (32, 1.5)) dip to y = -0.5, off the grid; in open water either is fine
    depth = np.full((20, 60), 2.0)
    survey = make_survey(Bathymetry(depth, 0.5, 19.5, 1.0, -1.0, None, 'flat'), half_angle_deg=45.0)
    drv = Driver(survey, 2.0, 0.5)
    assert free_to_turn(drv, np.array([30.0, 1.5, 0.0]))
    assert not free_to_turn(drv, np.array([30.0, 1.5, math.pi / 2]))
    assert free_to_turn(drv, np.array([30.0, 10.0, math.pi / 2]))


def test_a_free_heading_arrival_at_the_shore_leaves_the_boat_free_to_turn():
    # water x 0..60, y 0..20, ρ = 2; the boat at (30, 10) heads south for (30, 1.5). Straight on
    # (8.5, the shortest) it arrives facing the edge, both turning circles dipping to y = -0.5; the
    # next shortest of the 8 headings, 45° either side of south, keeps the circle on the inland side
    # on water (its centre 1.41 up and 1.41 across: lowest y 0.91), so a free arrival takes one of those
    depth = np.full((20, 60), 2.0)
    survey = make_survey(Bathymetry(depth, 0.5, 19.5, 1.0, -1.0, None, 'flat'), half_angle_deg=45.0)
    drv = Driver(survey, 2.0, 0.5)
    drv.drive.add(np.array([[30.0, 10.0, -math.pi / 2]]), TURN, np.array([True]), 'transit')
    fixed = drv.reach(np.array([30.0, 1.5, -math.pi / 2]), False)
    assert fixed is not None and polyline.length(fixed[0][:, :2]) == pytest.approx(8.5)
    assert not free_to_turn(drv, fixed[0][-1])
    free = drv.reach(np.array([30.0, 1.5, -math.pi / 2]), True)
    assert free is not None and free[0][-1, :2] == pytest.approx([30.0, 1.5])
    assert math.cos(free[0][-1, 2] + math.pi / 2) == pytest.approx(math.cos(math.pi / 4))
    assert free_to_turn(drv, free[0][-1]) and polyline.length(free[0][:, :2]) > 8.5
