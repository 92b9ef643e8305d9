"""Dubins curves: the shortest forward path between two poses with a bounded turning radius.

No maintained Dubins package installs on Python 3.11 and 3.12 (``dubins`` 1.0.1 ships C
generated for Python ≤ 3.10 and fails to build; ``fields2cover`` has no wheels and needs
GDAL and OR-tools to build), so the six words LSL, RSR, LSR, RSL, RLR, LRL are solved here
in the normalised form of Shkel & Lumelsky (2001). Poses are (x, y, yaw) with yaw in rad,
CCW from +x (REP 103); lengths are in the poses' units.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

WORDS = ('LSL', 'RSR', 'LSR', 'RSL', 'RLR', 'LRL')
TWO_PI = 2.0 * math.pi
SAME_POSE = 1e-9  # poses this near (position, grid units; heading, rad) are one: the path is empty
EPS = 1e-9  # tangency tolerance: a word that only just exists still counts


def _mod2pi(a: float) -> float:
    return a - TWO_PI * math.floor(a / TWO_PI)


def _words(alpha: float, beta: float, d: float) -> list[tuple[str, tuple[float, float, float]]]:
    """Normalised segment lengths (t, p, q) of each word that exists, in ``WORDS`` order (the
    sines and cosines found once for all six)."""
    sa, sb, ca, cb = math.sin(alpha), math.sin(beta), math.cos(alpha), math.cos(beta)
    c_ab = math.cos(alpha - beta)
    out = []
    p2 = 2.0 + d * d - 2.0 * c_ab + 2.0 * d * (sa - sb)  # LSL
    if not p2 < -EPS:
        p2 = max(p2, 0.0)
        tmp = math.atan2(cb - ca, d + sa - sb)
        out.append(('LSL', (_mod2pi(tmp - alpha), math.sqrt(p2), _mod2pi(beta - tmp))))
    p2 = 2.0 + d * d - 2.0 * c_ab + 2.0 * d * (sb - sa)  # RSR
    if not p2 < -EPS:
        p2 = max(p2, 0.0)
        tmp = math.atan2(ca - cb, d - sa + sb)
        out.append(('RSR', (_mod2pi(alpha - tmp), math.sqrt(p2), _mod2pi(tmp - beta))))
    p2 = -2.0 + d * d + 2.0 * c_ab + 2.0 * d * (sa + sb)  # LSR
    if not p2 < -EPS:
        p2 = max(p2, 0.0)
        p = math.sqrt(p2)
        tmp = math.atan2(-ca - cb, d + sa + sb) - math.atan2(-2.0, p)
        out.append(('LSR', (_mod2pi(tmp - alpha), p, _mod2pi(tmp - beta))))
    p2 = -2.0 + d * d + 2.0 * c_ab - 2.0 * d * (sa + sb)  # RSL
    if not p2 < -EPS:
        p2 = max(p2, 0.0)
        p = math.sqrt(p2)
        tmp = math.atan2(ca + cb, d - sa - sb) - math.atan2(2.0, p)
        out.append(('RSL', (_mod2pi(alpha - tmp), p, _mod2pi(beta - tmp))))
    c = (6.0 - d * d + 2.0 * c_ab + 2.0 * d * (sa - sb)) / 8.0  # RLR
    if not abs(c) > 1.0 + EPS:
        c = min(max(c, -1.0), 1.0)
        phi = math.atan2(ca - cb, d - sa + sb)
        p = _mod2pi(TWO_PI - math.acos(c))
        t = _mod2pi(alpha - phi + p / 2.0)
        out.append(('RLR', (t, p, _mod2pi(alpha - beta - t + p))))
    c = (6.0 - d * d + 2.0 * c_ab + 2.0 * d * (sb - sa)) / 8.0  # LRL
    if not abs(c) > 1.0 + EPS:
        c = min(max(c, -1.0), 1.0)
        phi = math.atan2(ca - cb, d + sa - sb)
        p = _mod2pi(TWO_PI - math.acos(c))
        t = _mod2pi(-alpha - phi + p / 2.0)
        out.append(('LRL', (t, p, _mod2pi(beta - alpha - t + p))))
    return out


@dataclass(frozen=True)
class DubinsPath:
    """One Dubins path: start pose, word, and its three segment lengths (in units of ``radius``)."""

    start: tuple[float, float, float]
    word: str
    segments: tuple[float, float, float]
    radius: float

    @property
    def length(self) -> float:
        return self.radius * sum(self.segments)

    @property
    def turning_length(self) -> float:
        """Length of the path spent on the turning circles."""
        return self.radius * sum(s for s, kind in zip(self.segments, self.word, strict=True) if kind != 'S')

    def poses_at(self, s: NDArray[np.float64]) -> NDArray[np.float64]:
        """Poses (K×3) at arc lengths ``s`` along the path (clipped to [0, length])."""
        # np.minimum(np.maximum()) is np.clip, faster: they differ only on NaN and on which of +0 and −0 they
        # keep, and neither NaN nor −0 comes from sample (so its poses are the same to the bit)
        s = np.minimum(np.maximum(np.asarray(s, dtype=np.float64), 0.0), self.length) / self.radius
        x, y, yaw = (np.full(s.shape, v) for v in (0.0, 0.0, self.start[2]))
        done = np.zeros_like(s)
        for seg, kind in zip(self.segments, self.word, strict=True):
            t = np.minimum(np.maximum(s - done, 0.0), seg)
            x, y, yaw = _advance(x, y, yaw, t, kind)
            done = done + seg
        return np.column_stack([self.start[0] + self.radius * x, self.start[1] + self.radius * y, yaw])

    def sample(self, step: float) -> NDArray[np.float64]:
        """Poses every ``step`` along the path, both ends included."""
        n = max(1, math.ceil(self.length / step))
        return self.poses_at(np.linspace(0.0, self.length, n + 1))


def _advance(x: NDArray, y: NDArray, yaw: NDArray, t: NDArray, kind: str) -> tuple[NDArray, NDArray, NDArray]:
    """Normalised poses after ``t`` along a left arc, right arc or straight (radius 1)."""
    if kind == 'L':
        return x + np.sin(yaw + t) - np.sin(yaw), y - np.cos(yaw + t) + np.cos(yaw), yaw + t
    if kind == 'R':
        return x - np.sin(yaw - t) + np.sin(yaw), y + np.cos(yaw - t) - np.cos(yaw), yaw - t
    return x + t * np.cos(yaw), y + t * np.sin(yaw), yaw


PROBES = (1, 2, 3, 4, 5, 6, 7)  # eighths of a path's samples at which probe_points finds its sample poses


def probe_points(paths: list[DubinsPath], step: float) -> tuple[NDArray[np.float64], NDArray[np.intp]]:
    """Where some of the poses of each path's :meth:`~DubinsPath.sample` lie (M×2: those ``PROBES``
    eighths of the way through them), all paths at once, and the path each point is on. They are
    found by other arithmetic than ``sample``'s, so they may differ from its points by rounding
    (far less than 1e-9 of the paths' lengths and coordinates); enough to prove a path off water
    at one of them with a margin (:meth:`.onwater.WaterCheck.surely_off`) without sampling it."""
    if not paths:
        return np.zeros((0, 2)), np.zeros(0, dtype=np.intp)
    start = np.array([p.start for p in paths], dtype=np.float64)
    segs = np.array([p.segments for p in paths], dtype=np.float64)
    turn = np.array([[{'L': 1.0, 'R': -1.0, 'S': 0.0}[c] for c in p.word] for p in paths])
    radius = np.array([p.radius for p in paths], dtype=np.float64)
    n = np.array([max(1, math.ceil(p.length / step)) for p in paths], dtype=np.float64)  # as sample divides them
    k = np.rint(n[:, None] * np.array(PROBES)[None, :] / 8.0)
    owner = np.repeat(np.arange(len(paths)), len(PROBES))
    s = (k / n[:, None]).ravel() * segs.sum(axis=1)[owner]  # in turning radii
    x, y, yaw, done = np.zeros_like(s), np.zeros_like(s), start[owner, 2], np.zeros_like(s)
    for j in range(3):
        t = np.minimum(np.maximum(s - done, 0.0), segs[owner, j])
        side = turn[owner, j]
        arc = side != 0.0
        ahead = yaw + side * t
        x = np.where(arc, x + side * (np.sin(ahead) - np.sin(yaw)), x + t * np.cos(yaw))
        y = np.where(arc, y + side * (np.cos(yaw) - np.cos(ahead)), y + t * np.sin(yaw))
        yaw, done = ahead, done + segs[owner, j]
    return np.column_stack([start[owner, 0] + radius[owner] * x, start[owner, 1] + radius[owner] * y]), owner


def all_paths(q0: tuple[float, float, float], q1: tuple[float, float, float], radius: float) -> list[DubinsPath]:
    """Every Dubins word that exists from pose ``q0`` to pose ``q1`` (radius > 0), shortest first
    (the next ones turn the other way, for where the shortest leaves the water)."""
    start = (float(q0[0]), float(q0[1]), float(q0[2]))
    return [DubinsPath(start, w, seg, float(radius)) for _, w, seg in word_lengths(q0, q1, radius)]


def word_lengths(
    q0: tuple[float, float, float], q1: tuple[float, float, float], radius: float
) -> list[tuple[float, str, tuple[float, float, float]]]:
    """(length in turning radii, word, segments) of :func:`all_paths` in its order, without making
    the paths (for ranking many: a path's length is ``radius`` times the first)."""
    if radius <= 0:
        raise ValueError(f'turning radius must be > 0, got {radius}')
    dx, dy = q1[0] - q0[0], q1[1] - q0[1]
    if math.hypot(dx, dy) <= SAME_POSE and abs(math.remainder(q1[2] - q0[2], TWO_PI)) <= SAME_POSE:
        return [(0.0, 'LSL', (0.0, 0.0, 0.0))]  # already there (not a loop round)
    d = math.hypot(dx, dy) / radius
    theta = _mod2pi(math.atan2(dy, dx)) if d > 0 else 0.0
    alpha, beta = _mod2pi(q0[2] - theta), _mod2pi(q1[2] - theta)
    out = [(sum(seg), w, seg) for w, seg in _words(alpha, beta, d)]
    assert out  # LSL or RSR always exists
    return sorted(out, key=lambda c: c[0])


def shortest_path(q0: tuple[float, float, float], q1: tuple[float, float, float], radius: float) -> DubinsPath:
    """The shortest of the six Dubins words from pose ``q0`` to pose ``q1`` (radius > 0)."""
    return all_paths(q0, q1, radius)[0]


def shortest_length(q0: tuple[float, float, float], q1: tuple[float, float, float], radius: float) -> float:
    """Length of :func:`shortest_path` (for ranking candidate connections)."""
    return shortest_path(q0, q1, radius).length
