"""Shore rings: survey lines that follow the edge of the area still to be seen.

A straight line is spaced for the shallowest water it crosses, so straight lines running
into a sloping shore bunch up there. Hydrographers run the first lines along the shore
instead; so do we: ring k lies where the distance to the edge of the area not yet seen
equals the (overlap-shrunk) footprint radius of the nearest edge cell, so its swath just
reaches that edge, and the next ring starts from the edge of what this one leaves unseen:
a spacing that follows the depth along the whole ring. Rings are smoothed over two turning
radii, sampled at the path spacing, cut where the circle through a vertex and its neighbours
is tighter than the turning radius or a segment leaves navigable water, and opened next to
the start so that neighbouring rings begin side by side. Where a ring misses an edge cell by
less than its reach (the smoothing cut a bend or a corner, or the grid's ragged radii left a
cell unseen just behind the last ring's swath edge: at overlap 0 nothing else would see it),
it is placed again, nearer to the edge there (:func:`_pull_in`), up to ``FITS`` times.
"""

from __future__ import annotations

import contourpy
import numpy as np
from numpy.typing import NDArray
from scipy import ndimage
from scipy.spatial import cKDTree

from lakecover_planner.core.lines import polyline
from lakecover_planner.core.lines.sweep import swept
from lakecover_planner.core.lines.tour import chords_on_water
from lakecover_planner.core.survey import Survey

MIN_RING_CELLS = 20  # stop once fewer cells than this are left to see
EDGE_MARGIN_CELLS = 0.5  # a ring keeps this much (cells) nearer to the edge than its swath reaches
SMOOTH_TURN_RADII = 2.0  # a ring is smoothed over this many turning radii
SLACK = 0.05  # … and this fraction of the footprint, for the lakebed between it and the edge that is shallower
FITS = 3  # times a ring is placed again nearer to the edge cells it missed (see _pull_in)
FIT_MARGIN_CELLS = 0.25  # … reaching this much (cells) beyond each one's miss
QUANTUM_DIGITS = 6  # contours are rounded to these decimals (grid units), so that the last-bit noise of the
# smoothing and contouring (it differs between numpy/scipy versions, 1e-10 m at UTM coordinates) changes the plan
# only where a coordinate lies that near a rounding boundary (about 2e-4 of coordinates per 1e-10 of noise)


def shore_rings(
    survey: Survey,
    mask: NDArray[np.bool_],
    overlap: float,
    turn_radius: float,
    count: int,
    anchor: tuple[float, float],
    step: float,
    fits: int = FITS,
) -> tuple[list[NDArray[np.float64]], NDArray[np.bool_]]:
    """Up to ``count`` rings inward from the edge of ``mask`` (pieces, as polylines with a vertex
    every ``step``, the path spacing) and the cells they see; each ring is placed again up to
    ``fits`` times nearer to the edge cells it missed."""
    b = survey.bathy
    h = min(abs(b.dx), abs(b.dy))
    seen = np.zeros_like(mask)
    pieces: list[NDArray[np.float64]] = []
    xs, ys = b.xs(), b.ys()
    flip = b.dy < 0
    for _ in range(count):
        todo = mask & ~seen
        if todo.sum() < MIN_RING_CELLS:
            break
        edge = todo & ~ndimage.binary_erosion(todo)
        dist, (ir, ic) = ndimage.distance_transform_edt(~edge, sampling=(abs(b.dy), abs(b.dx)), return_indices=True)
        base = (1.0 - overlap) * (1.0 - SLACK) * survey.radius - EDGE_MARGIN_CELLS * h  # at each edge cell
        cut = np.zeros_like(base)  # how much nearer the ring must come to each edge cell than its reach
        near = todo & (dist <= max(float(np.nanmax(base[edge])), 0.5 * h) + survey.r_max + 2 * h)  # all it can see
        new: list[NDArray[np.float64]] = []
        for fit in range(fits + 1):
            reach = np.maximum(base - cut, 0.5 * h)[ir, ic]
            f = ndimage.gaussian_filter(np.where(todo, dist - reach, -h), 1.0)
            gen = contourpy.contour_generator(
                x=xs, y=ys[::-1] if flip else ys, z=f[::-1] if flip else f, line_type=contourpy.LineType.Separate
            )
            got_new = [p for ln in gen.lines(0.0) for p in _pieces(survey, np.asarray(ln), turn_radius, step, anchor)]
            if not got_new:  # keep the last placement that had pieces
                break
            new, got = got_new, np.zeros_like(seen)
            for p in new:
                got |= swept(survey, p, near)
            if fit == fits or not _pull_in(survey, edge & ~got, edge, new, base, cut):
                break
        if not new or not got.any():  # nothing new seen: every later ring would be placed the same again
            break
        seen |= got
        pieces.extend(new)
    return pieces, seen


def _pull_in(
    survey: Survey,
    missed: NDArray[np.bool_],
    edge: NDArray[np.bool_],
    new: list[NDArray[np.float64]],
    base: NDArray[np.float64],
    cut: NDArray[np.float64],
) -> bool:
    """Bring the ring nearer to the edge cells it misses by less than their reach (a ring
    smoothed round a bend or a corner, or a cell left unseen just behind the last ring's swath
    edge, where the grid's radii are ragged): the edge cells within a reach of each such cell
    get their reach cut (in place, ``cut``) by its miss plus ``FIT_MARGIN_CELLS``, on top of
    the cut it had. Misses by more than the reach are where a piece was cut off, not a bend,
    and are left alone. False if there is none to fix."""
    rows, cols = np.nonzero(missed)
    if len(rows) == 0:
        return False
    b = survey.bathy
    h = min(abs(b.dx), abs(b.dy))
    xy = b.centres(rows, cols)
    d, _ = cKDTree(np.vstack([polyline.densify(p, 0.25 * h)[0] for p in new])).query(xy)
    miss = d - survey.radius[rows, cols]
    reach = np.maximum(base[rows, cols], h)
    fix = np.flatnonzero((miss > 0) & (miss <= reach))
    if len(fix) == 0:
        return False
    er, ec = np.nonzero(edge)
    tree = cKDTree(b.centres(er, ec))
    want = cut[rows, cols] + miss + FIT_MARGIN_CELLS * h  # from the cuts before this call, not those made in it
    for k, near in zip(fix, tree.query_ball_point(xy[fix], reach[fix]), strict=True):
        idx = np.asarray(near, dtype=np.intp)
        cut[er[idx], ec[idx]] = np.maximum(cut[er[idx], ec[idx]], want[k])
    return True


def _pieces(
    survey: Survey, line: NDArray[np.float64], turn_radius: float, step: float, anchor: tuple[float, float]
) -> list[NDArray[np.float64]]:
    """A contour smoothed, opened next to the anchor if closed, and cut where it bends too
    tightly or leaves navigable water; pieces shorter than a turning radius are dropped."""
    if len(line) < 3 or polyline.length(line) < 2 * turn_radius:
        return []
    line = np.round(line, QUANTUM_DIGITS)
    closed = bool(np.allclose(line[0], line[-1]))
    pts = polyline.resample(line, step)
    if closed:
        pts = pts[:-1]
        if _signed_area(pts) < 0:
            pts = pts[::-1]
        pts = np.roll(pts, -int(np.argmin(np.hypot(pts[:, 0] - anchor[0], pts[:, 1] - anchor[1]))), axis=0)
    window = max(1, round(SMOOTH_TURN_RADII * turn_radius / step))
    pts = ndimage.uniform_filter1d(pts, window, axis=0, mode='wrap' if closed else 'nearest')
    if closed:
        pts = np.vstack([pts, pts[:1]])
    good = np.ones(len(pts), dtype=bool)  # judged as published: the circle through each vertex and its neighbours
    good[1:-1] = polyline.bend_radii(pts) >= turn_radius
    link = good[:-1] & good[1:] & chords_on_water(survey, survey.station_water, pts)  # keep the segment i → i+1
    out = []
    for run in np.split(np.arange(len(pts)), np.flatnonzero(~link) + 1):
        if len(run) >= 2 and polyline.length(pts[run]) >= turn_radius:
            out.append(pts[run])
    return out


def _signed_area(pts: NDArray[np.float64]) -> float:
    x, y = pts[:, 0], pts[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))
