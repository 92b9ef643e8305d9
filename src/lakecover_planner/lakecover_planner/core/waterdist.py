"""Travel distances over water between route points, for ordering a tour where land matters.

Around islands and peninsulas a straight line is not the boat's way: the distance is the
shortest path over the reachable navigable cells (8-connected, no corner cut; the graph of
:func:`.passage.grid_graph`). Where that path is no longer than the octile distance between the
two cells, nothing is in the way and the straight-line distance is used, so open water is
measured exactly and only legs that land bends get longer.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy.sparse.csgraph import dijkstra

from lakecover_common.errors import LakecoverError
from lakecover_planner.core.passage import grid_graph
from lakecover_planner.core.survey import Survey

SOURCE_BATCH = 256  # Dijkstra sources solved together (memory: batch × reachable cells × 8 bytes)
MAX_WATER_STATIONS = 4000  # beyond this the K² matrix and K searches cost more than the ordering gains


def water_distances(survey: Survey, points: NDArray[np.float64]) -> NDArray[np.float32]:
    """K×K travel distances (grid units) over reachable water between ``points`` (K×2).

    A point off reachable water (a dock in shallows) is joined to the water by its own cell."""
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    b = survey.bathy
    free = survey.station_water.copy()
    rows, cols = b.cell_of(pts[:, 0], pts[:, 1])
    free[rows, cols] = True
    index, graph = grid_graph(free, b.dx, b.dy)
    nodes = index[rows, cols]
    unique, inverse = np.unique(nodes, return_inverse=True)
    grid = np.empty((len(unique), len(unique)), dtype=np.float32)
    for i0 in range(0, len(unique), SOURCE_BATCH):
        dist = dijkstra(graph, directed=False, indices=unique[i0 : i0 + SOURCE_BATCH])
        grid[i0 : i0 + SOURCE_BATCH] = dist[:, unique]
    if not np.isfinite(grid).all():
        raise LakecoverError('no water route joins every route point: land or shallows separate some of them')
    geodesic = grid[np.ix_(inverse, inverse)]
    ddr = np.abs(rows[:, None] - rows[None, :]) * abs(b.dy)
    ddc = np.abs(cols[:, None] - cols[None, :]) * abs(b.dx)
    octile = np.maximum(ddr, ddc) + (np.sqrt(2.0) - 1.0) * np.minimum(ddr, ddc)
    straight = np.hypot(pts[:, None, 0] - pts[None, :, 0], pts[:, None, 1] - pts[None, :, 1])
    open_water = geodesic <= octile * (1.0 + 1e-6) + 1e-9
    return np.where(open_water, straight, np.maximum(geodesic, straight)).astype(np.float32)
