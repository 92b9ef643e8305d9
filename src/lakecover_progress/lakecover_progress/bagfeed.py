"""A recorded drive, fed to :class:`Progress` in time order.

A bag with decoded topics (``/gps/fix``, ``/imu/data``, the planner's path and datum, the
monitor's safe path) is read as it is; a bag of raw sensor data (``/gps/raw``,
``/radar/can_frames``, as the simulator and the boat's recorder write it) goes through
``lakecover-replay``'s pipeline first.
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
from typing import Any

from lakecover_common.bag import BagMessage, bag_topics, read_bag
from lakecover_common.messages import fix_fields, imu_orientation, path_poses
from lakecover_progress.core.progress import Progress
from lakecover_progress.messages import DATUM_TOPIC, FIX_TOPIC, IMU_TOPIC, PATH_TOPIC, SAFE_TOPIC
from lakecover_sim.replay import PipelineReplay
from wit_gps_driver.messages import RAW_TOPIC

INPUTS = (FIX_TOPIC, IMU_TOPIC, PATH_TOPIC, DATUM_TOPIC, SAFE_TOPIC)


def drive_messages(bag: Path, replay_params: dict[str, dict[str, Any]] | None = None) -> Iterator[BagMessage]:
    """The progress inputs of a bag in receive-time order, decoding raw sensor data if need be."""
    topics = bag_topics(bag)
    if FIX_TOPIC in topics or RAW_TOPIC not in topics:
        yield from read_bag(bag, INPUTS)
        return
    for out in PipelineReplay(replay_params or {}).run(bag):
        if out.topic in INPUTS:
            yield BagMessage(out.topic, out.msg.__msgtype__, out.stamp, out.msg)


def apply(progress: Progress, m: BagMessage) -> None:
    """Feed one input message to the progress."""
    if m.topic == FIX_TOPIC:
        progress.on_fix(*fix_fields(m.msg))
    elif m.topic == IMU_TOPIC:
        progress.on_imu(*imu_orientation(m.msg))
    elif m.topic == DATUM_TOPIC:
        progress.on_datum(m.msg.latitude, m.msg.longitude, m.msg.altitude)
    elif m.topic == PATH_TOPIC:
        progress.on_path(path_poses(m.msg))
    elif m.topic == SAFE_TOPIC:
        progress.on_safe_path(path_poses(m.msg))
