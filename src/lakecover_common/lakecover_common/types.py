"""The rosbags typestore every package uses: ROS 2 Jazzy plus the few types it lacks."""

from __future__ import annotations

from functools import cache

from rosbags.typesys import Stores, get_types_from_msg, get_typestore
from rosbags.typesys.store import Typestore

# Definitions as published by ros-perception/radar_msgs and ros-industrial/ros_canopen
# (Jazzy binaries ros-jazzy-radar-msgs, ros-jazzy-can-msgs), absent from rosbags' Jazzy store.
EXTRA_MSG_DEFINITIONS: dict[str, str] = {
    'radar_msgs/msg/RadarReturn': (
        'float32 range\nfloat32 azimuth\nfloat32 elevation\nfloat32 doppler_velocity\nfloat32 amplitude\n'
    ),
    'radar_msgs/msg/RadarScan': 'std_msgs/Header header\nradar_msgs/RadarReturn[] returns\n',
    'can_msgs/msg/Frame': (
        'std_msgs/Header header\nuint32 id\nbool is_rtr\nbool is_extended\nbool is_error\nuint8 dlc\nuint8[8] data\n'
    ),
}


@cache
def typestore() -> Typestore:
    """Jazzy typestore with :data:`EXTRA_MSG_DEFINITIONS` registered (built once)."""
    store = get_typestore(Stores.ROS2_JAZZY)
    for name, text in EXTRA_MSG_DEFINITIONS.items():
        store.register(get_types_from_msg(text, name))
    return store


# Interfaces the ROS 2 wheels on PyPI lack and scripts/build_ros_interfaces.sh builds for the tests:
# the two above, and these, whose definitions rosbags' Jazzy store already has.
BUILT_FROM_TYPESTORE: tuple[str, ...] = ('tf2_msgs/msg/TFMessage',)


def built_interface_definitions() -> dict[str, str]:
    """``{'pkg/msg/Name': definition}`` of every interface the build script makes."""
    store = typestore()
    found = dict(EXTRA_MSG_DEFINITIONS)
    for name in BUILT_FROM_TYPESTORE:
        text, _digest = store.generate_msgdef(name, ros_version=2)
        found[name] = text.split('\n' + '=' * 80)[0] + '\n'  # its own fields, not its dependencies'
    return found
