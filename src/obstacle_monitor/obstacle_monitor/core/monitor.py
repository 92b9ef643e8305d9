"""The monitor: pose + obstacle map + rerouting, and the emergency-stop test.

One object serves the node and the bag replay: feed it messages' contents in time order and
publish what it returns.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from lakecover_common.errors import LakecoverError
from lakecover_common.geodesy import Datum
from lakecover_common.gridmap import WaterGrid
from lakecover_common.messages import Pose2D
from lakecover_common.params import ParamSpec, validate
from obstacle_monitor.core.obstacles import Obstacle, ObstacleMap, RadarMount, scan_points
from obstacle_monitor.core.pose import PoseTracker
from obstacle_monitor.core.reroute import Reroute, reroute

PARAMS: tuple[ParamSpec, ...] = (
    ParamSpec('clearance', 5.0, 'distance kept from every obstacle (m)', low=0.0, high=200.0, open_low=True),
    ParamSpec('stop_distance', 8.0, 'an obstacle nearer than this ahead raises the stop flag (m)', low=0.0, high=500.0),
    ParamSpec(
        'stop_half_angle', math.radians(30.0), 'half-width of "ahead" for the stop flag (rad)', low=0.0, high=math.pi
    ),
    ParamSpec('pose_timeout', 2.0, 'no valid fix for this long (s): hold the path and report', low=0.1, high=60.0),
    ParamSpec('radar_x', 0.0, 'radar position forward of the GPS antenna (m)', low=-50.0, high=50.0),
    ParamSpec('radar_y', 0.0, 'radar position left of the GPS antenna (m)', low=-50.0, high=50.0),
    ParamSpec('radar_yaw', 0.0, 'radar yaw relative to the boat (rad)', low=-math.pi, high=math.pi),
    ParamSpec('cell', 1.0, 'obstacle map cell size (m)', low=0.1, high=20.0),
    ParamSpec('confirm_scans', 3, 'scans that must see a cell before it counts', low=1, high=100),
    ParamSpec('confirm_window', 1.0, 'those scans must fall within this many seconds', low=0.05, high=60.0),
    ParamSpec('forget_time', 3.0, 'a cell not seen for this long is forgotten (s)', low=0.1, high=600.0),
    ParamSpec(
        'max_range', 80.0, 'radar returns farther than this are ignored (m)', low=0.0, high=327.67, open_low=True
    ),
    ParamSpec('base_frame', 'base_link', 'the boat frame published on /tf (origin at the GPS antenna)'),
    ParamSpec('radar_frame', 'radar_link', "the radar's frame (the driver's frame_id), placed by radar_x/y/yaw"),
)


@dataclass(frozen=True)
class ScanData:
    """The parts of a LaserScan the monitor uses."""

    stamp: int
    angle_min: float
    angle_increment: float
    range_min: float
    range_max: float
    ranges: Sequence[float]


@dataclass(frozen=True)
class Update:
    """What one scan changed: the new safe path (None if unchanged), the stop flag, state."""

    path_safe: list[Pose2D] | None
    stop: bool
    pose_stale: bool
    obstacles: list[Obstacle]
    skipped: list[int]
    pose: Pose2D | None = None  # the boat's pose in map at the scan, if known


@dataclass
class Monitor:
    options: dict[str, Any]
    tracker: PoseTracker = field(init=False)
    map: ObstacleMap = field(init=False)
    mount: RadarMount = field(init=False)
    path: list[Pose2D] = field(default_factory=list)
    safe: list[Pose2D] = field(default_factory=list)
    result: Reroute = field(default_factory=lambda: Reroute([], [], ()))
    _xy: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    _obstacles: list[Obstacle] = field(default_factory=list)
    water: WaterGrid | None = None  # the planner's navigable grid, once received
    stale_scans: int = 0

    def __post_init__(self) -> None:
        o = self.options
        self.tracker = PoseTracker(pose_timeout_s=o['pose_timeout'])
        self.map = ObstacleMap(o['cell'], o['confirm_scans'], o['confirm_window'], o['forget_time'])
        self.mount = RadarMount(o['radar_x'], o['radar_y'], o['radar_yaw'])

    @classmethod
    def from_params(cls, values: Mapping[str, Any]) -> Monitor:
        return cls(validate(PARAMS, values))

    def on_datum(self, latitude: float, longitude: float, altitude: float) -> None:
        if not (math.isfinite(latitude) and math.isfinite(longitude)):
            raise LakecoverError('the datum has no position')
        self.tracker.set_datum(Datum(latitude, longitude, altitude if math.isfinite(altitude) else 0.0))

    def on_path(self, poses: Sequence[Pose2D]) -> list[Pose2D]:
        """A new plan: returns the safe path for it (rerouted around what is known now)."""
        self.path = list(poses)
        self._xy = np.array([(p.x, p.y) for p in self.path], dtype=np.float64).reshape(-1, 2)
        self._obstacles = self.map.obstacles()
        self.result = self._reroute(self._obstacles)
        self.safe = self.result.poses
        return self.safe

    def on_water(self, grid: WaterGrid) -> list[Pose2D] | None:
        """The planner's navigable grid: detours keep to it from now on. Returns the safe path
        when that changes it."""
        self.water = grid
        if not self.path:
            return None
        result = self._reroute(self._obstacles)
        changed = not result.same_as(self.result)
        self.result, self.safe = result, result.poses
        return self.safe if changed else None

    def on_scan(self, scan: ScanData) -> Update:
        pose = self.tracker.pose(scan.stamp)
        if pose is None:
            self.stale_scans += 1
            self.map.expire(scan.stamp)
            return Update(None, False, True, self.map.obstacles(), self.result.skipped)
        rmax = min(scan.range_max, self.options['max_range'])
        points = scan_points(pose, self.mount, scan.angle_min, scan.angle_increment, scan.ranges, scan.range_min, rmax)
        self.map.add_scan(scan.stamp, points)
        obstacles = self.map.obstacles()
        changed = None
        if self.path and obstacles != self._obstacles:
            self._obstacles = obstacles
            result = self._reroute(obstacles)
            if not result.same_as(self.result):
                self.result, self.safe = result, result.poses
                changed = self.safe
        return Update(changed, self.stop_needed(pose, obstacles), False, obstacles, self.result.skipped, pose)

    def _reroute(self, obstacles: Sequence[Obstacle]) -> Reroute:
        return reroute(self.path, obstacles, self.options['clearance'], self._xy, self.water)

    def status(self, update: Update) -> tuple[bool, str, dict[str, object]]:
        """(healthy?, one-line text, key values) for diagnostics after ``update``."""
        values: dict[str, object] = {
            'pose_stale': update.pose_stale,
            'obstacles': len(update.obstacles),
            'stop': update.stop,
            'path_poses': len(self.path),
            'safe_poses': len(self.safe),
            'skipped_stations': len(self.result.skipped),
            'scans_without_pose': self.stale_scans,
            'water_grid': self.water is not None,
            'detours_over_land': len(self.result.landlocked),
        }
        if update.pose_stale:
            return False, 'pose stale: holding the path', values
        if self.result.landlocked:
            return False, f'{len(self.result.landlocked)} detours find no water side and cross land', values
        return True, f'{len(update.obstacles)} obstacles, {len(self.result.skipped)} stations skipped', values

    def stop_needed(self, pose: Pose2D, obstacles: Sequence[Obstacle]) -> bool:
        """An obstacle's edge within stop_distance and within stop_half_angle of the heading."""
        for o in obstacles:
            d = math.hypot(o.x - pose.x, o.y - pose.y)
            bearing = math.atan2(o.y - pose.y, o.x - pose.x) - pose.yaw
            off = abs(math.atan2(math.sin(bearing), math.cos(bearing)))
            if d - o.radius < self.options['stop_distance'] and off <= self.options['stop_half_angle']:
                return True
        return False
