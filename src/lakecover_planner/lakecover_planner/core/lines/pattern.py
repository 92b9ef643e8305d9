"""Survey lines over the surveyed area: cells, a line direction per cell, adaptive offsets.

The area is first split into depth bands (a straight line is spaced for the shallowest
water it crosses, so lines should not run from deep water into the shallows), each band is
decomposed into boustrophedon cells along the direction whose lines come out shortest, and
each cell is planned again in every direction (split further where it is not monotone in
it), keeping the shortest. Cost = line
length plus the turns of a boustrophedon over them (each the gap between the line ends it
joins, at least π·turn radius).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy import ndimage

from lakecover_planner.core.lines import polyline
from lakecover_planner.core.lines.decomposition import Cell, Cells, Raster, _runs, decompose, raster
from lakecover_planner.core.lines.spacing import line_offsets
from lakecover_planner.core.passage import leg_is_clear
from lakecover_planner.core.survey import Survey

DIRECTIONS = 12  # line directions tried, evenly over 180°, then refined around the best
REFINE_STEPS = 3  # halvings of the direction step around the best (to 1.9°), for a whole area
BAND_RATIO = 1.6  # footprint radius ratio between depth bands
BAND_SMOOTH_CELLS = 3.0  # the radius is smoothed this much (σ, cells) before banding


@dataclass(frozen=True)
class SurveyLine:
    """One survey line (grid units), straight from a to b unless it has points, in the cell it belongs to."""

    a: tuple[float, float]
    b: tuple[float, float]
    cell: int
    phi: float  # line direction (rad)
    offset: float  # v of the line in its cell's frame

    points: NDArray[np.float64] | None = None  # the whole polyline of a curved line (a shore ring), else None

    def polyline(self) -> NDArray[np.float64]:
        return np.array([self.a, self.b]) if self.points is None else self.points

    @property
    def length(self) -> float:
        return polyline.length(self.polyline())


@dataclass(frozen=True)
class CellPlan:
    """A cell's lines in offset order, and their cost (length + turns, grid units)."""

    lines: list[SurveyLine]
    cost: float
    phi: float


def lines_of_cell(
    survey: Survey, ras: Raster, cell: Cell, overlap: float, turn_radius: float, check: bool = True
) -> CellPlan:
    """Lines across one boustrophedon cell, spaced so neighbouring swath edges meet; with
    ``check``, each is shortened until it stays on navigable water (skipped for costing)."""
    f = ras.frame
    v = f.v0 + f.h * cell.rows
    rho = np.array([np.nanmin(ras.radius[j, a : b + 1]) for j, a, b in zip(cell.rows, cell.lo, cell.hi, strict=True)])
    rho = (1.0 - overlap) * rho
    offsets = line_offsets(v, rho)
    lines: list[SurveyLine] = []
    for vk in offsets:
        k = int(np.clip(round((vk - v[0]) / f.h), 0, len(v) - 1))
        near = np.abs(v - vk) <= rho
        near[k] = True
        lo, hi = int(cell.lo[near].min()), int(cell.hi[near].max())
        starts, ends = _runs(ras.navigable[cell.rows[k]])
        run = np.flatnonzero((starts <= cell.lo[k]) & (ends >= cell.lo[k]))
        if len(run):
            lo, hi = max(lo, int(starts[run[0]])), min(hi, int(ends[run[0]]))
        ends_xy = f.to_xy(np.array([f.u0 + f.h * lo, f.u0 + f.h * hi]), np.array([vk, vk]))
        seg = _clear_segment(survey, ends_xy[0], ends_xy[1], f.h) if check else (ends_xy[0], ends_xy[1])
        if seg is not None and float(np.hypot(*(seg[1] - seg[0]))) >= f.h:  # shorter ones are left to repair
            a, b = seg
            lines.append(SurveyLine((float(a[0]), float(a[1])), (float(b[0]), float(b[1])), 0, f.phi, float(vk)))
    return CellPlan(lines, sum(ln.length for ln in lines) + _turns_cost(lines, turn_radius), f.phi)


def _turns_cost(lines: list[SurveyLine], turn_radius: float) -> float:
    """Estimated length of the turns of a boustrophedon over ``lines`` (in offset order): each
    joins the ends on one side, at least a half turn, πρ; plus one more for leaving the cell."""
    if not lines:
        return 0.0
    a = np.array([ln.a for ln in lines])
    b = np.array([ln.b for ln in lines])
    side = np.where((np.arange(len(lines) - 1) % 2 == 0)[:, None], b[:-1], a[:-1])
    nxt = np.where((np.arange(len(lines) - 1) % 2 == 0)[:, None], b[1:], a[1:])
    gaps = np.hypot(*(nxt - side).T)
    return float(np.maximum(gaps, math.pi * turn_radius).sum()) + math.pi * turn_radius


def _clear_segment(
    survey: Survey, a: NDArray[np.float64], b: NDArray[np.float64], h: float
) -> tuple[NDArray[np.float64], NDArray[np.float64]] | None:
    """The segment A→B shortened from both ends, a cell at a time, until it stays on navigable water."""
    length = float(np.hypot(*(b - a)))
    d = (b - a) / length if length > 0 else np.zeros(2)
    for _ in range(int(length / (2 * h)) + 2):
        if survey.over_water(np.vstack([a, b])).all() and leg_is_clear(survey, survey.station_water, a, b):
            return a, b
        if float(np.hypot(*(b - a))) < 2 * h:
            return None
        a, b = a + h * d, b - h * d
    return None


def plan_region(
    survey: Survey,
    phi: float,
    overlap: float,
    turn_radius: float,
    within: Cells | None = None,
    check: bool = True,
) -> tuple[list[CellPlan], float]:
    """Every cell's lines for one direction over the surveyed cells (of ``within``), and the total cost."""
    ras = raster(survey, phi, within)
    plans = [lines_of_cell(survey, ras, c, overlap, turn_radius, check) for c in decompose(ras.surveyed)]
    return plans, sum(p.cost for p in plans)


def plan_lines(
    survey: Survey,
    overlap: float,
    turn_radius: float,
    say: Callable[[str], None] | None = None,
    band_ratio: float = BAND_RATIO,
    within: NDArray[np.bool_] | None = None,
) -> list[CellPlan]:
    """Cells with their lines: the area whole or split into depth bands (whichever is cheaper),
    each part decomposed along its best direction, then each cell re-planned in its own best direction."""
    say = say or (lambda _t: None)
    area = survey.surveyed if within is None else within
    out: list[CellPlan] = []
    for ratio in (math.inf, band_ratio):
        plans = [p for mask in depth_bands(survey, area, ratio) for p in _plan_area(survey, mask, overlap, turn_radius)]
        if not out or sum(p.cost for p in plans) < sum(p.cost for p in out):
            out = plans
    say(f'{len(out)} cells, {sum(len(p.lines) for p in out)} lines')
    return [CellPlan([_renumber(ln, i) for ln in p.lines], p.cost, p.phi) for i, p in enumerate(out)]


def depth_bands(survey: Survey, area: NDArray[np.bool_], ratio: float) -> list[NDArray[np.bool_]]:
    """The surveyed area split where the (smoothed) footprint radius crosses r_min·ratio^k, so a
    line's shallowest row is never far shallower than the rest of its cell."""
    if not math.isfinite(ratio):
        return [area]
    r = np.where(area, survey.radius, 0.0)
    w = ndimage.gaussian_filter(area.astype(float), BAND_SMOOTH_CELLS)
    smooth = ndimage.gaussian_filter(r, BAND_SMOOTH_CELLS) / np.maximum(w, 1e-12)
    band = np.floor(np.log(np.maximum(smooth, survey.r_min) / survey.r_min) / math.log(ratio)).astype(np.intp)
    return [area & (band == k) for k in np.unique(band[area])]


def _best_direction(
    survey: Survey, mask: Cells, overlap: float, turn_radius: float, refine: int
) -> tuple[float, list[CellPlan]]:
    """The direction (coarse grid, then ``refine`` halved steps around the best) with the cheapest
    lines over ``mask``, and those lines (checked against navigable water)."""
    step = math.pi / DIRECTIONS
    cost = {phi: plan_region(survey, phi, overlap, turn_radius, mask, False)[1] for phi in np.arange(DIRECTIONS) * step}
    best = min(cost, key=cost.__getitem__)
    for _ in range(refine):
        step /= 2
        for phi in ((best - step) % math.pi, (best + step) % math.pi):
            cost[phi] = plan_region(survey, phi, overlap, turn_radius, mask, False)[1]
        best = min(cost, key=cost.__getitem__)
    return float(best), plan_region(survey, float(best), overlap, turn_radius, mask)[0]


def _plan_area(survey: Survey, mask: NDArray[np.bool_], overlap: float, turn_radius: float) -> list[CellPlan]:
    if not mask.any():
        return []
    phi0, plans0 = _best_direction(survey, mask, overlap, turn_radius, REFINE_STEPS)
    if len(plans0) <= 1:
        return [p for p in plans0 if p.lines]
    labels = _cell_labels(survey, phi0, mask)
    flat = np.flatnonzero(labels >= 0)
    flat = flat[np.argsort(labels.ravel()[flat], kind='stable')]
    counts = np.bincount(labels.ravel()[flat])
    out: list[CellPlan] = []
    for cell in np.split(flat, np.cumsum(counts)[:-1]):
        if len(cell):
            rc = np.unravel_index(cell, labels.shape)
            _, plans = _best_direction(survey, (rc[0], rc[1]), overlap, turn_radius, 0)
            out.extend(p for p in plans if p.lines)
    return out


def _renumber(line: SurveyLine, cell: int) -> SurveyLine:
    return SurveyLine(line.a, line.b, cell, line.phi, line.offset, line.points)


def _cell_labels(survey: Survey, phi: float, mask: NDArray[np.bool_]) -> NDArray[np.intp]:
    """Grid-shaped cell number of every cell of ``mask`` in the decomposition along φ (−1 elsewhere)."""
    ras = raster(survey, phi, mask)
    f = ras.frame
    lab = np.full(f.shape, -1, dtype=np.intp)
    for i, c in enumerate(decompose(ras.surveyed)):
        for j, a, b in zip(c.rows, c.lo, c.hi, strict=True):
            lab[j, a : b + 1] = i
    rows, cols = np.nonzero(mask)
    xy = survey.bathy.centres(rows, cols)
    cs, sn = math.cos(phi), math.sin(phi)
    u = xy[:, 0] * cs + xy[:, 1] * sn
    v = -xy[:, 0] * sn + xy[:, 1] * cs
    i = np.clip(np.rint((u - f.u0) / f.h).astype(np.intp), 0, f.shape[1] - 1)
    j = np.clip(np.rint((v - f.v0) / f.h).astype(np.intp), 0, f.shape[0] - 1)
    out = np.full(survey.surveyed.shape, -1, dtype=np.intp)
    out[rows, cols] = lab[j, i]
    # a cell whose rounded raster sample fell outside every run takes its nearest labelled neighbour's cell
    _, (nr, nc) = ndimage.distance_transform_edt(out < 0, return_indices=True)
    return np.where(mask, out[nr, nc], -1)
