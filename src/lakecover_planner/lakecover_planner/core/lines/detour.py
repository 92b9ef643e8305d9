"""Detours: holidays the nudges leave, seen by splicing a Dubins detour into the path.

A repair run after the sweep drives to every holiday from wherever the sweep ended; but the
path already passes close to most of them (a ring's or a turn's swath just misses a cell at
the shore), and a cell is seen from any point within its footprint radius r, not only from
the cell itself. So the stretch of path around the sample nearest the worst-missed cell is
replaced by two Dubins pieces, pose before → P → pose after, where P lies on the way from
the cell to the path, ``REACH`` · r short of the cell (the first of those on navigable water),
and the heading at P is the path's own there or turned by one of ``TURNS``. Candidates are
tried cheapest first (length gained over the stretch they replace, at most
``LIMIT_LOOPS`` · 2πρ + ``LIMIT_FOOTPRINTS`` · r_max); one is kept only where it stays on
navigable water, bends no tighter than ρ at its joins either, sees the cell and loses no cell
the path saw. What no detour reaches is left to repair runs. Stretches replaced never overlap.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy import ndimage
from scipy.spatial import cKDTree

from lakecover_planner.core.lines import polyline
from lakecover_planner.core.lines.dubins import shortest_path
from lakecover_planner.core.lines.nudge import cells_seen, sees_cells
from lakecover_planner.core.lines.sweep import SAMPLES_PER_CELL
from lakecover_planner.core.lines.tour import chords_on_water
from lakecover_planner.core.survey import Survey

WINDOWS = (0.0, 0.5, 1.0, 1.5, 2.0, 3.0, 4.0, 6.0)  # half lengths of the stretch replaced, in turning radii
TURNS = (0.0, math.pi / 9, -math.pi / 9, 2 * math.pi / 9, -2 * math.pi / 9)  # heading at P, from the path's ...
HEADINGS = 8  # ... or any of this many directions (a loop out to P and back)
REACH = (0.95, 0.7, 0.4, 0.0)  # P lies this share of the cell's footprint radius from it, toward the path
TRIES = 40  # candidates checked (cheapest first) per cell
PER_HOLIDAY = 6  # detours tried per holiday
LIMIT_LOOPS = 1.0  # a detour may add at most this many loops (2πρ) ...
LIMIT_FOOTPRINTS = 2.0  # ... plus this many of the largest footprint radius


@dataclass(frozen=True)
class Splice:
    """Samples ``lo`` and ``hi`` of the path kept, those between replaced by ``inner`` (K×2)."""

    lo: int
    hi: int
    inner: NDArray[np.float64]
    turning: float  # length of the detour on its turning circles


def tangents(xy: NDArray[np.float64]) -> NDArray[np.float64]:
    """Heading (rad) at every sample: the mean of the unit chords in and out (exact on a circle
    sampled evenly), the chord's at the ends."""
    d = np.diff(xy, axis=0)
    u = d / np.maximum(np.hypot(*d.T), 1e-300)[:, None]
    t = np.vstack([u[:1], u[:-1] + u[1:], u[-1:]]) if len(u) > 1 else np.vstack([u, u])
    return np.arctan2(t[:, 1], t[:, 0])


def detours(
    survey: Survey,
    nav: NDArray[np.bool_],
    xy: NDArray[np.float64],
    radius: float,
    step: float,
    seen: NDArray[np.bool_],
) -> tuple[NDArray[np.float64], NDArray[np.intp], float, int, NDArray[np.bool_]]:
    """The path (N×2 samples at most ``step`` apart) with detours to the holidays it leaves
    (see the module text): the new samples, for each the index of the sample it was (−1 for
    a detour's), the detours' turning length, how many were made and the cells seen then."""
    seen = seen.copy()
    labels, n = ndimage.label(survey.surveyed & ~seen, structure=np.ones((3, 3), dtype=bool))
    if n == 0 or len(xy) < 2:
        return xy, np.arange(len(xy)), 0.0, 0, seen
    cell = min(abs(survey.bathy.dx), abs(survey.bathy.dy))
    dense, owner = polyline.densify(xy, cell / SAMPLES_PER_CELL)
    state = _State(xy, dense, owner, cKDTree(dense), tangents(xy), polyline.arc_lengths(xy))
    limit = LIMIT_LOOPS * 2 * math.pi * radius + LIMIT_FOOTPRINTS * survey.r_max
    for label, sl in enumerate(ndimage.find_objects(labels), start=1):
        rows, cols = np.nonzero(labels[sl] == label)
        rows, cols = rows + sl[0].start, cols + sl[1].start
        for _ in range(PER_HOLIDAY):
            left = ~seen[rows, cols]
            if not left.any():
                break
            got = _detour(survey, nav, state, rows[left], cols[left], seen, radius, step, limit)
            if got is None:
                break
            state.take(got)
            piece = np.vstack([xy[got.lo], got.inner, xy[got.hi]])
            seen[tuple(cells_seen(survey, piece, piece))] = True
    out, source = state.assembled()
    return out, source, sum(s.turning for s in state.splices), len(state.splices), seen


@dataclass
class _State:
    """The path being detoured: its samples, densified points (and the chord each lies on),
    their tree, headings, arc lengths and the splices taken so far."""

    xy: NDArray[np.float64]
    dense: NDArray[np.float64]
    owner: NDArray[np.intp]
    tree: cKDTree
    yaw: NDArray[np.float64]
    s: NDArray[np.float64]

    def __post_init__(self) -> None:
        self.alive = np.ones(len(self.xy) - 1, dtype=bool)  # chords not replaced
        self.splices: list[Splice] = []

    def take(self, sp: Splice) -> None:
        self.alive[sp.lo : sp.hi] = False
        self.splices.append(sp)

    def assembled(self) -> tuple[NDArray[np.float64], NDArray[np.intp]]:
        parts, source, at = [], [], 0
        for sp in sorted(self.splices, key=lambda p: p.lo):
            parts += [self.xy[at : sp.lo + 1], sp.inner]
            source += [np.arange(at, sp.lo + 1), np.full(len(sp.inner), -1, dtype=np.intp)]
            at = sp.hi
        parts.append(self.xy[at:])
        source.append(np.arange(at, len(self.xy)))
        return np.vstack(parts), np.concatenate(source).astype(np.intp)

    def sees(self, survey: Survey, rows: NDArray[np.intp], cols: NDArray[np.intp]) -> NDArray[np.bool_]:
        """Which cells the path as spliced so far sees (its live chords and the detours)."""
        centres = survey.bathy.centres(rows, cols)
        r = survey.radius[rows, cols] * (1.0 + 1e-9)
        out = np.array(
            [
                bool(self.alive[self.owner[np.asarray(hit, dtype=np.intp)]].any()) if hit else False
                for hit in self.tree.query_ball_point(centres, r)
            ],
            dtype=bool,
        )
        lo, hi = centres.min(axis=0) - survey.r_max, centres.max(axis=0) + survey.r_max
        for sp in self.splices:
            if out.all():
                break
            piece = np.vstack([self.xy[sp.lo], sp.inner, self.xy[sp.hi]])
            if np.any(piece.max(axis=0) < lo) or np.any(piece.min(axis=0) > hi):
                continue  # too far from every cell to see one
            todo = np.flatnonzero(~out)
            out[todo] = sees_cells(survey, piece, rows[todo], cols[todo])
        return out


def _detour(
    survey: Survey,
    nav: NDArray[np.bool_],
    st: _State,
    rows: NDArray[np.intp],
    cols: NDArray[np.intp],
    seen: NDArray[np.bool_],
    radius: float,
    step: float,
    limit: float,
) -> Splice | None:
    """The cheapest allowed detour to the worst-missed of the cells, or None."""
    centres = survey.bathy.centres(rows, cols)
    dist, idx = st.tree.query(centres)
    r_cells = survey.radius[rows, cols]
    w = int(np.argmax(dist - r_cells))
    c, r, q = centres[w], float(r_cells[w]), st.dense[idx[w]]
    m = int(st.owner[idx[w]])
    i = m if np.hypot(*(st.xy[m] - q)) <= np.hypot(*(st.xy[min(m + 1, len(st.xy) - 1)] - q)) else m + 1
    u = (q - c) / max(float(np.hypot(*(q - c))), 1e-300)
    spots = [c + f * r * u for f in REACH]
    spots = [p for p in spots if survey.over_water(p[None, :], nav)[0]][:1]
    if not spots:
        return None
    p = spots[0]
    last = len(st.xy) - 1
    cands = []
    for half in WINDOWS:
        lo = int(np.searchsorted(st.s, st.s[i] - half * radius, side='right')) - 1
        hi = int(np.searchsorted(st.s, st.s[i] + half * radius, side='left'))
        lo, hi = max(lo, 0), min(hi, last)
        lo, hi = min(lo, max(i - 1, 0)), max(hi, min(i + 1, last))
        if hi - lo < 2 or not st.alive[lo:hi].all():
            continue
        a = (float(st.xy[lo, 0]), float(st.xy[lo, 1]), float(st.yaw[lo]))
        b = (float(st.xy[hi, 0]), float(st.xy[hi, 1]), float(st.yaw[hi]))
        for yaw in [st.yaw[i] + turn for turn in TURNS] + [2 * math.pi * k / HEADINGS for k in range(HEADINGS)]:
            v = (float(p[0]), float(p[1]), float(yaw))
            one, two = shortest_path(a, v, radius), shortest_path(v, b, radius)
            cost = one.length + two.length - float(st.s[hi] - st.s[lo])
            if cost <= limit:
                cands.append((cost, lo, hi, one, two))
    cands.sort(key=lambda t: t[0])
    for _, lo, hi, one, two in cands[:TRIES]:
        poses = np.vstack([one.sample(step), two.sample(step)[1:]])
        inner = poses[1:-1, :2]
        piece = np.vstack([st.xy[lo], inner, st.xy[hi]])
        around = np.vstack([st.xy[max(lo - 2, 0) : lo], piece, st.xy[hi + 1 : hi + 3]])
        bends = polyline.bend_radii(around)
        if len(bends) and float(bends.min()) < radius * (1.0 - 1e-9):
            continue
        if not chords_on_water(survey, nav, piece).all():
            continue
        if not sees_cells(survey, piece, rows[w : w + 1], cols[w : w + 1])[0]:
            continue
        if not _keeps_seen(survey, st, lo, hi, piece, seen):
            continue
        return Splice(lo, hi, inner, one.turning_length + two.turning_length)
    return None


def _keeps_seen(
    survey: Survey, st: _State, lo: int, hi: int, piece: NDArray[np.float64], seen: NDArray[np.bool_]
) -> bool:
    """Whether every seen cell the stretch [lo, hi] sees is still seen with ``piece`` in its place."""
    old = st.xy[lo : hi + 1]
    rows, cols = cells_seen(survey, old, old)
    keep = seen[rows, cols]
    rows, cols = rows[keep], cols[keep]
    if len(rows) == 0:
        return True
    ok = sees_cells(survey, piece, rows, cols)
    if ok.all():
        return True
    todo = np.flatnonzero(~ok)
    st.alive[lo:hi] = False
    try:
        return bool(st.sees(survey, rows[todo], cols[todo]).all())
    finally:
        st.alive[lo:hi] = True
