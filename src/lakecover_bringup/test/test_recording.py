"""Drive recording: bag naming, rotation by size, the latched topics in every bag, the disk floor."""

import errno
import os
from pathlib import Path

import numpy as np
import pytest

from lakecover_bringup.core import preflight as pf
from lakecover_bringup.core import recording
from lakecover_bringup.core.recording import (
    FREE_MB,
    MB,
    MESSAGE_OVERHEAD,
    MIN_FREE_MB,
    PARAMS,
    RECORDED,
    DriveRecorder,
    bag_name,
)
from lakecover_bringup.preflight import observe_bag
from lakecover_bringup.simulate import write_drive
from lakecover_common.bag import read_bag
from lakecover_common.messages import DIAG_ERROR, DIAG_OK, DIAG_WARN
from lakecover_common.params import validate
from lakecover_common.types import typestore

T0 = 1_750_000_000 * 1_000_000_000  # 2025-06-15 15:06:40 UTC
STORE = typestore()
UINT8 = 'std_msgs/msg/UInt8MultiArray'
PATH = 'nav_msgs/msg/Path'


def raw(n: int) -> bytes:
    """CDR bytes of a gps/raw message carrying n bytes."""
    msg = STORE.types[UINT8](
        layout=STORE.types['std_msgs/msg/MultiArrayLayout'](dim=[], data_offset=0),
        data=(np.arange(n) % 256).astype(np.uint8),
    )
    return bytes(STORE.serialize_cdr(msg, UINT8))


def empty_path(frame: str) -> bytes:
    header = STORE.types['std_msgs/msg/Header'](
        stamp=STORE.types['builtin_interfaces/msg/Time'](sec=1, nanosec=0), frame_id=frame
    )
    return bytes(STORE.serialize_cdr(STORE.types[PATH](header=header, poses=[]), PATH))


class FakeDisk:
    """A free-space function: returns ``free`` bytes (the test changes it) and counts the calls."""

    def __init__(self, free: int) -> None:
        self.free = free
        self.asked = 0

    def __call__(self, _path: Path) -> int:
        self.asked += 1
        return self.free


def test_bag_names_carry_the_drive_start_in_utc_and_the_split():
    assert bag_name('drive', T0, 0) == 'drive_20250615T150640Z_000'
    assert bag_name('lake', T0 + 999_999_999, 12) == 'lake_20250615T150640Z_012'


def test_bags_rotate_by_size_and_every_message_is_kept(tmp_path):
    payload = raw(100)
    size = len(payload) + MESSAGE_OVERHEAD  # bytes one message adds to a bag
    rec = DriveRecorder(tmp_path / 'bags', max_bag_bytes=5 * size, min_free_bytes=0, free=FakeDisk(10**12))
    for k in range(12):
        assert rec.write('/gps/raw', UINT8, payload, T0 + k * 100_000_000)
    rec.close()
    # 5 + 5 + 2 messages: a bag is closed once it reaches the limit
    assert [p.name for p in rec.bags] == [f'drive_20250615T150640Z_00{i}' for i in range(3)]
    counts = [len(list(read_bag(p))) for p in rec.bags]
    assert counts == [5, 5, 2]
    stamps = [m.stamp for p in rec.bags for m in read_bag(p)]
    assert stamps == [T0 + k * 100_000_000 for k in range(12)]
    assert all(bytes(m.msg.data) == bytes(range(100)) for p in rec.bags for m in read_bag(p))
    assert rec.status().level == DIAG_OK


def test_every_bag_starts_with_the_latest_latched_messages(tmp_path):
    payload = raw(200)
    rec = DriveRecorder(tmp_path, max_bag_bytes=3 * (len(payload) + MESSAGE_OVERHEAD), min_free_bytes=0)
    rec.write('/lakecover/path', PATH, empty_path('old'), T0)
    rec.write('/lakecover/path', PATH, empty_path('map'), T0 + 1)
    for k in range(7):  # 3 per bag: the replayed path is smaller than one raw message
        rec.write('/gps/raw', UINT8, payload, T0 + 10 + k)
    rec.close()
    assert len(rec.bags) == 3
    first = [(m.topic, m.msg.header.frame_id if m.topic == '/lakecover/path' else '') for m in read_bag(rec.bags[0])]
    assert first == [('/lakecover/path', 'old'), ('/lakecover/path', 'map')] + [('/gps/raw', '')] * 3
    for later in rec.bags[1:]:
        msgs = list(read_bag(later))
        paths = [m for m in msgs if m.topic == '/lakecover/path']
        assert len(paths) == 1 and paths[0].msg.header.frame_id == 'map' and paths[0].stamp == T0 + 1
        assert msgs[0].topic == '/lakecover/path'
    assert [len(list(read_bag(b))) for b in rec.bags] == [5, 4, 2]


def test_the_disk_floor_stops_recording_with_an_error_and_closes_the_bag(tmp_path):
    disk = FakeDisk(5 * MB)
    rec = DriveRecorder(
        tmp_path, max_bag_bytes=10 * MB, min_free_bytes=2 * MB, check_interval_ns=1_000_000_000, free=disk
    )
    payload = raw(50)
    for k in range(10):  # 10 messages, 0.5 s apart: the disk is asked at 0, 1, 2, ... s
        if k == 6:
            disk.free = MB  # under the floor
        rec.write('/gps/raw', UINT8, payload, T0 + k * 500_000_000)
    assert rec.stopped is not None
    assert rec.current is None and len(rec.bags) == 1
    # written: k = 0..5 (the check at k = 6, t = 3 s, sees the disk full); k = 6..9 dropped
    assert len(list(read_bag(rec.bags[0]))) == 6
    assert (rec.messages, rec.dropped) == (6, 4)
    assert disk.asked == 4  # at t = 0, 1, 2, 3 s; never again once stopped
    st = rec.status()
    assert st.level == DIAG_ERROR
    assert st.message == f'recording stopped: 1 MB free in {tmp_path}, below the 2 MB floor'
    assert st.values[FREE_MB] == '1.0' and st.values[MIN_FREE_MB] == '2.0'
    assert not rec.write('/gps/raw', UINT8, payload, T0 + 10**10)


def test_a_disk_already_below_the_floor_records_nothing(tmp_path):
    rec = DriveRecorder(tmp_path / 'b', max_bag_bytes=MB, min_free_bytes=MB, free=FakeDisk(MB // 2))
    assert not rec.write('/gps/raw', UINT8, raw(10), T0)
    assert rec.bags == [] and list((tmp_path / 'b').iterdir()) == []
    assert rec.status().level == DIAG_ERROR


def test_a_restart_in_the_same_second_never_overwrites_a_bag(tmp_path):
    for _ in range(2):
        rec = DriveRecorder(tmp_path, max_bag_bytes=MB, min_free_bytes=0)
        rec.write('/gps/raw', UINT8, raw(10), T0)
        rec.close()
    assert sorted(p.name for p in tmp_path.iterdir()) == ['drive_20250615T150640Z_000', 'drive_20250615T150640Z_001']


def test_status_reports_rate_and_missing_topics(tmp_path):
    payload = raw(1000)
    rec = DriveRecorder(tmp_path, max_bag_bytes=100 * MB, min_free_bytes=0, free=FakeDisk(3 * MB))
    n = len(payload) + MESSAGE_OVERHEAD
    for k in range(11):  # 11 messages over 10 s
        rec.write('/gps/raw', UINT8, payload, T0 + k * 1_000_000_000)
    st = rec.status(missing=['/radar/targets'])
    assert st.level == DIAG_WARN and '/radar/targets' in st.message
    assert float(st.values['rate_mb_per_s']) == pytest.approx(11 * n / MB / 10.0, abs=1e-6)
    assert st.values[FREE_MB] == '3.0'
    rec.close()


def test_recorder_params_and_topics():
    values = validate(PARAMS, {'max_bag_mb': 0.5, 'min_free_mb': 100.0})
    rec_topics = {t.name for t in RECORDED}
    for needed in ('/gps/raw', '/radar/can_frames', '/gps/fix', '/imu/data', '/radar/scan', '/radar/targets'):
        assert needed in rec_topics
    for needed in ('/lakecover/path', '/lakecover/path_safe', '/lakecover/datum', '/lakecover/navigable'):
        assert needed in rec_topics
    assert '/diagnostics' in rec_topics
    assert all(t.msgtype in STORE.types for t in RECORDED)  # the bags can describe every type
    assert values['max_bag_mb'] == 0.5


def test_recorded_drive_splits_each_pass_preflight_alone(tmp_path):
    """A drive re-recorded through the recorder in 100 kB bags: nothing lost, each bag judged GO."""
    source = write_drive(tmp_path / 'drive')
    rec = DriveRecorder(tmp_path / 'bags', max_bag_bytes=100_000, min_free_bytes=0)
    original = list(read_bag(source))
    for m in original:
        rec.write(m.topic, m.msgtype, bytes(STORE.serialize_cdr(m.msg, m.msgtype)), m.stamp)
    rec.close()
    assert len(rec.bags) >= 3
    latched = {'/lakecover/path', '/lakecover/datum', '/lakecover/navigable'}
    recorded = [(m.topic, m.stamp) for p in rec.bags for m in read_bag(p)]
    unlatched = [x for x in recorded if x[0] not in latched]
    assert unlatched == [(m.topic, m.stamp) for m in original if m.topic not in latched]
    for bag in rec.bags:
        checks = pf.run_checks(observe_bag(bag, 5.0), pf.options({}))
        assert pf.verdict(checks) == 'GO', (bag.name, pf.report(checks))


def test_a_write_error_stops_recording_with_an_error_and_keeps_the_earlier_messages(tmp_path, monkeypatch):
    rec = DriveRecorder(tmp_path, max_bag_bytes=MB, min_free_bytes=0)
    for k in range(3):
        rec.write('/gps/raw', UINT8, raw(10), T0 + k)
    real_write = recording._Bag.write

    def disk_full(self, *args):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(recording._Bag, 'write', disk_full)
    assert not rec.write('/gps/raw', UINT8, raw(10), T0 + 3)
    monkeypatch.setattr(recording._Bag, 'write', real_write)
    st = rec.status()
    assert st.level == DIAG_ERROR
    assert (
        st.message
        == f'recording stopped: writing {tmp_path / "drive_20250615T150640Z_000"} failed: No space left on device'
    )
    assert [m.stamp for m in read_bag(rec.bags[0])] == [T0, T0 + 1, T0 + 2]
