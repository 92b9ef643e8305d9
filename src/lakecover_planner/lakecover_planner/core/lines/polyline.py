"""Polyline helpers (K×2 arrays, grid units): length, resampling, cutting by arc length, bend radii."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray


def arc_lengths(poly: NDArray[np.float64]) -> NDArray[np.float64]:
    """Cumulative length at every vertex (0 at the first)."""
    return np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(poly, axis=0).T))])


def length(poly: NDArray[np.float64]) -> float:
    return float(arc_lengths(poly)[-1]) if len(poly) > 1 else 0.0


def at(poly: NDArray[np.float64], s: NDArray[np.float64]) -> NDArray[np.float64]:
    """Points at arc lengths ``s`` (clipped to the polyline)."""
    cum = arc_lengths(poly)
    s = np.clip(np.asarray(s, dtype=np.float64), 0.0, cum[-1])
    return np.column_stack([np.interp(s, cum, poly[:, 0]), np.interp(s, cum, poly[:, 1])])


def resample(poly: NDArray[np.float64], step: float) -> NDArray[np.float64]:
    """Points every ``step`` (or a little less) along the polyline, both ends kept."""
    total = length(poly)
    n = max(1, math.ceil(total / step))
    return at(poly, np.linspace(0.0, total, n + 1))


def cut(poly: NDArray[np.float64], head: float, tail: float) -> NDArray[np.float64]:
    """The polyline without its first ``head`` and last ``tail`` of length. A cut that falls
    within half a segment of a vertex of a bent polyline moves onto it, so no new, short
    segment sharpens the bend there (and every segment left is one of the polyline's)."""
    cum = arc_lengths(poly)
    s0, s1 = head, cum[-1] - tail
    if len(poly) > 2:
        half = 0.5 * float(np.median(np.diff(cum)))
        snapped = [float(cum[np.argmin(np.abs(cum - s))]) if np.min(np.abs(cum - s)) < half else s for s in (s0, s1)]
        if snapped[0] < snapped[1]:
            s0, s1 = snapped
    inner = poly[(cum > s0 + 1e-12) & (cum < s1 - 1e-12)]
    return np.vstack([at(poly, np.array([s0])), inner, at(poly, np.array([s1]))])


def heading(poly: NDArray[np.float64], end: bool) -> float:
    """Direction (rad) of the first segment, or of the last one if ``end``."""
    d = poly[-1] - poly[-2] if end else poly[1] - poly[0]
    return math.atan2(d[1], d[0])


def densify(pts: NDArray[np.float64], delta: float) -> tuple[NDArray[np.float64], NDArray[np.intp]]:
    """The polyline's vertices with points every ``delta`` or less added along each segment, and
    for each point the segment it lies on (the last vertex belongs to the last segment)."""
    seg = np.diff(pts, axis=0)
    if len(seg) == 0:
        return pts.copy(), np.zeros(len(pts), dtype=np.intp)
    n = np.maximum(1, np.ceil(np.hypot(seg[:, 0], seg[:, 1]) / delta).astype(np.intp))
    owner = np.repeat(np.arange(len(seg)), n)
    t = (np.arange(int(n.sum())) - np.repeat(np.cumsum(n) - n, n)) / n[owner]
    return np.vstack([pts[owner] + t[:, None] * seg[owner], pts[-1:]]), np.append(owner, len(seg) - 1)


def circumradii(a: NDArray[np.float64], b: NDArray[np.float64], c: NDArray[np.float64]) -> NDArray[np.float64]:
    """Radius of the circle through each triple of points (K×2 each; inf where they are in line)."""
    ab, bc, ca = (np.hypot(*(q - p).T) for p, q in ((a, b), (b, c), (c, a)))
    cross = np.abs((b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0]))
    with np.errstate(divide='ignore', invalid='ignore'):
        r = ab * bc * ca / (2.0 * cross)
    return np.where((cross > 1e-12 * np.maximum(ab * bc, 1e-300)) & (ab > 0) & (bc > 0), r, math.inf)


def bend_radii(pts: NDArray[np.float64]) -> NDArray[np.float64]:
    """Radius of the circle through each interior vertex and its two neighbours (inf where straight)."""
    if len(pts) < 3:
        return np.zeros(0)
    return circumradii(pts[:-2], pts[1:-1], pts[2:])
