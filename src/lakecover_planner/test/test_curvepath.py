"""Curvature-constrained connections (core/lines/curvepath.py) and the lines plan that uses them:
no bend tighter than the turning radius anywhere, and what no drivable path reaches reported."""

import math

import numpy as np
import pytest

from lakecover_planner.core.bathymetry import Bathymetry
from lakecover_planner.core.lines import polyline
from lakecover_planner.core.lines.curvepath import search
from lakecover_planner.core.lines.dubins import all_paths
from lakecover_planner.core.lines.tour import TURN, Driver, _join, chords_on_water, free_to_turn, room_to_turn
from lakecover_planner.core.planner import make_plan
from lakecover_planner.core.survey import make_survey


def _walled_pond():
    """60 m × 60 m of 5 m water (1 m cells, cell edges on whole metres) with a land wall x 28..32, y 20..40."""
    depth = np.full((60, 60), 5.0)
    depth[20:40, 28:32] = np.nan  # rows 20..39 are y 40..20 (row r spans y 59 - r .. 60 - r)
    return make_survey(Bathymetry(depth, 0.5, 59.5, 1.0, -1.0, None, 'walled'), half_angle_deg=45.0)


def test_search_goes_round_a_wall_that_every_dubins_word_crosses():
    survey = _walled_pond()
    nav = survey.station_water
    rho, step = 3.0, 0.75
    start, goal = (10.0, 30.0, 0.0), (50.0, 30.0, 0.0)  # facing each other's way across the wall
    # every Dubins word from start to goal (straight, S-bends: d = 40 > 4ρ, so no RLR/LRL) leaves the water
    words = all_paths(start, goal, rho)
    assert {p.word for p in words} == {'LSL', 'RSR', 'LSR', 'RSL'}
    assert not any(chords_on_water(survey, nav, p.sample(step)[:, :2]).all() for p in words)
    found = search(survey, nav, np.array([start]), np.array([goal]), rho, step)
    assert found is not None
    poses = found.poses
    assert poses[0] == pytest.approx(start)
    assert poses[-1, :2] == pytest.approx(goal[:2]) and math.cos(poses[-1, 2]) == pytest.approx(1.0)
    assert chords_on_water(survey, nav, poses[:, :2]).all()  # as published: every chord on water
    assert polyline.bend_radii(poses[:, :2]).min() >= rho * (1 - 1e-6)
    assert np.all(np.hypot(*np.diff(poses[:, :2], axis=0).T) <= step + 1e-9)
    length = polyline.length(poses[:, :2])
    # it passes the wall's end (y ≥ 40 or ≤ 20 over x 28..32): at least 2·|(10, 30) → (28, 40)| + 4 long;
    # and a path by hand, L90 · 5 north · R90 · 28 east at y = 41 · R90 · 5 south · L90, is 2πρ + 38 long
    assert 2 * math.hypot(18.0, 10.0) + 4.0 < length <= 1.1 * (2 * math.pi * rho + 38.0)
    # the length on the turning circles is ρ times the heading turned through
    turned = np.sum(np.abs(np.diff(np.unwrap(poses[:, 2]))))
    assert found.turning_length == pytest.approx(rho * turned, rel=1e-6)


def test_a_pose_to_itself_is_no_path_at_all():
    """From a pose to the same pose: an empty Dubins word, not a loop round the turning circle
    (a word's heading bookkeeping would give 2πρ), and the search ends where it starts."""
    q = (12.0, 7.0, 1.0)
    path = all_paths(q, q, 3.0)[0]
    assert path.length == 0.0 and path.sample(0.75)[:, :2] == pytest.approx(np.array([q[:2], q[:2]]))
    assert all_paths(q, (12.0, 7.0, 1.0 + 2 * math.pi), 3.0)[0].length == 0.0  # the same heading
    assert all_paths(q, (12.0, 7.0, 1.5), 3.0)[0].length > 0.0  # turning on the spot is not free
    survey = _walled_pond()
    found = search(survey, survey.station_water, np.array([q]), np.array([q]), 3.0, 0.75)
    assert polyline.length(found.poses[:, :2]) == 0.0


def test_a_search_window_without_water_finds_nothing():
    survey = _walled_pond()
    dry = np.zeros_like(survey.station_water)
    assert search(survey, dry, np.array([[10.0, 30.0, 0.0]]), np.array([[50.0, 30.0, 0.0]]), 3.0, 0.75) is None


def test_room_to_turn_is_a_circle_on_water_anywhere_round_an_island_too():
    """1 m cells. A channel 10 m wide has no room for a circle of radius 6 m (12 m across) and
    room for one of 4 m. A ring of water between radii 5 and 11 m round a round island holds
    the circle of radius 8 m round the island, though no disc wider than 3 m fits in it."""
    channel = np.full((60, 12), 5.0)
    channel[:, [0, -1]] = np.nan  # water x 1..11: 10 m across
    survey = make_survey(Bathymetry(channel, 0.5, 59.5, 1.0, -1.0, None, 'channel'), half_angle_deg=45.0)
    assert not room_to_turn(survey, survey.station_water, 6.0)
    assert room_to_turn(survey, survey.station_water, 4.0)
    assert not room_to_turn(survey, survey.station_water, 1e7)  # a typo's radius: answered before 2.5e8 samples
    y, x = np.mgrid[0:40, 0:40] + 0.5
    r = np.hypot(x - 20.0, y - 20.0)
    ring = np.where((r > 5.0) & (r < 11.0), 5.0, np.nan)
    survey = make_survey(Bathymetry(ring, 0.5, 39.5, 1.0, -1.0, None, 'ring'), half_angle_deg=45.0)
    assert room_to_turn(survey, survey.station_water, 8.0)
    assert not room_to_turn(survey, survey.station_water, 12.0) and not room_to_turn(survey, survey.station_water, 4.0)


def test_search_gives_up_on_a_goal_inside_a_basin_narrower_than_the_turning_circle():
    depth = np.full((60, 60), 5.0)
    depth[:30, :] = np.nan
    depth[:30, 28:32] = 5.0  # a pocket 4 m wide (< 2ρ = 6) and 30 m long, open to the south (y 30)
    survey = make_survey(Bathymetry(depth, 0.5, 59.5, 1.0, -1.0, None, 'pocket'), half_angle_deg=45.0)
    nav = survey.station_water
    # into the pocket, facing its end: a straight Dubins piece gets there, but no turn fits after it
    start, goal = np.array([[30.0, 10.0, math.pi / 2]]), np.array([[30.0, 50.0, 0.0]])
    straight_in = all_paths(tuple(start[0]), (30.0, 50.0, math.pi / 2), 3.0)[0]
    assert straight_in.word in ('LSL', 'RSR') and chords_on_water(survey, nav, straight_in.sample(0.75)[:, :2]).all()
    assert search(survey, nav, start, goal, 3.0, 0.75) is None  # heading east at the point: never on water
    drv = Driver(survey, 3.0, 0.75)
    assert search(survey, nav, start, goal, 3.0, 0.75, free=True, arrive=lambda p: free_to_turn(drv, p)) is None


def test_the_lines_pond_is_driven_with_no_bend_tighter_than_the_turning_radius(tmp_path):
    """The lines pond of test_maps_and_interrupts (ρ = 3 m on 2 m cells, an island 1 m from
    line ends, shallow shelves): its first line's start and the lines the island cuts have no Dubins
    piece on water onto them (it had 3 sharp corners); now every bend is ≥ ρ and every surveyed cell is seen."""
    d = np.full((30, 40), 4.0)  # 4 m deep: r = 4 m at θ = 45°
    d[0, :] = d[12:16, 18:22] = -1.0  # land along the top, an island
    d[1:, 39], d[1:, 0] = 3.0, 1.0  # shelves shallower than the nav depth 3.5 m: seen from deeper water, and not
    np.save(tmp_path / 'pond.npy', d)
    plan = make_plan(
        {'bathymetry': str(tmp_path / 'pond.npy'), 'cell_size': 2.0, 'nodata': '-1', 'start_x': 10.0,
         'start_y': 10.0, 'half_angle_deg': 45.0, 'nav_depth': 3.5, 'mode': 'lines', 'turn_radius': 3.0}
    )  # fmt: skip
    rep = plan.report()
    assert rep['sharp_corners'] == 0 and rep['min_turn_radius'] >= 3.0 * (1 - 1e-6)
    assert polyline.bend_radii(plan.path).min() >= 3.0 * (1 - 1e-6)
    assert rep['coverage'] == 1.0 and rep['unreachable_at_turn_radius_cells'] == 0
    assert chords_on_water(plan.survey, plan.survey.station_water, plan.path).all()
    assert not any('unreachable at turn radius' in w for w in plan.warnings)


def test_a_pocket_narrower_than_the_turning_circle_is_reported_unreachable_not_driven_with_a_corner(tmp_path):
    """A 4 m wide, 10 m deep pocket off a 40 m × 20 m pond, ρ = 3 m, footprint radius 2 m
    (2 m deep, θ = 45°). A path with bends ≥ ρ that enters a strip narrower than 2ρ and comes out
    again reaches at most ρ(1 − cos asin(w/2ρ)) = 0.76 m into it (its turns out to either side
    each use at most w/2 across), so it sees at most 2.76 m in: the 28 cells 3.5–9.5 m in (rows
    0–6) are unreachable; all the rest of the pond is seen."""
    d = np.full((30, 40), 2.0)
    d[:10, :] = np.nan
    d[:10, 18:22] = 2.0  # the pocket: x 18..22, y 20..30 (row r spans y 29 - r .. 30 - r)
    np.save(tmp_path / 'pocket.npy', d)
    plan = make_plan(
        {'bathymetry': str(tmp_path / 'pocket.npy'), 'nodata': 'nan', 'start_x': 10.0, 'start_y': 10.0,
         'half_angle_deg': 45.0, 'mode': 'lines', 'turn_radius': 3.0}
    )  # fmt: skip
    rep = plan.report()
    unseen = plan.survey.surveyed & ~plan.seen
    pocket = np.zeros(d.shape, dtype=bool)
    pocket[:10, 18:22] = True
    deep = np.zeros(d.shape, dtype=bool)
    deep[:7, 18:22] = True
    assert deep.sum() == 28
    assert np.all(unseen[deep]) and not np.any(unseen & ~pocket)  # the deep pocket unseen, everything else seen
    assert rep['unreachable_at_turn_radius_cells'] == rep['unseen_cells'] == int(unseen.sum())
    assert 28 <= rep['unseen_cells'] <= 40
    assert rep['sharp_corners'] == 0 and rep['min_turn_radius'] >= 3.0 * (1 - 1e-6)
    assert chords_on_water(plan.survey, plan.survey.station_water, plan.path).all()
    n = rep['unseen_cells']
    assert f'{n} surveyed cells ({n} m²) are unreachable at turn radius 3: ' in ' | '.join(plan.warnings)
    assert not any('seen by no part of the path' in w for w in plan.warnings)


@pytest.mark.parametrize('after_a_turn', [False, True])
def test_a_sweep_ending_facing_the_shore_is_pulled_back_to_where_the_boat_can_turn(after_a_turn):
    """A line east along y = 10 ending 0.5 m from the east shore (x = 40), ρ = 3: from x = 38 (the
    first pull-back, 0.5ρ) a turn needs 3 m more east, so no path leaves; from x = 36.5 (ρ) a full
    circle to the left fits (x ≤ 39.5), so the end moves there. The line recorded is the line
    from x = 5 to 36.5 also when the boat came onto it from a transit (the drive then keeps the
    line's poses but its first)."""
    depth = np.full((20, 40), 5.0)
    survey = make_survey(Bathymetry(depth, 0.5, 19.5, 1.0, -1.0, None, 'strip'), half_angle_deg=45.0)
    drv = Driver(survey, 3.0, 0.75)
    if after_a_turn:
        drv.drive.add(np.array([[5.0, 10.0, 0.0]]), TURN, np.array([True]), 'transit')
    drv.add_line(np.array([[5.0, 10.0], [39.5, 10.0]]))
    assert drv.leave_end()
    xy, yaw, _, waypoint = drv.drive.arrays()
    assert xy[-1] == pytest.approx([36.5, 10.0]) and yaw[-1] == pytest.approx(0.0) and waypoint[-1]
    assert np.all(xy[:, 0] <= 36.5 + 1e-9) and drv.drive.length() == pytest.approx(31.5)
    assert drv.drive.lines[-1] == pytest.approx(np.array([[5.0, 10.0], [36.5, 10.0]]))
    if not after_a_turn:
        assert drv.drive.parts['line'] == pytest.approx(31.5)
    assert not drv.leave_end()  # it can be left now


def test_a_line_whose_way_onto_the_next_goes_round_a_wall_is_kept():
    """80 m × 60 m of water (1 m cells), a wall x 38..42 from the south shore to y = 45, ρ = 3. A
    line east along y = 10 ends 0.5 m short of the wall; the next starts beyond it. No Dubins word
    joins them: the way goes round the wall's end, 35 m north, so the search has to look there
    (beyond a box round the two ends). Both lines are driven, joined on water, no bend < ρ."""
    depth = np.full((60, 80), 5.0)
    depth[15:60, 38:42] = np.nan  # rows 15..59 are y 45..0
    survey = make_survey(Bathymetry(depth, 0.5, 59.5, 1.0, -1.0, None, 'wall'), half_angle_deg=45.0)
    drv = Driver(survey, 3.0, 0.75)
    drv.drive.add(np.array([[10.0, 10.0, 0.0]]), TURN, np.array([True]), 'transit')
    pending, nxt = np.array([[10.0, 10.0], [37.5, 10.0]]), np.array([[45.0, 10.0], [75.0, 10.0]])
    begin = _join(drv, pending, nxt)
    assert len(drv.drive.lines) == 1 and drv.drive.lines[0][0] == pytest.approx([10.0, 10.0])
    assert begin[-1] == pytest.approx([75.0, 10.0]) and begin[0, 0] < 50.0  # the next line, at most pulled back
    drv.add_line(begin)
    xy = drv.drive.arrays()[0]
    assert chords_on_water(survey, survey.station_water, xy).all()
    assert polyline.bend_radii(xy).min() >= 3.0 * (1 - 1e-6)
    assert xy[:, 1].max() > 45.0 + 3.0 * 0.5  # round the wall's end
    # at least 10 → 37.5 and 45 → 75 of line, and 2 × 35 m north and back round the wall
    assert polyline.length(xy) > 27.5 + 30.0 + 2 * 35.0


def test_shore_rings_stop_once_a_ring_sees_nothing_new():
    """120 m × 80 m of 2.2–3.2 m water (footprints 1.3–1.8 m at θ = 30°), ρ = 30 m: inward the
    rings are cut where they bend tighter than ρ, until a ring's pieces see no cell not yet seen.
    Each later ring would be placed the same again (it looped on, a copy of the pieces every
    time, up to the count asked for: a million in a plan). Asked for 60, it gives each piece once,
    the same as asked for a million."""
    from lakecover_planner.core.lines.rings import shore_rings

    x, y = np.meshgrid(np.arange(0.5, 124.0), np.arange(83.5, 0.0, -1.0))
    inside = (x > 2) & (x < 122) & (y > 2) & (y < 82)
    rho = np.maximum(np.abs(x - 62) / 60, np.abs(y - 42) / 40)
    depth = np.where(inside, 2.2 + 1.0 * (1 - rho**2), np.nan)
    survey = make_survey(Bathymetry(depth, 0.5, 83.5, 1.0, -1.0, None, 'pond'), half_angle_deg=30.0)
    pieces, seen = shore_rings(survey, survey.surveyed, 0.1, 30.0, 60, survey.bathy.bounds()[:2], 7.5)
    assert len({p.tobytes() for p in pieces}) == len(pieces) > 0
    again, seen_again = shore_rings(survey, survey.surveyed, 0.1, 30.0, 1_000_000, survey.bathy.bounds()[:2], 7.5)
    assert len(again) == len(pieces) and np.array_equal(seen, seen_again)


def test_repair_runs_give_up_a_corner_once_not_point_by_point():
    """60 m × 60 m of 2.5 m water (r = 1.44 m at θ = 30°), ρ = 15 m, one line along y = 30 from x = 16
    to 44: 900 repair points. A path bending no tighter than ρ inside the square keeps to it with
    its corners rounded at radius ρ, so the cells in a corner further than r from that arc are
    seen by no path; the rest of the repair points can be reached. Every surveyed cell ends seen
    or reported unreachable, the unreachable ones all in the corners' ρ × ρ squares (and all those
    that must be), and the work is bounded: a point a run passed over is not visited, and no search
    is run that must end free to turn where no pose is (proved, turnproof). Main: 77 searches
    and a 70-73 km path; now 9-20 searches and 6.5-8 km (the repair order has a time budget, so
    runs differ; 118-150 cells unreachable on either)."""
    from lakecover_planner.core.lines.plan import _repair_runs
    from lakecover_planner.core.lines.sweep import swept

    survey = make_survey(Bathymetry(np.full((60, 60), 2.5), 0.5, 59.5, 1.0, -1.0, None, 'sq'), half_angle_deg=30.0)
    drv = Driver(survey, 15.0, 3.75)
    drv.add_line(np.array([[16.0, 30.0], [44.0, 30.0]]))
    seen = _repair_runs(survey, drv, swept(survey, drv.drive.arrays()[0]), lambda _m: None)
    assert np.array_equal(survey.surveyed & ~seen, drv.unreachable)
    xy = survey.bathy.centres(*np.indices(seen.shape).reshape(2, -1)).reshape(60, 60, 2)
    cx, cy = np.clip(xy[..., 0], 15, 45), np.clip(xy[..., 1], 15, 45)  # nearest centre of a circle of radius ρ inside
    beyond = np.hypot(xy[..., 0] - cx, xy[..., 1] - cy) - 15.0  # how far outside the rounded square
    corner = (np.minimum(xy[..., 0], 60 - xy[..., 0]) < 15) & (np.minimum(xy[..., 1], 60 - xy[..., 1]) < 15)
    assert np.all(drv.unreachable[beyond > survey.radius + 1e-9])  # no path sees these
    assert not np.any(drv.unreachable & ~corner)
    assert 0 < drv.unreachable.sum() <= 4 * 15 * 15 * (1 - math.pi / 4)  # at most the corners outside the arcs
    assert drv.searches <= 30
    assert drv.drive.length() < 20_000.0


def test_lazy_dubins_pieces_are_the_eager_ones_in_the_same_order():
    """Driver.pieces samples a word only once no shorter piece can still come first; it must give
    exactly what sampling every goal's first word on water and sorting by sampled length gives
    (ties in the goals' order), on a pond with two walls, at three radii, from random poses."""
    depth = np.full((60, 60), 5.0)
    depth[20:40, 28:32] = depth[5:12, 40:50] = np.nan
    survey = make_survey(Bathymetry(depth, 0.5, 59.5, 1.0, -1.0, None, 'walls'), half_angle_deg=45.0)
    rng = np.random.default_rng(1)
    for rho, step in ((3.0, 0.75), (5.0, 1.25), (8.0, 2.0)):
        drv = Driver(survey, rho, step)
        for _ in range(40):
            p = np.array([*rng.uniform(2, 58, 2), rng.uniform(-math.pi, math.pi)])
            goals = [np.array([*rng.uniform(2, 58, 2), rng.uniform(-math.pi, math.pi)]) for _ in range(8)]
            eager = [piece for g in goals if (piece := drv.dubins(p, g)) is not None]
            eager.sort(key=lambda piece: polyline.length(piece[0][:, :2]))
            lazy = list(drv.pieces(p, goals))
            assert len(lazy) == len(eager)
            assert all(np.array_equal(a[0], b[0]) and a[1] == b[1] for a, b in zip(lazy, eager, strict=True))
            # once 2 pieces are given, the goals dropped are left out and the rest come in the same order
            tagged = sorted(
                ((i, piece) for i, g in enumerate(goals) if (piece := drv.dubins(p, g)) is not None),
                key=lambda t: polyline.length(t[1][0][:, :2]),
            )
            dropped = set(rng.choice(8, 4, replace=False).tolist())
            want = [t[1] for t in tagged[:2]] + [t[1] for t in tagged[2:] if t[0] not in dropped]
            got = list(drv.pieces(p, goals, drop=lambda i, d=dropped: i in d, keep=2))
            assert len(got) == len(want)
            assert all(np.array_equal(a[0], b[0]) and a[1] == b[1] for a, b in zip(got, want, strict=True))


def test_a_point_proved_never_free_to_turn_has_no_free_heading():
    """Driver.never_free is a proof (turnproof): where it holds, free_to_turn fails at every one of
    720 headings. On a 60 m square with a 6 m island at ρ = 15 m a circle of radius 15 through a
    point clears the walls only if its centre is 15 m or more inside them: a point 1.5 m from two
    walls (a corner) has none; the centre of a quarter (15 m from two walls, 13 m from the
    island) has some. Of 100 random points (40 near two corners) none proved is free, every
    corner point is proved, and the proof leaves few undecided (42 proved, 54 free, 4 neither)."""
    depth = np.full((60, 60), 2.5)
    depth[27:33, 27:33] = np.nan  # island x 27..33, y 27..33
    survey = make_survey(Bathymetry(depth, 0.5, 59.5, 1.0, -1.0, None, 'isle'), half_angle_deg=30.0)
    drv = Driver(survey, 15.0, 3.75)
    headings = np.linspace(0.0, 2 * math.pi, 720, endpoint=False)

    def free(p):
        return any(free_to_turn(drv, np.array([p[0], p[1], a])) for a in headings)

    assert drv.never_free(np.array([1.5, 1.5])) and not free((1.5, 1.5))
    assert not drv.never_free(np.array([15.0, 15.0])) and free((15.0, 15.0))
    rng = np.random.default_rng(3)
    pts = np.vstack([rng.uniform(0.0, 60.0, (60, 2)), rng.uniform(0.0, 8.0, (20, 2)), rng.uniform(52.0, 60.0, (20, 2))])
    proved = [bool(drv.never_free(p)) for p in pts]
    frees = [free(p) for p in pts]
    assert not any(n and f for n, f in zip(proved, frees, strict=True))  # never a free point proved
    corners = [i for i, p in enumerate(pts) if np.hypot(*(np.minimum(p, 60.0 - p))) < 3.0]
    assert corners and all(proved[i] for i in corners)
    assert sum(proved) + sum(frees) >= 90


def test_the_proof_takes_its_arcs_in_chunks_with_the_same_answers(monkeypatch):
    """TurnProof checks CHUNK_ARCS arcs of directions at a time and stops at the first arc left
    unproved: one arc at a time or all at once, the answers are the same, proved or not."""
    from lakecover_planner.core.lines import turnproof

    depth = np.full((60, 60), 2.5)
    depth[27:33, 27:33] = np.nan
    survey = make_survey(Bathymetry(depth, 0.5, 59.5, 1.0, -1.0, None, 'isle'), half_angle_deg=30.0)
    pts = np.random.default_rng(4).uniform(-2.0, 62.0, (80, 2))
    answers = []
    for chunk in (1, 7, 10**6):
        monkeypatch.setattr(turnproof, 'CHUNK_ARCS', chunk)
        proof = turnproof.TurnProof(survey, 15.0, 32)
        answers.append([proof.never_free(survey.station_water, p) for p in pts])
    assert answers[0] == answers[1] == answers[2] and 10 < sum(answers[0]) < 70


def test_a_search_asked_again_with_the_same_inputs_is_answered_from_the_memo():
    """drive_lines(memo=...) keeps searches' answers by their exact inputs and the water: asked again
    (the drive with ``via`` asks many of the first drive's), the same path comes back without a
    search; other water, radius or inputs search afresh."""
    survey = _walled_pond()
    memo: dict = {}
    start, goal = np.array([10.0, 30.0, 0.0]), np.array([50.0, 30.0, 0.0])
    first = Driver(survey, 3.0, 0.75)
    first.memo = memo
    found = first.curve(start, goal)
    assert found is not None and first.searches == 1
    again = Driver(survey, 3.0, 0.75)
    again.memo = memo
    assert again.curve(start, goal) is found and again.searches == 0
    assert again.curve(start, goal + np.array([0.0, 1.0, 0.0])) is not None and again.searches == 1
    open_water = Driver(survey, 3.0, 0.75, navigable=np.ones_like(survey.station_water))
    open_water.memo = memo
    other = open_water.curve(start, goal)
    assert open_water.searches == 1 and other is not None and len(other.poses) < len(found.poses)  # straight through
    wider = Driver(survey, 4.0, 0.75)
    wider.memo = memo
    wider.curve(start, goal)
    assert wider.searches == 1


def test_the_waters_digest_tells_grids_of_the_same_cells_in_other_shapes_apart():
    keys = []
    for shape in ((10, 20), (20, 10)):
        depth = np.full(shape, 3.0)
        survey = make_survey(Bathymetry(depth, 0.5, shape[0] - 0.5, 1.0, -1.0, None, 'flat'), half_angle_deg=30.0)
        drv = Driver(survey, 2.0, 0.5)
        drv.nav = np.ones(shape, dtype=bool)  # the same bytes either way
        keys.append(drv.water_key())
    assert keys[0][:2] == keys[1][:2] and keys[0][2] != keys[1][2]
