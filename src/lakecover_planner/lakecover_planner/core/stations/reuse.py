"""Stations of an earlier plan, kept for what is still to be seen: the fast way to replan the rest.

A replan after part of a survey (the holes an obstacle detour left, a drive cut short) starts
from the stations the boat has not reached yet: they were placed for the whole lakebed, so
those that still see something to survey cover nearly all of what is left. The holes they miss
get new stations, then the stations that have become redundant are dropped: seconds instead of
placing anew.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from lakecover_planner.core.stations.adaptive import prune, repair
from lakecover_planner.core.survey import Survey


def reuse_stations(survey: Survey, earlier: NDArray[np.float64]) -> NDArray[np.float64]:
    """``earlier`` stations (K×2, grid units) over reachable water, holes repaired, redundant ones pruned."""
    pts = np.asarray(earlier, dtype=np.float64).reshape(-1, 2)
    return prune(survey, repair(survey, pts[survey.over_water(pts)]))
