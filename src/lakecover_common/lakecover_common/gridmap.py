"""Where the boat may go: a navigable-water grid in the ``map`` frame, and legs checked on it.

The planner publishes it (nav_msgs/OccupancyGrid: 0 = navigable water, 100 = land, shallows
or outside the survey grid); the obstacle monitor keeps its detours on it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from lakecover_common.backend import MessageBackend
from lakecover_common.errors import LakecoverError
from lakecover_common.messages import header, time_msg, yaw_quaternion

FREE, BLOCKED = 0, 100
SAMPLES_PER_CELL = 4  # a leg is checked at this many points per cell it crosses


@dataclass(frozen=True)
class WaterGrid:
    """Axis-aligned grid in a metric frame: cell (0, 0) has its lower-left corner at the origin
    (m), rows run north (+y), columns east (+x); ``water`` is True where the boat may go."""

    origin_x: float
    origin_y: float
    resolution: float  # m per cell
    water: NDArray[np.bool_]  # rows × cols

    def over_water(self, x: NDArray[np.float64], y: NDArray[np.float64]) -> NDArray[np.bool_]:
        """Which points lie over navigable cells (points off the grid do not)."""
        col = np.floor((np.asarray(x) - self.origin_x) / self.resolution).astype(np.int64)
        row = np.floor((np.asarray(y) - self.origin_y) / self.resolution).astype(np.int64)
        rows, cols = self.water.shape
        inside = (row >= 0) & (row < rows) & (col >= 0) & (col < cols)
        out = np.zeros(np.shape(inside), dtype=bool)
        out[inside] = self.water[row[inside], col[inside]]
        return out

    def leg_is_clear(self, a: tuple[float, float], b: tuple[float, float]) -> bool:
        """Whether the straight leg A→B stays over navigable cells all the way."""
        n = max(2, math.ceil(math.hypot(b[0] - a[0], b[1] - a[1]) / self.resolution * SAMPLES_PER_CELL) + 1)
        t = np.linspace(0.0, 1.0, n)
        return bool(self.over_water(a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])).all())


def occupancy_grid_msg(backend: MessageBackend, stamp: int, frame_id: str, grid: WaterGrid) -> Any:
    """``grid`` as nav_msgs/OccupancyGrid (row-major from the origin, 0 free, 100 blocked)."""
    cells = np.where(grid.water, FREE, BLOCKED).astype(np.int8)
    return grid_values_msg(backend, stamp, frame_id, (grid.origin_x, grid.origin_y), grid.resolution, cells)


def grid_values_msg(
    backend: MessageBackend,
    stamp: int,
    frame_id: str,
    origin: tuple[float, float],
    resolution: float,
    values: NDArray[np.int8],
) -> Any:
    """nav_msgs/OccupancyGrid of int8 ``values`` (rows north from the lower-left ``origin``, m)."""
    rows, cols = values.shape
    pose = backend.new(
        'geometry_msgs/msg/Pose',
        position=backend.new('geometry_msgs/msg/Point', x=float(origin[0]), y=float(origin[1]), z=0.0),
        orientation=yaw_quaternion(backend, 0.0),
    )
    info = backend.new(
        'nav_msgs/msg/MapMetaData',
        map_load_time=time_msg(backend, stamp),
        resolution=float(resolution),
        width=int(cols),
        height=int(rows),
        origin=pose,
    )
    return backend.new(
        'nav_msgs/msg/OccupancyGrid',
        header=header(backend, stamp, frame_id),
        info=info,
        data=backend.array('int8', np.asarray(values, dtype=np.int8).ravel().tolist()),
    )


def water_grid(msg: Any) -> WaterGrid:
    """The navigable cells of a nav_msgs/OccupancyGrid of either runtime: free (0..49) cells;
    occupied and unknown (−1) ones are not. A rotated origin is refused."""
    info = msg.info
    q = info.origin.orientation
    if abs(float(q.z)) > 1e-6 or abs(float(q.x)) > 1e-6 or abs(float(q.y)) > 1e-6:
        raise LakecoverError('the navigable grid is rotated against its frame; only axis-aligned grids are read')
    data = np.asarray(msg.data, dtype=np.int8).reshape(int(info.height), int(info.width))
    return WaterGrid(
        float(info.origin.position.x), float(info.origin.position.y), float(info.resolution), (data >= 0) & (data < 50)
    )
