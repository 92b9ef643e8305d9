"""The preflight's live source: an rclpy node that listens to the boat's topics for a while."""

from __future__ import annotations

import time

import rclpy
from rclpy.executors import ExternalShutdownException

from dragonfly_radar_driver.messages import SCAN_TOPIC
from lakecover_bringup.core.preflight import Observations
from lakecover_bringup.messages import LATCHED, TOPICS, observe
from lakecover_common import ros
from lakecover_common.backend import RclpyBackend
from wit_gps_driver.messages import FIX_TOPIC, IMU_TOPIC, VEL_TOPIC

SENSOR_TOPICS = (FIX_TOPIC, IMU_TOPIC, VEL_TOPIC, SCAN_TOPIC)


def listen(duration: float, uere: float, node_name: str = 'lakecover_preflight') -> Observations:
    """Observations of ``duration`` s of the live graph, with the names of the running nodes."""
    rclpy.init()
    obs = Observations()
    try:
        node = rclpy.create_node(node_name)
        backend = RclpyBackend()

        def on_message(topic: str, msg: object) -> None:
            observe(obs, topic, msg, node.get_clock().now().nanoseconds, uere)

        for topic, msgtype in TOPICS.items():
            qos = ros.LATCHED_QOS if topic in LATCHED else ros.SENSOR_QOS if topic in SENSOR_TOPICS else ros.DEFAULT_QOS
            node.create_subscription(backend.msg_class(msgtype), topic, lambda m, t=topic: on_message(t, m), qos)
        end = time.monotonic() + duration
        while time.monotonic() < end:
            rclpy.spin_once(node, timeout_sec=0.1)
        obs.node_names = {name for name, _ns in node.get_node_names_and_namespaces()}
        node.destroy_node()
    except ExternalShutdownException:
        raise KeyboardInterrupt from None
    finally:
        rclpy.try_shutdown()
    return obs
