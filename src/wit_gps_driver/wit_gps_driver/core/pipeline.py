"""Bytes → packets → readings: the one decoding path of the node and the offline decoder."""

from __future__ import annotations

import math
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass
from typing import Any

from lakecover_common.params import ParamSpec, validate
from wit_gps_driver.core.protocol import Scaling, StreamDecoder
from wit_gps_driver.core.state import GpsImuState, Reading, Settings
from wit_gps_driver.messages import Frames

PARAMS: tuple[ParamSpec, ...] = (
    ParamSpec('port', '/dev/ttyUSB0', 'serial device of the module'),
    ParamSpec(
        'baud', 115200, 'serial bit rate (9600 on open-board modules, 115200 on USB units)', low=1200, high=4_000_000
    ),
    ParamSpec('reconnect_interval', 1.0, 'seconds between attempts to reopen a lost port', low=0.05, high=60.0),
    ParamSpec('publish_raw', False, 'also publish the bytes read on gps/raw, for re-decoding later'),
    ParamSpec('gps_frame_id', 'gps', 'frame of gps/fix and gps/vel'),
    ParamSpec('imu_frame_id', 'imu_link', 'frame of imu/data and imu/mag'),
    ParamSpec('time_source', 'gps', 'source field of gps/time_reference'),
    ParamSpec('min_satellites', 4, 'satellites needed for a valid fix', low=0, high=64),
    ParamSpec('satellite_timeout', 3.0, 's after which a satellite count is stale (no fix)', low=0.1, high=600.0),
    ParamSpec(
        'uere', 5.0, 'user-equivalent range error (m): position sigma = DOP * UERE', low=0.0, high=1000.0, open_low=True
    ),
    ParamSpec(
        'geoid_separation',
        0.0,
        'geoid height (m) added to the module height to get WGS 84 ellipsoidal height',
        low=-200.0,
        high=200.0,
    ),
    ParamSpec(
        'course_format',
        'signed10',
        'GPS course packing (datasheet: int16/10; C# SDK: uint16/100)',
        choices=('signed10', 'unsigned100'),
    ),
    ParamSpec(
        'dop_format', 'hundredths', 'DOP packing (SDKs: v/100; one datasheet: v/32768)', choices=('hundredths', 'q15')
    ),
    ParamSpec('mag_scale', 1.0e-7, 'tesla per magnetometer count (module dependent)', low=0.0, high=1.0, open_low=True),
    ParamSpec(
        'yaw_sign',
        1.0,
        '+1 if the module yaw grows counter-clockwise, -1 if clockwise',
        low=-1.0,
        high=1.0,
        choices=(1.0, -1.0),
    ),
    ParamSpec(
        'yaw_zero_deg', 90.0, 'ENU yaw (deg, CCW from east) of the module yaw 0 (90 = north)', low=-360.0, high=360.0
    ),
    ParamSpec('declination_deg', 0.0, 'magnetic declination (deg, east positive)', low=-180.0, high=180.0),
    ParamSpec('orientation_source', 'angles', 'packet the orientation comes from', choices=('angles', 'quaternion')),
    ParamSpec('orientation_stddev', math.radians(2.0), 'orientation sigma (rad)', low=0.0, high=10.0),
    ParamSpec('angular_velocity_stddev', 0.01, 'angular velocity sigma (rad/s)', low=0.0, high=100.0),
    ParamSpec('linear_acceleration_stddev', 0.1, 'linear acceleration sigma (m/s^2)', low=0.0, high=1000.0),
)


@dataclass(frozen=True)
class Config:
    """Everything decoding needs, from the parameter table."""

    scaling: Scaling
    settings: Settings
    frames: Frames


def config_from(values: Mapping[str, Any]) -> tuple[Config, dict[str, Any]]:
    """The decoding config and all checked parameter values (unset ones at their defaults)."""
    v = validate(PARAMS, values)
    config = Config(
        Scaling(course=v['course_format'], dop=v['dop_format'], mag_tesla_per_count=v['mag_scale']),
        Settings(
            min_satellites=v['min_satellites'],
            satellite_timeout_s=v['satellite_timeout'],
            uere_m=v['uere'],
            geoid_separation_m=v['geoid_separation'],
            yaw_sign=v['yaw_sign'],
            yaw_zero_deg=v['yaw_zero_deg'],
            declination_deg=v['declination_deg'],
            orientation_source=v['orientation_source'],
            orientation_stddev=v['orientation_stddev'],
            angular_velocity_stddev=v['angular_velocity_stddev'],
            linear_acceleration_stddev=v['linear_acceleration_stddev'],
        ),
        Frames(gps=v['gps_frame_id'], imu=v['imu_frame_id'], time_source=v['time_source']),
    )
    return config, v


class WitPipeline:
    """Feeds bytes through the stream decoder and the state; every packet of a chunk gets the
    chunk's receive stamp. A position waits for the rest of its epoch (see
    :class:`GpsImuState`); :meth:`flush` lets it go once the line has been quiet for
    :attr:`hold_ns`, so a module that stops mid-epoch still gets its last fix published."""

    def __init__(self, config: Config, baud: int = 115200) -> None:
        self.config = config
        self.stream = StreamDecoder(config.scaling)
        self.state = GpsImuState(config.settings)
        # the rest of an epoch after its position: at most three 11-byte packets (10 bits a byte)
        self.hold_ns = round((0.01 + 3 * 11 * 10 / baud) * 1e9)

    def feed(self, data: bytes, stamp: int) -> list[Reading]:
        out: list[Reading] = []
        for rec in self.stream.feed(data):
            out.extend(self.state.update(rec, stamp))
        return out

    def decode(self, chunks: Iterable[tuple[bytes, int]]) -> Iterator[Reading]:
        """Every reading of a recorded stream of (bytes, receive stamp) chunks, as the node
        would publish them: each chunk fed, then held positions let go as time passes."""
        for data, stamp in chunks:
            yield from self.feed(data, stamp)
            yield from self.flush(stamp)
        yield from self.flush()

    def flush(self, now: int | None = None) -> list[Reading]:
        """The held position, if it arrived :attr:`hold_ns` before ``now`` (ns; None: at once)."""
        held = self.state.held
        if held is None or (now is not None and now - held[1] < self.hold_ns):
            return []
        return self.state.flush()
