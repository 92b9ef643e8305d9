"""Transports (SLCAN through a pty playing the adapter, python-can virtual bus) and bag replay."""

import json
import threading
from pathlib import Path

import pytest

from dragonfly_radar_driver.can_bus import CanReader
from dragonfly_radar_driver.cli import main
from dragonfly_radar_driver.core.protocol import CycleAssembler, Target, cycle_frames
from dragonfly_radar_driver.messages import FRAMES_TOPIC, frame_msg
from dragonfly_radar_driver.simulate import SlcanAdapter, candump_lines
from lakecover_common.backend import RosbagsBackend
from lakecover_common.bag import BagWriter, read_bag
from lakecover_common.testing import wait_for
from lakecover_common.types import typestore

BAGS = Path(__file__).resolve().parents[3] / 'bags'
LOG = BAGS / 'dragonfly_sample.log'
EXPECTED = BAGS / 'dragonfly_sample_expected'


def test_slcan_adapter_on_a_pty(tmp_path):
    adapter = SlcanAdapter(tmp_path / 'slcan')
    asm, cycles, lock = CycleAssembler(), [], threading.Lock()

    def on_frame(can_id, data, stamp):
        with lock:
            c = asm.feed(can_id, data, stamp)
            if c is not None:
                cycles.append(c)

    reader = CanReader('slcan', adapter.link, 500_000, on_frame, lambda ok, why: None, reconnect_interval=0.1)
    reader.start()
    try:
        assert wait_for(lambda: reader.connected and any(c.startswith('O') for c in adapter.commands))
        assert 'S6' in adapter.commands  # 500 kbit/s
        for can_id, data in cycle_frames([Target(4, 12.5, -1.0, 0.0, -30.0, 0.0)]):
            adapter.send(can_id, data)
        assert wait_for(lambda: cycles)
        (t,) = cycles[0].targets
        assert (t.slot, t.range, t.azimuth_deg) == (4, pytest.approx(12.5), pytest.approx(-30.0))
    finally:
        reader.stop()
        adapter.unplug()


def test_bus_lost_and_reopened():
    import can

    opened = []
    reader = CanReader(
        'virtual', 'radar-test', 500_000, lambda *a: None, lambda ok, why: opened.append(ok), reconnect_interval=0.05
    )
    reader.start()
    try:
        assert wait_for(lambda: reader.connected)
        assert isinstance(can.Bus(interface='virtual', channel='radar-test'), can.BusABC)
    finally:
        reader.stop()
    bad = CanReader(
        'socketcan',
        'no-such-can9',
        500_000,
        lambda *a: None,
        lambda ok, why: opened.append((ok, why)),
        reconnect_interval=0.05,
    )
    bad.start()
    try:
        assert wait_for(lambda: any(isinstance(o, tuple) and not o[0] for o in opened))
        assert not bad.connected  # keeps retrying instead of dying
    finally:
        bad.stop()


def serialized(path):
    ts = typestore()
    return [(m.topic, m.stamp, bytes(ts.serialize_cdr(m.msg, m.msgtype))) for m in read_bag(path)]


def test_log_is_the_simulator_output():
    assert LOG.read_text() == '\n'.join(candump_lines()) + '\n'


def test_candump_log_decodes_to_the_expected_bag(tmp_path):
    assert main([str(LOG), '--out', str(tmp_path / 'bag')]) == 0
    got = serialized(tmp_path / 'bag')
    assert got == serialized(EXPECTED) and len(got) == 2 * 199
    msgs = list(read_bag(EXPECTED, ['/radar/scan']))
    first = msgs[0].msg
    assert len(first.ranges) == 121 and first.header.frame_id == 'radar_link'
    assert first.ranges[50] == pytest.approx(15.0)  # the buoy at −10°
    assert msgs[0].stamp == 1_700_000_000_000_600_000  # the closing frame's time


def test_frames_topic_of_a_bag_and_jsonl(tmp_path, capsys):
    backend = RosbagsBackend(typestore())
    with BagWriter(tmp_path / 'frames') as bag:
        for k in range(3):
            for i, (can_id, data) in enumerate(cycle_frames([Target(0, 5.0 + k, 0, 0, 0, 0)])):
                stamp = k * 50_000_000 + i
                bag.write(FRAMES_TOPIC, frame_msg(backend, can_id, data, stamp, 'radar_link'), stamp)
    assert main([str(tmp_path / 'frames'), '--bag', '--jsonl']) == 0
    cycles = [json.loads(x) for x in capsys.readouterr().out.splitlines()]
    assert [c['targets'][0]['range'] for c in cycles] == pytest.approx([5.0, 6.0, 7.0])
    assert cycles[0]['ranges'][60] == pytest.approx(5.0) and cycles[0]['ranges'][0] is None


def test_bad_log_is_one_line_exit_2(tmp_path, capsys):
    (tmp_path / 'x.log').write_text('this is not candump\n')
    assert main([str(tmp_path / 'x.log'), '--jsonl']) == 2
    assert capsys.readouterr().err.count('\n') == 1
