"""Between the ``map`` frame (ENU m at the planner's datum), WGS 84 and the bathymetry grid."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from lakecover_common.errors import LakecoverError
from lakecover_common.geodesy import Datum, EnuFrame
from lakecover_planner.core.bathymetry import Bathymetry


@dataclass(frozen=True)
class GridFrames:
    """Conversions for one bathymetry grid (it needs a CRS) and one datum."""

    bathy: Bathymetry
    datum: Datum

    def __post_init__(self) -> None:
        if self.bathy.crs is None:
            raise LakecoverError(f'{self.bathy.name} has no CRS: a GPS track cannot be placed on it')
        object.__setattr__(self, '_enu', EnuFrame(self.datum))

    def fix_to_grid(self, lon: ArrayLike, lat: ArrayLike) -> NDArray[np.float64]:
        """Grid coordinates (K×2) of WGS 84 positions (deg)."""
        x, y = self.bathy.from_lonlat(lon, lat)
        return np.column_stack([np.atleast_1d(x), np.atleast_1d(y)])

    def map_to_grid(self, x: ArrayLike, y: ArrayLike) -> NDArray[np.float64]:
        """Grid coordinates (K×2) of map points (m)."""
        lon, lat, _ = self._enu.to_geodetic(x, y, 0.0)
        return self.fix_to_grid(lon, lat)

    def grid_to_map(self, x: ArrayLike, y: ArrayLike) -> NDArray[np.float64]:
        """Map points (K×2, m) of grid coordinates."""
        lon, lat = self.bathy.to_lonlat(x, y)
        e, n, _ = self._enu.to_enu(lon, lat, 0.0)
        return np.column_stack([np.atleast_1d(e), np.atleast_1d(n)])
