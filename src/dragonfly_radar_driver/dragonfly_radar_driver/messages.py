"""Cycles → sensor_msgs/LaserScan and radar_msgs/RadarScan; can_msgs/Frame both ways."""

from __future__ import annotations

import math
from typing import Any

from dragonfly_radar_driver.core.protocol import Cycle
from dragonfly_radar_driver.core.scan import ScanConfig, build_scan
from lakecover_common.backend import MessageBackend
from lakecover_common.messages import header

SCAN_TOPIC = '/radar/scan'
TARGETS_TOPIC = '/radar/targets'
FRAMES_TOPIC = '/radar/can_frames'
SCAN_PERIOD_S = 0.05  # nominal cycle period, for LaserScan.scan_time


def scan_msg(backend: MessageBackend, cycle: Cycle, cfg: ScanConfig, frame_id: str) -> Any:
    """The cycle as sensor_msgs/LaserScan (readings with no return are +inf)."""
    scan = build_scan(cycle.targets, cfg)
    return backend.new(
        'sensor_msgs/msg/LaserScan',
        header=header(backend, cycle.stamp, frame_id),
        angle_min=float(cfg.angle_min),
        angle_max=float(cfg.angle_min + (cfg.readings - 1) * cfg.angle_increment),
        angle_increment=float(cfg.angle_increment),
        time_increment=0.0,
        scan_time=SCAN_PERIOD_S,
        range_min=float(cfg.range_min),
        range_max=float(cfg.range_max),
        ranges=backend.array('float32', scan.ranges),
        intensities=backend.array('float32', scan.intensities),
    )


def targets_msg(backend: MessageBackend, cycle: Cycle, cfg: ScanConfig, frame_id: str) -> Any:
    """Every target of the cycle as radar_msgs/RadarScan (azimuth in rad, REP 103)."""
    returns = [
        backend.new(
            'radar_msgs/msg/RadarReturn',
            range=float(t.range),
            azimuth=float(cfg.angle(t)),
            elevation=0.0,
            doppler_velocity=float(t.velocity),
            amplitude=float(t.power_db),
        )
        for t in cycle.targets
    ]
    return backend.new('radar_msgs/msg/RadarScan', header=header(backend, cycle.stamp, frame_id), returns=returns)


def cycle_messages(backend: MessageBackend, cycle: Cycle, cfg: ScanConfig, frame_id: str) -> list[tuple[str, Any]]:
    """(topic, message) of a closed cycle, as the node publishes them: the scan, then the targets."""
    return [
        (SCAN_TOPIC, scan_msg(backend, cycle, cfg, frame_id)),
        (TARGETS_TOPIC, targets_msg(backend, cycle, cfg, frame_id)),
    ]


def frame_msg(backend: MessageBackend, can_id: int, data: bytes, stamp: int, frame_id: str) -> Any:
    """One classic CAN frame as can_msgs/Frame."""
    payload = bytes(data[:8]).ljust(8, b'\0')
    return backend.new(
        'can_msgs/msg/Frame',
        header=header(backend, stamp, frame_id),
        id=int(can_id),
        is_rtr=False,
        is_extended=False,
        is_error=False,
        dlc=len(data[:8]),
        data=backend.array('uint8', payload),
    )


def frame_fields(msg: Any) -> tuple[int, bytes] | None:
    """(id, data) of a can_msgs/Frame of either runtime; None for RTR, extended or error frames."""
    if msg.is_rtr or msg.is_extended or msg.is_error:
        return None
    return int(msg.id), bytes(bytearray(msg.data))[: int(msg.dlc)]


def cycle_json(cycle: Cycle, cfg: ScanConfig) -> dict[str, Any]:
    """A cycle as a JSON-able dict (for ``--jsonl``): the targets and the scan."""
    scan = build_scan(cycle.targets, cfg)
    return {
        'stamp': cycle.stamp,
        'targets': [dict(vars(t), angle=cfg.angle(t)) for t in cycle.targets],
        'ranges': [None if math.isinf(r) else r for r in scan.ranges],
    }
