"""The survey's navigable water as an axis-aligned grid in the ``map`` frame (ENU metres at
the datum; the grid's own coordinates when it has no CRS), for the obstacle monitor.

The bathymetry grid (UTM, say) is turned slightly against ENU, so the navigable mask is
resampled: every map cell takes the navigable flag of the bathymetry cell under its centre.
"""

from __future__ import annotations

import math

import numpy as np

from lakecover_common.geodesy import Datum, EnuFrame
from lakecover_common.gridmap import WaterGrid
from lakecover_planner.core.survey import Survey


def navigable_grid(survey: Survey, datum: Datum | None) -> WaterGrid:
    """Navigable cells in the map frame, at the bathymetry's cell size."""
    b = survey.bathy
    res = min(abs(b.dx), abs(b.dy))
    xmin, ymin, xmax, ymax = b.bounds()
    corners_x, corners_y = np.array([xmin, xmax, xmax, xmin]), np.array([ymin, ymin, ymax, ymax])
    enu = None if datum is None else EnuFrame(datum)
    if enu is not None:
        corners_x, corners_y, _ = enu.to_enu(*b.to_lonlat(corners_x, corners_y))
    x0, y0 = math.floor(corners_x.min() / res) * res, math.floor(corners_y.min() / res) * res
    cols = math.ceil((corners_x.max() - x0) / res)
    rows = math.ceil((corners_y.max() - y0) / res)
    gx, gy = np.meshgrid(x0 + (np.arange(cols) + 0.5) * res, y0 + (np.arange(rows) + 0.5) * res)
    px, py = gx.ravel(), gy.ravel()
    if enu is not None:
        lon, lat, _ = enu.to_geodetic(px, py)
        px, py = b.from_lonlat(lon, lat)
    water = survey.over_water(np.column_stack([px, py])).reshape(rows, cols)
    return WaterGrid(float(x0), float(y0), float(res), water)
