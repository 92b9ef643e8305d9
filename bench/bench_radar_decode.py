"""DragonFly decode throughput, as a ratio to the densest 1 Mbit/s CAN bus.

A classic 8-byte data frame with an 11-bit id is at least 111 bits on the wire (108 + 3 bits
of interframe space), so a 1 Mbit/s bus carries at most about 9,009 frames per second.

    .venv/bin/python bench/bench_radar_decode.py
"""

import time

from dragonfly_radar_driver.core.pipeline import assembler, config_from
from dragonfly_radar_driver.core.protocol import Target, cycle_frames
from dragonfly_radar_driver.core.scan import build_scan
from dragonfly_radar_driver.simulate import scene

MAX_FRAMES_PER_S = 1_000_000 / 111

if __name__ == '__main__':
    config, _ = config_from({})
    frames = [f for k in range(2000) for f in cycle_frames(scene(k))]
    every_slot = [Target(s, 10.0 + 0.5 * s, 0.0, 0.0, -60.0 + 2.0 * s, 0.0) for s in range(63)]
    full = [f for _ in range(300) for f in cycle_frames(every_slot)]
    for label, batch in (('sample scene', frames), ('full cycles, 63 targets', full)):
        asm = assembler(config)
        t0 = time.perf_counter()
        for i, (can_id, data) in enumerate(batch):
            cycle = asm.feed(can_id, data, i * 1000)
            if cycle is not None:
                build_scan(cycle.targets, config.scan)
        dt = time.perf_counter() - t0
        rate = len(batch) / dt
        print(
            f'{label}: {len(batch)} frames in {dt:.2f} s = {rate:,.0f} frames/s, '
            f'{rate / MAX_FRAMES_PER_S:.1f} x a saturated 1 Mbit/s bus'
        )
