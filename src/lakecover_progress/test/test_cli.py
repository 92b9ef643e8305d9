"""lakecover-progress over the committed drive bag, and its seen raster fed back to the planner."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import rasterio

from lakecover_common.params import load_ros_params, validate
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


def test_run_as_a_module_its_errors_name_the_command(tmp_path):
    run = subprocess.run(
        [sys.executable, '-m', 'lakecover_progress.cli', str(tmp_path / 'missing'), '--out', str(tmp_path / 'o')],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert run.returncode == 2
    assert run.stderr.startswith('lakecover-progress: error: ') and run.stderr.count('\n') == 1, run.stderr


def test_a_path_option_that_is_no_string_in_a_params_file_is_one_line(tmp_path, capsys):
    params = tmp_path / 'params.yaml'
    params.write_text('lakecover_progress:\n  ros__parameters:\n    bathymetry: 7\n')
    assert main([str(DRIVE), '--params-file', str(params), '--out', str(tmp_path / 'o')]) == 2
    assert capsys.readouterr().err == 'lakecover-progress: error: bathymetry must be a string, got 7\n'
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


def test_a_folder_of_other_files_is_refused_before_the_bag_is_read(tmp_path, capsys, monkeypatch):
    from lakecover_progress import cli

    def unread(*_args, **_kwargs):
        raise AssertionError('the bag was read')

    monkeypatch.setattr(cli, 'drive_messages', unread)
    (tmp_path / 'notes.txt').write_text('mine')
    assert main([str(DRIVE), '--out', str(tmp_path), *ARGS]) == 2
    err = capsys.readouterr().err
    assert err.count('\n') == 1 and 'holds files that are not a progress replay' in err
    assert [p.name for p in tmp_path.iterdir()] == ['notes.txt'] and (tmp_path / 'notes.txt').read_text() == 'mine'


def test_a_bag_or_state_file_inside_out_is_refused_before_the_replay(progress_dir, tmp_path, capsys, monkeypatch):
    """The replay replaces --out whole, so a recorded bag or the state file in it would go with it."""
    import shutil

    from lakecover_progress import cli

    out = tmp_path / 'out'
    shutil.copytree(progress_dir, out)
    shutil.copytree(DRIVE, out / 'drive_bag')
    monkeypatch.setattr(cli, 'drive_messages', lambda *_a, **_k: pytest.fail('the bag was read'))
    assert main([str(out / 'drive_bag'), '--out', str(out), *ARGS]) == 2
    err = capsys.readouterr().err
    assert err.count('\n') == 1 and 'drive_bag' in err and 'replaces the folder whole' in err
    assert sorted(p.name for p in (out / 'drive_bag').iterdir()) == sorted(p.name for p in DRIVE.iterdir())
    new = tmp_path / 'new'  # not there yet: the state file the replay would write into it is refused too
    assert main([str(DRIVE), '--out', str(new), '--state', str(new / 'state.json'), *ARGS]) == 2
    assert 'state.json' in capsys.readouterr().err and not new.exists()


def test_a_replay_replaces_an_earlier_one_whole_and_ctrl_c_leaves_it_as_it_was(progress_dir, tmp_path, monkeypatch):
    """The outputs go into a scratch folder that replaces --out whole: an earlier replay's stale
    files go, and a Ctrl-C while writing leaves the earlier replay untouched, with no scratch left."""
    import os
    import shutil
    import signal

    from lakecover_progress import export

    out = tmp_path / 'out'
    shutil.copytree(progress_dir, out)
    assert (out / 'seen.png').is_file()  # the earlier replay's plot, which a replay with --no-plot does not write
    assert main([str(DRIVE), '--out', str(out), *ARGS, '--no-plot']) == 0
    assert sorted(p.name for p in out.iterdir()) == ['holes.geojson', 'progress.json', 'seen.tif']
    before = {p.name: p.read_bytes() for p in out.iterdir()}

    def ctrl_c(*_args, **_kwargs):
        os.kill(os.getpid(), signal.SIGINT)

    monkeypatch.setattr(export, 'write_seen_raster', ctrl_c)  # Ctrl-C while the outputs are written
    # as in the command's own process: rclpy, once initialised by a graph test, takes SIGINT itself
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        assert main([str(DRIVE), '--out', str(out), *ARGS, '--no-plot']) == 130
    finally:
        signal.signal(signal.SIGINT, previous)
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before
    assert [p.name for p in tmp_path.iterdir()] == ['out']


def test_the_live_nodes_own_parameters_in_a_parameters_file_are_left_out():
    """progress.yaml (and the boat's jetyak.yaml) set the node's publish period and replan switch,
    which mean nothing offline: they used to stop the command with 'unknown parameter(s)'."""
    shipped = ROOT / 'src/lakecover_progress/config/progress.yaml'
    opts = options(build_parser().parse_args(['bag', '--out', 'o', '--params-file', str(shipped)]))
    assert {s.name for s in NODE_PARAMS}.isdisjoint(opts)
    assert validate(PARAMS, opts)['half_angle_deg'] == 30.0  # the file's own value, accepted


def test_a_drive_replayed_in_two_bags_with_a_state_file_ends_as_one_replay(tmp_path, mid_dwell):
    """The drive's decoded inputs split at a moment mid-dwell into two bags, the second starting
    with the latest plan, datum and safe path as the recorder starts each split: replayed one
    after the other with --state, the second carries on from the first and ends with the seen
    counts and report of one replay of the whole drive."""
    from lakecover_common.bag import BagWriter, read_bag
    from lakecover_progress.bagfeed import INPUTS

    decoded = ROOT / 'bags' / 'drive_sample_expected'
    msgs = list(read_bag(decoded, INPUTS))
    params = load_ros_params(DATA / 'drive.yaml', 'lakecover_progress') | {'boundary': str(DATA / 'drive_area.geojson')}
    cut = mid_dwell(params, msgs)  # dwelling at a station
    before = [m for m in msgs if m.stamp <= cut]
    latest = {m.topic: m for m in before if m.topic not in ('/gps/fix', '/imu/data')}
    halves = {'a': before, 'b': [*latest.values(), *(m for m in msgs if m.stamp > cut)]}
    for name, part in halves.items():
        with BagWriter(tmp_path / name) as bag:
            for m in part:
                bag.write(m.topic, m.msg, m.stamp, 'latched' if m.topic in latest else 'sensor')
    state = tmp_path / 'state' / 'progress_state.npz'
    common = [*ARGS, '--no-plot']
    assert main([str(decoded), '--out', str(tmp_path / 'whole'), *common]) == 0
    assert main([str(tmp_path / 'a'), '--out', str(tmp_path / 'a_out'), '--state', str(state), *common]) == 0
    assert main([str(tmp_path / 'b'), '--out', str(tmp_path / 'b_out'), '--state', str(state), *common]) == 0
    counts = {}
    for out in ('whole', 'a_out', 'b_out'):
        with rasterio.open(tmp_path / out / 'seen.tif') as ds:
            counts[out] = ds.read(1)
    assert np.array_equal(counts['b_out'], counts['whole'])
    assert counts['a_out'].sum() < counts['whole'].sum()
    whole, b = (json.loads((tmp_path / o / 'progress.json').read_text()) for o in ('whole', 'b_out'))
    assert b == whole


def test_replay_says_when_it_resumes_counts_no_fix_twice_and_starts_fresh_for_another_survey(tmp_path, capsys):
    from lakecover_common.bag import read_bag
    from lakecover_progress.bagfeed import INPUTS

    state = tmp_path / 'progress_state.npz'
    decoded = str(ROOT / 'bags' / 'drive_sample_expected')
    fixes = sum(m.topic == '/gps/fix' for m in read_bag(decoded, INPUTS))
    assert main([decoded, '--out', str(tmp_path / 'o1'), '--state', str(state), *ARGS, '--no-plot']) == 0
    assert f'no state in {state} yet: starting fresh' in capsys.readouterr().out
    assert main([decoded, '--out', str(tmp_path / 'o2'), '--state', str(state), *ARGS, '--no-plot']) == 0
    out = capsys.readouterr().out
    assert f'resumed from {state} (saved ' in out
    assert f'{fixes} fixes the state file held already were not counted again' in out  # every one of the drive
    once, twice = (json.loads((tmp_path / o / 'progress.json').read_text()) for o in ('o1', 'o2'))
    assert twice == once  # the same bag replayed again sees nothing more
    other = [*ARGS, '--half-angle-deg', '20', '--no-plot']
    assert main([decoded, '--out', str(tmp_path / 'o3'), '--state', str(state), *other]) == 0
    out = capsys.readouterr()
    aside = tmp_path / 'progress_state.other.npz'
    assert f'{state} holds the progress of other survey parameters: starting fresh, kept as {aside}' in out.out
    assert aside.exists() and state.exists() and out.err == ''
