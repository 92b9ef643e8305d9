"""Nudges: small holidays closed by bending the nearest survey line toward them.

Most holidays a sweep leaves are slivers a cell or two wide just beyond a line's swath edge
(where rings were smoothed, or two swaths only just fail to meet). Driving to each of them
after the sweep costs a transit and often a loop; moving the nearest stretch of line toward
the holiday by what it misses (plus ``MARGIN_CELLS``) costs almost nothing. The move is a
raised-cosine bump, wide enough that it bends no tighter than ``1 / (BEND_SHARE · ρ)`` on a
straight line (wider ones are tried too), slid along the line where the holiday lies at its
end so the bump stays on it; it is kept only where the bent path still never bends tighter than ρ, stays
on navigable water and sees the whole holiday. What no bump closes is left to repair runs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy import ndimage
from scipy.spatial import cKDTree

from lakecover_planner.core.lines import polyline
from lakecover_planner.core.lines.sweep import SAMPLES_PER_CELL, swept
from lakecover_planner.core.lines.tour import LINE, chords_on_water
from lakecover_planner.core.survey import Survey

MARGIN_CELLS = 0.1  # a bump reaches this much (cells) further than the holiday's worst miss
BEND_SHARE = 0.5  # on a straight line a bump bends at most this share of the sharpest allowed (1/ρ)
MAX_CELLS = 60  # holidays larger than this are left to repair runs
MAX_MISS_TURN_RADII = 1.0  # ... and so are those the path misses by more than this many ρ
BUMPS_PER_HOLIDAY = 3
ROUNDS = 4  # a bump can open a sliver on the line's other side: look again
WIDEN = (1.0, 2.0, 4.0)  # bump widths tried, in multiples of the narrowest
STRETCH = 1.2  # a chord this much longer than the path spacing gets a sample added at its middle before bending


@dataclass
class Samples:
    """The path samples being nudged: positions, kinds (tour.LINE …) and for each the index of
    the sample it was before nudging (−1 for one added to keep the spacing)."""

    xy: NDArray[np.float64]
    kind: NDArray[np.int8]
    source: NDArray[np.intp]


def nudge(
    survey: Survey,
    nav: NDArray[np.bool_],
    xy: NDArray[np.float64],
    kind: NDArray[np.int8],
    radius: float,
    step: float,
    seen: NDArray[np.bool_] | None = None,
) -> tuple[Samples, int, NDArray[np.bool_]]:
    """The path (N×2, samples of ``kind`` at most ``step`` apart) with bumps on its survey lines
    toward the small holidays it leaves, how many bumps were made, and the cells the bent path
    sees (``seen``: those the path sees now, if known). Only samples on lines move; where a bump
    stretches a chord beyond ``step`` a sample is added on the bump."""
    path = Samples(np.array(xy, dtype=np.float64), np.asarray(kind).copy(), np.arange(len(xy)))
    cell = min(abs(survey.bathy.dx), abs(survey.bathy.dy))
    seen = swept(survey, path.xy) if seen is None else seen.copy()
    made = 0
    for _ in range(ROUNDS):
        labels, n = ndimage.label(survey.surveyed & ~seen, structure=np.ones((3, 3), dtype=bool))
        if n == 0:
            break
        dense, owner = polyline.densify(path.xy, cell / SAMPLES_PER_CELL)
        at = polyline.arc_lengths(path.xy)[owner] + np.hypot(*(dense - path.xy[owner]).T)
        k = path.kind
        on_line = (k[owner] == LINE) & (k[np.minimum(owner + 1, len(k) - 1)] == LINE)
        trees = (_Near(dense, at), _Near(dense[on_line], at[on_line]))  # of the path as the round began
        moved: list[NDArray[np.float64]] = []  # the bumped stretches, before and after
        for label, sl in enumerate(ndimage.find_objects(labels), start=1):
            rows, cols = np.nonzero(labels[sl] == label)
            if len(rows) > MAX_CELLS:
                continue
            rows, cols = rows + sl[0].start, cols + sl[1].start
            for _ in range(BUMPS_PER_HOLIDAY):
                left = ~seen[rows, cols]
                if not left.any():
                    break
                got = None
                for near in trees:  # from the nearest point of the path, else from the nearest on a line
                    got = got or _bump(survey, nav, path, radius, cell, step, rows[left], cols[left], near)
                if got is None:
                    break
                old, (path, a, b) = path, got
                moved += [old.xy[a : b - (len(path.xy) - len(old.xy))], path.xy[a:b]]
                seen[tuple(cells_seen(survey, path.xy[a:b], path.xy[a:b]))] = True
                made += 1
        if not moved:
            break
        # a bump can also take the line away from cells on its other side: judge those again
        shape = survey.surveyed.shape
        near = [np.ravel_multi_index(cells_seen(survey, m, m, every=True), shape) for m in moved]
        rows, cols = np.unravel_index(np.unique(np.concatenate(near)), shape)
        seen[rows, cols] = False
        hit = cells_seen(survey, path.xy, path.xy, among=(rows, cols))
        seen[tuple(hit)] = True
    return path, made, seen


class _Near:
    """Points of the densified path, the arc length at each (along the path as it was), and their tree."""

    def __init__(self, pts: NDArray[np.float64], at: NDArray[np.float64]):
        self.pts, self.at = pts, at
        self.tree = cKDTree(pts) if len(pts) else None


def _subdivided(xy: NDArray[np.float64], part: NDArray[np.intp], halves: NDArray[np.intp]) -> NDArray[np.float64]:
    """The samples ``xy[part]`` with a point added in each chord ``halves`` (chord m joins part[m]
    and part[m + 1]) by the four-point scheme (9/16 of the chord's ends − 1/16 of their
    neighbours), which keeps a circle a circle, in order."""
    p = xy
    m = part[halves]
    before, after = np.maximum(m - 1, 0), np.minimum(m + 2, len(p) - 1)
    mid = 9.0 / 16.0 * (p[m] + p[m + 1]) - 1.0 / 16.0 * (p[before] + p[after])
    pos = np.concatenate([np.arange(len(part), dtype=np.float64), halves + 0.5])
    pts = np.vstack([p[part], mid])
    return pts[np.argsort(pos, kind='stable')]


def cells_seen(
    survey: Survey,
    near: NDArray[np.float64],
    pts: NDArray[np.float64],
    every: bool = False,
    among: tuple[NDArray[np.intp], NDArray[np.intp]] | None = None,
) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """Rows and columns of the surveyed cells (``among`` them, else of those within the largest
    footprint radius of the bounding box of ``near``) that the polyline ``pts`` sees, judged as
    :func:`.sweep.swept` judges them (densified to a quarter cell); with ``every``, all the
    candidate cells."""
    b = survey.bathy
    if among is None:
        lo, hi = near.min(axis=0) - survey.r_max, near.max(axis=0) + survey.r_max
        r, c = b.cell_of(np.array([lo[0], hi[0]]), np.array([lo[1], hi[1]]))
        r0, c0 = int(min(r)), int(min(c))
        rows, cols = np.nonzero(survey.surveyed[r0 : int(max(r)) + 1, c0 : int(max(c)) + 1])
        rows, cols = rows + r0, cols + c0
    else:
        rows, cols = among
    if every or len(rows) == 0:
        return rows, cols
    hit = sees_cells(survey, pts, rows, cols)
    return rows[hit], cols[hit]


def sees_cells(
    survey: Survey, pts: NDArray[np.float64], rows: NDArray[np.intp], cols: NDArray[np.intp]
) -> NDArray[np.bool_]:
    """Which of the cells the polyline ``pts`` sees, judged as :func:`.sweep.swept` judges them
    (the polyline densified to a quarter cell), without a grid-sized mask."""
    b = survey.bathy
    dense = polyline.densify(pts, min(abs(b.dx), abs(b.dy)) / SAMPLES_PER_CELL)[0]
    d, _ = cKDTree(dense).query(b.centres(rows, cols), distance_upper_bound=survey.r_max * (1 + 1e-9))
    return d <= survey.radius[rows, cols] * (1.0 + 1e-9)


def _bump(
    survey: Survey,
    nav: NDArray[np.bool_],
    path: Samples,
    radius: float,
    cell: float,
    step: float,
    rows: NDArray[np.intp],
    cols: NDArray[np.intp],
    near: _Near,
) -> tuple[Samples, int, int] | None:
    """One bump toward the worst-missed of the cells, from its nearest point in ``near``: the
    bent path and the sample range [a, b) it changed, or None if no bump there is allowed (too
    tight, off the water, not on a line, or not reaching the cell)."""
    if near.tree is None:
        return None
    centres = survey.bathy.centres(rows, cols)
    dist, idx = near.tree.query(centres)
    miss = dist - survey.radius[rows, cols]
    worst = int(np.argmax(miss))
    if miss[worst] > MAX_MISS_TURN_RADII * radius:
        return None
    xy, kind = path.xy, path.kind
    s = polyline.arc_lengths(xy)
    j = int(np.searchsorted(s, near.at[idx[worst]]))
    around = np.arange(max(j - 3, 0), min(j + 4, len(xy)))
    i = int(around[np.argmin(np.hypot(*(xy[around] - near.pts[idx[worst]]).T))])
    if kind[i] != LINE:
        return None
    lines = np.flatnonzero(np.diff(np.concatenate([[0], (kind == LINE).view(np.int8), [0]])))
    k = int(np.searchsorted(lines, i, side='right')) - 1  # the run of line samples [lines[k], lines[k + 1])
    first, last = int(lines[k]), int(lines[k + 1]) - 1
    target, r_cell = centres[worst], float(survey.radius[rows[worst], cols[worst]])
    spacing = float(np.median(np.diff(s)))
    for widen in WIDEN:
        miss_here = float(dist[worst]) - r_cell
        w = widen * max(math.pi * math.sqrt(max(miss_here, cell) * radius / (2.0 * BEND_SHARE)), 2.0 * spacing)
        if s[last] - s[first] < 2.0 * w:
            return None
        centre = float(np.clip(s[i], s[first] + w, s[last] - w))  # slid along the line to fit on it
        peak = polyline.at(xy[first : last + 1], np.array([centre - s[first]]))[0]
        gap = float(np.hypot(*(target - peak)))
        delta = max(gap - r_cell, 0.0) + MARGIN_CELLS * cell
        u = (target - peak) / max(gap, 1e-12)
        sel = np.flatnonzero(np.abs(s - centre) < w)
        lo, hi = int(sel[0]), int(sel[-1])
        # the window's samples, with one more at the middle of every chord the bump would stretch beyond step
        part = np.arange(lo - 1, hi + 2)
        part = part[(part >= 0) & (part < len(xy))]
        seg = np.arange(len(part) - 1)
        split = np.hypot(*np.diff(xy[part], axis=0).T) * STRETCH > step
        pos = np.sort(np.concatenate([np.arange(len(part), dtype=np.float64), seg[split] + 0.5]))
        base = _subdivided(xy, part, seg[split])
        x = np.interp(pos, np.arange(len(part)), s[part]) - centre
        bump = np.where(np.abs(x) < w, delta * 0.5 * (1.0 + np.cos(math.pi * np.clip(x / w, -1.0, 1.0))), 0.0)
        moved = base + bump[:, None] * u[None, :]
        new_xy = np.vstack([xy[: part[0]], moved, xy[part[-1] + 1 :]])
        a, b = max(part[0] - 2, 0), min(part[0] + len(moved) + 2, len(new_xy))
        bends = polyline.bend_radii(new_xy[a:b])
        if len(bends) and float(bends.min()) < radius * (1.0 - 1e-9):
            continue
        if np.hypot(*np.diff(new_xy[a:b], axis=0).T).max() > step * (1.0 + 1e-9):
            continue
        if not chords_on_water(survey, nav, new_xy[a:b]).all():
            continue
        if not sees_cells(survey, new_xy[a:b], rows[worst : worst + 1], cols[worst : worst + 1])[0]:
            continue
        whole = pos == np.floor(pos)
        src = np.full(len(pos), -1, dtype=np.intp)
        src[whole] = path.source[part][pos[whole].astype(np.intp)]
        kinds = np.full(len(pos), LINE, dtype=np.int8)
        kinds[whole] = kind[part][pos[whole].astype(np.intp)]
        out = Samples(
            new_xy,
            np.concatenate([kind[: part[0]], kinds, kind[part[-1] + 1 :]]),
            np.concatenate([path.source[: part[0]], src, path.source[part[-1] + 1 :]]),
        )
        return out, a, b
    return None
