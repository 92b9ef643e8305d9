"""The offline command end to end: outputs, formats, bag contents, and bad input."""

import itertools
import json
import math

import numpy as np
import pytest
from pyproj import Transformer

from lakecover_common.bag import read_bag
from lakecover_common.gridmap import water_grid
from lakecover_common.messages import path_poses, stamp_ns
from lakecover_planner.cli import main
from lakecover_planner.core.bathymetry import load_bathymetry, write_depth_geotiff
from lakecover_planner.core.passage import leg_is_clear
from lakecover_planner.core.survey import make_survey


@pytest.fixture
def pond(tmp_path):
    """A 120 m × 80 m georeferenced pond, 4 m deep with a 1 m shelf, 2 m cells."""
    d = np.full((40, 60), 4.0)
    d[:, :3] = 1.0
    d[0, :] = 0.0
    path = tmp_path / 'pond.tif'
    write_depth_geotiff(path, d, 'EPSG:32617', (481500.0, 3767680.0), 2.0, nodata=-1.0)
    return path


def run(argv, capsys):
    code = main([str(a) for a in argv])
    out = capsys.readouterr()
    return code, out.out, out.err


def test_plan_writes_every_output(tmp_path, pond, capsys):
    out = tmp_path / 'plan'
    code, stdout, _ = run(
        [pond, '--half-angle-deg', 30, '--start', 481510, 3767610, '--closed', '--out', out, '--quiet'], capsys
    )
    assert code == 0 and 'coverage 100.00 %' in stdout
    doc = json.loads((out / 'plan.json').read_text())
    rep = doc['report']
    assert rep['coverage'] == 1.0 and rep['stations'] == len(doc['stations']) == len(doc['stations_lonlat'])
    assert doc['datum']['latitude'] == pytest.approx(34.05, abs=0.01) and doc['datum']['longitude'] < -81.1
    assert rep['survey_time_s'] == pytest.approx(rep['tour_length'] / 1.5 + 10.0 * rep['stations'])

    gj = json.loads((out / 'plan.geojson').read_text())
    kinds = [f['properties']['kind'] for f in gj['features']]
    assert kinds.count('station') == rep['stations'] == kinds.count('footprint') and kinds.count('tour') == 1
    ring = next(f for f in gj['features'] if f['properties']['kind'] == 'footprint')['geometry']['coordinates'][0]
    assert ring[0] == ring[-1] and -82 < ring[0][0] < -81 and 34 < ring[0][1] < 34.1

    route = doc['route']
    assert route[0] == route[-1] == doc['start']  # closed
    survey = make_survey(load_bathymetry(pond), half_angle_deg=30.0)
    for a, b in itertools.pairwise(np.asarray(route)):
        assert leg_is_clear(survey, survey.navigable, a, b)  # never over the land along the north edge
    lines = (out / 'mission.waypoints').read_text().splitlines()
    assert lines[0] == 'QGC WPL 110' and len(lines) == len(route) + 1  # header, home, the rest of the route
    holds = [float(line.split('\t')[4]) for line in lines[2:]]
    assert holds.count(10.0) == rep['stations'] and holds.count(0.0) == len(route) - 1 - rep['stations']
    fields = lines[2].split('\t')
    assert len(fields) == 12 and fields[3] == '16' and float(fields[4]) == 10.0
    assert [float(fields[8]), float(fields[9])] == pytest.approx(doc['stations_lonlat'][0][::-1], abs=1e-7)

    msgs = {m.topic: m for m in read_bag(out / 'plan_bag')}
    path = msgs['/lakecover/path'].msg
    poses = path_poses(path)
    assert path.header.frame_id == 'map' and len(poses) == len(route)  # start … start
    assert (poses[0].x, poses[0].y) == pytest.approx((poses[-1].x, poses[-1].y))
    for a, b in itertools.pairwise(poses):
        if math.hypot(b.x - a.x, b.y - a.y) > 1e-6:
            assert math.isclose(a.yaw, math.atan2(b.y - a.y, b.x - a.x), abs_tol=1e-9)
    water = water_grid(msgs['/lakecover/navigable'].msg)
    # 39 of the 40 rows of 60 cells are water; resampled onto the ENU grid within a few %
    assert water.resolution == 2.0 and water.water.sum() == pytest.approx(39 * 60, rel=0.03)
    east, north = poses[0].x, poses[0].y
    assert water.over_water(np.array([east]), np.array([north]))[0]  # the start
    assert not water.over_water(np.array([east]), np.array([north + 71.0]))[0]  # the land row, 35 rows north
    datum = msgs['/lakecover/datum'].msg
    assert datum.latitude == doc['datum']['latitude'] and stamp_ns(datum.header.stamp) == stamp_ns(path.header.stamp)
    assert (out / 'plan.png').stat().st_size > 10_000
    assert sorted(p.name for p in tmp_path.iterdir()) == ['plan', 'pond.tif']  # no scratch left


def test_thesis_sample_is_unitless_without_mission(tmp_path, capsys):
    code, stdout, _ = run(
        ['--sample', 'thesis', '--method', 'sigma2d', '--points', 361, '--out', tmp_path / 'o', '--quiet', '--no-plot'],
        capsys,
    )
    assert code == 0
    doc = json.loads((tmp_path / 'o' / 'plan.json').read_text())
    assert doc['datum'] is None and 'stations_lonlat' not in doc and doc['report']['units'] == 'unit square'
    assert doc['report']['half_angle_deg'] == 2.3 and not (tmp_path / 'o' / 'mission.waypoints').exists()
    assert '88.' in stdout


@pytest.mark.parametrize(
    'args, message',
    [
        (['missing.tif'], 'does not exist'),
        (['--sample', 'thesis', '--half-angle-deg', '0'], 'half_angle_deg must be > 0'),
        (['--sample', 'thesis', '--half-angle-deg', '89'], 'half_angle_deg must be < 89'),
        (['--sample', 'thesis', '--draft', '5'], 'draft 5.0 m is as deep as or deeper'),
        (['--sample', 'lake', 'x.tif'], 'exactly one of'),
        (['--sample', 'thesis', '--min-depth', '10'], 'no water to survey'),
    ],
)
def test_bad_input_is_one_line_exit_2(tmp_path, capsys, args, message):
    out = tmp_path / 'o'
    code, _stdout, stderr = run([*args, '--out', out, '--quiet'], capsys)
    assert code == 2
    assert stderr.count('\n') == 1 and message in stderr and 'Traceback' not in stderr
    assert not out.exists()


def test_survey_lines_with_no_room_to_turn_are_one_line_exit_2(tmp_path, pond, capsys):
    """The pond is 80 m across (less its shore cells): a turning circle of radius 45 m fits nowhere."""
    out = tmp_path / 'o'
    args = ['--mode', 'lines', '--half-angle-deg', 60, '--min-depth', 2, '--turn-radius', 45]
    code, _stdout, stderr = run([pond, *args, '--out', out, '--quiet'], capsys)
    assert code == 2 and stderr.count('\n') == 1 and 'Traceback' not in stderr
    assert 'no turning circle of radius 45 fits on the navigable water' in stderr
    assert not out.exists()


def test_nan_grid_and_unknown_format(tmp_path, capsys):
    np.save(tmp_path / 'n.npy', np.array([[np.nan, 1.0], [0.0, 1.0]]))
    (tmp_path / 'b.xlsx').write_text('x')
    for f in ('n.npy', 'b.xlsx'):
        code, _, stderr = run([tmp_path / f, '--out', tmp_path / 'o'], capsys)
        assert code == 2 and stderr.count('\n') == 1


def test_params_file_is_the_nodes(tmp_path, pond, capsys):
    params = tmp_path / 'p.yaml'
    params.write_text(
        'lakecover_planner:\n  ros__parameters:\n'
        f'    bathymetry: {pond}\n    half_angle_deg: 40.0\n    method: uniform\n'
    )
    code, _, _ = run(['--params-file', params, '--out', tmp_path / 'o', '--quiet', '--no-plot'], capsys)
    assert code == 0
    rep = json.loads((tmp_path / 'o' / 'plan.json').read_text())['report']
    assert rep['method'] == 'uniform' and rep['half_angle_deg'] == 40.0


@pytest.fixture
def sill(tmp_path):
    """Two basins 6 m deep (29 × 25 and 29 × 13 cells of 1 m²) split by a 1 m sill two cells wide."""
    depth = np.full((30, 40), 6.0)
    depth[:, 25:27] = 1.0
    depth[0, :] = 0.0  # a shore along the north edge (row 0, y = 29.5)
    np.save(tmp_path / 'sill.npy', depth)
    return tmp_path / 'sill.npy'


SILL_CRS = ['--crs', 'EPSG:32617']  # grid metres as UTM 17N, so the plan has lon/lat and a GeoJSON


def test_a_sill_shallower_than_min_depth_but_navigable_is_crossed(tmp_path, sill, capsys):
    out = tmp_path / 'o'
    args = [sill, *SILL_CRS, '--half-angle-deg', 30, '--min-depth', 2, '--out', out, '--quiet', '--no-plot']
    code, _, _ = run(args, capsys)
    rep = json.loads((out / 'plan.json').read_text())['report']
    assert code == 0 and rep['nav_depth'] == 0.5  # the draft (0) plus the 0.5 m margin
    assert rep['surveyed_area'] == 29 * 38 and rep['coverage'] == 1.0 and rep['unreachable_surveyed_area'] == 0
    assert rep['warnings'] == []


def test_an_unreachable_basin_is_left_out_with_a_warning(tmp_path, sill, capsys):
    out = tmp_path / 'o'
    args = [sill, *SILL_CRS, '--half-angle-deg', 30, '--min-depth', 2, '--nav-depth', 2, '--out', out, '--no-plot']
    code, _, stderr = run(args, capsys)
    doc = json.loads((out / 'plan.json').read_text())
    rep = doc['report']
    assert code == 0 and 'warning: 377 m² of water to survey is not reachable' in stderr
    assert rep['surveyed_area'] == 29 * 25 and rep['unreachable_surveyed_area'] == 29 * 13 and rep['coverage'] == 1.0
    assert len(rep['warnings']) == 1
    assert max(x for x, _ in doc['route']) < 25.0  # every station and leg in the west basin
    kinds = {f['properties']['kind']: f for f in json.loads((out / 'plan.geojson').read_text())['features']}
    unreachable = kinds['unreachable']
    assert unreachable['properties']['area'] == 29 * 13
    to_grid = Transformer.from_crs('EPSG:4326', 'EPSG:32617', always_xy=True)
    xs = [to_grid.transform(lon, lat)[0] for poly in unreachable['geometry']['coordinates'] for lon, lat in poly[0]]
    assert min(xs) == pytest.approx(27.0, abs=0.02) and max(xs) == pytest.approx(40.0, abs=0.02)  # east basin, ±1e-7°
    assert kinds['navigable']['properties']['area'] == 29 * 38 and kinds['surveyed']['properties']['area'] == 29 * 25


def test_the_start_decides_the_basin(tmp_path, sill, capsys):
    out = tmp_path / 'o'
    args = [sill, '--half-angle-deg', 30, '--min-depth', 2, '--nav-depth', 2, '--start', 33.5, 15.5, '--out', out]
    code, _, _ = run([*args, '--quiet', '--no-plot'], capsys)
    rep = json.loads((out / 'plan.json').read_text())['report']
    assert code == 0 and rep['surveyed_area'] == 29 * 13 and rep['unreachable_surveyed_area'] == 29 * 25


@pytest.mark.parametrize(
    ('extra', 'message'),
    [
        (['--start', 10.5, 29.5], 'on land or off the grid'),  # row 0 is the shore
        (['--start', 80.0, 10.0], 'on land or off the grid'),
        (['--nav-depth', 7], 'nothing to survey is reachable'),
    ],
)
def test_no_reachable_water_is_a_one_line_error(tmp_path, sill, capsys, extra, message):
    out = tmp_path / 'o'
    code, _, stderr = run([sill, '--half-angle-deg', 30, '--min-depth', 2, *extra, '--out', out, '--quiet'], capsys)
    assert code == 2 and stderr.count('\n') == 1 and message in stderr
    assert not out.exists()
