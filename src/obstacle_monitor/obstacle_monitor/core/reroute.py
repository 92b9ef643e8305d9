"""Rerouting a path around obstacle discs.

Stations inside an obstacle's keep-out (radius + clearance) are skipped and listed; every
leg that passes within the keep-out gets detour poses on a polygon around it whose edges
stay outside the keep-out, going round the side that stays on navigable water when the
planner's water grid is known (the shorter such side); every other pose stays, in order.
A leg with no water-side detour is listed as landlocked. No obstacles: the path comes back
unchanged.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from lakecover_common.gridmap import WaterGrid
from lakecover_common.messages import Pose2D
from obstacle_monitor.core.obstacles import Obstacle

ARC_STEP = math.radians(20.0)
MAX_DEPTH = 4  # nested detours around neighbouring obstacles


@dataclass(frozen=True)
class Reroute:
    poses: list[Pose2D]
    skipped: list[int]  # indices of the input poses left out
    detours: tuple[tuple[int, tuple[tuple[float, float], ...]], ...]  # (kept-leg index, inserted points)
    landlocked: tuple[int, ...] = ()  # kept-leg indices whose detour crosses land either way round

    @property
    def untouched(self) -> bool:
        """Nothing skipped and no detour: the safe path is the plan itself."""
        return not self.skipped and not self.detours

    def same_as(self, other: Reroute) -> bool:
        """Whether both give the same path (compares what changed, not every pose)."""
        return self.skipped == other.skipped and self.detours == other.detours and self.landlocked == other.landlocked


def _segment_distance(ax: float, ay: float, bx: float, by: float, px: float, py: float) -> tuple[float, float]:
    """Distance from P to segment AB and the position (0..1) of the nearest point."""
    dx, dy = bx - ax, by - ay
    length2 = dx * dx + dy * dy
    t = 0.0 if length2 == 0 else max(0.0, min(1.0, ((px - ax) * dx + (py - ay) * dy) / length2))
    return math.hypot(ax + t * dx - px, ay + t * dy - py), t


def path_clearance(poses: Sequence[Pose2D], x: float, y: float) -> float:
    """Smallest distance (m) from the point (x, y) to any leg of the path."""
    if len(poses) == 1:
        return math.hypot(poses[0].x - x, poses[0].y - y)
    return min((_segment_distance(a.x, a.y, b.x, b.y, x, y)[0] for a, b in itertools.pairwise(poses)), default=math.inf)


def _arc(
    a: tuple[float, float], b: tuple[float, float], o: Obstacle, keep_out: float, water: WaterGrid | None
) -> tuple[list[tuple[float, float]], bool]:
    """Polygon vertices around ``o`` from A's tangent to B's, and whether they stay on water:
    the shorter way round of those that keep A → polygon → B over water (any, without a grid)."""
    radius = keep_out / math.cos(ARC_STEP / 2) * 1.001
    sides = []
    for turn in (1.0, -1.0):
        angles = []
        for (px, py), sign in ((a, 1.0), (b, -1.0)):
            d = math.hypot(px - o.x, py - o.y)
            beta = math.acos(min(1.0, radius / d)) if d > radius else 0.0
            angles.append(math.atan2(py - o.y, px - o.x) + sign * turn * beta)
        sweep = ((angles[1] - angles[0]) * turn) % (2 * math.pi)
        n = max(1, math.ceil(sweep / ARC_STEP))
        pts = [
            (
                o.x + radius * math.cos(angles[0] + turn * k * sweep / n),
                o.y + radius * math.sin(angles[0] + turn * k * sweep / n),
            )
            for k in range(n + 1)
        ]
        wet = water is None or all(water.leg_is_clear(p, q) for p, q in itertools.pairwise([a, *pts, b]))
        sides.append((not wet, len(pts), pts))
    dry, _, best = min(sides, key=lambda side: side[:2])
    return best, not dry


def _detour(
    a: tuple[float, float],
    b: tuple[float, float],
    obstacles: Sequence[Obstacle],
    clearance: float,
    water: WaterGrid | None,
    depth: int,
) -> tuple[list[tuple[float, float]], bool]:
    """Points to insert between A and B so that no leg crosses a keep-out, and whether they
    keep to navigable water."""
    hits = []
    for o in obstacles:
        d, t = _segment_distance(*a, *b, o.x, o.y)
        if d < o.radius + clearance:
            hits.append((t, o))
    if not hits or depth >= MAX_DEPTH:
        return [], True
    _, o = min(hits, key=lambda h: h[0])
    arc, wet = _arc(a, b, o, o.radius + clearance, water)
    others = [x for x in obstacles if x is not o]
    out: list[tuple[float, float]] = []
    prev = a
    for p in [*arc, b]:
        inner, inner_wet = _detour(prev, p, others, clearance, water, depth + 1)
        out += inner
        wet = wet and inner_wet
        if p is not b:
            out.append(p)
        prev = p
    return out, wet


def reroute(
    poses: Sequence[Pose2D],
    obstacles: Sequence[Obstacle],
    clearance: float,
    xy: NDArray[np.float64] | None = None,
    water: WaterGrid | None = None,
) -> Reroute:
    """The path with skipped stations and detours; unchanged when there are no obstacles.

    ``xy`` (N×2, the poses' positions) may be passed in by callers that reroute the same path
    often; the keep-out tests over all poses and legs are vectorised. ``water`` (the
    planner's navigable grid) keeps detours off land.
    """
    if not obstacles:
        return Reroute(list(poses), [], ())
    pts = np.array([(p.x, p.y) for p in poses], dtype=np.float64).reshape(-1, 2) if xy is None else xy
    centres = np.array([(o.x, o.y) for o in obstacles])
    reach = np.array([o.radius + clearance for o in obstacles])
    inside = np.any(
        np.hypot(pts[:, None, 0] - centres[None, :, 0], pts[:, None, 1] - centres[None, :, 1]) < reach[None, :], axis=1
    )
    kept = np.flatnonzero(~inside)
    a, b = pts[kept[:-1]], pts[kept[1:]]
    d = b - a
    length2 = np.maximum(np.sum(d * d, axis=1), 1e-300)
    hit = np.zeros(len(a), dtype=bool)
    for (cx, cy), r in zip(centres, reach, strict=True):
        t = np.clip(((cx - a[:, 0]) * d[:, 0] + (cy - a[:, 1]) * d[:, 1]) / length2, 0.0, 1.0)
        hit |= np.hypot(a[:, 0] + t * d[:, 0] - cx, a[:, 1] + t * d[:, 1] - cy) < r
    out: list[Pose2D] = []
    detours: list[tuple[int, tuple[tuple[float, float], ...]]] = []
    landlocked: list[int] = []
    hits = set(np.flatnonzero(hit).tolist())
    for j, i in enumerate(kept.tolist()):
        p = poses[i]
        out.append(p)
        if j in hits:
            q = poses[int(kept[j + 1])]
            pts_, wet = _detour((p.x, p.y), (q.x, q.y), obstacles, clearance, water, 0)
            if not wet:
                landlocked.append(j)
            chain = [*pts_, (q.x, q.y)]
            out.extend(Pose2D(x, y, math.atan2(ny - y, nx - x)) for (x, y), (nx, ny) in itertools.pairwise(chain))
            detours.append((j, tuple(pts_)))
    return Reroute(out, np.flatnonzero(inside).tolist(), tuple(detours), tuple(landlocked))
