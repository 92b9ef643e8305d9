"""Replanning the rest from an earlier plan's stations (core/stations/reuse.py)."""

import numpy as np

from lakecover_planner.core.bathymetry import Bathymetry
from lakecover_planner.core.coverage import seen_counts
from lakecover_planner.core.stations.reuse import reuse_stations
from lakecover_planner.core.stations.uniform import plan_uniform
from lakecover_planner.core.survey import make_survey


def pond(boundary=None):
    depth = np.full((42, 42), 4.0)
    depth[0, :] = depth[-1, :] = depth[:, 0] = depth[:, -1] = np.nan  # shore all round
    b = Bathymetry(depth, 0.5, 41.5, 1.0, -1.0, None, 'pond')
    return make_survey(b, half_angle_deg=30.0, boundary=boundary, nav_depth=0.0)


def test_the_rest_is_covered_by_the_earlier_stations_that_still_see_it():
    whole = pond()
    earlier = plan_uniform(whole)
    assert (seen_counts(whole, earlier)[whole.surveyed] > 0).all()
    west = np.zeros(whole.surveyed.shape, dtype=bool)
    west[:, :21] = True  # the boat has seen the west half: only the east half is left
    rest = pond(boundary=~west)
    kept = reuse_stations(rest, earlier)
    assert (seen_counts(rest, kept)[rest.surveyed] > 0).all()  # the rest is covered
    assert {tuple(p) for p in kept} <= {tuple(p) for p in earlier}  # by earlier stations alone: no hole
    assert len(kept) < 0.75 * len(earlier)  # those that see only the west half are dropped


def test_holes_the_earlier_stations_leave_get_stations_of_their_own():
    whole = pond()
    earlier = plan_uniform(whole)
    near_centre = np.hypot(earlier[:, 0] - 21.0, earlier[:, 1] - 21.0) < 5.0  # skipped round an obstacle
    kept = reuse_stations(whole, earlier[~near_centre])
    assert (seen_counts(whole, kept)[whole.surveyed] > 0).all()
    added = {tuple(p) for p in kept} - {tuple(p) for p in earlier}
    assert added and all(np.hypot(x - 21.0, y - 21.0) < 8.0 for x, y in added)  # only where the hole was
