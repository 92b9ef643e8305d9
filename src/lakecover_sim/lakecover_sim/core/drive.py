"""The boat: a deterministic track along a path of waypoints, some with a dwell.

The Jetyak is modelled in the ``map`` frame (ENU m) at ``STEP_S``: it steers toward a point a
look-ahead distance along its path (so a current that pushes it off the line is steered
back; on a sampled curve the aim runs on past the samples), its yaw rate follows the
command with a time constant and a limit, and its speed through the water follows the
command with an acceleration limit, slowing to stop at a dwell point. At a dwell point it
holds station against the current (the hull's thrusters cancel the drift, with a
proportional pull back to the point) for the dwell time, counted from when it first comes
within the arrival radius; a waypoint without a dwell is reached within that radius or once
the boat is past it along its leg. Ground velocity = water velocity + current.
"""

from __future__ import annotations

import math
import random
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

STEP_S = 0.02  # s: the IMU rate, 50 Hz
SMOOTH_BEND = math.radians(30.0)  # guidance looks ahead past a waypoint that bends the path less than this
Point = tuple[float, float]


@dataclass(frozen=True)
class Waypoint:
    """A point of the path (map frame, m) and the time to hold station there (s; 0 = pass)."""

    x: float
    y: float
    dwell: float = 0.0


@dataclass(frozen=True)
class BoatModel:
    """Survey speed (m/s), turn and speed dynamics, guidance, and the current (m/s east, north)."""

    speed: float = 1.5
    max_yaw_rate: float = math.radians(25.0)  # rad/s
    yaw_time_constant: float = 1.5  # s: yaw rate follows the command
    max_accel: float = 0.4  # m/s²
    lookahead: float = 6.0  # m along the leg
    arrive_radius: float = 1.0  # m: a waypoint is reached within this
    hold_gain: float = 0.5  # 1/s: pull back to a dwell point
    current: tuple[float, float] = (0.0, 0.0)


@dataclass(frozen=True)
class NavError:
    """The GPS position's wandering offset: sigma (m, each axis) and correlation time (s)."""

    sigma: float = 0.8
    tau: float = 60.0


@dataclass(frozen=True)
class Track:
    """The boat's true state every ``STEP_S`` from ``t[0] = 0``: position (m), yaw (rad, ENU),
    yaw rate (rad/s), ground velocity (m/s), surge acceleration (m/s²), and which waypoint it
    is heading for or holding at (−1 once the path is done)."""

    t: NDArray[np.float64]
    x: NDArray[np.float64]
    y: NDArray[np.float64]
    yaw: NDArray[np.float64]
    yaw_rate: NDArray[np.float64]
    vx: NDArray[np.float64]
    vy: NDArray[np.float64]
    accel: NDArray[np.float64]
    target: NDArray[np.int64]
    holding: NDArray[np.bool_]
    ex: NDArray[np.float64]  # GPS offset (m) the autopilot steered on
    ey: NDArray[np.float64]

    @property
    def duration(self) -> float:
        return float(self.t[-1])


@dataclass(frozen=True)
class BoatState:
    """One step of the track (see :class:`Track`)."""

    t: float
    x: float
    y: float
    yaw: float
    yaw_rate: float
    vx: float
    vy: float
    accel: float
    target: int
    holding: bool
    ex: float
    ey: float


def _wrap(a: float) -> float:
    return math.atan2(math.sin(a), math.cos(a))


class Boat:
    """The boat stepped ``STEP_S`` at a time along a path that may be replaced on the way."""

    def __init__(
        self,
        path: Sequence[Waypoint],
        model: BoatModel,
        *,
        start: tuple[float, float, float] | None = None,
        nav: NavError | None = None,
        seed: int = 1,
    ) -> None:
        if not path:
            raise ValueError('an empty path')
        self.path = list(path)
        self.model = model
        self.i = 0
        if start is None:  # at the first waypoint (done), facing the second
            nxt = path[1] if len(path) > 1 else path[0]
            start = (path[0].x, path[0].y, math.atan2(nxt.y - path[0].y, nxt.x - path[0].x))
            self.i = 1 if path[0].dwell == 0 else 0
        self.x, self.y, self.yaw = start
        self.r = self.u = 0.0
        self.held, self.holding = 0.0, False
        self.prev = (self.x, self.y)
        self.k = 0
        self.done: list[Waypoint] = list(path[: self.i])  # waypoints reached, in order
        self._rng = random.Random(seed)
        sigma = 0.0 if nav is None else nav.sigma
        self._decay = 1.0 if nav is None else math.exp(-STEP_S / nav.tau)
        self._kick = sigma * math.sqrt(1.0 - self._decay**2)
        self.ex, self.ey = self._rng.gauss(0.0, sigma), self._rng.gauss(0.0, sigma)

    @property
    def finished(self) -> bool:
        return self.i >= len(self.path)

    def set_path(self, path: Sequence[Waypoint], target: int) -> None:
        """Follow ``path`` from its waypoint ``target``; a dwell under way goes on if its
        waypoint is still on the new path at or after ``target``."""
        current = self.path[self.i] if self.i < len(self.path) else None
        new = list(path)
        keep = next((j for j in range(target, len(new)) if new[j] == current), None) if self.holding else None
        self.path = new
        if keep is not None:
            self.i = keep
            return
        self.i, self.holding = target, False
        self.prev = (new[target - 1].x, new[target - 1].y) if 0 < target <= len(new) else (self.x, self.y)

    def step(self) -> BoatState:
        """The state now, then move on by one step."""
        m = self.model
        cx, cy = m.current
        t = self.k * STEP_S
        rng = self._rng
        self.ex = self._decay * self.ex + rng.gauss(0.0, self._kick)
        self.ey = self._decay * self.ey + rng.gauss(0.0, self._kick)
        gx, gy = self.x + self.ex, self.y + self.ey  # where the GPS says the boat is
        path = self.path
        if self.i < len(path):
            wp = path[self.i]
            if not self.holding and (math.hypot(wp.x - gx, wp.y - gy) <= m.arrive_radius or self._passed(wp, gx, gy)):
                self.holding, self.held = wp.dwell > 0, 0.0
                if not self.holding:
                    self._reached(wp)
            if self.holding and self.held >= wp.dwell:
                self.holding = False
                self._reached(wp)
        if self.holding:
            wp = path[self.i]
            wx, wy = -cx + m.hold_gain * (wp.x - gx), -cy + m.hold_gain * (wp.y - gy)
            norm = math.hypot(wx, wy)
            if norm > m.speed:
                wx, wy = wx * m.speed / norm, wy * m.speed / norm
            yaw_cmd = math.atan2(-cy, -cx) if math.hypot(cx, cy) > 1e-6 else self.yaw
            r_cmd = max(-m.max_yaw_rate, min(m.max_yaw_rate, _wrap(yaw_cmd - self.yaw) / m.yaw_time_constant))
            u_new = math.hypot(wx, wy)
            self.held += STEP_S
        else:
            if self.i < len(path):
                wp = path[self.i]
                aim = _lookahead(self.prev, path[self.i :], (gx, gy), m.lookahead)
                yaw_cmd = math.atan2(aim[1] - gy, aim[0] - gx)
                dist = math.hypot(wp.x - gx, wp.y - gy)
                slow = wp.dwell > 0 or self.i == len(path) - 1
                u_cmd = min(m.speed, math.sqrt(2 * m.max_accel * dist)) if slow else m.speed
                u_cmd *= max(0.2, math.cos(_wrap(yaw_cmd - self.yaw)))  # slow down in a sharp turn
            else:
                yaw_cmd, u_cmd = self.yaw, 0.0
            r_cmd = max(-m.max_yaw_rate, min(m.max_yaw_rate, 2.0 * _wrap(yaw_cmd - self.yaw)))
            du = max(-m.max_accel * STEP_S, min(m.max_accel * STEP_S, u_cmd - self.u))
            u_new = self.u + du
            wx, wy = u_new * math.cos(self.yaw), u_new * math.sin(self.yaw)
        self.r += (r_cmd - self.r) * min(1.0, STEP_S / m.yaw_time_constant)
        accel = (u_new - self.u) / STEP_S
        self.u = u_new
        vx, vy = wx + cx, wy + cy
        target = self.i if self.i < len(path) else -1
        state = BoatState(t, self.x, self.y, self.yaw, self.r, vx, vy, accel, target, self.holding, self.ex, self.ey)
        self.x, self.y = self.x + vx * STEP_S, self.y + vy * STEP_S
        self.yaw = _wrap(self.yaw + self.r * STEP_S)
        self.k += 1
        return state

    def _passed(self, wp: Waypoint, gx: float, gy: float) -> bool:
        """A waypoint without a dwell is also reached once the boat (at GPS position gx, gy) is
        past the line through it square to the leg: on a densely sampled path (survey lines)
        the boat need not come within the arrival radius of every sample."""
        if wp.dwell > 0:
            return False
        lx, ly = wp.x - self.prev[0], wp.y - self.prev[1]
        return (gx - wp.x) * lx + (gy - wp.y) * ly >= 0.0 and (lx != 0.0 or ly != 0.0)

    def _reached(self, wp: Waypoint) -> None:
        self.done.append(wp)
        self.prev, self.i = (wp.x, wp.y), self.i + 1


def track_of(states: Sequence[BoatState]) -> Track:
    """The states as a :class:`Track` of arrays."""
    cols = {f: [getattr(s, f) for s in states] for f in BoatState.__dataclass_fields__}
    kinds = {'target': np.int64, 'holding': bool}
    return Track(**{f: np.asarray(v, dtype=kinds.get(f, np.float64)) for f, v in cols.items()})


def drive(
    path: Sequence[Waypoint],
    boat: BoatModel,
    *,
    start: tuple[float, float, float] | None = None,
    max_time: float = 36_000.0,
    tail: float = 2.0,
    nav: NavError | None = None,
    seed: int = 1,
) -> Track:
    """Drive ``path`` from ``start`` (x, y, yaw; default: at the first waypoint facing the
    second), ending ``tail`` s after the last waypoint is done (or at ``max_time``), steering
    on a GPS position off by ``nav`` (None: on the truth); ``seed`` seeds that offset."""
    b = Boat(path, boat, start=start, nav=nav, seed=seed)
    states = []
    done_at = None
    while b.k * STEP_S <= max_time:
        if done_at is None and b.finished:
            done_at = b.k * STEP_S
        if done_at is not None and b.k * STEP_S - done_at >= tail:
            break
        states.append(b.step())
    return track_of(states)


def _lookahead(a: tuple[float, float], ahead_of: Sequence[Waypoint], p: tuple[float, float], ahead: float) -> Point:
    """The point ``ahead`` m along the path beyond the foot of P's perpendicular on the leg from A
    to the first waypoint of ``ahead_of``. The aim runs on past waypoints without a dwell where the
    path bends by at most ``SMOOTH_BEND`` (a sampled curve: pure pursuit), and stops at a dwell
    point, a sharp corner or the end (a corner is turned at, not cut, so a route round land
    stays off it)."""
    b = (ahead_of[0].x, ahead_of[0].y)
    lx, ly = b[0] - a[0], b[1] - a[1]
    length = math.hypot(lx, ly)
    if length < 1e-9:
        return b
    left = max(0.0, ((p[0] - a[0]) * lx + (p[1] - a[1]) * ly) / length) + ahead
    for j, wp in enumerate(ahead_of):
        if left <= length:
            return a[0] + lx * left / length, a[1] + ly * left / length
        left -= length
        if wp.dwell > 0 or j + 1 == len(ahead_of):
            break
        nxt = ahead_of[j + 1]
        mx, my = nxt.x - wp.x, nxt.y - wp.y
        seg = math.hypot(mx, my)
        if seg < 1e-9 or abs(_wrap(math.atan2(my, mx) - math.atan2(ly, lx))) > SMOOTH_BEND:
            break
        a, lx, ly, length = (wp.x, wp.y), mx, my, seg
    return ahead_of[j].x, ahead_of[j].y
