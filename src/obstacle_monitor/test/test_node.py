"""The rclpy node on a real ROS 2 graph: a latched path in, the same path out (ROS 2 only)."""

import os

import pytest

os.environ.setdefault('ROS_PYTHON_CHECK_FIELDS', '1')  # before any message module is imported
rclpy = pytest.importorskip('rclpy', reason='ROS 2 (rclpy) is not installed')


def test_node_republishes_the_path_in_open_water():
    from nav_msgs.msg import Path
    from rclpy.executors import SingleThreadedExecutor

    from lakecover_common import ros
    from lakecover_common.backend import RclpyBackend
    from lakecover_common.messages import Pose2D, path_msg, path_poses
    from lakecover_common.testing import spin_until
    from obstacle_monitor.node import MonitorNode

    rclpy.init()
    try:
        node = MonitorNode()
        peer = rclpy.create_node('peer')
        poses = [Pose2D(10.0 * i, 0.0, 0.0) for i in range(5)]
        pub = peer.create_publisher(Path, 'lakecover/path', ros.LATCHED_QOS)
        pub.publish(path_msg(RclpyBackend(), 0, 'map', poses))
        got = []
        peer.create_subscription(Path, 'lakecover/path_safe', got.append, ros.LATCHED_QOS)
        ex = SingleThreadedExecutor()
        ex.add_node(node)
        ex.add_node(peer)
        spin_until(ex, lambda: got)
        assert got and path_poses(got[0]) == poses
        node.destroy_node()
        peer.destroy_node()
    finally:
        rclpy.try_shutdown()
