"""The driver's serial path against a pseudo-terminal playing the module, unplugged and replugged."""

import os
import threading
import time

import pytest

from lakecover_common.testing import wait_for
from wit_gps_driver.core import protocol as p
from wit_gps_driver.core.pipeline import WitPipeline, config_from
from wit_gps_driver.serial_port import SerialReader

pytest.importorskip('serial')
if not hasattr(os, 'openpty'):
    pytest.skip('no pseudo-terminals here', allow_module_level=True)


class Device:
    """A pty whose slave is reached through a stable symlink, like /dev/serial/by-id/..."""

    def __init__(self, link):
        self.link = link
        self.plug()

    def plug(self):
        self.master, slave = os.openpty()
        self.slave_name = os.ttyname(slave)
        os.close(slave)
        os.symlink(self.slave_name, self.link)

    def unplug(self):
        os.unlink(self.link)
        os.close(self.master)

    def send(self, data):
        os.write(self.master, data)


def test_reads_survives_unplug_and_reconnects(tmp_path):
    dev = Device(str(tmp_path / 'wit'))
    pipeline = WitPipeline(config_from({})[0])
    readings, events, lock = [], [], threading.Lock()

    def on_data(data, stamp):
        with lock:
            readings.extend(pipeline.feed(data, stamp))

    reader = SerialReader(dev.link, 115200, on_data, lambda ok, why: events.append(ok), reconnect_interval=0.05)
    reader.start()
    try:
        assert wait_for(lambda: reader.connected)
        packet = p.encode_record(p.LonLat(-81.2, 34.05))
        dev.send(packet * 3)
        assert wait_for(lambda: len(readings) == 3)
        dev.unplug()
        assert wait_for(lambda: not reader.connected), 'the loss was not noticed'
        time.sleep(0.2)  # several failed reopen attempts while unplugged
        dev.plug()
        assert wait_for(lambda: reader.connected), 'no reconnect after replug'
        dev.send(packet * 2)
        assert wait_for(lambda: len(readings) == 5)
        assert events[:3] == [True, False, True] and reader.reconnects == 2
        assert all(r.longitude == pytest.approx(-81.2) for r in readings)
    finally:
        reader.stop()
        dev.unplug()
