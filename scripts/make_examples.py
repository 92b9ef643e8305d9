"""Write the README's example inputs into examples/ from the sample lake (deterministic).

examples/soundings.csv: x, y, depth soundings (UTM 17N, m) along survey lines 10 m apart,
every 4 m, as an echosounder drive would give them; examples/lake_dem.tif: a 2 m elevation
DEM (surface at 110.2 m, land rising from the shore); examples/survey_boundary.geojson: the
part of the lake to survey (lon/lat). Usage: .venv/bin/python scripts/make_examples.py
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
from pyproj import Transformer

from lakecover_planner.core.bathymetry import write_depth_geotiff
from lakecover_planner.core.samples import SAMPLE_LAKE_CRS, SAMPLE_LAKE_ORIGIN, synthetic_lake

WATER_LEVEL = 110.2
OUT = Path(__file__).resolve().parent.parent / 'examples'


def soundings(depth: np.ndarray, step: float) -> str:
    """Soundings along east-west lines 10 m apart, every 4 m, with 0.2 m position noise."""
    rng = np.random.default_rng(11)
    ox, oy = SAMPLE_LAKE_ORIGIN
    rows, cols = depth.shape
    lines = ['easting,northing,depth']
    for y in np.arange(5.0, rows * step, 10.0):
        for x in np.arange(2.0, cols * step, 4.0):
            d = depth[int(rows - 1 - y // step), int(x // step)]
            if np.isfinite(d):
                ex, ny = x + rng.normal(0, 0.2), y + rng.normal(0, 0.2)
                lines.append(f'{ox + ex:.2f},{oy + ny:.2f},{d:.2f}')
    return '\n'.join(lines) + '\n'


def dem(depth: np.ndarray) -> np.ndarray:
    """Elevations (m): the lake surface minus depth, land rising 0.5 m per cell from the shore."""
    from scipy import ndimage

    land = ~np.isfinite(depth)
    rise = ndimage.distance_transform_edt(land) * 0.5
    return np.where(land, WATER_LEVEL + 0.3 + rise, WATER_LEVEL - np.nan_to_num(depth))


def boundary() -> dict:
    """The western two thirds of the lake, as a lon/lat polygon."""
    ox, oy = SAMPLE_LAKE_ORIGIN
    ring = [(ox + 20, oy + 20), (ox + 330, oy + 20), (ox + 330, oy + 340), (ox + 20, oy + 340), (ox + 20, oy + 20)]
    to_lonlat = Transformer.from_crs(SAMPLE_LAKE_CRS, 'EPSG:4326', always_xy=True)
    coords = [[round(v, 7) for v in to_lonlat.transform(x, y)] for x, y in ring]
    return {
        'type': 'FeatureCollection',
        'features': [
            {
                'type': 'Feature',
                'properties': {'name': 'survey area'},
                'geometry': {'type': 'Polygon', 'coordinates': [coords]},
            }
        ],
    }


def main() -> None:
    depth, _, _, step = synthetic_lake()
    OUT.mkdir(exist_ok=True)
    (OUT / 'soundings.csv').write_text(soundings(depth, step))
    coarse = depth[::2, ::2]  # 2 m cells
    ox, oy = SAMPLE_LAKE_ORIGIN
    write_depth_geotiff(OUT / 'lake_dem.tif', dem(coarse), SAMPLE_LAKE_CRS, (ox, oy + depth.shape[0] * step), 2 * step)
    (OUT / 'survey_boundary.geojson').write_text(json.dumps(boundary(), indent=1) + '\n')


if __name__ == '__main__':
    main()
