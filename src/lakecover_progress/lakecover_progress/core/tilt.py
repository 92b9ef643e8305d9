"""Where a downward-looking sensor on a rolling, pitching boat looks.

The sensor looks along the boat's down axis (base_link −z, REP 103). With the boat's
orientation from the IMU (a quaternion of base_link in ENU, REP 145) that axis is
b = R·(0, 0, −1), and the middle of the footprint on a bed ``height`` m below the sensor
lies ``height · (b_x, b_y) / −b_z`` m east and north of the boat: 10° of roll over 10 m of
water moves it 1.76 m sideways, more than a metre-cell grid forgives.
"""

from __future__ import annotations

import math

MAX_TILT = math.radians(45.0)  # beyond this the cone grazes the bed: no footprint is counted


def down_axis(x: float, y: float, z: float, w: float) -> tuple[float, float, float]:
    """The boat's down axis in ENU for the unit quaternion (x, y, z, w)."""
    return -2.0 * (x * z + w * y), -2.0 * (y * z - w * x), -(1.0 - 2.0 * (x * x + y * y))


def footprint_shift(orientation: tuple[float, float, float, float], height: float) -> tuple[float, float] | None:
    """(east, north) m from the boat to the middle of its footprint ``height`` m below; None when
    the boat is tilted more than ``MAX_TILT``."""
    bx, by, bz = down_axis(*orientation)
    if -bz < math.cos(MAX_TILT):
        return None
    return height * bx / -bz, height * by / -bz
