"""A simulated drive as a rosbag2 MCAP bag: what the boat's sensors and the planner publish.

Topics: ``/lakecover/path``, ``/lakecover/datum``, ``/lakecover/navigable`` (latched, at the
start), ``/gps/raw`` (std_msgs/UInt8MultiArray, one per serial read, as wit_gps_driver
publishes it with ``publish_raw``) and ``/radar/can_frames`` (can_msgs/Frame, as
dragonfly_radar_driver publishes them with ``publish_frames``), all built with the
packages' own message builders.
"""

from __future__ import annotations

import heapq
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from dragonfly_radar_driver.messages import FRAMES_TOPIC, frame_msg
from lakecover_common.backend import RosbagsBackend
from lakecover_common.bag import BagWriter, QosName
from lakecover_common.types import typestore
from lakecover_sim.core.radar import frame_stamps
from lakecover_sim.run import RADAR_FRAME_ID, Drive
from wit_gps_driver.messages import RAW_TOPIC, raw_message


def drive_messages(drive: Drive) -> Iterator[tuple[int, str, Any, QosName]]:
    """(stamp, topic, message, QoS) of the drive in receive-time order (ties: plan, GPS, radar),
    the order the closed loop fed them to the pipeline."""
    b = RosbagsBackend(typestore())
    for topic, msg in drive.planner:
        yield drive.scenario.t0_ns, topic, msg, 'latched'
    gps = ((stamp, 0, i, RAW_TOPIC, data) for i, (stamp, data) in enumerate(drive.wit))
    frames = (
        (stamp, 1, i, FRAMES_TOPIC, frame)
        for i, (start, cycle) in enumerate(drive.radar)
        for stamp, frame in zip(frame_stamps(start, cycle), cycle, strict=True)
    )
    for stamp, source, _i, topic, item in heapq.merge(gps, frames):
        if source == 0:
            yield stamp, topic, raw_message(b, item), 'sensor'
        else:
            yield stamp, topic, frame_msg(b, item[0], item[1], stamp, RADAR_FRAME_ID), 'sensor'


def write_drive_bag(drive: Drive, path: str | Path, *, compress: bool = False) -> Path:
    """Write the drive's bag to ``path`` (a new directory)."""
    path = Path(path)
    with BagWriter(path, compress=compress) as bag:
        for stamp, topic, msg, qos in drive_messages(drive):
            bag.write(topic, msg, stamp, qos)
    return path
