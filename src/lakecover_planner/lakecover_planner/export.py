"""Writing a plan: plan.json, plan.geojson, plan.png, plan.html, plan_bag/ (rosbag2 MCAP), mission.waypoints.

Everything is written into a scratch folder beside ``DIR``, which then replaces ``DIR`` whole
(the previous plan is renamed aside and removed), so ``DIR`` never holds a partial plan or
a stale file of an earlier one. GeoJSON and the mission are WGS 84 (RFC 7946), so a plan
without a CRS has neither.
"""

from __future__ import annotations

import json
import math
import time
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from lakecover_common import outdir
from lakecover_common.backend import RosbagsBackend
from lakecover_common.bag import BagWriter
from lakecover_common.errors import LakecoverError
from lakecover_common.interrupts import finish_then_interrupt
from lakecover_common.types import typestore
from lakecover_planner.core.bathymetry import Bathymetry
from lakecover_planner.core.lines.plan import LinesPlan
from lakecover_planner.core.planner import Plan
from lakecover_planner.export_lines import Rings, lines_document, lines_geojson, lines_waypoints
from lakecover_planner.messages import plan_datum, plan_diagnostics, plan_navigable, plan_path

if TYPE_CHECKING:
    from lakecover_planner.layers import LinesLayers

PATH_TOPIC = '/lakecover/path'
DATUM_TOPIC = '/lakecover/datum'
NAVIGABLE_TOPIC = '/lakecover/navigable'
DIAGNOSTICS_TOPIC = '/diagnostics'
PLAN_MARKER = 'plan.json'  # the file that marks a folder as a plan's
# every name write_outputs may write: a folder holding anything else is not replaced
PLAN_FILES = frozenset({PLAN_MARKER, 'plan.geojson', 'mission.waypoints', 'plan_bag', 'plan.png', 'plan.html'})
MAV_CMD_NAV_WAYPOINT = 16
MAV_FRAME_GLOBAL, MAV_FRAME_GLOBAL_RELATIVE_ALT = 0, 3
FOOTPRINT_VERTICES = 24


def plan_document(plan: Plan | LinesPlan) -> dict[str, Any]:
    """The content of plan.json: the report, datum, CRS, frame and start of either mode, then
    its stations and route, or its survey lines and path."""
    doc: dict[str, Any] = {
        'report': plan.report(),
        'datum': None
        if plan.datum is None
        else {'latitude': plan.datum.latitude, 'longitude': plan.datum.longitude, 'altitude': plan.datum.altitude},
        'crs': plan.survey.bathy.crs,
        'frame_id': plan.options['frame_id'],
        'start': None if plan.start is None else list(plan.start),
    }
    if isinstance(plan, LinesPlan):
        doc.update(lines_document(plan))
        return doc
    doc['stations'] = plan.stations.round(6).tolist()
    doc['route'] = plan.route.xy.round(6).tolist()  # start, stations and pass points, as the boat goes
    if plan.lonlat is not None:
        doc['stations_lonlat'] = plan.lonlat.round(8).tolist()
    return doc


def station_radii(plan: Plan) -> NDArray[np.float64]:
    """Footprint radius (grid units) of the lakebed straight below each station."""
    b = plan.survey.bathy
    rows, cols = b.cell_of(plan.stations[:, 0], plan.stations[:, 1])
    depth = np.nan_to_num(b.depth[rows, cols] - plan.survey.draft, nan=0.0)
    return np.maximum(depth, 0.0) * math.tan(math.radians(plan.survey.half_angle_deg))


def mask_rectangles(bathy: Bathymetry, mask: NDArray[np.bool_]) -> list[NDArray[np.float64]]:
    """Closed rings (5×2, grid units) of the row runs of ``mask``: one rectangle per run of
    consecutive cells in a row, together exactly the cells of the mask."""
    padded = np.zeros((mask.shape[0], mask.shape[1] + 2), dtype=np.int8)
    padded[:, 1:-1] = mask
    rows, edges = np.nonzero(np.diff(padded, axis=1))
    hx, hy = bathy.dx / 2, bathy.dy / 2
    rings = []
    for row, c0, c1 in zip(rows[::2], edges[::2], edges[1::2] - 1, strict=True):
        (x0, y), (x1, _) = bathy.centres([row, row], [c0, c1])
        xa, xb, ya, yb = x0 - hx, x1 + hx, y - hy, y + hy
        rings.append(np.array([[xa, ya], [xb, ya], [xb, yb], [xa, yb], [xa, ya]]))
    return rings


def geojson_document(plan: Plan | LinesPlan, swaths: list[Rings] | None = None) -> dict[str, Any]:
    """Stations, footprints and the tour as a GeoJSON FeatureCollection in WGS 84 lon/lat.

    The plan needs a CRS: RFC 7946 GeoJSON has no other coordinates. ``swaths``: a lines
    plan's swath polygons, if the maps made them already (``LinesLayers.swaths``).
    """
    if isinstance(plan, LinesPlan):
        return lines_geojson(plan, swaths)
    bathy = plan.survey.bathy
    if bathy.crs is None:
        raise LakecoverError(f'{bathy.name} has no CRS, so the plan has no GeoJSON (WGS 84 only)')

    def coords(xy: NDArray[np.float64]) -> list[list[float]]:
        lon, lat = bathy.to_lonlat(xy[:, 0], xy[:, 1])
        return np.column_stack([lon, lat]).round(8).tolist()

    features: list[dict[str, Any]] = []
    angles = np.linspace(0.0, 2.0 * math.pi, FOOTPRINT_VERTICES + 1)
    points = coords(plan.stations)  # in one call: a transform per point is slow
    for i, ((x, y), r) in enumerate(zip(plan.stations, station_radii(plan), strict=False)):
        point = points[i]
        features.append(
            {
                'type': 'Feature',
                'geometry': {'type': 'Point', 'coordinates': point},
                'properties': {'kind': 'station', 'order': i, 'footprint_radius': float(r)},
            }
        )
        ring = np.column_stack([x + r * np.cos(angles), y + r * np.sin(angles)])
        ring[-1] = ring[0]
        features.append(
            {
                'type': 'Feature',
                'geometry': {'type': 'Polygon', 'coordinates': [coords(ring)]},
                'properties': {'kind': 'footprint', 'order': i},
            }
        )
    survey = plan.survey
    areas = (
        ('surveyed', survey.surveyed, 'water to survey (>= min_depth) that the boat can reach'),
        ('navigable', survey.navigable, 'water at least nav_depth deep'),
        ('unreachable', survey.unreachable_surveyed, 'water to survey that the boat cannot reach (left out)'),
    )
    for kind, mask, text in areas:
        if mask is not None and mask.any():
            rings = [[coords(ring)] for ring in mask_rectangles(bathy, mask)]
            features.append(
                {
                    'type': 'Feature',
                    'geometry': {'type': 'MultiPolygon', 'coordinates': rings},
                    'properties': {'kind': kind, 'area': float(mask.sum() * bathy.cell_area), 'description': text},
                }
            )
    route = plan.route.xy
    if len(route) >= 2:
        features.append(
            {
                'type': 'Feature',
                'geometry': {'type': 'LineString', 'coordinates': coords(route)},
                'properties': {'kind': 'tour', 'length': plan.tour_length},
            }
        )
    return {'type': 'FeatureCollection', 'features': features}


def waypoints_text(plan: Plan | LinesPlan) -> str:
    """QGroundControl WPL 110 mission: home (the start, else the first station), then every
    route point after it: stations hold for the dwell time, pass points around land do not."""
    if isinstance(plan, LinesPlan):
        return lines_waypoints(plan)
    assert plan.route_lonlat is not None
    lines = ['QGC WPL 110']
    points, is_station = plan.route_lonlat, plan.route.is_station
    home_lon, home_lat = points[0]
    if plan.start is not None:
        points, is_station = points[1:], is_station[1:]
    fields = [0, 1, MAV_FRAME_GLOBAL, MAV_CMD_NAV_WAYPOINT, 0, 0, 0, 0]
    lines.append('\t'.join(map(str, fields)) + f'\t{home_lat:.8f}\t{home_lon:.8f}\t0.000000\t1')
    for i, ((lon, lat), station) in enumerate(zip(points, is_station, strict=True), start=1):
        hold = plan.options['dwell'] if station else 0.0
        fields = [i, 0, MAV_FRAME_GLOBAL_RELATIVE_ALT, MAV_CMD_NAV_WAYPOINT, f'{hold:.6f}', 0, 0, 0]
        lines.append('\t'.join(map(str, fields)) + f'\t{lat:.8f}\t{lon:.8f}\t0.000000\t1')
    return '\n'.join(lines) + '\n'


def write_bag(plan: Plan | LinesPlan, path: Path, stamp: int) -> None:
    """A rosbag2 MCAP bag with the path and datum (transient-local) and the diagnostics."""
    backend = RosbagsBackend(typestore())
    with BagWriter(path) as bag:
        bag.write(PATH_TOPIC, plan_path(backend, plan, stamp), stamp, qos='latched')
        bag.write(NAVIGABLE_TOPIC, plan_navigable(backend, plan, stamp), stamp, qos='latched')
        datum = plan_datum(backend, plan, stamp)
        if datum is not None:
            bag.write(DATUM_TOPIC, datum, stamp, qos='latched')
        bag.write(DIAGNOSTICS_TOPIC, plan_diagnostics(backend, plan, stamp), stamp)


def check_out_dir(out_dir: str | Path, inputs: Sequence[str | Path] = ()) -> Path:
    """``out_dir`` if a plan may be written there: new, empty, or an earlier plan's folder
    (plan.json and the other PLAN_FILES only), with a writable parent, holding none of the
    ``inputs`` (the bathymetry, boundary ...); else LakecoverError. Checked before planning."""
    return outdir.check_out_dir(out_dir, PLAN_MARKER, 'a plan', PLAN_FILES, inputs)


def write_outputs(
    plan: Plan | LinesPlan,
    out_dir: str | Path,
    *,
    stamp: int | None = None,
    plot: bool = True,
    unreachable: NDArray[np.bool_] | None = None,
) -> list[Path]:
    """Write every output into a scratch folder, then swap it in as ``out_dir``; return the
    written paths. ``unreachable``: water cells the boat cannot reach, drawn on the maps."""
    stamp = time.time_ns() if stamp is None else stamp
    with outdir.written_whole(out_dir, PLAN_MARKER, 'a plan', PLAN_FILES) as scratch:
        (scratch / PLAN_MARKER).write_text(json.dumps(plan_document(plan), indent=1) + '\n')
        lines = None
        if plot and isinstance(plan, LinesPlan):
            from lakecover_planner.layers import lines_layers

            lines = lines_layers(plan, unreachable=unreachable)  # the swaths once, for GeoJSON, PNG and HTML
        if plan.lonlat is not None:
            swaths = None if lines is None else lines.swaths
            (scratch / 'plan.geojson').write_text(json.dumps(geojson_document(plan, swaths)) + '\n')
            (scratch / 'mission.waypoints').write_text(waypoints_text(plan))
        write_bag(plan, scratch / 'plan_bag', stamp)
        if plot:
            _write_maps(plan, lines, scratch, unreachable)
        names = sorted(item.name for item in scratch.iterdir())
    return [Path(out_dir) / name for name in names]


def _write_maps(
    plan: Plan | LinesPlan, lines: LinesLayers | None, scratch: Path, unreachable: NDArray[np.bool_] | None
) -> None:
    """plan.png and plan.html in ``scratch``. A Ctrl-C meanwhile counts once they are drawn:
    matplotlib's renderer stopped midway raises errors of its own ("Invalid bounding box")."""
    from lakecover_planner.webmap import write_html_map

    with finish_then_interrupt():
        if lines is not None:
            from lakecover_planner.plot_lines import plot_lines

            plot_lines(lines, scratch / 'plan.png')
            write_html_map(lines, scratch / 'plan.html')
        else:
            from lakecover_planner.layers import plan_layers
            from lakecover_planner.plot import plot_map

            layers = plan_layers(plan, unreachable=unreachable)
            plot_map(layers, scratch / 'plan.png')
            write_html_map(layers, scratch / 'plan.html')
