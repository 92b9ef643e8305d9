"""Bag replay: the stored capture decodes to the stored expected bag; CLI outputs and errors."""

import json
from pathlib import Path

import pytest

from lakecover_common.backend import RosbagsBackend
from lakecover_common.bag import BagWriter, read_bag
from lakecover_common.types import typestore
from wit_gps_driver.cli import main
from wit_gps_driver.messages import RAW_TOPIC, raw_message
from wit_gps_driver.simulate import drive_capture

BAGS = Path(__file__).resolve().parents[3] / 'bags'
CAPTURE = BAGS / 'wit_gps_sample.bin'
EXPECTED = BAGS / 'wit_gps_sample_expected'
START = '1780322400'


def serialized(path):
    ts = typestore()
    return [(m.topic, m.stamp, bytes(ts.serialize_cdr(m.msg, m.msgtype))) for m in read_bag(path)]


def test_capture_is_the_simulator_output():
    assert CAPTURE.read_bytes() == drive_capture()


def test_capture_decodes_to_the_expected_bag(tmp_path):
    assert main([str(CAPTURE), '--out', str(tmp_path / 'bag'), '--start-time', START]) == 0
    got, want = serialized(tmp_path / 'bag'), serialized(EXPECTED)
    assert len(got) == len(want) > 500
    assert got == want


def test_expected_bag_content():
    msgs = list(read_bag(EXPECTED))
    topics = {m.topic for m in msgs}
    assert topics == {'/gps/fix', '/imu/data', '/gps/vel', '/imu/mag', '/gps/time_reference'}
    fixes = [m.msg for m in msgs if m.topic == '/gps/fix']
    assert fixes[0].status.status == 0 and abs(fixes[0].longitude - -81.2) < 1e-6
    assert fixes[0].altitude == pytest.approx(110.0)
    # GPS epoch i is at 0.2 i s of the drive: the 2-satellite stretch from 8 s to 11 s, and
    # nothing else, has no fix (each epoch judged on its own satellites)
    assert len(fixes) == 100
    assert [i for i, f in enumerate(fixes) if f.status.status == -1] == list(range(40, 55))
    assert all(f.position_covariance_type in (0, 1) for f in fixes)


def test_jsonl_and_raw_topic_of_a_bag(tmp_path, capsys):
    data = drive_capture(2.0, glitches=False)
    backend = RosbagsBackend(typestore())
    with BagWriter(tmp_path / 'raw') as bag:
        for i in range(0, len(data), 100):
            bag.write(RAW_TOPIC, raw_message(backend, data[i : i + 100]), 1_000_000_000 + i)
    assert main([str(tmp_path / 'raw'), '--bag', '--jsonl']) == 0
    lines = [json.loads(x) for x in capsys.readouterr().out.splitlines()]
    fixes = [x for x in lines if x['type'] == 'FixReading']
    assert len(fixes) == 10 and fixes[0]['stamp'] >= 1_000_000_000


def test_missing_capture_is_one_line_exit_2(tmp_path, capsys):
    assert main([str(tmp_path / 'nope.bin'), '--jsonl']) == 2
    err = capsys.readouterr().err
    assert err.count('\n') == 1 and 'does not exist' in err
