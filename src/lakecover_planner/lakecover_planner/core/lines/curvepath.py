"""Curvature-constrained paths on navigable water, for where no single Dubins piece stays on it.

A small hybrid-A* search over (x, y, heading): from a node the boat drives one of three
primitives, a left arc, a straight or a right arc, each turning at most 2π/``ARC_BINS`` on a
circle of the turning radius ρ, and from nodes near a goal it tries the Dubins words to the
goal ("analytic expansion"), so the path ends exactly on the goal pose. Nodes are merged by
cell of side (primitive chord)/√2 and heading bin; the heuristic is the larger of the straight
distance and the 8-connected water distance to the nearest goal (a grid-graph Dijkstra in a
window around the starts and goals). The search has several start poses and several goals,
each with a cost added (a pulled-back line end), and a budget of expansions; it returns
None when it finds nothing within it, or at once when no goal is connected on water.

Every piece it keeps is checked as it will be published: its samples (every ``step`` or a
little less along it) and the chords between them stay over navigable cells, checked as
:func:`.tour.chords_on_water` does. So every bend of the result is ≥ ρ (arcs of radius ρ,
straights, Dubins pieces, joined tangentially). Poses are (x, y, yaw), grid units, yaw CCW
from +x (REP 103).
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.sparse.csgraph import dijkstra

from lakecover_planner.core.lines import polyline
from lakecover_planner.core.lines.dubins import DubinsPath, word_lengths
from lakecover_planner.core.lines.onwater import WaterCheck
from lakecover_planner.core.passage import SAMPLES_PER_CELL, grid_graph
from lakecover_planner.core.survey import Survey

ARC_BINS = 16  # a primitive turns 2π/ARC_BINS (22.5°); headings are merged in bins that wide
EXPANSIONS = 1000  # nodes expanded at most per search (the time budget; the paths found on test ponds took 1–40)
SHOT_REACH = 6.0  # Dubins shots to the goals are tried from nodes this many ρ or less from one ...
SHOT_EVERY = 8  # ... that come nearer a goal than any shot from before, or after this many expansions without one
SHOT_WORDS = 2  # ... the shortest this many words to each goal pose, of which ...
SHOT_CHECKS = 4  # ... the cheapest this many are checked on water
FREE_HEADINGS = 8  # a goal whose heading is free is tried in this many directions (and the one from the node)
MARGIN_RADII = 4.0  # the search window reaches this many ρ (and two cells) beyond the starts, goals and ``via``


@dataclass(frozen=True)
class CurvePath:
    """A path found: its poses, every ``step`` or a little less, the length on turning circles,
    and which start and goal it joins (indices into the poses searched from and to)."""

    poses: NDArray[np.float64]
    turning_length: float
    start: int
    goal: int


@dataclass(frozen=True)
class _Primitive:
    """One primitive from the origin facing +x: its published samples (K×3) and check points (M×2)."""

    poses: NDArray[np.float64]
    dense: NDArray[np.float64]
    turning: float


def _primitives(radius: float, step: float, check: float) -> list[_Primitive]:
    """Left arc, straight, right arc, each 2πρ/ARC_BINS long, sampled every ``step`` or less."""
    turn = 2 * math.pi / ARC_BINS
    length = radius * turn
    n = max(1, math.ceil(length / step))
    phi = np.linspace(0.0, turn, n + 1)
    out = []
    for side in (1.0, 0.0, -1.0):
        if side:
            poses = np.column_stack([radius * np.sin(phi), side * radius * (1 - np.cos(phi)), side * phi])
        else:
            poses = np.column_stack([phi * radius, np.zeros(n + 1), np.zeros(n + 1)])
        out.append(_Primitive(poses, polyline.densify(poses[:, :2], check)[0], length if side else 0.0))
    return out


def _placed(xy: NDArray[np.float64], pose: NDArray[np.float64]) -> NDArray[np.float64]:
    """Points given from the origin facing +x, moved to ``pose``."""
    c, s = math.cos(pose[2]), math.sin(pose[2])
    return np.column_stack([pose[0] + c * xy[:, 0] - s * xy[:, 1], pose[1] + s * xy[:, 0] + c * xy[:, 1]])


class _WaterDistance:
    """8-connected water distance (grid units) from every navigable cell of a window to the nearest goal cell."""

    def __init__(self, survey: Survey, nav: NDArray[np.bool_], pts: NDArray[np.float64], margin: float):
        b = survey.bathy
        lo = pts.min(axis=0) - margin
        hi = pts.max(axis=0) + margin
        r0, c0 = b.cell_of(np.array([lo[0], hi[0]]), np.array([lo[1], hi[1]]))
        self.rows = slice(int(min(r0)), int(max(r0)) + 1)
        self.cols = slice(int(min(c0)), int(max(c0)) + 1)
        self.bathy = b
        self.wet = nav[self.rows, self.cols]
        self.slack = math.hypot(b.dx, b.dy)  # a point is up to half a diagonal from its cell's centre, at each end
        n = int(self.wet.sum())
        self.index = np.full(self.wet.shape, -1, dtype=np.int64)  # the graph's node of each water cell ...
        self.index[self.wet] = np.arange(n)  # ... as grid_graph numbers them (the graph is made for goals only)
        self.dist = np.full(n, math.inf)

    def cells(self, xy: NDArray[np.float64]) -> NDArray[np.intp]:
        """Graph index of each point's cell (−1 outside the window or off water)."""
        r, c = self.bathy.cell_of(xy[:, 0], xy[:, 1])
        r, c = r - self.rows.start, c - self.cols.start
        h, w = self.index.shape
        inside = (r >= 0) & (r < h) & (c >= 0) & (c < w)
        out = -np.ones(len(xy), dtype=np.intp)
        out[inside] = self.index[r[inside], c[inside]]
        return out

    def from_goals(self, goals: NDArray[np.float64]) -> None:
        at = self.cells(goals)
        at = at[at >= 0]
        if len(at):
            _, graph = grid_graph(self.wet, self.bathy.dx, self.bathy.dy, cut_corners=True)  # numbered as self.index
            dist = dijkstra(graph, directed=False, indices=np.unique(at), min_only=True)
            self.dist = np.asarray(dist, dtype=np.float64)

    def everywhere(self) -> None:
        """No goals: 0 on all the window's water."""
        self.dist = np.zeros(len(self.dist))

    def __call__(self, xy: NDArray[np.float64]) -> NDArray[np.float64]:
        """Estimate of the water distance from points to the nearest goal (inf off the window's water):
        the 8-connected distance between their cells less a cell diagonal. On open water that is
        up to 8 % over the straight distance, so the search it guides is a little greedy."""
        if not len(self.dist):
            return np.full(len(xy), math.inf)  # no water in the window
        at = self.cells(xy)
        return np.where(at >= 0, np.maximum(self.dist[np.maximum(at, 0)] - self.slack, 0.0), math.inf)


def search(
    survey: Survey,
    nav: NDArray[np.bool_],
    starts: NDArray[np.float64],
    goals: NDArray[np.float64],
    radius: float,
    step: float,
    *,
    free: bool = False,
    start_costs: NDArray[np.float64] | None = None,
    goal_costs: NDArray[np.float64] | None = None,
    arrive: Callable[[NDArray[np.float64]], bool] | None = None,
    via: NDArray[np.float64] | None = None,
    stop: Callable[[NDArray[np.float64]], bool] | None = None,
    budget: int = EXPANSIONS,
    water_check: WaterCheck | None = None,
) -> CurvePath | None:
    """A short path (the first the search finds; length + costs, not always the least) from one of
    the ``starts`` (S×3 poses) to one of the ``goals`` (G×3 poses; with ``free`` any heading at
    their points) on ``nav`` water with every bend ≥ ``radius``; ``arrive`` (if given) must hold
    for the pose it ends on, for a free goal (e.g. that the boat can turn there); ``via``: points
    (e.g. a water path) the window is to hold too; with ``stop`` (and no goals) the path ends on
    the first pose expanded for which it holds (goal −1). None if nothing is found within
    ``budget`` expansions. ``water_check``: the on-water checks on ``nav`` (:class:`.onwater.WaterCheck`,
    made here if not given)."""
    starts = np.atleast_2d(np.asarray(starts, dtype=np.float64))
    goals = np.atleast_2d(np.asarray(goals, dtype=np.float64))
    s_cost = np.zeros(len(starts)) if start_costs is None else np.asarray(start_costs, dtype=np.float64)
    g_cost = np.zeros(len(goals)) if goal_costs is None else np.asarray(goal_costs, dtype=np.float64)
    b = survey.bathy
    cell = min(abs(b.dx), abs(b.dy))
    check = cell / SAMPLES_PER_CELL
    pts = np.vstack([starts[:, :2], goals[:, :2], *([] if via is None else [np.asarray(via).reshape(-1, 2)])])
    water = _WaterDistance(survey, nav, pts, MARGIN_RADII * radius + 2 * cell)
    if len(goals):
        water.from_goals(goals[:, :2])
    else:
        water.everywhere()
    prims = _primitives(radius, step, check)
    ends = [tuple(pr.poses[-1]) for pr in prims]  # (x, y, yaw) where each primitive ends, from the origin
    reaches = [float(np.hypot(pr.dense[:, 0], pr.dense[:, 1]).max()) for pr in prims]  # how far each strays
    on_water = WaterCheck(survey, nav) if water_check is None else water_check
    res = 2 * radius * math.sin(math.pi / ARC_BINS) / math.sqrt(2.0)  # a primitive always leaves its node's box

    def heuristic(xy: NDArray[np.float64]) -> NDArray[np.float64]:
        if not len(goals):
            return water(xy)
        straight = np.min(np.hypot(xy[:, None, 0] - goals[None, :, 0], xy[:, None, 1] - goals[None, :, 1]), axis=1)
        return np.maximum(straight, water(xy))

    def key(p: NDArray[np.float64]) -> tuple[int, int, int]:
        return (round(p[0] / res), round(p[1] / res), round(p[2] * ARC_BINS / (2 * math.pi)) % ARC_BINS)

    def clear(poses: NDArray[np.float64]) -> bool:
        if len(poses) < 2:  # a single point (on_water.clear has no chord to check)
            return bool(survey.over_water(poses[:, :2], nav).all())
        return on_water.clear(poses[:, :2])

    # nodes: pose, cost so far, parent, primitive (−1 at a start), start index
    poses: list[NDArray[np.float64]] = []
    cost: list[float] = []
    parent: list[int] = []
    prim: list[int] = []
    origin: list[int] = []
    heap: list[tuple[float, int]] = []
    near: list[float] = []  # the heuristic at each node (its distance to the goals)
    best: dict[tuple[int, int, int], float] = {}
    h0 = heuristic(starts[:, :2])
    for i, p in enumerate(starts):
        if math.isfinite(h0[i]) and survey.over_water(p[None, :2], nav)[0]:
            poses.append(p)
            cost.append(float(s_cost[i]))
            parent.append(-1)
            prim.append(-1)
            origin.append(i)
            near.append(float(h0[i]))
            heapq.heappush(heap, (float(s_cost[i] + h0[i]), len(poses) - 1))
    reach = SHOT_REACH * radius
    shot_at, since = math.inf, SHOT_EVERY  # nearest a shot was tried from, expansions since the last one
    for _ in range(budget):
        if not heap:
            return None
        _, n = heapq.heappop(heap)
        p, g = poses[n], cost[n]
        k = key(p)
        if best.get(k, math.inf) < g - 1e-12:
            continue
        if stop is not None and stop(p):
            return _path(n, (p[None, :], 0.0, -1), poses, parent, prim, origin, prims)
        since += 1
        if near[n] <= reach and (near[n] < shot_at - res or since >= SHOT_EVERY):
            shot_at, since = min(shot_at, near[n]), 0
            shot = _shot(p, goals, g_cost, radius, step, reach, free, clear, arrive)
            if shot is not None:
                return _path(n, shot, poses, parent, prim, origin, prims)
        c, s = math.cos(p[2]), math.sin(p[2])  # each primitive's end placed at P, as _placed places it
        for j, (pr, (x, y, yaw)) in enumerate(zip(prims, ends, strict=True)):
            q = np.array([p[0] + c * x - s * y, p[1] + s * x + c * y, p[2] + yaw])
            gq = g + radius * 2 * math.pi / ARC_BINS
            kq = key(q)
            if best.get(kq, math.inf) <= gq:
                continue
            if not on_water.around(p, reaches[j]) and not survey.over_water(_placed(pr.dense, p), nav).all():
                continue
            hq = float(heuristic(q[None, :2])[0])
            if not math.isfinite(hq):
                continue
            best[kq] = gq
            poses.append(q)
            cost.append(gq)
            parent.append(n)
            prim.append(j)
            origin.append(origin[n])
            near.append(hq)
            heapq.heappush(heap, (gq + hq, len(poses) - 1))
    return None


def _shot(
    p: NDArray[np.float64],
    goals: NDArray[np.float64],
    g_cost: NDArray[np.float64],
    radius: float,
    step: float,
    reach: float,
    free: bool,
    clear: Callable[[NDArray[np.float64]], bool],
    arrive: Callable[[NDArray[np.float64]], bool] | None,
) -> tuple[NDArray[np.float64], float, int] | None:
    """The cheapest Dubins piece on water from pose P to a goal within ``reach`` (its poses, turning length, goal)."""
    near = np.flatnonzero(np.hypot(goals[:, 0] - p[0], goals[:, 1] - p[1]) <= reach)
    at = tuple(p)
    cands = []
    for i in near:
        yaws = [goals[i, 2]]
        if free:
            yaws = [2 * math.pi * k / FREE_HEADINGS for k in range(FREE_HEADINGS)]
            yaws.append(math.atan2(goals[i, 1] - p[1], goals[i, 0] - p[0]))
        gx, gy = float(goals[i, 0]), float(goals[i, 1])
        for yaw in yaws:
            for total, word, seg in word_lengths(at, (gx, gy, yaw), radius)[:SHOT_WORDS]:
                cands.append((float(radius) * total + float(g_cost[i]), int(i), word, seg))  # the path's length + cost
    start = (float(p[0]), float(p[1]), float(p[2]))
    for _, i, word, seg in sorted(cands, key=lambda c: c[0])[:SHOT_CHECKS]:
        path = DubinsPath(start, word, seg, float(radius))
        sampled = path.sample(step)
        if clear(sampled) and (not free or arrive is None or arrive(sampled[-1])):
            return sampled, path.turning_length, i
    return None


def _path(
    n: int,
    shot: tuple[NDArray[np.float64], float, int],
    poses: list[NDArray[np.float64]],
    parent: list[int],
    prim: list[int],
    origin: list[int],
    prims: list[_Primitive],
) -> CurvePath:
    """The poses from node ``n``'s start through its primitives and the shot."""
    pieces = [shot[0]]
    turning = shot[1]
    start = origin[n]
    while prim[n] >= 0:
        pr = prims[prim[n]]
        at = poses[parent[n]]
        pieces.append(np.column_stack([_placed(pr.poses[:, :2], at), at[2] + pr.poses[:, 2]]))
        turning += pr.turning
        n = parent[n]
    pieces.reverse()
    out = np.vstack([pieces[0], *(piece[1:] for piece in pieces[1:])])
    return CurvePath(out, turning, start, shot[2])
