"""Rerouting, the obstacle map and the pose, on hand-made cases."""

import math

import numpy as np
import pytest

from lakecover_common.geodesy import Datum
from lakecover_common.gridmap import WaterGrid
from lakecover_common.messages import Pose2D
from obstacle_monitor.core.monitor import Monitor, ScanData, Update
from obstacle_monitor.core.obstacles import Obstacle, ObstacleMap, RadarMount, scan_points
from obstacle_monitor.core.pose import PoseTracker
from obstacle_monitor.core.reroute import path_clearance, reroute

S = 1_000_000_000
LINE = [Pose2D(10.0 * i, 0.0, 0.0) for i in range(11)]


def test_path_clearance_by_hand():
    assert path_clearance(LINE, 25.0, 3.0) == 3.0  # beside a leg
    assert path_clearance(LINE, -4.0, 3.0) == 5.0  # beyond the first pose: 3-4-5


def test_no_obstacles_is_the_identity():
    assert reroute(LINE, [], 5.0).poses == LINE


def test_obstacle_on_a_station():
    o = Obstacle(50.0, 0.0, 1.0)
    r = reroute(LINE, [o], 5.0)
    assert r.skipped == [5]
    assert path_clearance(r.poses, o.x, o.y) >= 6.0 - 1e-9
    stations = [p for p in r.poses if p in LINE]
    assert stations == [p for i, p in enumerate(LINE) if i != 5]  # all others, in order


def test_obstacle_between_stations_and_two_neighbours():
    obstacles = [Obstacle(45.0, 1.0, 1.0), Obstacle(60.0, -2.0, 2.0)]
    r = reroute(LINE, obstacles, 3.0)
    assert r.skipped == [6]  # (60, 0) is 2 m from the second centre: inside its 5 m keep-out
    for o in obstacles:
        assert path_clearance(r.poses, o.x, o.y) >= o.radius + 3.0 - 1e-9
    for a, b in zip(r.poses, r.poses[1:], strict=False):  # poses face along their legs
        if (a.x, a.y) != (b.x, b.y) and a not in LINE:
            assert a.yaw == pytest.approx(math.atan2(b.y - a.y, b.x - a.x))


def test_single_scans_never_confirm_and_old_cells_are_forgotten():
    m = ObstacleMap(cell=1.0, confirm_scans=3, confirm_window_s=1.0, forget_s=2.0)
    m.add_scan(0, [(10.2, 5.3)])
    m.add_scan(S // 10, [(40.0, 5.0)])
    assert m.obstacles() == []
    for k in range(3):
        m.add_scan(S + k * S // 10, [(10.4, 5.6)])
    (o,) = m.obstacles()
    assert (o.x, o.y) == pytest.approx((10.5, 5.5)) and o.radius == pytest.approx(math.sqrt(0.5))
    m.add_scan(4 * S, [])
    assert m.obstacles() == []


def test_scan_points_with_mount_offset():
    pose = Pose2D(10.0, 20.0, math.pi / 2)  # facing north
    pts = scan_points(pose, RadarMount(x=1.0, y=0.0, yaw=0.0), -0.1, 0.1, [math.inf, 5.0, 100.0], 0.2, 50.0)
    assert pts == [pytest.approx((10.0, 26.0))]  # radar 1 m ahead, return 5 m straight ahead


def test_pose_needs_a_fresh_valid_fix_and_heading():
    t = PoseTracker(pose_timeout_s=2.0)
    t.set_datum(Datum(34.05, -81.2))
    t.on_fix(0, 34.05, -81.2, True)
    assert t.pose(0) is None  # no heading yet
    t.on_velocity(0, 0.0, 2.0)  # heading north from the GPS course
    p = t.pose(0)
    assert (p.x, p.y, p.yaw) == pytest.approx((0.0, 0.0, math.pi / 2), abs=1e-6)
    t.on_imu_yaw(S, 0.1)
    assert t.pose(S).yaw == 0.1  # the IMU wins when fresh
    t.on_fix(2 * S, 0.0, 0.0, False)  # NO_FIX is ignored
    assert t.pose(2 * S) is not None and t.pose(3 * S) is None  # stale after 2 s


def test_stop_flag_only_ahead():
    m = Monitor.from_params({'stop_distance': 8.0})
    ahead, behind = Obstacle(6.0, 0.0, 0.5), Obstacle(-6.0, 0.0, 0.5)
    assert m.stop_needed(Pose2D(0, 0, 0), [ahead]) and not m.stop_needed(Pose2D(0, 0, 0), [behind])


def test_monitor_holds_the_path_without_a_pose():
    m = Monitor.from_params({})
    m.on_datum(34.05, -81.2, 0.0)
    assert m.on_path(LINE) == LINE
    up = m.on_scan(ScanData(0, -1.0, 0.01, 0.2, 100.0, [10.0] * 201))
    assert up.pose_stale and up.path_safe is None and m.stale_scans == 1


def water_except(*boxes):
    """A water grid over x ∈ [−20, 120], y ∈ [−40, 40] (1 m cells) with land boxes (x0, x1, y0, y1)."""
    water = np.ones((80, 140), dtype=bool)
    for x0, x1, y0, y1 in boxes:
        water[y0 + 40 : y1 + 40, x0 + 20 : x1 + 20] = False
    return WaterGrid(-20.0, -40.0, 1.0, water)


def test_detour_keeps_to_the_water_side():
    o = Obstacle(45.0, 0.0, 1.0)
    left = reroute(LINE, [o], 3.0)
    side = 1.0 if max(p.y for p in left.poses) > 3.0 else -1.0  # the side taken without a grid
    land = (30, 60, 2, 30) if side > 0 else (30, 60, -30, -2)  # a shore on that side
    r = reroute(LINE, [o], 3.0, water=water_except(land))
    assert r.landlocked == ()
    assert all(p.y * side <= 1e-9 for p in r.poses)  # went round the other side
    assert path_clearance(r.poses, o.x, o.y) >= 4.0 - 1e-9


def test_detour_with_land_on_both_sides_is_reported():
    o = Obstacle(45.0, 0.0, 1.0)
    r = reroute(LINE, [o], 3.0, water=water_except((30, 60, 2, 30), (30, 60, -30, -2)))
    assert r.landlocked == (4,)  # the leg from (40, 0) to (50, 0)
    monitor = Monitor.from_params({})
    for k in range(monitor.options['confirm_scans']):  # the radar sees the obstacle's centre
        monitor.map.add_scan(k * S // 20, [(45.0, 0.0)])
    monitor.on_path(LINE)
    assert monitor.result.landlocked == ()  # no water grid yet: any side will do
    assert monitor.on_water(water_except((30, 60, 2, 30), (30, 60, -30, -2))) is not None
    ok, text, values = monitor.status(Update(None, False, False, monitor.map.obstacles(), []))
    assert not ok and 'cross land' in text and values['detours_over_land'] == 1
