"""The installed driver as its own process on a real ROS 2 graph, with a pty playing the module.

Fixes flow; the device vanishes (diagnostics ERROR, node alive) and comes back at the same path
(fixes resume); a driver started before its device opens it when it appears; SIGINT and SIGTERM,
idle and while data flows, end it with exit code 0 and no traceback. Fixes go best effort unless
the standard qos_overrides parameters ask for reliable.
"""

import signal

import pytest
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import NavSatFix

from lakecover_common import ros
from lakecover_common.graph_testing import NodeProcess, Probe, check_unplug_and_replug
from lakecover_common.testing import Every, PtyDevice, status_levels
from wit_gps_driver.core import protocol as p

ERROR = b'\x02'


# one module epoch in its ascending type order: position, motion, then satellites
EPOCH = b''.join(
    p.encode_record(r) for r in (p.LonLat(-81.2, 34.05), p.GpsMotion(110.0, 45.0, 2.0), p.Satellites(9, 1.8, 0.9, 1.5))
)


def driver_levels(diags: list) -> list[bytes]:
    return status_levels(diags, 'wit_gps_driver')


@pytest.fixture
def device(tmp_path):
    """The module's pty, unplugged at first, sending an epoch every 0.1 s whenever plugged in."""
    dev = PtyDevice(tmp_path / 'wit', plugged=False)
    with Every(0.1, lambda: dev.send(EPOCH)):
        yield dev
    dev.unplug()


def test_started_before_its_device_unplugged_and_replugged(device):
    params = {'port': device.link, 'reconnect_interval': 0.2}
    with Probe() as probe, NodeProcess('wit_gps_driver', 'driver', params=params) as node:
        fixes = probe.subscribe('gps/fix', NavSatFix, ros.SENSOR_QOS)
        diags = probe.subscribe('/diagnostics', DiagnosticArray, ros.DEFAULT_QOS)
        assert probe.spin_until(lambda: ERROR in driver_levels(diags)), node.output
        assert not fixes
        device.plug()
        assert probe.spin_until(lambda: len(fixes) >= 5), f'no fixes once the device appeared:\n{node.output}'
        assert fixes[-1].status.status == 0 and fixes[-1].longitude == pytest.approx(-81.2, abs=1e-3)
        check_unplug_and_replug(probe, node, device, fixes, diags, 'wit_gps_driver')
        assert node.output.count('open') >= 2  # opened twice, reported both times


@pytest.mark.parametrize('sig', [signal.SIGINT, signal.SIGTERM], ids=['SIGINT', 'SIGTERM'])
def test_stops_cleanly_idle_and_while_data_flows(device, sig):
    with Probe() as probe:
        idle = NodeProcess('wit_gps_driver', 'driver', params={'port': device.link}).start()
        diags = probe.subscribe('/diagnostics', DiagnosticArray, ros.DEFAULT_QOS)
        assert probe.spin_until(lambda: driver_levels(diags)), idle.output
        idle.stop(sig)
        idle.check_clean_exit()

        device.plug()
        busy = NodeProcess('wit_gps_driver', 'driver', params={'port': device.link, 'publish_raw': True}).start()
        fixes = probe.subscribe('gps/fix', NavSatFix, ros.SENSOR_QOS)
        assert probe.spin_until(lambda: len(fixes) >= 3), busy.output
        busy.stop(sig)
        busy.check_clean_exit()


def test_fixes_are_offered_reliable_when_the_qos_override_asks(device):
    """Best effort by default, as sensor data goes: a reliable reader (a recorder that must not
    drop a fix) matches no such writer. ``qos_overrides./gps/fix.publisher.reliability: reliable``
    makes the driver offer them reliable, and that reader gets them."""
    device.plug()
    reliable = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
    with Probe() as probe:
        with NodeProcess('wit_gps_driver', 'driver', params={'port': device.link}) as node:
            best_effort = probe.subscribe('gps/fix', NavSatFix, ros.SENSOR_QOS)
            unmatched = probe.subscribe('gps/fix', NavSatFix, reliable)
            assert probe.spin_until(lambda: len(best_effort) >= 10), node.output  # 1 s of fixes
            assert not unmatched
        params = {'port': device.link, 'qos_overrides./gps/fix.publisher.reliability': 'reliable'}
        with NodeProcess('wit_gps_driver', 'driver', params=params) as node:
            assert probe.spin_until(lambda: probe.node.get_publishers_info_by_topic('/gps/fix')), node.output
            (pub,) = probe.node.get_publishers_info_by_topic('/gps/fix')
            assert pub.qos_profile.reliability == ReliabilityPolicy.RELIABLE
            fixes = probe.subscribe('gps/fix', NavSatFix, reliable)
            assert probe.spin_until(lambda: len(fixes) >= 5), node.output
            assert fixes[-1].longitude == pytest.approx(-81.2, abs=1e-3)
            (refused,) = probe.set_parameters('wit_gps_driver', {'baud': 9600})  # still fixed once started
            assert not refused.successful and refused.reason == 'restart the driver to change its parameters'
