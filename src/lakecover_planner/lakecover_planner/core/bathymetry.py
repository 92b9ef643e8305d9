"""Bathymetry grids: loading (GeoTIFF, ESRI ASCII, BAG, IHO S-102, CSV/XYZ soundings,
.npy/.npz) and masks.

BAG (Open Navigation Surface ``.bag``, an HDF5 file) holds elevations, negative down, on its
vertical datum: depth = ``water_level`` − elevation. S-102 (``.h5``) holds depths, positive
down, below its vertical datum: depth = depth + ``water_level`` (the surface's height above
that datum). Both carry an uncertainty band (σ, m), and ``uncertainty_k`` plans on the shallow
side of it: depth − k·σ. A ``.bag`` given to the planner is a BAG grid; a ROS bag (a folder,
or a ROS 1 ``.bag`` file) is refused with a one-line error that says so.

Input is read strictly: an ESRI ASCII body must hold ncols × nrows numeric tokens (or the
nodata value) before GDAL fills anything in; soundings may not repeat a position or hold a
non-numeric row after the data starts; NaN values need a NaN nodata; rasters must be north-up.

Depths are metres, positive down. A cell is water where its depth is finite and > 0; land
and nodata are NaN. Grid coordinates are the file's own (CRS units, metres once metric):
``x = x0 + col * dx``, ``y = y0 + row * dy`` at cell centres (``dy < 0`` for north-up).
"""

from __future__ import annotations

import json
import math
import re
from dataclasses import dataclass, replace
from functools import lru_cache
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike, NDArray
from pyproj import Transformer

from lakecover_common.errors import LakecoverError

RASTER_SUFFIXES = {'.tif', '.tiff', '.gtiff', '.asc', '.bag', '.h5'}
HDF5_SIGNATURE = b'\x89HDF\r\n\x1a\n'
ASCII_HEADER_KEYS = {'ncols', 'nrows', 'xllcorner', 'yllcorner', 'xllcenter', 'yllcenter', 'cellsize', 'dx', 'dy'}
POINT_SUFFIXES = {'.csv', '.xyz', '.txt'}
ARRAY_SUFFIXES = {'.npy', '.npz'}


@dataclass(frozen=True)
class Bathymetry:
    """A depth raster (m, positive down; NaN = not water) on a regular axis-aligned grid."""

    depth: NDArray[np.float64]
    x0: float
    y0: float
    dx: float
    dy: float
    crs: str | None = None
    name: str = 'bathymetry'
    units: str = 'm'  # of x, y and depth: metres, or 'unit square' for the analytic sample

    @property
    def shape(self) -> tuple[int, int]:
        return self.depth.shape  # type: ignore[return-value]

    @property
    def cell_area(self) -> float:
        """Area of one cell in grid units squared (m² when metric)."""
        return abs(self.dx * self.dy)

    @property
    def water(self) -> NDArray[np.bool_]:
        return np.isfinite(self.depth) & (self.depth > 0)

    def xs(self) -> NDArray[np.float64]:
        """Cell-centre x of every column."""
        return self.x0 + self.dx * np.arange(self.depth.shape[1])

    def ys(self) -> NDArray[np.float64]:
        """Cell-centre y of every row."""
        return self.y0 + self.dy * np.arange(self.depth.shape[0])

    def cell_of(self, x: NDArray[np.float64], y: NDArray[np.float64]) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
        """(row, col) of the cells containing points, clipped to the grid."""
        rows, cols = self.depth.shape
        r = grid_index((np.asarray(y) - self.y0) / self.dy, rows)
        return r, grid_index((np.asarray(x) - self.x0) / self.dx, cols)

    def centres(self, rows: ArrayLike, cols: ArrayLike) -> NDArray[np.float64]:
        """Cell-centre (x, y) of cells (K×2): the inverse of :meth:`cell_of`."""
        return np.column_stack([self.x0 + np.asarray(cols) * self.dx, self.y0 + np.asarray(rows) * self.dy])

    def to_lonlat(self, x: ArrayLike, y: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """WGS 84 longitude and latitude (deg) of grid coordinates; the grid needs a CRS."""
        if self.crs is None:
            raise LakecoverError(f'{self.name} has no CRS, so it has no longitude and latitude')
        lon, lat = _to_wgs84(self.crs).transform(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        return np.asarray(lon), np.asarray(lat)

    def from_lonlat(self, lon: ArrayLike, lat: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Grid coordinates of WGS 84 longitudes and latitudes (deg); the grid needs a CRS."""
        if self.crs is None:
            raise LakecoverError(f'{self.name} has no CRS, so it has no longitude and latitude')
        x, y = _from_wgs84(self.crs).transform(np.asarray(lon, dtype=float), np.asarray(lat, dtype=float))
        return np.asarray(x), np.asarray(y)

    def bounds(self) -> tuple[float, float, float, float]:
        """(xmin, ymin, xmax, ymax) of the cell edges."""
        xs, ys = self.xs(), self.ys()
        hx, hy = abs(self.dx) / 2, abs(self.dy) / 2
        return xs.min() - hx, ys.min() - hy, xs.max() + hx, ys.max() + hy


def grid_index(u: NDArray[np.float64], count: int) -> NDArray[np.intp]:
    """The index of the cell nearest grid coordinates ``u`` (in cells from the first cell's centre,
    along a row or a column of ``count`` cells), clipped to the grid: :meth:`Bathymetry.cell_of`
    along one axis (np.minimum/np.maximum, np.clip's values with less overhead: the hot loops of
    the lines mode call it for a few points at a time)."""
    return np.minimum(np.maximum(np.rint(u).astype(np.intp), 0), count - 1)


@lru_cache(maxsize=8)
def _to_wgs84(crs: str) -> Transformer:
    """The (cached) transformer from a grid CRS to WGS 84 lon/lat."""
    return Transformer.from_crs(crs, 'EPSG:4326', always_xy=True)


@lru_cache(maxsize=8)
def _from_wgs84(crs: str) -> Transformer:
    """The (cached) transformer from WGS 84 lon/lat to a grid CRS."""
    return Transformer.from_crs('EPSG:4326', crs, always_xy=True)


def load_bathymetry(
    path: str | Path,
    *,
    elevation: bool = False,
    water_level: float = 0.0,
    crs: str | None = None,
    cell_size: float | None = None,
    all_water: bool = False,
    uncertainty_k: float = 0.0,
    nodata: str | float | None = None,
) -> Bathymetry:
    """Read a bathymetry file into depths (m, positive down), land and nodata masked.

    ``elevation``: the file holds elevations; depth = ``water_level`` - elevation.
    ``crs``: the CRS of a file that carries none. ``cell_size``: grid step for soundings and
    plain arrays. ``all_water``: accept a grid with no land and no nodata at all (otherwise
    refused, since it is usually an elevation grid read as depths). ``uncertainty_k``: plan
    on depth − k·σ of a BAG or S-102 grid's uncertainty band (cells without σ taken as exact).
    ``nodata``: the value that marks land or no data in a file that declares none (``nan``
    allows NaN cells).
    """
    path = Path(path)
    suffix = path.suffix.lower()
    if path.is_dir():
        raise LakecoverError(
            f'{path} is a folder (a ROS bag?): give a bathymetry file; a .bag file is read as a BAG grid'
        )
    if not path.is_file():
        raise LakecoverError(f'bathymetry file {path} does not exist')
    sigma = None
    marker = _parse_nodata(nodata)
    if suffix in RASTER_SUFFIXES:
        if suffix in ('.bag', '.h5'):
            values, bathy, sigma = _read_hydrographic(path)
            elevation = True
            if suffix == '.h5':  # S-102 depths below the datum: as elevations, the surface at water_level
                values = -values
        else:
            body = _check_ascii_grid(path, marker) if suffix == '.asc' else None
            values, bathy, _ = _read_raster(path, marker, body=body)
    elif suffix in POINT_SUFFIXES:
        values, bathy = _read_soundings(path, cell_size, marker)
    elif suffix in ARRAY_SUFFIXES:
        values, bathy, elevation = _read_array(path, cell_size, elevation, marker)
    else:
        known = ', '.join(sorted(RASTER_SUFFIXES | POINT_SUFFIXES | ARRAY_SUFFIXES))
        raise LakecoverError(f'{path.name}: unknown bathymetry format {suffix!r} (known: {known})')
    if crs is not None:
        if bathy.crs is not None:
            raise LakecoverError(f'{path.name} already has a CRS; drop --crs')
        bathy = replace(bathy, crs=_parse_crs(crs))
    depth = water_level - values if elevation else values
    if uncertainty_k:
        if sigma is None:
            raise LakecoverError(f'{path.name} has no uncertainty band; drop --uncertainty-k')
        depth = depth - uncertainty_k * np.where(np.isfinite(sigma), sigma, 0.0)
    no_land = bool(np.all(np.isfinite(depth) & (depth > 0)))
    depth = np.where(np.isfinite(depth) & (depth > 0), depth, np.nan)
    if not np.any(np.isfinite(depth)):
        what = f'below the water level {water_level} m' if elevation else 'with a positive depth'
        raise LakecoverError(f'{path.name}: no water cells (no cell {what})')
    if no_land and not elevation and not all_water:
        raise LakecoverError(
            f'{path.name}: every cell is water and none is land or nodata; this looks like an '
            'elevation grid read as depths (use --elevation --water-level Z, or --all-water '
            'if the grid really is all water)'
        )
    bathy = replace(bathy, depth=depth, name=path.stem)
    if bathy.crs is not None:
        bathy = _to_metric(bathy)
    return bathy


def _parse_crs(text: str) -> str:
    from pyproj import CRS
    from pyproj.exceptions import CRSError

    try:
        return CRS.from_user_input(text).to_wkt()
    except CRSError as exc:
        raise LakecoverError(f'unknown CRS {text!r}: {exc}') from exc


def _parse_nodata(value: str | float | None) -> float | None:
    """The nodata value as a float (NaN allowed), or None."""
    if value is None:
        return None
    try:
        return float(value)
    except ValueError:
        raise LakecoverError(f'nodata must be a number or nan, got {value!r}') from None


def _mask_nodata(values: NDArray[np.float64], nodata: float) -> NDArray[np.float64]:
    """``values`` with the cells equal to ``nodata`` (or NaN, for a NaN nodata) set to NaN."""
    return np.where(np.isnan(values) if np.isnan(nodata) else values == nodata, np.nan, values)


def _read_raster(
    path: Path, marker: float | None = None, driver: str | None = None, body: NDArray[np.float64] | None = None
) -> tuple[NDArray[np.float64], Bathymetry, NDArray[np.float64] | None]:
    """Band 1 (NaN where nodata, or where ``marker`` for a file that declares no nodata), the
    grid, and (with a BAG/S-102 ``driver``) band 2 as σ. ``body``: band 1's values as already
    read (an ESRI ASCII grid's, checked token by token), so GDAL reads only the georeferencing."""
    import rasterio
    from rasterio.errors import RasterioIOError

    try:
        with rasterio.open(path, driver=driver) if driver else rasterio.open(path) as ds:
            band = np.ma.masked_invalid(body) if body is not None else ds.read(1, masked=True)
            sigma = ds.read(2, masked=True).astype(np.float64).filled(np.nan) if driver and ds.count >= 2 else None
            t = ds.transform
            crs = (_horizontal_wkt(ds.crs) if driver else ds.crs.to_wkt()) if ds.crs else None
            nodata = ds.nodata
    except RasterioIOError as exc:
        raise LakecoverError(f'cannot read raster {path.name}: {exc}') from exc
    if t.b != 0 or t.d != 0:
        raise LakecoverError(f'{path.name}: rotated rasters are not supported; warp it north-up first')
    values = band.astype(np.float64).filled(np.nan)
    raw = np.asarray(band.data, dtype=np.float64)
    if marker is not None:
        if nodata is not None:
            raise LakecoverError(f'{path.name} already declares nodata {nodata}; drop --nodata')
        values, nodata = _mask_nodata(values, marker), marker
    nan_ok = body is not None or (nodata is not None and np.isnan(nodata))  # a checked body: NaN is nodata
    if np.isnan(raw).any() and not nan_ok:
        raise LakecoverError(f'{path.name}: holds NaN values but declares no NaN nodata (give --nodata nan)')
    grid = Bathymetry(values, t.c + t.a / 2, t.f + t.e / 2, t.a, t.e, crs)
    return values, grid, sigma


def _check_ascii_grid(path: Path, marker: float | None = None) -> NDArray[np.float64]:
    """An ESRI ASCII grid checked before GDAL reads it (GDAL fills a short body or a bad token
    with 0, which the planner would take for shore): ncols × nrows values, each numeric or the
    nodata token; NaN only where the nodata value (or the ``marker`` given for it) is NaN.
    Returns the body (nrows × ncols, NaN where nodata), so no GDAL version's parser decides it."""
    try:
        text = path.read_text()
    except (OSError, UnicodeDecodeError) as exc:
        raise LakecoverError(f'cannot read ESRI ASCII grid {path.name}: {exc}') from exc
    header: dict[str, str] = {}
    lines = text.splitlines()
    body_start = len(lines)
    for i, line in enumerate(lines):
        fields = line.split()
        if not fields:
            continue
        key = fields[0].lower()
        if key in ASCII_HEADER_KEYS or key == 'nodata_value':
            if len(fields) != 2:
                raise LakecoverError(f'{path.name}:{i + 1}: header line {line.strip()!r} needs one value')
            header[key] = fields[1]
            continue
        body_start = i
        break
    try:
        ncols, nrows = int(header['ncols']), int(header['nrows'])
    except (KeyError, ValueError):
        raise LakecoverError(f'{path.name}: ESRI ASCII header needs integer ncols and nrows') from None
    nodata = header.get('nodata_value')
    tokens = ' '.join(lines[body_start:]).split()
    if len(tokens) != ncols * nrows:
        raise LakecoverError(f'{path.name}: {len(tokens)} values for ncols {ncols} × nrows {nrows} = {ncols * nrows}')
    nan_nodata = (nodata is not None and nodata.lower() in ('nan', '-nan')) or (
        nodata is None and marker is not None and np.isnan(marker)
    )
    values = np.empty(len(tokens), dtype=np.float64)
    for k, token in enumerate(tokens):
        if token == nodata:
            values[k] = np.nan
            continue
        try:
            value = float(token)
        except ValueError:
            value = None
        if value is None or not (np.isfinite(value) or (nan_nodata and np.isnan(value))):
            raise LakecoverError(
                f'{path.name}: row {k // ncols + 1}, column {k % ncols + 1}: {token!r} is not a number '
                + ('' if nodata is None else f'or the nodata value {nodata}')
            )
        values[k] = value
    return values.reshape(nrows, ncols)


def _read_hydrographic(path: Path) -> tuple[NDArray[np.float64], Bathymetry, NDArray[np.float64] | None]:
    """A BAG (elevations) or S-102 (depths) grid and its uncertainty band (σ, m; NaN where none;
    None if the file has none: S-102 3.0 allows that)."""
    import rasterio

    head = path.read_bytes()[:8]
    if head.startswith(b'#ROSBAG'):
        raise LakecoverError(f'{path.name} is a ROS 1 bag, not a BAG bathymetry grid')
    if head != HDF5_SIGNATURE:
        raise LakecoverError(f'{path.name} is not an HDF5 file, so it is neither a BAG nor an S-102 grid')
    driver = 'BAG' if path.suffix.lower() == '.bag' else 'S102'
    with rasterio.Env() as env:
        if driver not in env.drivers():
            raise LakecoverError(
                f'{path.name}: this GDAL ({rasterio.__gdal_version__}) has no {driver} driver'
                + ('; S-102 grids need GDAL 3.8 or later' if driver == 'S102' else '')
            )
    return _read_raster(path, driver=driver)


def _horizontal_wkt(crs: object) -> str:
    """WKT of the horizontal part of a CRS (BAG and S-102 carry a compound one)."""
    from pyproj import CRS

    c = CRS.from_user_input(crs.to_wkt())  # type: ignore[attr-defined]
    return (c.sub_crs_list[0] if c.is_compound else c).to_wkt()


def _split_row(line: str) -> list[str]:
    return [f for f in re.split(r'[,;\s]+', line.strip()) if f]


# Column names a soundings header may use (lower case); the depth column is the third otherwise.
X_NAMES = ('x', 'easting', 'east', 'e')
Y_NAMES = ('y', 'northing', 'north', 'n')
DEPTH_NAMES = ('depth', 'z', 'depth_m', 'sounding', 'value')
HEADER_NAME = re.compile(r'[A-Za-z_][A-Za-z0-9_ ()\[\].-]*')


def _header_columns(fields: list[str]) -> tuple[int, int, int] | None:
    """Column indices of x, y and depth if ``fields`` is a header (every field a name), else None."""
    if not all(HEADER_NAME.fullmatch(f) for f in fields) or any(_is_number(f) for f in fields):
        return None
    names = [re.sub(r'[ ([].*', '', f).lower() for f in fields]

    def find(options: tuple[str, ...], default: int) -> int:
        return next((names.index(o) for o in options if o in names), default)

    return find(X_NAMES, 0), find(Y_NAMES, 1), find(DEPTH_NAMES, 2)


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def _read_soundings(
    path: Path, cell_size: float | None, marker: float | None = None
) -> tuple[NDArray[np.float64], Bathymetry]:
    """Grid x, y, z soundings by linear interpolation; cells far from any sounding are nodata.

    A first line made only of names is a header (columns x/easting, y/northing, depth/z found
    by name); any other field that is not a number is an error naming its line, and so are a
    NaN or infinite value and a position given twice. Soundings whose depth is ``marker``
    (nodata) are dropped.
    """
    from scipy.interpolate import griddata
    from scipy.spatial import cKDTree

    rows: list[list[float]] = []
    numbers: list[int] = []
    columns: tuple[int, int, int] | None = None
    seen_first = False
    for number, line in enumerate(path.read_text().splitlines(), start=1):
        fields = _split_row(line)
        if not fields or fields[0].startswith('#'):
            continue
        if not seen_first:
            seen_first = True
            columns = _header_columns(fields)
            if columns is not None:
                continue
        ix, iy, iz = columns or (0, 1, 2)
        if len(fields) <= max(ix, iy, iz):
            raise LakecoverError(f'{path.name}:{number}: need x, y, depth columns')
        try:
            row = [float(fields[ix]), float(fields[iy]), float(fields[iz])]
        except ValueError:
            raise LakecoverError(f'{path.name}:{number}: not a number in {line.strip()!r}') from None
        if marker is not None and (row[2] == marker or (np.isnan(marker) and np.isnan(row[2]))):
            continue
        if not all(np.isfinite(row)):
            raise LakecoverError(f'{path.name}:{number}: NaN or infinite value in {line.strip()!r}')
        rows.append(row)
        numbers.append(number)
    pts = np.asarray(rows, dtype=np.float64).reshape(-1, 3)
    if len(pts) < 3:
        raise LakecoverError(f'{path.name}: fewer than 3 soundings')
    _, first, inverse = np.unique(pts[:, :2], axis=0, return_index=True, return_inverse=True)
    repeated = np.flatnonzero(first[inverse.ravel()] != np.arange(len(pts)))
    if len(repeated):
        k = int(repeated[0])
        x, y = pts[k, :2]
        earlier = numbers[first[inverse.ravel()[k]]]
        raise LakecoverError(f'{path.name}:{numbers[k]}: sounding at ({x:.6g}, {y:.6g}) repeats line {earlier}')
    tree = cKDTree(pts[:, :2])
    spacing = float(np.median(tree.query(pts[:, :2], k=2)[0][:, 1]))
    step = float(cell_size) if cell_size else spacing
    if not step > 0:
        raise LakecoverError(f'{path.name}: duplicate soundings; give --cell-size')
    xmin, ymin = pts[:, :2].min(axis=0)
    xmax, ymax = pts[:, :2].max(axis=0)
    xs = np.arange(xmin, xmax + step / 2, step)
    ys = np.arange(ymax, ymin - step / 2, -step)
    gx, gy = np.meshgrid(xs, ys)
    values = griddata(pts[:, :2], pts[:, 2], (gx, gy), method='linear')
    far = tree.query(np.column_stack([gx.ravel(), gy.ravel()]))[0].reshape(gx.shape) > 2.0 * max(spacing, step)
    values[far] = np.nan
    return values, Bathymetry(values, float(xs[0]), float(ys[0]), step, -step, None)


def _read_array(
    path: Path, cell_size: float | None, elevation: bool, marker: float | None = None
) -> tuple[NDArray[np.float64], Bathymetry, bool]:
    """A 2-D array, row 0 north. ``.npz`` keys: depth or elevation; optional x0, y0, dx, dy,
    crs, nodata."""
    try:
        data = np.load(path, allow_pickle=False)
    except (ValueError, OSError) as exc:
        raise LakecoverError(f'cannot read array file {path.name}: {exc}') from exc
    meta: dict[str, object] = {}
    if isinstance(data, np.ndarray):
        values = data
    else:
        with data:
            keys = set(data.files)
            if 'depth' in keys:
                values = data['depth']
            elif 'elevation' in keys:
                values, elevation = data['elevation'], True
            else:
                raise LakecoverError(f'{path.name}: needs a "depth" or "elevation" array')
            meta = {
                k: data[k].item() if data[k].ndim == 0 else data[k]
                for k in keys & {'x0', 'y0', 'dx', 'dy', 'crs', 'nodata'}
            }
    if values.ndim != 2 or not np.issubdtype(values.dtype, np.number):
        raise LakecoverError(f'{path.name}: expected a 2-D numeric array, got shape {values.shape}')
    values = values.astype(np.float64)
    nodata = meta.get('nodata')
    if nodata is not None and marker is not None:
        raise LakecoverError(f'{path.name} already declares nodata {nodata}; drop --nodata')
    nodata = marker if nodata is None else nodata
    if nodata is not None:
        values = _mask_nodata(values, float(nodata))
    elif np.isnan(values).any():
        raise LakecoverError(
            f'{path.name}: holds NaN values but declares no nodata (give --nodata nan, or save an .npz with a '
            '"nodata" key)'
        )
    step = float(cell_size) if cell_size else 1.0
    dx = float(meta.get('dx', step))
    dy = float(meta.get('dy', -step))
    x0 = float(meta.get('x0', dx / 2))
    y0 = float(meta.get('y0', -dy * (values.shape[0] - 0.5)))
    crs = meta.get('crs')
    return values, Bathymetry(values, x0, y0, dx, dy, _parse_crs(str(crs)) if crs else None), elevation


def _to_metric(bathy: Bathymetry) -> Bathymetry:
    """A geographic (degree) grid warped onto its UTM zone; metric grids pass through."""
    from pyproj import CRS

    crs = CRS.from_wkt(bathy.crs or '')
    if not crs.is_geographic:
        unit = crs.axis_info[0].unit_name if crs.axis_info else 'metre'
        if unit not in ('metre', 'meter'):
            raise LakecoverError(f'{bathy.name}: CRS units are {unit}; reproject to metres first')
        return bathy
    import rasterio.warp
    from pyproj.aoi import AreaOfInterest
    from pyproj.database import query_utm_crs_info
    from rasterio.transform import Affine

    xmin, ymin, xmax, ymax = bathy.bounds()
    zones = query_utm_crs_info(datum_name='WGS 84', area_of_interest=AreaOfInterest(xmin, ymin, xmax, ymax))
    if not zones:
        raise LakecoverError(f'{bathy.name}: no UTM zone covers the grid')
    dst_crs = CRS.from_epsg(zones[0].code)
    src_t = Affine(bathy.dx, 0, bathy.x0 - bathy.dx / 2, 0, bathy.dy, bathy.y0 - bathy.dy / 2)
    rows, cols = bathy.shape
    dst_t, w, h = rasterio.warp.calculate_default_transform(crs, dst_crs, cols, rows, xmin, ymin, xmax, ymax)
    out = np.full((h, w), np.nan)
    rasterio.warp.reproject(
        bathy.depth,
        out,
        src_transform=src_t,
        src_crs=crs,
        dst_transform=dst_t,
        dst_crs=dst_crs,
        src_nodata=np.nan,
        dst_nodata=np.nan,
        resampling=rasterio.warp.Resampling.bilinear,
    )
    return Bathymetry(out, dst_t.c + dst_t.a / 2, dst_t.f + dst_t.e / 2, dst_t.a, dst_t.e, dst_crs.to_wkt(), bathy.name)


def write_depth_geotiff(
    path: str | Path,
    values: NDArray[np.float64],
    crs: str,
    top_left: tuple[float, float],
    step: float,
    nodata: float = float('nan'),
) -> None:
    """Write a north-up float32 GeoTIFF of ``values`` whose top-left cell corner is ``top_left``."""
    import rasterio
    from rasterio.transform import from_origin

    with rasterio.open(
        path,
        'w',
        driver='GTiff',
        width=values.shape[1],
        height=values.shape[0],
        count=1,
        dtype='float32',
        crs=crs,
        transform=from_origin(*top_left, step, step),
        nodata=nodata,
        compress='deflate',
    ) as ds:
        ds.write(np.asarray(values, dtype=np.float32), 1)
        ds.update_tags(1, units='m')


def boundary_mask(bathy: Bathymetry, path: str | Path) -> NDArray[np.bool_]:
    """Cells whose centres lie inside the GeoJSON polygons of ``path``.

    Coordinates are WGS 84 lon/lat (RFC 7946) for georeferenced grids, grid units otherwise.
    """
    from matplotlib.path import Path as MplPath

    try:
        doc = json.loads(Path(path).read_text())
    except (OSError, ValueError) as exc:
        raise LakecoverError(f'cannot read boundary {path}: {exc}') from exc
    polygons = list(_polygons(doc))
    if not polygons:
        raise LakecoverError(f'boundary {path} holds no Polygon or MultiPolygon')
    to_grid = None if bathy.crs is None else _from_wgs84(bathy.crs)
    gx, gy = np.meshgrid(bathy.xs(), bathy.ys())
    centres = np.column_stack([gx.ravel(), gy.ravel()])
    inside = np.zeros(len(centres), dtype=bool)
    for rings in polygons:
        part = None
        for k, ring in enumerate(rings):
            xy = np.asarray(ring, dtype=float)[:, :2]
            if to_grid is not None:
                xy = np.column_stack(to_grid.transform(xy[:, 0], xy[:, 1]))
            hit = MplPath(xy).contains_points(centres)
            part = hit if k == 0 else part & ~hit
        inside |= part
    if not inside.any():
        raise LakecoverError(
            f'boundary {Path(path).name} holds no cell centre of the grid (outside it, or in the wrong coordinates'
            + (': lon/lat expected)' if to_grid is not None else ': grid units expected)')
        )
    return inside.reshape(bathy.shape)


def seen_mask(bathy: Bathymetry, path: str | Path) -> NDArray[np.bool_]:
    """Cells a seen-count raster (``lakecover-progress`` seen.tif) marks as seen (count > 0).

    The raster must lie on the bathymetry's own grid (same shape, cell corners and CRS)."""
    import rasterio
    from rasterio.errors import RasterioError

    try:
        with rasterio.open(path) as ds:
            counts = ds.read(1)
            t, crs = ds.transform, ds.crs
    except (OSError, RasterioError) as exc:
        raise LakecoverError(f'cannot read seen raster {path}: {exc}') from exc
    x0, y0 = bathy.x0 - bathy.dx / 2, bathy.y0 - bathy.dy / 2
    same = (
        counts.shape == bathy.shape
        and all(
            math.isclose(a, b, abs_tol=1e-6 * abs(bathy.dx))
            for a, b in ((t.c, x0), (t.f, y0), (t.a, bathy.dx), (t.e, bathy.dy))
        )
        and (bathy.crs is None or (crs is not None and _parse_crs(crs.to_wkt()) == _parse_crs(bathy.crs)))
    )
    if not same:
        raise LakecoverError(
            f'seen raster {path} is not on the bathymetry grid ({bathy.shape[1]} x {bathy.shape[0]} cells)'
        )
    return np.asarray(counts) > 0


def _polygons(doc: dict) -> list[list[list[list[float]]]]:
    kind = doc.get('type')
    if kind == 'FeatureCollection':
        return [p for f in doc.get('features', []) for p in _polygons(f)]
    if kind == 'Feature':
        return _polygons(doc.get('geometry') or {})
    if kind == 'Polygon':
        return [doc['coordinates']]
    if kind == 'MultiPolygon':
        return list(doc['coordinates'])
    return []
