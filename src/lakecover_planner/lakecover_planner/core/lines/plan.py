"""The lines pipeline: survey → lines per cell → drivable path → sweep coverage → :class:`LinesPlan`.

After the sweep, any holiday left (at line ends pulled back for a turn, or where a line had to
stop short of the shore) is visited by a short repair run: points on the unseen cells, chosen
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
from scipy.spatial import cKDTree

from lakecover_common.geodesy import Datum
from lakecover_common.gridmap import WaterGrid
from lakecover_planner.core.lines.pattern import plan_lines
from lakecover_planner.core.lines.sweep import Holiday, SweepReport, holidays, swept
from lakecover_planner.core.lines.tour import Driver, drive_lines
from lakecover_planner.core.route import order_stations
from lakecover_planner.core.survey import Survey

REPAIR_ROUNDS = 2
SAMPLES_PER_TURN_RADIUS = 4  # automatic path spacing: a quarter of the turning radius, at least a cell


@dataclass(frozen=True)
class LinesPlan:
    """A covering path of survey lines and turns, as the boat drives it."""

    options: dict[str, Any]
    survey: Survey
    start: tuple[float, float] | None
    path: NDArray[np.float64]  # N×2 grid units, every ``spacing``
    kind: NDArray[np.int8]  # 0 on a survey line, 1 turning or in transit
    waypoint: NDArray[np.bool_]  # line ends and points along the turns (for the WPL mission)
    lines: list[tuple[NDArray[np.float64], NDArray[np.float64]]]  # survey lines as driven
    coverage: SweepReport
    seen: NDArray[np.bool_]
    holidays_before_repair: list[Holiday]
    turning_length: float
    sharp_corners: int
    spacing: float
    planning_time_s: float
    datum: Datum | None
    map_route: NDArray[np.float64]
    route_lonlat: NDArray[np.float64] | None
    navigable: WaterGrid

    @property
    def length(self) -> float:
        return float(np.sum(np.hypot(*np.diff(self.path, axis=0).T))) if len(self.path) > 1 else 0.0

    @property
    def line_length(self) -> float:
        return float(sum(np.hypot(*(b - a)) for a, b in self.lines))

    @property
    def survey_time_s(self) -> float:
        return self.length / self.options['speed']

    @property
    def lonlat(self) -> NDArray[np.float64] | None:
        """WGS 84 lon/lat of the path samples (None without a CRS)."""
        return self.route_lonlat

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
            'path_spacing': self.spacing,
            'closed': bool(o['closed']),
            'speed': o['speed'],
            'survey_time_s': self.survey_time_s,
            'planning_time_s': self.planning_time_s,
            'units': self.survey.bathy.units,
        }


def min_turn_radius(path: NDArray[np.float64]) -> float:
    """Smallest circumradius of consecutive sample triples of a polyline (inf on a straight path)."""
    if len(path) < 3:
        return math.inf
    a, b, c = path[:-2], path[1:-1], path[2:]
    ab, bc, ca = (np.hypot(*(q - p).T) for p, q in ((a, b), (b, c), (c, a)))
    cross = np.abs((b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0]))
    ok = (ab > 0) & (bc > 0)
    with np.errstate(divide='ignore', invalid='ignore'):
        r = np.where(cross[ok] > 1e-12 * (ab[ok] * bc[ok]), ab[ok] * bc[ok] * ca[ok] / (2.0 * cross[ok]), np.inf)
    return float(r.min()) if len(r) else math.inf


def repair_points(survey: Survey, seen: NDArray[np.bool_]) -> NDArray[np.float64]:
    """Cell centres on the unseen cells such that passing over each sees them all (greedy)."""
    rows, cols = np.nonzero(survey.surveyed & ~seen)
    if len(rows) == 0:
        return np.zeros((0, 2))
    xy = survey.bathy.centres(rows, cols)
    r = survey.radius[rows, cols]
    tree = cKDTree(xy)
    left = np.ones(len(xy), dtype=bool)
    picks = []
    for i in range(len(xy)):
        if not left[i]:
            continue
        picks.append(i)
        near = np.asarray(tree.query_ball_point(xy[i], float(r.max())), dtype=np.intp)
        near = near[np.hypot(*(xy[near] - xy[i]).T) <= r[near]]
        left[near] = False
    return xy[picks]


def plan_lines_path(
    opts: dict[str, Any], survey: Survey, start: tuple[float, float] | None, say: Callable[[str], None]
) -> tuple[Driver, NDArray[np.bool_], list[Holiday], float]:
    """Lines, the drivable path through them and its repair runs; the seen mask and the
    holidays the sweep left before repair."""
    rho = opts['turn_radius']
    cell = min(abs(survey.bathy.dx), abs(survey.bathy.dy))
    step = opts['path_spacing'] or max(rho / SAMPLES_PER_TURN_RADIUS, cell)
    cells = plan_lines(survey, opts['overlap'], rho, say)
    say(f'driving {sum(len(c.lines) for c in cells)} lines (turn radius {rho:g}, samples every {step:.3g})')
    drv = drive_lines(survey, cells, start, rho, step, closed=False)
    seen = swept(survey, drv.drive.arrays()[0])
    before = holidays(survey, seen)
    for _ in range(REPAIR_ROUNDS):
        pts = repair_points(survey, seen)
        if len(pts) == 0:
            break
        say(f'{len(before)} holidays: {len(pts)} repair points')
        here = drv.drive.pose()
        pts = pts[order_stations(pts, start=(float(here[0]), float(here[1]))).order]
        for i, p in enumerate(pts):
            nxt = pts[i + 1] if i + 1 < len(pts) else p + (p - drv.drive.pose()[:2])
            drv.go_to(np.array([p[0], p[1], math.atan2(nxt[1] - p[1], nxt[0] - p[0])]))
        seen = swept(survey, drv.drive.arrays()[0])
    if opts['closed'] and start is not None:
        drv.go_to(np.array([start[0], start[1], drv.drive.pose()[2]]))
    return drv, seen, before, step
