"""Coverage evaluation on the raster: which surveyed cells each station sees, and the report.

A surveyed cell counts as seen from a station when its centre is within the cell's footprint
radius of the station. N* is the thinnest-covering bound (hexagonal discs, density 2π/√27):
N* = (2π/√27)·Σ cell_area / (π r²) over surveyed cells.

N* bounds discs that cover the bed everywhere. When cells are coarser than the smallest
footprint radius, a station can see a cell's centre with a disc far smaller than the cell, so
a plan judged at centres can need fewer than N* stations. The report then measures the plan
against :func:`centre_bound`, a lower bound for seeing every cell centre.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import asdict, dataclass, field

import numpy as np
from numpy.typing import NDArray
from scipy import ndimage

from lakecover_planner.core.survey import Survey

THINNEST_COVERING_DENSITY = 2.0 * math.pi / math.sqrt(27.0)
COVERAGE_CRITERION = (
    'a surveyed cell is seen when its centre lies within the footprint radius of a station; '
    'points between cell centres are not checked'
)
NEARBY_BATCH = 128  # nearby stations whose footprints are computed together
EXACT_CENTRES_REACH = 6.0  # cells: below this footprint reach the cell-centre bound counts lattice points


@dataclass(frozen=True)
class CoverageReport:
    """How well a station set covers the surveyed lakebed (fractions of surveyed cells)."""

    surveyed_cells: int
    surveyed_area: float
    coverage: float  # seen at least once
    overlap: float  # seen at least twice
    redundancy: float  # mean times seen − 1
    unseen_cells: int
    stations: int
    n_star: float
    stations_per_n_star: float
    bound: float = 0.0  # the lower bound the plan is measured against: N*, or the cell-centre bound
    bound_kind: str = 'n_star'  # 'n_star', or 'cell_centres' when cells are coarser than the smallest footprint
    stations_per_bound: float = 0.0
    criterion: str = COVERAGE_CRITERION
    subgrid_coverage: float | None = None  # fraction of the sub-grid points seen, when the survey judges them

    def as_dict(self) -> dict[str, float | int | str | None]:
        return asdict(self)


def window_slices(survey: Survey, x: float, y: float, reach: float) -> tuple[slice, slice]:
    """Row and column slices of the grid cells within ``reach`` (grid units) of (x, y), with a cell to spare."""
    b = survey.bathy
    rows, cols = survey.surveyed.shape
    ci, ri = (x - b.x0) / b.dx, (y - b.y0) / b.dy
    hc, hr = reach / abs(b.dx) + 1, reach / abs(b.dy) + 1
    c0, c1 = max(math.floor(ci - hc), 0), min(math.ceil(ci + hc) + 1, cols)
    r0, r1 = max(math.floor(ri - hr), 0), min(math.ceil(ri + hr) + 1, rows)
    return slice(r0, max(r0, r1)), slice(c0, max(c0, c1))


def seen_within(radius: NDArray[np.float64]) -> NDArray[np.float64]:
    """The squared distance (grid units²) within which each cell of footprint ``radius`` is seen:
    a hair over r² so that points exactly on the rim count; −1 (never) where there is no lakebed."""
    return np.where(np.isnan(radius), -1.0, radius * radius * (1.0 + 1e-9))


def local_window(survey: Survey, x: float, y: float, spread: float) -> tuple[slice, slice]:
    """Row and column slices holding every cell a station within ``spread`` of (x, y) sees: the
    window of r_max + spread, shrunk to the largest radius in it (a cell outside the smaller window
    is farther than that radius, plus spread, so none is lost). Where footprints vary, far fewer
    cells: on the 1 M-cell bench case r_max is 2.8× the median radius. (np.fmax passes over the NaN
    off the surveyed cells, as fast as a max: no grid of radii without NaN is kept for it.)"""
    rs, cs = window_slices(survey, x, y, survey.r_max + spread)
    local = float(np.fmax.reduce(survey.radius[rs, cs], axis=None, initial=0.0))
    if local < survey.r_max:
        rs, cs = window_slices(survey, x, y, local + spread)
    return rs, cs


def seen_by(survey: Survey, x: float, y: float) -> NDArray[np.intp]:
    """Flat indices of the surveyed cells seen from a station at (x, y)."""
    rs, cs = local_window(survey, x, y, 0.0)
    b = survey.bathy
    ys = b.y0 + b.dy * np.arange(rs.start, rs.stop)
    xs = b.x0 + b.dx * np.arange(cs.start, cs.stop)
    d2 = (ys[:, None] - y) ** 2 + (xs[None, :] - x) ** 2
    r = survey.radius[rs, cs]
    hit = d2 <= seen_within(r)
    rr, cc = np.nonzero(hit)
    return (rr + rs.start) * survey.surveyed.shape[1] + (cc + cs.start)


def seen_by_each(survey: Survey, xy: NDArray[np.float64]) -> list[NDArray[np.intp]]:
    """:func:`seen_by` for several nearby stations at once (one shared window, vectorised)."""
    xy = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
    cx, cy = xy.mean(axis=0)
    spread = float(np.max(np.hypot(xy[:, 0] - cx, xy[:, 1] - cy))) if len(xy) else 0.0
    rs, cs = local_window(survey, float(cx), float(cy), spread)
    b = survey.bathy
    ys = b.y0 + b.dy * np.arange(rs.start, rs.stop)
    xs = b.x0 + b.dx * np.arange(cs.start, cs.stop)
    r = survey.radius[rs, cs]
    r2 = seen_within(r)
    d2 = (ys[None, :, None] - xy[:, 1, None, None]) ** 2 + (xs[None, None, :] - xy[:, 0, None, None]) ** 2
    width = survey.surveyed.shape[1]
    out = []
    for hit in d2 <= r2[None]:
        rr, cc = np.nonzero(hit)
        out.append((rr + rs.start) * width + (cc + cs.start))
    return out


def footprints(survey: Survey, stations: NDArray[np.float64]) -> Iterator[NDArray[np.intp]]:
    """The seen cells of every station, in order."""
    for x, y in np.asarray(stations, dtype=np.float64).reshape(-1, 2):
        yield seen_by(survey, float(x), float(y))


def seen_counts(survey: Survey, stations: NDArray[np.float64]) -> NDArray[np.int32]:
    """How many stations see each cell (grid-shaped; 0 off the surveyed cells)."""
    return Cover.of(survey, stations).counts.reshape(survey.surveyed.shape)


@dataclass
class Cover:
    """A station set with every station's seen cells and every cell's seen count, edited in place."""

    survey: Survey
    cells: list[NDArray[np.intp]] = field(default_factory=list)
    counts: NDArray[np.int32] = field(default_factory=lambda: np.zeros(0, dtype=np.int32))
    # every station's xy (grid units) and whether it is still in the set, in arrays with room to
    # grow: the first len(cells) rows are in use (close_holes looks up the live ones ~800 times)
    _xy: NDArray[np.float64] = field(default_factory=lambda: np.zeros((0, 2)), repr=False)
    _alive: NDArray[np.bool_] = field(default_factory=lambda: np.zeros(0, dtype=bool), repr=False)

    @classmethod
    def of(cls, survey: Survey, stations: NDArray[np.float64]) -> Cover:
        cover = cls(survey, counts=np.zeros(survey.surveyed.size, dtype=np.int32))
        stations = np.asarray(stations, dtype=np.float64).reshape(-1, 2)
        for xy, cells in zip(stations, footprints(survey, stations), strict=True):
            cover._put(xy, cells)
        return cover

    @classmethod
    def known(
        cls, survey: Survey, stations: NDArray[np.float64], cells: list[NDArray[np.intp]], counts: NDArray[np.int32]
    ) -> Cover:
        """The Cover of ``stations`` whose seen ``cells`` and cell ``counts`` are already known."""
        xy = np.array(stations, dtype=np.float64).reshape(-1, 2)
        return cls(survey, list(cells), counts, xy, np.ones(len(xy), dtype=bool))

    @property
    def xy(self) -> NDArray[np.float64]:
        """Every station's xy (N×2, grid units), removed ones too (a view)."""
        return self._xy[: len(self.cells)]

    @property
    def alive(self) -> NDArray[np.bool_]:
        """Whether each station is still in the set (a view)."""
        return self._alive[: len(self.cells)]

    def add_nearby(self, xy: NDArray[np.float64]) -> None:
        """Stations added at ``xy`` (K×2, grid units), all within a few radii of each other."""
        for j0 in range(0, len(xy), NEARBY_BATCH):
            batch = xy[j0 : j0 + NEARBY_BATCH]
            for station, cells in zip(batch, seen_by_each(self.survey, batch), strict=True):
                self._put(station, cells)

    def _put(self, xy: NDArray[np.float64], cells: NDArray[np.intp]) -> None:
        n = len(self.cells)
        if n == len(self._xy):
            room = max(n, 64)
            self._xy = np.concatenate([self._xy, np.zeros((room, 2))])
            self._alive = np.concatenate([self._alive, np.zeros(room, dtype=bool)])
        self._xy[n] = xy
        self._alive[n] = True
        self.cells.append(cells)
        self.counts[cells] += 1

    def remove(self, index: NDArray[np.intp]) -> None:
        for i in index:
            self.alive[i] = False
            self.counts[self.cells[i]] -= 1

    def near(self, x: float, y: float, reach: float) -> NDArray[np.intp]:
        """Indices of the live stations within ``reach`` of (x, y)."""
        xy, idx = self._live()
        return idx[np.hypot(xy[:, 0] - x, xy[:, 1] - y) <= reach]

    def unseen_near(self, x: float, y: float, reach: float) -> NDArray[np.intp]:
        """Flat indices of the unseen surveyed cells within ``reach`` of (x, y)."""
        survey = self.survey
        rows, cols = window_slices(survey, x, y, reach)
        b = survey.bathy
        ys = b.y0 + b.dy * np.arange(rows.start, rows.stop)
        xs = b.x0 + b.dx * np.arange(cols.start, cols.stop)
        near = (ys[:, None] - y) ** 2 + (xs[None, :] - x) ** 2 <= reach * reach
        unseen = survey.surveyed[rows, cols] & (self.counts.reshape(survey.surveyed.shape)[rows, cols] == 0)
        rr, cc = np.nonzero(near & unseen)
        return (rr + rows.start) * survey.surveyed.shape[1] + (cc + cols.start)

    def stations(self) -> NDArray[np.float64]:
        return self._live()[0]

    def unseen_patches(self) -> list[NDArray[np.intp]]:
        """Flat indices of each connected patch of unseen surveyed cells."""
        shape = self.survey.surveyed.shape
        unseen = self.survey.surveyed & (self.counts.reshape(shape) == 0)
        labels, n = ndimage.label(unseen, structure=np.ones((3, 3), dtype=bool))
        if n == 0:
            return []
        flat = np.flatnonzero(labels)
        order = np.argsort(labels.ravel()[flat], kind='stable')
        return np.split(flat[order], np.cumsum(np.bincount(labels.ravel()[flat], minlength=n + 1)[1:-1]))

    def _live(self) -> tuple[NDArray[np.float64], NDArray[np.intp]]:
        idx = np.flatnonzero(self.alive)
        return self._xy[idx], idx


def n_star(survey: Survey) -> float:
    """Thinnest-covering lower bound on the number of stations (hexagonal discs)."""
    r = survey.radius[survey.surveyed] + survey.margin  # the true footprints, not the planning ones
    return float(THINNEST_COVERING_DENSITY * np.sum(survey.bathy.cell_area / (math.pi * r * r)))


def centre_bound(survey: Survey, rounds: int = 4) -> float:
    """A lower bound on the stations needed to see every surveyed cell centre: Σ_q 1/m_q.

    A station that sees cell q lies within r_q of it, so every other cell q' it sees lies
    within r_q + r_q' of q. If every such q' has r_q' ≤ ρ, they all lie within r_q + ρ of q,
    so r_q' ≤ ρ' = the largest radius within r_q + ρ of q: starting from ρ = r_max, each round
    keeps the statement true and ρ_q falls toward the local footprint size. Cell centres
    inside a disc of radius ρ_q number at most m_q = π(ρ_q + h)²/cell_area (h: half a cell
    diagonal; each centre's cell lies inside the disc widened by h). A station then adds at
    most 1 to Σ_q 1/m_q over the cells it sees.
    """
    b = survey.bathy
    r = np.nan_to_num(survey.radius, nan=0.0)
    rq = r[survey.surveyed]
    step = min(abs(b.dx), abs(b.dy))
    reaches = [step]
    while reaches[-1] < 2.0 * survey.r_max:
        reaches.append(min(reaches[-1] * 1.5, 2.0 * survey.r_max))
    # the largest radius within each reach of every surveyed cell (square windows hold the discs)
    local = np.empty((len(reaches), rq.size))
    for k, reach in enumerate(reaches):
        size = (2 * math.ceil(reach / abs(b.dy)) + 1, 2 * math.ceil(reach / abs(b.dx)) + 1)
        local[k] = ndimage.maximum_filter(r, size=size, mode='constant')[survey.surveyed]
    rho = np.full(rq.size, survey.r_max)
    cells = np.arange(rq.size)
    for _ in range(rounds):
        k = np.minimum(np.searchsorted(reaches, rq + rho), len(reaches) - 1)
        rho = np.minimum(rho, local[k, cells])
    return float(np.sum(1.0 / most_centres(rho, abs(b.dx), abs(b.dy))))


def most_centres(rho: NDArray[np.float64], dx: float, dy: float) -> NDArray[np.float64]:
    """An upper bound on the cell centres (a dx × dy lattice) inside a disc of radius ``rho``.

    Up to :data:`EXACT_CENTRES_REACH` cells: the most centres within ρ + δ of any of 32 × 32
    disc positions spread over a cell (δ: half the diagonal between positions, so every true
    position's disc lies inside a tried one's), read from a table of ρ at 2 % steps, rounding ρ
    up. Beyond: π(ρ + h)²/(dx·dy) (each centre's cell lies inside the disc widened by h, half
    a cell diagonal).
    """
    rho = np.asarray(rho, dtype=np.float64)
    half_diagonal = 0.5 * math.hypot(dx, dy)
    out = np.maximum(math.pi * (rho + half_diagonal) ** 2 / (dx * dy), 1.0)
    near = rho <= EXACT_CENTRES_REACH * max(dx, dy)
    if near.any():
        lo = max(float(rho[near].min()), 1e-3 * min(dx, dy))
        table = lo * 1.02 ** np.arange(math.ceil(math.log(EXACT_CENTRES_REACH * max(dx, dy) / lo) / math.log(1.02)) + 2)
        k = np.minimum(np.searchsorted(table, rho[near]), len(table) - 1)
        out[near] = np.minimum(out[near], _lattice_counts(table, dx, dy)[k])
    return out


def _lattice_counts(table: NDArray[np.float64], dx: float, dy: float, positions: int = 32) -> NDArray[np.float64]:
    """For each radius of ``table``: the most lattice points within it, plus δ, of a tried position."""
    f = (np.arange(positions) + 0.5) / positions
    ox, oy = np.meshgrid(f * dx, f * dy)
    ox, oy = ox.ravel(), oy.ravel()
    delta = 0.5 * math.hypot(dx, dy) / positions
    reach = float(table[-1]) + delta
    ni, nj = math.ceil(reach / dx) + 1, math.ceil(reach / dy) + 1
    gi, gj = np.meshgrid(np.arange(-ni, ni + 1) * dx, np.arange(-nj, nj + 1) * dy)
    d2 = (gi.ravel()[None, :] - ox[:, None]) ** 2 + (gj.ravel()[None, :] - oy[:, None]) ** 2
    return np.array([float(np.max(np.count_nonzero(d2 <= (t + delta) ** 2, axis=1))) for t in table])


def coarse_cells(survey: Survey) -> bool:
    """Whether cells are coarser than the smallest footprint radius."""
    return max(abs(survey.bathy.dx), abs(survey.bathy.dy)) > survey.r_min


def report(survey: Survey, stations: NDArray[np.float64], counts: NDArray[np.int32] | None = None) -> CoverageReport:
    """The coverage report of ``stations`` (counts may be passed in when already computed)."""
    if counts is None:
        counts = seen_counts(survey, stations)
    c = counts[survey.surveyed]
    total = int(c.size)
    bound = n_star(survey)
    kind = 'cell_centres' if coarse_cells(survey) else 'n_star'
    lower = centre_bound(survey) if kind == 'cell_centres' else bound
    k = int(np.asarray(stations).reshape(-1, 2).shape[0])
    return CoverageReport(
        surveyed_cells=total,
        surveyed_area=float(total * survey.bathy.cell_area),
        coverage=float(np.count_nonzero(c) / total),
        overlap=float(np.count_nonzero(c >= 2) / total),
        redundancy=float(c.mean() - 1.0),
        unseen_cells=int(np.count_nonzero(c == 0)),
        stations=k,
        n_star=bound,
        stations_per_n_star=float(k / bound),
        bound=lower,
        bound_kind=kind,
        stations_per_bound=float(k / lower),
        criterion=criterion(survey),
        subgrid_coverage=_subgrid_coverage(survey, stations),
    )


def _subgrid_coverage(survey: Survey, stations: NDArray[np.float64]) -> float | None:
    """Fraction of the judged points seen (centres and sub-grids), None unless the survey judges them."""
    from lakecover_planner.core.stations import between  # between builds on this module

    if not between.applies(survey) or np.asarray(stations).size == 0:
        return None
    return between.Judged(survey, survey.subgrid).coverage(stations)


def criterion(survey: Survey) -> str:
    """The coverage criterion the plan was made to, in words."""
    from lakecover_planner.core.stations import between  # between builds on this module

    eps = survey.margin / max(abs(survey.bathy.dx), abs(survey.bathy.dy))
    if survey.margin <= 0:
        text = COVERAGE_CRITERION
    else:
        text = (
            f'a surveyed cell is seen when its centre lies within the footprint radius less {eps:g} cells of a '
            f'station, so the bed within {eps:g} cells of every centre is seen and no holiday is wider than '
            f'{math.sqrt(2.0) - 2.0 * eps:.3g} cells'
        )
    k = survey.subgrid
    if k < 2:
        return text
    if not between.applies(survey):
        return text + (
            f'; the {k}x{k} sub-grid is not judged: the plan is too large (over {between.POINTS_MAX} judged points)'
        )
    width = max(between.holiday_width(k) - 2.0 * eps, 0.0)
    return (
        text.replace('; points between cell centres are not checked', '')
        + f'; adaptive plans then move stations to also see the points of a {k}x{k} sub-grid of every cell '
        f'(pitch 1/{k} cell, footprint radius interpolated bilinearly between cell centres): subgrid_coverage '
        f'gives the share seen, and where every one is, no holiday is wider than {width:.3g} cells'
    )
