"""The rclpy node on a real ROS 2 graph, fed by a python-can virtual bus ."""

import os

import pytest

os.environ.setdefault('ROS_PYTHON_CHECK_FIELDS', '1')  # before any message module is imported
import rclpy  # after the field check is switched on


def test_node_publishes_scan_from_a_virtual_bus():
    import can
    from rclpy.executors import SingleThreadedExecutor
    from sensor_msgs.msg import LaserScan

    from dragonfly_radar_driver.core.protocol import Target, cycle_frames
    from dragonfly_radar_driver.node import RadarNode
    from lakecover_common import ros
    from lakecover_common.testing import spin_until

    rclpy.init(args=['--ros-args', '-p', 'interface:=virtual', '-p', 'channel:=radar-node-test'])
    try:
        node = RadarNode()
        listener = rclpy.create_node('listener')
        got = []
        listener.create_subscription(LaserScan, 'radar/scan', got.append, ros.SENSOR_QOS)
        ex = SingleThreadedExecutor()
        ex.add_node(node)
        ex.add_node(listener)
        bus = can.Bus(interface='virtual', channel='radar-node-test')
        frames = cycle_frames([Target(0, 15.0, 0, 0, -10.0, -5.0)])

        def send_cycle():
            for can_id, data in frames:
                bus.send(can.Message(arbitration_id=can_id, data=data, is_extended_id=False))

        spin_until(ex, lambda: got, each=send_cycle)
        assert got and len(got[0].ranges) == 121 and got[0].ranges[50] == pytest.approx(15.0)
        bus.shutdown()
        node.destroy_node()
        listener.destroy_node()
    finally:
        rclpy.try_shutdown()
