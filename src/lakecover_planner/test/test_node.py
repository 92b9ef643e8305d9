"""The rclpy node on a real ROS 2 graph (runs under colcon test where ROS 2 is installed)."""

import os

import numpy as np
import pytest

os.environ.setdefault('ROS_PYTHON_CHECK_FIELDS', '1')  # before any message module is imported
rclpy = pytest.importorskip('rclpy', reason='ROS 2 (rclpy) is not installed')


def test_node_publishes_latched_path(tmp_path):
    from nav_msgs.msg import OccupancyGrid, Path
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.parameter import Parameter

    from lakecover_common import ros
    from lakecover_common.testing import spin_until
    from lakecover_planner.node import PlannerNode

    depth = np.full((40, 60), 5.0)
    depth[0, :] = 0.0  # a shore, so the grid is not taken for an elevation model
    grid = tmp_path / 'pond.npy'
    np.save(grid, depth)
    rclpy.init()
    try:
        node = PlannerNode()
        params = [Parameter('bathymetry', value=str(grid)), Parameter('half_angle_deg', value=30.0)]
        results = node.set_parameters(params)
        assert all(r.successful for r in results)
        rejected = node.set_parameters([Parameter('half_angle_deg', value=95.0)])
        assert not rejected[0].successful
        got, grids = [], []
        listener = rclpy.create_node('listener')
        listener.create_subscription(Path, 'lakecover/path', got.append, ros.LATCHED_QOS)
        listener.create_subscription(OccupancyGrid, 'lakecover/navigable', grids.append, ros.LATCHED_QOS)
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        executor.add_node(listener)
        spin_until(executor, lambda: got and grids, timeout=60.0)
        assert got, 'no path received'
        assert grids and grids[-1].info.width * grids[-1].info.height == len(grids[-1].data)
        assert got[-1].header.frame_id == 'map'
        assert len(got[-1].poses) > 10
        executor.shutdown()
        node.destroy_node()
        listener.destroy_node()
    finally:
        rclpy.try_shutdown()


def test_nav_depth_is_a_node_parameter(tmp_path):
    from nav_msgs.msg import Path
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.parameter import Parameter

    from lakecover_common import ros
    from lakecover_common.testing import spin_until
    from lakecover_planner.node import PlannerNode

    depth = np.full((30, 40), 6.0)
    depth[:, 25:27] = 1.0  # a 1 m sill: the east basin (cols 27-39) is out of reach at nav depth 2
    depth[0, :] = 0.0
    grid = tmp_path / 'sill.npy'
    np.save(grid, depth)
    rclpy.init()
    try:
        node = PlannerNode()
        assert np.isnan(node.get_parameter('nav_depth').value)  # default: draft + margin
        assert not node.set_parameters([Parameter('nav_depth', value=-1.0)])[0].successful
        params = [
            Parameter('bathymetry', value=str(grid)),
            Parameter('half_angle_deg', value=30.0),
            Parameter('min_depth', value=2.0),
            Parameter('nav_depth', value=2.0),
        ]
        assert all(r.successful for r in node.set_parameters(params))
        got = []
        listener = rclpy.create_node('listener')
        listener.create_subscription(Path, 'lakecover/path', got.append, ros.LATCHED_QOS)
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        executor.add_node(listener)
        spin_until(executor, lambda: got and len(got[-1].poses) > 10, timeout=60.0)
        xs = [p.pose.position.x for p in got[-1].poses]
        assert xs and max(xs) < 25.0  # every pose in the west basin
        executor.shutdown()
        node.destroy_node()
        listener.destroy_node()
    finally:
        rclpy.try_shutdown()
