"""Coverage of a continuous sweep: a lakebed cell is seen when the path passes within its
footprint radius, ``distance(cell centre, path) ≤ (depth − draft)·tanθ`` (the swath of a
moving downward-looking sensor is the union of its footprints along the path).

The path is a polyline (the drivable path as sampled). A holiday is a connected patch of surveyed cells left
unseen, between neighbouring lines or at a line's end.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np
from numpy.typing import NDArray
from scipy import ndimage
from scipy.spatial import cKDTree

from lakecover_planner.core.lines import polyline
from lakecover_planner.core.survey import Survey

SAMPLES_PER_CELL = 4  # the path is sampled this many times per cell step for the distance query


def swept(survey: Survey, path: NDArray[np.float64], candidates: NDArray[np.bool_] | None = None) -> NDArray[np.bool_]:
    """Grid-shaped mask of the surveyed cells (of ``candidates`` if given) seen from the polyline
    ``path`` (N×2, grid units).

    The path is sampled every δ = cell/4 (its vertices kept) and each cell's distance is taken to
    the nearest sample: never less than the distance to the path itself, so a cell counted as
    seen is seen (a cell on the very rim may be missed, by at most δ²/(8r)).
    """
    pts = np.asarray(path, dtype=np.float64).reshape(-1, 2)
    seen = np.zeros(survey.surveyed.shape, dtype=bool)
    if len(pts) == 0:
        return seen
    delta = min(abs(survey.bathy.dx), abs(survey.bathy.dy)) / SAMPLES_PER_CELL
    pts = polyline.densify(pts, delta)[0]
    mask = survey.surveyed if candidates is None else survey.surveyed & candidates
    rows, cols = np.nonzero(mask)
    d, _ = cKDTree(pts).query(survey.bathy.centres(rows, cols), distance_upper_bound=survey.r_max * (1 + 1e-9))
    r = survey.radius[rows, cols]
    hit = d <= r * (1.0 + 1e-9)  # the rim counts
    seen[rows[hit], cols[hit]] = True
    return seen


@dataclass(frozen=True)
class Holiday:
    """A connected patch of unseen surveyed cells."""

    cells: int
    area: float
    x: float  # centroid, grid units
    y: float


@dataclass(frozen=True)
class SweepReport:
    """How well a continuous sweep covers the surveyed lakebed."""

    surveyed_cells: int
    surveyed_area: float
    coverage: float  # fraction of surveyed cells seen
    unseen_cells: int
    holidays: int  # connected unseen patches
    l_star: float  # Σ cell_area / (2r): a sweep that sees every cell exactly once

    def as_dict(self) -> dict[str, float | int]:
        return asdict(self)


def holidays(survey: Survey, seen: NDArray[np.bool_]) -> list[Holiday]:
    """The unseen patches (8-connected), largest first."""
    unseen = survey.surveyed & ~seen
    labels, n = ndimage.label(unseen, structure=np.ones((3, 3), dtype=bool))
    if n == 0:
        return []
    idx = np.arange(1, n + 1)
    sizes = ndimage.sum_labels(unseen, labels, idx)
    rows, cols = np.asarray(ndimage.center_of_mass(unseen, labels, idx)).T
    xy = survey.bathy.centres(rows, cols)
    out = [
        Holiday(int(s), float(s * survey.bathy.cell_area), float(x), float(y))
        for s, (x, y) in zip(sizes, xy, strict=True)
    ]
    return sorted(out, key=lambda h: -h.cells)


def l_star(survey: Survey) -> float:
    """Σ cell_area / (2r) over the surveyed cells: the length of a sweep seeing each cell once."""
    r = survey.radius[survey.surveyed]
    return float(np.sum(survey.bathy.cell_area / (2.0 * r)))


def sweep_report(survey: Survey, seen: NDArray[np.bool_]) -> SweepReport:
    """The coverage report of a sweep's seen mask."""
    total = int(survey.surveyed.sum())
    unseen = int(np.count_nonzero(survey.surveyed & ~seen))
    return SweepReport(
        surveyed_cells=total,
        surveyed_area=float(total * survey.bathy.cell_area),
        coverage=float((total - unseen) / total),
        unseen_cells=unseen,
        holidays=len(holidays(survey, seen)),
        l_star=l_star(survey),
    )
