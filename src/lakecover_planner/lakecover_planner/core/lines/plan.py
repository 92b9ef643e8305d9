"""The lines pipeline: survey → lines per cell → drivable path → sweep coverage → :class:`LinesPlan`.

After the sweep, small holidays next to a line are closed by nudging the line toward them
(:mod:`.nudge`), then those left by splicing a Dubins detour into the path where it passes
nearest (:mod:`.detour`: on turns too, and toward any point within a footprint of the cell);
any holiday left (where no detour stays on water or keeps what the path saw) is visited by a
short repair run: points on the unseen cells, chosen
so that each sees its neighbours, ordered from the end of the sweep and driven like any
other connection, so the plan that is returned sees every surveyed cell.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy import ndimage
from scipy.spatial import cKDTree
from scipy.spatial.distance import cdist

from lakecover_common.errors import LakecoverError
from lakecover_common.geodesy import Datum
from lakecover_common.gridmap import WaterGrid
from lakecover_planner.core.coverage import window_slices
from lakecover_planner.core.lines import polyline
from lakecover_planner.core.lines.detour import detours
from lakecover_planner.core.lines.dubins import shortest_length
from lakecover_planner.core.lines.nudge import nudge
from lakecover_planner.core.lines.pattern import CellPlan, SurveyLine, plan_lines
from lakecover_planner.core.lines.rings import FITS, shore_rings
from lakecover_planner.core.lines.sweep import Holiday, SweepReport, holidays, swept
from lakecover_planner.core.lines.tour import (
    HEADINGS,
    LEAVE_TRIES,
    Driver,
    drive_lines,
    leaving,
    room_to_turn,
    via_headings,
)
from lakecover_planner.core.passage import water_leg
from lakecover_planner.core.route import order_stations
from lakecover_planner.core.survey import Survey

REPAIR_ROUNDS = 2
INSERT_TURN_RADII = 2.0  # a turn passes over a repair point if that costs at most this many ρ more ...
INSERT_FOOTPRINTS = 1.0  # ... plus this many of the largest footprint radius (the shorter plan is kept)
NEAR_TURNS = 3  # turns costed for each repair point
# shore rings tried (how many, how many times each is placed again nearer to the cells it missed, see
# rings.shore_rings): none, inward until nothing is left with and without refits (large plans: the last)
RING_PATTERNS = ((0, 0), (1_000_000, FITS), (1_000_000, 0))
LARGE_PLAN_CELLS = 300_000  # beyond this many surveyed cells only the ring pattern is tried, without detours
MIN_REST_CELLS = 20  # patches left by the rings smaller than this (or than a footprint) go to repair
NEAR_SPOTS = (0.3, 0.6, 0.9)  # a repair run may aim this share of the smallest footprint away from a repair point ...
SPOT_DIRECTIONS = 8  # ... in any of this many directions, where it sees the same unseen cells
FALLBACK_SPOTS = 4  # where no Dubins piece reaches one, the water path is tried to this many (the nearest)
SAMPLES_PER_TURN_RADIUS = 4  # automatic path spacing: a quarter of the turning radius, at least a cell


@dataclass(frozen=True)
class LinesPlan:
    """A covering path of survey lines and turns, as the boat drives it."""

    options: dict[str, Any]
    survey: Survey
    start: tuple[float, float] | None
    path: NDArray[np.float64]  # N×2 grid units, every ``spacing``
    kind: NDArray[np.int8]  # tour.LINE on a survey line, TURN on a connection
    waypoint: NDArray[np.bool_]  # line ends and points along the turns (for the WPL mission)
    lines: list[NDArray[np.float64]]  # survey lines as driven (polylines)
    coverage: SweepReport
    seen: NDArray[np.bool_]
    holidays_before_repair: list[Holiday]
    turning_length: float
    spacing: float
    planning_time_s: float
    datum: Datum | None
    map_route: NDArray[np.float64]
    route_lonlat: NDArray[np.float64] | None
    navigable: WaterGrid
    warnings: tuple[str, ...] = ()  # what a surveyor must know before trusting the plan (planner.warnings)
    unreachable_at_turn_radius: int = 0  # surveyed cells unseen because no drivable path reaches a point seeing them

    @property
    def sharp_corners(self) -> int:
        """Path samples where it bends tighter than the turning radius: 0 by construction (every
        connection is Dubins pieces or arcs of that radius, checked on water), counted to show it."""
        return int(np.sum(polyline.bend_radii(self.path) < self.options['turn_radius'] * (1 - 1e-6)))

    @property
    def length(self) -> float:
        return float(np.sum(np.hypot(*np.diff(self.path, axis=0).T))) if len(self.path) > 1 else 0.0

    @property
    def line_length(self) -> float:
        return float(sum(polyline.length(p) for p in self.lines))

    @property
    def survey_time_s(self) -> float:
        return self.length / self.options['speed']

    @property
    def lonlat(self) -> NDArray[np.float64] | None:
        """WGS 84 lon/lat of the path samples (None without a CRS)."""
        return self.route_lonlat

    @property
    def grid_route(self) -> NDArray[np.float64]:
        """The path as the boat drives it (grid units)."""
        return self.path

    @property
    def dwells(self) -> NDArray[np.bool_]:
        """Which path samples the boat holds station at: none, it logs on the move."""
        return np.zeros(len(self.path), dtype=bool)

    def summary(self) -> str:
        """One line for logs and diagnostics."""
        rep = self.report()
        return (
            f'{rep["lines"]} survey lines, coverage {100 * rep["coverage"]:.2f} %, path {rep["path_length"]:.1f} '
            f'{rep["units"]} ({rep["path_per_l_star"]:.3f} L*), turning {100 * rep["turning_share"]:.1f} %'
        )

    def min_turn_radius(self) -> float:
        """Smallest radius of the circle through three consecutive path samples (inf if straight)."""
        return min_turn_radius(self.path)

    def report(self) -> dict[str, Any]:
        o = self.options
        length = self.length
        return {
            'mode': 'lines',
            'half_angle_deg': o['half_angle_deg'],
            'draft': o['draft'],
            'min_depth': o['min_depth'],
            'overlap': o['overlap'],
            'turn_radius': o['turn_radius'],
            'excluded_shallow_area': self.survey.excluded_area,
            'nav_depth': self.survey.nav_depth,
            'unreachable_area': self.survey.unreachable_area,
            'cell_size': abs(self.survey.bathy.dx),
            'smallest_footprint_radius': self.survey.r_min,
            **self.coverage.as_dict(),
            'holidays_before_repair': len(self.holidays_before_repair),
            'lines': len(self.lines),
            'path_length': length,
            'line_length': self.line_length,
            'path_per_l_star': length / self.coverage.l_star,
            'turning_share': self.turning_length / length if length else 0.0,
            'min_turn_radius': self.min_turn_radius(),
            'sharp_corners': self.sharp_corners,
            'unreachable_at_turn_radius_cells': self.unreachable_at_turn_radius,
            'path_spacing': self.spacing,
            'closed': bool(o['closed']),
            'speed': o['speed'],
            'survey_time_s': self.survey_time_s,
            'planning_time_s': self.planning_time_s,
            'units': self.survey.bathy.units,
            'warnings': list(self.warnings),
        }


def min_turn_radius(path: NDArray[np.float64]) -> float:
    """Smallest radius of the circle through three consecutive path samples (inf on a straight path)."""
    r = polyline.bend_radii(path)
    return float(r.min()) if len(r) else math.inf


def repair_points(survey: Survey, seen: NDArray[np.bool_]) -> NDArray[np.float64]:
    """Points on the water the boat may use, passing over each of which sees the unseen cells
    (greedy): an unseen cell's own centre, or for a cell shallower than the navigation depth
    the nearest centre of reachable water, if that is within its footprint."""
    rows, cols = np.nonzero(survey.surveyed & ~seen)
    if len(rows) == 0:
        return np.zeros((0, 2))
    xy = survey.bathy.centres(rows, cols)
    spots = survey.snap_to_navigable(xy)
    r = survey.radius[rows, cols]
    tree = cKDTree(xy)
    left = np.ones(len(xy), dtype=bool)
    picks = []
    for i in range(len(xy)):
        if not left[i]:
            continue
        near = np.asarray(tree.query_ball_point(spots[i], float(r.max())), dtype=np.intp)
        near = near[np.hypot(*(xy[near] - spots[i]).T) <= r[near]]
        left[i] = False
        if len(near):
            picks.append(i)
            left[near] = False
    return spots[picks]


def line_patterns(
    survey: Survey,
    overlap: float,
    turn_radius: float,
    start: tuple[float, float] | None,
    step: float,
    say: Callable[[str], None],
) -> list[list[CellPlan]]:
    """Candidate line patterns, by cells: for each of ``RING_PATTERNS``, that many shore rings and
    straight lines over the rest (large plans only try the last)."""
    xmin, ymin, _, _ = survey.bathy.bounds()
    anchor = start or (xmin, ymin)
    small = max(MIN_REST_CELLS, (2.0 * survey.r_min / abs(survey.bathy.dx)) ** 2)
    out = []
    patterns = RING_PATTERNS if survey.surveyed.sum() <= LARGE_PLAN_CELLS else RING_PATTERNS[-1:]
    for count, fits in patterns:
        rings, seen = shore_rings(survey, survey.surveyed, overlap, turn_radius, count, anchor, step, fits)
        rest = _without_small_patches(survey.surveyed & ~seen, small)
        cells = plan_lines(survey, overlap, turn_radius, within=rest) if rest.any() else []
        if rings:
            ring_lines = [
                SurveyLine(tuple(p[0]), tuple(p[-1]), len(cells), math.nan, float(k), p) for k, p in enumerate(rings)
            ]
            ring_cost = sum(polyline.length(p) for p in rings) + math.pi * turn_radius * len(rings)
            cells = [*cells, CellPlan(ring_lines, ring_cost, math.nan)]
        say(f'{len(rings)} shore ring pieces and {sum(len(c.lines) for c in cells) - len(rings)} straight lines')
        out.append(cells)
    return out


def _without_small_patches(mask: NDArray[np.bool_], cells: float) -> NDArray[np.bool_]:
    """``mask`` without its 8-connected patches of fewer than ``cells`` cells."""
    labels, n = ndimage.label(mask, structure=np.ones((3, 3), dtype=bool))
    if n == 0:
        return mask
    sizes = np.bincount(labels.ravel(), minlength=n + 1)
    keep = sizes >= cells
    keep[0] = False
    return keep[labels]


def _drive_and_repair(
    survey: Survey,
    cells: list[CellPlan],
    start: tuple[float, float] | None,
    rho: float,
    step: float,
    say: Callable[[str], None],
) -> tuple[Driver, NDArray[np.bool_], list[Holiday]]:
    """The drivable path through the lines, with repair runs to any holiday it leaves."""
    say(f'driving {sum(len(c.lines) for c in cells)} lines (turn radius {rho:g}, samples every {step:.3g})')
    memo: dict[tuple, object] = {}  # the searches of both drives (the second asks many of the first's again)
    drv = drive_lines(survey, cells, start, rho, step, memo=memo)
    seen = swept(survey, drv.drive.arrays()[0])
    before = holidays(survey, seen)
    seen = _detoured(survey, drv, _nudged(survey, drv, seen, rho, step, say), rho, step, say)
    tries = [(drv, seen)]
    if survey.surveyed.sum() <= LARGE_PLAN_CELLS:
        limit = INSERT_TURN_RADII * rho + INSERT_FOOTPRINTS * survey.r_max
        via = repairs_on_the_way(drv.joins, repair_points(survey, seen), rho, limit)
        if via:
            say(f'{len(via)} repair points passed over in turns')
            again = drive_lines(survey, cells, start, rho, step, via=via, order=drv.order, memo=memo)
            again_seen = _nudged(survey, again, swept(survey, again.drive.arrays()[0]), rho, step, say)
            tries.append((again, _detoured(survey, again, again_seen, rho, step, say)))
    best: tuple[Driver, NDArray[np.bool_]] | None = None
    for got, got_seen in tries:
        got_seen = _repair_runs(survey, got, got_seen, say)
        if best is None or _cost(got) < _cost(best[0]):
            best = (got, got_seen)
    assert best is not None
    drv, seen = best
    return drv, seen, before


def _cost(drv: Driver) -> tuple[int, float]:
    """What ranks candidate drives: first the cells they leave unreachable, then their length."""
    return int(drv.unreachable.sum()), drv.drive.length()


def _nudged(
    survey: Survey, drv: Driver, seen: NDArray[np.bool_], rho: float, step: float, say: Callable[[str], None]
) -> NDArray[np.bool_]:
    """Nudge the drive's lines toward the small holidays it leaves (:mod:`.nudge`); ``seen``: the
    cells the drive sees. Returns the cells seen then."""
    if not (survey.surveyed & ~seen).any():
        return seen
    xy, _, kind, _ = drv.drive.arrays()
    bent, bumps, seen = nudge(survey, drv.nav, xy, kind, rho, step, seen)
    say(f'{bumps} nudges of lines toward holidays')
    drv.drive.bend(bent.xy, bent.source, 'nudge', max(1, round(0.5 * rho / step)))
    return seen


def _detoured(
    survey: Survey, drv: Driver, seen: NDArray[np.bool_], rho: float, step: float, say: Callable[[str], None]
) -> NDArray[np.bool_]:
    """Splice Dubins detours into the drive toward the holidays it leaves (:mod:`.detour`);
    ``seen``: the cells the drive sees. Returns the cells seen then. Not for plans of more than
    ``LARGE_PLAN_CELLS`` surveyed cells (for the time: there repair runs fetch every holiday)."""
    if not (survey.surveyed & ~seen).any() or survey.surveyed.sum() > LARGE_PLAN_CELLS:
        return seen
    xy, source, turning, made, seen = detours(survey, drv.nav, drv.drive.arrays()[0], rho, step, seen)
    say(f'{made} detours to holidays spliced into the path')
    if made:
        drv.drive.bend(xy, source, 'repair', max(1, round(0.5 * rho / step)))
        drv.drive.turning_length += turning
    return seen


def _repair_runs(survey: Survey, drv: Driver, seen: NDArray[np.bool_], say: Callable[[str], None]) -> NDArray[np.bool_]:
    """Repair runs from the end of the drive to the holidays it left (``REPAIR_ROUNDS`` rounds):
    to each repair point, or a point near it that sees the same unseen cells (:func:`repair_spots`),
    by the shortest Dubins piece on water that leaves the boat free to turn, else along the
    water path to the first of the nearest spots reached (:func:`_smoothest_run`); a point no
    drivable path reaches is left out, and the cells it was to see are the drive's
    ``unreachable`` ones. Returns the cells seen after them."""
    given_up = np.zeros_like(seen)
    for _ in range(REPAIR_ROUNDS):
        pts = repair_points(survey, seen | given_up)
        if len(pts) and drv.leave_end():  # the sweep ended where the boat could not go on: pulled back
            seen = swept(survey, drv.drive.arrays()[0])
            pts = repair_points(survey, seen | given_up)
        if len(pts) == 0:
            break
        say(f'{len(holidays(survey, seen))} holidays: {len(pts)} repair points')
        here = drv.drive.pose()
        drv.part = 'repair'
        pts = pts[order_stations(pts, start=(float(here[0]), float(here[1]))).order]
        for i, p in enumerate(pts):
            spots = repair_spots(survey, drv, p, seen | given_up)
            if not spots and not _unseen_near(survey, p, seen | given_up).any():
                continue  # the runs to the points before passed over it
            pieces = len(drv.drive.xy)
            got = _arrival(drv, spots)
            nxt = pts[i + 1] if i + 1 < len(pts) else p + (p - drv.drive.pose()[:2])
            if got is not None:
                drv.add_turn(*got)
            elif not _smoothest_run(drv, spots or [p], nxt):
                given_up |= _unseen_near(survey, p, seen)
                continue
            seen = seen | _seen_by(survey, np.vstack(drv.drive.xy[max(pieces - 1, 0) :]), seen)
        seen = swept(survey, drv.drive.arrays()[0])
    drv.unreachable = given_up & ~seen
    if drv.unreachable.any():
        say(f'{int(drv.unreachable.sum())} unseen cells no drivable path reaches at turn radius {drv.radius:g}')
    return seen


def _seen_by(survey: Survey, xy: NDArray[np.float64], seen: NDArray[np.bool_]) -> NDArray[np.bool_]:
    """The cells not in ``seen`` that the polyline ``xy`` sees (:func:`.sweep.swept`, over its bounding box)."""
    b = survey.bathy
    pad = survey.r_max + max(abs(b.dx), abs(b.dy))
    lo, hi = xy.min(axis=0) - pad, xy.max(axis=0) + pad
    r, c = b.cell_of(np.array([lo[0], hi[0]]), np.array([lo[1], hi[1]]))
    box = np.zeros_like(seen)
    box[int(r.min()) : int(r.max()) + 1, int(c.min()) : int(c.max()) + 1] = True
    return swept(survey, xy, box & ~seen)


def _unseen_near(survey: Survey, p: NDArray[np.float64], seen: NDArray[np.bool_]) -> NDArray[np.bool_]:
    """The surveyed cells not in ``seen`` that a pass over P sees (within their footprints: all
    within r_max of P, so only that window is looked at)."""
    rs, cs = window_slices(survey, float(p[0]), float(p[1]), survey.r_max)
    rows, cols = np.mgrid[rs, cs]
    xy = survey.bathy.centres(rows.ravel(), cols.ravel()).reshape(*rows.shape, 2)
    out = np.zeros_like(seen)
    near = np.hypot(xy[..., 0] - p[0], xy[..., 1] - p[1]) <= np.nan_to_num(survey.radius[rs, cs])
    out[rs, cs] = survey.surveyed[rs, cs] & ~seen[rs, cs] & near
    return out


def repair_spots(
    survey: Survey, drv: Driver, p: NDArray[np.float64], seen: NDArray[np.bool_]
) -> list[NDArray[np.float64]]:
    """Points on water that see every unseen cell the repair point P sees, nearest the drive's
    pose first: P itself and the points ``NEAR_SPOTS`` of the smallest of those footprints away
    from it in ``SPOT_DIRECTIONS`` directions (a point at the shore is often seen as well from a
    little further out, where the boat can turn)."""
    rows, cols = np.nonzero(survey.surveyed & ~seen)
    xy = survey.bathy.centres(rows, cols)
    r = survey.radius[rows, cols]
    near = np.hypot(*(xy - p).T) <= r
    if not near.any():
        return []
    xy, r = xy[near], r[near]
    reach = float(r.min())
    spots = [p] + [
        p + f * reach * np.array([math.cos(a), math.sin(a)])
        for f in NEAR_SPOTS
        for a in np.arange(SPOT_DIRECTIONS) * 2 * math.pi / SPOT_DIRECTIONS
    ]
    here = drv.drive.pose()[:2]
    ok = [q for q in spots if survey.over_water(q[None, :], drv.nav)[0] and np.all(np.hypot(*(xy - q).T) <= r)]
    return sorted(ok, key=lambda q: float(np.hypot(*(q - here))))


def _arrival(drv: Driver, spots: list[NDArray[np.float64]]) -> tuple[NDArray[np.float64], float] | None:
    """The shortest Dubins piece on water from the drive's pose to one of ``spots`` (in any of
    ``HEADINGS`` directions) that leaves the boat free to turn (:func:`.tour.free_to_turn`), else one
    from whose end it can get to such a pose (:func:`.tour.leaving`); None if there is none."""
    goals = [np.array([q[0], q[1], 2 * math.pi * k / HEADINGS]) for q in spots for k in range(HEADINGS)]
    # a piece to a spot proved never free to turn is only wanted among the LEAVE_TRIES shortest (see leaving)
    pieces = drv.pieces(drv.drive.pose(), goals, drop=lambda i: drv.never_free(spots[i // HEADINGS]), keep=LEAVE_TRIES)
    return leaving(drv, pieces)


def _smoothest_run(drv: Driver, spots: list[NDArray[np.float64]], nxt: NDArray[np.float64]) -> bool:
    """Drive on to the first of the ``FALLBACK_SPOTS`` first ``spots`` it reaches along the water
    path with Dubins pieces, heading on toward ``nxt``, else to the one of them all a
    curvature-constrained search reaches (any heading, free to turn there); False, with the
    drive as it was, if none is reached."""
    goals = np.array([[q[0], q[1], math.atan2(nxt[1] - q[1], nxt[0] - q[0])] for q in spots])
    if any(drv.go_to(q, free_heading=True, search=False) for q in goals[:FALLBACK_SPOTS]):
        return True
    if all(drv.never_free(q) for q in goals):  # the search must end free to turn there: it cannot (proved)
        return False
    here = drv.drive.pose()
    found = drv.curve(here, goals, free=True, via=water_leg(drv.survey, drv.nav, here[:2], goals[0, :2]))
    if found is not None:
        drv.add_turn(found.poses, found.turning_length)
    return found is not None


def repairs_on_the_way(
    joins: list[tuple[NDArray[np.float64], NDArray[np.float64]]], pts: NDArray[np.float64], rho: float, limit: float
) -> dict[int, NDArray[np.float64]]:
    """Repair points that a turn can pass over for at most ``limit`` more (Dubins) length, at
    most one per turn: each point is costed on the ``NEAR_TURNS`` turns whose straight-line
    detour is least, and the cheapest point-turn pairs are taken first."""
    if not joins or len(pts) == 0:
        return {}
    e = np.array([j[0] for j in joins])
    s = np.array([j[1] for j in joins])
    detour = cdist(pts, e[:, :2]) + cdist(pts, s[:, :2]) - np.hypot(*(s[:, :2] - e[:, :2]).T)[None, :]
    pairs = []
    for i, js in enumerate(np.argsort(detour, axis=1)[:, :NEAR_TURNS]):
        for j in js:
            if detour[i, j] <= limit:
                extra = via_headings(e[j], pts[i], s[j], rho)[0][0] - shortest_length(tuple(e[j]), tuple(s[j]), rho)
                if extra <= limit:
                    pairs.append((extra, i, int(j)))
    out: dict[int, NDArray[np.float64]] = {}
    used = np.zeros(len(pts), dtype=bool)
    for _, i, j in sorted(pairs):
        if not used[i] and j not in out:
            out[j] = pts[i]
            used[i] = True
    return out


def plan_lines_path(
    opts: dict[str, Any], survey: Survey, start: tuple[float, float] | None, say: Callable[[str], None]
) -> tuple[Driver, NDArray[np.bool_], list[Holiday], float]:
    """Lines, the drivable path through them and its repair runs (of the candidate patterns, each
    driven in full, the one that leaves the fewest cells unreachable at the turn radius, then the
    shortest); the seen mask and the holidays the sweep left before repair."""
    rho = opts['turn_radius']
    if not room_to_turn(survey, survey.station_water, rho):  # else every search for a turn fails, slowly
        raise LakecoverError(
            f'no turning circle of radius {rho:g} fits on the navigable water, so no survey line can be driven: '
            'give a smaller turn radius'
        )
    cell = min(abs(survey.bathy.dx), abs(survey.bathy.dy))
    step = opts['path_spacing'] or max(rho / SAMPLES_PER_TURN_RADIUS, cell)
    best: tuple[Driver, NDArray[np.bool_], list[Holiday]] | None = None
    for cells in line_patterns(survey, opts['overlap'], rho, start, step, say):
        got = _drive_and_repair(survey, cells, start, rho, step, say)
        if best is None or _cost(got[0]) < _cost(best[0]):
            best = got
    assert best is not None
    drv, seen, before = best
    say(f'kept the pattern with {len(drv.drive.lines)} lines: path {drv.drive.length():.6g}')
    if opts['closed'] and start is not None:
        drv.go_home(start)
    return drv, seen, before, step
