"""The sensor model over a bathymetry grid: which cells are surveyed, navigable, and how far
each lakebed cell can be seen from.

A lakebed point p is seen from a station s iff their horizontal distance is at most
``(depth(p) − draft)·tanθ`` (thesis eq. 2.1, with the transducer ``draft`` below the surface).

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
from scipy.spatial import cKDTree

from lakecover_common.errors import LakecoverError
from lakecover_planner.core.bathymetry import Bathymetry

RESOLVED_CELLS = math.sqrt(0.5)  # smallest footprint radius the grid resolves, in cells (half the diagonal)


@dataclass(frozen=True)
class Survey:
    """A bathymetry grid prepared for coverage: radii (grid units) and masks."""

    bathy: Bathymetry
    half_angle_deg: float
    draft: float
    min_depth: float
    radius: NDArray[np.float64]  # footprint radius where surveyed, NaN elsewhere
    surveyed: NDArray[np.bool_]  # cells that must be seen
    navigable: NDArray[np.bool_]  # cells a station may sit over
    excluded_area: float  # water area left out as shallower than min_depth or the draft
    true_r_min: float = math.nan  # smallest footprint radius before the resolution floor (grid units)
    raised: NDArray[np.bool_] | None = None  # surveyed cells whose footprint was raised to the floor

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
        nav = np.flatnonzero(self.navigable)
        nr, nc = np.unravel_index(nav, self.navigable.shape)
        b = self.bathy
        centres = b.centres(nr, nc)
        return centres, cKDTree(centres)

    def over_water(self, pts: NDArray[np.float64], navigable: NDArray[np.bool_] | None = None) -> NDArray[np.bool_]:
        """Which points lie inside the grid over a navigable cell (of ``navigable`` if given)."""
        pts = np.asarray(pts, dtype=np.float64).reshape(-1, 2)
        xmin, ymin, xmax, ymax = self.bathy.bounds()
        inside = (pts[:, 0] >= xmin) & (pts[:, 0] <= xmax) & (pts[:, 1] >= ymin) & (pts[:, 1] <= ymax)
        rows, cols = self.bathy.cell_of(pts[:, 0], pts[:, 1])
        return inside & (self.navigable if navigable is None else navigable)[rows, cols]


def make_survey(
    bathy: Bathymetry,
    *,
    half_angle_deg: float,
    draft: float = 0.0,
    min_depth: float = 0.0,
    boundary: NDArray[np.bool_] | None = None,
) -> Survey:
    """Validate the sensor options and build the survey masks and footprint radii."""
    if not (0.0 < half_angle_deg < 89.0):
        raise LakecoverError(f'half angle must be inside (0, 89) degrees, got {half_angle_deg}')
    if draft < 0 or not math.isfinite(draft):
        raise LakecoverError(f'draft must be a finite depth >= 0 m, got {draft}')
    if min_depth < 0 or not math.isfinite(min_depth):
        raise LakecoverError(f'min depth must be >= 0 m, got {min_depth}')
    depth = bathy.depth
    water = bathy.water
    deepest = float(np.nanmax(depth))
    if draft >= deepest:
        raise LakecoverError(f'draft {draft} m is as deep as or deeper than the deepest water ({deepest:.3g} m)')
    navigable = water & (depth >= min_depth) & (depth > draft)
    surveyed = navigable.copy()
    if boundary is not None:
        surveyed &= boundary
    if not surveyed.any():
        raise LakecoverError(
            f'no water to survey: no cell is deeper than min depth {min_depth} m and draft {draft} m'
            + (' inside the boundary' if boundary is not None else '')
        )
    excluded = water & ~navigable
    if boundary is not None:
        excluded &= boundary
    radius = np.where(surveyed, (depth - draft) * math.tan(math.radians(half_angle_deg)), np.nan)
    true_r_min = float(np.nanmin(radius))
    floor = RESOLVED_CELLS * max(abs(bathy.dx), abs(bathy.dy))
    raised = surveyed & (radius < floor)
    radius[raised] = floor
    return Survey(
        bathy,
        float(half_angle_deg),
        float(draft),
        float(min_depth),
        radius,
        surveyed,
        navigable,
        float(excluded.sum() * bathy.cell_area),
        true_r_min,
        raised,
    )
