"""The rclpy node on a real ROS 2 graph with a pty as the module."""

import os

import pytest

os.environ.setdefault('ROS_PYTHON_CHECK_FIELDS', '1')  # before any message module is imported
import rclpy  # after the field check is switched on


def test_node_publishes_fix_from_a_pty():
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.parameter import Parameter
    from sensor_msgs.msg import NavSatFix

    from lakecover_common import ros
    from lakecover_common.testing import spin_until
    from wit_gps_driver.core import protocol as p
    from wit_gps_driver.node import WitGpsNode

    master, slave = os.openpty()
    rclpy.init(args=['--ros-args', '-p', f'port:={os.ttyname(slave)}', '-p', 'reconnect_interval:=0.1'])
    try:
        node = WitGpsNode()
        listener = rclpy.create_node('listener')
        got = []
        listener.create_subscription(NavSatFix, 'gps/fix', got.append, ros.SENSOR_QOS)
        ex = SingleThreadedExecutor()
        ex.add_node(node)
        ex.add_node(listener)
        packet = p.encode_record(p.LonLat(-81.2, 34.05))
        spin_until(ex, lambda: got, each=lambda: os.write(master, packet))
        assert got and got[0].longitude == pytest.approx(-81.2)
        assert not node.set_parameters([Parameter('baud', value=9600)])[0].successful
        node.destroy_node()
        listener.destroy_node()
    finally:
        os.close(master)
        rclpy.try_shutdown()
