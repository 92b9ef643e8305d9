"""Route benchmark: 5,000 stations ordered (target < 5 s) and the tour against a long run.

.venv/bin/python bench/bench_route.py
"""

import time

import numpy as np

from lakecover_planner.core.route import order_stations

if __name__ == '__main__':
    pts = np.random.default_rng(0).random((5000, 2)) * 2000.0
    t0 = time.perf_counter()
    quick = order_stations(pts, start=(0.0, 0.0))
    t_quick = time.perf_counter() - t0
    t0 = time.perf_counter()
    ref = order_stations(pts, start=(0.0, 0.0), budget_s=60.0)
    t_ref = time.perf_counter() - t0
    print(f'5000 stations: default {t_quick:.2f} s (target < 5 s), tour {quick.length:.0f} m')
    print(
        f'reference run {t_ref:.0f} s: tour {ref.length:.0f} m; default / reference = {quick.length / ref.length:.4f}'
        ' (target <= 1.05)'
    )
