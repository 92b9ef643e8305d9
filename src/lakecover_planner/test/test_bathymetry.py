"""Every loader, the elevation/depth conventions, and the bad inputs."""

import json

import numpy as np
import pytest

from lakecover_common.errors import LakecoverError
from lakecover_planner.core.bathymetry import boundary_mask, load_bathymetry, write_depth_geotiff


def write_tif(path, values, crs='EPSG:32617', nodata=-9999.0, origin=(500000.0, 3770000.0), step=2.0):
    write_depth_geotiff(path, values, crs, origin, step, nodata)


def test_geotiff_depths_with_nodata(tmp_path):
    v = np.array([[-9999.0, 2.0, 3.0], [0.0, 4.0, 5.5]])
    write_tif(tmp_path / 'a.tif', v)
    b = load_bathymetry(tmp_path / 'a.tif')
    assert np.isnan(b.depth[0, 0]) and np.isnan(b.depth[1, 0])  # nodata and land (depth 0)
    assert b.depth[1, 2] == 5.5
    assert (b.x0, b.y0, b.dx, b.dy) == (500001.0, 3769999.0, 2.0, -2.0)
    assert 'UTM zone 17N' in b.crs


def test_geotiff_elevation_with_water_level(tmp_path):
    v = np.array([[150.0, 148.0], [140.0, 151.0]])  # lake surface at 149 m
    write_tif(tmp_path / 'e.tif', v)
    b = load_bathymetry(tmp_path / 'e.tif', elevation=True, water_level=149.0)
    assert np.isnan(b.depth[0, 0]) and b.depth[0, 1] == 1.0 and b.depth[1, 0] == 9.0 and np.isnan(b.depth[1, 1])


def test_geographic_grid_is_warped_to_utm(tmp_path):
    v = np.full((20, 20), 5.0)
    v[0, 0] = 0.0
    write_tif(tmp_path / 'g.tif', v, crs='EPSG:4326', origin=(-81.21, 34.06), step=0.0005)
    b = load_bathymetry(tmp_path / 'g.tif')
    assert 'UTM zone 17N' in b.crs
    # 0.0005° is 46 m of longitude and 55 m of latitude at 34° N; the warp keeps square cells between.
    assert 45.0 < abs(b.dx) < 56.0 and abs(b.dy) == pytest.approx(abs(b.dx))
    assert np.nanmax(b.depth) == pytest.approx(5.0)


def test_esri_ascii_hand_written(tmp_path):
    f = tmp_path / 'lake.asc'
    f.write_text('ncols 3\nnrows 2\nxllcorner 100\nyllcorner 200\ncellsize 10\nNODATA_value -1\n-1 2 3\n4 5 6\n')
    b = load_bathymetry(f)
    assert np.isnan(b.depth[0, 0]) and b.depth[1, 2] == 6.0
    assert (b.x0, b.y0, b.dx, b.dy) == (105.0, 215.0, 10.0, -10.0)


def test_csv_soundings_reproduce_a_plane(tmp_path):
    xs, ys = np.meshgrid(np.arange(0, 50, 5.0), np.arange(0, 40, 5.0))
    z = 2.0 + 0.1 * xs + 0.05 * ys  # linear: interpolation must reproduce it exactly
    lines = ['x,y,depth'] + [f'{x},{y},{d}' for x, y, d in zip(xs.ravel(), ys.ravel(), z.ravel(), strict=False)]
    lines[5] = lines[5].replace(',', ' ')  # mixed delimiters are fine
    (tmp_path / 's.csv').write_text('\n'.join(lines) + '\n')
    b = load_bathymetry(tmp_path / 's.csv', cell_size=2.5, all_water=True)
    gx, gy = np.meshgrid(b.xs(), b.ys())
    ok = np.isfinite(b.depth)
    assert ok.sum() > 0.9 * ok.size
    assert np.allclose(b.depth[ok], (2.0 + 0.1 * gx + 0.05 * gy)[ok])


def test_npy_and_npz(tmp_path):
    d = np.array([[0.0, 1.0], [2.0, 3.0]])
    np.save(tmp_path / 'd.npy', d)
    b = load_bathymetry(tmp_path / 'd.npy', cell_size=4.0)
    assert np.isnan(b.depth[0, 0]) and b.depth[1, 1] == 3.0 and b.dx == 4.0 and b.y0 == 6.0
    np.savez(tmp_path / 'e.npz', elevation=-d, x0=10.0, y0=20.0, dx=1.0, dy=-1.0, crs='EPSG:32617')
    e = load_bathymetry(tmp_path / 'e.npz')
    assert e.depth[1, 1] == 3.0 and e.x0 == 10.0 and e.crs is not None


@pytest.mark.parametrize(
    'name, content, message',
    [
        ('x.png', b'', 'unknown bathymetry format'),
        ('bad.tif', b'not a tiff', 'cannot read raster'),
        ('bad.npy', b'garbage', 'cannot read array'),
    ],
)
def test_unreadable_files(tmp_path, name, content, message):
    (tmp_path / name).write_bytes(content)
    with pytest.raises(LakecoverError, match=message):
        load_bathymetry(tmp_path / name)


def test_missing_file(tmp_path):
    with pytest.raises(LakecoverError, match='does not exist'):
        load_bathymetry(tmp_path / 'nope.tif')


def test_no_water(tmp_path):
    np.save(tmp_path / 'dry.npy', -np.ones((3, 3)))
    with pytest.raises(LakecoverError, match='no water cells'):
        load_bathymetry(tmp_path / 'dry.npy')
    np.save(tmp_path / 'high.npy', np.full((3, 3), 150.0))
    with pytest.raises(LakecoverError, match='no water cells'):
        load_bathymetry(tmp_path / 'high.npy', elevation=True)


def test_nan_without_nodata(tmp_path):
    np.save(tmp_path / 'n.npy', np.array([[1.0, np.nan], [0.0, 2.0]]))
    with pytest.raises(LakecoverError, match='NaN'):
        load_bathymetry(tmp_path / 'n.npy')


def test_all_positive_elevation_read_as_depths(tmp_path):
    np.save(tmp_path / 'dem.npy', np.full((4, 4), 150.0))
    with pytest.raises(LakecoverError, match='elevation grid read as depths'):
        load_bathymetry(tmp_path / 'dem.npy')
    assert load_bathymetry(tmp_path / 'dem.npy', all_water=True).water.all()


def test_bad_crs(tmp_path):
    np.save(tmp_path / 'd.npy', np.array([[0.0, 1.0]]))
    with pytest.raises(LakecoverError, match='unknown CRS'):
        load_bathymetry(tmp_path / 'd.npy', crs='EPSG:0')


def test_boundary_in_grid_units_with_a_hole(tmp_path):
    np.save(tmp_path / 'd.npy', np.concatenate([np.zeros((1, 10)), np.ones((9, 10))]))
    b = load_bathymetry(tmp_path / 'd.npy')
    square = [[1, 1], [9, 1], [9, 9], [1, 9], [1, 1]]
    hole = [[4, 4], [6, 4], [6, 6], [4, 6], [4, 4]]
    (tmp_path / 'b.geojson').write_text(
        json.dumps({'type': 'Feature', 'geometry': {'type': 'Polygon', 'coordinates': [square, hole]}})
    )
    m = boundary_mask(b, tmp_path / 'b.geojson')
    assert m.sum() == 64 - 4  # 8×8 cell centres inside, 2×2 in the hole


def test_bundled_sample_lake_is_the_generator_output():
    from lakecover_planner.core.samples import SAMPLE_LAKE_ORIGIN, load_sample, synthetic_lake

    depth, _, _, step = synthetic_lake()
    b = load_sample('lake')
    assert b.shape == depth.shape and b.dx == step
    assert np.array_equal(np.isnan(b.depth), np.isnan(depth))
    assert np.allclose(b.depth[np.isfinite(depth)], depth[np.isfinite(depth)].astype(np.float32))
    assert b.x0 - step / 2 == SAMPLE_LAKE_ORIGIN[0]
    assert b.water.sum() > 20000 and np.nanmax(b.depth) > 20.0
