"""The nodes the whole-boat launch starts, and the launch arguments that override their parameters.

Plain data (no ROS, no heavy imports), so the launch file, the preflight and the tests share it.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass


@dataclass(frozen=True)
class BoatNode:
    """One node of the boat: ``ros2 run PACKAGE EXECUTABLE`` named NAME (its section in jetyak.yaml)."""

    package: str
    executable: str
    name: str


NODES: tuple[BoatNode, ...] = (
    BoatNode('lakecover_planner', 'plan', 'lakecover_planner'),
    BoatNode('wit_gps_driver', 'driver', 'wit_gps_driver'),
    BoatNode('dragonfly_radar_driver', 'driver', 'dragonfly_radar_driver'),
    BoatNode('obstacle_monitor', 'monitor', 'obstacle_monitor'),
    BoatNode('lakecover_bringup', 'recorder', 'lakecover_recorder'),
)


@dataclass(frozen=True)
class LaunchArgument:
    """A launch argument that, when given (non-empty), sets ``parameter`` of node ``node``."""

    name: str
    node: str
    parameter: str
    description: str


DEVICE_ARGUMENTS: tuple[LaunchArgument, ...] = (
    LaunchArgument('gps_port', 'wit_gps_driver', 'port', 'serial device of the WIT GPS/IMU (e.g. /dev/jetyak/gps)'),
    LaunchArgument(
        'can_interface', 'dragonfly_radar_driver', 'interface', 'python-can interface of the radar bus (socketcan, ...)'
    ),
    LaunchArgument('can_channel', 'dragonfly_radar_driver', 'channel', 'CAN channel of the radar (e.g. can0)'),
    LaunchArgument('bag_folder', 'lakecover_recorder', 'folder', 'directory the drive bags are recorded into'),
)


def overrides(given: Mapping[str, str]) -> dict[str, dict[str, str]]:
    """Per node name, the parameters set by the non-empty launch arguments in ``given``
    (an empty argument leaves the parameters file's value)."""
    out: dict[str, dict[str, str]] = {}
    for arg in DEVICE_ARGUMENTS:
        value = given.get(arg.name, '')
        if value:
            out.setdefault(arg.node, {})[arg.parameter] = value
    return out
