"""The seen counts in the ``map`` frame: the bathymetry grid (UTM, say) resampled onto an
axis-aligned ENU grid at the same cell size, each map cell taking the bathymetry cell under
its centre (as the planner does for its navigable grid)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from lakecover_progress.core.frames import GridFrames

NOT_SURVEYED = -1  # OccupancyGrid "unknown": no lakebed to see there
CAP = 100  # OccupancyGrid values stop at 100


@dataclass(frozen=True)
class MapGrid:
    """Geometry of the map grid and, for each of its cells, the bathymetry cell it shows."""

    origin_x: float
    origin_y: float
    resolution: float
    shape: tuple[int, int]
    source: NDArray[np.intp]  # flat bathymetry index per map cell (rows × cols), −1 off the grid

    @classmethod
    def of(cls, frames: GridFrames) -> MapGrid:
        b = frames.bathy
        res = min(abs(b.dx), abs(b.dy))
        xmin, ymin, xmax, ymax = b.bounds()
        corners = frames.grid_to_map([xmin, xmax, xmax, xmin], [ymin, ymin, ymax, ymax])
        x0 = math.floor(corners[:, 0].min() / res) * res
        y0 = math.floor(corners[:, 1].min() / res) * res
        cols = math.ceil((corners[:, 0].max() - x0) / res)
        rows = math.ceil((corners[:, 1].max() - y0) / res)
        gx, gy = np.meshgrid(x0 + (np.arange(cols) + 0.5) * res, y0 + (np.arange(rows) + 0.5) * res)
        g = frames.map_to_grid(gx.ravel(), gy.ravel())
        inside = (g[:, 0] >= xmin) & (g[:, 0] <= xmax) & (g[:, 1] >= ymin) & (g[:, 1] <= ymax)
        r, c = b.cell_of(g[:, 0], g[:, 1])
        source = np.where(inside, r * b.shape[1] + c, -1).reshape(rows, cols)
        return cls(float(x0), float(y0), float(res), (rows, cols), source)

    def values(self, counts: NDArray[np.int32], surveyed: NDArray[np.bool_]) -> NDArray[np.int8]:
        """Seen counts capped at 100 on the map grid; −1 where there is no lakebed to survey."""
        flat = np.where(surveyed.ravel(), np.minimum(counts.ravel(), CAP), NOT_SURVEYED)
        out = np.full(self.source.shape, NOT_SURVEYED, dtype=np.int8)
        ok = self.source >= 0
        out[ok] = flat[self.source[ok]]
        return out
