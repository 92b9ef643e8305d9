"""Coverage between cell centres (stations/between.py): the judged points, their radii, the
repair of a known corner gap, and the thesis target checked on a 4× finer grid."""

import math

import numpy as np
import pytest
from scipy.spatial import cKDTree

from lakecover_common.errors import LakecoverError
from lakecover_planner.core.bathymetry import Bathymetry
from lakecover_planner.core.coverage import n_star, report
from lakecover_planner.core.samples import thesis_lakebed
from lakecover_planner.core.stations import adaptive, between, discs
from lakecover_planner.core.survey import make_survey


def grid(depth, step=1.0):
    depth = np.asarray(depth, dtype=float)
    d = np.where(depth > 0, depth, np.nan)
    return Bathymetry(d, step / 2, step * (d.shape[0] - 0.5), step, -step, None, 'test')


def test_offsets_are_the_centre_and_a_k_by_k_subgrid():
    assert between.offsets(2).tolist() == [[0, 0], [-0.25, -0.25], [-0.25, 0.25], [0.25, -0.25], [0.25, 0.25]]
    three = between.offsets(3)
    assert len(three) == 9 and three[0].tolist() == [0, 0]  # the centre is a sub-grid point once
    assert sorted({round(v, 9) for v in three[:, 0]}) == [round(-1 / 3, 9), 0.0, round(1 / 3, 9)]
    assert between.holiday_width(4) == pytest.approx(math.sqrt(2) / 4)


def test_subgrid_radii_are_exact_on_a_linear_bed():
    # depth 2 + 0.3·col + 0.2·row (row 0 land), θ = 45°: r = depth, which bilinear interpolation reproduces
    rows, cols = np.mgrid[0:10, 0:12]
    depth = 2.0 + 0.3 * cols + 0.2 * rows
    depth[0, :] = 0.0
    s = make_survey(grid(depth), half_angle_deg=45, nav_depth=0.0, subgrid=4)
    judged = between.Judged(s, 4)
    inner = np.flatnonzero(((rows >= 2) & (rows <= 8) & (cols >= 1) & (cols <= 10)).ravel())
    xy, r = judged.points(inner)
    # back from (x, y) to fractional (row, col): x = col + 0.5, y = 9.5 − row
    col, row = xy[:, 0] - 0.5, 9.5 - xy[:, 1]
    assert r == pytest.approx(2.0 + 0.3 * col + 0.2 * row, abs=1e-12)
    # a point of a cell beside land takes no radius from the land: row 1's points toward row 0
    # interpolate along the row only
    xy, r = judged.points(np.array([1 * 12 + 5]))
    col = xy[:, 0] - 0.5
    toward_land = xy[:, 1] > 8.5
    assert r[toward_land] == pytest.approx(2.0 + 0.3 * col[toward_land] + 0.2 * 1.0, abs=1e-12)


def test_unseen_points_match_brute_force():
    rng = np.random.default_rng(3)
    depth = 3.0 + rng.random((14, 16))
    depth[0, :] = 0.0
    depth[5:7, 4:9] = 0.0  # an island
    s = make_survey(grid(depth), half_angle_deg=45, nav_depth=0.0, subgrid=3)
    stations = rng.random((9, 2)) * [16, 13]
    judged = between.Judged(s, 3)
    xy, _, centre = judged.unseen(stations)
    # brute force: every judged point of every surveyed cell, every station
    rows, cols = np.nonzero(s.surveyed)
    f = (np.arange(3) + 0.5) / 3 - 0.5
    missed = set()
    for rr, cc in zip(rows, cols, strict=True):
        for fr in f:
            for fc in f:
                p = (cc + fc + 0.5, 13.5 - (rr + fr))
                radius = between.interpolate(s.radius, np.array([rr + fr]), np.array([cc + fc]))[0]
                if min(math.hypot(p[0] - x, p[1] - y) for x, y in stations) > radius * (1 + 1e-9):
                    missed.add((round(p[0], 9), round(p[1], 9), fr == 0 and fc == 0))
    assert {(round(a, 9), round(b, 9), bool(c)) for (a, b), c in zip(xy, centre, strict=True)} == missed
    assert len(missed) > 0
    assert judged.coverage(stations) == pytest.approx(1 - len(missed) / (9 * rows.size))


def largest_unseen_gap(survey, stations, per_cell=40):
    """Brute force on a dense grid of the surveyed cells: the farthest an unseen point lies from a
    seen one (half the width of the widest holiday), and the unseen share."""
    rows, cols = np.nonzero(survey.surveyed)
    f = (np.arange(per_cell) + 0.5) / per_cell - 0.5
    fr, fc = (v.ravel() for v in np.meshgrid(f, f, indexing='ij'))
    pr, pc = (rows[:, None] + fr).ravel(), (cols[:, None] + fc).ravel()
    pts = survey.bathy.centres(pr, pc)
    depth = survey.radius[rows[0], cols[0]]  # constant-depth beds only
    d, _ = cKDTree(stations).query(pts)
    seen = d <= depth * (1 + 1e-9)
    if seen.all():
        return 0.0, 0.0
    gap, _ = cKDTree(pts[seen]).query(pts[~seen])
    return float(gap.max()), float(np.mean(~seen))


def test_a_known_corner_gap_is_closed_by_a_move():
    # a 6×6-cell pond, 4.07 deep at θ = 45° (r = 4.07 cells), one station 0.3 cells right of its
    # middle (3, 3): it sees every centre (the farthest, (0.5, 0.5), is 3.75 away) but not three
    # sub-points in each left corner of the pond: (0.125, 0.125) is 4.28 away, (0.375, 0.125) 4.10
    # and (0.125, 0.375) 4.12. From the middle every sub-point is seen (the corner ones are 4.066
    # away), so a move of the one station closes the gap.
    depth = np.zeros((8, 8))
    depth[1:7, 1:7] = 4.07
    s = make_survey(grid(depth), half_angle_deg=45, nav_depth=0.0, subgrid=4)
    station = np.array([[4.3, 4.0]])  # grid x, y: the pond spans [1, 7] in both
    assert report(s, station).coverage == 1.0
    judged = between.Judged(s, 4)
    before_xy, _, centre = judged.unseen(station)
    assert len(before_xy) == 6 and not centre.any() and np.all(before_xy[:, 0] < 1.5)
    wide_before, _ = largest_unseen_gap(s, station)
    assert wide_before > between.holiday_width(4) / 2  # a holiday wider than the guarantee allows
    moved, unseen = between.hold_between(judged, station)
    assert len(moved) == 1 and unseen == 0 and judged.coverage(moved) == 1.0 and report(s, moved).coverage == 1.0
    assert 3.95 <= moved[0, 0] <= 4.066 + 1e-9  # moved left, no farther than it had to go past the middle
    wide_after, _ = largest_unseen_gap(s, moved)
    assert wide_after <= between.holiday_width(4) / 2 + 1 / 40  # the guarantee, checked densely


def test_adaptive_sees_the_subgrid_on_constant_depth():
    # 30×30 cells, 5 deep at θ = 45°: N* ≈ 40 stations; the sub-grid plan sees every judged point
    # and leaves no holiday wider than √2/4 cells on a dense check
    depth = np.zeros((32, 32))
    depth[1:31, 1:31] = 5.0
    plain = make_survey(grid(depth), half_angle_deg=45, nav_depth=0.0)
    fine = make_survey(grid(depth), half_angle_deg=45, nav_depth=0.0, subgrid=4)
    centres_only = adaptive.plan_adaptive(plain)
    held = adaptive.plan_adaptive(fine)
    rep = report(fine, held)
    assert rep.coverage == 1.0 and rep.subgrid_coverage == 1.0 and '4x4 sub-grid' in rep.criterion
    assert len(held) <= len(centres_only) + 1
    wide, _ = largest_unseen_gap(fine, held)
    assert wide <= between.holiday_width(4) / 2 + 1 / 40
    assert report(plain, centres_only).subgrid_coverage is None


def test_subgrid_option_is_checked():
    depth = np.full((6, 6), 4.0)
    depth[0, :] = 0.0
    with pytest.raises(LakecoverError, match='sub-grid'):
        make_survey(grid(depth), half_angle_deg=45, subgrid=9)


@pytest.fixture(scope='module')
def thesis_held():
    survey = make_survey(thesis_lakebed(), half_angle_deg=2.3, subgrid=4)
    return survey, adaptive.plan_adaptive(survey)


def test_thesis_holds_between_cells(thesis_held):
    # the target: >= 99.99 % seen on a 4× finer grid (analytic depth at every fine point),
    # still <= 1.15 N* and <= 30 % overlap, every cell centre seen
    survey, stations = thesis_held
    rep = report(survey, stations)
    assert rep.coverage == 1.0 and rep.overlap <= 0.30
    assert len(stations) <= 1.15 * n_star(survey)
    fine = make_survey(thesis_lakebed(4 * 300), half_angle_deg=2.3)
    gx, gy = np.meshgrid(fine.bathy.xs(), fine.bathy.ys())
    d, _ = cKDTree(stations).query(np.column_stack([gx.ravel(), gy.ravel()]), k=2)
    r = fine.radius.ravel()
    assert np.mean(d[:, 0] <= r * (1 + 1e-9)) >= 0.9999
    assert np.mean(d[:, 1] <= r * (1 + 1e-9)) <= 0.30  # overlap on the fine grid too


def test_nearest_in_discs_matches_brute_force():
    # random discs around a box of half-width 1: the answer against a 201×201 grid of the box —
    # None only where no grid point lies in every disc, else a point in every disc, in the box, and
    # no farther from s than the nearest grid point that is
    rng = np.random.default_rng(7)
    g = np.linspace(-1.0, 1.0, 201)
    gx, gy = np.meshgrid(g, g)
    box = np.column_stack([gx.ravel(), gy.ravel()])
    found = empty = 0
    for trial in range(200):
        n = int(rng.integers(1, 30))
        s = rng.random(2) * 2.0
        inner = s + rng.normal(size=2) * 0.6
        centres = inner + rng.normal(size=(n, 2)) * 3.0
        radii = np.hypot(*(centres - inner).T) + rng.random(n) * 0.3 - (0.15 if trial % 3 == 0 else 0.0)
        x = discs.nearest_in_discs(s, centres, radii, 1.0)
        q = box + s
        ok = np.all(np.hypot(q[:, None, 0] - centres[:, 0], q[:, None, 1] - centres[:, 1]) <= radii, axis=1)
        if x is None:
            empty += 1
            assert not ok.any()
            continue
        found += 1
        assert np.all(np.hypot(*(x - centres).T) <= radii + 1e-8) and np.all(np.abs(x - s) <= 1.0 + 1e-12)
        if ok.any():
            assert math.hypot(*(x - s)) <= np.min(np.hypot(*(q[ok] - s).T)) + 1e-9
    assert found > 50 and empty > 25  # both kinds were tried


def test_nearest_in_discs_hand_cases():
    # s inside every disc: s itself; one disc off s: its nearest point; two discs: where the rims cross
    s = np.array([0.0, 0.0])
    assert discs.nearest_in_discs(s, np.array([[1.0, 0.0]]), np.array([2.0]), 1.0).tolist() == [0.0, 0.0]
    x = discs.nearest_in_discs(s, np.array([[3.0, 0.0]]), np.array([2.5]), 1.0)
    assert x == pytest.approx([0.5, 0.0])
    # discs of radius √2 round (0.5, ±1): their rims cross at (−0.5, 0) and (1.5, 0); from s = (−1, 0.3),
    # s − (−0.5, 0) = (−0.5, 0.3) lies between the rims' outward normals there, (−1, ∓1)/√2, so the
    # crossing is the nearest common point
    c = np.array([[0.5, 1.0], [0.5, -1.0]])
    x = discs.nearest_in_discs(np.array([-1.0, 0.3]), c, np.full(2, math.sqrt(2.0)), 1.0)
    assert x == pytest.approx([-0.5, 0.0], abs=1e-12)
    # out of the box's reach: (−0.5, 0) lies 0.5 from s along x, so a box of half-width 0.4 holds none
    assert discs.nearest_in_discs(np.array([-1.0, 0.3]), c, np.full(2, math.sqrt(2.0)), 0.4) is None


def test_clashes_only_flag_what_nearest_in_discs_finds_empty():
    # random discs near a box: every subset holding a flagged disc and what it clashes with (or the
    # box) is empty for nearest_in_discs, and what is flagged alone with the box misses it
    rng = np.random.default_rng(11)
    flagged = 0
    for _ in range(300):
        n = int(rng.integers(2, 12))
        s = rng.normal(size=2)
        centres = s + rng.normal(size=(n, 2)) * 2.5
        radii = rng.uniform(0.2, 2.5, n)
        box, pair = discs.clashes(s, centres, radii, 0.5, np.arange(n))
        for k in range(n):
            if box[k]:
                flagged += 1
                assert discs.nearest_in_discs(s, centres[[k]], radii[[k]], 0.5) is None
                near = np.clip(centres[k], s - 0.5, s + 0.5)  # the box's point nearest its centre
                assert math.hypot(*(near - centres[k])) > radii[k]
            for j in np.flatnonzero(pair[k]):
                flagged += 1
                rows = np.unique(np.concatenate([[k, j], rng.choice(n, 2)]))
                assert discs.nearest_in_discs(s, centres[rows], radii[rows], 0.5) is None
                assert math.hypot(*(centres[k] - centres[j])) > radii[k] + radii[j]
    assert flagged > 100
    # a disc holding s clashes with nothing, even with a disc far from it
    box, pair = discs.clashes(np.zeros(2), np.array([[0.0, 0.0], [9.0, 0.0]]), np.array([1.0, 1.0]), 0.5, np.arange(2))
    assert not box[0] and not pair[0].any() and box[1] and pair[1, 0]


def test_finer_grid_for_small_footprints():
    # constant depth: N* = (2π/√27)·cells/(π r²), so cells per N* station = (√27/2)·r² (r in cells):
    # r = 1 → 2.6, and even 4× finer (41.6) stays under CELLS_PER_STATION (100): the factor stops at k;
    # r = 4 → 41.6, 2× finer gives 166; r = 7 → 127: the survey's own grid
    depth = np.zeros((22, 22))
    depth[1:21, 1:21] = 1.0
    for r, k, f in ((1.0, 4, 4), (1.0, 3, 3), (4.0, 4, 2), (7.0, 4, 1)):
        s = make_survey(grid(depth * r), half_angle_deg=45, nav_depth=0.0, subgrid=k)
        assert between.finer(s) == f


def test_refined_survey_radii_are_the_judged_points():
    # on the 4× finer grid the cell centres are the judged sub-grid points, with the same radii; the
    # masks are the cells' own
    rng = np.random.default_rng(5)
    depth = 2.0 + rng.random((9, 11))
    depth[0, :] = 0.0
    depth[4, 3:6] = 0.0
    s = make_survey(grid(depth), half_angle_deg=45, nav_depth=0.0, subgrid=4)
    fine = between.refined(s, 4)
    assert fine.surveyed.shape == (36, 44) and fine.subgrid == 0
    assert np.array_equal(fine.surveyed[::4, ::4], s.surveyed)
    assert int(fine.surveyed.sum()) == 16 * int(s.surveyed.sum())
    assert np.array_equal(fine.station_water[3::4, 1::4], s.station_water)
    judged = between.Judged(s, 4)
    xy, r = judged.points(judged.cells)
    sub = np.arange(len(xy)) % 17 != 0  # the centre is judged first in every cell, then the 16 sub-points
    rows, cols = fine.bathy.cell_of(xy[sub, 0], xy[sub, 1])
    assert np.allclose(fine.bathy.centres(rows, cols), xy[sub], atol=1e-12)
    assert fine.radius[rows, cols] == pytest.approx(r[sub], abs=1e-12)


def test_subgrid_holds_on_a_plan_above_the_old_limit():
    # a 64×64-cell pond 1.2 deep at θ = 45°: footprints of 1.2 cells, N* = 4096 / ((√27/2)·1.2²) ≈ 1095,
    # over the old limit (1000); 3.7 cells per station, so stations are placed on a 4× finer grid, then
    # moved: every centre and sub-grid point seen, and the dense brute-force check finds no holiday
    # wider than √2/4 cells
    depth = np.zeros((66, 66))
    depth[1:65, 1:65] = 1.2
    s = make_survey(grid(depth), half_angle_deg=45, nav_depth=0.0, subgrid=4)
    assert n_star(s) > 1000 and between.applies(s) and between.finer(s) == 4
    stations = adaptive.plan_adaptive(s)
    rep = report(s, stations)
    assert rep.coverage == 1.0 and rep.subgrid_coverage == 1.0
    assert len(stations) <= 1.15 * n_star(s)
    wide, _ = largest_unseen_gap(s, stations, per_cell=12)
    assert wide <= between.holiday_width(4) / 2 + 1 / 12


def _random_bed():
    """A 30×34 bed of random depths 2–5 with a shore row and an island (seed 11), and the rng that
    made it (the counts test draws its moves from it next)."""
    rng = np.random.default_rng(11)
    depth = 2.0 + 3.0 * rng.random((30, 34))
    depth[0, :] = 0.0
    depth[12:15, 8:20] = 0.0
    return rng, depth


def _brute_counts(judged, stations):
    """How many stations see each judged point (cells × offsets), from every distance."""
    pts, r = judged.points(judged.cells)
    d = np.hypot(pts[:, None, 0] - stations[None, :, 0], pts[:, None, 1] - stations[None, :, 1])
    return np.count_nonzero(d <= r[:, None] * between.RIM, axis=1).reshape(judged.cells.size, -1)


def test_counts_kept_through_moves_match_a_full_check():
    # the search keeps how many stations see each judged point as they move: after random moves and
    # two stations added, the counts are those of every distance, and its unseen points a full check's
    rng, depth = _random_bed()
    s = make_survey(grid(depth), half_angle_deg=45, nav_depth=0.0, subgrid=4)
    judged = between.Judged(s, 4)
    plan = between._Plan(judged, adaptive.plan_adaptive(make_survey(grid(depth), half_angle_deg=45, nav_depth=0.0)))
    assert np.array_equal(plan.seen, _brute_counts(judged, plan.xy)) and plan.seen.max() >= 3
    for step in range(3):
        for i in rng.choice(len(plan.xy), 6, replace=False):
            plan.put(int(i), plan.xy[i] + rng.normal(size=2) * 0.8)
        if step == 1:
            plan.add(rng.random((2, 2)) * [34, 29])
        assert np.array_equal(plan.seen, _brute_counts(judged, plan.xy))
        xy, r, centre = plan.unseen()
        full_xy, full_r, full_centre = judged.unseen(plan.xy)
        assert len(full_xy) > 0
        assert sorted(map(tuple, np.round(xy, 9))) == sorted(map(tuple, np.round(full_xy, 9)))
        assert sorted(np.round(r, 9)) == sorted(np.round(full_r, 9)) and centre.sum() == full_centre.sum()


def _reference_move(judged, xy, i):
    """Where station ``i`` of ``xy`` goes in a move, computed plainly: the other stations' sight from
    a KD-tree of them, and a shift of the most slack tried for every unseen point in turn."""
    cell, s = judged.cell, xy[i]
    reach, slack = between.MOVE_REACH * cell, math.sqrt(2.0) * between.MOVE_REACH * cell
    rs, cs, _ = judged.window(float(s[0]), float(s[1]), slack)
    rr, cc = np.nonzero(judged.survey.surveyed[rs, cs])
    pts, r = judged.points((rr + rs.start) * judged.survey.surveyed.shape[1] + (cc + cs.start))
    d = np.hypot(pts[:, 0] - s[0], pts[:, 1] - s[1])
    pts, r, d = pts[d <= r + slack], r[d <= r + slack], d[d <= r + slack]
    other = cKDTree(np.delete(xy, i, axis=0)).query(pts)[0] <= r * between.RIM
    mine = d <= r * between.RIM
    gaps = np.flatnonzero(~other & ~mine)
    if gaps.size == 0:
        return s
    needed = np.flatnonzero(mine & ~other & (r - d < slack))
    gaps = gaps[np.argsort(d[gaps] - r[gaps], kind='stable')[: between.MOVE_GAPS]]

    def shift(rows):
        for t in between.SHIFT_SLACKS:
            x = discs.nearest_in_discs(s, pts[rows], r[rows] - t * cell, reach)
            if x is not None:
                return x - s
        return None

    taken, best = [], shift(np.concatenate([needed, gaps]))
    if best is not None:
        taken, gaps = list(gaps), []
    for g in gaps:
        trial = shift(np.concatenate([needed, np.asarray([*taken, g], dtype=np.intp)]))
        if trial is not None:
            taken, best = [*taken, g], trial
    if best is None or not judged.survey.over_water((s + best)[None, :])[0]:
        return s
    keep = np.concatenate([needed, np.asarray(taken, dtype=np.intp)])
    return s + best if np.all(np.hypot(*(pts[keep] - (s + best)).T) <= r[keep] * between.RIM) else s


def test_moves_match_a_plain_computation_of_them():
    # a pass of moves over the random bed's centre plan, station by station, goes where the plain
    # computation (KD-tree of the others, every slack tried for every point) takes each station
    _, depth = _random_bed()
    s = make_survey(grid(depth), half_angle_deg=45, nav_depth=0.0, subgrid=4)
    judged = between.Judged(s, 4)
    start = adaptive.plan_adaptive(make_survey(grid(depth), half_angle_deg=45, nav_depth=0.0))
    plan, xy = between._Plan(judged, start), start.copy()
    for i in range(len(start)):
        plan.move(i)
        xy[i] = _reference_move(judged, xy, i)
        assert np.array_equal(plan.xy[i], xy[i])
    assert np.count_nonzero(np.any(xy != start, axis=1)) >= 5  # moves were made


def test_interpolate_matches_a_plain_computation():
    # random fractional positions on and off a grid with land and NaN: the bilinear weights of the
    # finite neighbours on the grid, renormalised (NaN where none)
    rng = np.random.default_rng(2)
    radius = 1.0 + rng.random((7, 9))
    radius[rng.random((7, 9)) < 0.3] = np.nan
    fr, fc = rng.uniform(-2.0, 8.0, 400), rng.uniform(-2.0, 10.0, 400)
    with np.errstate(invalid='ignore'):  # positions with no finite neighbour: 0 / 0
        got = between.interpolate(radius, fr, fc)
    for k in range(400):
        r0, c0 = math.floor(fr[k]), math.floor(fc[k])
        total = weight = 0.0
        for dr in (0, 1):
            for dc in (0, 1):
                w = (fr[k] - r0 if dr else 1 - (fr[k] - r0)) * (fc[k] - c0 if dc else 1 - (fc[k] - c0))
                rr, cc = r0 + dr, c0 + dc
                if 0 <= rr < 7 and 0 <= cc < 9 and np.isfinite(radius[rr, cc]) and w > 0:
                    total, weight = total + w * radius[rr, cc], weight + w
        if weight == 0:
            assert np.isnan(got[k])
        else:
            assert got[k] == pytest.approx(total / weight, rel=1e-12)


def test_a_plan_missing_centres_sees_every_centre_after():
    # the 6×6 pond (r = 4.07 cells) with its one station 1.5 cells right of the middle: the left
    # column's corner centres, (1.5, 1.5) and (1.5, 6.5), are √(4² + 2.5²) = 4.72 away, unseen (as a
    # plan placed on a finer grid can leave a centre); afterwards every centre is seen
    depth = np.zeros((8, 8))
    depth[1:7, 1:7] = 4.07
    s = make_survey(grid(depth), half_angle_deg=45, nav_depth=0.0, subgrid=4)
    station = np.array([[5.5, 4.0]])
    assert report(s, station).coverage < 1.0
    held, _ = between.hold_between(between.Judged(s, 4), station)
    assert report(s, held).coverage == 1.0


def test_plans_over_the_full_search_budget_make_moves_only(monkeypatch):
    # the random 30×34 bed of the counts test, planned at centres: the full search leaves sub-grid
    # points for a shaken round (each calls adaptive.refine once) and makes pair moves; over
    # FULL_SEARCH_POINTS it makes neither, only one pass of moves, which keep every centre seen, and sees
    # more of the sub-grid than the plan it starts from; every progress step is told
    _, depth = _random_bed()
    s = make_survey(grid(depth), half_angle_deg=45, nav_depth=0.0, subgrid=4)
    judged = between.Judged(s, 4)
    start = adaptive.plan_adaptive(make_survey(grid(depth), half_angle_deg=45, nav_depth=0.0))
    calls = []
    refine, pair_move = adaptive.refine, between._Plan.pair_move
    monkeypatch.setattr(adaptive, 'refine', lambda *a, **k: calls.append('refine') or refine(*a, **k))
    monkeypatch.setattr(between._Plan, 'pair_move', lambda *a: calls.append('pair') or pair_move(*a))
    between.hold_between(judged, start)
    assert 'refine' in calls and 'pair' in calls
    calls.clear()
    monkeypatch.setattr(between, 'FULL_SEARCH_POINTS', judged.count - 1)
    steps = []
    held, unseen = between.hold_between(judged, start, advance=steps.append)
    assert calls == [] and sum(steps) == between.STEPS
    assert report(s, held).coverage == 1.0 and len(held) == len(start)
    assert judged.coverage(held) > judged.coverage(start)
    assert unseen == len(judged.unseen(held)[0])  # the count it kept is a full check's


def test_applies_up_to_points_max_judged_points(monkeypatch):
    # a 6×6 pond at k = 4: 36 cells × 17 points = 612 judged points; the sub-grid applies up to
    # POINTS_MAX = 612 and not below, nor with k < 2; the 1 M-cell bench case (17 M points) is within
    # the default limit
    depth = np.zeros((8, 8))
    depth[1:7, 1:7] = 3.0
    s = make_survey(grid(depth), half_angle_deg=45, nav_depth=0.0, subgrid=4)
    assert between.Judged(s, 4).count == 612
    monkeypatch.setattr(between, 'POINTS_MAX', 612)
    assert between.applies(s)
    monkeypatch.setattr(between, 'POINTS_MAX', 611)
    assert not between.applies(s)
    monkeypatch.undo()
    assert between.POINTS_MAX >= 17_022_576
    assert not between.applies(make_survey(grid(depth), half_angle_deg=45, nav_depth=0.0, subgrid=1))


@pytest.mark.parametrize('k', [2, 3, 4, 5, 8])
def test_judged_radii_are_the_interpolated_radius_at_every_point(k):
    # the radii looked up once per block of cells (k = 2, 4, 8) or point by point (3, 5) are the
    # floats interpolate (checked above against a plain computation) gives at every judged point
    _, depth = _random_bed()
    depth[20:22, 25:27] = np.nan  # lakebed unknown beside surveyed cells
    s = make_survey(grid(depth), half_angle_deg=45, nav_depth=0.0, subgrid=k)
    judged = between.Judged(s, k)
    rows, cols = np.unravel_index(judged.cells, s.surveyed.shape)
    expect = np.column_stack([between.interpolate(s.radius, rows + fr, cols + fc) for fr, fc in judged.offsets])
    assert np.all(np.isfinite(expect)) and np.array_equal(judged.radii, expect)


def test_near_is_every_point_within_reach_by_brute_force():
    # Judged.near looks only at the cells that can hold a point within reach (and, with a band, less
    # than the band inside its rim); what it returns is, in order, every judged point of the bed with
    # |p − s| ≤ r_p·RIM + slack (and r_p − |p − s| < band), with their hairs, from all of them
    rng, depth = _random_bed()
    s = make_survey(grid(depth), half_angle_deg=45, nav_depth=0.0, subgrid=4)
    judged = between.Judged(s, 4)
    pts, r = judged.points(judged.cells)
    hair = 1e-12 * judged.cell
    banded = 0
    for _ in range(60):
        x, y = rng.random(2) * [34, 30]
        slack = float(rng.choice([0.0, 1.0, math.sqrt(2.0), 2.0]))
        band = None if rng.random() < 0.5 else slack
        idx, near_pts, near_r, _ = judged.near(x, y, slack, band)
        d = np.hypot(pts[:, 0] - x, pts[:, 1] - y)
        keep = d <= r * between.RIM + slack * (1 + 1e-9) + hair
        if band is not None:
            banded += np.count_nonzero(keep & (r - d >= band * (1 + 1e-9) + hair))
            keep &= r - d < band * (1 + 1e-9) + hair
        assert np.array_equal(idx, np.flatnonzero(keep))
        assert np.array_equal(near_pts, pts[keep]) and np.array_equal(near_r, r[keep])
    assert banded > 1000  # the band left out many points deep inside footprints


def test_a_pass_of_moves_tries_only_stations_that_can_gain(monkeypatch):
    # one pass of moves (over FULL_SEARCH_POINTS) moves the stations as trying every station within
    # r_max + a move of an unseen point does, in the same order; it skips those with no unseen point
    # within r_p + √2 moves, which a move leaves where they are
    _, depth = _random_bed()
    s = make_survey(grid(depth), half_angle_deg=45, nav_depth=0.0, subgrid=4)
    judged = between.Judged(s, 4)
    start = adaptive.plan_adaptive(make_survey(grid(depth), half_angle_deg=45, nav_depth=0.0))
    monkeypatch.setattr(between, 'FULL_SEARCH_POINTS', judged.count - 1)
    reference = between._Plan(judged, start)
    gaps = reference.unseen()[0]
    tried = np.unique(np.concatenate(cKDTree(start).query_ball_point(gaps, s.r_max + judged.cell))).astype(int)
    for i in tried:
        reference.move(int(i))
    moved = []
    move = between._Plan.move
    monkeypatch.setattr(between._Plan, 'move', lambda plan, i: moved.append(i) or move(plan, i))
    plan = between._Plan(judged, start)
    plan.settle(lambda _n: None)
    assert np.array_equal(plan.xy, reference.xy) and np.any(plan.xy != start)
    assert set(moved) < set(tried.tolist())  # some stations near an unseen point were skipped
