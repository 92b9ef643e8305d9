"""The installed driver as its own process on a real ROS 2 graph, behind an SLCAN adapter on a pty.

Scans flow; the adapter is pulled out (diagnostics ERROR, node alive) and put back at the same
path (scans resume); a driver started before its adapter opens it when it appears; SIGINT and
SIGTERM, idle and while frames flow, end it with exit code 0 and no traceback. With
``interface: topic`` it decodes can_msgs/Frame messages into the scan and a radar_msgs/RadarScan
(both interfaces built by scripts/build_ros_interfaces.sh); without them it runs degraded.
"""

import math
import os
import signal

import pytest
from diagnostic_msgs.msg import DiagnosticArray
from sensor_msgs.msg import LaserScan

from dragonfly_radar_driver.core.protocol import Target, cycle_frames
from dragonfly_radar_driver.simulate import SlcanAdapter
from lakecover_common import ros
from lakecover_common.graph_testing import NodeProcess, Probe, check_unplug_and_replug
from lakecover_common.ros_env import interfaces_site_packages, use_ros_interfaces
from lakecover_common.testing import Every, status_levels

use_ros_interfaces()  # can_msgs and radar_msgs, here and in the node processes
from can_msgs.msg import Frame  # noqa: E402
from radar_msgs.msg import RadarScan  # noqa: E402

ERROR = b'\x02'
CYCLE = cycle_frames([Target(0, 15.0, 0.0, 0.0, -10.0, -5.0)])  # one target 15 m away, 10° to the right


def driver_levels(diags: list) -> list[bytes]:
    return status_levels(diags, 'dragonfly_radar_driver')


@pytest.fixture
def adapter(tmp_path):
    """The SLCAN adapter's pty, unplugged at first; once plugged in and opened by the driver,
    the radar sends a cycle every 50 ms (20 Hz)."""
    ad = SlcanAdapter(tmp_path / 'slcan', plugged=False)

    def cycle() -> None:
        if ad.device.plugged and any(c.startswith('O') for c in ad.commands):
            for can_id, data in CYCLE:
                ad.send(can_id, data)

    with Every(0.05, cycle):
        yield ad
    ad.unplug()


def params(adapter: SlcanAdapter) -> dict:
    return {'interface': 'slcan', 'channel': adapter.link, 'bitrate': 500_000, 'reconnect_interval': 0.2}


def test_started_before_its_adapter_unplugged_and_replugged(adapter):
    with Probe() as probe, NodeProcess('dragonfly_radar_driver', 'driver', params=params(adapter)) as node:
        scans = probe.subscribe('radar/scan', LaserScan, ros.SENSOR_QOS)
        diags = probe.subscribe('/diagnostics', DiagnosticArray, ros.DEFAULT_QOS)
        assert probe.spin_until(lambda: ERROR in driver_levels(diags)), node.output
        adapter.plug()
        assert probe.spin_until(lambda: len(scans) >= 5), f'no scans once the adapter appeared:\n{node.output}'
        assert 'S6' in adapter.commands  # 500 kbit/s
        hit = [i for i, r in enumerate(scans[-1].ranges) if math.isfinite(r)]
        assert hit == [50] and scans[-1].ranges[50] == pytest.approx(15.0)  # -10° is reading 50 of -60…+60
        check_unplug_and_replug(probe, node, adapter, scans, diags, 'dragonfly_radar_driver')


@pytest.mark.parametrize('sig', [signal.SIGINT, signal.SIGTERM], ids=['SIGINT', 'SIGTERM'])
def test_stops_cleanly_idle_and_while_frames_flow(adapter, sig):
    with Probe() as probe:
        idle = NodeProcess('dragonfly_radar_driver', 'driver', params=params(adapter)).start()
        diags = probe.subscribe('/diagnostics', DiagnosticArray, ros.DEFAULT_QOS)
        assert probe.spin_until(lambda: driver_levels(diags)), idle.output
        idle.stop(sig)
        idle.check_clean_exit()

        adapter.plug()
        busy = NodeProcess('dragonfly_radar_driver', 'driver', params=params(adapter)).start()
        scans = probe.subscribe('radar/scan', LaserScan, ros.SENSOR_QOS)
        assert probe.spin_until(lambda: len(scans) >= 3), busy.output
        busy.stop(sig)
        busy.check_clean_exit()


def test_frames_topic_in_radarscan_out():
    frames = [Frame(id=can_id, dlc=len(data), data=list(data)) for can_id, data in CYCLE]
    with Probe() as probe, NodeProcess('dragonfly_radar_driver', 'driver', params={'interface': 'topic'}) as node:
        pub = probe.publisher('from_can_bus', Frame, ros.SENSOR_QOS)
        targets = probe.subscribe('radar/targets', RadarScan, ros.SENSOR_QOS)
        scans = probe.subscribe('radar/scan', LaserScan, ros.SENSOR_QOS)

        def cycle() -> bool:
            for f in frames:
                pub.publish(f)
            probe.spin_for(0.05)
            return bool(targets and scans)

        assert probe.spin_until(cycle), node.output
        (ret,) = targets[-1].returns
        assert ret.range == pytest.approx(15.0) and ret.azimuth == pytest.approx(math.radians(-10.0), abs=1e-6)
        assert scans[-1].ranges[50] == pytest.approx(15.0)


def test_without_the_interface_packages_it_runs_degraded(adapter):
    site = str(interfaces_site_packages())
    bare = {'PYTHONPATH': os.pathsep.join(p for p in os.environ.get('PYTHONPATH', '').split(os.pathsep) if p != site)}
    adapter.plug()
    with Probe() as probe, NodeProcess('dragonfly_radar_driver', 'driver', params=params(adapter), env=bare) as node:
        scans = probe.subscribe('radar/scan', LaserScan, ros.SENSOR_QOS)
        assert probe.spin_until(lambda: len(scans) >= 3), node.output
        assert 'radar_msgs is not installed' in node.output and 'radar/targets is not published' in node.output
    topic = NodeProcess('dragonfly_radar_driver', 'driver', params={'interface': 'topic'}, env=bare).start()
    assert topic.wait(timeout=30) == 2, topic.output
    topic.check_clean_exit(code=2)
    assert 'can_msgs' in topic.output
