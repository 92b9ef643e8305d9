"""The sensor model over a bathymetry grid: which cells are surveyed, navigable, reachable,
and how far each lakebed cell can be seen from.

A lakebed point p is seen from a station s iff their horizontal distance is at most
``(depth(p) − draft)·tanθ`` (thesis eq. 2.1, with the transducer ``draft`` below the surface).

Two depths decide two things. ``min_depth`` decides what must be seen (shallower water is
left out for the sensor's sake). ``nav_depth`` decides where the boat may go: stations and
every route leg keep to water at least that deep. By default it is the draft plus
:data:`NAV_DEPTH_MARGIN` (squat, waves, and the error of the grid's depths).

The boat can only survey the navigable basin it can reach: the 4-connected navigable cells
joined to the start (a dock in shallow water joins the basins next to its cell) or, with no
start, the basin holding the most surveyed area. Surveyed cells it cannot reach, or cannot
see from a reachable station (a cell shallower than ``nav_depth`` farther than its footprint
radius from reachable water), are left out of the plan and reported as unreachable.

Coverage is judged at cell centres, so the grid cannot resolve a footprint smaller than the
disc circumscribing one cell (radius ``RESOLVED_CELLS``·cell): such footprints are planned
at that radius, which bounds the station count by the cell count (time and memory grow with
the lake, not with 1/r²), and the survey records how many cells it raised.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import NDArray
from scipy import ndimage
from scipy.spatial import cKDTree

from lakecover_common.errors import LakecoverError
from lakecover_planner.core.bathymetry import Bathymetry

SUBGRID_MAX = 8  # finest coverage sub-grid, points a cell side
RESOLVED_CELLS = math.sqrt(0.5)  # smallest footprint radius the grid resolves, in cells (half the diagonal)


class NothingReachable(LakecoverError):
    """There is water to survey, but the boat can see none of it from where it may go."""


@dataclass(frozen=True)
class Survey:
    """A bathymetry grid prepared for coverage: radii (grid units) and masks."""

    bathy: Bathymetry
    half_angle_deg: float
    draft: float
    min_depth: float
    radius: NDArray[np.float64]  # footprint radius where surveyed, NaN elsewhere
    surveyed: NDArray[np.bool_]  # cells that must be seen (reachable ones only)
    navigable: NDArray[np.bool_]  # water at least nav_depth deep, the whole grid
    excluded_area: float  # water area left out as shallower than min_depth or the draft
    nav_depth: float = 0.0
    reachable: NDArray[np.bool_] | None = None  # navigable cells the boat can reach: stations and legs keep to them
    unreachable_surveyed: NDArray[np.bool_] | None = None  # cells deep enough to survey that the boat cannot reach
    margin: float = 0.0  # grid units the planning radius lies inside the true footprint (coverage between centres)

    @property
    def station_water(self) -> NDArray[np.bool_]:
        """Where a station or a route leg may be: the reachable navigable cells."""
        return self.navigable if self.reachable is None else self.reachable

    @property
    def unreachable_area(self) -> float:
        """Area (grid units²) of the water deep enough to survey that the boat cannot reach."""
        cells = 0 if self.unreachable_surveyed is None else int(self.unreachable_surveyed.sum())
        return float(cells * self.bathy.cell_area)

    true_r_min: float = math.nan  # smallest footprint radius before the resolution floor (grid units)
    raised: NDArray[np.bool_] | None = None  # surveyed cells whose footprint was raised to the floor
    subgrid: int = 0  # coverage is also judged at a k×k sub-grid of every cell (stations.between); < 2: centres only

    @property
    def resolved_radius(self) -> float:
        """The smallest footprint radius the grid resolves (grid units)."""
        return RESOLVED_CELLS * max(abs(self.bathy.dx), abs(self.bathy.dy))

    @property
    def raised_cells(self) -> int:
        """How many surveyed cells were planned with the resolved radius instead of their own."""
        return 0 if self.raised is None else int(self.raised.sum())

    @cached_property
    def r_max(self) -> float:
        """Largest footprint radius (grid units)."""
        return float(np.nanmax(self.radius))

    @cached_property
    def _bounds(self) -> tuple[float, float, float, float]:
        """The grid's bounds (Bathymetry.bounds), once: over_water is asked of single points some 30,000
        times in a 1 M-cell plan, and the bounds take two aranges of the grid's rows and columns."""
        return self.bathy.bounds()

    @cached_property
    def r_min(self) -> float:
        """Smallest footprint radius (grid units)."""
        return float(np.nanmin(self.radius))

    def snap_to_navigable(self, pts: NDArray[np.float64]) -> NDArray[np.float64]:
        """Points moved to the nearest navigable cell centre where not over navigable water."""
        pts = np.asarray(pts, dtype=np.float64).reshape(-1, 2)
        if len(pts) == 0:
            return pts
        ok = self.over_water(pts)
        if ok.all():
            return pts
        centres, tree = self._navigable_tree
        _, idx = tree.query(pts[~ok])
        out = pts.copy()
        out[~ok] = centres[idx]
        return out

    @cached_property
    def _navigable_tree(self) -> tuple[NDArray[np.float64], cKDTree]:
        """The centres of the reachable cells at the edge of the reachable water (a 4-neighbour
        off it, or on the grid's edge), and their tree. The reachable centre nearest a point
        off the water is always one of them: from an inner cell, the neighbour toward the point
        is nearer to it."""
        water = self.station_water
        padded = np.pad(water, 1, constant_values=False)
        inner = padded[:-2, 1:-1] & padded[2:, 1:-1] & padded[1:-1, :-2] & padded[1:-1, 2:]
        nav = np.flatnonzero(water & ~inner)
        nr, nc = np.unravel_index(nav, water.shape)
        b = self.bathy
        centres = b.centres(nr, nc)
        return centres, cKDTree(centres)

    def over_water(self, pts: NDArray[np.float64], navigable: NDArray[np.bool_] | None = None) -> NDArray[np.bool_]:
        """Which points lie inside the grid over a reachable navigable cell (of ``navigable`` if given)."""
        pts = np.asarray(pts, dtype=np.float64).reshape(-1, 2)
        xmin, ymin, xmax, ymax = self._bounds
        inside = (pts[:, 0] >= xmin) & (pts[:, 0] <= xmax) & (pts[:, 1] >= ymin) & (pts[:, 1] <= ymax)
        rows, cols = self.bathy.cell_of(pts[:, 0], pts[:, 1])
        return inside & (self.station_water if navigable is None else navigable)[rows, cols]


NAV_DEPTH_MARGIN = 0.5  # m of water under the transducer that the default nav_depth keeps (metric grids)


def default_nav_depth(bathy: Bathymetry, draft: float) -> float:
    """The draft plus :data:`NAV_DEPTH_MARGIN` on metric grids; the draft on unitless ones."""
    return draft + (NAV_DEPTH_MARGIN if bathy.units == 'm' else 0.0)


def make_survey(
    bathy: Bathymetry,
    *,
    half_angle_deg: float,
    draft: float = 0.0,
    min_depth: float = 0.0,
    boundary: NDArray[np.bool_] | None = None,
    nav_depth: float | None = None,
    start: tuple[float, float] | None = None,
    margin_cells: float = 0.0,
    keep_out: NDArray[np.bool_] | None = None,
    subgrid: int = 0,
) -> Survey:
    """Validate the sensor options and build the survey masks and footprint radii.

    ``boundary``: cells that must be seen (a survey polygon, or the cells still unseen after an
    earlier survey). ``nav_depth``: shallowest water the boat may go over (None: the default).
    ``start``: the dock (grid units), which decides the reachable basin. ``margin_cells``: plan
    with footprints ε cells smaller (ε ≤ √½), so that wherever a cell centre is seen, every point
    within ε cells of it is seen too (the radius is 1-Lipschitz in the station's distance), and a
    holiday can be at most (√2 − 2ε) cells wide. Where a footprint is smaller than the margin,
    its cell needs a station right over its centre. ``keep_out``: cells the boat must not enter
    (an obstacle seen on the water): no station or leg goes there, as over shallows, and what
    lies there is seen from outside where the footprints reach. ``subgrid``: k ≥ 2 also judges
    coverage at the points of a k×k sub-grid of every surveyed cell (:mod:`.stations.between`).
    """
    if not (0.0 <= margin_cells <= math.sqrt(0.5)):
        raise LakecoverError(f'coverage margin must be within [0, 0.7071] cells, got {margin_cells}')
    if not (0 <= subgrid <= SUBGRID_MAX):
        raise LakecoverError(f'coverage sub-grid must be within [0, {SUBGRID_MAX}] points a side, got {subgrid}')
    if not (0.0 < half_angle_deg < 89.0):
        raise LakecoverError(f'half angle must be inside (0, 89) degrees, got {half_angle_deg}')
    if draft < 0 or not math.isfinite(draft):
        raise LakecoverError(f'draft must be a finite depth >= 0 m, got {draft}')
    if min_depth < 0 or not math.isfinite(min_depth):
        raise LakecoverError(f'min depth must be >= 0 m, got {min_depth}')
    nav_depth = default_nav_depth(bathy, draft) if nav_depth is None or math.isnan(nav_depth) else nav_depth
    if nav_depth < draft or not math.isfinite(nav_depth):
        raise LakecoverError(f'nav depth must be a finite depth >= the draft {draft} m, got {nav_depth}')
    depth = bathy.depth
    water = bathy.water
    deepest = float(np.nanmax(depth))
    if draft >= deepest:
        raise LakecoverError(f'draft {draft} m is as deep as or deeper than the deepest water ({deepest:.3g} m)')
    deep = np.where(water, depth, -np.inf)
    navigable = water & (deep >= nav_depth) & (deep > draft)
    if keep_out is not None:
        navigable &= ~keep_out
    wanted = water & (deep >= min_depth) & (deep > draft)
    if boundary is not None:
        wanted &= boundary
    if not wanted.any():
        raise LakecoverError(
            f'no water to survey: no cell is deeper than min depth {min_depth} m and draft {draft} m'
            + (' inside the boundary' if boundary is not None else '')
        )
    excluded = water & ~(water & (deep >= min_depth) & (deep > draft))
    if boundary is not None:
        excluded &= boundary
    tan = math.tan(math.radians(half_angle_deg))
    reachable = _reachable(bathy, navigable, wanted, start, nav_depth)
    seeable = wanted & reachable
    shallow = wanted & ~navigable
    if shallow.any() and reachable.any():
        # distance (grid units) from each cell to the nearest reachable cell centre
        gap = ndimage.distance_transform_edt(~reachable, sampling=(abs(bathy.dy), abs(bathy.dx)))
        seeable |= shallow & (gap <= (deep - draft) * tan)
    if not seeable.any():
        raise NothingReachable(
            f'nothing to survey is reachable: no water {min_depth} m deep or more lies in the basin '
            + ('of the start' if start is not None else 'the boat can reach')
            + f' at nav depth {nav_depth} m'
        )
    radius = np.where(seeable, (depth - draft) * tan, np.nan)
    true_r_min = float(np.nanmin(radius))
    cell = max(abs(bathy.dx), abs(bathy.dy))
    floor = RESOLVED_CELLS * cell
    raised = seeable & (radius < floor)
    margin = margin_cells * cell
    tiny = 1e-6 * min(abs(bathy.dx), abs(bathy.dy))
    radius = np.where(raised, floor, np.maximum(radius - margin, tiny))
    return Survey(
        bathy,
        float(half_angle_deg),
        float(draft),
        float(min_depth),
        radius,
        seeable,
        navigable,
        float(excluded.sum() * bathy.cell_area),
        float(nav_depth),
        reachable,
        wanted & ~seeable,
        float(margin),
        true_r_min,
        raised,
        int(subgrid),
    )


def _reachable(
    bathy: Bathymetry,
    navigable: NDArray[np.bool_],
    wanted: NDArray[np.bool_],
    start: tuple[float, float] | None,
    nav_depth: float,
) -> NDArray[np.bool_]:
    """The navigable cells of the basin the boat can reach (4-connected: legs never cut a
    corner of land): the start's, or the one holding the most cells to survey."""
    labels, n = ndimage.label(navigable)
    if start is not None:
        x, y = float(start[0]), float(start[1])
        xmin, ymin, xmax, ymax = bathy.bounds()
        r, c = (int(v[0]) for v in bathy.cell_of(np.array([x]), np.array([y])))
        if not (xmin <= x <= xmax and ymin <= y <= ymax) or not bathy.water[r, c]:
            raise LakecoverError(f'the start ({x:.6g}, {y:.6g}) is on land or off the grid')
        if navigable[r, c]:
            ids = {int(labels[r, c])}
        else:  # a dock in shallow water: the basins beside its cell
            rows, cols = navigable.shape
            beside = [(r + dr, c + dc) for dr, dc in ((1, 0), (-1, 0), (0, 1), (0, -1))]
            ids = {int(labels[i, j]) for i, j in beside if 0 <= i < rows and 0 <= j < cols and labels[i, j]}
        if not ids:
            raise LakecoverError(
                f'the start ({x:.6g}, {y:.6g}) is in water shallower than nav depth {nav_depth} m '
                'with no navigable water next to it'
            )
        return np.isin(labels, list(ids))
    if n == 0:
        return np.zeros_like(navigable)
    counts = np.bincount(labels[wanted & navigable], minlength=n + 1)
    counts[0] = 0
    if counts.max() == 0:  # nothing to survey is navigable: the basin nearest most of it
        counts = np.bincount(labels.ravel(), minlength=n + 1)
        counts[0] = 0
    return labels == int(np.argmax(counts))
