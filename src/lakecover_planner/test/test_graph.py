"""The installed planner as its own process on a real ROS 2 graph, checked by a separate probe.

The latched path, datum and navigable grid reach a subscriber that starts after publication;
the parameter service rejects a bad value with the CLI's reason and accepts a good one, after
which the node replans and republishes; a change while planning abandons the stale plan;
SIGINT and SIGTERM, idle and while planning, end it with exit code 0 and no traceback.
"""

import signal

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray
from nav_msgs.msg import OccupancyGrid, Path
from pyproj import Transformer
from sensor_msgs.msg import NavSatFix

from lakecover_common import ros
from lakecover_common.graph_testing import NodeProcess, Probe
from lakecover_planner.core.bathymetry import write_depth_geotiff

UTM17N = 'EPSG:32617'
TOP_LEFT = (481_500.0, 3_767_800.0)  # m, UTM 17N (Lake Murray, SC)
SAMPLE_LAKE = {'sample': 'lake', 'min_depth': 3.0}  # a plan that takes a while (tens of seconds)


@pytest.fixture(scope='module')
def pond(tmp_path_factory):
    """A 60 m × 40 m pond on a 1 m grid, 5 m deep, with a shore along its north edge."""
    depth = np.full((40, 60), 5.0)
    depth[0, :] = 0.0
    path = tmp_path_factory.mktemp('pond') / 'pond.tif'
    write_depth_geotiff(path, depth, UTM17N, TOP_LEFT, 1.0)
    return str(path)


def test_latched_outputs_reach_a_late_subscriber_and_parameters_replan(pond):
    with NodeProcess('lakecover_planner', 'plan', params={'bathymetry': pond, 'half_angle_deg': 30.0}) as node:
        assert node.wait_for_output('published', timeout=60), node.output
        with Probe() as probe:  # starts after the plan was published
            paths = probe.subscribe('lakecover/path', Path, ros.LATCHED_QOS)
            datums = probe.subscribe('lakecover/datum', NavSatFix, ros.LATCHED_QOS)
            grids = probe.subscribe('lakecover/navigable', OccupancyGrid, ros.LATCHED_QOS)
            assert probe.spin_until(lambda: paths and datums and grids), node.output
            first = paths[-1]
            assert first.header.frame_id == 'map' and len(first.poses) > 10
            # the datum is the grid's centre, 30 m east and 20 m south of its top-left corner
            lon, lat = Transformer.from_crs(UTM17N, 'EPSG:4326', always_xy=True).transform(
                TOP_LEFT[0] + 30.0, TOP_LEFT[1] - 20.0
            )
            assert (datums[-1].longitude, datums[-1].latitude) == pytest.approx((lon, lat), abs=1e-6)
            g = grids[-1]
            assert g.info.width * g.info.height == len(g.data) and set(g.data) <= {0, 100}

            (bad,) = probe.set_parameters('lakecover_planner', {'half_angle_deg': 95.0})
            assert not bad.successful and 'half_angle_deg' in bad.reason and '95' in bad.reason
            (good,) = probe.set_parameters('lakecover_planner', {'half_angle_deg': 15.0})
            assert good.successful
            assert probe.spin_until(lambda: len(paths) >= 2, timeout=60), node.output
            # narrower cone, smaller footprints: more stations on the same pond
            assert len(paths[-1].poses) > len(first.poses)


def test_a_change_while_planning_abandons_the_stale_plan(pond):
    with Probe() as probe, NodeProcess('lakecover_planner', 'plan', params=SAMPLE_LAKE) as node:
        diags = probe.subscribe('/diagnostics', DiagnosticArray, ros.DEFAULT_QOS)
        assert node.wait_for_output('cells to survey', timeout=60), node.output
        results = probe.set_parameters('lakecover_planner', {'sample': '', 'bathymetry': pond})
        assert all(r.successful for r in results)
        assert probe.spin_until(lambda: 'published' in node.output, timeout=90), node.output
        assert 'parameters changed while planning' in node.output
        assert node.output.count('published') == 1  # the sample lake's plan never went out
        assert probe.spin_until(lambda: diags), node.output


@pytest.mark.parametrize('sig', [signal.SIGINT, signal.SIGTERM], ids=['SIGINT', 'SIGTERM'])
def test_stops_cleanly_idle_and_while_planning(pond, sig):
    idle = NodeProcess('lakecover_planner', 'plan', params={'bathymetry': pond}).start()
    assert idle.wait_for_output('published', timeout=60), idle.output
    idle.stop(sig)
    idle.check_clean_exit()
    busy = NodeProcess('lakecover_planner', 'plan', params=SAMPLE_LAKE).start()
    assert busy.wait_for_output('cells to survey', timeout=60), busy.output
    busy.stop(sig)
    busy.check_clean_exit()


def test_an_invalid_start_parameter_is_one_line_and_exit_2():
    node = NodeProcess('lakecover_planner', 'plan', params={'half_angle_deg': 95.0}).start()
    assert node.wait(timeout=30) == 2, node.output
    node.check_clean_exit(code=2)
    assert 'half_angle_deg' in node.output


def test_nav_depth_is_a_parameter_that_keeps_the_path_in_reach(tmp_path):
    depth = np.full((30, 40), 6.0)
    depth[:, 25:27] = 1.0  # a 1 m sill: the east basin (cols 27-39) is out of reach at nav depth 2
    depth[0, :] = 0.0
    grid = tmp_path / 'sill.npy'
    np.save(grid, depth)
    params = {'bathymetry': str(grid), 'half_angle_deg': 30.0, 'min_depth': 2.0, 'nav_depth': 2.0}
    with NodeProcess('lakecover_planner', 'plan', params=params) as node, Probe() as probe:
        paths = probe.subscribe('lakecover/path', Path, ros.LATCHED_QOS)
        assert probe.spin_until(lambda: paths, timeout=60), node.output
        xs = [p.pose.position.x for p in paths[-1].poses]  # no CRS: the map frame is the grid's
        assert len(xs) > 10 and max(xs) < 25.0  # every pose in the west basin
        assert 'not reachable' in node.output  # the warning about the east basin
        (bad,) = probe.set_parameters('lakecover_planner', {'nav_depth': -1.0})
        assert not bad.successful and 'nav_depth' in bad.reason
