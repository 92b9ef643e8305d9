"""Scenario bags (made with the drivers' message types) replayed through obstacle-monitor-replay."""

import itertools
import math

import pytest

from lakecover_common.bag import read_bag
from lakecover_common.messages import path_poses
from obstacle_monitor.core.reroute import path_clearance
from obstacle_monitor.replay import main
from obstacle_monitor.simulate import BUOY, SCENARIOS, STATIONS, shore_grid, write_scenario

CLEARANCE = 5.0


@pytest.fixture(scope='module')
def replayed(tmp_path_factory):
    """scenario → (output messages by topic, stderr summary) for every scenario."""
    root = tmp_path_factory.mktemp('scenarios')
    out = {}
    for name in SCENARIOS:
        src = write_scenario(name, root / name)
        assert main([str(src), '--out', str(root / f'{name}_out')]) == 0
        msgs = {}
        for m in read_bag(root / f'{name}_out'):
            msgs.setdefault(m.topic, []).append(m)
        out[name] = msgs
    return out


def safe_paths(msgs):
    return [path_poses(m.msg) for m in msgs['/lakecover/path_safe']]


def test_buoy_on_the_path(replayed):
    paths = safe_paths(replayed['buoy'])
    assert paths[0] == STATIONS and len(paths) >= 2
    final = paths[-1]
    assert path_clearance(final, *BUOY) >= CLEARANCE
    kept = [p for p in final if p in STATIONS]
    outside = [p for p in STATIONS if math.hypot(p.x - BUOY[0], p.y - BUOY[1]) > CLEARANCE + 1.5]
    assert kept == outside  # every station outside the keep-out, in order
    markers = replayed['buoy']['/obstacle_monitor/markers'][-1].msg.markers
    assert {m.ns for m in markers[1:]} == {'obstacles', 'keep_out', 'skipped_stations'}


def test_boat_crossing_the_path(replayed):
    paths = safe_paths(replayed['crossing'])
    assert any(p != STATIONS for p in paths)  # rerouted while the boat was on the line
    assert paths[-1] == STATIONS  # and back once it had gone and was forgotten


def test_clutter_never_reroutes(replayed):
    assert safe_paths(replayed['clutter']) == [STATIONS]


def test_gps_dropout_holds_and_reports(replayed):
    diags = [m.msg.status[0] for m in replayed['dropout']['/diagnostics']]
    stale = [d for d in diags if d.level == 1 and 'pose stale' in d.message]
    assert 2 <= len(stale) <= 5  # the 6 s dropout less the 2 s pose timeout, at 1 Hz
    # the path changes only while the pose is known
    buoy_paths = safe_paths(replayed['dropout'])
    assert path_clearance(buoy_paths[-1], *BUOY) >= CLEARANCE


def test_open_water_is_the_identity(replayed):
    assert safe_paths(replayed['open_water']) == [STATIONS]
    assert [m.msg.data for m in replayed['open_water']['/obstacle_monitor/stop']] == [False]


def test_detour_keeps_off_the_shore(replayed):
    # Without the planner's water grid the detour round the buoy goes north, onto the shore ...
    assert max(p.y for p in safe_paths(replayed['buoy'])[-1]) > 3.0
    # ... with it, the safe path goes south and every leg stays on water.
    final = safe_paths(replayed['shore'])[-1]
    water = shore_grid()
    assert path_clearance(final, *BUOY) >= CLEARANCE
    assert all(water.leg_is_clear((a.x, a.y), (b.x, b.y)) for a, b in itertools.pairwise(final))
    diag = replayed['shore']['/diagnostics'][-1].msg.status[0]
    assert {v.key: v.value for v in diag.values}['detours_over_land'] == '0'


def test_the_boat_and_the_radar_mount_on_tf(replayed):
    from obstacle_monitor.simulate import T0, boat_x

    (static,) = [m.msg for m in replayed['buoy']['/tf_static']]
    (mount,) = static.transforms
    assert (mount.header.frame_id, mount.child_frame_id) == ('base_link', 'radar_link')
    assert (mount.transform.translation.x, mount.transform.rotation.w) == (0.0, 1.0)  # radar at the antenna
    boat = [t for m in replayed['buoy']['/tf'] for t in m.msg.transforms]
    assert len(boat) > 700  # every scan with a pose (20 Hz for 40 s, less the first before a fix)
    for t in boat:
        assert (t.header.frame_id, t.child_frame_id) == ('map', 'base_link')
        s = (t.header.stamp.sec * 10**9 + t.header.stamp.nanosec - T0) / 1e9 - 0.05
        assert t.transform.translation.x == pytest.approx(boat_x(s), abs=0.5)  # fixes at 5 Hz, 2 m/s
        assert t.transform.translation.y == pytest.approx(0.0, abs=1e-6)
