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
    BoatNode('lakecover_progress', 'progress', 'lakecover_progress'),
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


@dataclass(frozen=True)
class RemapSwitch:
    """A true/false launch argument that, when true, remaps topic ``source`` of node ``node`` to ``target``."""

    name: str
    node: str
    source: str
    target: str
    description: str


# Off by default: a replan is shown, not driven, unless the operator chose it. A restarted
# progress node carries on from its state_file (jetyak.yaml sets one) with the same plan, but a
# boat that waits near a later station on its way to the start still has the ones before it
# skipped and dropped from the remainder, and the preflight judges the plan, not the remainder.
FOLLOW_REMAINING = RemapSwitch(
    'follow_remaining',
    'obstacle_monitor',
    'lakecover/path',
    'lakecover/path_remaining',
    "true: the obstacle monitor follows the progress node's remainder (replans included) instead of the plan",
)
_TRUE, _FALSE = ('true', '1'), ('false', '0')


def remappings(node: str, follow_remaining: str) -> list[tuple[str, str]]:
    """Topic remappings of ``node`` for the ``follow_remaining`` launch argument (true/false or
    1/0, any case, as launch conditions read them)."""
    value = follow_remaining.strip().lower()
    if value not in _TRUE + _FALSE:
        raise ValueError(f"{FOLLOW_REMAINING.name} must be true or false, not '{follow_remaining}'")
    if value in _TRUE and node == FOLLOW_REMAINING.node:
        return [(FOLLOW_REMAINING.source, FOLLOW_REMAINING.target)]
    return []
