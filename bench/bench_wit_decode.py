"""WitMotion decode throughput, as a ratio to the 115200-baud line rate (11,520 bytes/s).

.venv/bin/python bench/bench_wit_decode.py
"""

import time

from wit_gps_driver.core.pipeline import WitPipeline, config_from
from wit_gps_driver.simulate import drive_capture

LINE_RATE = 115200 / 10  # bytes/s at 8N1

if __name__ == '__main__':
    data = drive_capture(600.0)
    for chunk in (64, 4096):
        pipeline = WitPipeline(config_from({})[0])
        t0 = time.perf_counter()
        readings = 0
        for i in range(0, len(data), chunk):
            readings += len(pipeline.feed(data[i : i + chunk], i))
        dt = time.perf_counter() - t0
        rate = len(data) / dt
        print(
            f'{len(data)} bytes in {chunk}-byte reads: {dt:.2f} s, {rate:,.0f} bytes/s, {readings} readings; '
            f'{rate / LINE_RATE:.1f} x the 115200-baud line rate'
        )
