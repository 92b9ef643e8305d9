"""plan.html: an interactive map of a plan (Leaflet), one self-contained file that works offline.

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
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from lakecover_planner.layers import MapLayers
from lakecover_planner.plot import FOOTPRINT, OUTSIDE, SHALLOWS, START, TOUR, UNREACHABLE, UNSEEN

LAYER_NAMES = (
    'depth',
    'footprints',
    'tour',
    'stations',
    'start',
    'left-out shallows',
    'unreachable water',
    'outside the boundary',
    'unseen cells',
)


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


def map_data(layers: MapLayers) -> dict[str, Any]:
    """What the page draws: coordinates as [lat, lon] (or [y, x] in grid units without a CRS)."""
    b = layers.bathy
    georef = b.crs is not None

    def latlng(xy: NDArray[np.float64]) -> list[list[float]]:
        xy = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
        if georef and len(xy):
            both = np.vstack([xy, xy[:1]])  # never one point: pyproj 3.6 with numpy 1.26 warns on those
            lon, lat = b.to_lonlat(both[:, 0], both[:, 1])
            return np.column_stack([lat, lon])[: len(xy)].round(7).tolist()
        return xy[:, ::-1].round(6).tolist()

    xmin, ymin, xmax, ymax = b.bounds()
    corners = np.array(latlng(np.array([[xmin, ymin], [xmin, ymax], [xmax, ymin], [xmax, ymax]])))
    bounds = [corners.min(axis=0).tolist(), corners.max(axis=0).tolist()]
    unseen = b.centres(*np.nonzero(layers.unseen))
    return {
        'georeferenced': georef,
        'bounds': bounds,
        'rasters': {
            'depth': _png(_depth_rgba(b.depth, b.water)),
            'left-out shallows': _png(_mask_rgba(layers.shallows, SHALLOWS)),
            'unreachable water': _png(_mask_rgba(layers.unreachable, UNREACHABLE)),
            'outside the boundary': _png(_mask_rgba(layers.outside, OUTSIDE, 0.6)),
        },
        'counts': {
            'depth': int(b.water.sum()),
            'left-out shallows': int(layers.shallows.sum()),
            'unreachable water': int(layers.unreachable.sum()),
            'outside the boundary': int(layers.outside.sum()),
        },
        'stations': latlng(layers.stations),
        'radii': np.asarray(layers.radii, dtype=np.float64).round(4).tolist(),
        'tour': latlng(layers.route),
        'start': latlng(np.array([layers.start])) if layers.start is not None else [],
        'unseen': latlng(unseen),
        'title': layers.title,
        'caption': layers.caption,
        'colours': {
            'footprints': FOOTPRINT,
            'tour': TOUR,
            'stations': TOUR,
            'start': START,
            'left-out shallows': SHALLOWS,
            'unreachable water': UNREACHABLE,
            'unseen cells': UNSEEN,
        },
    }


PAGE_SCRIPT = r"""
const D = JSON.parse(document.getElementById('plan-data').textContent);
const map = L.map('map', {crs: D.georeferenced ? L.CRS.EPSG3857 : L.CRS.Simple, preferCanvas: true,
                          attributionControl: false, minZoom: -10, zoomSnap: 0.25});
const overlays = {}, counts = {};
function add(name, layer, n) { overlays[name] = layer; counts[name] = n; layer.addTo(map); }
add('depth', L.imageOverlay(D.rasters['depth'], D.bounds, {className: 'raster'}), D.counts['depth']);
add('left-out shallows', L.imageOverlay(D.rasters['left-out shallows'], D.bounds, {className: 'raster'}),
    D.counts['left-out shallows']);
add('unreachable water', L.imageOverlay(D.rasters['unreachable water'], D.bounds, {className: 'raster'}),
    D.counts['unreachable water']);
add('outside the boundary', L.imageOverlay(D.rasters['outside the boundary'], D.bounds, {className: 'raster'}),
    D.counts['outside the boundary']);
const c = D.colours;
const fp = L.layerGroup();
D.stations.forEach((p, i) => L.circle(p, {radius: D.radii[i], color: c.footprints, weight: 0.7, fill: false})
  .addTo(fp));
add('footprints', fp, D.stations.length);
add('tour', L.polyline(D.tour, {color: c.tour, weight: 1, opacity: 0.8}), D.tour.length);
const st = L.layerGroup();
D.stations.forEach((p, i) => L.circleMarker(p, {radius: 2, color: c.stations, weight: 0, fillOpacity: 0.9})
  .bindTooltip('station ' + i).addTo(st));
add('stations', st, D.stations.length);
const sp = L.layerGroup();
D.start.forEach(p => L.circleMarker(p, {radius: 7, color: 'white', weight: 2, fillColor: c.start, fillOpacity: 1})
  .bindTooltip('start').addTo(sp));
add('start', sp, D.start.length);
const un = L.layerGroup();
D.unseen.forEach(p => L.circleMarker(p, {radius: 3, color: c['unseen cells'], weight: 1, fillOpacity: 0.9})
  .addTo(un));
add('unseen cells', un, D.unseen.length);
L.control.layers(null, overlays, {collapsed: false}).addTo(map);
if (D.georeferenced) { L.control.scale({imperial: false}).addTo(map); }
const legend = L.control({position: 'bottomright'});
legend.onAdd = function () {
  const div = L.DomUtil.create('div', 'legend');
  const rows = [['depth (darker is deeper)', '#4292c6'], ['left-out shallows', c['left-out shallows']],
                ['unreachable water', c['unreachable water']], ['outside the boundary (veiled)', '#c6dbef'],
                ['unseen cells', c['unseen cells']], ['footprints', c.footprints], ['tour / stations', c.tour],
                ['start', c.start]];
  div.innerHTML = '<b>' + D.title + '</b><br>' + rows.map(r => '<i style="background:' + r[1] + '"></i>' + r[0])
    .join('<br>') + '<br><span class="caption">' + D.caption.replace(/\n/g, '<br>') + '</span>' +
    (D.georeferenced ? '<br>north is up (WGS 84)' : '<br>grid units, no CRS');
  return div;
};
legend.addTo(map);
map.fitBounds(D.bounds);
document.body.dataset.layers = JSON.stringify(counts);
"""

PAGE_STYLE = """
html, body, #map { height: 100%; margin: 0; background: #e8e3d3; }
.raster { image-rendering: pixelated; }
.legend { background: rgba(255,255,255,0.9); padding: 6px 8px; font: 12px sans-serif; max-width: 420px; }
.legend i { display: inline-block; width: 12px; height: 12px; margin-right: 6px; vertical-align: middle; }
.legend .caption { font-size: 11px; color: #333; }
"""


def html_document(layers: MapLayers) -> str:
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


def write_html_map(layers: MapLayers, path: str | Path) -> None:
    """Write plan.html."""
    Path(path).write_text(html_document(layers), encoding='utf-8')
