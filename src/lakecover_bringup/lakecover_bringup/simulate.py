"""Deterministic drive bags for the preflight, built with the drivers' own message code.

The obstacle monitor's scenario (its datum, stations, shore grid and boat track: east along
y = 0 at 2 m/s from x = −40 m) seen as the whole boat publishes it: 5 Hz fixes with their
DOP covariance and velocity, 20 Hz IMU and radar scans, the planner's latched path, datum
and navigable grid, and every node's diagnostics at 1 Hz. ``fault`` breaks one thing:

no_fix           the module has 2 satellites: NO_FIX, the driver's diagnostics WARN
no_radar         the CAN bus cannot be opened: no scans, the radar's diagnostics ERROR
path_far         the plan's datum (so its path) lies 5.5 km north of the boat
heading_flipped  the IMU yaw is 180° off the course (a wrong yaw_sign or yaw_zero_deg)
disk_full        100 MB above the recorder's floor, a survey that needs more
"""

from __future__ import annotations

import math
from pathlib import Path

from dragonfly_radar_driver.core.protocol import Cycle, Target
from dragonfly_radar_driver.core.scan import ScanConfig
from dragonfly_radar_driver.messages import SCAN_TOPIC, scan_msg
from lakecover_bringup.core.recording import (
    DIAGNOSTIC_NAME as RECORDER_DIAGNOSTIC,
)
from lakecover_bringup.core.recording import (
    DIAGNOSTICS_TOPIC,
    FREE_MB,
    MIN_FREE_MB,
    RATE_MB_PER_S,
)
from lakecover_common.backend import RosbagsBackend
from lakecover_common.bag import BagWriter
from lakecover_common.geodesy import Datum, EnuFrame
from lakecover_common.gridmap import occupancy_grid_msg
from lakecover_common.messages import (
    DIAG_ERROR,
    DIAG_OK,
    DIAG_WARN,
    STATUS_FIX,
    STATUS_NO_FIX,
    diagnostic_array_msg,
    navsatfix_msg,
    path_msg,
)
from lakecover_common.types import typestore
from lakecover_planner.messages import DIAGNOSTIC_NAME as PLANNER_DIAGNOSTIC
from lakecover_progress.core.progress import Summary
from lakecover_progress.messages import diagnostics_status as progress_status
from obstacle_monitor.messages import DATUM_TOPIC, NAVIGABLE_TOPIC, PATH_TOPIC
from obstacle_monitor.simulate import BUOY, DATUM, SPEED, STATIONS, T0, boat_x, shore_grid
from wit_gps_driver.core.pipeline import PARAMS as GPS_PARAMS
from wit_gps_driver.core.state import COV_APPROXIMATED, FixReading, ImuReading, VelocityReading, quaternion_from_euler
from wit_gps_driver.messages import Frames, diagnostics_values, reading_message

FAULTS = ('no_fix', 'no_radar', 'path_far', 'heading_flipped', 'disk_full')
DURATION_S = 8.0
HDOP = 1.2
SATELLITES = 9
SURVEY_TIME_S = 3600.0
SURVEYED_CELLS = 120_000  # of the progress node's survey: none seen yet (the boat drives to the first station)
RECORD_RATE_MB_PER_S = 0.05
UERE = next(s.default for s in GPS_PARAMS if s.name == 'uere')
GPS_PORT = '/dev/jetyak/gps'


def _diagnostics(backend: RosbagsBackend, stamp: int, fault: str | None, second: int) -> object:
    """Every boat node's status at one second of the drive, as the nodes word it."""
    no_fix = fault == 'no_fix'
    gps_level, gps_text = (DIAG_WARN, 'no fix, 50 packets/s') if no_fix else (DIAG_OK, 'fix, 50 packets/s')
    gps_values = diagnostics_values(
        50 * second, 0, 0, 50.0, -1 if no_fix else 0, 2 if no_fix else SATELLITES, connected=True
    )
    if fault == 'no_radar':
        radar = (DIAG_ERROR, 'cannot open can0: [Errno 19] No such device', {'cycles': 0})
    else:
        radar = (DIAG_OK, '20 cycles/s', {'cycles': 20 * second, 'cycle_rate_hz': '20.0'})
    free = 2100.0 if fault == 'disk_full' else 50_000.0
    recorder = {FREE_MB: f'{free:.1f}', MIN_FREE_MB: '2000.0', RATE_MB_PER_S: f'{RECORD_RATE_MB_PER_S:.6f}'}
    statuses = [
        (PLANNER_DIAGNOSTIC, 'lakecover_planner', DIAG_OK, '21 stations', {'survey_time_s': f'{SURVEY_TIME_S:g}'}),
        (f'wit_gps_driver: {GPS_PORT}', GPS_PORT, gps_level, gps_text, gps_values),
        ('dragonfly_radar_driver: radar 0', 'dragonfly_radar_driver', *radar),
        ('obstacle_monitor', 'obstacle_monitor', DIAG_OK, 'path clear', {}),
        progress_status(
            Summary(0.0, 0, SURVEYED_CELLS, 0, 0, 0, len(STATIONS), SURVEY_TIME_S, float(second), SPEED * second)
        ),
        (RECORDER_DIAGNOSTIC, '/home/jetyak/bags', DIAG_OK, 'recording', recorder),
    ]
    return diagnostic_array_msg(backend, stamp, statuses)


def write_drive(path: str | Path, fault: str | None = None) -> Path:
    """Write the drive bag (with one ``fault`` from :data:`FAULTS`, or none); return its path."""
    if fault is not None and fault not in FAULTS:
        raise ValueError(fault)
    backend = RosbagsBackend(typestore())
    frames = Frames()
    enu = EnuFrame(DATUM)
    cfg = ScanConfig()
    published = Datum(DATUM.latitude + 0.05, DATUM.longitude) if fault == 'path_far' else DATUM
    yaw = math.pi if fault == 'heading_flipped' else 0.0
    var = (HDOP * UERE) ** 2
    path = Path(path)
    with BagWriter(path) as bag:
        bag.write(PATH_TOPIC, path_msg(backend, T0, 'map', STATIONS), T0, 'latched')
        bag.write(NAVIGABLE_TOPIC, occupancy_grid_msg(backend, T0, 'map', shore_grid()), T0, 'latched')
        datum = navsatfix_msg(
            backend, T0, 'map', latitude=published.latitude, longitude=published.longitude, altitude=0.0
        )
        bag.write(DATUM_TOPIC, datum, T0, 'latched')
        for k in range(int(DURATION_S * 20)):
            t = k / 20.0
            stamp = T0 + 50_000_000 * (k + 1)
            x = boat_x(t)
            imu = ImuReading(
                stamp,
                quaternion_from_euler(0.0, 0.0, yaw),
                (0.001, 0.0, 0.0, 0.0, 0.001, 0.0, 0.0, 0.0, 0.001),
                (0.0, 0.0, 0.0),
                (-1.0,) + (0.0,) * 8,
                (0.0, 0.0, 9.8),
                (-1.0,) + (0.0,) * 8,
            )
            for reading in _gps_readings(enu, stamp, x, var, fault, k, imu):
                topic, msg = reading_message(backend, reading, frames)
                bag.write(topic, msg, stamp, 'sensor')
            if fault != 'no_radar':
                rng_m, az = math.hypot(BUOY[0] - x, BUOY[1]), math.degrees(math.atan2(BUOY[1], BUOY[0] - x))
                targets = (Target(0, round(rng_m, 2), 0.0, 0.0, round(az, 1), 0.0),) if rng_m <= cfg.range_max else ()
                bag.write(SCAN_TOPIC, scan_msg(backend, Cycle(stamp, targets), cfg, 'radar_link'), stamp, 'sensor')
            if k % 20 == 19:
                bag.write(DIAGNOSTICS_TOPIC, _diagnostics(backend, stamp, fault, (k + 1) // 20), stamp)
    return path


def _gps_readings(
    enu: EnuFrame, stamp: int, x: float, var: float, fault: str | None, k: int, imu: ImuReading
) -> list[FixReading | ImuReading | VelocityReading]:
    """The WIT driver's readings at step k: the IMU every step, fix and velocity every fourth."""
    out: list[FixReading | ImuReading | VelocityReading] = [imu]
    if k % 4 == 0:
        lon, lat, _ = enu.to_geodetic(x, 0.0, 0.0)
        status = STATUS_NO_FIX if fault == 'no_fix' else STATUS_FIX
        cov = (var, 0.0, 0.0, 0.0, var, 0.0, 0.0, 0.0, 4 * var)
        out.append(FixReading(stamp, float(lat), float(lon), 110.0, status, cov, COV_APPROXIMATED))
        out.append(VelocityReading(stamp, SPEED, 0.0))
    return out
