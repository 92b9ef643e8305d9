"""Every boat node's parameter table, by node name: what a parameters file or a launch argument
is checked against (the tables the nodes declare their parameters from)."""

from __future__ import annotations

from dragonfly_radar_driver.core.pipeline import PARAMS as RADAR
from lakecover_bringup.core import preflight, recording
from lakecover_common.params import ParamSpec
from lakecover_planner.core.planner import PARAMS as PLANNER
from lakecover_progress.core.progress import NODE_PARAMS as PROGRESS_NODE
from lakecover_progress.core.progress import PARAMS as PROGRESS
from obstacle_monitor.core.monitor import PARAMS as MONITOR
from wit_gps_driver.core.pipeline import PARAMS as GPS

PREFLIGHT_SECTION = 'lakecover_preflight'  # the preflight's limits: a section, not a running node

TABLES: dict[str, tuple[ParamSpec, ...]] = {
    'lakecover_planner': PLANNER,
    'wit_gps_driver': GPS,
    'dragonfly_radar_driver': RADAR,
    'obstacle_monitor': MONITOR,
    'lakecover_progress': PROGRESS + PROGRESS_NODE,
    recording.NODE_NAME: recording.PARAMS,
    PREFLIGHT_SECTION: preflight.PARAMS,
}
