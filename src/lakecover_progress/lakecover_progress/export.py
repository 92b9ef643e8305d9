"""Progress outputs: the seen-count raster (the planner's ``--seen``), the holes as GeoJSON, the report."""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from lakecover_common import outdir
from lakecover_common.interrupts import finish_then_interrupt
from lakecover_planner.core.bathymetry import Bathymetry
from lakecover_progress.core.progress import Progress

REPORT = 'progress.json'  # the file that marks a folder as a progress replay's
REPORT_FILES = frozenset({REPORT, 'seen.tif', 'holes.geojson', 'seen.png'})  # every name write_outputs may write


def _transform(bathy: Bathymetry) -> Any:
    from rasterio.transform import Affine

    return Affine(bathy.dx, 0.0, bathy.x0 - bathy.dx / 2, 0.0, bathy.dy, bathy.y0 - bathy.dy / 2)


def write_seen_raster(path: str | Path, bathy: Bathymetry, counts: NDArray[np.int32]) -> Path:
    """Seen counts (uint16, 0 = unseen) on the bathymetry's grid, with its CRS."""
    import rasterio

    path = Path(path)
    with rasterio.open(
        path,
        'w',
        driver='GTiff',
        width=bathy.shape[1],
        height=bathy.shape[0],
        count=1,
        dtype='uint16',
        crs=bathy.crs,
        transform=_transform(bathy),
        compress='deflate',
    ) as ds:
        ds.write(np.clip(counts, 0, 65535).astype(np.uint16), 1)
        ds.update_tags(1, meaning='times each lakebed cell was seen by the sensor')
    return path


def holes_geojson(bathy: Bathymetry, unseen: NDArray[np.bool_]) -> dict[str, Any]:
    """The unseen surveyed cells as GeoJSON polygons (WGS 84 lon/lat), with their area (m²)."""
    from rasterio.features import shapes

    features = []
    for geom, _value in shapes(unseen.astype(np.uint8), mask=unseen, transform=_transform(bathy), connectivity=8):
        rings = []
        for ring in geom['coordinates']:
            xy = np.asarray(ring, dtype=float)
            lon, lat = bathy.to_lonlat(xy[:, 0], xy[:, 1])
            rings.append([[round(float(a), 8), round(float(b), 8)] for a, b in zip(lon, lat, strict=True)])
        outer = np.asarray(geom['coordinates'][0], dtype=float)
        area = 0.5 * abs(float(np.dot(outer[:-1, 0], outer[1:, 1]) - np.dot(outer[1:, 0], outer[:-1, 1])))
        features.append(
            {
                'type': 'Feature',
                'properties': {'area_m2': round(area, 2)},
                'geometry': {'type': 'Polygon', 'coordinates': rings},
            }
        )
    return {'type': 'FeatureCollection', 'features': features}


def report(progress: Progress, plan_estimate_s: float | None) -> dict[str, Any]:
    """The progress as a JSON-able dict: the summary, and every skipped waypoint with its reason."""
    skipped = [
        {'x': h['pose'].x, 'y': h['pose'].y, 'reason': h['reason']} for h in progress.history if h['state'] == 'skipped'
    ]
    out: dict[str, Any] = dict(progress.summary().as_dict())
    out['plan_estimate_s'] = plan_estimate_s
    out['skipped_waypoints'] = skipped
    out['passed_waypoints'] = [
        {'x': h['pose'].x, 'y': h['pose'].y, 'dwelt_s': h.get('dwelt_s', 0.0)}
        for h in progress.history
        if h['state'] == 'passed'
    ]
    out['options'] = {
        k: progress.options[k]
        for k in ('mode', 'half_angle_deg', 'draft', 'min_depth', 'dwell', 'dwell_tolerance', 'speed')
    }
    return out


def check_out_dir(out: str | Path, inputs: Sequence[str | Path] = ()) -> Path:
    """``out`` if a progress replay may be written there: new, empty, or an earlier replay's
    folder (progress.json and the other REPORT_FILES only), holding none of the ``inputs``
    (the bag, the state file ...); else LakecoverError. Checked before the bag is read."""
    return outdir.check_out_dir(out, REPORT, 'a progress replay', REPORT_FILES, inputs)


def write_outputs(
    out: str | Path, progress: Progress, plan_estimate_s: float | None, *, plot: bool = True
) -> list[Path]:
    """progress.json, seen.tif, holes.geojson and (with ``plot``) seen.png, written into a
    scratch folder that then replaces ``out`` whole: a Ctrl-C or error leaves ``out`` as it was."""
    bathy = progress.survey.bathy
    unseen = progress.survey.surveyed & ~progress.seen()
    with outdir.written_whole(out, REPORT, 'a progress replay', REPORT_FILES) as scratch:
        (scratch / REPORT).write_text(json.dumps(report(progress, plan_estimate_s), indent=1))
        write_seen_raster(scratch / 'seen.tif', bathy, progress.counts)
        (scratch / 'holes.geojson').write_text(json.dumps(holes_geojson(bathy, unseen)))
        if plot:
            from lakecover_progress.plot import plot_progress

            with finish_then_interrupt():  # matplotlib stopped midway raises errors of its own
                plot_progress(progress, scratch / 'seen.png')
        names = sorted(item.name for item in scratch.iterdir())
    return [Path(out) / name for name in names]
