"""The boat: a deterministic track along a path of waypoints, some with a dwell.

The Jetyak is modelled in the ``map`` frame (ENU m) at ``STEP_S``: it steers toward a point a
look-ahead distance along the current leg (so a current that pushes it off the line is
steered back), its yaw rate follows the command with a time constant and a limit, and its
speed through the water follows the command with an acceleration limit, slowing to stop at
a dwell point. At a dwell point it holds station against the current (the hull's thrusters
cancel the drift, with a proportional pull back to the point) for the dwell time, counted
from when it first comes within the arrival radius. Ground velocity = water velocity + current.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

STEP_S = 0.02  # s: the IMU rate, 50 Hz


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

    @property
    def duration(self) -> float:
        return float(self.t[-1])


def _wrap(a: float) -> float:
    return math.atan2(math.sin(a), math.cos(a))


def drive(
    path: Sequence[Waypoint],
    boat: BoatModel,
    *,
    start: tuple[float, float, float] | None = None,
    max_time: float = 36_000.0,
    tail: float = 2.0,
) -> Track:
    """Drive ``path`` from ``start`` (x, y, yaw; default: at the first waypoint facing the
    second), ending ``tail`` s after the last waypoint is done (or at ``max_time``)."""
    if not path:
        raise ValueError('an empty path')
    if start is None:
        nxt = path[1] if len(path) > 1 else path[0]
        start = (path[0].x, path[0].y, math.atan2(nxt.y - path[0].y, nxt.x - path[0].x))
    x, y, yaw = start
    r = u = 0.0
    i, held, holding = 0, 0.0, False
    prev = (x, y)
    cx, cy = boat.current
    rows: list[tuple[float, ...]] = []
    done_at = None
    steps = round(max_time / STEP_S)
    for k in range(steps + 1):
        t = k * STEP_S
        if done_at is not None and t - done_at >= tail:
            break
        if i < len(path):
            wp = path[i]
            dx, dy = wp.x - x, wp.y - y
            dist = math.hypot(dx, dy)
            if not holding and dist <= boat.arrive_radius:
                holding, held = wp.dwell > 0, 0.0
                if not holding:
                    prev, i = (wp.x, wp.y), i + 1
            if holding and held >= wp.dwell:
                holding, prev, i = False, (wp.x, wp.y), i + 1
        if i >= len(path) and done_at is None:
            done_at = t
        if holding:
            wp = path[i]
            wx, wy = -cx + boat.hold_gain * (wp.x - x), -cy + boat.hold_gain * (wp.y - y)
            norm = math.hypot(wx, wy)
            if norm > boat.speed:
                wx, wy = wx * boat.speed / norm, wy * boat.speed / norm
            yaw_cmd = math.atan2(-cy, -cx) if math.hypot(cx, cy) > 1e-6 else yaw
            r_cmd = max(-boat.max_yaw_rate, min(boat.max_yaw_rate, _wrap(yaw_cmd - yaw) / boat.yaw_time_constant))
            u_new = math.hypot(wx, wy)
            held += STEP_S
        else:
            if i < len(path):
                wp = path[i]
                aim = _lookahead(prev, (wp.x, wp.y), (x, y), boat.lookahead)
                yaw_cmd = math.atan2(aim[1] - y, aim[0] - x)
                dist = math.hypot(wp.x - x, wp.y - y)
                slow = wp.dwell > 0 or i == len(path) - 1
                u_cmd = min(boat.speed, math.sqrt(2 * boat.max_accel * dist)) if slow else boat.speed
                u_cmd *= max(0.2, math.cos(_wrap(yaw_cmd - yaw)))  # slow down in a sharp turn
            else:
                yaw_cmd, u_cmd = yaw, 0.0
            r_cmd = max(-boat.max_yaw_rate, min(boat.max_yaw_rate, 2.0 * _wrap(yaw_cmd - yaw)))
            du = max(-boat.max_accel * STEP_S, min(boat.max_accel * STEP_S, u_cmd - u))
            u_new = u + du
            wx, wy = u_new * math.cos(yaw), u_new * math.sin(yaw)
        r += (r_cmd - r) * min(1.0, STEP_S / boat.yaw_time_constant)
        accel = (u_new - u) / STEP_S
        u = u_new
        vx, vy = wx + cx, wy + cy
        rows.append((t, x, y, yaw, r, vx, vy, accel, i if i < len(path) else -1, holding))
        x, y = x + vx * STEP_S, y + vy * STEP_S
        yaw = _wrap(yaw + r * STEP_S)
    cols = list(zip(*rows, strict=True))
    f = [np.asarray(c, dtype=np.float64) for c in cols[:8]]
    return Track(*f, np.asarray(cols[8], dtype=np.int64), np.asarray(cols[9], dtype=bool))


def _lookahead(
    a: tuple[float, float], b: tuple[float, float], p: tuple[float, float], ahead: float
) -> tuple[float, float]:
    """The point ``ahead`` m along leg A→B beyond the foot of P's perpendicular (B at most)."""
    lx, ly = b[0] - a[0], b[1] - a[1]
    length = math.hypot(lx, ly)
    if length < 1e-9:
        return b
    s = ((p[0] - a[0]) * lx + (p[1] - a[1]) * ly) / length
    s = min(length, max(0.0, s) + ahead)
    return a[0] + lx * s / length, a[1] + ly * s / length
