"""The navigable-water grid: cell lookup, leg checks, and the OccupancyGrid round trip."""

import numpy as np
import pytest

from lakecover_common.backend import RosbagsBackend
from lakecover_common.errors import LakecoverError
from lakecover_common.gridmap import WaterGrid, occupancy_grid_msg, water_grid
from lakecover_common.types import typestore

# 3 rows (north up) × 4 columns of 2 m from (10, 20); a land cell at row 1, column 2.
WATER = np.ones((3, 4), dtype=bool)
WATER[1, 2] = False
GRID = WaterGrid(10.0, 20.0, 2.0, WATER)


def test_cells_by_hand():
    x = np.array([11.0, 15.0, 15.9, 17.9, 9.9, 18.1])
    y = np.array([21.0, 23.0, 22.1, 25.9, 21.0, 21.0])
    # (row 0, col 0) water; (1, 2) land; (1, 2) land; (2, 3) water; off west; off east
    assert GRID.over_water(x, y).tolist() == [True, False, False, True, False, False]


def test_legs():
    assert GRID.leg_is_clear((11.0, 21.0), (17.0, 21.0))  # along row 0
    assert not GRID.leg_is_clear((11.0, 23.0), (17.0, 23.0))  # through the land cell
    assert not GRID.leg_is_clear((11.0, 21.0), (11.0, 27.0))  # off the north edge


def test_occupancy_grid_round_trip():
    msg = occupancy_grid_msg(RosbagsBackend(typestore()), 5, 'map', GRID)
    assert (msg.info.width, msg.info.height, msg.info.resolution) == (4, 3, 2.0)
    assert msg.data.tolist() == [0, 0, 0, 0, 0, 0, 100, 0, 0, 0, 0, 0]  # row-major from the origin
    back = water_grid(msg)
    assert (back.origin_x, back.origin_y, back.resolution) == (10.0, 20.0, 2.0)
    assert np.array_equal(back.water, WATER)


def test_unknown_cells_are_not_water_and_rotation_is_refused():
    msg = occupancy_grid_msg(RosbagsBackend(typestore()), 5, 'map', GRID)
    msg.data[0] = -1
    assert not water_grid(msg).water[0, 0]
    msg.info.origin.orientation.z = 0.5
    with pytest.raises(LakecoverError, match='rotated'):
        water_grid(msg)
