"""Coverage of a continuous sweep: a lakebed cell is seen when the path passes within its
footprint radius, ``distance(cell centre, path) ≤ (depth − draft)·tanθ`` (the swath of a
moving downward-looking sensor is the union of its footprints along the path).

The path is a polyline (the drivable path as sampled); each piece of it is compared with the
grid cells in a window around it. A holiday is a connected patch of surveyed cells left
unseen, between neighbouring lines or at a line's end.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import asdict, dataclass

import numpy as np
from numpy.typing import NDArray
from scipy import ndimage

from lakecover_planner.core.coverage import window_slices
from lakecover_planner.core.survey import Survey

SEGMENTS_PER_BATCH = 64  # polyline segments compared with one window at a time


def swept(survey: Survey, path: NDArray[np.float64]) -> NDArray[np.bool_]:
    """Grid-shaped mask of the surveyed cells seen from the polyline ``path`` (N×2, grid units)."""
    pts = np.asarray(path, dtype=np.float64).reshape(-1, 2)
    seen = np.zeros(survey.surveyed.shape, dtype=bool)
    if len(pts) == 0:
        return seen
    if len(pts) == 1:
        pts = np.vstack([pts, pts])
    pts = _split_long(pts, max(4.0 * survey.r_max, 8.0 * abs(survey.bathy.dx)))
    b = survey.bathy
    r2 = np.where(np.isnan(survey.radius), -1.0, survey.radius**2 * (1.0 + 1e-9))  # the rim counts
    for i0 in range(0, len(pts) - 1, SEGMENTS_PER_BATCH):
        seg = pts[i0 : i0 + SEGMENTS_PER_BATCH + 1]
        lo, hi = seg.min(axis=0), seg.max(axis=0)
        centre = 0.5 * (lo + hi)
        reach = 0.5 * float(np.hypot(*(hi - lo))) + survey.r_max
        rs, cs = window_slices(survey, float(centre[0]), float(centre[1]), reach)
        ys = b.y0 + b.dy * np.arange(rs.start, rs.stop)
        xs = b.x0 + b.dx * np.arange(cs.start, cs.stop)
        d2 = _distance2(xs, ys, seg)
        seen[rs, cs] |= d2 <= r2[rs, cs]
    return seen & survey.surveyed


def _split_long(pts: NDArray[np.float64], piece: float) -> NDArray[np.float64]:
    """The polyline with long segments cut into pieces of at most ``piece`` (so windows stay small)."""
    out = [pts[:1]]
    for a, b in itertools.pairwise(pts):
        n = max(1, math.ceil(float(np.hypot(*(b - a))) / piece))
        t = np.linspace(0.0, 1.0, n + 1)[1:, None]
        out.append(a[None, :] + t * (b - a)[None, :])
    return np.vstack(out)


def _distance2(xs: NDArray[np.float64], ys: NDArray[np.float64], seg: NDArray[np.float64]) -> NDArray[np.float64]:
    """Squared distance from every grid point (ys × xs) to the polyline ``seg``."""
    best = np.full((len(ys), len(xs)), np.inf)
    px, py = xs[None, :], ys[:, None]
    for a, b in itertools.pairwise(seg):
        d = b - a
        ll = float(d @ d)
        t = 0.0 if ll == 0.0 else np.clip(((px - a[0]) * d[0] + (py - a[1]) * d[1]) / ll, 0.0, 1.0)
        np.minimum(best, (px - a[0] - t * d[0]) ** 2 + (py - a[1] - t * d[1]) ** 2, out=best)
    return best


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
