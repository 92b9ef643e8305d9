"""``uniform``: constant spacing sized for the shallowest surveyed depth (the conservative
baseline of Galceran & Carreras 2012): a hexagonal lattice of spacing √3·r_min, with a station
added on any patch the lattice misses where it is cut by shores and grid edges."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from lakecover_planner.core.stations.adaptive import repair
from lakecover_planner.core.stations.lattice import warped_hex
from lakecover_planner.core.survey import Survey


def plan_uniform(survey: Survey) -> NDArray[np.float64]:
    """Hex lattice of the shallowest footprint radius over the navigable water."""
    constant = np.full(survey.radius.shape, survey.r_min)
    return repair(survey, warped_hex(survey, 1.0, radius=constant))
