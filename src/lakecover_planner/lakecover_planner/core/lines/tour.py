"""The drivable path: survey lines ordered into one route from the start, joined by Dubins
turns that keep to navigable water, sampled at a set spacing.

The order and direction of the lines comes from :mod:`.order`. Each turn is tried with both
line ends pulled back by each of ``TRIMS`` turning radii (a pulled-back end lets a sharp
bend become a fillet, and a turn at a shore stay on water), keeping the shortest turn that
stays on navigable water, trying every Dubins word, not just the shortest, so a turn may go
the other way round (a pull-back costs ``TRIM_COST`` of the line it drops rather than saving
it: the end it leaves unseen costs a nudge or a repair run); failing all of them the boat
follows the shortest water path (passage), with Dubins pieces between its pass points where
they stay on water, and where one does not, a curvature-constrained search (:mod:`.curvepath`)
from the pulled-back ends finds the way. A line no drivable path reaches is left out (its
cells go to repair runs), so no bend of the path is ever tighter than the turning radius.
"""

from __future__ import annotations

import hashlib
import heapq
import itertools
import math
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from lakecover_common.errors import LakecoverError
from lakecover_planner.core.lines import polyline
from lakecover_planner.core.lines.curvepath import CurvePath, search
from lakecover_planner.core.lines.dubins import all_paths, probe_points, shortest_length
from lakecover_planner.core.lines.onwater import WaterCheck
from lakecover_planner.core.lines.order import order_lines
from lakecover_planner.core.lines.pattern import CellPlan, SurveyLine
from lakecover_planner.core.lines.turnproof import TurnProof
from lakecover_planner.core.passage import SAMPLES_PER_CELL, leg_is_clear, water_leg
from lakecover_planner.core.survey import Survey

TRIMS = (0.0, 0.5, 1.0, 1.5, 2.0, 3.0, 4.0)  # line-end pull-backs tried for a turn, in turning radii
TRIM_COST = 0.1  # a turn's cost counts this share of the line its pull-backs drop (their ends need repair)
LINE, TURN = 0, 1  # sample kinds: on a survey line, on a connection (Dubins pieces, arcs of the turning radius)
# parts of the path, by what they are for: straight survey lines, shore rings, turns from one line
# onto the next, transits (from the start, between cells, wherever a turn had to follow the water
# path), repair runs to holidays and detours spliced in toward them (see detour), the length nudges add (see nudge)
PARTS = ('line', 'ring', 'turn', 'transit', 'repair', 'nudge')
HEADINGS = 8  # directions tried where the heading at a point is free
CIRCLE_SAMPLES = 32  # a turning circle is checked on water as a polygon of this many sides
ESCAPE_EXPANSIONS = 150  # search budget for a way from a line end to where the boat can turn (see can_leave)
LEAVE_TRIES = 2  # arrivals not free to turn that are searched for a way on (see leaving)


@dataclass
class Drive:
    """The path as the boat drives it (grid units), sampled every ``step``."""

    step: float
    xy: list[NDArray[np.float64]] = field(default_factory=list)
    yaw: list[NDArray[np.float64]] = field(default_factory=list)
    kind: list[NDArray[np.int8]] = field(default_factory=list)
    waypoint: list[NDArray[np.bool_]] = field(default_factory=list)
    turning_length: float = 0.0  # on the turning circles
    lines: list[NDArray[np.float64]] = field(default_factory=list)  # survey lines as driven (polylines)
    parts: dict[str, float] = field(default_factory=dict)  # path length by part (see PARTS)

    def add(self, poses: NDArray[np.float64], kind: int, waypoints: NDArray[np.bool_], part: str = 'turn') -> None:
        if self.xy:
            poses, waypoints = poses[1:], waypoints[1:]  # the first pose repeats the last one added
        if len(poses):
            gap = float(np.hypot(*(poses[0, :2] - self.xy[-1][-1]))) if self.xy else 0.0
            self.parts[part] = self.parts.get(part, 0.0) + gap + polyline.length(poses[:, :2])
            self.xy.append(poses[:, :2])
            self.yaw.append(poses[:, 2])
            self.kind.append(np.full(len(poses), kind, dtype=np.int8))
            self.waypoint.append(waypoints)

    def bend(self, xy: NDArray[np.float64], source: NDArray[np.intp], part: str, every: int) -> None:
        """Take the path samples ``xy`` for the ones driven so far (``source``: for each, the index
        in :meth:`arrays` of the sample it moved from, −1 for one added, which joins the next
        sample's piece): headings follow the new chords, a survey line whose samples moved is that
        polyline now, with a waypoint every ``every`` samples as a bent line has (so a mission
        follows the bend), a piece none of whose samples is kept is dropped (with its line), and
        the length gained counts as ``part``."""
        gained = polyline.length(xy) - polyline.length(np.vstack(self.xy))
        sizes = [len(c) for c in self.xy]
        piece = np.repeat(np.arange(len(sizes)), sizes)
        wp = np.concatenate(self.waypoint)
        src = np.asarray(source)
        nxt = np.minimum.accumulate(np.where(src >= 0, src, len(piece))[::-1])[::-1]  # the next kept sample
        owner = piece[np.minimum(nxt, len(piece) - 1)]
        line = -1
        gone: list[int] = []  # pieces every sample of which was replaced (by a detour), and their lines
        gone_lines: list[int] = []
        last: NDArray[np.float64] | None = None  # the last sample of the pieces before
        for j in range(len(sizes)):
            line += int(self.kind[j][0] == LINE)
            at = np.flatnonzero(owner == j)
            new = xy[at]
            if len(new) == 0:
                gone.append(j)
                if self.kind[j][0] == LINE:
                    gone_lines.append(line)
                continue
            if len(new) == len(self.xy[j]) and np.array_equal(new, self.xy[j]):
                last = new[-1:]
                continue
            whole = np.vstack([last, new]) if last is not None else new
            d = np.diff(whole, axis=0)
            yaw = np.arctan2(d[:, 1], d[:, 0])
            self.yaw[j] = yaw if last is not None else np.concatenate([yaw[:1], yaw])
            self.xy[j] = new
            self.kind[j] = np.full(len(new), self.kind[j][0], dtype=np.int8)
            self.waypoint[j] = np.where(src[at] >= 0, wp[np.maximum(src[at], 0)], False)
            self.waypoint[j][::every] = True  # a bent piece is followed by waypoints along it
            self.waypoint[j][-1] = True
            if self.kind[j][0] == LINE:
                self.lines[line] = whole
            last = new[-1:]
        for j in reversed(gone):
            del self.xy[j], self.yaw[j], self.kind[j], self.waypoint[j]
        for k in reversed(gone_lines):
            del self.lines[k]
        self.parts[part] = self.parts.get(part, 0.0) + gained

    def copy(self) -> Drive:
        """A copy that can be driven on without changing this one (the pieces are shared, never changed in place)."""
        return Drive(
            self.step,
            list(self.xy),
            list(self.yaw),
            list(self.kind),
            list(self.waypoint),
            self.turning_length,
            list(self.lines),
            dict(self.parts),
        )

    def length(self) -> float:
        """Length of the path so far (grid units)."""
        return float(sum(polyline.length(xy) for xy in self.xy)) + sum(
            float(np.hypot(*(b[0] - a[-1]))) for a, b in itertools.pairwise(self.xy)
        )

    def pose(self) -> NDArray[np.float64]:
        return np.array([*self.xy[-1][-1], self.yaw[-1][-1]])

    def arrays(self) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.int8], NDArray[np.bool_]]:
        return np.vstack(self.xy), np.concatenate(self.yaw), np.concatenate(self.kind), np.concatenate(self.waypoint)


class Driver:
    """Builds a :class:`Drive` over a survey's navigable water."""

    def __init__(self, survey: Survey, turn_radius: float, step: float, navigable: NDArray[np.bool_] | None = None):
        self.survey = survey
        self.radius = turn_radius
        self.nav = survey.station_water if navigable is None else navigable
        self.drive = Drive(step)
        self.part = 'transit'  # what go_to's connections count as (see PARTS)
        self.joins: list[tuple[NDArray[np.float64], NDArray[np.float64]]] = []  # (line end, next start) of each turn
        self.unreachable = np.zeros(survey.surveyed.shape, dtype=bool)  # unseen cells no drivable path reaches
        self.notes: list[str] = []  # what the drive could not do at this turning radius (for the plan's warnings)
        self.order: list[tuple[int, bool]] = []  # the lines' (index, forward) in the order driven (see drive_lines)
        self.searches = 0  # curvature-constrained searches run (see curve): the costly part of a drive
        self._proof: TurnProof | None = None  # for never_free, made when first asked ...
        self._never_free: tuple[NDArray[np.bool_], dict[bytes, bool]] | None = None  # ... its answers on which water
        self.memo: dict[tuple, object] | None = None  # searches' answers by their exact inputs (see curve), if kept
        self._water_key: tuple[NDArray[np.bool_], bytes] | None = None  # the water's digest, for memo keys
        self._check: WaterCheck | None = None  # on-water checks on the current water (see water_check)

    def clear(self, poses: NDArray[np.float64]) -> bool:
        """Whether the polyline through the poses (as published) stays on navigable water
        (:func:`chords_on_water`, answered by :meth:`.onwater.WaterCheck.clear`)."""
        return self.water_check().clear(poses[:, :2])

    def water_check(self) -> WaterCheck:
        """The on-water checks on the driver's current water (made again when ``nav`` is replaced)."""
        if self._check is None or self._check.nav is not self.nav:
            self._check = WaterCheck(self.survey, self.nav)
        return self._check

    def dubins(self, p: NDArray[np.float64], q: NDArray[np.float64]) -> tuple[NDArray[np.float64], float] | None:
        """Sampled Dubins poses P→Q and their turning length: the shortest word that stays on
        water (the others turn the other way or loop), or None if every one leaves it."""
        for path in all_paths(tuple(p), tuple(q), self.radius):
            poses = path.sample(self.drive.step)
            if self.clear(poses):
                return poses, path.turning_length
        return None

    def straight(self, a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64]:
        """Poses along A→B every step, facing along it."""
        n = max(1, math.ceil(float(np.hypot(*(b[:2] - a[:2]))) / self.drive.step))
        t = np.linspace(0.0, 1.0, n + 1)[:, None]
        yaw = math.atan2(b[1] - a[1], b[0] - a[0]) if np.any(b[:2] != a[:2]) else a[2]
        xy = a[None, :2] + t * (b[:2] - a[:2])[None, :]
        return np.column_stack([xy, np.full(n + 1, yaw)])

    def add_turn(self, poses: NDArray[np.float64], turning: float, kind: int = TURN, part: str | None = None) -> None:
        every = max(1, round(0.5 * self.radius / self.drive.step))
        wp = np.zeros(len(poses), dtype=bool)
        wp[::every] = True
        wp[-1] = True
        self.drive.add(poses, kind, wp, part or self.part)
        self.drive.turning_length += turning

    def go_to(self, q: NDArray[np.float64], free_heading: bool = False, search: bool = True) -> bool:
        """From the current pose to pose Q: a Dubins curve if it stays on water, else along the
        water path, with Dubins pieces between its pass points (each passed in whichever of
        ``HEADINGS`` directions gives the shortest piece on water); where none stays on water,
        with ``search``, the rest of the way is searched for (:meth:`curve`, from the last pass
        point reached, else from the pose it set out from). With ``free_heading`` Q's heading is
        free too. False, with the drive as it was, if no drivable path was found."""
        got = self.reach(q, free_heading)
        if got is not None:
            self.add_turn(*got)
            return True
        a, b = self.drive.pose()[:2], q[:2]
        pts = [a] if leg_is_clear(self.survey, self.nav, a, b) else [a, *water_leg(self.survey, self.nav, a, b)]
        pts.append(b)
        before = self.drive.copy()
        for i in range(1, len(pts)):
            last = i == len(pts) - 1
            n = pts[i] if last else pts[i + 1]
            yaw = q[2] if last else math.atan2(n[1] - pts[i][1], n[0] - pts[i][0])
            got = self.reach(np.array([*pts[i], yaw]), free_heading or not last)
            if got is not None:
                self.add_turn(*got)
                continue
            found = self.curve(self.drive.pose(), q, free_heading, np.array(pts[i - 1 :])) if search else None
            if found is None and i > 1 and search:
                self.drive = before.copy()
                found = self.curve(self.drive.pose(), q, free_heading, np.array(pts))
            if found is None:
                self.drive = before
                return False
            self.add_turn(found.poses, found.turning_length)
            return True
        return True

    def curve(
        self,
        starts: NDArray[np.float64],
        goals: NDArray[np.float64],
        free: bool = False,
        via: NDArray[np.float64] | None = None,
        start_costs: NDArray[np.float64] | None = None,
        goal_costs: NDArray[np.float64] | None = None,
    ) -> CurvePath | None:
        """A path of bends ≥ the turning radius on water from one of the poses ``starts`` to one of
        ``goals`` (:func:`.curvepath.search`; a free-heading goal is reached free to turn), or None."""
        key = ('curve', self.water_key(), _exact(starts), _exact(goals), free, _exact(via), _exact(start_costs),
               _exact(goal_costs))  # fmt: skip
        if self.memo is not None and key in self.memo:
            return self.memo[key]  # type: ignore[return-value]
        self.searches += 1
        found = search(
            self.survey, self.nav, starts, goals, self.radius, self.drive.step, free=free,
            start_costs=start_costs, goal_costs=goal_costs, arrive=lambda pose: free_to_turn(self, pose), via=via,
            water_check=self.water_check(),
        )  # fmt: skip
        found = found if found is not None and self.clear(found.poses) else None
        if self.memo is not None:
            self.memo[key] = found
        return found

    def water_key(self) -> tuple[float, float, bytes]:
        """What a search's answer depends on besides its inputs: turning radius, step and water (a digest)."""
        if self._water_key is None or self._water_key[0] is not self.nav:
            digest = hashlib.sha256(repr(self.nav.shape).encode())  # a 10 × 20 grid is not a 20 × 10 one
            digest.update(np.ascontiguousarray(self.nav).tobytes())
            self._water_key = (self.nav, digest.digest())
        return self.radius, self.drive.step, self._water_key[1]

    def never_free(self, q: NDArray[np.float64]) -> bool:
        """Whether it is proved that no pose at the point Q is free to turn on the driver's water
        (:func:`free_to_turn`; :class:`.turnproof.TurnProof`); False where not proved."""
        if self._proof is None:
            self._proof = TurnProof(self.survey, self.radius, CIRCLE_SAMPLES)
        if self._never_free is None or self._never_free[0] is not self.nav:
            self._never_free = (self.nav, {})
        known = self._never_free[1]
        key = np.asarray(q[:2], dtype=np.float64).tobytes()
        if key not in known:
            known[key] = self._proof.never_free(self.nav, q[:2])
        return known[key]

    def reach(self, q: NDArray[np.float64], free: bool) -> tuple[NDArray[np.float64], float] | None:
        """The shortest Dubins piece on water from the current pose to Q; if ``free``, in any of
        ``HEADINGS`` directions, the one :func:`leaving` picks (a pass point at the shore reached
        facing the land is a dead end)."""
        goals = [np.array([q[0], q[1], q[2] + 2 * math.pi * k / HEADINGS]) for k in range(HEADINGS if free else 1)]
        if free:
            # proved never free to turn at Q: only the LEAVE_TRIES shortest are wanted (see leaving)
            pieces = self.pieces(self.drive.pose(), goals, drop=lambda _i: self.never_free(q), keep=LEAVE_TRIES)
            return leaving(self, pieces)
        return next(self.pieces(self.drive.pose(), goals), None)

    def pieces(
        self,
        p: NDArray[np.float64],
        goals: list[NDArray[np.float64]],
        drop: Callable[[int], bool] | None = None,
        keep: int = 0,
    ) -> Iterator[tuple[NDArray[np.float64], float]]:
        """:meth:`dubins` P → each goal pose (those that exist), shortest as sampled first (ties: in
        the goals' order), computed lazily: a word is sampled and checked on water only once no
        piece shorter than it can be left (its sampled length is at least its length times the
        chord/arc ratio ``sinc`` of a sample step on a turning circle). Once ``keep`` pieces are
        given, the goals (by index) for which ``drop`` holds are left out, unsampled; the others
        come in the same order."""
        h = 0.5 * self.drive.step / self.radius
        shrink = math.sin(h) / h * (1 - 1e-9) if h < math.pi / 2 else 0.0
        words = [all_paths(tuple(p), tuple(g), self.radius) for g in goals]
        # words a sample pose of which is surely off water fail the check: they are not sampled (the same answer)
        flat = [w for ws in words for w in ws]
        probes, owner = probe_points(flat, self.drive.step)
        off = np.zeros(len(flat), dtype=bool)
        off[owner[self.water_check().surely_off(probes)]] = True
        first = np.cumsum([0] + [len(ws) for ws in words])  # each goal's first word in flat
        todo = [(shrink * w[0].length, i, 0) for i, w in enumerate(words)]  # (lower bound, goal, word)
        heapq.heapify(todo)
        found: list[tuple[float, int, NDArray[np.float64], float]] = []
        given = 0
        while todo or found:
            while todo and (not found or todo[0][0] <= found[0][0]):
                _, i, k = heapq.heappop(todo)
                if drop is not None and given >= keep and drop(i):
                    continue
                poses = None if off[first[i] + k] else words[i][k].sample(self.drive.step)
                if poses is not None and self.clear(poses):
                    heapq.heappush(found, (polyline.length(poses[:, :2]), i, poses, words[i][k].turning_length))
                elif k + 1 < len(words[i]):
                    heapq.heappush(todo, (shrink * words[i][k + 1].length, i, k + 1))
            if found:
                _, i, poses, turning = heapq.heappop(found)
                if drop is not None and given >= keep and drop(i):
                    continue
                given += 1
                yield poses, turning

    def leave_end(self) -> bool:
        """Pull the end of the drive back (by the first of ``TRIMS`` that does) where it is a survey
        line's end the boat could not go on from (before repair runs set out from it); whether it did."""
        d = self.drive
        if not d.kind or d.kind[-1][0] != LINE or len(d.xy[-1]) < 2 or can_leave(self, d.pose()[None, :]):
            return False
        ends, _ = _trimmed(d.xy[-1], self.radius, at_end=True)
        cut = next((e for e in ends[1:] if can_leave(self, _end_pose(e)[None, :])), None)
        if cut is None:
            return False
        kept = int(np.sum(polyline.arc_lengths(d.xy[-1]) < polyline.length(cut) - 1e-9))
        part = 'ring' if len(d.lines[-1]) > 2 and 'ring' in d.parts else 'line'  # a nudged line bends too
        d.parts[part] = d.parts.get(part, 0.0) - (polyline.length(d.xy[-1]) - polyline.length(cut))
        d.lines[-1] = polyline.cut(d.lines[-1], 0.0, polyline.length(d.xy[-1]) - polyline.length(cut))
        d.xy[-1] = np.vstack([d.xy[-1][:kept], cut[-1:]])
        d.yaw[-1] = np.append(d.yaw[-1][:kept], _end_pose(cut)[2])
        d.kind[-1] = d.kind[-1][: kept + 1]
        d.waypoint[-1] = np.append(d.waypoint[-1][:kept], True)
        return True

    def go_home(self, home: tuple[float, float]) -> bool:
        """Back to ``home`` facing as the boat does now, else in any heading; False (and a note) if
        no drivable path reaches it."""
        q = np.array([home[0], home[1], self.drive.pose()[2]])
        if self.go_to(q) or self.go_to(q, free_heading=True):
            return True
        self.notes.append(
            f'the path does not return to the start: no path bending no tighter than {self.radius:g} reaches it'
        )
        return False

    def add_line(self, poly: NDArray[np.float64]) -> None:
        """Drive a survey line (a polyline): waypoints at its ends, and along it if it bends."""
        pts = polyline.resample(poly, self.drive.step) if len(poly) == 2 else poly  # a bend keeps its checked vertices
        d = np.diff(pts, axis=0)
        yaw = np.arctan2(d[:, 1], d[:, 0]) if len(d) else np.zeros(0)
        yaw = np.concatenate([yaw, yaw[-1:]]) if len(yaw) else np.zeros(len(pts))
        wp = np.zeros(len(pts), dtype=bool)
        if len(poly) > 2:
            wp[:: max(1, round(0.5 * self.radius / self.drive.step))] = True
        wp[[0, -1]] = True
        self.drive.add(np.column_stack([pts, yaw]), LINE, wp, 'ring' if len(poly) > 2 else 'line')
        self.drive.lines.append(np.asarray(poly, dtype=np.float64))


def free_to_turn(drv: Driver, pose: NDArray[np.float64]) -> bool:
    """Whether a whole turning circle through the pose, to its left or its right, stays on the
    driver's water (then the boat can leave it in any direction)."""
    for side in (1.0, -1.0):
        centre = pose[:2] + side * drv.radius * np.array([-math.sin(pose[2]), math.cos(pose[2])])
        a = pose[2] - side * math.pi / 2 + np.linspace(0.0, 2 * math.pi, CIRCLE_SAMPLES + 1)
        ring = centre + drv.radius * np.column_stack([np.cos(a), np.sin(a)])
        if drv.clear(ring):
            return True
    return False


def room_to_turn(survey: Survey, nav: NDArray[np.bool_], radius: float) -> bool:
    """Whether a turning circle of ``radius`` (grid units) lies over ``nav`` cells anywhere,
    centred on some cell's centre (on water or on an island): the cells the circle passes
    through (sampled a quarter cell apart) all navigable. Where none does, no pose is free to
    turn (:func:`free_to_turn`) and no drivable path can be planned at all."""
    dx, dy = abs(survey.bathy.dx), abs(survey.bathy.dy)
    h, w = nav.shape
    if radius * math.cos(math.pi / 8) >= min((h + 0.5) * dy, (w + 0.5) * dx):
        return False  # wider than the grid: the sample nearest ±90° (or 0°) below would shift by the whole grid
    a = np.linspace(0.0, 2 * math.pi, max(8, math.ceil(8 * math.pi * radius / min(dx, dy))), endpoint=False)
    offsets = np.unique(np.column_stack([np.round(radius * np.sin(a) / dy), np.round(radius * np.cos(a) / dx)]), axis=0)
    fits = np.ones_like(nav)
    for dr, dc in offsets.astype(int):
        shifted = np.zeros_like(nav)  # beyond the grid is no water
        shifted[max(0, -dr) : h - max(0, dr), max(0, -dc) : w - max(0, dc)] = nav[
            max(0, dr) : h - max(0, -dr), max(0, dc) : w - max(0, -dc)
        ]
        fits &= shifted
        if not fits.any():
            return False
    return True


def leaving(
    drv: Driver, pieces: Iterable[tuple[NDArray[np.float64], float]]
) -> tuple[NDArray[np.float64], float] | None:
    """Of Dubins pieces (shortest first), the first that leaves the boat free to turn, else the first
    of the ``LEAVE_TRIES`` shortest from whose end it can get to such a pose (:func:`can_leave`), else None."""
    first = []
    for piece in pieces:
        if free_to_turn(drv, piece[0][-1]):
            return piece
        if len(first) < LEAVE_TRIES:
            first.append(piece)
    return next((piece for piece in first if can_leave(drv, piece[0][-1:])), None)


def can_leave(drv: Driver, poses: NDArray[np.float64]) -> bool:
    """Whether from one of the poses (K×3: a line end, pulled back) a path of bends ≥ the turning
    radius on water reaches a pose free to turn (:func:`free_to_turn`: then it can go on anywhere)."""
    if any(free_to_turn(drv, p) for p in poses):
        return True
    key = ('leave', drv.water_key(), _exact(poses))
    if drv.memo is not None and key in drv.memo:
        return bool(drv.memo[key])
    found = search(drv.survey, drv.nav, poses, np.zeros((0, 3)), drv.radius, drv.drive.step,
                   stop=lambda p: free_to_turn(drv, p), budget=ESCAPE_EXPANSIONS,
                   water_check=drv.water_check()) is not None  # fmt: skip
    if drv.memo is not None:
        drv.memo[key] = found
    return found


def _exact(a: NDArray[np.float64] | None) -> tuple[tuple[int, ...], bytes] | None:
    """An array as a memo key part: its shape and its float64 bytes (the same key only for the same values)."""
    if a is None:
        return None
    a = np.asarray(a, dtype=np.float64)
    return a.shape, a.tobytes()


def _drivable(drv: Driver, poly: NDArray[np.float64]) -> bool:
    """Whether the boat can leave the line at both ends (pulled back as a turn may pull them,
    :data:`TRIMS`): driven to an end it cannot leave, it could not go on, and arriving at one it
    cannot leave backwards it could not have come from anywhere. A line that fails is left out
    (its cells go to repair runs)."""
    if not _moves(poly):
        return True
    for way in (poly, poly[::-1]):
        if not free_to_turn(drv, _end_pose(way)):  # else every pull-back of the end is tried (costlier)
            ends, _ = _trimmed(way, drv.radius, at_end=True)
            if not can_leave(drv, np.array([_end_pose(e) for e in ends])):
                return False
    return True


def chords_on_water(survey: Survey, nav: NDArray[np.bool_], pts: NDArray[np.float64]) -> NDArray[np.bool_]:
    """For each segment of the polyline ``pts``, whether it stays over ``nav`` cells (checked
    SAMPLES_PER_CELL times per cell, as passage checks a leg)."""
    if len(pts) < 2:
        return np.ones(0, dtype=bool)
    dense, owner = polyline.densify(pts, min(abs(survey.bathy.dx), abs(survey.bathy.dy)) / SAMPLES_PER_CELL)
    wet = survey.over_water(dense, nav)
    ok = np.ones(len(pts) - 1, dtype=bool)
    np.logical_and.at(ok, owner, wet)
    starts = np.flatnonzero(np.diff(np.append(-1, owner)))  # a segment's first point is its start vertex ...
    ok[owner[starts[1:]] - 1] &= wet[starts[1:]]  # ... and the previous segment's end
    return ok


def drive_lines(
    survey: Survey,
    cells: list[CellPlan],
    start: tuple[float, float] | None,
    turn_radius: float,
    step: float,
    via: dict[int, NDArray[np.float64]] | None = None,
    order: list[tuple[int, bool]] | None = None,
    memo: dict[tuple, object] | None = None,
) -> Driver:
    """Order every cell's lines into one route from ``start`` and join them (see the module text);
    ``via`` maps a turn's number (0: the one after the first line) to a point it is to pass over
    (a repair point), in the ``order`` given (the ``order`` of an earlier drive of the same cells:
    the tour has a time budget, so ordering again may come out otherwise and the turn numbers
    would name other turns). The driver's ``joins`` are the poses each turn joins, its ``order``
    the lines' (index, forward) as ordered. ``memo``: searches' answers kept by their exact inputs,
    shared by drives of the same survey, turning radius and step (the drive again with ``via``
    asks many of the same ones, and gets the same answers)."""
    drv = Driver(survey, turn_radius, step)
    drv.memo = memo
    nav = survey.station_water.copy()
    if start is not None and survey.over_water(np.array([start]), np.ones_like(nav))[0]:
        r, c = survey.bathy.cell_of(np.array([start[0]]), np.array([start[1]]))
        nav[r[0], c[0]] = True  # the dock's own cell
    drv.nav = nav
    lines = [ln for c in cells for ln in c.lines if _drivable(drv, ln.polyline())]
    ends = np.array([[ln.a, ln.b] for ln in lines], dtype=np.float64).reshape(-1, 2, 2)
    outward = np.array([[_unit(_end_pose(ln.polyline()[::-1])[2]), _unit(_end_pose(ln.polyline())[2])] for ln in lines])
    pending: NDArray[np.float64] | None = None  # the line being driven, not yet joined to the next
    drv.order = order_lines(ends, outward.reshape(-1, 2, 2), start, turn_radius) if order is None else order
    for li, forward in drv.order:
        line = _ends(lines[li], forward)
        if pending is None:
            if start is not None:
                here = np.asarray(start, dtype=np.float64)
                first = np.array([*here, math.atan2(line[0, 1] - here[1], line[0, 0] - here[0])])
                drv.drive.add(first[None, :], TURN, np.array([True]), 'transit')
                got = _enter(drv, line)
                if got is None:  # no drivable path reaches it: the next line is tried first
                    continue
                line = got
            pending = line
        else:
            here = None if via is None else via.get(len(drv.joins))
            drv.joins.append((_end_pose(pending), _start_pose(line)))
            pending = _join(drv, pending, line, here)
    if pending is None:  # nothing wide enough for a line (a replan's scattered rest): repair runs see it
        if start is None:
            raise LakecoverError('no survey line fits the area and there is no start to run to it from: give a start')
        drv.drive.add(np.array([[*start, 0.0]]), TURN, np.array([True]), 'transit')
        return drv
    drv.add_line(pending)
    return drv


def _ends(line: SurveyLine, forward: bool) -> NDArray[np.float64]:
    """The line's polyline in the direction it is to be driven."""
    poly = line.polyline()
    return poly if forward else poly[::-1]


def _start_pose(poly: NDArray[np.float64]) -> NDArray[np.float64]:
    return np.array([*poly[0], polyline.heading(poly, end=False) if _moves(poly) else 0.0])


def _end_pose(poly: NDArray[np.float64]) -> NDArray[np.float64]:
    return np.array([*poly[-1], polyline.heading(poly, end=True) if _moves(poly) else 0.0])


def _unit(yaw: float) -> NDArray[np.float64]:
    return np.array([math.cos(yaw), math.sin(yaw)])


def _moves(poly: NDArray[np.float64]) -> bool:
    return len(poly) > 1 and bool(np.any(poly[-1] != poly[0]) or len(poly) > 2)


def _join(
    drv: Driver, pending: NDArray[np.float64], nxt: NDArray[np.float64], via: NDArray[np.float64] | None = None
) -> NDArray[np.float64]:
    """Drive the pending line and turn onto the next one (over the point ``via`` if given),
    pulling both ends back if the turn needs it; returns the next line as it will be driven
    (its start possibly moved in)."""
    l0, l1 = polyline.length(pending), polyline.length(nxt)
    best: tuple[float, NDArray[np.float64], NDArray[np.float64], tuple[NDArray[np.float64], float]] | None = None
    for trim in TRIMS:
        t = trim * drv.radius
        if t > 0 and (2 * t > l0 or 2 * t > l1):
            break
        end = polyline.cut(pending, 0.0, t) if t > 0 else pending
        begin = polyline.cut(nxt, t, 0.0) if t > 0 else nxt
        got = drv.dubins(_end_pose(end), _start_pose(begin)) if via is None else _turn_via(drv, end, via, begin)
        cost = polyline.length(got[0][:, :2]) + TRIM_COST * 2 * t if got is not None else math.inf
        if got is not None and (best is None or cost < best[0]):
            best = (cost, end, begin, got)
    if best is not None:
        _, end, begin, got = best
        drv.add_line(end)
        drv.add_turn(*got, part='turn')
        return begin
    before = drv.drive.copy()
    drv.add_line(pending)
    if drv.go_to(_start_pose(nxt), search=False):
        return nxt
    drv.drive = before
    ends, end_costs = _trimmed(pending, drv.radius, at_end=True)
    begins, begin_costs = _trimmed(nxt, drv.radius, at_end=False)
    found = drv.curve(
        np.array([_end_pose(e) for e in ends]), np.array([_start_pose(b) for b in begins]),
        via=water_leg(drv.survey, drv.nav, pending[-1], nxt[0]), start_costs=end_costs, goal_costs=begin_costs,
    )  # fmt: skip
    if found is None:  # no drivable path from this line onto the next: one of them is left out, its cells go to repair
        if not drv.drive.xy:
            return nxt
        got = _enter(drv, nxt)  # from where the boat is now, the start of this line (a dead end, maybe)
        return pending if got is None else got
    drv.add_line(ends[found.start])
    drv.add_turn(found.poses, found.turning_length)
    return begins[found.goal]


def _enter(drv: Driver, line: NDArray[np.float64]) -> NDArray[np.float64] | None:
    """Drive from the current pose onto the line's start (pulled back as a turn's may be, where
    the start itself cannot be reached); the line as it will be driven, or None (left as it was)
    where no drivable path reaches it."""
    if drv.go_to(_start_pose(line), search=False):
        return line
    begins, costs = _trimmed(line, drv.radius, at_end=False)
    here = drv.drive.pose()
    way = water_leg(drv.survey, drv.nav, here[:2], line[0])  # the window holds the way round land
    found = drv.curve(here, np.array([_start_pose(b) for b in begins]), via=way, goal_costs=costs)
    if found is None:
        return None
    drv.add_turn(found.poses, found.turning_length)
    return begins[found.goal]


def _trimmed(
    poly: NDArray[np.float64], radius: float, at_end: bool
) -> tuple[list[NDArray[np.float64]], NDArray[np.float64]]:
    """The polyline with its end (or start) pulled back by each of ``TRIMS`` turning radii that
    leaves half of it, and what each pull-back costs a turn (``TRIM_COST`` of the length dropped)."""
    total = polyline.length(poly)
    out, costs = [], []
    for trim in TRIMS:
        t = trim * radius
        if t > 0 and 2 * t > total:
            break
        out.append(poly if t == 0 else polyline.cut(poly, 0.0, t) if at_end else polyline.cut(poly, t, 0.0))
        costs.append(TRIM_COST * t)
    return out, np.array(costs)


def _turn_via(
    drv: Driver, end: NDArray[np.float64], via: NDArray[np.float64], begin: NDArray[np.float64]
) -> tuple[NDArray[np.float64], float] | None:
    """The shortest turn from the end of one line over the point ``via`` onto the start of the
    next whose two Dubins pieces stay on water (headings at the point as :func:`via_headings`)."""
    p, q = _end_pose(end), _start_pose(begin)
    for _, yaw in via_headings(p, via, q, drv.radius):
        here = np.array([via[0], via[1], yaw])
        first = drv.dubins(p, here)
        second = drv.dubins(here, q) if first is not None else None
        if first is not None and second is not None:
            return np.vstack([first[0], second[0][1:]]), first[1] + second[1]
    return None


def via_headings(
    p: NDArray[np.float64], via: NDArray[np.float64], q: NDArray[np.float64], radius: float
) -> list[tuple[float, float]]:
    """(Dubins length P → via → Q, heading at via), shortest first, for the headings tried at a
    point passed on the way: ``HEADINGS`` directions, the one from P and the one on to Q."""
    yaws = [2 * math.pi * k / HEADINGS for k in range(HEADINGS)]
    yaws += [math.atan2(q[1] - via[1], q[0] - via[0]), math.atan2(via[1] - p[1], via[0] - p[0])]
    a, b = (float(p[0]), float(p[1]), float(p[2])), (float(q[0]), float(q[1]), float(q[2]))
    out = []
    for y in yaws:
        v = (float(via[0]), float(via[1]), y)
        out.append((shortest_length(a, v, radius) + shortest_length(v, b, radius), y))
    return sorted(out)
