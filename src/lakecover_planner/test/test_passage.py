"""Route legs kept on navigable water: a wall with a gap, a wall without one, open water; the
grid graph under them, with and without cutting the corners of land."""

import itertools
import math

import numpy as np
import pytest
from scipy.sparse.csgraph import dijkstra

from lakecover_common.errors import LakecoverError
from lakecover_planner.core.bathymetry import Bathymetry
from lakecover_planner.core.passage import grid_graph, leg_is_clear, water_route
from lakecover_planner.core.survey import make_survey


def walled(gap: bool):
    """30 m × 30 m, 5 m deep, 1 m cells, a land wall over x ∈ [15, 16] m from the south
    shore up to y = 25 m (to the north shore when there is no gap)."""
    depth = np.full((30, 30), 5.0)
    depth[5 if gap else 0 :, 15] = np.nan  # row 0 is the north edge (y = 29.5 m)
    return make_survey(Bathymetry(depth, 0.5, 29.5, 1.0, -1.0, None, 'walled'), half_angle_deg=30.0)


def test_open_water_leaves_the_route_alone():
    survey = walled(gap=True)
    pts = np.array([[2.5, 2.5], [10.5, 20.5], [3.5, 27.5]])
    route = water_route(survey, pts, np.ones(3, dtype=bool))
    assert np.array_equal(route.xy, pts) and route.is_station.all()


def test_a_leg_through_the_wall_goes_round_its_end():
    survey = walled(gap=True)
    a, b = np.array([5.5, 5.5]), np.array([25.5, 5.5])
    assert not leg_is_clear(survey, survey.navigable, a, b)
    route = water_route(survey, np.array([a, b]), np.array([True, True]))
    assert np.array_equal(route.xy[0], a) and np.array_equal(route.xy[-1], b)
    assert route.is_station.tolist() == [True] + [False] * (len(route.xy) - 2) + [True]
    for p, q in itertools.pairwise(route.xy):
        assert leg_is_clear(survey, survey.navigable, p, q)
    assert (route.xy[1:-1, 1] >= 24.5).all()  # the pass points are in the gap
    # Taut round the wall's end corners (15, 25) and (16, 25): 2·√(9.5² + 19.5²) + 1 m; the
    # path keeps to cell centres, so it may be a little longer.
    shortest = 2 * math.hypot(9.5, 19.5) + 1.0
    assert shortest <= route.length <= shortest + 2.0


def test_separate_basins_are_a_clear_error():
    survey = walled(gap=False)
    with pytest.raises(LakecoverError, match='no route over navigable water'):
        water_route(survey, np.array([[5.5, 5.5], [25.5, 5.5]]), np.array([True, True]))


def test_a_dock_on_the_shore_may_start_the_route():
    survey = walled(gap=True)
    dock = np.array([15.5, 2.5])  # on the wall
    route = water_route(survey, np.array([dock, [10.5, 2.5]]), np.array([False, True]))
    assert np.array_equal(route.xy, [dock, [10.5, 2.5]])


def test_the_grid_graph_cuts_a_corner_of_land_only_when_asked():
    """Two water cells touching at a corner of two land cells (cells 2 m × 1 m): no step
    between them, or one diagonal step of √5 m with ``cut_corners``; in an open 3 × 3 pond the
    far corners are 2 diagonal steps apart either way."""
    pinch = np.array([[True, False], [False, True]])
    index, graph = grid_graph(pinch, 2.0, 1.0)
    assert index.tolist() == [[0, -1], [-1, 1]] and graph.nnz == 0
    _, graph = grid_graph(pinch, 2.0, 1.0, cut_corners=True)
    assert dijkstra(graph, directed=False, indices=0)[1] == pytest.approx(math.sqrt(5.0))
    for cut in (False, True):
        index, graph = grid_graph(np.ones((3, 3), dtype=bool), 2.0, 1.0, cut_corners=cut)
        assert graph.nnz == 20  # 12 orthogonal and 8 diagonal neighbour pairs, each once
        assert dijkstra(graph, directed=False, indices=0)[index[2, 2]] == pytest.approx(2 * math.sqrt(5.0))
