"""Each point's nearest station, for fixed points and stations that move a little each step.

:func:`nearest` is scipy's KD-tree query. :class:`Tracker` gives the same answers, bit for bit
(distances and indices, ties included), for the relaxation's many steps over the same points,
but queries the tree again only for the points whose answer it cannot prove. It keeps, for each
point, its nearest station a and a lower bound B on its distance to every other station. After
a step, the stations within RINGS tiles of the point have moved at most Δ and the others were at
least RINGS tiles away, so every other station is at least min(B − Δ, RINGS·tile − max move)
away: a nearer than that is still the point's one nearest station, and that bound is its new B.
A point not proved is queried for its nearest two stations within ``reach`` (B: the second's
distance, or ``reach`` when the second lies beyond it: a quicker search, and a bound adaptive's
trackers lose nothing by, as their RINGS·tile is reach), and again without the cut-off when even
its nearest lies beyond.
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
        self._whole = False

    def __call__(
        self, stations: NDArray[np.float64], idx: NDArray[np.intp] | None = None
    ) -> tuple[NDArray[np.float64], NDArray[np.intp]]:
        """Distance to and index of the nearest station of each point (of ``pts[idx]`` if given), as
        ``nearest(stations, pts[idx], reach)``; a point left out of a step is queried when next asked."""
        stations = np.array(stations, dtype=np.float64)
        sel = slice(None) if idx is None else np.asarray(idx, dtype=np.intp)
        count = len(self.pts) if idx is None else len(sel)
        if len(stations) < 2 or count == 0:
            self._last = None
            return nearest(stations, self.pts[sel], self.reach)
        if self._last is None or self._last.shape != stations.shape:
            n = len(self.pts)
            self._near = np.zeros(n, dtype=np.intp)  # each point's nearest station
            self._bound = np.zeros(n)  # B: every other station is at least this far
            self._stamp = np.full(n, -1, dtype=np.intp)  # the last step that asked for the point
            self._step = 0
            d, todo = np.zeros(count), np.arange(count)
        else:
            d, todo = self._proved(stations, sel)
        if todo.size:
            self._query(stations, sel, todo, d)
        self._stamp[sel] = self._step
        self._step += 1
        self._whole = idx is None  # every point's stamp is the last step's
        self._last = stations
        return d, self._near[sel].copy()

    def _proved(
        self, stations: NDArray[np.float64], sel: slice | NDArray[np.intp]
    ) -> tuple[NDArray[np.float64], NDArray[np.intp]]:
        """Distances of the points ``sel`` (those whose nearest is proved get their bounds
        renewed), and the positions in ``sel`` of the points left."""
        assert self._last is not None
        step = np.hypot(*(stations - self._last).T)
        cells = np.floor((self._last - self._origin) / self.tile).astype(np.intp)
        cells = np.clip(cells, 0, np.array(self._shape) - 1)  # a station beyond the edge is farther still
        moves = np.zeros(self._shape)
        np.maximum.at(moves, (cells[:, 0], cells[:, 1]), step)
        nearby = ndimage.maximum_filter(moves, size=2 * RINGS + 1, mode='constant', cval=0.0).ravel()
        # the per-point arithmetic in place, into two buffers: the same floats as the plain expressions
        bound = np.take(nearby, self._cell[sel])
        np.subtract(self._bound[sel], bound, out=bound)
        np.minimum(bound, RINGS * self.tile - float(step.max()), out=bound)
        bound -= self.slack
        a = self._near[sel]
        d = np.take(np.ascontiguousarray(stations[:, 0]), a)
        np.subtract(self.pts[:, 0][sel], d, out=d)  # dx
        d *= d
        dy = np.take(np.ascontiguousarray(stations[:, 1]), a)
        np.subtract(self.pts[:, 1][sel], dy, out=dy)
        dy *= dy
        d += dy
        np.sqrt(d, out=d)  # √(dx·dx + dy·dy)
        ok = np.less(np.multiply(d, 1.0 + SLACK, out=dy), bound)
        if not self._whole:  # bounds kept up to the last step (every point's if the last step asked them all)
            ok &= self._stamp[sel] == self._step - 1
        if isinstance(sel, slice):
            np.copyto(self._bound, bound, where=ok)
        else:
            self._bound[sel[ok]] = bound[ok]
        return d, np.flatnonzero(~ok)

    def _query(
        self,
        stations: NDArray[np.float64],
        sel: slice | NDArray[np.intp],
        todo: NDArray[np.intp],
        d: NDArray[np.float64],
    ) -> None:
        """The tree's nearest two stations of the points ``sel[todo]``: their answers into d, their state renewed."""
        self.queried += todo.size
        at = _within(sel, todo)
        tree = cKDTree(stations)
        pts = self.pts[at]
        with finish_then_interrupt():
            dk, ik = tree.query(pts, k=2, workers=-1, distance_upper_bound=self.reach)
            far = np.flatnonzero(~np.isfinite(dk[:, 0]))  # no station within reach: searched again without
            if far.size:
                dk[far], ik[far] = tree.query(pts[far], k=2, workers=-1)
        # a second station beyond reach is not returned (inf): every other is at least reach away (less a hair)
        np.minimum(dk[:, 1], self.reach * (1.0 - SLACK), out=dk[:, 1], where=~np.isfinite(dk[:, 1]))
        d[todo], self._near[at], self._bound[at] = dk[:, 0], ik[:, 0], dk[:, 1]
        tie = np.flatnonzero(~(dk[:, 0] < dk[:, 1]))  # the tree's own choice between equals decides
        if tie.size:
            d[todo[tie]], self._near[at[tie]] = nearest(stations, self.pts[at[tie]], self.reach)


def _within(sel: slice | NDArray[np.intp], positions: NDArray[np.intp]) -> NDArray[np.intp]:
    """Indices into the points of the ``positions`` in the selection ``sel`` (all points, or an index array)."""
    return positions if isinstance(sel, slice) else sel[positions]
