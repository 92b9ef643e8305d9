"""The boat's pose in ``map`` (ENU at the planner's datum) from GPS fixes and IMU/GPS heading."""

from __future__ import annotations

import math
from dataclasses import dataclass

from lakecover_common.geodesy import Datum, EnuFrame
from lakecover_common.messages import Pose2D

NS = 1_000_000_000


@dataclass
class PoseTracker:
    """Latest valid fix → (x, y); heading from the IMU's ENU yaw, else from GPS velocity."""

    pose_timeout_s: float = 2.0
    heading_timeout_s: float = 1.0
    min_speed_for_course: float = 0.5  # m/s
    frame: EnuFrame | None = None
    _xy: tuple[float, float] | None = None
    _fix_stamp: int | None = None
    _imu_yaw: float | None = None
    _imu_stamp: int | None = None
    _vel_yaw: float | None = None
    _vel_stamp: int | None = None

    def set_datum(self, datum: Datum) -> None:
        if self.frame is None or self.frame.datum != datum:
            self.frame = EnuFrame(datum)

    def on_fix(self, stamp: int, latitude: float, longitude: float, valid: bool) -> None:
        if self.frame is None or not valid or not (math.isfinite(latitude) and math.isfinite(longitude)):
            return
        e, n, _ = self.frame.to_enu(longitude, latitude, 0.0)
        self._xy, self._fix_stamp = (float(e), float(n)), stamp

    def on_imu_yaw(self, stamp: int, yaw: float) -> None:
        self._imu_yaw, self._imu_stamp = yaw, stamp

    def on_velocity(self, stamp: int, east: float, north: float) -> None:
        if math.hypot(east, north) >= self.min_speed_for_course:
            self._vel_yaw, self._vel_stamp = math.atan2(north, east), stamp

    def pose(self, now: int) -> Pose2D | None:
        """The pose at ``now`` (ns), or None when no valid fix is younger than the timeout."""
        if self._xy is None or self._fix_stamp is None or now - self._fix_stamp > self.pose_timeout_s * NS:
            return None
        yaw = None
        if self._imu_stamp is not None and now - self._imu_stamp <= self.heading_timeout_s * NS:
            yaw = self._imu_yaw
        elif self._vel_stamp is not None and now - self._vel_stamp <= self.heading_timeout_s * NS:
            yaw = self._vel_yaw
        if yaw is None:
            return None
        return Pose2D(self._xy[0], self._xy[1], float(yaw))
