"""Go/no-go before a survey: what the live graph or a recorded bag shows, checked against limits.

ROS-free: :class:`Observations` is fed plain values (the live node and the bag reader convert
the messages through one function, :func:`lakecover_bringup.messages.observe`), then
:func:`run_checks` gives one :class:`Check` per question:

nodes      every boat node is up and its latest diagnostics are OK (and recent)
gps        a valid fix, recent, with enough satellites and a plausible HDOP
radar      radar scans arriving at their rate, the last one recent
path       the path loaded, its datum within ``max_datum_distance`` of the boat
reachable  the path's start reachable from the boat over navigable water
heading    the IMU heading agreeing with the GPS course while moving (SKIP when not moving)
disk       free space above the recorder's floor for the planned survey time at the recording rate
"""

from __future__ import annotations

import bisect
import math
import statistics
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy import ndimage

from lakecover_bringup.core.boat import NODES
from lakecover_bringup.core.recording import FREE_MB, MIN_FREE_MB, RATE_MB_PER_S
from lakecover_bringup.core.recording import NODE_NAME as RECORDER_NODE
from lakecover_common.geodesy import Datum, EnuFrame
from lakecover_common.gridmap import WaterGrid
from lakecover_common.messages import DIAG_ERROR, DIAG_OK, Pose2D
from lakecover_common.params import ParamSpec, validate

NS_PER_S = 1_000_000_000
LEVELS = {0: 'OK', 1: 'WARN', 2: 'ERROR', 3: 'STALE'}
PASS, FAIL, SKIP = 'PASS', 'FAIL', 'SKIP'
SURVEY_TIME_KEY = 'survey_time_s'  # in the planner's diagnostic values
SATELLITES_KEY = 'satellites'  # in the GPS driver's diagnostic values
GPS_NODE, PLANNER_NODE = 'wit_gps_driver', 'lakecover_planner'

PARAMS: tuple[ParamSpec, ...] = (
    ParamSpec('duration', 5.0, 'seconds to listen to the live graph', low=1.0, high=600.0),
    ParamSpec('min_satellites', 6, 'satellites needed for GO', low=0, high=64),
    ParamSpec('max_hdop', 2.5, 'largest horizontal DOP accepted', low=0.0, high=100.0, open_low=True),
    ParamSpec('fix_timeout', 2.0, 'the latest fix must be at most this old (s)', low=0.1, high=60.0),
    ParamSpec('diagnostics_timeout', 5.0, 'a node silent on /diagnostics for longer is down (s)', low=1.0, high=600.0),
    ParamSpec('min_radar_rate', 15.0, 'radar scans per second needed (the radar cycles at 20 Hz)', low=0.0, high=100.0),
    ParamSpec('radar_timeout', 1.0, 'the latest radar scan must be at most this old (s)', low=0.05, high=60.0),
    ParamSpec('max_datum_distance', 2000.0, 'farthest the boat may be from the path datum (m)', low=0.0, high=1e6),
    ParamSpec(
        'max_water_distance',
        10.0,
        'farthest the boat may be from navigable water, e.g. at the ramp (m)',
        low=0.0,
        high=1000.0,
    ),
    ParamSpec('min_speed', 0.5, 'speed over ground above which the heading is compared (m/s)', low=0.0, high=20.0),
    ParamSpec(
        'heading_tolerance_deg', 30.0, 'largest median IMU heading - GPS course difference (deg)', low=0.0, high=180.0
    ),
    ParamSpec(
        'heading_pair_window', 0.5, 'an IMU yaw and a GPS course pair up within this time (s)', low=0.01, high=10.0
    ),
    ParamSpec('min_heading_samples', 5, 'moving samples needed to judge the heading', low=1, high=10000),
    ParamSpec('disk_margin', 1.5, 'factor on the predicted recording volume', low=1.0, high=100.0),
)


@dataclass(frozen=True)
class Check:
    """One line of the verdict: check name, PASS/FAIL/SKIP, and why."""

    name: str
    status: str
    detail: str


@dataclass(frozen=True)
class Diagnostic:
    """The latest status of one diagnostic name."""

    name: str
    level: int
    message: str
    values: Mapping[str, str]
    stamp: int


@dataclass(frozen=True)
class Fix:
    """A GPS fix: stamp (ns), degrees, NavSatStatus, HDOP (None when the fix has no covariance)."""

    stamp: int
    latitude: float
    longitude: float
    status: int
    hdop: float | None


@dataclass
class Observations:
    """What was seen during the listening window (live) or in the bag."""

    first_ns: int | None = None
    last_ns: int | None = None
    node_names: set[str] | None = None  # live graph only
    diagnostics: dict[str, Diagnostic] = field(default_factory=dict)
    last_fix: Fix | None = None
    last_valid_fix: Fix | None = None
    scans: list[int] = field(default_factory=list)
    path: list[Pose2D] | None = None
    datum: Datum | None = None
    water: WaterGrid | None = None
    imu: list[tuple[int, float]] = field(default_factory=list)  # (stamp, ENU yaw rad)
    velocities: list[tuple[int, float, float]] = field(default_factory=list)  # (stamp, east, north m/s)

    def seen(self, stamp: int) -> None:
        """A message arrived at ``stamp`` ns (receive time): widens the window."""
        self.first_ns = stamp if self.first_ns is None else min(self.first_ns, stamp)
        self.last_ns = stamp if self.last_ns is None else max(self.last_ns, stamp)

    def on_diagnostic(self, d: Diagnostic) -> None:
        self.diagnostics[d.name] = d

    def on_fix(self, fix: Fix) -> None:
        self.last_fix = fix
        if fix.status >= 0 and math.isfinite(fix.latitude) and math.isfinite(fix.longitude):
            self.last_valid_fix = fix


def of_node(diagnostics: Iterable[Diagnostic], node: str) -> list[Diagnostic]:
    """The statuses a node publishes: named ``node`` or ``node: ...``."""
    return [d for d in diagnostics if d.name == node or d.name.startswith(node + ':')]


def _value(obs: Observations, node: str, key: str) -> str | None:
    for d in of_node(obs.diagnostics.values(), node):
        if key in d.values:
            return d.values[key]
    return None


def _float(text: str | None) -> float | None:
    try:
        return None if text is None else float(text)
    except ValueError:
        return None


def _age_s(obs: Observations, stamp: int) -> float:
    return ((obs.last_ns or stamp) - stamp) / NS_PER_S


def check_nodes(obs: Observations, o: Mapping[str, Any]) -> Check:
    problems = []
    for node in NODES:
        statuses = of_node(obs.diagnostics.values(), node.name)
        if obs.node_names is not None and node.name not in obs.node_names:
            problems.append(f'{node.name} not running')
        elif not statuses:
            problems.append(f'{node.name}: no diagnostics')
        for d in statuses:
            age = _age_s(obs, d.stamp)
            if age > o['diagnostics_timeout']:
                problems.append(f'{d.name}: silent for {age:.0f} s')
            elif d.level != DIAG_OK:
                problems.append(f'{d.name} {LEVELS.get(d.level, d.level)}: {d.message}')
    if problems:
        return Check('nodes', FAIL, '; '.join(problems))
    return Check('nodes', PASS, f'{len(NODES)} nodes up, diagnostics OK')


def check_gps(obs: Observations, o: Mapping[str, Any]) -> Check:
    fix = obs.last_fix
    if fix is None:
        return Check('gps', FAIL, 'no GPS fix message')
    problems = []
    if fix.status < 0:
        problems.append('no GPS fix (status NO_FIX)')
    age = _age_s(obs, fix.stamp)
    if age > o['fix_timeout']:
        problems.append(f'latest fix {age:.1f} s old')
    sats = _float(_value(obs, GPS_NODE, SATELLITES_KEY))
    if sats is None:
        problems.append('satellite count unknown')
    elif sats < o['min_satellites']:
        problems.append(f'{sats:.0f} satellites (need {o["min_satellites"]})')
    if fix.hdop is None:
        problems.append('HDOP unknown (fix without covariance)')
    elif not 0.0 < fix.hdop <= o['max_hdop']:
        problems.append(f'HDOP {fix.hdop:.1f} (limit {o["max_hdop"]})')
    if problems:
        return Check('gps', FAIL, '; '.join(problems))
    return Check('gps', PASS, f'fix, {sats:.0f} satellites, HDOP {fix.hdop:.1f}')


def check_radar(obs: Observations, o: Mapping[str, Any]) -> Check:
    scans = sorted(obs.scans)
    if len(scans) < 2:
        return Check('radar', FAIL, f'no radar cycles ({len(scans)} radar/scan messages)')
    rate = (len(scans) - 1) / ((scans[-1] - scans[0]) / NS_PER_S) if scans[-1] > scans[0] else math.inf
    age = _age_s(obs, scans[-1])
    if rate < o['min_radar_rate']:
        return Check('radar', FAIL, f'radar cycles at {rate:.1f} Hz (need {o["min_radar_rate"]:.0f} Hz)')
    if age > o['radar_timeout']:
        return Check('radar', FAIL, f'no radar cycle for the last {age:.1f} s')
    return Check('radar', PASS, f'radar cycles at {rate:.1f} Hz')


def _boat_xy(obs: Observations) -> tuple[float, float] | None:
    if obs.datum is None or obs.last_valid_fix is None:
        return None
    e, n, _ = EnuFrame(obs.datum).to_enu(obs.last_valid_fix.longitude, obs.last_valid_fix.latitude)
    return float(e), float(n)


def check_path(obs: Observations, o: Mapping[str, Any]) -> Check:
    if not obs.path:
        return Check('path', FAIL, 'no path loaded (lakecover/path)')
    if obs.datum is None:
        return Check('path', FAIL, 'no datum (lakecover/datum)')
    xy = _boat_xy(obs)
    if xy is None:
        return Check('path', FAIL, f'path of {len(obs.path)} poses, but no valid fix to place the boat')
    dist = math.hypot(*xy)
    if dist > o['max_datum_distance']:
        limit = o['max_datum_distance']
        return Check('path', FAIL, f'path datum {dist / 1000:.1f} km from the boat (limit {limit:.0f} m)')
    return Check('path', PASS, f'path of {len(obs.path)} poses, datum {dist:.0f} m from the boat')


def _cell(grid: WaterGrid, x: float, y: float) -> tuple[int, int] | None:
    row = math.floor((y - grid.origin_y) / grid.resolution)
    col = math.floor((x - grid.origin_x) / grid.resolution)
    rows, cols = grid.water.shape
    return (row, col) if 0 <= row < rows and 0 <= col < cols else None


def _nearest_water(grid: WaterGrid, x: float, y: float, radius: float) -> tuple[tuple[int, int], float] | None:
    """The water cell nearest (x, y) within ``radius`` m, and its centre's distance."""
    cells = np.argwhere(grid.water)
    if cells.size == 0:
        return None
    cx = grid.origin_x + (cells[:, 1] + 0.5) * grid.resolution
    cy = grid.origin_y + (cells[:, 0] + 0.5) * grid.resolution
    d = np.hypot(cx - x, cy - y)
    i = int(np.argmin(d))
    return ((int(cells[i, 0]), int(cells[i, 1])), float(d[i])) if d[i] <= radius else None


def check_reachable(obs: Observations, o: Mapping[str, Any]) -> Check:
    if obs.water is None:
        return Check('reachable', FAIL, 'no navigable grid (lakecover/navigable)')
    if not obs.path:
        return Check('reachable', FAIL, 'no path, so no start to reach')
    xy = _boat_xy(obs)
    if xy is None:
        return Check('reachable', FAIL, 'no valid fix and datum to place the boat')
    grid = obs.water
    here = _cell(grid, *xy)
    if here is None or not grid.water[here]:
        near = _nearest_water(grid, *xy, o['max_water_distance'])
        if near is None:
            return Check('reachable', FAIL, f'boat not within {o["max_water_distance"]:.0f} m of navigable water')
        here = near[0]
    start = obs.path[0]
    goal = _cell(grid, start.x, start.y)
    if goal is None or not grid.water[goal]:
        return Check('reachable', FAIL, 'the path starts off navigable water')
    # 4-connected regions: the planner's 8-connected passages never cut a land corner, which
    # makes them reach exactly the cells a 4-connected walk reaches
    labels, _ = ndimage.label(grid.water)
    dist = math.hypot(start.x - xy[0], start.y - xy[1])
    if labels[here] != labels[goal]:
        return Check('reachable', FAIL, f'start {dist:.0f} m away is not reachable over navigable water')
    return Check('reachable', PASS, f'start {dist:.0f} m away, reachable over navigable water')


def _wrap(a: float) -> float:
    return math.atan2(math.sin(a), math.cos(a))


def check_heading(obs: Observations, o: Mapping[str, Any]) -> Check:
    imu = sorted(obs.imu)
    stamps = [s for s, _ in imu]
    window = o['heading_pair_window'] * NS_PER_S
    diffs = []
    for stamp, east, north in obs.velocities:
        if math.hypot(east, north) < o['min_speed'] or not stamps:
            continue
        i = bisect.bisect_left(stamps, stamp)
        near = min((j for j in (i - 1, i) if 0 <= j < len(stamps)), key=lambda j: abs(stamps[j] - stamp))
        if abs(stamps[near] - stamp) <= window:
            diffs.append(abs(_wrap(imu[near][1] - math.atan2(north, east))))
    if len(diffs) < o['min_heading_samples']:
        if not imu:
            return Check('heading', FAIL, 'no IMU orientation (imu/data)')
        return Check('heading', SKIP, f'not moving (under {o["min_speed"]} m/s): heading not compared with the course')
    median = math.degrees(statistics.median(diffs))
    if median > o['heading_tolerance_deg']:
        return Check(
            'heading', FAIL, f'IMU heading {median:.0f} deg off the GPS course (limit {o["heading_tolerance_deg"]:.0f})'
        )
    return Check('heading', PASS, f'IMU heading within {median:.0f} deg of the GPS course ({len(diffs)} samples)')


def check_disk(obs: Observations, o: Mapping[str, Any]) -> Check:
    rec = of_node(obs.diagnostics.values(), RECORDER_NODE)
    if not rec:
        return Check('disk', FAIL, 'no recorder diagnostics: free space unknown')
    if any(d.level >= DIAG_ERROR for d in rec):
        return Check('disk', FAIL, '; '.join(d.message for d in rec if d.level >= DIAG_ERROR))
    free, floor = _float(_value(obs, RECORDER_NODE, FREE_MB)), _float(_value(obs, RECORDER_NODE, MIN_FREE_MB))
    rate = _float(_value(obs, RECORDER_NODE, RATE_MB_PER_S))
    survey_s = _float(_value(obs, PLANNER_NODE, SURVEY_TIME_KEY))
    if free is None or floor is None or rate is None:
        return Check('disk', FAIL, 'free space or recording rate unknown')
    if survey_s is None:
        return Check('disk', FAIL, 'planned survey time unknown (no planner report)')
    need = rate * survey_s * o['disk_margin']
    text = f'{need / 1000:.1f} GB for {survey_s / 3600:.1f} h at {rate:.2f} MB/s, {(free - floor) / 1000:.1f} GB free'
    if free - floor < need:
        return Check('disk', FAIL, f'disk nearly full: {text} above the {floor / 1000:.1f} GB floor')
    return Check('disk', PASS, text)


CHECKS = (check_nodes, check_gps, check_radar, check_path, check_reachable, check_heading, check_disk)


def options(values: Mapping[str, Any]) -> dict[str, Any]:
    """Checked preflight options (table defaults overlaid with ``values``)."""
    return validate(PARAMS, values)


def run_checks(obs: Observations, opts: Mapping[str, Any]) -> list[Check]:
    """Every check, in the order of the module docstring."""
    return [check(obs, opts) for check in CHECKS]


def verdict(checks: Sequence[Check]) -> str:
    """GO when no check failed, else NO-GO."""
    return 'NO-GO' if any(c.status == FAIL for c in checks) else 'GO'


def report(checks: Sequence[Check]) -> str:
    """One line per check, then the verdict."""
    lines = [f'{c.status:<4}  {c.name:<9}  {c.detail}' for c in checks]
    return '\n'.join([*lines, verdict(checks)])
