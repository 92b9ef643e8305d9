"""Coverage between cell centres: the points of a k×k sub-grid of every surveyed cell.

A plan that sees every cell centre can leave slivers unseen between footprints, at the cell
corners (holidays). Here the bed is also judged at the points of a k×k sub-grid inside every
surveyed cell (pitch 1/k cell) and at its centre, with the footprint radius at each point
interpolated bilinearly between the radii of the cell centres around it (over the surveyed
ones only). As at the centres, a point p is seen from station s iff |p − s| ≤ r(p), the radius
at the seen point. The search keeps how many stations see each point (:meth:`Judged.counts`,
updated as a station moves), so whether another station sees a point is a look-up.

Where footprints span few cells, a plan made to see cell centres leaves wide gaps between them
that no move closes; there the stations are placed on a grid f× finer (:func:`finer`,
:func:`refined`: with f = k its cell centres are the sub-grid points).

:func:`hold_between` takes a plan that sees every centre and moves stations to see as many
sub-grid points as it can, while every point a station alone sees stays seen:

1. moves: each station near an unseen point takes the shift (≤ MOVE_REACH cells) that lets it
   see the most unseen points near it while it keeps every point only it sees (the point nearest
   it in an intersection of discs: :func:`.discs.nearest_in_discs`, exact);
2. pair moves: a station A is moved onto an unseen point, and a neighbour B takes over, with
   its own move, what only A saw and A now misses;
3. rounds from a shaken plan: the stations are refined (adaptive.refine) on all the judged
   points, which opens a few holes and closes more, and 1–2 are repeated; a centre the moves
   cannot bring back gets a station; the round is kept when it leaves fewer points unseen and
   adds at most ROUND_EXTRA of the stations.

Plans of more than FULL_SEARCH_POINTS judged points get one pass of moves (1) only, no pair moves
or shaken rounds. On the 1 M-cell bench case (17 M points, runs under load) the full search took
895 s and 1.5 GB: the first settle 213 s (unseen points 46,639 → 13,311), then each shaken round
a refine on all the points (35 s, +0.8 GB) and a settle of 266 s (round 1: → 7,971). One pass of
moves took 50 s (→ 20,840); two more passes of moves gained 4,664 points in 57 s. (Figures taken
before the counts were kept: since, the same pass and its checks take 24–28 s, with identical
stations; about two thirds of that was :func:`.discs.nearest_in_discs`, some 61,000 calls, of which
the trials :func:`.discs.clashes` proves empty beforehand are now skipped: 38,000 calls, 15–18 s of CPU;
since the pass looks only at the points near each footprint's rim, and only at stations with an
unseen point in reach, 17–18 s of CPU with the judged radii and counts (under load), same stations.)

It is a local search, not a proof: what it cannot reach stays unseen and is counted
(:meth:`Judged.unseen`, and ``subgrid_coverage`` in the report).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import replace

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from lakecover_planner.core.bathymetry import Bathymetry
from lakecover_planner.core.coverage import n_star, window_slices
from lakecover_planner.core.stations.discs import clashes, nearest_in_discs
from lakecover_planner.core.survey import Survey

POINTS_MAX = 20_000_000  # judged points beyond which plans are judged at cell centres only (time, memory)
RADII_CELLS = 16_384  # cells whose judged radii are interpolated together (a block that stays in cache)
DYADIC_MAX = 2**20  # denominator of an offset up to which row + offset is exact (for rows below 2^32)
COUNT_BATCH = 1000  # stations whose seen points are counted together (memory)
FULL_SEARCH_POINTS = 4_000_000  # judged points beyond which the search makes moves only (time, memory)
CELLS_PER_STATION = 100  # surveyed cells per N* station below which stations are placed on a finer grid
FINE_CELLS_MAX = 2_000_000  # cells of that finer grid, at most (time, memory)
RIM = 1.0 + 1e-9  # points exactly on a footprint's rim count as seen (as in coverage.seen_by)
MOVE_REACH = 1.0  # cells: how far one move may shift a station along each axis
MOVE_GAPS = 8  # unseen points one move tries to take, nearest to being seen first
MOVE_PASSES = 3
SHIFT_SLACKS = (0.01, 0.0025, 1e-6)  # cells a moved station keeps inside each rim it must hold: the most it can
WINDOW_SHRINKS = 3  # times the window of a station's seeable points is shrunk to the radii in it
PAIR_TRIES = 3  # stations tried as A, and as B for each A, in a pair move
ROUNDS = 3  # shaken rounds after the first
STEPS = MOVE_PASSES + ROUNDS * (1 + MOVE_PASSES)  # progress steps of hold_between
REFINE_ITERATIONS = 20
ROUND_EXTRA = 0.005  # stations a shaken round may add on cell centres, as a fraction of the plan


def applies(survey: Survey) -> bool:
    """Whether the survey's plans are judged at sub-grid points: a sub-grid of 2×2 or finer and at
    most POINTS_MAX judged points (17 a cell at k = 4: 1.18 M cells). The search keeps every judged
    point's radius (8 bytes) and its moves grow with the plan, so larger plans are judged at the cell
    centres only, and the report's criterion says so."""
    k = survey.subgrid
    return k >= 2 and int(survey.surveyed.sum()) * len(offsets(k)) <= POINTS_MAX


def finer(survey: Survey) -> int:
    """How many times finer a grid the stations of a sub-grid plan are placed on (1: the survey's own).

    Where footprints span few cells, a plan that sees every cell centre leaves wide gaps between
    them (on the reservoir bench 6 % of the sub-grid points, with fewer stations than N*), which
    moves cannot close. There the grid is split f×f, f ≤ k the smallest giving at least
    CELLS_PER_STATION cells per N* station, within FINE_CELLS_MAX cells."""
    k = survey.subgrid
    cells = int(survey.surveyed.sum())
    per_station = cells / max(n_star(survey), 1e-300)
    f = 1
    while f < k and f * f * per_station < CELLS_PER_STATION and (f + 1) ** 2 * cells <= FINE_CELLS_MAX:
        f += 1
    return f


def refined(survey: Survey, f: int) -> Survey:
    """``survey`` on a grid f× finer: every cell split f×f, the parts taking its masks and the footprint
    radius :func:`interpolate` gives at their centres (as the judged points do), with no sub-grid."""
    b = survey.bathy
    split = (np.arange(f) + 0.5) / f - 0.5

    def spread(mask: NDArray[np.bool_] | None) -> NDArray[np.bool_] | None:
        return None if mask is None else np.repeat(np.repeat(mask, f, axis=0), f, axis=1)

    surveyed = spread(survey.surveyed)
    assert surveyed is not None
    fr, fc = np.nonzero(surveyed)
    radius = np.full(surveyed.shape, np.nan)
    radius[fr, fc] = interpolate(survey.radius, fr // f + split[fr % f], fc // f + split[fc % f])
    depth = np.repeat(np.repeat(b.depth, f, axis=0), f, axis=1)
    fine = Bathymetry(depth, b.x0 + b.dx * split[0], b.y0 + b.dy * split[0], b.dx / f, b.dy / f, b.crs, b.name, b.units)
    return replace(
        survey,
        bathy=fine,
        radius=radius,
        surveyed=surveyed,
        navigable=spread(survey.navigable),
        reachable=spread(survey.reachable),
        unreachable_surveyed=spread(survey.unreachable_surveyed),
        raised=spread(survey.raised),
        subgrid=0,
    )


def offsets(k: int) -> NDArray[np.float64]:
    """(row, col) offsets (in cells) of the points judged in a cell: its centre first, then a k×k sub-grid."""
    f = (np.arange(k) + 0.5) / k - 0.5
    fr, fc = np.meshgrid(f, f, indexing='ij')
    grid = np.column_stack([fr.ravel(), fc.ravel()])
    return np.vstack([[0.0, 0.0], grid[np.any(grid != 0.0, axis=1)]])


def interpolate(radius: NDArray[np.float64], fr: NDArray[np.float64], fc: NDArray[np.float64]) -> NDArray[np.float64]:
    """Bilinear interpolation of ``radius`` at fractional (row, col), over its finite neighbours only
    (weights renormalised), so a point of a surveyed cell never takes a radius from land."""
    return _bilinear(_padded(radius), radius.shape, fr, fc)


def _padded(radius: NDArray[np.float64]) -> NDArray[np.float64]:
    """``radius`` with a border of NaN (off the grid is no neighbour), flat."""
    rows, cols = radius.shape
    padded = np.full((rows + 2, cols + 2), np.nan)
    padded[1:-1, 1:-1] = radius
    return padded.ravel()


def _bilinear(
    flat: NDArray[np.float64], shape: tuple[int, int], fr: NDArray[np.float64], fc: NDArray[np.float64]
) -> NDArray[np.float64]:
    """:func:`interpolate` on the :func:`_padded` radii of a grid of ``shape``."""
    rows, cols = shape
    r0, c0 = np.floor(fr).astype(np.intp), np.floor(fc).astype(np.intp)
    tr, tc = fr - r0, fc - c0
    total = np.zeros(fr.shape)
    weight = np.zeros(fr.shape)
    for dr, dc, w in ((0, 0, (1 - tr) * (1 - tc)), (1, 0, tr * (1 - tc)), (0, 1, (1 - tr) * tc), (1, 1, tr * tc)):
        v = flat[np.clip(r0 + (1 + dr), 0, rows + 1) * (cols + 2) + np.clip(c0 + (1 + dc), 0, cols + 1)]
        ok = np.isfinite(v) & (w > 0)
        total += np.where(ok, w * v, 0.0)
        weight += np.where(ok, w, 0.0)
    return total / weight


def _subgrid_radii(
    radius: NDArray[np.float64], rows: NDArray[np.intp], cols: NDArray[np.intp], offsets: NDArray[np.float64]
) -> NDArray[np.float64]:
    """:func:`interpolate` of ``radius`` at every cell (rows, cols) + offset (|offset| < 1), the same
    floats: within a cell the bilinear weights are the same at every cell, and the neighbours are
    the cell's 3×3, so those are looked up once per block of RADII_CELLS cells (and zero stands for
    a neighbour that is not finite, so each term is a product and a sum). That holds where row +
    offset is exact in floats (an offset of a power-of-two denominator: k = 2, 4, 8, ...); other
    sub-grids are interpolated point by point."""
    flat, width = _padded(radius), radius.shape[1] + 2
    out = np.empty((rows.size, len(offsets)))
    if any(float(v).as_integer_ratio()[1] > DYADIC_MAX for v in offsets.ravel()):
        for b0 in range(0, rows.size, RADII_CELLS):
            rr, cc = rows[b0 : b0 + RADII_CELLS], cols[b0 : b0 + RADII_CELLS]
            for j, (fr, fc) in enumerate(offsets):
                out[b0 : b0 + RADII_CELLS, j] = _bilinear(flat, radius.shape, rr + fr, cc + fc)
        return out
    terms = []  # per offset: (neighbour (dr, dc), weight) of each bilinear term, in _bilinear's order
    for fr, fc in offsets:
        r0, c0 = math.floor(fr), math.floor(fc)
        tr, tc = fr - r0, fc - c0
        four = ((0, 0, (1 - tr) * (1 - tc)), (1, 0, tr * (1 - tc)), (0, 1, (1 - tr) * tc), (1, 1, tr * tc))
        terms.append([((r0 + dr, c0 + dc), w) for dr, dc, w in four if w > 0])
    for b0 in range(0, rows.size, RADII_CELLS):  # a block at a time: no second copy of them all
        base = (rows[b0 : b0 + RADII_CELLS] + 1) * width + (cols[b0 : b0 + RADII_CELLS] + 1)
        value, finite = {}, {}
        for dr, dc in {n for term in terms for n, _ in term}:
            v = flat[base + dr * width + dc]
            finite[dr, dc] = np.isfinite(v).astype(np.float64)
            value[dr, dc] = np.where(finite[dr, dc] > 0, v, 0.0)
        for j, term in enumerate(terms):
            total, weight = np.zeros(base.size), np.zeros(base.size)
            for n, w in term:
                total += w * value[n]
                weight += w * finite[n]
            out[b0 : b0 + RADII_CELLS, j] = total / weight
    return out


class Judged:
    """The judged points of a survey's cells (centre first, then the k×k sub-grid), with their
    radii computed once."""

    def __init__(self, survey: Survey, k: int) -> None:
        self.survey, self.k = survey, k
        self.offsets = offsets(k)
        self.cell = max(abs(survey.bathy.dx), abs(survey.bathy.dy))
        self.cells = np.flatnonzero(survey.surveyed)
        self.index = np.full(survey.surveyed.size, -1, dtype=np.intp)
        self.index[self.cells] = np.arange(self.cells.size)
        rows, cols = np.unravel_index(self.cells, survey.surveyed.shape)
        self.radii = _subgrid_radii(survey.radius, rows, cols, self.offsets)  # surveyed cells × offsets
        self.cell_reach = np.zeros(survey.surveyed.shape)  # each cell's largest judged radius (0: not surveyed)
        self.cell_reach.ravel()[self.cells] = self.radii.max(axis=1)
        self.cell_least = np.zeros(survey.surveyed.shape)  # and its least (0: not surveyed)
        self.cell_least.ravel()[self.cells] = self.radii.min(axis=1)
        b = survey.bathy  # the farthest judged point from its cell's centre, with a hair to spare
        self.spread = float(np.max(np.hypot(self.offsets[:, 0] * b.dy, self.offsets[:, 1] * b.dx))) + 1e-9 * self.cell

    @property
    def count(self) -> int:
        return self.radii.size

    def points(self, cells: NDArray[np.intp]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """The judged points of some surveyed cells (flat indices): (x, y) and radii, cell by cell."""
        rows, cols = np.unravel_index(cells, self.survey.surveyed.shape)
        fr = (rows[:, None] + self.offsets[None, :, 0]).ravel()
        fc = (cols[:, None] + self.offsets[None, :, 1]).ravel()
        return self.survey.bathy.centres(fr, fc), self.radii[self.index[cells]].ravel()

    def near(
        self, x: float, y: float, slack: float, band: float | None = None
    ) -> tuple[NDArray[np.intp], NDArray[np.float64], NDArray[np.float64], float]:
        """The judged points a station within ``slack`` of (x, y) could see (|p − (x, y)| ≤ r_p·RIM +
        slack, with a hair to spare): their flat indices into cells × offsets, (x, y), radii, and the
        largest radius of the cells looked at (:meth:`window`). ``band``: only those less than ``band``
        (with a hair) inside their rim, r_p − |p − (x, y)| < band: a move of at most ``band`` changes
        whether no other point is seen. Cells that cannot hold such a point are not looked at."""
        survey, b = self.survey, self.survey.bathy
        rs, cs, local = self.window(x, y, slack)
        rr, cc = np.nonzero(survey.surveyed[rs, cs])
        rr += rs.start
        cc += cs.start
        flat = rr * survey.surveyed.shape[1] + cc
        bound = slack * (1.0 + 1e-9) + 1e-12 * self.cell
        centre = np.hypot(b.x0 + cc * b.dx - x, b.y0 + rr * b.dy - y)
        some = centre <= self.cell_reach.ravel()[flat] * RIM + bound + self.spread  # cells a point of may be kept
        if band is not None:
            inner = band * (1.0 + 1e-9) + 1e-12 * self.cell
            some &= centre + self.spread >= self.cell_least.ravel()[flat] - inner
        flat = flat[some]
        pts, r = self.points(flat)
        idx = (self.index[flat][:, None] * len(self.offsets) + np.arange(len(self.offsets))).ravel()
        d = np.hypot(pts[:, 0] - x, pts[:, 1] - y)
        keep = d <= r * RIM + bound
        if band is not None:
            keep &= r - d < inner
        return idx[keep], pts[keep], r[keep], local

    def counts(self, stations: NDArray[np.float64]) -> NDArray[np.int16] | NDArray[np.int32]:
        """How many of ``stations`` see each judged point (cells × offsets), as :meth:`near` finds:
        every station paired with the surveyed cells of its :meth:`window`, COUNT_BATCH stations
        at a time. A cell whose centre is within its least radius less :attr:`spread` has every
        point seen, one beyond its largest radius plus that none; only the others are checked
        point by point (the points as :meth:`points` computes them)."""
        stations = np.asarray(stations, dtype=np.float64).reshape(-1, 2)
        out = np.zeros((self.cells.size, len(self.offsets)), dtype=count_type(len(stations)))
        b, width = self.survey.bathy, self.survey.surveyed.shape[1]
        for b0 in range(0, len(stations), COUNT_BATCH):
            part = stations[b0 : b0 + COUNT_BATCH]
            windows = (self.window(float(x), float(y), 0.0) for x, y in part)
            box = np.array([[rs.start, rs.stop, cs.start, cs.stop] for rs, cs, _ in windows])
            nc = box[:, 3] - box[:, 2]
            size = (box[:, 1] - box[:, 0]) * nc
            owner = np.repeat(np.arange(len(part)), size)
            t = np.arange(int(size.sum())) - np.repeat(np.cumsum(size) - size, size)
            rows = box[owner, 0] + t // nc[owner]
            cols = box[owner, 2] + t % nc[owner]
            pos = self.index[rows * width + cols]
            sx, sy = part[owner, 0], part[owner, 1]
            centre = np.hypot(b.x0 + cols * b.dx - sx, b.y0 + rows * b.dy - sy)
            reach = np.where(pos >= 0, self.cell_reach.ravel()[rows * width + cols], -np.inf)
            some = centre <= reach * RIM + self.spread  # may see a point of the cell (a surveyed one)
            every = some & (centre + self.spread <= self.cell_least.ravel()[rows * width + cols])
            if every.any():
                whole = pos[every]
                first = int(whole.min())
                span = int(whole.max()) + 1 - first
                out[first : first + span] += np.bincount(whole - first, minlength=span).astype(out.dtype)[:, None]
            check = some & ~every
            owner, rows, cols, pos, sx, sy = (v[check] for v in (owner, rows, cols, pos, sx, sy))
            if pos.size == 0:
                continue
            first = int(pos.min())
            span = int(pos.max()) + 1 - first
            for j, (fr, fc) in enumerate(self.offsets):
                x, y = b.x0 + (cols + fc) * b.dx, b.y0 + (rows + fr) * b.dy
                seen = np.hypot(x - sx, y - sy) <= self.radii[pos, j] * RIM
                out[first : first + span, j] += np.bincount(pos[seen] - first, minlength=span).astype(out.dtype)
        return out

    def at(self, miss: NDArray[np.bool_]) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.bool_]]:
        """The points flagged in ``miss`` (surveyed cells × offsets): (x, y), radius, and whether
        each is a cell centre."""
        j, o = np.nonzero(miss)
        rows, cols = np.unravel_index(self.cells[j], self.survey.surveyed.shape)
        xy = self.survey.bathy.centres(rows + self.offsets[o, 0], cols + self.offsets[o, 1])
        return xy.reshape(-1, 2), self.radii[j, o], o == 0

    def unseen(
        self, stations: NDArray[np.float64]
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.bool_]]:
        """The judged points no station sees: (x, y), radius, and whether each is a cell centre."""
        return self.at(self.counts(stations) == 0)

    def window(self, x: float, y: float, slack: float) -> tuple[slice, slice, float]:
        """Row and column slices holding every judged point a station within ``slack`` of (x, y)
        could see (|p − (x, y)| ≤ r_p + slack), and the largest radius in them. The window shrinks
        from the survey's largest radius to the largest in the window, while that is smaller: a
        point outside the smaller window is farther than that radius (plus slack), so none is lost."""
        survey = self.survey
        reach = survey.r_max + slack
        for _ in range(WINDOW_SHRINKS):
            rs, cs = window_slices(survey, x, y, reach)
            local = float(self.cell_reach[rs, cs].max(initial=0.0))
            if local + slack >= reach:
                break
            reach = local + slack
        rs, cs = window_slices(survey, x, y, reach)
        return rs, cs, float(self.cell_reach[rs, cs].max(initial=0.0))

    def coverage(self, stations: NDArray[np.float64]) -> float:
        """Fraction of the judged points seen."""
        return 1.0 - len(self.unseen(stations)[1]) / self.count


class _Plan:
    """Stations being moved, with how many of them see each judged point, kept as they move."""

    def __init__(self, judged: Judged, stations: NDArray[np.float64]) -> None:
        self.judged, self.survey, self.k = judged, judged.survey, judged.k
        self.xy = np.array(stations, dtype=np.float64).reshape(-1, 2)
        self.cell = judged.cell
        self.seen = judged.counts(self.xy)  # cells × offsets: stations seeing each point

    def put(
        self,
        i: int,
        xy: NDArray[np.float64],
        near: tuple[NDArray[np.intp], NDArray[np.float64], NDArray[np.float64]] | None = None,
    ) -> None:
        """Station ``i`` moved to ``xy``; ``near``: the points (:meth:`Judged.near`) of where it was or
        where it goes, with a slack of the move's length or more, if already at hand."""
        old = self.xy[i].copy()
        new = np.array(xy, dtype=np.float64)
        if near is None:
            near = self.judged.near(float(old[0]), float(old[1]), float(np.hypot(*(new - old))))[:3]
        idx, pts, r = near
        flat = self.seen.ravel()
        flat[idx[np.hypot(pts[:, 0] - old[0], pts[:, 1] - old[1]) <= r * RIM]] -= 1
        flat[idx[np.hypot(pts[:, 0] - new[0], pts[:, 1] - new[1]) <= r * RIM]] += 1
        self.xy[i] = new

    def add(self, stations: NDArray[np.float64]) -> None:
        """Stations added to the plan."""
        self.xy = np.vstack([self.xy, np.asarray(stations, dtype=np.float64).reshape(-1, 2)])
        self.seen = self.seen.astype(count_type(len(self.xy)), copy=False)
        self.seen += self.judged.counts(stations)

    def unseen(self) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.bool_]]:
        """The judged points no station sees (as :meth:`Judged.unseen`)."""
        return self.judged.at(self.seen == 0)

    def around(
        self, i: int, slack: float
    ) -> tuple[
        NDArray[np.float64],
        NDArray[np.float64],
        NDArray[np.bool_],
        tuple[NDArray[np.intp], NDArray[np.float64], NDArray[np.float64]],
    ]:
        """Points station ``i`` could see from within ``slack`` of where it is (|p − s| ≤ r_p + slack),
        their radii, whether another station sees them, and the points for :meth:`put` of a move
        within ``slack``; only those less than ``slack`` inside their rim (:meth:`Judged.near`): a move
        of ``slack`` at most leaves the others seen, and what only station ``i`` sees among them holds."""
        x, y = self.xy[i]
        idx, pts, r, _ = self.judged.near(float(x), float(y), slack, band=slack)
        d = np.hypot(pts[:, 0] - x, pts[:, 1] - y)
        other = self.seen.ravel()[idx] - (d <= r * RIM) > 0
        keep = d <= r + slack
        return pts[keep], r[keep], other[keep], (idx, pts, r)

    def move(self, i: int) -> int:
        """Station ``i`` moved (at most MOVE_REACH cells along each axis) so that it sees as many
        unseen points near it as it can while still seeing every point only it sees; returns how
        many it newly sees. Unseen points are taken all at once if possible, else greedily,
        nearest to being seen first, each kept if a shift that sees it and all taken before
        exists; the shift is then the one :meth:`_shift` gives for all those taken.
        """
        cell = self.cell
        reach = MOVE_REACH * cell
        pts, r, other, near = self.around(i, math.sqrt(2.0) * reach)
        s = self.xy[i]
        vec = s - pts
        d = np.hypot(vec[:, 0], vec[:, 1])
        mine = d <= r * RIM
        gaps = np.flatnonzero(~other & ~mine)
        if gaps.size == 0:
            return 0
        needed = np.flatnonzero(mine & ~other & (r - d < math.sqrt(2.0) * reach))
        gaps = gaps[np.argsort(d[gaps] - r[gaps], kind='stable')[:MOVE_GAPS]]
        held = r - SHIFT_SLACKS[-1] * cell  # the discs of the least slack: a shift exists iff they meet
        rows = np.concatenate([needed, gaps])
        box, pair = clashes(s, pts[rows], held[rows], reach, np.arange(len(needed), len(rows)))  # (gap, row)
        least = None if box.any() or pair.any() else nearest_in_discs(s, pts[rows], held[rows], reach)
        if least is not None:  # all of them at once
            taken = [int(g) for g in gaps]
        else:
            taken, point = [], None  # point: one that sees all those taken (least: the nearest s, if known)
            fits = np.ones(len(rows), dtype=bool)  # the rows of the discs needed and taken so far
            fits[len(needed) :] = False
            for k, g in enumerate(gaps):
                fits[len(needed) + k] = True
                if box[k] or pair[k, fits].any():  # no shift sees it (nearest_in_discs would say None)
                    fits[len(needed) + k] = False
                    continue
                rows = np.concatenate([needed, np.asarray([*taken, g], dtype=np.intp)])
                seen = None if point is None else _seeing(point, pts[g], held[g], pts[rows], held[rows], s, reach)
                if seen is not None:
                    least = None  # a point found cheaply, not the one nearest s
                else:
                    seen = nearest_in_discs(s, pts[rows], held[rows], reach)
                    least = least if seen is None else seen
                if seen is not None:
                    taken.append(int(g))
                    point = seen
                else:
                    fits[len(needed) + k] = False
            if not taken:
                return 0
        keep = np.concatenate([needed, np.asarray(taken, dtype=np.intp)])
        shift = self._shift(s, pts[keep], r[keep], least)
        if shift is None:  # the disc search gave up (DISC_ROUNDS) though a trial found a point: no move
            return 0
        new = s + shift
        if not self.survey.over_water(new[None, :])[0]:
            return 0
        if not np.all(np.hypot(*(pts[keep] - new).T) <= r[keep] * RIM):
            return 0
        self.put(i, new, near)
        gaps_all = ~other & ~mine
        return int(np.count_nonzero(np.hypot(*(pts[gaps_all] - new).T) <= r[gaps_all] * RIM))

    def _least(
        self, s: NDArray[np.float64], pts: NDArray[np.float64], r: NDArray[np.float64]
    ) -> NDArray[np.float64] | None:
        """The point nearest s (each axis at most MOVE_REACH cells away) with |x − p| ≤ r_p − t for every
        point at the least slack t of SHIFT_SLACKS; None if there is none (:func:`.discs.nearest_in_discs`:
        exact)."""
        return nearest_in_discs(s, pts, r - SHIFT_SLACKS[-1] * self.cell, MOVE_REACH * self.cell)

    def _shift(
        self,
        s: NDArray[np.float64],
        pts: NDArray[np.float64],
        r: NDArray[np.float64],
        least: NDArray[np.float64] | None,
    ) -> NDArray[np.float64] | None:
        """The smallest shift δ (each axis at most MOVE_REACH cells) with |s + δ − p| ≤ r_p − t for
        every point, at the largest slack t of SHIFT_SLACKS that allows one; ``least``: :meth:`_least`
        of them if at hand (one exists); None if even the least slack finds no point."""
        half = MOVE_REACH * self.cell
        for t in SHIFT_SLACKS[:-1]:  # the discs only shrink as the slack grows
            x = nearest_in_discs(s, pts, r - t * self.cell, half)
            if x is not None:
                return x - s
        if least is None:
            least = self._least(s, pts, r)
        return None if least is None else least - s

    def pair_move(self, g: NDArray[np.float64], rg: float) -> bool:
        """The unseen point ``g`` seen by moving a station A onto it and a neighbour B to take what
        only A saw and now misses (B keeping what only it sees); whether that was done."""
        reach = MOVE_REACH * self.cell
        dist = np.hypot(self.xy[:, 0] - g[0], self.xy[:, 1] - g[1])
        for a in np.argsort(dist, kind='stable')[:PAIR_TRIES]:
            sa = self.xy[a].copy()
            gap = float(dist[a]) - rg * (1.0 - 1e-6)
            if not (0.0 < gap <= reach):
                continue
            new_a = sa + (g - sa) / dist[a] * (gap + 1e-3 * self.cell)
            if not self.survey.over_water(new_a[None, :])[0]:
                continue
            pts, r, other, near_a = self.around(int(a), 2.0 * reach)  # a move of 2 MOVE_REACH at most
            only = ~other & (np.hypot(*(pts - sa).T) <= r * RIM)
            lost = only & (np.hypot(*(pts - new_a).T) > r * RIM)
            self.put(int(a), new_a, near_a)
            if not lost.any():
                return True
            lost_pts, lost_r = pts[lost], r[lost]
            centre = lost_pts.mean(axis=0)
            near = np.hypot(self.xy[:, 0] - centre[0], self.xy[:, 1] - centre[1])
            near[a] = np.inf
            for b in np.argsort(near, kind='stable')[:PAIR_TRIES]:
                sb = self.xy[b]
                if np.any(np.hypot(*(lost_pts - sb).T) - lost_r > math.sqrt(2.0) * reach):
                    continue
                pb, rb, ob, near_b = self.around(int(b), math.sqrt(2.0) * reach)
                db = np.hypot(*(pb - sb).T)
                keep = (db <= rb * RIM) & ~ob & (rb - db < math.sqrt(2.0) * reach)
                pk, rk = np.vstack([pb[keep], lost_pts]), np.concatenate([rb[keep], lost_r])
                least = self._least(sb, pk, rk)
                if least is None:
                    continue
                shift = self._shift(sb, pk, rk, least)  # never None: least is a point
                if shift is not None and self.survey.over_water((sb + shift)[None, :])[0]:
                    self.put(int(b), sb + shift, near_b)
                    return True
            self.put(int(a), sa, near_a)
        return False

    def settle(self, tick: Callable[[int], None]) -> int:
        """Moves, then pair moves on one point of each unseen patch, while they gain (beyond
        FULL_SEARCH_POINTS judged points: one pass of moves only); returns how many judged points are
        left unseen. ``tick(n)`` is told of the passes (MOVE_PASSES)."""
        pairs = self.judged.count <= FULL_SEARCH_POINTS
        passes = MOVE_PASSES if pairs else 1
        move_reach = MOVE_REACH * self.cell
        reach = self.survey.r_max + move_reach
        gaps, radii, _ = self.unseen()
        for done in range(MOVE_PASSES):
            if done == passes:
                tick(MOVE_PASSES - done)
                break
            if len(gaps) == 0:
                tick(MOVE_PASSES - done)
                break
            tick(1)
            before = len(gaps)
            tree = cKDTree(self.xy)
            near = np.unique(np.concatenate(tree.query_ball_point(gaps, reach)).astype(np.intp))
            # only a station with an unseen point within r_p + its move's reach (the gaps of :meth:`move`)
            # can gain; the unseen points only shrink as the stations move, so the others would not move
            gains = np.concatenate(tree.query_ball_point(gaps, radii + (1.0 + 1e-6) * math.sqrt(2.0) * move_reach))
            near = near[np.isin(near, gains.astype(np.intp))]
            for i in near:
                self.move(int(i))
            gaps, radii, _ = self.unseen()
            if pairs:
                for j in _one_per_patch(gaps, self.cell / self.k):
                    self.pair_move(gaps[j], float(radii[j]))
                gaps, radii, _ = self.unseen()
            if len(gaps) >= before:
                tick(MOVE_PASSES - done - 1)
                break
        return len(gaps)

    def see_centres(self, gaps: int) -> int:
        """Pair moves onto the unseen cell centres, and a station on any still unseen (the centre
        criterion holds whatever the sub-grid's); returns the judged points left unseen."""
        if gaps == 0:
            return 0
        xy, radii, centre = self.unseen()
        for g, rg in zip(xy[centre], radii[centre], strict=True):
            self.pair_move(g, float(rg))
        xy, radii, centre = self.unseen()
        if centre.any():
            self.add(self.survey.snap_to_navigable(xy[centre]))
            xy, radii, centre = self.unseen()
        return len(xy)

    def stations(self) -> NDArray[np.float64]:
        return self.xy.copy()


def _seeing(
    point: NDArray[np.float64],
    g: NDArray[np.float64],
    rg: float,
    centres: NDArray[np.float64],
    radii: NDArray[np.float64],
    s: NDArray[np.float64],
    half: float,
) -> NDArray[np.float64] | None:
    """A point within ``half`` of s along each axis and within every disc (centres, radii; (g, rg)
    among them), found cheaply from ``point``: ``point`` itself, else its projection just inside
    (g, rg); None when neither is (which proves nothing). A point found proves the discs and the
    box meet, so :func:`.discs.nearest_in_discs` would find one too."""
    gap = math.hypot(*(point - g))
    if gap > rg:
        if rg <= 0.0:
            return None
        point = g + (point - g) * (rg * (1.0 - 1e-9) / gap)
    inside = np.all(np.abs(point - s) <= half) and np.all(np.hypot(*(centres - point).T) <= radii)
    return point if inside else None


def count_type(stations: int) -> type[np.int16] | type[np.int32]:
    """The integer type that holds how many of ``stations`` see a point."""
    return np.int16 if stations < np.iinfo(np.int16).max else np.int32


def hold_between(
    judged: Judged, stations: NDArray[np.float64], *, advance: Callable[[int], None] | None = None
) -> tuple[NDArray[np.float64], int]:
    """``stations`` moved to see as many judged points (centres and k×k sub-grids) as the local
    search can, every point a station alone sees kept seen (see the module text), and every cell
    centre seen: one the moves do not bring back gets a station (a shaken round may add at most
    ROUND_EXTRA of the stations); and how many judged points they leave unseen. ``advance(n)`` is
    told of the steps done (STEPS in all)."""
    from lakecover_planner.core.stations.adaptive import refine  # adaptive imports this module

    tick = advance or (lambda _n: None)
    survey = judged.survey
    plan = _Plan(judged, stations)
    best_gaps = plan.see_centres(plan.settle(tick))  # a plan placed on a finer grid may miss a centre
    best = plan.stations()
    limit = len(best) + max(1, math.floor(ROUND_EXTRA * len(best)))
    pts = None
    current = best
    for _ in range(ROUNDS):
        tick(1)
        if best_gaps == 0 or judged.count > FULL_SEARCH_POINTS:
            tick(MOVE_PASSES)
            continue
        if pts is None:
            pts = judged.points(judged.cells)[0]
        shaken = refine(survey, current, pts, judged.radii.ravel(), iterations=REFINE_ITERATIONS, tau=1.0)
        plan = _Plan(judged, shaken)
        gaps = plan.see_centres(plan.settle(tick))
        current = plan.stations()
        if gaps < best_gaps and len(current) <= limit:
            best, best_gaps = current, gaps
    return best, best_gaps


def _one_per_patch(pts: NDArray[np.float64], pitch: float) -> NDArray[np.intp]:
    """Index of one point per connected patch of ``pts`` (neighbours within 1.5 pitch): the one
    nearest the patch's centroid."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    if len(pts) == 0:
        return np.zeros(0, dtype=np.intp)
    pairs = cKDTree(pts).query_pairs(1.5 * pitch, output_type='ndarray')
    n = len(pts)
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    count, label = connected_components(graph, directed=False)
    size = np.bincount(label, minlength=count)
    cx = np.bincount(label, pts[:, 0], minlength=count) / size
    cy = np.bincount(label, pts[:, 1], minlength=count) / size
    d = np.hypot(pts[:, 0] - cx[label], pts[:, 1] - cy[label])
    order = np.lexsort((d, label))
    return order[np.r_[True, label[order][1:] != label[order][:-1]]]


def holiday_width(k: int) -> float:
    """Widest disc (cells) that can lie unseen between the points of a k×k sub-grid (pitch 1/k)."""
    return math.sqrt(2.0) / k
