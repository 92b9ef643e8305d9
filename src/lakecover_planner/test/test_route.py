"""Tour ordering: permutations, open/closed, start first, quality against a long run."""

import numpy as np
import pytest

from lakecover_common.errors import LakecoverError
from lakecover_planner.core.route import order_stations, route_length


def test_square_corners_exact():
    pts = np.array([[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]])
    closed = order_stations(pts, closed=True)
    assert closed.length == pytest.approx(4.0)
    opened = order_stations(pts)
    assert opened.length == pytest.approx(3.0)


def test_start_is_first_and_open_route_does_not_return():
    pts = np.array([[float(i), 0.0] for i in range(1, 11)])
    tour = order_stations(pts, start=(0.0, 0.0))
    assert tour.order.tolist() == list(range(10))
    assert tour.length == pytest.approx(10.0)
    back = order_stations(pts, start=(0.0, 0.0), closed=True)
    assert back.length == pytest.approx(20.0)


@pytest.mark.parametrize('solver', ['fast-tsp', 'python-tsp'])
def test_permutation(solver):
    pts = np.random.default_rng(3).random((60, 2))
    tour = order_stations(pts, start=(0.5, 0.5), solver=solver, budget_s=1.0)
    assert sorted(tour.order.tolist()) == list(range(60))
    assert tour.length == pytest.approx(route_length(pts[tour.order], (0.5, 0.5), False))


def test_within_five_percent_of_a_long_run():
    pts = np.random.default_rng(7).random((400, 2)) * 1000.0
    quick = order_stations(pts, start=(0.0, 0.0))
    reference = order_stations(pts, start=(0.0, 0.0), budget_s=20.0)
    assert quick.length <= 1.05 * reference.length
    # and far better than visiting in the given order
    assert quick.length < 0.2 * route_length(pts, (0.0, 0.0), False)


def test_unknown_solver():
    with pytest.raises(LakecoverError, match='unknown route solver'):
        order_stations(np.zeros((3, 2)), solver='nope')


def test_very_large_sets_get_a_strip_order():
    from lakecover_planner.core.route import MAX_MATRIX_STATIONS

    side = int(np.ceil(np.sqrt(MAX_MATRIX_STATIONS + 1)))
    gx, gy = np.meshgrid(np.arange(side, dtype=float), np.arange(side, dtype=float))
    pts = np.column_stack([gx.ravel(), gy.ravel()])
    tour = order_stations(pts, start=(0.0, 0.0))
    assert sorted(tour.order.tolist()) == list(range(len(pts)))
    # strips two rows wide on a unit grid: well under twice the n − 1 unit steps
    assert tour.length < 2.0 * len(pts)
