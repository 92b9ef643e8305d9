"""lakecover-progress over the committed drive bag, and its seen raster fed back to the planner."""

import json
from pathlib import Path

import numpy as np
import pytest
import rasterio

from lakecover_common.params import validate
from lakecover_planner.cli import main as plan_main
from lakecover_progress.cli import build_parser, main, options
from lakecover_progress.core.progress import NODE_PARAMS, PARAMS

ROOT = Path(__file__).resolve().parents[3]
DRIVE = ROOT / 'bags' / 'drive_sample'
DATA = ROOT / 'src' / 'lakecover_sim' / 'lakecover_sim' / 'data'
ARGS = ['--params-file', str(DATA / 'drive.yaml'), '--boundary', str(DATA / 'drive_area.geojson')]


@pytest.fixture(scope='module')
def progress_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp('progress') / 'out'
    assert main([str(DRIVE), '--out', str(out), *ARGS]) == 0
    return out


def test_report_of_the_drive(progress_dir):
    rep = json.loads((progress_dir / 'progress.json').read_text())
    assert rep['surveyed_cells'] == 1428  # the drive's area of the sample lake, deeper than 3 m
    assert 0.8 < rep['fraction_seen'] < 1.0  # the buoy detour left holes
    assert rep['visited'] >= 8 and rep['boat_time_s'] > rep['plan_estimate_s'] > 100
    for s in rep['skipped_waypoints']:
        assert s['reason'] in ('dropped by the obstacle monitor', 'not reached within tolerance')
    with rasterio.open(progress_dir / 'seen.tif') as ds:
        counts = ds.read(1)
    assert int((counts > 0).sum()) >= rep['seen_cells']  # seen.tif also counts cells outside the area
    holes = json.loads((progress_dir / 'holes.geojson').read_text())
    area = sum(f['properties']['area_m2'] for f in holes['features'])
    assert area == pytest.approx(rep['surveyed_cells'] - rep['seen_cells'])  # 1 m² cells
    assert (progress_dir / 'seen.png').stat().st_size > 10_000


def test_planner_plans_only_what_is_left(progress_dir, tmp_path):
    rep = json.loads((progress_dir / 'progress.json').read_text())
    out = tmp_path / 'rest'
    args = ['--sample', 'lake', '--boundary', str(DATA / 'drive_area.geojson'), '--out', str(out), '--no-plot']
    assert plan_main([*args, '--seen', str(progress_dir / 'seen.tif'), '--quiet']) == 0
    plan = json.loads((out / 'plan.json').read_text())['report']
    assert plan['surveyed_cells'] == rep['surveyed_cells'] - rep['seen_cells']
    assert plan['coverage'] == 1.0


def test_seen_raster_on_another_grid_is_one_line_exit_2(tmp_path, capsys):
    bad = tmp_path / 'bad.tif'
    with rasterio.open(bad, 'w', driver='GTiff', width=3, height=3, count=1, dtype='uint16') as ds:
        ds.write(np.ones((3, 3), dtype=np.uint16), 1)
    assert plan_main(['--sample', 'lake', '--seen', str(bad), '--out', str(tmp_path / 'o'), '--quiet']) == 2
    err = capsys.readouterr().err
    assert err.count('\n') == 1 and 'not on the bathymetry grid' in err
    assert not (tmp_path / 'o').exists()


def test_bag_without_a_datum_is_one_line_exit_2(tmp_path, capsys):
    from lakecover_common.backend import RosbagsBackend
    from lakecover_common.bag import BagWriter
    from lakecover_common.messages import navsatfix_msg
    from lakecover_common.types import typestore

    with BagWriter(tmp_path / 'b') as bag:
        bag.write(
            '/gps/fix',
            navsatfix_msg(RosbagsBackend(typestore()), 1, 'gps', latitude=34.05, longitude=-81.2, altitude=0.0),
            1,
        )
    assert main([str(tmp_path / 'b'), '--sample', 'lake', '--out', str(tmp_path / 'o')]) == 2
    assert 'no datum' in capsys.readouterr().err


def test_the_live_nodes_own_parameters_in_a_parameters_file_are_left_out():
    """progress.yaml (and the boat's jetyak.yaml) set the node's publish period and replan switch,
    which mean nothing offline: they used to stop the command with 'unknown parameter(s)'."""
    shipped = ROOT / 'src/lakecover_progress/config/progress.yaml'
    opts = options(build_parser().parse_args(['bag', '--out', 'o', '--params-file', str(shipped)]))
    assert {s.name for s in NODE_PARAMS}.isdisjoint(opts)
    assert validate(PARAMS, opts)['half_angle_deg'] == 30.0  # the file's own value, accepted
