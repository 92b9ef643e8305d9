"""Lines-mode outputs: plan.json, GeoJSON (survey lines, swath polygons, the path) and the WPL
mission, written by :func:`~lakecover_planner.export.write_outputs` beside the station ones."""

from __future__ import annotations

import math
from dataclasses import asdict
from typing import Any

import numpy as np
import shapely
from numpy.typing import NDArray
from shapely import MultiPolygon, Polygon
from shapely.geometry.polygon import orient

from lakecover_planner.core.lines import polyline
from lakecover_planner.core.lines.plan import LinesPlan
from lakecover_planner.core.survey import Survey

MAV_CMD_NAV_WAYPOINT = 16
MAV_FRAME_GLOBAL, MAV_FRAME_GLOBAL_RELATIVE_ALT = 0, 3
OUTLINE_TOLERANCE = 0.25  # cells: a swath's outline lies this close to the union of its footprints
Rings = list[list[NDArray[np.float64]]]  # an area's polygons, each [exterior (CCW), *holes (CW)], closed rings


def lines_document(plan: LinesPlan) -> dict[str, Any]:
    """What plan.json holds in lines mode after the part both modes share (see ``export.plan_document``)."""
    doc: dict[str, Any] = {
        'lines': [poly.round(6).tolist() for poly in plan.lines],  # survey lines as driven (polylines)
        'path': plan.path.round(6).tolist(),  # the drivable path, every path_spacing
        'waypoints': np.flatnonzero(plan.waypoint).tolist(),  # indices into path
        'holidays_before_repair': [asdict(h) for h in plan.holidays_before_repair],
    }
    if plan.route_lonlat is not None:
        doc['path_lonlat'] = plan.route_lonlat.round(8).tolist()
    return doc


def swath_polygons(survey: Survey, poly: NDArray[np.float64]) -> Rings:
    """The lakebed the line ``poly`` (K×2, grid units) sees, as :func:`polygon_rings`: the union of
    its footprint discs, sampled at its vertices and at least once a cell, each as wide as the
    footprint radius of the lakebed below it (see :func:`footprint_union`).

    Over a flat lakebed these are the cells the coverage evaluator (``sweep.swept``) counts as
    seen from the line, but for centres within the outline tolerance of the rim. On a slope the
    evaluator takes the radius of the cell seen, not of the cell under the boat, so the two differ
    near the rim (the sample lake: 7 % of the cells the lines see, 95 % of those within 1 m of the
    outline, at footprint radii of 1.7 to 13 m)."""
    cell = min(abs(survey.bathy.dx), abs(survey.bathy.dy))
    pts = polyline.densify(np.asarray(poly, dtype=np.float64).reshape(-1, 2), cell)[0]
    rows, cols = survey.bathy.cell_of(pts[:, 0], pts[:, 1])
    r = np.nan_to_num(survey.radius[rows, cols], nan=survey.r_min)
    return polygon_rings(footprint_union(pts, r, OUTLINE_TOLERANCE * cell))


def footprint_union(pts: NDArray[np.float64], r: NDArray[np.float64], tolerance: float) -> Polygon | MultiPolygon:
    """The union of the discs of radius ``r`` (K) at the samples ``pts`` (K×2) of a line and of the
    discs between each two samples (centre and radius linearly between theirs: the convex hull
    of the two discs), as one valid (Multi)Polygon, exterior rings counter-clockwise and holes
    clockwise. A line bent tighter than its footprint radius gives no fold, a closed ring a
    hole.

    The outline lies within ``tolerance`` of the true union: the discs are polygons whose sides
    sag at most half of it (inward), and the union is simplified (Douglas-Peucker, topology kept)
    by the other half. Output sizes: a straight line of constant radius r keeps about
    (π/2)·sqrt(r / tolerance) vertices on each round end and none between (9 at r = 20
    tolerances, 17 at 80)."""
    sag = tolerance / 2
    quad_segs = max(2, math.ceil(math.pi / (4 * math.acos(max(-1.0, 1 - sag / float(np.max(r)))))))
    discs = shapely.buffer(shapely.points(pts), r, quad_segs=quad_segs)
    parts = shapely.convex_hull(shapely.union(discs[:-1], discs[1:])) if len(pts) > 1 else discs
    area = shapely.simplify(shapely.union_all(parts), sag, preserve_topology=True)
    oriented = [orient(p, 1.0) for p in shapely.get_parts(area)]
    return oriented[0] if len(oriented) == 1 else MultiPolygon(oriented)


def polygon_rings(area: Polygon | MultiPolygon) -> Rings:
    """The polygons of ``area``, each as its closed rings (K×2 arrays): the exterior, then the holes."""
    return [
        [np.asarray(p.exterior.coords), *(np.asarray(hole.coords) for hole in p.interiors)]
        for p in shapely.get_parts(area)
    ]


def lines_geojson(plan: LinesPlan, swaths: list[Rings] | None = None) -> dict[str, Any]:
    """Survey lines, their swath polygons (``swaths``, one per line, made here if not given) and
    the drivable path as a GeoJSON FeatureCollection."""
    bathy = plan.survey.bathy
    if swaths is None:
        swaths = [swath_polygons(plan.survey, poly) for poly in plan.lines]

    def coords(xy: NDArray[np.float64]) -> list[list[float]]:
        if bathy.crs is not None:
            lon, lat = bathy.to_lonlat(xy[:, 0], xy[:, 1])
            return np.column_stack([lon, lat]).round(8).tolist()
        return np.asarray(xy).round(6).tolist()

    features: list[dict[str, Any]] = []
    for i, (poly, area) in enumerate(zip(plan.lines, swaths, strict=True)):
        features.append(
            {
                'type': 'Feature',
                'geometry': {'type': 'LineString', 'coordinates': coords(poly)},
                'properties': {'kind': 'line', 'order': i, 'length': polyline.length(poly)},
            }
        )
        polygons = [[coords(ring) for ring in rings] for rings in area]
        swath = {'type': 'Polygon', 'coordinates': polygons[0]}
        if len(polygons) > 1:  # RFC 7946: an area in several parts is a MultiPolygon
            swath = {'type': 'MultiPolygon', 'coordinates': polygons}
        features.append({'type': 'Feature', 'geometry': swath, 'properties': {'kind': 'swath', 'order': i}})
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
