"""Obstacle monitor latency per radar scan: 20 Hz scans, a 10,000-pose path (target p99 < 10 ms).

The boat runs along a lawnmower path of 10,000 poses with a moored buoy ahead, a crossing
boat and one clutter return per scan, so scans confirm, move and forget obstacles.

    .venv/bin/python bench/bench_monitor.py
"""

import math
import random
import statistics
import time

from lakecover_common.geodesy import Datum, EnuFrame
from lakecover_common.messages import Pose2D
from obstacle_monitor.core.monitor import Monitor, ScanData

S = 1_000_000_000


def main() -> None:
    rows, per_row = 50, 200
    path = [
        Pose2D(5.0 * (j if i % 2 == 0 else per_row - 1 - j), 20.0 * i, 0.0) for i in range(rows) for j in range(per_row)
    ]
    monitor = Monitor.from_params({})
    datum = Datum(34.05, -81.2)
    monitor.on_datum(datum.latitude, datum.longitude, 0.0)
    monitor.on_path(path)
    enu = EnuFrame(datum)
    rng = random.Random(1)
    angles = [math.radians(-60 + k) for k in range(121)]
    latencies = []
    for k in range(2000):  # 100 s at 20 Hz
        t = k / 20.0
        stamp = k * S // 20
        x = 2.0 * t
        lon, lat, _ = enu.to_geodetic(x, 0.0, 0.0)
        monitor.tracker.on_fix(stamp, float(lat), float(lon), True)
        monitor.tracker.on_imu_yaw(stamp, 0.0)
        ranges = [math.inf] * 121
        for px, py in [
            (x + 60.0 - (t % 30.0), 2.0),
            (x + 40.0, -30.0 + 3.0 * (t % 20.0)),
            (x + rng.uniform(10, 90), rng.uniform(-40, 40)),
        ]:
            r, a = math.hypot(px - x, py), math.atan2(py, px - x)
            i = round((a - angles[0]) / math.radians(1.0))
            if 0 <= i < 121:
                ranges[i] = min(ranges[i], r)
        scan = ScanData(stamp, angles[0], math.radians(1.0), 0.2, 100.0, ranges)
        t0 = time.perf_counter()
        monitor.on_scan(scan)
        latencies.append((time.perf_counter() - t0) * 1000.0)
    latencies.sort()
    p99 = latencies[int(0.99 * len(latencies)) - 1]
    print(
        f'{len(path)}-pose path, {len(latencies)} scans: median {statistics.median(latencies):.2f} ms, '
        f'p99 {p99:.2f} ms, max {latencies[-1]:.2f} ms (target p99 < 10 ms: {"met" if p99 < 10 else "NOT met"})'
    )


if __name__ == '__main__':
    main()
