"""Drive recording: bag naming, rotation by size, the latched topics in every bag, the disk floor."""

import errno
import os
import signal
import subprocess
import sys
from importlib.metadata import version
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
    NS_PER_S,
    PARAMS,
    RECORDED,
    DriveRecorder,
    bag_name,
)
from lakecover_bringup.preflight import observe_bag
from lakecover_bringup.simulate import write_drive
from lakecover_common.bag import read_bag, read_raw
from lakecover_common.errors import LakecoverError
from lakecover_common.messages import DIAG_ERROR, DIAG_OK, DIAG_WARN
from lakecover_common.params import validate
from lakecover_common.types import typestore

T0 = 1_750_000_000 * 1_000_000_000  # 2025-06-15 15:06:40 UTC
STORE = typestore()
UINT8 = 'std_msgs/msg/UInt8MultiArray'
PATH = 'nav_msgs/msg/Path'


# MCAP magic (8 B), then the header record: opcode (1), length (8), profile 'ros2' and library 'rosbags-X.Y.Z'
MCAP_HEAD = 8 + 1 + 8 + (4 + 4) + (4 + len(f'rosbags-{version("rosbags")}'))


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
    # on disk so far: the .mcap's magic and header record, then the open chunk's 11 messages
    on_disk = MCAP_HEAD + 11 * n
    assert float(st.values['disk_mb']) == pytest.approx(on_disk / MB, abs=1e-3)
    assert float(st.values['rate_mb_per_s']) == pytest.approx(on_disk / MB / 10.0, abs=1e-6)
    assert float(st.values['recorded_mb']) == pytest.approx(11 * n / MB, abs=1e-3)
    assert st.values['compression'] == 'zstd'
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


GRID = 'nav_msgs/msg/OccupancyGrid'
WIDTH, HEIGHT = 600, 290  # 174,000 cells, the size of the sample lake's seen grid


def seen_grid(k: int, noise: int = 0) -> bytes:
    """CDR bytes of a seen grid after k updates: k rows seen (100), the rest unknown (-1); the first
    ``noise`` cells random (incompressible), so a test can choose how well zstd shrinks it."""
    t = STORE.types
    stamp = t['builtin_interfaces/msg/Time'](sec=k, nanosec=0)
    pose = t['geometry_msgs/msg/Pose'](
        position=t['geometry_msgs/msg/Point'](x=0.0, y=0.0, z=0.0),
        orientation=t['geometry_msgs/msg/Quaternion'](x=0.0, y=0.0, z=0.0, w=1.0),
    )
    info = t['nav_msgs/msg/MapMetaData'](map_load_time=stamp, resolution=2.0, width=WIDTH, height=HEIGHT, origin=pose)
    data = np.full(WIDTH * HEIGHT, -1, np.int8)
    data[: k * WIDTH] = 100
    data[:noise] = np.random.default_rng(k).integers(-128, 128, noise, dtype=np.int8)
    msg = t[GRID](header=t['std_msgs/msg/Header'](stamp=stamp, frame_id='map'), info=info, data=data)
    return bytes(STORE.serialize_cdr(msg, GRID))


def record_grids(folder: Path, compression: str, grids: list[bytes], max_bag_bytes: int) -> DriveRecorder:
    rec = DriveRecorder(folder, max_bag_bytes=max_bag_bytes, min_free_bytes=0, compression=compression)
    for k, data in enumerate(grids):
        assert rec.write('/lakecover/seen', GRID, data, T0 + k * NS_PER_S)
    rec.close()
    return rec


def test_a_compressed_bag_reads_back_message_for_message_and_is_far_smaller(tmp_path):
    from mcap.reader import make_reader

    grids = [seen_grid(k) for k in range(40)]  # 40 publishes of a grid that changes a row at a time
    bags = {c: record_grids(tmp_path / c, c, grids, 100 * MB) for c in ('zstd', 'none')}
    for rec in bags.values():
        assert len(rec.bags) == 1
        got = list(read_raw(rec.bags[0]))
        assert [(m.topic, m.stamp, m.data) for m in got] == [
            ('/lakecover/seen', T0 + k * NS_PER_S, g) for k, g in enumerate(grids)
        ]
        assert rec.status().values['disk_mb'] == f'{recording.disk_bytes(rec.bags[0]) / MB:.3f}'
    # the mcap library reads the zstd chunks too, and says they are zstd
    mcap_file = bags['zstd'].bags[0] / f'{bags["zstd"].bags[0].name}.mcap'
    with mcap_file.open('rb') as f:
        reader = make_reader(f)
        assert {c.compression for c in reader.get_summary().chunk_indexes} == {'zstd'}
        assert [bytes(m.data) for _s, _c, m in reader.iter_messages()] == grids
    on_disk = {c: recording.disk_bytes(rec.bags[0]) for c, rec in bags.items()}
    assert on_disk['none'] > 40 * WIDTH * HEIGHT
    assert on_disk['none'] / on_disk['zstd'] > 50


@pytest.mark.parametrize('compression', ['zstd', 'none'])
def test_bags_rotate_at_the_configured_size_on_disk(tmp_path, compression):
    """Half-random grids (zstd halves them): every closed bag but the last reached max_bag_bytes as
    counted (its file plus the open chunk uncompressed), so on disk it lies between the limit less
    one chunk (1 MiB, compressed when it closes) and the limit plus one grid and its summary."""
    grids = [seen_grid(k % 10, noise=WIDTH * HEIGHT // 2) for k in range(60)]
    limit = 3 * MB
    rec = record_grids(tmp_path, compression, grids, limit)
    assert len(rec.bags) >= 2
    slack = 2**20 if compression == 'zstd' else 0
    for bag in rec.bags[:-1]:
        size = recording.disk_bytes(bag)
        assert limit - slack - len(grids[0]) <= size <= limit + len(grids[0]) + 64_000, (bag.name, size)
    assert sum(len(list(read_raw(b))) for b in rec.bags) == 60


def test_status_disk_size_is_the_files_on_disk_once_closed(tmp_path):
    grids = [seen_grid(k % 10, noise=WIDTH * HEIGHT // 2) for k in range(30)]
    rec = record_grids(tmp_path, 'zstd', grids, 3 * MB)
    assert rec.disk_bytes == sum(f.stat().st_size for b in rec.bags for f in b.iterdir())
    assert rec.status().values['disk_mb'] == f'{rec.disk_bytes / MB:.3f}'


def survivors(folder: Path, compression: str, n: int, kill_at: int) -> tuple[list[bytes], list[bytes]]:
    """Record n grids in a child process that is SIGKILLed after grid ``kill_at``; (the grids
    written, the messages the mcap stream reader recovers from the unfinished .mcap)."""
    from mcap.exceptions import EndOfFile
    from mcap.records import Message
    from mcap.stream_reader import StreamReader

    script = f"""
import os, signal, sys
sys.path[:0] = {sys.path!r}
from test_recording import seen_grid, T0
from lakecover_bringup.core.recording import DriveRecorder, NS_PER_S
rec = DriveRecorder({str(folder)!r}, max_bag_bytes=10**9, min_free_bytes=0, compression={compression!r})
for k in range({n}):
    rec.write('/lakecover/seen', 'nav_msgs/msg/OccupancyGrid', seen_grid(k), T0 + k * NS_PER_S)
    if k == {kill_at}:
        os.kill(os.getpid(), signal.SIGKILL)
"""
    proc = subprocess.run([sys.executable, '-c', script], cwd=Path(__file__).parent, check=False)
    assert proc.returncode == -signal.SIGKILL
    (bag,) = folder.iterdir()
    assert not (bag / 'metadata.yaml').exists()  # rosbag2 metadata is written on close
    recovered = []
    with (bag / f'{bag.name}.mcap').open('rb') as f:
        try:
            for record in StreamReader(f).records:
                if isinstance(record, Message):
                    recovered.append(bytes(record.data))
        except EndOfFile:  # the summary never came
            pass
    return [seen_grid(k) for k in range(kill_at + 1)], recovered


def test_a_killed_recorder_loses_only_the_open_chunk_compressed_or_not(tmp_path):
    per_chunk = 2**20 // len(seen_grid(0)) + 1  # rosbags closes a chunk once it holds over 1 MiB
    kept = {}
    for compression in ('zstd', 'none'):
        written, recovered = survivors(tmp_path / compression, compression, 40, kill_at=30)
        assert recovered == written[: len(recovered)]
        kept[compression] = len(recovered)
    assert kept['zstd'] == kept['none'] == (31 // per_chunk) * per_chunk
    with pytest.raises(LakecoverError, match=r'no metadata\.yaml'):
        list(read_raw(next((tmp_path / 'zstd').iterdir())))
