"""Preflight: the good drive is GO, each faulty drive is NO-GO naming its fault, and the checks'
arithmetic on hand-made observations."""

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from lakecover_bringup.core import preflight as pf
from lakecover_bringup.preflight import observe_bag, settings
from lakecover_bringup.simulate import FAULTS, HDOP, write_drive
from lakecover_common.geodesy import Datum, EnuFrame
from lakecover_common.gridmap import WaterGrid
from lakecover_common.messages import Pose2D

ROOT = Path(__file__).resolve().parents[3]
S = 1_000_000_000
# what each fault breaks, and the words the output must use for it
EXPECTED = {
    'no_fix': ({'nodes', 'gps', 'path', 'reachable'}, 'no GPS fix'),
    'no_radar': ({'nodes', 'radar'}, 'no radar cycles'),
    'path_far': ({'path', 'reachable'}, 'path datum 5.5 km from the boat'),
    'heading_flipped': ({'heading'}, 'IMU heading 180 deg off the GPS course'),
    'disk_full': ({'disk'}, 'disk nearly full'),
}


@pytest.fixture(scope='module')
def drives(tmp_path_factory):
    root = tmp_path_factory.mktemp('drives')
    return {name: write_drive(root / str(name), name) for name in (None, *FAULTS)}


def preflight_cli(*args):
    return subprocess.run(
        [sys.executable, '-m', 'lakecover_bringup.preflight', *args], capture_output=True, text=True, timeout=120
    )


def test_the_good_drive_is_go_with_every_check_passed(drives):
    checks = pf.run_checks(observe_bag(drives[None], 5.0), pf.options({}))
    assert [(c.name, c.status) for c in checks] == [
        (n, pf.PASS) for n in ('nodes', 'gps', 'radar', 'path', 'reachable', 'heading', 'disk')
    ]
    assert pf.verdict(checks) == 'GO'
    gps = checks[1].detail
    assert gps == f'fix, 9 satellites, HDOP {HDOP}'  # HDOP recovered from the (HDOP·UERE)² covariance


@pytest.mark.parametrize('fault', FAULTS)
def test_each_faulty_drive_is_no_go_and_names_its_fault(drives, fault):
    failing, words = EXPECTED[fault]
    checks = pf.run_checks(observe_bag(drives[fault], 5.0), pf.options({}))
    assert {c.name for c in checks if c.status == pf.FAIL} == failing
    assert pf.verdict(checks) == 'NO-GO'
    assert any(words in c.detail for c in checks if c.status == pf.FAIL), pf.report(checks)


def test_cli_exit_codes_and_report(drives):
    good = preflight_cli('--bag', str(drives[None]), '--params-file', str(ROOT / 'config/jetyak.yaml'))
    assert good.returncode == 0, good.stderr
    lines = good.stdout.splitlines()
    assert lines[-1] == 'GO' and len(lines) == 8 and all(line.startswith('PASS') for line in lines[:-1])
    bad = preflight_cli('--bag', str(drives['heading_flipped']))
    assert bad.returncode == 1
    assert bad.stdout.splitlines()[-1] == 'NO-GO'
    assert 'FAIL  heading    IMU heading 180 deg off the GPS course (limit 30)' in bad.stdout


def test_cli_bad_input_is_one_line_and_exit_2(tmp_path):
    missing = preflight_cli('--bag', str(tmp_path / 'nothing'))
    assert missing.returncode == 2
    (line,) = missing.stderr.splitlines()  # prog name: error: why
    assert line.split(': error: ')[1] == f'{tmp_path / "nothing"} is not a rosbag2 bag (no metadata.yaml)'
    bad = tmp_path / 'bad.yaml'
    bad.write_text('lakecover_preflight:\n  ros__parameters:\n    max_hdop: -1.0\n')
    out = preflight_cli('--bag', str(tmp_path), '--params-file', str(bad))
    assert out.returncode == 2 and 'max_hdop must be > 0.0' in out.stderr and 'Traceback' not in out.stderr


def test_settings_come_from_the_boat_config():
    opts, uere = settings(ROOT / 'config/jetyak.yaml')
    assert uere == 5.0  # the GPS driver's default, jetyak.yaml does not change it
    assert opts['min_satellites'] >= 4 and opts['max_hdop'] > 0


# hand-made observations around one boat position
DATUM = Datum(34.05, -81.2)


def observed(**kw) -> pf.Observations:
    obs = pf.Observations(**kw)
    obs.seen(0)
    obs.seen(10 * S)
    return obs


def test_gps_limits():
    o = pf.options({'min_satellites': 6, 'max_hdop': 2.0})
    obs = observed(diagnostics={'g': pf.Diagnostic('wit_gps_driver: /dev/x', 0, 'fix', {'satellites': '5'}, 10 * S)})
    obs.on_fix(pf.Fix(10 * S, 34.05, -81.2, 0, 2.5))
    assert pf.check_gps(obs, o).detail == '5 satellites (need 6); HDOP 2.5 (limit 2.0)'
    obs.on_fix(pf.Fix(7 * S, 34.05, -81.2, 0, None))
    assert (
        pf.check_gps(obs, o).detail
        == 'latest fix 3.0 s old; 5 satellites (need 6); HDOP unknown (fix without covariance)'
    )


def test_radar_rate_is_counted_over_the_scans():
    o = pf.options({'min_radar_rate': 15.0})
    obs = observed(scans=[round(k * 0.1 * S) for k in range(101)])  # 10 Hz for 10 s
    assert pf.check_radar(obs, o) == pf.Check('radar', pf.FAIL, 'radar cycles at 10.0 Hz (need 15 Hz)')
    obs.scans = [round(k * 0.05 * S) for k in range(161)]  # 20 Hz, but stops at 8 s of 10
    assert pf.check_radar(obs, o) == pf.Check('radar', pf.FAIL, 'no radar cycle for the last 2.0 s')


def two_basins() -> WaterGrid:
    """10 × 10 cells of 1 m from (0, 0), a land column at x ∈ [5, 6) splitting west from east."""
    water = np.ones((10, 10), dtype=bool)
    water[:, 5] = False
    return WaterGrid(0.0, 0.0, 1.0, water)


def at(x: float, y: float) -> pf.Fix:
    lon, lat, _ = EnuFrame(DATUM).to_geodetic(x, y, 0.0)
    return pf.Fix(10 * S, float(lat), float(lon), 0, 1.0)


@pytest.mark.parametrize(
    'boat, start, status, detail',
    [
        ((1.5, 1.5), (3.5, 8.5), pf.PASS, 'start 7 m away, reachable over navigable water'),
        ((1.5, 1.5), (8.5, 1.5), pf.FAIL, 'start 7 m away is not reachable over navigable water'),
        (
            (5.9, 1.5),
            (8.5, 1.5),
            pf.PASS,
            'start 3 m away, reachable over navigable water',
        ),  # on land
        ((-20.0, 1.5), (3.5, 1.5), pf.FAIL, 'boat not within 10 m of navigable water'),
        ((1.5, 1.5), (5.5, 1.5), pf.FAIL, 'the path starts off navigable water'),
    ],
)
def test_reachable_over_navigable_water(boat, start, status, detail):
    obs = observed(datum=DATUM, water=two_basins(), path=[Pose2D(*start, 0.0)])
    obs.on_fix(at(*boat))
    assert pf.check_reachable(obs, pf.options({})) == pf.Check('reachable', status, detail)


def test_the_boat_on_land_snaps_to_the_nearest_water_cell():
    # from x = 5.9 on the land column the nearest water centre is (6.5, 1.5), 0.6 m east
    cell, dist = pf._nearest_water(two_basins(), 5.9, 1.5, 10.0)
    assert cell == (1, 6) and dist == pytest.approx(0.6)
    assert pf._nearest_water(two_basins(), 5.9, 1.5, 0.5) is None


def test_heading_is_compared_only_while_moving():
    o = pf.options({'min_speed': 0.5, 'heading_tolerance_deg': 30.0, 'min_heading_samples': 3})
    north = math.pi / 2
    obs = observed(imu=[(k * S, north + math.radians(20.0)) for k in range(10)])
    obs.velocities = [(k * S, 0.0, 0.2) for k in range(10)]  # drifting north at 0.2 m/s
    assert pf.check_heading(obs, o).status == pf.SKIP
    obs.velocities = [(k * S + 100_000_000, 0.0, 1.5) for k in range(10)]  # 0.1 s after each IMU yaw
    assert pf.check_heading(obs, o) == pf.Check(
        'heading', pf.PASS, 'IMU heading within 20 deg of the GPS course (10 samples)'
    )
    obs.imu = [(k * S, -north) for k in range(10)]  # the yaw sign flipped: south while going north
    assert pf.check_heading(obs, o).detail == 'IMU heading 180 deg off the GPS course (limit 30)'


def test_disk_needs_the_survey_volume_above_the_floor():
    # 0.05 MB/s × 3600 s × margin 1.5 = 270 MB needed
    def obs_with(free_mb: float) -> pf.Observations:
        values = {'free_mb': str(free_mb), 'min_free_mb': '2000.0', 'rate_mb_per_s': '0.05'}
        return observed(
            diagnostics={
                'r': pf.Diagnostic('lakecover_recorder: drive bags', 0, 'recording', values, 10 * S),
                'p': pf.Diagnostic('lakecover_planner: coverage plan', 0, 'plan', {'survey_time_s': '3600'}, 10 * S),
            }
        )

    o = pf.options({'disk_margin': 1.5})
    assert pf.check_disk(obs_with(2269.0), o).status == pf.FAIL
    assert pf.check_disk(obs_with(2271.0), o) == pf.Check('disk', pf.PASS, '0.3 GB for 1.0 h at 0.05 MB/s, 0.3 GB free')


def test_a_silent_or_missing_node_is_named():
    names = [
        'lakecover_planner',
        'wit_gps_driver',
        'dragonfly_radar_driver',
        'obstacle_monitor',
        'lakecover_progress',
        'lakecover_recorder',
    ]
    diags = {n: pf.Diagnostic(n + ': x', 0, 'ok', {}, 10 * S) for n in names}
    diags['obstacle_monitor: x'] = pf.Diagnostic('obstacle_monitor: x', 0, 'ok', {}, 2 * S)
    diags['lakecover_progress: x'] = pf.Diagnostic('lakecover_progress: x', 1, '0.0 % seen, 2 skipped', {}, 10 * S)
    del diags['lakecover_recorder']
    obs = observed(diagnostics=diags, node_names=set(names) - {'dragonfly_radar_driver'})
    assert pf.check_nodes(obs, pf.options({})).detail == (
        'dragonfly_radar_driver not running; obstacle_monitor: x: silent for 8 s; '
        'lakecover_progress: x WARN: 0.0 % seen, 2 skipped; lakecover_recorder: no diagnostics'
    )
