"""The drivable path: survey lines ordered into one route from the start, joined by Dubins
turns that keep to navigable water, sampled at a set spacing.

Cells are taken nearest first; inside a cell the next line is the one whose Dubins
connection from the current pose is shortest (of the nearest few), entered from either end.
A turn that would leave navigable water is first tried with both line ends pulled back
(by up to ``TRIMS`` turning radii); failing that the boat follows the shortest water path
(passage), with Dubins pieces between its pass points where they stay on water and straight
legs, whose corners are counted as sharp, where not.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from lakecover_planner.core.lines.dubins import shortest_path
from lakecover_planner.core.lines.pattern import CellPlan, SurveyLine
from lakecover_planner.core.passage import leg_is_clear, water_leg
from lakecover_planner.core.survey import Survey

TRIMS = (0.0, 0.5, 1.0, 1.5, 2.0)  # line-end pull-backs tried for a turn, in turning radii
CANDIDATES = 8  # nearest remaining lines whose Dubins connection is computed
LINE, TURN = 0, 1  # sample kinds


@dataclass
class Drive:
    """The path as the boat drives it (grid units), sampled every ``step``."""

    step: float
    xy: list[NDArray[np.float64]] = field(default_factory=list)
    yaw: list[NDArray[np.float64]] = field(default_factory=list)
    kind: list[NDArray[np.int8]] = field(default_factory=list)
    waypoint: list[NDArray[np.bool_]] = field(default_factory=list)
    turning_length: float = 0.0  # on the turning circles
    sharp_corners: int = 0  # corners where no Dubins piece stayed on water
    lines: list[tuple[NDArray[np.float64], NDArray[np.float64]]] = field(default_factory=list)  # as driven

    def add(self, poses: NDArray[np.float64], kind: int, waypoints: NDArray[np.bool_]) -> None:
        if self.xy:
            poses, waypoints = poses[1:], waypoints[1:]  # the first pose repeats the last one added
        if len(poses):
            self.xy.append(poses[:, :2])
            self.yaw.append(poses[:, 2])
            self.kind.append(np.full(len(poses), kind, dtype=np.int8))
            self.waypoint.append(waypoints)

    def pose(self) -> NDArray[np.float64]:
        return np.array([*self.xy[-1][-1], self.yaw[-1][-1]])

    def arrays(self) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.int8], NDArray[np.bool_]]:
        return np.vstack(self.xy), np.concatenate(self.yaw), np.concatenate(self.kind), np.concatenate(self.waypoint)


class Driver:
    """Builds a :class:`Drive` over a survey's navigable water."""

    def __init__(self, survey: Survey, turn_radius: float, step: float, navigable: NDArray[np.bool_] | None = None):
        self.survey = survey
        self.radius = turn_radius
        self.nav = survey.navigable if navigable is None else navigable
        self.check = min(step, 0.5 * min(abs(survey.bathy.dx), abs(survey.bathy.dy)))
        self.drive = Drive(step)

    def clear(self, poses: NDArray[np.float64]) -> bool:
        return bool(self.survey.over_water(poses[:, :2], self.nav).all())

    def dubins(self, p: NDArray[np.float64], q: NDArray[np.float64]) -> tuple[NDArray[np.float64], float] | None:
        """Sampled Dubins poses P→Q and their turning length, or None if they leave the water."""
        path = shortest_path(tuple(p), tuple(q), self.radius)
        if not self.clear(path.sample(self.check)):
            return None
        return path.sample(self.drive.step), path.turning_length

    def straight(self, a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64]:
        """Poses along A→B every step, facing along it."""
        n = max(1, math.ceil(float(np.hypot(*(b[:2] - a[:2]))) / self.drive.step))
        t = np.linspace(0.0, 1.0, n + 1)[:, None]
        yaw = math.atan2(b[1] - a[1], b[0] - a[0]) if np.any(b[:2] != a[:2]) else a[2]
        xy = a[None, :2] + t * (b[:2] - a[:2])[None, :]
        return np.column_stack([xy, np.full(n + 1, yaw)])

    def add_turn(self, poses: NDArray[np.float64], turning: float) -> None:
        every = max(1, round(0.5 * self.radius / self.drive.step))
        wp = np.zeros(len(poses), dtype=bool)
        wp[::every] = True
        wp[-1] = True
        self.drive.add(poses, TURN, wp)
        self.drive.turning_length += turning

    def go_to(self, q: NDArray[np.float64]) -> None:
        """From the current pose to pose Q: a Dubins curve if it stays on water, else the water path."""
        p = self.drive.pose()
        got = self.dubins(p, q)
        if got is not None:
            self.add_turn(*got)
            return
        a, b = p[:2], q[:2]
        pts = [a] if leg_is_clear(self.survey, self.nav, a, b) else [a, *water_leg(self.survey, self.nav, a, b)]
        pts.append(b)
        yaws = [p[2]]
        yaws += [math.atan2(n[1] - m[1], n[0] - m[0]) for m, n in itertools.pairwise(pts[1:])]
        yaws.append(q[2])
        poses = [np.array([*pt, y]) for pt, y in zip(pts, yaws, strict=True)]
        for u, w in itertools.pairwise(poses):
            got = self.dubins(u, w)
            if got is None:
                self.drive.sharp_corners += 1
                self.add_turn(self.straight(u, w), 0.0)
            else:
                self.add_turn(*got)

    def add_line(self, a: NDArray[np.float64], b: NDArray[np.float64]) -> None:
        poses = self.straight(np.array([*a, 0.0]), np.array([*b, 0.0]))
        wp = np.zeros(len(poses), dtype=bool)
        wp[[0, -1]] = True
        self.drive.add(poses, LINE, wp)
        self.drive.lines.append((np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)))


def _pose(xy: NDArray[np.float64], d: NDArray[np.float64]) -> NDArray[np.float64]:
    return np.array([xy[0], xy[1], math.atan2(d[1], d[0])])


def drive_lines(
    survey: Survey,
    cells: list[CellPlan],
    start: tuple[float, float] | None,
    turn_radius: float,
    step: float,
    closed: bool = False,
) -> Driver:
    """Order every cell's lines into one route from ``start`` and join them (see the module text)."""
    drv = Driver(survey, turn_radius, step)
    nav = survey.navigable.copy()
    if start is not None and survey.over_water(np.array([start]), np.ones_like(nav))[0]:
        r, c = survey.bathy.cell_of(np.array([start[0]]), np.array([start[1]]))
        nav[r[0], c[0]] = True  # the dock's own cell
    drv.nav = nav
    remaining = {i: list(range(len(c.lines))) for i, c in enumerate(cells) if c.lines}
    here = None if start is None else np.asarray(start, dtype=np.float64)
    pending: tuple[NDArray[np.float64], NDArray[np.float64]] | None = None  # current line: start, end
    cid: int | None = None
    while remaining:
        if here is None:
            cid, li, fwd = next(iter(remaining)), 0, True
        else:
            cid, li, fwd = _nearest_entry(cells, remaining, here, pending, cid, drv)
        remaining[cid].remove(li)
        if not remaining[cid]:
            del remaining[cid]
        a, b = _ends(cells[cid].lines[li], fwd)
        if pending is None:
            if here is not None:
                first = np.array([*here, math.atan2(a[1] - here[1], a[0] - here[0])])
                drv.drive.add(first[None, :], TURN, np.array([True]))
                drv.go_to(_pose(a, b - a))
            pending = (a, b)
        else:
            pending = _join(drv, pending, (a, b))
        here = pending[1]
    assert pending is not None
    drv.add_line(*pending)
    if closed and start is not None:
        home = np.asarray(start, dtype=np.float64)
        drv.go_to(np.array([*home, drv.drive.pose()[2]]))
    return drv


def _ends(line: SurveyLine, forward: bool) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    a, b = np.asarray(line.a, dtype=np.float64), np.asarray(line.b, dtype=np.float64)
    return (a, b) if forward else (b, a)


def _nearest_entry(
    cells: list[CellPlan],
    remaining: dict[int, list[int]],
    here: NDArray[np.float64],
    pending: tuple[NDArray[np.float64], NDArray[np.float64]] | None,
    current: int | None,
    drv: Driver,
) -> tuple[int, int, bool]:
    """(cell, line, forward) to go to next: within the current cell the shortest Dubins
    connection among the nearest lines, else the nearest line end of any cell."""
    pool = remaining.get(current) if current is not None else None
    keys = [(current, i) for i in pool] if pool else [(c, i) for c, lines in remaining.items() for i in lines]
    ends = np.array([[*cells[c].lines[i].a, *cells[c].lines[i].b] for c, i in keys]).reshape(-1, 2, 2)
    dist = np.hypot(*(ends - here[None, None, :]).transpose(2, 0, 1))  # K×2
    flat = np.argsort(dist.ravel())[: 2 * CANDIDATES]
    if not pool or pending is None:
        k, e = divmod(int(flat[0]), 2)
        return keys[k][0], keys[k][1], e == 0
    d = pending[1] - pending[0]
    p = _pose(pending[1], d if np.any(d) else np.array([1.0, 0.0]))
    best, choice = math.inf, (keys[0][0], keys[0][1], True)
    for f in flat:
        k, e = divmod(int(f), 2)
        a, b = _ends(cells[keys[k][0]].lines[keys[k][1]], e == 0)
        q = _pose(a, b - a if np.any(b != a) else np.array([1.0, 0.0]))
        length = shortest_path(tuple(p), tuple(q), drv.radius).length
        if length < best:
            best, choice = length, (keys[k][0], keys[k][1], e == 0)
    return choice


def _join(
    drv: Driver,
    pending: tuple[NDArray[np.float64], NDArray[np.float64]],
    nxt: tuple[NDArray[np.float64], NDArray[np.float64]],
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Drive the pending line and turn onto the next one, pulling both ends back if the turn
    needs it; returns the next line as it will be driven (its start possibly moved in)."""
    (a0, b0), (a1, b1) = pending, nxt
    d0, d1 = b0 - a0, b1 - a1
    l0, l1 = float(np.hypot(*d0)), float(np.hypot(*d1))
    u0 = d0 / l0 if l0 > 0 else np.array([1.0, 0.0])
    u1 = d1 / l1 if l1 > 0 else np.array([1.0, 0.0])
    for trim in TRIMS:
        t = trim * drv.radius
        if t > 0 and (2 * t > l0 or 2 * t > l1):
            break
        end, begin = b0 - t * u0, a1 + t * u1
        got = drv.dubins(_pose(end, u0), _pose(begin, u1))
        if got is not None:
            drv.add_line(a0, end)
            drv.add_turn(*got)
            return begin, b1
    drv.add_line(a0, b0)
    drv.go_to(_pose(a1, u1))
    return a1, b1
