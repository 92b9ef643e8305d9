"""Strict input for every format, and the hydrographic grids (BAG; S-102 through the same path)."""

import json

import numpy as np
import pytest

from lakecover_common.errors import LakecoverError
from lakecover_planner.cli import main
from lakecover_planner.core.bathymetry import boundary_mask, load_bathymetry, write_depth_geotiff

ASC_HEADER = 'ncols 3\nnrows 2\nxllcorner 100\nyllcorner 200\ncellsize 10\n'


def run(argv, capsys):
    code = main([str(a) for a in argv])
    out = capsys.readouterr()
    return code, out.out, out.err


@pytest.mark.parametrize(
    ('body', 'message'),
    [
        ('5 nan 7\n4 6\n', '5 values for ncols 3 × nrows 2 = 6'),  # the issue's grid: GDAL fills both with 0
        ('5 nan 7\n4 6 1\n', "row 1, column 2: 'nan' is not a number"),
        ('5 1 7\n4 6 2 9\n', '7 values for ncols 3 × nrows 2 = 6'),
        ('5 1 7\n4 x 2\n', "row 2, column 2: 'x' is not a number"),
        ('5 1 7\n4 inf 2\n', "'inf' is not a number"),
    ],
)
def test_malformed_ascii_grid_is_refused_before_gdal_fills_it(tmp_path, capsys, body, message):
    f = tmp_path / 'bad.asc'
    f.write_text(ASC_HEADER + body)
    with pytest.raises(LakecoverError, match=message):
        load_bathymetry(f)
    out = tmp_path / 'o'
    code, _, stderr = run([f, '--out', out, '--quiet'], capsys)
    assert code == 2 and stderr.count('\n') == 1 and message in stderr and not out.exists()


def test_ascii_grid_nodata_tokens_and_nan_nodata(tmp_path):
    f = tmp_path / 'ok.asc'
    f.write_text(ASC_HEADER + 'NODATA_value -9999\n-9999 2 3\n4 5 0\n')
    b = load_bathymetry(f)
    assert np.isnan(b.depth[0, 0]) and b.depth[0, 1] == 2.0 and np.isnan(b.depth[1, 2])
    f.write_text(ASC_HEADER + 'NODATA_value nan\nnan 2 3\n4 5 0\n')
    b = load_bathymetry(f)
    assert np.isnan(b.depth[0, 0]) and b.depth[1, 1] == 5.0


@pytest.mark.parametrize(
    ('rows', 'message'),
    [
        (['x,y,z', '0,0,5', '1,0,5', '0,1,5', '1,0,6'], r'5: sounding at \(1, 0\) repeats line 3'),
        (['x,y,z', '0,0,5', '1,0,5', 'bad,row,here', '0,1,5'], r'4: not a number'),
        (['0,0,5', '1,0,nan', '0,1,5', '1,1,5'], r'2: NaN or infinite value'),
        (['0,0,5', '1,0', '0,1,5'], r'2: need x, y, depth columns'),
    ],
)
def test_bad_soundings(tmp_path, rows, message):
    f = tmp_path / 's.csv'
    f.write_text('\n'.join(rows) + '\n')
    with pytest.raises(LakecoverError, match=message):
        load_bathymetry(f, cell_size=0.5)


def test_raster_nan_needs_nan_nodata(tmp_path):
    d = np.array([[np.nan, 2.0], [0.0, 3.0]])
    write_depth_geotiff(tmp_path / 'unset.tif', d, 'EPSG:32617', (500000.0, 3770000.0), 2.0, nodata=-9999.0)
    with pytest.raises(LakecoverError, match='NaN values but declares no NaN nodata'):
        load_bathymetry(tmp_path / 'unset.tif')
    write_depth_geotiff(tmp_path / 'nan.tif', d, 'EPSG:32617', (500000.0, 3770000.0), 2.0)
    b = load_bathymetry(tmp_path / 'nan.tif')
    assert np.isnan(b.depth[0, 0]) and b.depth[1, 1] == 3.0


def test_rotated_raster_is_refused(tmp_path):
    import rasterio
    from rasterio.transform import Affine

    with rasterio.open(
        tmp_path / 'r.tif', 'w', driver='GTiff', width=2, height=2, count=1, dtype='float32',
        crs='EPSG:32617', transform=Affine(2.0, 0.5, 500000.0, 0.5, -2.0, 3770000.0),
    ) as ds:  # fmt: skip
        ds.write(np.array([[0.0, 2.0], [3.0, 4.0]], dtype=np.float32), 1)
    with pytest.raises(LakecoverError, match='rotated'):
        load_bathymetry(tmp_path / 'r.tif')


def test_boundary_outside_the_grid(tmp_path, capsys):
    np.save(tmp_path / 'd.npy', np.concatenate([np.zeros((1, 10)), np.ones((9, 10))]))
    b = load_bathymetry(tmp_path / 'd.npy')
    far = [[100, 100], [110, 100], [110, 110], [100, 110], [100, 100]]
    (tmp_path / 'b.geojson').write_text(json.dumps({'type': 'Polygon', 'coordinates': [far]}))
    with pytest.raises(LakecoverError, match='holds no cell centre of the grid'):
        boundary_mask(b, tmp_path / 'b.geojson')
    out = tmp_path / 'o'
    code, _, stderr = run([tmp_path / 'd.npy', '--boundary', tmp_path / 'b.geojson', '--out', out], capsys)
    assert code == 2 and stderr.count('\n') == 1 and not out.exists()


def write_bag(path, elevation, sigma, nodata=1_000_000.0):
    """A BAG through GDAL's BAG driver (CreateCopy from a two-band GeoTIFF)."""
    import rasterio
    from rasterio.shutil import copy
    from rasterio.transform import from_origin

    tif = path.with_suffix('.tif')
    el = np.where(np.isnan(elevation), nodata, elevation).astype(np.float32)
    with rasterio.open(
        tif, 'w', driver='GTiff', width=el.shape[1], height=el.shape[0], count=2, dtype='float32',
        crs='EPSG:32617', transform=from_origin(481500.0, 3767600.0, 2.0, 2.0), nodata=nodata,
    ) as ds:  # fmt: skip
        ds.write(el, 1)
        ds.write(np.asarray(sigma, dtype=np.float32), 2)
    copy(tif, path, driver='BAG')
    tif.unlink()


def test_bag_elevations_water_level_and_uncertainty(tmp_path):
    elevation = np.array([[np.nan, -2.0, -4.0], [-6.0, -8.0, 1.0]])  # negative down; +1 m is a rock above the datum
    sigma = np.array([[0.0, 0.5, 0.5], [1.0, 1.0, 0.2]])
    f = tmp_path / 'survey.bag'
    write_bag(f, elevation, sigma)
    b = load_bathymetry(f)
    assert b.crs is not None and b.dx == 2.0
    assert np.isnan(b.depth[0, 0]) and b.depth[0, 1] == 2.0 and b.depth[1, 1] == 8.0 and np.isnan(b.depth[1, 2])
    raised = load_bathymetry(f, water_level=1.5)  # the surface 1.5 m above the datum
    assert raised.depth[0, 1] == 3.5 and raised.depth[1, 2] == 0.5
    shallow = load_bathymetry(f, uncertainty_k=2.0)  # depth − 2σ
    assert shallow.depth[0, 1] == 1.0 and shallow.depth[1, 0] == 4.0 and shallow.depth[1, 1] == 6.0


def test_bag_plans_end_to_end(tmp_path, capsys):
    elevation = np.full((20, 30), -6.0)
    elevation[0, :] = np.nan
    f = tmp_path / 'survey.bag'
    write_bag(f, elevation, np.full((20, 30), 0.5))
    out = tmp_path / 'o'
    code, _, _ = run([f, '--half-angle-deg', 30, '--uncertainty-k', 2, '--out', out, '--quiet', '--no-plot'], capsys)
    rep = json.loads((out / 'plan.json').read_text())['report']
    assert code == 0 and rep['coverage'] == 1.0 and rep['surveyed_area'] == 19 * 30 * 4.0
    assert rep['smallest_footprint_radius'] == pytest.approx(5.0 * np.tan(np.radians(30)))  # 6 m − 2·0.5 m


def test_ros_bags_are_not_bag_grids(tmp_path, capsys):
    folder = tmp_path / 'drive.bag'
    folder.mkdir()
    (folder / 'metadata.yaml').write_text('rosbag2_bagfile_information: {}\n')
    with pytest.raises(LakecoverError, match='is a folder'):
        load_bathymetry(folder)
    ros1 = tmp_path / 'old.bag'
    ros1.write_bytes(b'#ROSBAG V2.0\n' + bytes(64))
    with pytest.raises(LakecoverError, match='is a ROS 1 bag'):
        load_bathymetry(ros1)
    junk = tmp_path / 'junk.bag'
    junk.write_bytes(b'hello')
    with pytest.raises(LakecoverError, match='not an HDF5 file'):
        load_bathymetry(junk)
    code, _, stderr = run([folder, '--out', tmp_path / 'o'], capsys)
    assert code == 2 and stderr.count('\n') == 1


def test_uncertainty_k_needs_an_uncertainty_band(tmp_path):
    write_depth_geotiff(tmp_path / 'd.tif', np.array([[0.0, 2.0]]), 'EPSG:32617', (500000.0, 3770000.0), 2.0)
    with pytest.raises(LakecoverError, match='no uncertainty band'):
        load_bathymetry(tmp_path / 'd.tif', uncertainty_k=1.0)


def write_s102(path, depth, sigma, origin, step):
    """A minimal S-102 2.2 grid (HDF5, as the product specification lays it out): ``depth`` and
    ``sigma`` rows from south to north, ``origin`` the south-west point (UTM 17N), 1e6 for no data."""
    import h5py

    rows, cols = depth.shape
    with h5py.File(path, 'w') as f:
        f.attrs.update(
            productSpecification='INT.IHO.S-102.2.2', issueDate='2026-12-14', horizontalCRS=np.int32(32617),
            verticalCS=np.int32(6498), verticalCoordinateBase=np.int32(2), verticalDatumReference=np.int32(1),
            verticalDatum=np.int16(12),
        )  # fmt: skip
        cov = f.create_group('BathymetryCoverage').create_group('BathymetryCoverage.01')
        cov.attrs.update(
            gridOriginLongitude=float(origin[0]), gridOriginLatitude=float(origin[1]),
            gridSpacingLongitudinal=float(step), gridSpacingLatitudinal=float(step),
            numPointsLongitudinal=np.uint32(cols), numPointsLatitudinal=np.uint32(rows),
        )  # fmt: skip
        fields = ['depth', 'uncertainty']
        values = np.zeros((rows, cols), dtype=np.dtype([(k, 'f4') for k in fields]))
        values['depth'], values['uncertainty'] = depth, sigma
        cov.create_group('Group_001').create_dataset('values', data=values)
        columns = ('code', 'name', 'uom.name', 'fillValue', 'datatype', 'lower', 'upper', 'closure')
        kind = np.dtype([(k, 'S16') for k in columns])
        info = f.create_group('Group_F').create_dataset('BathymetryCoverage', (len(fields),), dtype=kind)
        info[...] = np.array(
            [(k, '', '', '1000000', 'H5T_FLOAT', '', '', 'geSemiInterval') for k in fields], dtype=kind
        )


def has_s102_driver():
    import rasterio

    with rasterio.Env() as env:
        return 'S102' in env.drivers()


def test_s102_depths_water_level_and_uncertainty(tmp_path):
    import rasterio

    depth = np.array([[2.0, 4.0, 1e6], [6.0, 8.0, 10.0]])  # positive down; south row first; 1e6: no data
    sigma = np.array([[0.5, 0.5, 1e6], [1.0, 1.0, 0.2]])
    f = tmp_path / 'survey.h5'
    write_s102(f, depth, sigma, (481501.0, 3767601.0), 2.0)
    if not has_s102_driver():  # GDAL before 3.8 (the rasterio 1.3.9 wheel has 3.6): one clear line
        with pytest.raises(LakecoverError, match=rf'GDAL \({rasterio.__gdal_version__}\) has no S102 driver.*3\.8'):
            load_bathymetry(f)
        return
    b = load_bathymetry(f)
    assert b.crs is not None and b.dx == 2.0 and b.dy == -2.0
    assert (b.x0, b.y0) == (481501.0, 3767603.0)  # the north-west cell centre: north up
    assert b.depth[0].tolist() == [6.0, 8.0, 10.0] and b.depth[1, :2].tolist() == [2.0, 4.0]
    assert np.isnan(b.depth[1, 2])
    raised = load_bathymetry(f, water_level=1.5)  # the surface 1.5 m above the datum
    assert raised.depth[0].tolist() == [7.5, 9.5, 11.5]
    shallow = load_bathymetry(f, uncertainty_k=2.0)  # depth − 2σ
    assert shallow.depth[0].tolist() == pytest.approx([4.0, 6.0, 9.6]) and shallow.depth[1, 0] == 1.0
