"""The rclpy node on a real ROS 2 graph (runs under colcon test where ROS 2 is installed)."""

import time

import numpy as np
import pytest

rclpy = pytest.importorskip('rclpy', reason='ROS 2 (rclpy) is not installed')


def test_node_publishes_latched_path(tmp_path, monkeypatch):
    from rclpy.parameter import Parameter

    from lakecover_common import ros
    from lakecover_planner.node import PlannerNode

    monkeypatch.setenv('ROS_PYTHON_CHECK_FIELDS', '1')
    depth = np.full((40, 60), 5.0)
    depth[0, :] = 0.0  # a shore, so the grid is not read as an elevation model
    grid = tmp_path / 'pond.npy'
    np.save(grid, depth)
    rclpy.init()
    try:
        node = PlannerNode()
        node.set_parameters([Parameter('bathymetry', value=str(grid)), Parameter('half_angle_deg', value=30.0)])
        got = []
        listener = rclpy.create_node('listener')
        from nav_msgs.msg import Path

        listener.create_subscription(Path, 'lakecover/path', got.append, ros.LATCHED_QOS)
        deadline = time.monotonic() + 60.0
        executor = rclpy.executors.SingleThreadedExecutor()
        executor.add_node(node)
        executor.add_node(listener)
        while not got and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.2)
        assert got, 'no path received'
        assert got[-1].header.frame_id == 'map'
        assert len(got[-1].poses) > 10
        node.destroy_node()
        listener.destroy_node()
    finally:
        rclpy.try_shutdown()
