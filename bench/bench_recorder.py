"""Drive recorder throughput, as a ratio to what the boat publishes in real time.

The boat's recorded streams per second (the recorder's topics at their nominal rates): the
radar's CAN frames of each 50 ms cycle (its targets and the closing slot: the sample scene, or
all 63 slots full, 1,280 frames/s), the GPS module's bytes (50 reads/s), 20 Hz IMU and radar
scans and targets, 5 Hz fixes and velocities, 1 Hz diagnostics; in lines mode also the progress
node's seen grid (nav_msgs/OccupancyGrid, 600 x 290 cells as on the sample lake) once a second,
a swath of it seen more each second. One simulated minute of those, serialized once, is written
through the recorder core into 5 MB bags, zstd-compressed (the default) and not: the bags' size on
disk as MB per hour of the boat, and the CPU time per message (the lesser of two runs, alternated).

    .venv/bin/python bench/bench_recorder.py
"""

import tempfile
import time
from pathlib import Path

import numpy as np

from dragonfly_radar_driver.core.protocol import Cycle, Target, cycle_frames
from dragonfly_radar_driver.core.scan import ScanConfig
from dragonfly_radar_driver.messages import frame_msg, scan_msg, targets_msg
from dragonfly_radar_driver.simulate import scene
from lakecover_bringup.core.recording import MB, DriveRecorder, disk_bytes
from lakecover_bringup.simulate import write_drive
from lakecover_common.backend import RosbagsBackend
from lakecover_common.bag import read_bag
from lakecover_common.types import typestore
from lakecover_progress.messages import SEEN_TOPIC
from wit_gps_driver.messages import raw_message
from wit_gps_driver.simulate import drive_capture

SECONDS = 60
NS = 1_000_000_000
WIDTH, HEIGHT, SWATH = 600, 290, 12  # seen grid cells; cells of the swath across the boat's track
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


def seen_grids() -> list[bytes]:
    """CDR bytes of the seen grid published each second: a lawnmower swath over the grid, one
    cell further along a row each second, its cells' counts raised (−1 unseen, 0..100 times)."""
    store = typestore()
    t = store.types
    counts = np.full((HEIGHT, WIDTH), -1, np.int8)
    pose = t['geometry_msgs/msg/Pose'](
        position=t['geometry_msgs/msg/Point'](x=0.0, y=0.0, z=0.0),
        orientation=t['geometry_msgs/msg/Quaternion'](x=0.0, y=0.0, z=0.0, w=1.0),
    )
    out = []
    for s in range(SECONDS):
        row, col = (s // WIDTH) * SWATH % HEIGHT, s % WIDTH
        cells = counts[row : row + SWATH, max(col - SWATH, 0) : col + SWATH]
        cells[:] = np.minimum(np.maximum(cells, 0) + 1, 100)
        stamp = t['builtin_interfaces/msg/Time'](sec=s, nanosec=0)
        info = t['nav_msgs/msg/MapMetaData'](
            map_load_time=stamp, resolution=2.0, width=WIDTH, height=HEIGHT, origin=pose
        )
        msg = t['nav_msgs/msg/OccupancyGrid'](
            header=t['std_msgs/msg/Header'](stamp=stamp, frame_id='map'), info=info, data=counts.ravel().copy()
        )
        out.append(bytes(store.serialize_cdr(msg, msg.__msgtype__)))
    return out


def record(second: list[tuple[str, str, bytes, int]], grids: list[bytes], compression: str) -> tuple[float, float, int]:
    """(bags on disk in MB per hour of the boat, CPU µs per message, bags) of one simulated minute."""
    with tempfile.TemporaryDirectory() as tmp:
        rec = DriveRecorder(tmp, max_bag_bytes=5 * MB, min_free_bytes=0, compression=compression)
        cpu = time.process_time()
        for s in range(SECONDS):
            if grids:
                rec.write(SEEN_TOPIC, 'nav_msgs/msg/OccupancyGrid', grids[s], s * NS)
            for topic, msgtype, data, offset in second:
                rec.write(topic, msgtype, data, s * NS + offset)
        rec.close()
        cpu = time.process_time() - cpu
        on_disk = sum(disk_bytes(b) for b in rec.bags)
    msgs = (len(second) + bool(grids)) * SECONDS
    return on_disk / MB * 3600 / SECONDS, cpu / msgs * 1e6, len(rec.bags)


if __name__ == '__main__':
    grids = seen_grids()
    for label, full, lines in (
        ('sample scene', False, False),
        ('63 targets a cycle', True, False),
        ('sample scene + seen grid 1 Hz (lines mode)', False, True),
    ):
        second = one_second(full)
        per_s = (sum(len(d) for _t, _m, d, _o in second) + (len(grids[0]) if lines else 0)) / MB
        runs = [(c, record(second, grids if lines else [], c)) for _ in range(2) for c in ('none', 'zstd')]
        rows = {c: min((r for k, r in runs if k == c), key=lambda r: r[1]) for c in ('none', 'zstd')}
        (mb_none, us_none, bags_none), (mb_zstd, us_zstd, bags_zstd) = rows['none'], rows['zstd']
        print(
            f'{label}: {len(second) + lines} messages/s, {per_s:.2f} MB/s received; '
            f'none: {mb_none:,.1f} MB/h on disk, {us_none:.1f} µs CPU/message ({bags_none} bags); '
            f'zstd: {mb_zstd:,.1f} MB/h, {us_zstd:.1f} µs CPU/message ({bags_zstd} bags); '
            f'{mb_none / mb_zstd:.1f} x smaller, {us_zstd / us_none:.2f} x the CPU'
        )
