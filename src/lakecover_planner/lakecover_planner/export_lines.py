"""Lines-mode outputs: plan.json, GeoJSON (survey lines, swath polygons, the path) and the WPL
mission, written by :func:`~lakecover_planner.export.write_outputs` beside the station ones."""

from __future__ import annotations

import math
from dataclasses import asdict
from typing import Any

import numpy as np
from numpy.typing import NDArray

from lakecover_planner.core.lines import polyline
from lakecover_planner.core.lines.plan import LinesPlan

MAV_CMD_NAV_WAYPOINT = 16
MAV_FRAME_GLOBAL, MAV_FRAME_GLOBAL_RELATIVE_ALT = 0, 3
SWATH_SAMPLES = 200  # most samples along one line's swath edge


def lines_document(plan: LinesPlan) -> dict[str, Any]:
    """The content of plan.json in lines mode."""
    doc: dict[str, Any] = {
        'report': plan.report(),
        'datum': None
        if plan.datum is None
        else {'latitude': plan.datum.latitude, 'longitude': plan.datum.longitude, 'altitude': plan.datum.altitude},
        'crs': plan.survey.bathy.crs,
        'frame_id': plan.options['frame_id'],
        'start': None if plan.start is None else list(plan.start),
        'lines': [poly.round(6).tolist() for poly in plan.lines],  # survey lines as driven (polylines)
        'path': plan.path.round(6).tolist(),  # the drivable path, every path_spacing
        'waypoints': np.flatnonzero(plan.waypoint).tolist(),  # indices into path
        'holidays_before_repair': [asdict(h) for h in plan.holidays_before_repair],
    }
    if plan.route_lonlat is not None:
        doc['path_lonlat'] = plan.route_lonlat.round(8).tolist()
    return doc


def swath_ring(plan: LinesPlan, poly: NDArray[np.float64]) -> NDArray[np.float64]:
    """Closed outline (K×2) of the lakebed a line sees: its samples offset both ways by the
    footprint radius of the lakebed below them."""
    s = plan.survey
    n = max(2, min(SWATH_SAMPLES, math.ceil(polyline.length(poly) / abs(s.bathy.dx)) + 1))
    pts = polyline.at(poly, np.linspace(0.0, polyline.length(poly), n))
    rows, cols = s.bathy.cell_of(pts[:, 0], pts[:, 1])
    r = np.nan_to_num(s.radius[rows, cols], nan=s.r_min)
    d = np.gradient(pts, axis=0)
    norm = np.hypot(d[:, 0], d[:, 1])
    d = np.where(norm[:, None] > 0, d / np.where(norm > 0, norm, 1.0)[:, None], np.array([1.0, 0.0]))
    normal = np.column_stack([-d[:, 1], d[:, 0]])
    left, right = pts + r[:, None] * normal, pts - r[:, None] * normal
    return np.vstack([left, right[::-1], left[:1]])


def lines_geojson(plan: LinesPlan) -> dict[str, Any]:
    """Survey lines, their swath polygons and the drivable path as a GeoJSON FeatureCollection."""
    bathy = plan.survey.bathy

    def coords(xy: NDArray[np.float64]) -> list[list[float]]:
        if bathy.crs is not None:
            lon, lat = bathy.to_lonlat(xy[:, 0], xy[:, 1])
            return np.column_stack([lon, lat]).round(8).tolist()
        return np.asarray(xy).round(6).tolist()

    features: list[dict[str, Any]] = []
    for i, poly in enumerate(plan.lines):
        features.append(
            {
                'type': 'Feature',
                'geometry': {'type': 'LineString', 'coordinates': coords(poly)},
                'properties': {'kind': 'line', 'order': i, 'length': polyline.length(poly)},
            }
        )
        features.append(
            {
                'type': 'Feature',
                'geometry': {'type': 'Polygon', 'coordinates': [coords(swath_ring(plan, poly))]},
                'properties': {'kind': 'swath', 'order': i},
            }
        )
    features.append(
        {
            'type': 'Feature',
            'geometry': {'type': 'LineString', 'coordinates': coords(plan.path)},
            'properties': {'kind': 'path', 'length': plan.length},
        }
    )
    return {'type': 'FeatureCollection', 'features': features}


def lines_waypoints(plan: LinesPlan) -> str:
    """QGroundControl WPL 110 mission: home (the start, else the path's first point), then the
    line ends and points along the turns, in driving order, none with a hold."""
    assert plan.route_lonlat is not None
    lines = ['QGC WPL 110']
    home_lon, home_lat = plan.route_lonlat[0]
    fields = [0, 1, MAV_FRAME_GLOBAL, MAV_CMD_NAV_WAYPOINT, 0, 0, 0, 0]
    lines.append('\t'.join(map(str, fields)) + f'\t{home_lat:.8f}\t{home_lon:.8f}\t0.000000\t1')
    for i, (lon, lat) in enumerate(plan.route_lonlat[1:][plan.waypoint[1:]], start=1):
        fields = [i, 0, MAV_FRAME_GLOBAL_RELATIVE_ALT, MAV_CMD_NAV_WAYPOINT, f'{0.0:.6f}', 0, 0, 0]
        lines.append('\t'.join(map(str, fields)) + f'\t{lat:.8f}\t{lon:.8f}\t0.000000\t1')
    return '\n'.join(lines) + '\n'
