"""Deterministic scenario bags for the monitor, built with the drivers' own message code.

A boat runs east along a line of stations (every 10 m from x = 0 to 200 m, y = 0) at 2 m/s
from x = −40 m, with 20 Hz radar scans, 5 Hz fixes and 20 Hz IMU. Scenarios: ``buoy`` (moored
on the line at x = 100 m), ``crossing`` (a boat crossing the line at x = 60 m), ``clutter``
(one random return per scan), ``dropout`` (the buoy, and no GPS fix from 10 s to 16 s),
``open_water`` (nothing), ``shore`` (the buoy, with the planner's navigable grid showing land
north of the line beside it, SHORE).
"""

from __future__ import annotations

import math
import random
from pathlib import Path

import numpy as np

from dragonfly_radar_driver.core.protocol import Cycle
from dragonfly_radar_driver.core.scan import ScanConfig
from dragonfly_radar_driver.messages import scan_msg
from dragonfly_radar_driver.simulate import targets_from
from lakecover_common.backend import RosbagsBackend
from lakecover_common.bag import BagWriter
from lakecover_common.geodesy import Datum, EnuFrame
from lakecover_common.gridmap import WaterGrid, occupancy_grid_msg
from lakecover_common.messages import STATUS_FIX, STATUS_NO_FIX, Pose2D, navsatfix_msg, path_msg
from lakecover_common.types import typestore
from obstacle_monitor.messages import DATUM_TOPIC, FIX_TOPIC, IMU_TOPIC, NAVIGABLE_TOPIC, PATH_TOPIC, SCAN_TOPIC
from wit_gps_driver.core.state import ImuReading, quaternion_from_euler
from wit_gps_driver.messages import Frames, reading_message

SCENARIOS = ('buoy', 'crossing', 'clutter', 'dropout', 'open_water', 'shore')
DATUM = Datum(34.05, -81.2, 0.0)
BUOY = (100.0, 0.0)
T0 = 1_750_000_000 * 1_000_000_000
DURATION_S = 40.0
SPEED = 2.0
STATIONS = [Pose2D(10.0 * i, 0.0, 0.0) for i in range(21)]
SHORE = (80.0, 120.0, 3.0, 50.0)  # land x0, x1, y0, y1 (m) in the shore scenario's water grid


def shore_grid() -> WaterGrid:
    """Water over x ∈ [−60, 240] m, y ∈ [−50, 50] m in 1 m cells, but for the SHORE box."""
    x0, x1, y0, y1 = SHORE
    xs, ys = np.meshgrid(np.arange(-60.0, 240.0) + 0.5, np.arange(-50.0, 50.0) + 0.5)
    land = (xs >= x0) & (xs <= x1) & (ys >= y0) & (ys <= y1)
    return WaterGrid(-60.0, -50.0, 1.0, ~land)


def boat_x(t: float) -> float:
    return -40.0 + SPEED * t


def obstacle_points(scenario: str, t: float, rng: random.Random) -> list[tuple[float, float]]:
    """Map positions the radar returns at time t."""
    if scenario in ('buoy', 'dropout', 'shore'):
        return [BUOY]
    if scenario == 'crossing':
        return [(60.0, -45.0 + 2.5 * t)]
    if scenario == 'clutter':
        r, a = rng.uniform(20.0, 80.0), rng.uniform(-1.0, 1.0)
        return [(boat_x(t) + r * math.cos(a), r * math.sin(a))]
    return []


def write_scenario(scenario: str, path: str | Path) -> Path:
    """Write one scenario's input bag; return its path."""
    if scenario not in SCENARIOS:
        raise ValueError(scenario)
    backend = RosbagsBackend(typestore())
    enu = EnuFrame(DATUM)
    cfg = ScanConfig()
    rng = random.Random(7)
    path = Path(path)
    with BagWriter(path) as bag:
        bag.write(PATH_TOPIC, path_msg(backend, T0, 'map', STATIONS), T0, 'latched')
        if scenario == 'shore':
            bag.write(NAVIGABLE_TOPIC, occupancy_grid_msg(backend, T0, 'map', shore_grid()), T0, 'latched')
        bag.write(
            DATUM_TOPIC,
            navsatfix_msg(backend, T0, 'map', latitude=DATUM.latitude, longitude=DATUM.longitude, altitude=0.0),
            T0,
            'latched',
        )
        for k in range(int(DURATION_S * 20)):
            t = k / 20.0
            stamp = T0 + 50_000_000 + k * 50_000_000
            x = boat_x(t)
            imu = ImuReading(
                stamp,
                quaternion_from_euler(0.0, 0.0, 0.0),
                (0.001,) + (0.0,) * 8,
                (0.0, 0.0, 0.0),
                (0.0001,) + (0.0,) * 8,
                (0.0, 0.0, 9.8),
                (0.01,) + (0.0,) * 8,
            )
            bag.write(IMU_TOPIC, reading_message(backend, imu, Frames())[1], stamp, 'sensor')
            if k % 4 == 0:
                lon, lat, _ = enu.to_geodetic(x, 0.0, 0.0)
                lost = scenario == 'dropout' and 10.0 <= t < 16.0
                fix = navsatfix_msg(
                    backend,
                    stamp,
                    'gps',
                    latitude=0.0 if lost else float(lat),
                    longitude=0.0 if lost else float(lon),
                    altitude=float('nan'),
                    status=STATUS_NO_FIX if lost else STATUS_FIX,
                )
                bag.write(FIX_TOPIC, fix, stamp, 'sensor')
            targets = targets_from(obstacle_points(scenario, t, rng), x, 0.0, 0.0, range_max=cfg.range_max)
            bag.write(SCAN_TOPIC, scan_msg(backend, Cycle(stamp, tuple(targets)), cfg, 'radar_link'), stamp, 'sensor')
    return path
