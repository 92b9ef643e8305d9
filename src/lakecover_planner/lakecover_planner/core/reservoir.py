"""A reservoir-like test lake, generated deterministically (no file shipped).

A flooded valley 3.6 km × 2.4 km on a 15 m grid (UTM 17N): a main basin deepening to 90 m
toward the dam, two islands in it, a long winding arm to the west, a north-east basin that a
6 m sill joins to the main one (so a 15 m min depth splits them into basins, both reachable),
and a pond that land cuts off (unreachable from the main basin).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from pyproj import CRS

from lakecover_planner.core.bathymetry import Bathymetry

RESERVOIR_CRS = 'EPSG:32617'
RESERVOIR_ORIGIN = (470_000.0, 3_760_000.0)  # lower-left corner of the grid (UTM 17N, m)
RESERVOIR_SIZE = (3600.0, 2400.0)  # m, west–east × south–north
RESERVOIR_ISOLATED_POND = (600.0, 2050.0)  # centre (m from the origin) of the pond land cuts off


def reservoir_depth(step: float = 15.0) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Depths (m, NaN on land) at cell centres, and the centres' x and y (m from the origin)."""
    width, height = RESERVOIR_SIZE
    xs = np.arange(step / 2, width, step)
    ys = np.arange(height - step / 2, 0, -step)
    x, y = np.meshgrid(xs, ys)
    # main basin: an irregular ellipse, deepest (90 m) toward the dam in the east
    angle = np.arctan2(y - 1250.0, x - 2150.0)
    shore = 1.0 + 0.08 * np.sin(3 * angle + 0.5) + 0.05 * np.cos(6 * angle + 1.3)
    rho = np.hypot((x - 2150.0) / 1050.0, (y - 1250.0) / 620.0) / shore
    main = (1.0 - rho**2) * (60.0 + 52.0 * np.clip((x - 1100.0) / 2000.0, 0.0, 1.0))
    # the long arm: a winding channel 1.6 km to the west, 40 m deep at the basin, 18 m at its end
    centre_y = 1150.0 - 350.0 * np.sin((1200.0 - x) / 500.0)
    along = np.clip((1200.0 - x) / 1100.0, 0.0, 1.0)
    half_width = 110.0 - 40.0 * along
    arm = (40.0 - 22.0 * along) * (1.0 - ((y - centre_y) / half_width) ** 2)
    arm = np.where((x > 80.0) & (x < 1300.0), arm, -1.0)
    # the north-east basin and the 6 m sill that joins it to the main basin
    ne = 60.0 * (1.0 - (np.hypot(x - 3150.0, y - 2000.0) / 330.0) ** 2)
    t = np.clip(((x - 2700.0) * 420.0 + (y - 1650.0) * 300.0) / (420.0**2 + 300.0**2), 0.0, 1.0)
    off = np.hypot(x - (2700.0 + 420.0 * t), y - (1650.0 + 300.0 * t))
    sill = 6.0 * (1.0 - (off / 70.0) ** 2)
    # the pond that land cuts off from the rest
    px, py = RESERVOIR_ISOLATED_POND
    pond = 35.0 * (1.0 - (np.hypot(x - px, y - py) / 240.0) ** 2)
    depth = np.maximum.reduce([main, arm, ne, sill, pond])
    depth = np.where(depth > 0.0, depth + 1.2 * np.sin(x / 97.0) * np.cos(y / 131.0), depth)  # lakebed relief
    for ix, iy, radius, rise in ((1900.0, 1100.0, 140.0, 120.0), (2550.0, 1450.0, 90.0, 110.0)):  # islands
        depth -= rise * np.exp(-((x - ix) ** 2 + (y - iy) ** 2) / (2 * radius**2))
    depth = np.round(depth, 2)
    depth[depth <= 0.0] = np.nan
    return depth, xs, ys


def reservoir(step: float = 15.0) -> Bathymetry:
    """The reservoir as a bathymetry grid (UTM 17N) of ``step`` m cells."""
    depth, xs, ys = reservoir_depth(step)
    ox, oy = RESERVOIR_ORIGIN
    crs = CRS.from_user_input(RESERVOIR_CRS).to_wkt()
    return Bathymetry(depth, ox + float(xs[0]), oy + float(ys[0]), step, -step, crs, 'reservoir')
