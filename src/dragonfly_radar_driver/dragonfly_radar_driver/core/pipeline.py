"""Frames → cycles: the one decoding path of the node and the offline decoder, and its parameters."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from dragonfly_radar_driver.core.protocol import CycleAssembler
from dragonfly_radar_driver.core.scan import ScanConfig
from lakecover_common.errors import LakecoverError
from lakecover_common.params import ParamSpec, validate

INTERFACES = ('socketcan', 'slcan', 'canalystii', 'virtual', 'topic')

PARAMS: tuple[ParamSpec, ...] = (
    ParamSpec('radar_id', 0, 'radar id k: CAN ids 0x500 + 64k .. + 63', low=0, high=15),
    ParamSpec(
        'interface', 'socketcan', 'python-can interface, or "topic" for can_msgs/Frame input', choices=INTERFACES
    ),
    ParamSpec('channel', 'can0', 'CAN channel (socketcan: can0; slcan: /dev/ttyACM0; canalystii: 0)'),
    ParamSpec('bitrate', 500_000, 'CAN bit rate (bit/s)', low=10_000, high=1_000_000),
    ParamSpec('tty_baudrate', 115200, 'serial rate of an SLCAN adapter', low=1200, high=4_000_000),
    ParamSpec('frames_topic', 'from_can_bus', 'can_msgs/Frame input topic when interface is "topic"'),
    ParamSpec('publish_frames', False, 'also publish the radar frames as can_msgs/Frame for re-decoding'),
    ParamSpec('reconnect_interval', 1.0, 'seconds between attempts to reopen a lost bus', low=0.05, high=60.0),
    ParamSpec('frame_id', 'radar_link', 'frame of the scan and the targets'),
    ParamSpec(
        'cycle_timeout', 0.15, 'seconds without a closed cycle before it is reported missing', low=0.01, high=10.0
    ),
    ParamSpec('angle_min', math.radians(-60.0), 'first reading (rad)', low=-math.pi, high=math.pi),
    ParamSpec('angle_max', math.radians(60.0), 'last reading, included (rad)', low=-math.pi, high=math.pi),
    ParamSpec('angle_increment', math.radians(1.0), 'reading spacing (rad)', low=1e-4, high=math.pi),
    ParamSpec('range_min', 0.2, 'nearest valid return (m)', low=0.0, high=327.67),
    ParamSpec('range_max', 100.0, 'farthest valid return (m)', low=0.0, high=327.67, open_low=True),
    ParamSpec('min_power', -40.0, 'weakest return kept (dB; the "confidence" threshold)', low=-91.2, high=11.1),
    ParamSpec(
        'azimuth_sign',
        1.0,
        '+1 if the radar azimuth is counter-clockwise positive, -1 if clockwise',
        low=-1.0,
        high=1.0,
        choices=(1.0, -1.0),
    ),
    ParamSpec('azimuth_offset', 0.0, 'mount yaw added to every azimuth (rad)', low=-math.pi, high=math.pi),
)


@dataclass(frozen=True)
class Config:
    """Decoding and scan settings from the parameter table."""

    radar_id: int
    cycle_timeout: float
    scan: ScanConfig
    frame_id: str


def config_from(values: Mapping[str, Any]) -> tuple[Config, dict[str, Any]]:
    """The decoding config and all checked parameter values."""
    v = validate(PARAMS, values)
    if v['angle_max'] <= v['angle_min']:
        raise LakecoverError('angle_max must be greater than angle_min')
    if v['range_max'] <= v['range_min']:
        raise LakecoverError('range_max must be greater than range_min')
    scan = ScanConfig(
        v['angle_min'],
        v['angle_max'],
        v['angle_increment'],
        v['range_min'],
        v['range_max'],
        v['min_power'],
        v['azimuth_sign'],
        v['azimuth_offset'],
    )
    return Config(v['radar_id'], v['cycle_timeout'], scan, v['frame_id']), v


def assembler(config: Config) -> CycleAssembler:
    """A cycle assembler for the configured radar."""
    return CycleAssembler(radar_id=config.radar_id, timeout_s=config.cycle_timeout)
