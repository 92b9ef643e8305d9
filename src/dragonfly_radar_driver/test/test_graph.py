"""The installed driver as its own process on a real ROS 2 graph, behind an SLCAN adapter on a pty.

Scans flow; the adapter is pulled out (diagnostics ERROR, node alive) and put back at the same
path (scans resume); a driver started before its adapter opens it when it appears; SIGINT and
SIGTERM, idle and while frames flow, end it with exit code 0 and no traceback.
"""

import math
import signal
import threading

import pytest
from diagnostic_msgs.msg import DiagnosticArray
from sensor_msgs.msg import LaserScan

from dragonfly_radar_driver.core.protocol import Target, cycle_frames
from dragonfly_radar_driver.simulate import SlcanAdapter
from lakecover_common import ros
from lakecover_common.graph_testing import NodeProcess, Probe

ERROR = b'\x02'
CYCLE = cycle_frames([Target(0, 15.0, 0.0, 0.0, -10.0, -5.0)])  # one target 15 m away, 10° to the right


class Radar(threading.Thread):
    """Sends a cycle every 50 ms (20 Hz) through the adapter while it is plugged in."""

    def __init__(self, adapter: SlcanAdapter) -> None:
        super().__init__(daemon=True)
        self.adapter, self.done = adapter, threading.Event()

    def run(self) -> None:
        while not self.done.wait(0.05):
            if self.adapter.device.plugged and any(c.startswith('O') for c in self.adapter.commands):
                for can_id, data in CYCLE:
                    self.adapter.send(can_id, data)


def driver_levels(diags: list) -> list[bytes]:
    return [s.level for a in diags for s in a.status if s.name.startswith('dragonfly_radar_driver')]


@pytest.fixture
def adapter(tmp_path):
    ad = SlcanAdapter(tmp_path / 'slcan', plugged=False)
    radar = Radar(ad)
    radar.start()
    yield ad
    radar.done.set()
    radar.join()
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
        adapter.unplug()
        diags.clear()
        assert probe.spin_until(lambda: ERROR in driver_levels(diags)), node.output
        assert node.running
        adapter.plug()
        n = len(scans)
        assert probe.spin_until(lambda: len(scans) >= n + 5), f'scans did not resume:\n{node.output}'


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
