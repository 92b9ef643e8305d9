"""The installed monitor as its own process on a real ROS 2 graph, fed from scenario bags.

In open water lakecover/path_safe is lakecover/path, every field equal; a path that arrives
after the sensors is rerouted around what they already saw, and the boat and its radar are on
/tf; a fix with NaN fields is ignored; SIGINT and SIGTERM, idle and while data flows, end it with
exit code 0 and no traceback.
"""

import math
import signal

import pytest
from diagnostic_msgs.msg import DiagnosticArray
from nav_msgs.msg import Path
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rclpy.serialization import deserialize_message
from sensor_msgs.msg import Imu, LaserScan, NavSatFix

from lakecover_common import ros
from lakecover_common.bag import read_bag
from lakecover_common.graph_testing import NodeProcess, Probe
from lakecover_common.messages import path_poses
from lakecover_common.ros_env import use_ros_interfaces
from lakecover_common.types import typestore
from obstacle_monitor.core.reroute import path_clearance
from obstacle_monitor.simulate import BUOY, STATIONS, write_scenario

use_ros_interfaces()  # tf2_msgs, which PyPI lacks (scripts/build_ros_interfaces.sh)
from tf2_msgs.msg import TFMessage  # noqa: E402

SENSOR_TOPICS = {'/radar/scan': LaserScan, '/gps/fix': NavSatFix, '/imu/data': Imu}
DEEP = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)  # nothing dropped on the test's side


def cdr(m) -> bytes:
    return bytes(typestore().serialize_cdr(m.msg, m.msgtype))


class Player:
    """Publishes a scenario bag's messages (their recorded CDR bytes) from the probe."""

    def __init__(self, probe, bag) -> None:
        self.probe = probe
        self.msgs = list(read_bag(bag))
        self.pubs = {t: probe.publisher(t, cls, DEEP) for t, cls in SENSOR_TOPICS.items()}
        self.pubs['/lakecover/path'] = probe.publisher('/lakecover/path', Path, ros.LATCHED_QOS)
        self.pubs['/lakecover/datum'] = probe.publisher('/lakecover/datum', NavSatFix, ros.LATCHED_QOS)

    def play(self, topics, until_s: float = math.inf, batch: int = 10) -> None:
        """The messages on ``topics`` up to ``until_s`` into the bag, ``batch`` at a time every 50 ms
        (about 4 × the recorded rate: the node's sensor-QoS queues keep up)."""
        t0 = self.msgs[0].stamp
        chosen = [m for m in self.msgs if m.topic in topics and m.stamp - t0 <= until_s * 1e9]
        for i, m in enumerate(chosen):
            self.pubs[m.topic].publish(cdr(m))
            if i % batch == batch - 1:
                self.probe.spin_for(0.05)


@pytest.fixture(scope='module')
def bags(tmp_path_factory):
    root = tmp_path_factory.mktemp('scenarios')
    return {name: write_scenario(name, root / name) for name in ('open_water', 'buoy')}


def test_open_water_path_safe_is_the_path_itself(bags):
    with Probe() as probe, NodeProcess('obstacle_monitor', 'monitor') as node:
        player = Player(probe, bags['open_water'])
        safe = probe.subscribe('lakecover/path_safe', Path, ros.LATCHED_QOS)
        player.play({'/lakecover/path', '/lakecover/datum'})
        assert probe.spin_until(lambda: safe), node.output
        player.play(set(SENSOR_TOPICS), until_s=10.0)
        probe.spin_for(1.0)
        plan = next(m for m in player.msgs if m.topic == '/lakecover/path')
        assert safe == [deserialize_message(cdr(plan), Path)]  # every field equal (CDR padding aside)


def test_a_path_after_the_sensors_is_rerouted_at_once(bags):
    with Probe() as probe, NodeProcess('obstacle_monitor', 'monitor', params={'clearance': 5.0}) as node:
        player = Player(probe, bags['buoy'])
        player.play({'/lakecover/datum'})
        diags = probe.subscribe('/diagnostics', DiagnosticArray, ros.DEFAULT_QOS)
        static = probe.subscribe('/tf_static', TFMessage, ros.LATCHED_QOS)
        tf = probe.subscribe('/tf', TFMessage, ros.TF_QOS)
        assert probe.spin_until(lambda: diags), node.output  # the node is up before the sensors play
        player.play(set(SENSOR_TOPICS), until_s=36.0)  # the buoy is within 80 m ahead from 30 s on
        probe.spin_for(0.5)
        safe = probe.subscribe('lakecover/path_safe', Path, ros.LATCHED_QOS)
        player.play({'/lakecover/path'})
        assert probe.spin_until(lambda: safe), node.output
        first = path_poses(safe[0])
        values = {v.key: v.value for v in diags[-1].status[0].values}
        assert first != STATIONS and path_clearance(first, *BUOY) >= 5.0, values
        # RViz can place the scan: the radar on the boat, the boat in map (on the line, heading east)
        assert [(t.header.frame_id, t.child_frame_id) for t in static[-1].transforms] == [('base_link', 'radar_link')]
        boat = tf[-1].transforms[0]
        assert (boat.header.frame_id, boat.child_frame_id) == ('map', 'base_link')
        assert -40.0 < boat.transform.translation.x < 40.0 and abs(boat.transform.translation.y) < 1e-6


def test_a_fix_with_nan_fields_is_ignored():
    with Probe() as probe, NodeProcess('obstacle_monitor', 'monitor') as node:
        pub = probe.publisher('gps/fix', NavSatFix, DEEP)
        diags = probe.subscribe('/diagnostics', DiagnosticArray, ros.DEFAULT_QOS)
        fix = NavSatFix(latitude=math.nan, longitude=math.nan, altitude=math.nan)
        for _ in range(5):
            pub.publish(fix)
            probe.spin_for(0.1)
        assert probe.spin_until(lambda: len(diags) >= 2), node.output
        assert node.running


@pytest.mark.parametrize('sig', [signal.SIGINT, signal.SIGTERM], ids=['SIGINT', 'SIGTERM'])
def test_stops_cleanly_idle_and_while_data_flows(bags, sig):
    with Probe() as probe:
        idle = NodeProcess('obstacle_monitor', 'monitor').start()
        diags = probe.subscribe('/diagnostics', DiagnosticArray, ros.DEFAULT_QOS)
        assert probe.spin_until(lambda: diags), idle.output
        idle.stop(sig)
        idle.check_clean_exit()
        busy = NodeProcess('obstacle_monitor', 'monitor').start()
        player = Player(probe, bags['buoy'])
        safe = probe.subscribe('lakecover/path_safe', Path, ros.LATCHED_QOS)
        player.play({'/lakecover/path', '/lakecover/datum'})
        assert probe.spin_until(lambda: safe), busy.output
        player.play(set(SENSOR_TOPICS), until_s=5.0)
        busy.stop(sig)  # scans still queued and arriving
        busy.check_clean_exit()
