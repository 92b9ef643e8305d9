"""What the DragonFly radar sends along a track: one CAN cycle every 50 ms (20 Hz).

The scene (map frame, m) has moored buoys, boats moving on straight lines, and the
shoreline: every ``SHORE_STEP_DEG`` across the field of view the first land cell along the
ray returns. Targets are encoded with dragonfly_radar_driver's own frame encoder.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from dragonfly_radar_driver.core.protocol import cycle_frames
from dragonfly_radar_driver.simulate import HALF_FOV_DEG, targets_from
from lakecover_common.gridmap import WaterGrid
from lakecover_sim.core.drive import STEP_S, BoatState

CYCLE_PERIOD_NS = 50_000_000  # 20 Hz
FRAME_GAP_NS = 200_000  # between the frames of one cycle
SHORE_STEP_DEG = 10.0
RAY_STEP = 0.5  # m
BUOY_DB, BOAT_DB, SHORE_DB = 5.0, 10.0, -10.0


@dataclass(frozen=True)
class MovingBoat:
    """A boat at (x, y) at time ``t_from`` s moving at (vx, vy) m/s, present until ``t_to``."""

    x: float
    y: float
    vx: float
    vy: float
    t_from: float
    t_to: float

    def at(self, t: float) -> tuple[float, float] | None:
        if not (self.t_from <= t <= self.t_to):
            return None
        dt = t - self.t_from
        return self.x + self.vx * dt, self.y + self.vy * dt


@dataclass(frozen=True)
class Scene:
    """Buoys (x, y), moving boats, and the water (a grid whose non-water cells are shore)."""

    buoys: tuple[tuple[float, float], ...] = ()
    boats: tuple[MovingBoat, ...] = ()
    water: WaterGrid | None = None
    range_max: float = 100.0
    mount: tuple[float, float, float] = field(default=(0.5, 0.0, 0.0))  # radar x, y forward/left (m), yaw (rad)


def shore_points(water: WaterGrid, x: float, y: float, yaw: float, range_max: float) -> list[tuple[float, float]]:
    """The first non-water point along rays every SHORE_STEP_DEG across the field of view."""
    n = int(2 * HALF_FOV_DEG / SHORE_STEP_DEG) + 1
    az = np.radians(np.linspace(-HALF_FOV_DEG, HALF_FOV_DEG, n)) + yaw
    s = np.arange(RAY_STEP, range_max, RAY_STEP)
    px = x + np.cos(az)[:, None] * s[None, :]
    py = y + np.sin(az)[:, None] * s[None, :]
    dry = ~water.over_water(px, py)
    out = []
    for ray in range(n):
        hit = np.flatnonzero(dry[ray])
        if len(hit):
            out.append((float(px[ray, hit[0]]), float(py[ray, hit[0]])))
    return out


def radar_cycle(s: BoatState, scene: Scene) -> list[tuple[int, bytes]]:
    """The (can_id, data) frames of the cycle the radar sends at the boat state ``s``."""
    mx, my, myaw = scene.mount
    c, sn = math.cos(s.yaw), math.sin(s.yaw)
    rx, ry, ryaw = s.x + mx * c - my * sn, s.y + mx * sn + my * c, s.yaw + myaw
    points = list(scene.buoys)
    power = [BUOY_DB] * len(points)
    for boat in scene.boats:
        p = boat.at(s.t)
        if p is not None:
            points.append(p)
            power.append(BOAT_DB)
    if scene.water is not None:
        shore = shore_points(scene.water, rx, ry, ryaw, scene.range_max)
        points += shore
        power += [SHORE_DB] * len(shore)
    return cycle_frames(targets_from(points, rx, ry, ryaw, range_max=scene.range_max, power_db=power))


def cycles_in_step(k: int) -> range:
    """The radar cycles that start during boat step ``k`` (20 Hz cycles, 50 Hz steps)."""
    step_ns, period = round(STEP_S * 1e9), CYCLE_PERIOD_NS
    return range(-(-k * step_ns // period), -(-(k + 1) * step_ns // period))


def frame_stamps(start: int, frames: Sequence[tuple[int, bytes]]) -> list[int]:
    """Receive stamps of a cycle's frames, FRAME_GAP_NS apart."""
    return [start + i * FRAME_GAP_NS for i in range(len(frames))]
