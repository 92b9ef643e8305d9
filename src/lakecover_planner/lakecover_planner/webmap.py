"""plan.html: an interactive map of a plan (Leaflet), one self-contained file that works offline.

One page serves both modes: it draws the overlays its data lists, in order (rasters, polylines,
polygons, circles, dots). Both modes share the area rasters, the start and the unseen cells;
stations add footprints, tour and stations, survey lines their swaths, path, lines, waypoints
and repaired holidays.

Leaflet's JS and CSS (vendored in data/leaflet, BSD-2-Clause) and the rasters (PNG, base64)
are inlined; there are no background tiles and nothing is fetched. With a CRS the map is in
WGS 84 (rasters drawn over their lon/lat bounding box); without one it is in grid units.
Every layer can be switched on and off; the page records the number of features per layer
in ``<body data-layers=...>`` once drawn (what the headless-browser test reads).
"""

from __future__ import annotations

import base64
import io
import json
import re
from collections.abc import Callable
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from lakecover_planner.core.bathymetry import Bathymetry
from lakecover_planner.export_lines import Rings
from lakecover_planner.layers import AreaLayers, LinesLayers, MapLayers, area_text
from lakecover_planner.plot import FOOTPRINT, NAV_LINE, OUTSIDE, SHALLOWS, START, TOUR, UNREACHABLE, UNSEEN
from lakecover_planner.plot_lines import REPAIRED, SWATH, TURN

LAYER_NAMES = (  # a station plan's layers, in drawing order
    'depth',
    'left-out shallows',
    'unreachable water',
    'outside the boundary',
    'shallower than the nav depth',
    'footprints',
    'tour',
    'stations',
    'start',
    'unseen cells',
)
LINES_LAYER_NAMES = (  # a lines plan's layers, in drawing order
    'depth',
    'left-out shallows',
    'unreachable water',
    'outside the boundary',
    'shallower than the nav depth',
    'swaths',
    'path',
    'survey lines',
    'waypoints',
    'repaired holidays',
    'start',
    'unseen cells',
)
COORD_DECIMALS = 8  # lon/lat as in plan.json (about 1 mm)
GRID_DECIMALS = 6  # grid units without a CRS, as in plan.json


def _asset(name: str) -> str:
    return (resources.files('lakecover_planner') / 'data' / 'leaflet' / name).read_text(encoding='utf-8')


def _png(rgba: NDArray[np.float64]) -> str:
    """An RGBA image (rows × cols × 4, 0–1) as a data: URL."""
    from matplotlib.image import imsave

    buf = io.BytesIO()
    imsave(buf, rgba, format='png')
    return 'data:image/png;base64,' + base64.b64encode(buf.getvalue()).decode('ascii')


def _depth_rgba(depth: NDArray[np.float64], water: NDArray[np.bool_]) -> NDArray[np.float64]:
    import matplotlib

    finite = np.where(water, depth, np.nan)
    top = float(np.nanmax(finite)) if np.isfinite(finite).any() else 1.0
    rgba = matplotlib.colormaps['Blues'](np.nan_to_num(finite / top, nan=0.0))
    rgba[..., 3] = np.where(water, 0.9, 0.0)
    return rgba


def _mask_rgba(mask: NDArray[np.bool_], colour: str, alpha: float = 0.85) -> NDArray[np.float64]:
    from matplotlib.colors import to_rgba

    rgba = np.zeros((*mask.shape, 4))
    rgba[mask] = to_rgba(colour, alpha)
    return rgba


LatLng = Callable[[NDArray[np.float64]], list[list[float]]]


def _latlng(b: Bathymetry) -> LatLng:
    """Points (N×2 grid units) to what Leaflet draws: [lat, lon], or [y, x] without a CRS."""

    def latlng(xy: NDArray[np.float64]) -> list[list[float]]:
        xy = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
        if b.crs is not None and len(xy):
            both = np.vstack([xy, xy[:1]])  # never one point: pyproj 3.6 with numpy 1.26 warns on those
            lon, lat = b.to_lonlat(both[:, 0], both[:, 1])
            return np.column_stack([lat, lon])[: len(xy)].round(COORD_DECIMALS).tolist()
        return xy[:, ::-1].round(GRID_DECIMALS).tolist()

    return latlng


def _parts(latlng: LatLng, parts: list[NDArray[np.float64]]) -> list[list[list[float]]]:
    """Each polyline or ring of ``parts`` through ``latlng``, all in one transform."""
    if not parts:
        return []
    points = latlng(np.vstack(parts))
    ends = np.cumsum([len(p) for p in parts])
    return [points[i:j] for i, j in zip([0, *ends[:-1]], ends, strict=True)]


def _polygons(latlng: LatLng, areas: list[Rings]) -> list[list[list[list[list[float]]]]]:
    """Each area's polygons, each its rings (what Leaflet draws as one multi-polygon with holes),
    all in one transform."""
    flat = iter(_parts(latlng, [ring for polygons in areas for rings in polygons for ring in rings]))
    return [[[next(flat) for _ in rings] for rings in polygons] for polygons in areas]


def _overlay(name: str, kind: str, count: int, show: bool = True, **fields: Any) -> dict[str, Any]:
    """One overlay of the page: ``kind`` is how the page draws it (image, polylines, polygons,
    circles, dots), ``count`` the features it holds (what the page records once drawn); one not
    shown is in the layer switcher, switched off."""
    return {'name': name, 'type': kind, 'count': count, 'show': show, **fields}


def _raster(name: str, rgba: NDArray[np.float64], count: int) -> dict[str, Any]:
    return _overlay(name, 'image', count, url=_png(rgba))


def _area_overlays(layers: AreaLayers) -> list[dict[str, Any]]:
    """The rasters both modes draw first: depth, left-out shallows, unreachable water, water
    outside the boundary, and surveyed water too shallow for the boat (seen from deeper water)."""
    b = layers.bathy
    too_shallow = layers.surveyed & ~layers.navigable
    return [
        _raster('depth', _depth_rgba(b.depth, b.water), int(b.water.sum())),
        _raster('left-out shallows', _mask_rgba(layers.shallows, SHALLOWS), int(layers.shallows.sum())),
        _raster('unreachable water', _mask_rgba(layers.unreachable, UNREACHABLE), int(layers.unreachable.sum())),
        _raster('outside the boundary', _mask_rgba(layers.outside, OUTSIDE, 0.6), int(layers.outside.sum())),
        _raster('shallower than the nav depth', _mask_rgba(too_shallow, NAV_LINE, 0.35), int(too_shallow.sum())),
    ]


def _marker_overlays(layers: AreaLayers, latlng: LatLng) -> list[dict[str, Any]]:
    """What both modes draw last: the start and the unseen cells."""
    start = latlng(np.array([layers.start])) if layers.start is not None else []
    unseen = latlng(layers.bathy.centres(*np.nonzero(layers.unseen)))
    start_style = {'radius': 7, 'color': 'white', 'weight': 2, 'fillColor': START, 'fillOpacity': 1}
    return [
        _overlay('start', 'dots', len(start), points=start, style=start_style, tooltip='start'),
        _overlay(
            'unseen cells', 'dots', len(unseen), points=unseen,
            style={'radius': 3, 'color': UNSEEN, 'weight': 1, 'fillOpacity': 0.9},
        ),
    ]  # fmt: skip


def _station_overlays(layers: MapLayers, latlng: LatLng) -> list[dict[str, Any]]:
    stations = latlng(layers.stations)
    radii = np.asarray(layers.radii, dtype=np.float64).round(4).tolist()
    return [
        _overlay(
            'footprints', 'circles', len(stations), points=stations, radii=radii,
            style={'color': FOOTPRINT, 'weight': 0.7, 'fill': False},
        ),
        _overlay(
            'tour', 'polylines', len(layers.route), parts=[latlng(layers.route)],
            style={'color': TOUR, 'weight': 1, 'opacity': 0.8},
        ),
        _overlay(
            'stations', 'dots', len(stations), points=stations, tooltip='station {i}',
            style={'radius': 2, 'color': TOUR, 'weight': 0, 'fillOpacity': 0.9},
        ),
    ]  # fmt: skip


def _lines_overlays(layers: LinesLayers, latlng: LatLng) -> list[dict[str, Any]]:
    u = layers.bathy.units
    repaired = np.array([[h.x, h.y] for h in layers.repaired]).reshape(-1, 2)
    notes = [
        f'holiday of {h.cells:,} cells ({area_text(h.area, u)}) the sweep left, visited by a repair run'
        for h in layers.repaired
    ]
    return [
        _overlay(
            'swaths', 'polygons', len(layers.swaths), parts=_polygons(latlng, layers.swaths),
            style={'stroke': False, 'fillColor': SWATH, 'fillOpacity': 0.25},
        ),
        _overlay(
            'path', 'polylines', len(layers.path), parts=[latlng(layers.path)],
            style={'color': TURN, 'weight': 1.5, 'opacity': 0.9},
        ),
        _overlay(
            'survey lines', 'polylines', len(layers.lines), parts=_parts(latlng, layers.lines),
            style={'color': TOUR, 'weight': 1.5, 'opacity': 0.9},
        ),
        _overlay(
            'waypoints', 'dots', len(layers.waypoints), False, points=latlng(layers.waypoints),
            tooltip='waypoint {i}', style={'radius': 2, 'color': TOUR, 'weight': 0, 'fillOpacity': 0.9},
        ),
        _overlay(
            'repaired holidays', 'dots', len(layers.repaired), points=latlng(repaired), tooltips=notes,
            style={'radius': 3, 'color': REPAIRED, 'weight': 1, 'fill': False},
        ),
    ]  # fmt: skip


def _legend(layers: AreaLayers) -> list[list[str]]:
    """Legend rows: [label, swatch colour], both modes' areas and markers around each mode's own."""
    u = 'm' if layers.bathy.units == 'm' else f'{layers.bathy.units} units'
    areas = [
        ['depth (darker is deeper)', '#4292c6'],
        ['left-out shallows', SHALLOWS],
        ['unreachable water', UNREACHABLE],
        ['outside the boundary (veiled)', '#c6dbef'],
        [f'surveyed, shallower than the nav depth {layers.nav_depth:g} {u}: seen from deeper water', NAV_LINE],
    ]
    if isinstance(layers, LinesLayers):
        own = [
            ['swaths: the lakebed each line sees', SWATH],
            ['path: turns and connections', TURN],
            ['survey lines (waypoints: switched off)', TOUR],
            ['holidays the sweep left, seen by repair runs (circled)', REPAIRED],
        ]
    else:
        own = [['footprints', FOOTPRINT], ['tour / stations', TOUR]]
    return [*areas, *own, ['start', START], ['unseen cells', UNSEEN]]


def map_data(layers: AreaLayers) -> dict[str, Any]:
    """What the page draws: overlays in drawing order, coordinates as [lat, lon] (or [y, x] in
    grid units without a CRS), each with the number of features it holds."""
    b = layers.bathy
    latlng = _latlng(b)
    xmin, ymin, xmax, ymax = b.bounds()
    corners = np.array(latlng(np.array([[xmin, ymin], [xmin, ymax], [xmax, ymin], [xmax, ymax]])))
    if isinstance(layers, LinesLayers):
        own = _lines_overlays(layers, latlng)
    else:
        assert isinstance(layers, MapLayers)
        own = _station_overlays(layers, latlng)
    return {
        'georeferenced': b.crs is not None,
        'bounds': [corners.min(axis=0).tolist(), corners.max(axis=0).tolist()],
        'overlays': [*_area_overlays(layers), *own, *_marker_overlays(layers, latlng)],
        'legend': _legend(layers),
        'title': layers.title,
        'caption': layers.caption,
    }


PAGE_SCRIPT = r"""
const D = JSON.parse(document.getElementById('plan-data').textContent);
const map = L.map('map', {crs: D.georeferenced ? L.CRS.EPSG3857 : L.CRS.Simple, preferCanvas: true,
                          attributionControl: false, minZoom: -10, zoomSnap: 0.25});
map.fitBounds(D.bounds);  // a view before any vector layer: polygons clip to the renderer's bounds
function tip(o, i) { return o.tooltips ? o.tooltips[i] : o.tooltip && o.tooltip.replace('{i}', i); }
function dot(o, p, i) { const m = L.circleMarker(p, o.style); const t = tip(o, i); return t ? m.bindTooltip(t) : m; }
const make = {
  image: o => L.imageOverlay(o.url, D.bounds, {className: 'raster'}),
  polylines: o => L.polyline(o.parts, o.style),
  polygons: o => L.layerGroup(o.parts.map(area => L.polygon(area, o.style))),  // [[exterior, ...holes], ...]
  circles: o => L.layerGroup(o.points.map((p, i) => L.circle(p, Object.assign({radius: o.radii[i]}, o.style)))),
  dots: o => L.layerGroup(o.points.map((p, i) => dot(o, p, i))),
};
const overlays = {}, counts = {};
D.overlays.forEach(o => {
  overlays[o.name] = make[o.type](o);
  counts[o.name] = o.count;
  if (o.show) { overlays[o.name].addTo(map); }
});
L.control.layers(null, overlays, {collapsed: false}).addTo(map);
if (D.georeferenced) { L.control.scale({imperial: false}).addTo(map); }
const legend = L.control({position: 'bottomright'});
legend.onAdd = function () {
  const div = L.DomUtil.create('div', 'legend');
  div.innerHTML = '<b>' + D.title + '</b><br>' + D.legend.map(r => '<i style="background:' + r[1] + '"></i>' + r[0])
    .join('<br>') + '<br><span class="caption">' + D.caption.replace(/\n/g, '<br>') + '</span>' +
    (D.georeferenced ? '<br>north is up (WGS 84)' : '<br>grid units, no CRS');
  return div;
};
legend.addTo(map);
document.body.dataset.layers = JSON.stringify(counts);
"""

PAGE_STYLE = """
html, body, #map { height: 100%; margin: 0; background: #e8e3d3; }
.raster { image-rendering: pixelated; }
.legend { background: rgba(255,255,255,0.9); padding: 6px 8px; font: 12px sans-serif; max-width: 420px; }
.legend i { display: inline-block; width: 12px; height: 12px; margin-right: 6px; vertical-align: middle; }
.legend .caption { font-size: 11px; color: #333; }
"""


def html_document(layers: AreaLayers) -> str:
    """The whole page as one string."""
    css = re.sub(r'url\(images/[^)]*\)', 'none', _asset('leaflet.css'))  # no image is ever fetched
    data = json.dumps(map_data(layers)).replace('</', '<\\/')
    title = layers.title.replace('&', '&amp;').replace('<', '&lt;')
    return (
        '<!DOCTYPE html>\n<html lang="en">\n<head>\n<meta charset="utf-8">\n'
        f'<title>{title}</title>\n<style>\n{css}\n{PAGE_STYLE}</style>\n'
        f'<script>\n{_asset("leaflet.js")}\n</script>\n</head>\n<body>\n<div id="map"></div>\n'
        f'<script type="application/json" id="plan-data">{data}</script>\n'
        f'<script>\n{PAGE_SCRIPT}</script>\n</body>\n</html>\n'
    )


def write_html_map(layers: AreaLayers, path: str | Path) -> None:
    """Write plan.html."""
    Path(path).write_text(html_document(layers), encoding='utf-8')
