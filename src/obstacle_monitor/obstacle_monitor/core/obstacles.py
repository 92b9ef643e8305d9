"""A persistent obstacle map from radar scans: confirmed over several scans, forgotten when unseen.

Returns are binned into ``cell`` m squares of ``map``. A cell counts once it has been hit in
``confirm_scans`` distinct scans within ``confirm_window_s``; a single spurious return never
does. Cells not hit for ``forget_s`` are dropped. Confirmed cells that touch are clustered
into discs.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass, field

from lakecover_common.messages import Pose2D

NS = 1_000_000_000


@dataclass(frozen=True)
class Obstacle:
    """A cluster of confirmed cells as a disc in ``map``: centre (m) and radius (m)."""

    x: float
    y: float
    radius: float


@dataclass(frozen=True)
class RadarMount:
    """The radar relative to the GPS antenna: x forward, y left (m), yaw (rad)."""

    x: float = 0.0
    y: float = 0.0
    yaw: float = 0.0


def scan_points(
    pose: Pose2D,
    mount: RadarMount,
    angle_min: float,
    angle_increment: float,
    ranges: Iterable[float],
    range_min: float,
    range_max: float,
) -> list[tuple[float, float]]:
    """Map coordinates of the finite returns of a LaserScan taken at ``pose``."""
    c, s = math.cos(pose.yaw), math.sin(pose.yaw)
    rx, ry = pose.x + c * mount.x - s * mount.y, pose.y + s * mount.x + c * mount.y
    out = []
    for i, r in enumerate(ranges):
        if math.isfinite(r) and range_min <= r <= range_max:
            a = pose.yaw + mount.yaw + angle_min + i * angle_increment
            out.append((rx + r * math.cos(a), ry + r * math.sin(a)))
    return out


@dataclass
class ObstacleMap:
    cell: float = 1.0
    confirm_scans: int = 3
    confirm_window_s: float = 1.0
    forget_s: float = 3.0
    _hits: dict[tuple[int, int], list[int]] = field(default_factory=dict)  # cell → stamps of scans that hit it

    def add_scan(self, stamp: int, points: Iterable[tuple[float, float]]) -> None:
        """Record one scan's returns (map coordinates) taken at ``stamp`` (ns)."""
        for key in {(math.floor(x / self.cell), math.floor(y / self.cell)) for x, y in points}:
            self._hits.setdefault(key, []).append(stamp)
        self.expire(stamp)

    def expire(self, now: int) -> None:
        """Forget hits older than the forget time."""
        horizon = now - self.forget_s * NS
        for key in list(self._hits):
            kept = [t for t in self._hits[key] if t >= horizon]
            if kept:
                self._hits[key] = kept
            else:
                del self._hits[key]

    def confirmed(self) -> set[tuple[int, int]]:
        """Cells hit in enough distinct scans within the confirmation window of their last hit."""
        out = set()
        for key, stamps in self._hits.items():
            last = stamps[-1]
            recent = {t for t in stamps if last - t <= self.confirm_window_s * NS}
            if len(recent) >= self.confirm_scans:
                out.add(key)
        return out

    def obstacles(self) -> list[Obstacle]:
        """Confirmed cells clustered (8-connected) into discs that contain them."""
        cells = self.confirmed()
        seen: set[tuple[int, int]] = set()
        out = []
        for start in sorted(cells):
            if start in seen:
                continue
            group, stack = [], [start]
            seen.add(start)
            while stack:
                cx, cy = stack.pop()
                group.append((cx, cy))
                for dx in (-1, 0, 1):
                    for dy in (-1, 0, 1):
                        n = (cx + dx, cy + dy)
                        if n in cells and n not in seen:
                            seen.add(n)
                            stack.append(n)
            xs = [(gx + 0.5) * self.cell for gx, _ in group]
            ys = [(gy + 0.5) * self.cell for _, gy in group]
            mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
            radius = max(math.hypot(x - mx, y - my) for x, y in zip(xs, ys, strict=True)) + self.cell / math.sqrt(2)
            out.append(Obstacle(mx, my, radius))
        return out
