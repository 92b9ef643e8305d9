"""Each point's nearest station, for fixed points and stations that move a little each step.

:func:`nearest` is scipy's KD-tree query. :class:`Tracker` gives the same answers, bit for bit
(distances and indices, ties included), for the relaxation's many steps over the same points,
but queries the tree again only for the points whose answer it cannot prove. It keeps, for each
point, its nearest station a and a lower bound B on its distance to every other station. After
a step, the stations within RINGS tiles of the point have moved at most Δ and the others were at
least RINGS tiles away, so every other station is at least min(B − Δ, RINGS·tile − max move)
away: a nearer than that is still the point's one nearest station, and that bound is its new B.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray
from scipy import ndimage
from scipy.spatial import cKDTree

from lakecover_common.interrupts import finish_then_interrupt

RINGS = 4  # tiles each side of a point's own within which stations' moves are looked at
TILES_MAX = 1024  # tiles along the points' longer side, at most
SLACK = 1e-9  # relative to the coordinates' size: float error allowed for in the proofs


def nearest(
    stations: NDArray[np.float64], pts: NDArray[np.float64], reach: float = math.inf
) -> tuple[NDArray[np.float64], NDArray[np.intp]]:
    """Distance to and index of each point's nearest station: scipy's query on every core,
    run to its end before a Ctrl-C is let through (its worker threads must not outlive it).
    ``reach``: a distance (grid units) within which most points have a station; the search is
    cut off there (quicker) and the points it leaves are searched again without, so the answers
    are the same."""
    tree = cKDTree(stations)
    with finish_then_interrupt():
        d, label = tree.query(pts, workers=-1, distance_upper_bound=reach)
        far = np.flatnonzero(~np.isfinite(d))
        if far.size:
            d[far], label[far] = tree.query(pts[far], workers=-1)
    return d, label


class Tracker:
    """:func:`nearest` of fixed points ``pts`` (N×2, grid units) to stations given step by step
    (the same count each step), with the same answers; each step costs a few array operations
    per point plus a query of the points whose nearest it cannot prove (see the module text).
    ``tile``: the tiles' side (grid units), about the footprints' size."""

    def __init__(self, pts: NDArray[np.float64], reach: float = math.inf, tile: float = 1.0) -> None:
        self.pts = np.ascontiguousarray(pts, dtype=np.float64)
        self.reach = reach
        span = float(np.ptp(self.pts, axis=0).max(initial=0.0)) if len(self.pts) else 0.0
        self.tile = max(float(tile) if math.isfinite(tile) else span, span / TILES_MAX, 1e-6)  # a bounded tile grid
        self.slack = SLACK * (1.0 + float(np.max(np.abs(self.pts), initial=0.0)))
        self._origin = (self.pts.min(axis=0) if len(self.pts) else np.zeros(2)) - (RINGS + 1) * self.tile
        cells = np.floor((self.pts - self._origin) / self.tile).astype(np.intp)
        self._shape = tuple(int(v) for v in cells.max(axis=0, initial=0) + RINGS + 2)
        self._cell = np.ravel_multi_index(cells.T, self._shape) if len(self.pts) else np.zeros(0, np.intp)
        self._last: NDArray[np.float64] | None = None  # stations of the last step
        self.queried = 0  # points queried from the tree so far, over all steps

    def __call__(self, stations: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.intp]]:
        """Distance to and index of each point's nearest station, as ``nearest(stations, pts, reach)``."""
        stations = np.array(stations, dtype=np.float64)
        n = len(self.pts)
        if len(stations) < 2 or n == 0:
            return nearest(stations, self.pts, self.reach)
        if self._last is None or self._last.shape != stations.shape:
            self._near = np.zeros(n, dtype=np.intp)  # each point's nearest station
            self._bound = np.zeros(n)  # B: every other station is at least this far
            d, todo = np.zeros(n), np.arange(n)
        else:
            d, todo = self._proved(stations)
        if todo.size:
            self._query(stations, todo, d)
        self._last = stations
        return d, self._near.copy()

    def _proved(self, stations: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.intp]]:
        """Distances of the points whose nearest is proved (their bounds updated), and the points left."""
        assert self._last is not None
        step = np.hypot(*(stations - self._last).T)
        cells = np.floor((self._last - self._origin) / self.tile).astype(np.intp)
        cells = np.clip(cells, 0, np.array(self._shape) - 1)  # a station beyond the edge is farther still
        moves = np.zeros(self._shape)
        np.maximum.at(moves, (cells[:, 0], cells[:, 1]), step)
        nearby = ndimage.maximum_filter(moves, size=2 * RINGS + 1, mode='constant', cval=0.0).ravel()[self._cell]
        bound = np.minimum(self._bound - nearby, RINGS * self.tile - float(step.max())) - self.slack
        a = self._near
        dx, dy = self.pts[:, 0] - stations[a, 0], self.pts[:, 1] - stations[a, 1]
        d = np.sqrt(dx * dx + dy * dy)
        ok = d * (1.0 + SLACK) < bound
        self._bound[ok] = bound[ok]
        return d, np.flatnonzero(~ok)

    def _query(self, stations: NDArray[np.float64], todo: NDArray[np.intp], d: NDArray[np.float64]) -> None:
        """The tree's nearest two stations of the points ``todo``: their answers into d, their state renewed."""
        self.queried += todo.size
        tree = cKDTree(stations)
        with finish_then_interrupt():
            dk, ik = tree.query(self.pts[todo], k=2, workers=-1)
        d[todo], self._near[todo], self._bound[todo] = dk[:, 0], ik[:, 0], dk[:, 1]
        tie = np.flatnonzero(~(dk[:, 0] < dk[:, 1]))  # the tree's own choice between equals decides
        if tie.size:
            d[todo[tie]], self._near[todo[tie]] = nearest(stations, self.pts[todo[tie]], self.reach)
