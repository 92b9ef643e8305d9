"""The metric local frame: an ENU tangent plane at a geodetic datum (REP 103/105 ``map``)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray
from pyproj import Transformer


@dataclass(frozen=True)
class Datum:
    """Geodetic origin of ``map``: WGS 84 latitude/longitude (deg), ellipsoidal height (m)."""

    latitude: float
    longitude: float
    altitude: float = 0.0


@dataclass(frozen=True)
class EnuFrame:
    """Converts WGS 84 lon/lat/height to east/north/up metres at a datum, and back."""

    datum: Datum
    _fwd: Transformer = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        d = self.datum
        pipeline = (
            '+proj=pipeline +step +proj=unitconvert +xy_in=deg +xy_out=rad '
            '+step +proj=cart +ellps=WGS84 '
            f'+step +proj=topocentric +ellps=WGS84 +lat_0={d.latitude!r} '
            f'+lon_0={d.longitude!r} +h_0={d.altitude!r}'
        )
        object.__setattr__(self, '_fwd', Transformer.from_pipeline(pipeline))

    def to_enu(
        self, lon: ArrayLike, lat: ArrayLike, height: ArrayLike = 0.0
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """East, north, up (m) of WGS 84 points (deg, deg, m)."""
        lon_a, lat_a, h_a = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (lon, lat, height)))
        e, n, u = self._fwd.transform(lon_a, lat_a, h_a)
        return np.asarray(e), np.asarray(n), np.asarray(u)

    def to_geodetic(
        self, east: ArrayLike, north: ArrayLike, up: ArrayLike = 0.0
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """Longitude, latitude (deg) and height (m) of ENU points (m)."""
        e_a, n_a, u_a = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (east, north, up)))
        lon, lat, h = self._fwd.transform(e_a, n_a, u_a, direction='INVERSE')
        return np.asarray(lon), np.asarray(lat), np.asarray(h)
