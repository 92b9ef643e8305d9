"""Drive recorder throughput, as a ratio to what the boat publishes in real time.

The boat's recorded streams per second (the recorder's topics at their nominal rates): the
radar's CAN frames of each 50 ms cycle (its targets and the closing slot: the sample scene, or
all 63 slots full, 1,280 frames/s), the GPS module's bytes (50 reads/s), 20 Hz IMU and radar
scans and targets, 5 Hz fixes and velocities, 1 Hz diagnostics. One simulated minute of those,
serialized once, is written through the recorder core into 5 MB bags.

    .venv/bin/python bench/bench_recorder.py
"""

import tempfile
import time
from pathlib import Path

from dragonfly_radar_driver.core.protocol import Cycle, Target, cycle_frames
from dragonfly_radar_driver.core.scan import ScanConfig
from dragonfly_radar_driver.messages import frame_msg, scan_msg, targets_msg
from dragonfly_radar_driver.simulate import scene
from lakecover_bringup.core.recording import MB, DriveRecorder
from lakecover_bringup.simulate import write_drive
from lakecover_common.backend import RosbagsBackend
from lakecover_common.bag import read_bag
from lakecover_common.types import typestore
from wit_gps_driver.messages import raw_message
from wit_gps_driver.simulate import drive_capture

SECONDS = 60
NS = 1_000_000_000
EVERY_SLOT = [Target(s, 10.0 + 0.5 * s, 0.0, 0.0, -60.0 + 2.0 * s, 0.0) for s in range(63)]


def one_second(full: bool) -> list[tuple[str, str, bytes, int]]:
    """(topic, type, CDR bytes, offset ns) of one second of the boat's recorded streams."""
    store, backend = typestore(), RosbagsBackend(typestore())
    cfg = ScanConfig()
    out = []

    def add(topic: str, msg: object, offset: int) -> None:
        out.append((topic, msg.__msgtype__, bytes(store.serialize_cdr(msg, msg.__msgtype__)), offset))

    for k in range(20):
        targets = tuple(EVERY_SLOT if full else scene(k))
        for i, (can_id, data) in enumerate(cycle_frames(list(targets))):
            add('/radar/can_frames', frame_msg(backend, can_id, data, 0, 'radar_link'), k * NS // 20 + i * 1000)
        add('/radar/scan', scan_msg(backend, Cycle(0, targets), cfg, 'radar_link'), k * NS // 20)
        add('/radar/targets', targets_msg(backend, Cycle(0, targets), cfg, 'radar_link'), k * NS // 20)
    capture = drive_capture(1.0, glitches=False)
    chunk = len(capture) // 50 + 1
    for i in range(50):
        add('/gps/raw', raw_message(backend, capture[i * chunk : (i + 1) * chunk]), i * NS // 50)
    with tempfile.TemporaryDirectory() as tmp:
        drive = write_drive(Path(tmp) / 'drive')
        first = None
        for m in read_bag(drive, ['/imu/data', '/gps/fix', '/gps/vel', '/diagnostics']):
            first = m.stamp if first is None else first
            if m.stamp - first < NS:
                add(m.topic, m.msg, m.stamp - first)
    return sorted(out, key=lambda x: x[3])


if __name__ == '__main__':
    for label, full in (('sample scene', False), ('63 targets a cycle', True)):
        second = one_second(full)
        per_s = sum(len(d) for _t, _m, d, _o in second) / MB
        with tempfile.TemporaryDirectory() as tmp:
            rec = DriveRecorder(tmp, max_bag_bytes=5 * MB, min_free_bytes=0)
            t0 = time.perf_counter()
            for s in range(SECONDS):
                for topic, msgtype, data, offset in second:
                    rec.write(topic, msgtype, data, s * NS + offset)
            rec.close()
            dt = time.perf_counter() - t0
        msgs = len(second) * SECONDS
        print(
            f'{label}: {SECONDS} s of the boat ({len(second)} messages/s, {per_s:.2f} MB/s) recorded in {dt:.2f} s: '
            f'{msgs / dt:,.0f} messages/s, {SECONDS / dt:.0f} x real time, {len(rec.bags)} bags'
        )
