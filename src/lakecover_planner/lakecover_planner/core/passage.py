"""Legs of the route kept on navigable water.

A straight leg between two route points that would pass over land, water shallower than the
navigation depth, or off the grid, is replaced by the shortest path through reachable cells
(8-connected, no corner cutting; Dijkstra on a window around the leg, widened until a path
is found) pulled taut by line-of-sight shortcuts. The route's points are kept; only pass
points are inserted between them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.sparse import coo_matrix, csr_matrix
from scipy.sparse.csgraph import dijkstra

from lakecover_common.errors import LakecoverError
from lakecover_planner.core.route import route_length
from lakecover_planner.core.survey import Survey

SAMPLES_PER_CELL = 4  # a leg is checked at this many points per cell it crosses
WINDOW_MARGIN_CELLS = 20  # the first search window reaches this far beyond the leg's box


@dataclass(frozen=True)
class Route:
    """The boat's route (grid units) and which of its points are stations."""

    xy: NDArray[np.float64]  # M×2: start, stations, pass points (and the start again if closed)
    is_station: NDArray[np.bool_]  # M

    @property
    def length(self) -> float:
        return route_length(self.xy, None, False)


def water_route(survey: Survey, points: NDArray[np.float64], is_station: NDArray[np.bool_]) -> Route:
    """``points`` (in visiting order) with pass points inserted wherever a straight leg would
    leave navigable water. The first point may be a dock off navigable water."""
    points = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    navigable = survey.station_water.copy()
    if len(points) and not is_station[0] and survey.over_water(points[:1], np.ones_like(navigable))[0]:
        r, c = survey.bathy.cell_of(points[:1, 0], points[:1, 1])
        navigable[r[0], c[0]] = True  # the dock's own cell
    out: list[NDArray[np.float64]] = []
    flags: list[NDArray[np.bool_]] = []
    for i in range(len(points)):
        if i > 0 and not leg_is_clear(survey, navigable, points[i - 1], points[i]):
            between = water_leg(survey, navigable, points[i - 1], points[i])
            out.append(between)
            flags.append(np.zeros(len(between), dtype=bool))
        out.append(points[i : i + 1])
        flags.append(np.asarray(is_station[i : i + 1], dtype=bool))
    if not out:
        return Route(np.zeros((0, 2)), np.zeros(0, dtype=bool))
    return Route(np.vstack(out), np.concatenate(flags))


def leg_is_clear(survey: Survey, navigable: NDArray[np.bool_], a: NDArray[np.float64], b: NDArray[np.float64]) -> bool:
    """Whether the straight leg A→B stays over ``navigable`` cells all the way."""
    bathy = survey.bathy
    cell = min(abs(bathy.dx), abs(bathy.dy))
    n = max(2, math.ceil(float(np.hypot(*(b - a))) / cell * SAMPLES_PER_CELL) + 1)
    t = np.linspace(0.0, 1.0, n)[:, None]
    return bool(survey.over_water(a[None, :] + t * (b - a)[None, :], navigable).all())


def water_leg(
    survey: Survey, navigable: NDArray[np.bool_], a: NDArray[np.float64], b: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Pass points (K×2) of the shortest water path from A to B, A and B left out."""
    bathy = survey.bathy
    shape = navigable.shape
    ra, ca = (int(v[0]) for v in bathy.cell_of(a[None, 0], a[None, 1]))
    rb, cb = (int(v[0]) for v in bathy.cell_of(b[None, 0], b[None, 1]))
    margin = max(WINDOW_MARGIN_CELLS, abs(ra - rb) // 2, abs(ca - cb) // 2)
    while True:
        r0, r1 = max(min(ra, rb) - margin, 0), min(max(ra, rb) + margin + 1, shape[0])
        c0, c1 = max(min(ca, cb) - margin, 0), min(max(ca, cb) + margin + 1, shape[1])
        path = _grid_path(navigable[r0:r1, c0:c1], (ra - r0, ca - c0), (rb - r0, cb - c0), bathy.dx, bathy.dy)
        whole = (r0, c0, r1, c1) == (0, 0, *shape)
        if path is not None or whole:
            break
        margin *= 4
    if path is None:
        raise LakecoverError(
            f'no route over navigable water from ({a[0]:.6g}, {a[1]:.6g}) to ({b[0]:.6g}, {b[1]:.6g}): '
            'land or water shallower than --nav-depth separates them'
        )
    rows, cols = path[:, 0] + r0, path[:, 1] + c0
    cells = bathy.centres(rows, cols)
    return _taut(survey, navigable, np.vstack([a, cells[1:-1], b]))[1:-1]


def _grid_path(
    free: NDArray[np.bool_], start: tuple[int, int], goal: tuple[int, int], dx: float, dy: float
) -> NDArray[np.intp] | None:
    """Cells (row, col) of the shortest 8-connected path over ``free`` cells, or None."""
    index, graph = grid_graph(free, dx, dy)
    if index[start] < 0 or index[goal] < 0:
        return None
    dist, pred = dijkstra(graph, directed=False, indices=int(index[start]), return_predecessors=True)
    target = int(index[goal])
    if not np.isfinite(dist[target]):
        return None
    where = np.argwhere(free)
    chain = [target]
    while chain[-1] != index[start]:
        chain.append(int(pred[chain[-1]]))
    return where[np.asarray(chain[::-1])]


def grid_graph(
    free: NDArray[np.bool_], dx: float, dy: float, *, cut_corners: bool = False
) -> tuple[NDArray[np.int64], csr_matrix]:
    """Node index of every free cell (−1 elsewhere) and the 8-connected graph over them, each
    edge once (use it undirected; weights: the step lengths in grid units). No corner of a
    blocked cell is cut, unless ``cut_corners``: a diagonal step between two free cells is then
    allowed past blocked ones, so the distances can only be shorter than without (for a
    search heuristic)."""
    index = np.full(free.shape, -1, dtype=np.int64)
    n = int(free.sum())
    index[free] = np.arange(n)
    src, dst, wgt = [], [], []
    for drow, dcol in ((0, 1), (1, 0), (1, 1), (1, -1)):
        rows, cols = np.nonzero(_pair_mask(free, drow, dcol, cut_corners))
        src.append(index[rows, cols])
        dst.append(index[rows + drow, cols + dcol])
        wgt.append(np.full(len(rows), math.hypot(drow * dy, dcol * dx)))
    graph = coo_matrix((np.concatenate(wgt), (np.concatenate(src), np.concatenate(dst))), shape=(n, n)).tocsr()
    return index, graph


def _pair_mask(free: NDArray[np.bool_], drow: int, dcol: int, cut_corners: bool) -> NDArray[np.bool_]:
    """Cells whose neighbour at (+drow, +dcol) is free too; unless ``cut_corners``, diagonals
    also need both orthogonal neighbours free, so a path never cuts a corner of land."""
    h, w = free.shape
    rs, rs_to = slice(0, h - drow), slice(drow, h)
    lo, hi = max(0, -dcol), w - max(0, dcol)
    cs, cs_to = slice(lo, hi), slice(lo + dcol, hi + dcol)
    pair = free[rs, cs] & free[rs_to, cs_to]
    if drow and dcol and not cut_corners:
        pair &= free[rs_to, cs] & free[rs, cs_to]
    ok = np.zeros_like(free)
    ok[rs, cs] = pair
    return ok


def _taut(survey: Survey, navigable: NDArray[np.bool_], pts: NDArray[np.float64]) -> NDArray[np.float64]:
    """The polyline ``pts`` pulled taut: from each kept vertex the path runs straight to the
    last of the following vertices that it can reach in a clear line (one check per vertex)."""
    kept = [0]
    for j in range(2, len(pts)):
        if not leg_is_clear(survey, navigable, pts[kept[-1]], pts[j]):
            kept.append(j - 1)
    kept.append(len(pts) - 1)
    return pts[kept]
