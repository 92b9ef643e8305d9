"""Ordering stations into a tour from a start (dock) position, open or closed.

fast-tsp (a Lin–Kernighan style local search in C++) does the ordering; python-tsp, which
the thesis used, is kept as ``solver='python-tsp'`` for comparison. Distances are Euclidean
or given (water distances, :mod:`.waterdist`), quantised to the uint16 fast-tsp takes (the
tour length is recomputed in float64).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.spatial.distance import cdist

from lakecover_common.errors import LakecoverError
from lakecover_common.memory import trim

SOLVERS = ('fast-tsp', 'python-tsp')
_UINT16_MAX = 65535
MAX_MATRIX_STATIONS = 25_000  # beyond this the solver's distance matrix (n² × 2 bytes) is too large
MATRIX_ROWS = 128  # rows of the distance matrix computed at a time: a block of float64 that stays in cache


@dataclass(frozen=True)
class Tour:
    """Station visiting order and the length of the boat's route (grid units)."""

    order: NDArray[np.intp]
    length: float


def route_length(points: NDArray[np.float64], start: tuple[float, float] | None, closed: bool) -> float:
    """Length of the route start → points in order (→ start when closed)."""
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    if start is not None:
        pts = np.vstack([np.asarray(start, dtype=np.float64)[None, :], pts])
    if closed and len(pts) > 1:
        pts = np.vstack([pts, pts[:1]])
    return float(np.sum(np.hypot(*np.diff(pts, axis=0).T))) if len(pts) > 1 else 0.0


def default_budget(n: int) -> float:
    """Solver time budget (s): grows with the station count, 0.5 s to 6 s."""
    return float(min(6.0, max(0.5, n / 2500.0)))


def _matrix(
    points: NDArray[np.float64],
    start: tuple[float, float] | None,
    closed: bool,
    distances: NDArray[np.floating] | None = None,
) -> tuple[NDArray[np.uint16], int]:
    """Quantised distance matrix with the start and, for open routes, a dummy end node.

    Built in row blocks straight into uint16 (n² × 2 bytes), scaled so that the bounding-box
    diagonal (or the longest of the given ``distances``) maps to half the uint16 range.
    """
    pts = points if start is None else np.vstack([np.asarray(start, dtype=np.float64)[None, :], points])
    n = len(pts)
    size = n + (0 if closed else 1)
    if distances is None:
        longest = float(np.hypot(*(pts.max(axis=0) - pts.min(axis=0)))) or 1.0
    else:
        longest = float(np.max(distances)) or 1.0
    scale = (_UINT16_MAX - 1) / (2.0 * longest)
    m = np.zeros((size, size), dtype=np.uint16)
    for i0 in range(0, n, MATRIX_ROWS):
        rows = slice(i0, i0 + MATRIX_ROWS)
        block = cdist(pts[rows], pts) if distances is None else distances[rows].astype(np.float64)
        block *= scale
        np.rint(block, out=block)
        m[i0 : i0 + len(block), :n] = block
    if not closed:
        # The dummy closes an open route for free: 0 to the start, the same constant to
        # every other node (so it joins the start to whichever node the route ends at).
        m[n, :n] = m[:n, n] = 0 if start is None else (_UINT16_MAX - 1) // 2
        m[n, 0] = m[0, n] = 0
    return m, n


def order_stations(
    points: NDArray[np.float64],
    *,
    start: tuple[float, float] | None = None,
    closed: bool = False,
    solver: str = 'fast-tsp',
    budget_s: float | None = None,
    distances: NDArray[np.floating] | None = None,
) -> Tour:
    """Visit order of ``points`` (K×2) from ``start``; open (ends anywhere) unless ``closed``.

    ``distances``: the travel distance between every two of [start?, points] (a square matrix,
    e.g. water distances around land) to order on instead of straight lines."""
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    k = len(pts)
    if solver not in SOLVERS:
        raise LakecoverError(f'unknown route solver {solver!r} (known: {", ".join(SOLVERS)})')
    if k <= 1:
        order = np.arange(k, dtype=np.intp)
        return Tour(order, route_length(pts, start, closed))
    if k > MAX_MATRIX_STATIONS and distances is None:
        order = strip_order(pts, start)
        return Tour(order, route_length(pts[order], start, closed))
    matrix, n = _matrix(pts, start, closed, distances)
    trim()  # the solver's copy of the matrix is the plan's peak: first give back what numpy freed (its blocks too)
    budget = default_budget(k) if budget_s is None else float(budget_s)
    if solver == 'fast-tsp':
        import fast_tsp

        cycle = (
            list(fast_tsp.find_tour(matrix, budget, stop_when_converged=True))
            if len(matrix) > 3
            else list(range(len(matrix)))
        )
    else:
        from python_tsp.heuristics import solve_tsp_local_search

        cycle, _ = solve_tsp_local_search(matrix.astype(np.float64), max_processing_time=budget)
    order = _cycle_to_route(np.asarray(cycle, dtype=np.intp), n, start is not None, closed)
    return Tour(order, route_length(pts[order], start, closed))


def strip_order(points: NDArray[np.float64], start: tuple[float, float] | None) -> NDArray[np.intp]:
    """Boustrophedon order for very large station sets: strips √(area/n)·2 wide, alternating
    direction, beginning with the strip nearest the start. Not optimised; O(n log n)."""
    xmin, ymin = points.min(axis=0)
    xmax, ymax = points.max(axis=0)
    width = 2.0 * np.sqrt(max((xmax - xmin) * (ymax - ymin), 1e-12) / len(points))
    strip = np.floor((points[:, 1] - ymin) / width).astype(np.intp)
    if start is not None and start[1] > 0.5 * (ymin + ymax):
        strip = strip.max() - strip
    key_x = np.where(strip % 2 == 0, points[:, 0], -points[:, 0])
    return np.lexsort((key_x, strip)).astype(np.intp)


def _cycle_to_route(cycle: NDArray[np.intp], n: int, has_start: bool, closed: bool) -> NDArray[np.intp]:
    """Station indices in route order from a solver's cycle over [start?, stations, dummy?]."""
    cycle = np.asarray(cycle, dtype=np.intp)
    if not closed:
        cycle = np.roll(cycle, -int(np.flatnonzero(cycle == n)[0]))[1:]  # drop the dummy
        if has_start and cycle[-1] == 0:
            cycle = cycle[::-1]
    if has_start:
        cycle = np.roll(cycle, -int(np.flatnonzero(cycle == 0)[0]))[1:] - 1
    return cycle
