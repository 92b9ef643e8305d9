"""The installed planner in lines mode as its own process on a real ROS 2 graph.

The latched drivable path reaches a late subscriber, the diagnostics report the sweep, and
the lines parameters (mode, turn_radius, overlap) are checked by the parameter service and
replan the path when they change.
"""

import math

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray
from nav_msgs.msg import Path

from lakecover_common import ros
from lakecover_common.graph_testing import NodeProcess, Probe
from lakecover_planner.core.bathymetry import write_depth_geotiff


@pytest.fixture(scope='module')
def pond(tmp_path_factory):
    """A 60 m × 40 m pond on a 1 m grid, 5 m deep, with a shore along its north edge."""
    depth = np.full((40, 60), 5.0)
    depth[0, :] = 0.0
    path = tmp_path_factory.mktemp('pond') / 'pond.tif'
    write_depth_geotiff(path, depth, 'EPSG:32617', (481_500.0, 3_767_800.0), 1.0)
    return str(path)


def _yaw(pose) -> float:
    q = pose.pose.orientation
    return 2.0 * math.atan2(q.z, q.w)


def test_lines_mode_publishes_the_drivable_path_and_replans_on_its_parameters(pond):
    params = {'bathymetry': pond, 'half_angle_deg': 30.0, 'mode': 'lines', 'turn_radius': 3.0}
    with NodeProcess('lakecover_planner', 'plan', params=params) as node:
        assert node.wait_for_output('published', timeout=90), node.output
        assert 'survey lines' in node.output
        with Probe() as probe:
            paths = probe.subscribe('lakecover/path', Path, ros.LATCHED_QOS)
            diags = probe.subscribe('/diagnostics', DiagnosticArray, ros.DEFAULT_QOS)
            assert probe.spin_until(lambda: paths and diags), node.output
            first = paths[-1]
            xy = np.array([[p.pose.position.x, p.pose.position.y] for p in first.poses])
            assert first.header.frame_id == 'map' and len(xy) > 100
            # every max(turn_radius / 4, cell) = 1 m of the UTM grid, within its scale factor in the ENU map frame
            assert np.hypot(*np.diff(xy, axis=0).T).max() <= 1.0 * 1.001
            status = diags[-1].status[0]
            values = {kv.key: kv.value for kv in status.values}
            assert 'survey lines, coverage 100.00 %' in status.message and values['mode'] == 'lines'
            assert float(values['turn_radius']) == 3.0

            (bad,) = probe.set_parameters('lakecover_planner', {'turn_radius': -1.0})
            assert not bad.successful and 'turn_radius' in bad.reason
            (bad,) = probe.set_parameters('lakecover_planner', {'mode': 'spiral'})
            assert not bad.successful and 'mode' in bad.reason
            (good,) = probe.set_parameters('lakecover_planner', {'overlap': 0.3})
            assert good.successful
            assert probe.spin_until(lambda: len(paths) >= 2, timeout=90), node.output

            def latest():
                return {kv.key: kv.value for kv in diags[-1].status[0].values}

            # more overlap, closer lines: over the same flat pond the swept length grows as 1 / (1 − overlap),
            # by 0.9 / 0.7 from 0.1 to 0.3 (not the line count: a pattern of shore rings may win at one overlap
            # and straight lines at the other; not always the path: at 0.1 the corners take repair runs). At
            # least that: the plan kept at 0.1 may leave more of the pond to repair runs that pass over many
            # points at once (8 lines, 358 m of line, path 615.6 m, all seen; before they did: 13 lines, 427 m
            # of line, path 621.7 m, all seen: the shorter plan is kept, its line length grows by 1.46-1.52)
            assert probe.spin_until(lambda: float(latest()['overlap']) == 0.3, timeout=30), node.output
            grown = float(latest()['line_length']) / float(values['line_length'])
            assert grown >= 0.9 / 0.7 * (1 - 0.1)
