"""Exact on-water checks of sampled paths on one navigable grid, fast away from the shore.

:func:`.tour.chords_on_water` checks each chord of a polyline at points every cell/``SAMPLES_PER_CELL``
along it (a point is on water when it lies inside the grid over a navigable cell, the cell
:meth:`.Bathymetry.cell_of` rounds it to). :meth:`WaterCheck.clear` gives the same answer as that
check (all chords on water) with far less work: the vertices are checked first, as they are
points of the check too, then a chord whose ends both lie well inside a square of navigable
cells round one of them (a chessboard distance transform of the water, made once per grid)
is on water at every point, so only the chords near the shore are checked point by point, at
exactly the points chords_on_water checks. The same squares prove a set of points near a pose
on water (:meth:`WaterCheck.around`, for the primitives of a curvature-constrained search).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy import ndimage

from lakecover_planner.core.bathymetry import grid_index
from lakecover_planner.core.passage import SAMPLES_PER_CELL
from lakecover_planner.core.survey import Survey

SPARE = 1e-6  # cells kept spare in a proof, for the rounding of the points checked (errors near 1e-12 cells)


class WaterCheck:
    """On-water checks on ``nav`` (a survey's grid shape): the same answers as the point-by-point
    checks, proved without the points where the water round them allows (see the module text)."""

    def __init__(self, survey: Survey, nav: NDArray[np.bool_]):
        b = survey.bathy
        self.nav = nav
        self.x0, self.y0, self.dx, self.dy = b.x0, b.y0, b.dx, b.dy
        self.shape = nav.shape
        self.bounds = b.bounds()
        self.delta = min(abs(b.dx), abs(b.dy)) / SAMPLES_PER_CELL  # as chords_on_water spaces its points
        # a cell k from the nearest cell off water (beyond the grid is off water) has only water cells
        # k - 1 or less from it: every point less than k - 1/2 from its centre (in cells) rounds to one
        k = ndimage.distance_transform_cdt(np.pad(nav, 1), metric='chessboard')[1:-1, 1:-1]
        self.room = k.astype(np.float64) - 0.5 - SPARE

    def _index(self, x: NDArray[np.float64], y: NDArray[np.float64]) -> tuple[NDArray, NDArray, NDArray, NDArray]:
        """Grid coordinates (in cells) of points and the (row, col) of their cells, as :meth:`.Bathymetry.cell_of`."""
        rows, cols = self.shape
        u, v = (x - self.x0) / self.dx, (y - self.y0) / self.dy
        return u, v, grid_index(v, rows), grid_index(u, cols)

    def wet(self, pts: NDArray[np.float64]) -> NDArray[np.bool_]:
        """Which points (K×2) lie inside the grid over a navigable cell (:meth:`.Survey.over_water` on ``nav``)."""
        x, y = pts[:, 0], pts[:, 1]
        xmin, ymin, xmax, ymax = self.bounds
        inside = (x >= xmin) & (x <= xmax) & (y >= ymin) & (y <= ymax)
        _, _, r, c = self._index(x, y)
        return inside & self.nav[r, c]

    def clear(self, pts: NDArray[np.float64]) -> bool:
        """Whether every chord of the polyline ``pts`` (K×2) stays on water: ``chords_on_water(...).all()``."""
        if len(pts) < 2:
            return True
        x, y = pts[:, 0], pts[:, 1]
        xmin, ymin, xmax, ymax = self.bounds
        inside = (x >= xmin) & (x <= xmax) & (y >= ymin) & (y <= ymax)
        u, v, r, c = self._index(x, y)
        if not (inside & self.nav[r, c]).all():  # a vertex is a checked point: off water, the check fails
            return False
        room = self.room[r, c]
        du0, du1 = np.abs(u[:-1] - c[:-1]), np.abs(u[1:] - c[:-1])  # chord ends from the first end's cell centre
        dv0, dv1 = np.abs(v[:-1] - r[:-1]), np.abs(v[1:] - r[:-1])
        proved = np.maximum(np.maximum(du0, du1), np.maximum(dv0, dv1)) < room[:-1]
        du0, du1 = np.abs(u[:-1] - c[1:]), np.abs(u[1:] - c[1:])  # ... and from the second end's
        dv0, dv1 = np.abs(v[:-1] - r[1:]), np.abs(v[1:] - r[1:])
        proved |= np.maximum(np.maximum(du0, du1), np.maximum(dv0, dv1)) < room[1:]
        if proved.all():
            return True
        return bool(self.wet(_inner_points(pts, np.flatnonzero(~proved), self.delta)).all())

    def surely_off(self, pts: NDArray[np.float64]) -> NDArray[np.bool_]:
        """Which points (K×2) are off water (:meth:`wet` False) and would stay off moved by up to
        ``SPARE`` cells: beyond the grid by more, or in a cell off water more than that from its edges."""
        rows, cols = self.shape
        u, v = (pts[:, 0] - self.x0) / self.dx, (pts[:, 1] - self.y0) / self.dy
        cu, cv = np.rint(u), np.rint(v)
        beyond = (u < -0.5 - SPARE) | (u > cols - 0.5 + SPARE) | (v < -0.5 - SPARE) | (v > rows - 0.5 + SPARE)
        firm = (np.abs(u - cu) < 0.5 - SPARE) & (np.abs(v - cv) < 0.5 - SPARE)
        firm &= (cu >= 0) & (cu <= cols - 1) & (cv >= 0) & (cv <= rows - 1)
        c = np.minimum(np.maximum(cu, 0), cols - 1).astype(np.intp)
        r = np.minimum(np.maximum(cv, 0), rows - 1).astype(np.intp)
        return beyond | (firm & ~self.nav[r, c])

    def around(self, centre: NDArray[np.float64], reach: float) -> bool:
        """Whether every point no further than ``reach`` (grid units) from the point ``centre`` is
        proved on water (:meth:`wet`); False where not proved."""
        u, v, r, c = self._index(centre[0:1], centre[1:2])
        room = self.room[r[0], c[0]]
        return bool(abs(u[0] - c[0]) + reach / abs(self.dx) < room and abs(v[0] - r[0]) + reach / abs(self.dy) < room)


def _inner_points(pts: NDArray[np.float64], chords: NDArray[np.intp], delta: float) -> NDArray[np.float64]:
    """The points :func:`.polyline.densify` puts between the ends of the given chords (chord j joins
    vertices j and j + 1), computed as it computes them (so the very same floats)."""
    a = pts[chords]
    seg = pts[chords + 1] - a
    n = np.maximum(1, np.ceil(np.hypot(seg[:, 0], seg[:, 1]) / delta).astype(np.intp))
    owner = np.repeat(np.arange(len(chords)), n - 1)
    k = np.arange(len(owner)) - np.repeat(np.cumsum(n - 1) - (n - 1), n - 1) + 1  # 1 .. n - 1 along each chord
    t = k / n[owner]
    return a[owner] + t[:, None] * seg[owner]
