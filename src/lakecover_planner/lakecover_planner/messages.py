"""Plan → ROS messages (nav_msgs/Path, the datum as NavSatFix, diagnostics), for both runtimes."""

from __future__ import annotations

import itertools
import math
from typing import Any

from lakecover_common.backend import MessageBackend
from lakecover_common.gridmap import occupancy_grid_msg
from lakecover_common.messages import (
    DIAG_OK,
    DIAG_WARN,
    STATUS_FIX,
    Pose2D,
    diagnostic_array_msg,
    navsatfix_msg,
    path_msg,
)
from lakecover_planner.core.lines.plan import LinesPlan
from lakecover_planner.core.planner import Plan

DIAGNOSTIC_NAME = 'lakecover_planner: coverage plan'


def plan_poses(plan: Plan | LinesPlan) -> list[Pose2D]:
    """The route in the map frame: start (if any), stations in order with the pass points
    that keep it off land, back to the start if closed; each pose faces along the leg it
    starts, the last one keeps the heading of the leg that reached it."""
    xy = [(float(x), float(y)) for x, y in plan.map_route]
    yaws = [math.atan2(b[1] - a[1], b[0] - a[0]) for a, b in itertools.pairwise(xy)]
    yaws.append(yaws[-1] if yaws else 0.0)
    return [Pose2D(x, y, yaw) for (x, y), yaw in zip(xy, yaws, strict=False)]


def plan_path(backend: MessageBackend, plan: Plan | LinesPlan, stamp: int) -> Any:
    """The tour as nav_msgs/Path in the plan's frame."""
    return path_msg(backend, stamp, plan.options['frame_id'], plan_poses(plan))


def plan_navigable(backend: MessageBackend, plan: Plan | LinesPlan, stamp: int) -> Any:
    """Where the boat may go (nav_msgs/OccupancyGrid in the plan's frame: 0 water, 100 not)."""
    return occupancy_grid_msg(backend, stamp, plan.options['frame_id'], plan.navigable)


def plan_datum(backend: MessageBackend, plan: Plan | LinesPlan, stamp: int) -> Any | None:
    """The geodetic origin of the map frame as sensor_msgs/NavSatFix (None if unreferenced)."""
    if plan.datum is None:
        return None
    d = plan.datum
    return navsatfix_msg(
        backend,
        stamp,
        plan.options['frame_id'],
        latitude=d.latitude,
        longitude=d.longitude,
        altitude=d.altitude,
        status=STATUS_FIX,
    )


def plan_diagnostics(backend: MessageBackend, plan: Plan | LinesPlan, stamp: int) -> Any:
    """The coverage report as a diagnostic_msgs/DiagnosticArray: WARN if any cell is unseen or
    the plan has warnings, each of which is a ``warning N`` value."""
    rep = plan.report()
    warnings = rep.pop('warnings')
    level = DIAG_OK if plan.coverage.unseen_cells == 0 and not warnings else DIAG_WARN
    text = plan.summary()
    if warnings:
        text += f'; {len(warnings)} warning(s): {warnings[0]}'
    values = {k: (f'{v:.6g}' if isinstance(v, float) else v) for k, v in rep.items()}
    values.update({f'warning {i}': w for i, w in enumerate(warnings, start=1)})
    return diagnostic_array_msg(backend, stamp, [(DIAGNOSTIC_NAME, 'lakecover_planner', level, text, values)])
