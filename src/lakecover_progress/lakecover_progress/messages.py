"""Progress → ROS messages (seen grid, progress text, remaining path, diagnostics), for both runtimes."""

from __future__ import annotations

import json
from typing import Any

from lakecover_common.backend import MessageBackend
from lakecover_common.gridmap import grid_values_msg
from lakecover_common.messages import DIAG_OK, DIAG_WARN, diagnostic_array_msg, path_msg
from lakecover_progress.core.mapgrid import MapGrid
from lakecover_progress.core.progress import Progress, Summary

FIX_TOPIC = '/gps/fix'
IMU_TOPIC = '/imu/data'
PATH_TOPIC = '/lakecover/path'
DATUM_TOPIC = '/lakecover/datum'
SAFE_TOPIC = '/lakecover/path_safe'
SEEN_TOPIC = '/lakecover/seen'
PROGRESS_TOPIC = '/lakecover/progress'
REMAINING_TOPIC = '/lakecover/path_remaining'
DIAGNOSTIC_NAME = 'lakecover_progress: coverage progress'


def seen_msg(backend: MessageBackend, progress: Progress, grid: MapGrid, stamp: int, frame_id: str) -> Any:
    """The seen-count grid (nav_msgs/OccupancyGrid in the map frame: times seen, −1 no lakebed)."""
    values = grid.values(progress.counts, progress.survey.surveyed)
    return grid_values_msg(backend, stamp, frame_id, (grid.origin_x, grid.origin_y), grid.resolution, values)


def progress_text(progress: Progress) -> str:
    """The summary as one JSON line (rounded), for the std_msgs/String topic."""
    s = progress.summary().as_dict()
    return json.dumps({k: round(v, 6) if isinstance(v, float) else v for k, v in s.items()}, sort_keys=True)


def progress_msg(backend: MessageBackend, progress: Progress) -> Any:
    return backend.new('std_msgs/msg/String', data=progress_text(progress))


def remaining_msg(backend: MessageBackend, progress: Progress, stamp: int, frame_id: str) -> Any:
    """What is left of the path followed (nav_msgs/Path in the map frame)."""
    return path_msg(backend, stamp, frame_id, progress.remaining())


def diagnostics_status(s: Summary) -> tuple[str, str, int, str, dict[str, Any]]:
    """The summary as one diagnostic status (name, hardware id, level, message, values): OK while
    nothing is skipped, WARN once something is."""
    level = DIAG_OK if s.skipped == 0 else DIAG_WARN
    text = (
        f'{100 * s.fraction_seen:.1f} % seen, {s.visited} stations visited, {s.skipped} skipped, '
        f'{s.remaining_time_s / 60:.1f} min left'
    )
    values = {k: (f'{v:.6g}' if isinstance(v, float) else v) for k, v in s.as_dict().items()}
    return DIAGNOSTIC_NAME, 'lakecover_progress', level, text, values


def diagnostics_msg(backend: MessageBackend, progress: Progress, stamp: int) -> Any:
    """The progress node's /diagnostics message."""
    return diagnostic_array_msg(backend, stamp, [diagnostics_status(progress.summary())])
