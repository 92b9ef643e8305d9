"""``adaptive``: our best station set, near the thinnest covering.

1. A hexagonal lattice in the depth-warped plane (:mod:`lattice`), scaled to a first station
   count of about N*: the thinnest covering where depth is constant, distorted where it varies.
2. Relaxation of that lattice over the surveyed cells: Lloyd steps with weight r⁻⁴ (in 2-D
   a centroidal Voronoi tessellation puts points at density ∝ weight^½ = r⁻², so each
   station's cell gets an area ∝ r², as in a thinnest covering; starting from the lattice
   keeps it regular), then L_p steps (p = 4.5) that weigh each cell's far corners more.
3. Settling: every station is pulled by the cells of its Voronoi region lying beyond τ·r,
   with τ rising to 1, which shrinks the unseen cells to a few small holes.
4. Each hole is closed by re-solving the stations around it as a small set cover
   (:mod:`setcover`), which may move them where a plain repair would add a station; then
   stations whose every seen cell is seen by another are pruned.

Steps 1–4 are run from falling first counts while that helps (one for large plans: see
:class:`Effort`) and the smallest covering is kept, then polished (stations nudged to
overlap less, coverage kept) and pruned again, repeated while a round removes 2 % of the
stations (three rounds at most).

When the survey judges coverage between cell centres too (``Survey.subgrid``, within the
reach of :func:`.between.applies`), steps 1–4 run on a finer grid where footprints span few
cells (:func:`.between.finer`), and the stations are finally moved to see the sub-grid points
(:func:`.between.hold_between`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy import ndimage

from lakecover_common.progress import task
from lakecover_planner.core.coverage import Cover, n_star, seen_by_each
from lakecover_planner.core.stations import between
from lakecover_planner.core.stations.lattice import warped_hex
from lakecover_planner.core.stations.nearest import Tracker
from lakecover_planner.core.stations.setcover import resolve_window
from lakecover_planner.core.survey import Survey

Say = Callable[[str], None]

LLOYD_ITERATIONS = 30
LP_POWER = 4.5  # exponent of the second relaxation
LP_ITERATIONS = 30
SETTLE_TAUS = (0.89, 0.95, 1.0)  # settling pulls stations toward cells beyond these fractions of r
REFINE_FULL_EVERY = 12  # iterations between full re-checks of every cell
REFINE_WATCH = 0.75  # cells nearer than this (in radii) are not re-checked in between
POLISH_GAIN = 0.02  # polish + prune rounds repeat while one removes this fraction of the stations
CELLS_PER_STATION_RELAX = 40  # a CVT needs few cells per station
CELLS_PER_STATION_SETTLE = 250  # settling the holes away needs many more
LARGE_PLAN = 5000  # N* beyond which a plan gets the LARGE effort
NEAREST_REACH = 1.0  # largest footprint radii within which a station is looked for first
TRACK_TILE = 0.25  # largest footprint radii: the tiles within which relax's nearest stations are tracked
HOLE_CELLS_MAX = 2000  # more unseen cells than this near a patch is no hole (footprints as big as the lake)


@dataclass(frozen=True)
class Effort:
    """How hard the search tries; large plans try less, to stay within the time budget."""

    starts: tuple[float, ...]  # first station counts (in N*), tried in turn while they help
    settle_iterations: int  # refinement steps at each τ
    hole_window: float  # a hole's window reaches this many local radii
    polish_rounds: int
    polish_passes: int
    polish_steps: tuple[float, ...]  # trial moves, in station radii


SMALL = Effort((1.12, 1.08, 1.04, 1.0), 100, 3.0, 3, 3, (0.5, 0.3, 0.15))
LARGE = Effort((1.04,), 30, 1.5, 1, 1, (0.3,))


def plan_adaptive(survey: Survey, *, progress: Say | None = None) -> NDArray[np.float64]:
    """Stations (K×2, grid units) that see every surveyed cell, K close to N*; with a sub-grid
    (:func:`.between.applies`), placed on a finer grid where footprints span few cells
    (:func:`.between.finer`, LARGE effort) and then moved to see the sub-grid points."""
    say = progress or (lambda _text: None)
    if not between.applies(survey):
        return place(survey, progress=progress)
    f = between.finer(survey)
    if f > 1:
        say(f'adaptive: footprints span few cells: placing on a {f}x finer grid')
        best = place(between.refined(survey, f), LARGE, progress=progress)
    else:
        best = place(survey, progress=progress)
    judged = between.Judged(survey, survey.subgrid)
    k = survey.subgrid
    with task(progress, f'adaptive: seeing a {k}x{k} sub-grid', between.STEPS) as advance:
        best, unseen = between.hold_between(judged, best, advance=advance)
    say(f'adaptive: {100 * (1.0 - unseen / judged.count):.4f} % of the sub-grid seen, {len(best)} stations')
    return best


def place(survey: Survey, effort: Effort | None = None, *, progress: Say | None = None) -> NDArray[np.float64]:
    """Stations (K×2, grid units) that see every surveyed cell centre, K close to N* (steps 1–4
    and the polish); ``effort``: SMALL or LARGE by N* unless given."""
    say = progress or (lambda _text: None)
    bound = n_star(survey)
    if effort is None:
        effort = SMALL if bound <= LARGE_PLAN else LARGE
    unit = len(warped_hex(survey, 1.0))
    best: NDArray[np.float64] | None = None
    for density in effort.starts:
        lattice = warped_hex(survey, math.sqrt(unit / (density * bound)))
        if len(lattice) == 0:  # a sliver of lakebed (a replanned remainder, say): start from one of its cells
            lattice = survey.bathy.centres(*np.nonzero(survey.surveyed))[:1]
        label = f'adaptive: from {density:.2f} N*'
        with task(progress, f'{label}: relaxing', LLOYD_ITERATIONS + LP_ITERATIONS) as advance:
            stations = relax(survey, lattice, advance=advance)
        with task(progress, f'{label}: settling', len(SETTLE_TAUS) * effort.settle_iterations) as advance:
            stations = settle(survey, stations, effort.settle_iterations, advance=advance)
        say(f'{label}: {len(stations)} stations relaxed and settled; closing the holes')
        stations = _pruned(_closed(survey, stations, effort.hole_window, progress))
        say(f'adaptive: from {density:.2f} N*: {len(stations)} stations ({len(stations) / bound:.3f} N*)')
        if best is not None and len(stations) >= len(best):
            break  # fewer first stations only leave more holes from here on
        best = stations
    assert best is not None
    for _ in range(effort.polish_rounds):
        before = len(best)
        with task(progress, 'adaptive: polishing', effort.polish_passes * len(best)) as advance:
            best = _pruned(_polished(survey, best, effort.polish_steps, effort.polish_passes, advance))
        say(f'adaptive: polished: {len(best)} stations ({len(best) / bound:.3f} N*)')
        if before - len(best) < POLISH_GAIN * before:
            break
    return best


def polish(
    survey: Survey,
    stations: NDArray[np.float64],
    steps: tuple[float, ...],
    passes: int,
    *,
    advance: Callable[[int], None] | None = None,
) -> NDArray[np.float64]:
    """Stations nudged, one at a time, to where they overlap their neighbours least.

    Each station tries 8 directions at ``steps`` of its own radius and takes the position
    that adds the fewest cells seen twice, provided it still sees every cell no other station
    sees; so coverage stays complete and the overlap only falls. Up to ``passes`` passes;
    ``advance(n)`` is told of each station done.
    """
    return _polished(survey, stations, steps, passes, advance).stations()


def _polished(
    survey: Survey,
    stations: NDArray[np.float64],
    steps: tuple[float, ...],
    passes: int,
    advance: Callable[[int], None] | None,
) -> Cover:
    """:func:`polish`, as the Cover of the polished stations (their seen cells and counts are kept as
    they move, so :func:`_pruned` needs no second Cover.of)."""
    stations = np.array(stations, dtype=np.float64)
    cover = Cover.of(survey, stations)
    fps, counts = cover.cells, cover.counts  # edited in place below as stations move
    mark = np.zeros(survey.surveyed.size, dtype=bool)
    b = survey.bathy
    angles = np.linspace(0.0, 2.0 * np.pi, 8, endpoint=False)
    unit = np.column_stack([np.cos(angles), np.sin(angles)])
    rows, cols = b.cell_of(stations[:, 0], stations[:, 1])
    radius = np.nan_to_num(survey.radius[rows, cols], nan=survey.r_min)
    for _ in range(passes):
        moved = 0
        for i in range(len(stations)):
            old = fps[i]
            counts[old] -= 1
            needed = old[counts[old] == 0]
            best_cost, best_cells, best_xy = np.count_nonzero(counts[old] == 1), old, stations[i]
            tries = np.vstack([stations[i] + f * radius[i] * unit for f in steps])
            tries = tries[survey.over_water(tries)]
            for xy, cells in zip(tries, seen_by_each(survey, tries), strict=True):
                mark[cells] = True
                keeps = bool(np.all(mark[needed]))
                mark[cells] = False
                if keeps:
                    cost = np.count_nonzero(counts[cells] == 1)
                    if cost < best_cost:
                        best_cost, best_cells, best_xy = cost, cells, xy
            if best_cells is not old:
                moved += 1
            fps[i], stations[i] = best_cells, best_xy
            counts[best_cells] += 1
            if advance is not None and i % 100 == 99:
                advance(100)
        if moved == 0:
            break
    return Cover.known(survey, stations, fps, counts)


def _sample_cells(survey: Survey, count: int, per_station: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Surveyed cell centres and radii, strided to about ``per_station`` cells per station."""
    stride = max(1, int(np.sqrt(survey.surveyed.sum() / (per_station * count))))
    mask = np.zeros_like(survey.surveyed)
    mask[stride // 2 :: stride, stride // 2 :: stride] = True
    mask &= survey.surveyed
    if mask.sum() < count:
        mask = survey.surveyed
    rows, cols = np.nonzero(mask)
    return survey.bathy.centres(rows, cols), survey.radius[rows, cols]


def _tracker(survey: Survey, pts: NDArray[np.float64]) -> Tracker:
    """``nearest(stations, pts, NEAREST_REACH·r_max)`` step by step, in tiles of TRACK_TILE·r_max."""
    return Tracker(pts, NEAREST_REACH * survey.r_max, TRACK_TILE * survey.r_max)


def relax(
    survey: Survey,
    stations: NDArray[np.float64],
    *,
    iterations: int = LLOYD_ITERATIONS,
    lp_iterations: int = LP_ITERATIONS,
    advance: Callable[[int], None] | None = None,
) -> NDArray[np.float64]:
    """``stations`` moved by weighted Lloyd steps, then by L_p steps (p = LP_POWER).

    Both minimise Σ ρ(x)·|x − s(x)|^p over the surveyed cells, for which the optimal station
    density is ∝ ρ^(2/(2+p)); ρ = r^−(2+p) makes it r⁻² in both. Lloyd (p = 2) spreads the
    stations evenly; larger p weighs the far corners of each Voronoi cell more, closer to the
    covering criterion max |x − s|/r. Each L_p step is an iteratively reweighted centroid.
    """
    count = len(stations)
    pts, r = _sample_cells(survey, count, CELLS_PER_STATION_RELAX)
    track = _tracker(survey, pts)
    for power, steps in ((2.0, iterations), (LP_POWER, lp_iterations)):
        rho = r ** -(2.0 + power)
        for _ in range(steps):
            d, label = track(stations)
            weight = rho if power == 2.0 else rho * np.maximum(d, 1e-12) ** (power - 2.0)
            mass = np.bincount(label, weight, minlength=count)
            alive = mass > 0
            new = stations.copy()
            new[alive, 0] = np.bincount(label, weight * pts[:, 0], minlength=count)[alive] / mass[alive]
            new[alive, 1] = np.bincount(label, weight * pts[:, 1], minlength=count)[alive] / mass[alive]
            new = survey.snap_to_navigable(new)
            shift = float(np.max(np.hypot(*(new - stations).T)))
            stations = new
            if advance is not None:
                advance(1)
            if shift < 0.01 * survey.r_min:
                break
    return stations


def refine(
    survey: Survey,
    stations: NDArray[np.float64],
    pts: NDArray[np.float64],
    r: NDArray[np.float64],
    *,
    iterations: int,
    tau: float,
    advance: Callable[[int], None] | None = None,
    track: Tracker | None = None,
) -> NDArray[np.float64]:
    """Stations moved toward the cells ``pts`` of their Voronoi regions lying beyond ``tau``·r.

    Each step moves a station by half the mean shortfall (d − τr) along the directions of
    its far cells, so far cells on opposite sides balance. ``track``: a :class:`.Tracker` of
    ``pts`` (one is made if not given), which may be shared by refinements of the same points.
    """
    k = len(stations)
    watch = np.arange(len(pts))
    if track is None:
        track = _tracker(survey, pts)
    for it in range(iterations):
        if advance is not None:
            advance(1)
        if it % REFINE_FULL_EVERY == 0:
            watch = np.arange(len(pts))
        d, lab = track(stations, watch)
        e = d / r[watch]
        if it % REFINE_FULL_EVERY == 0:
            # Cells well inside a footprint cannot fall out of it in a few small steps.
            kept = e > REFINE_WATCH
            watch, d, lab, e = watch[kept], d[kept], lab[kept], e[kept]
        far_local = np.flatnonzero(e > tau)
        if far_local.size == 0 and it % REFINE_FULL_EVERY == 0:
            break
        far = watch[far_local]
        d, owner = d[far_local], lab[far_local]
        unit = (pts[far] - stations[owner]) / np.maximum(d, 1e-300)[:, None]
        short = d - tau * r[far]
        n = np.bincount(owner, minlength=k)
        moving = n > 0
        step = np.column_stack(
            [np.bincount(owner, short * unit[:, 0], minlength=k), np.bincount(owner, short * unit[:, 1], minlength=k)]
        )
        stations = stations.copy()
        stations[moving] += 0.5 * step[moving] / n[moving, None]
        stations = survey.snap_to_navigable(stations)
    return stations


def settle(
    survey: Survey, stations: NDArray[np.float64], iterations: int, *, advance: Callable[[int], None] | None = None
) -> NDArray[np.float64]:
    """``stations`` refined at each τ of SETTLE_TAUS in turn, so the unseen cells shrink to
    a few small holes (the exact hole closing afterwards sees to the cells between samples)."""
    pts, r = _sample_cells(survey, len(stations), CELLS_PER_STATION_SETTLE)
    track = _tracker(survey, pts)
    for tau in SETTLE_TAUS:
        stations = refine(survey, stations, pts, r, iterations=iterations, tau=tau, advance=advance, track=track)
    return stations


def close_holes(
    survey: Survey, stations: NDArray[np.float64], window: float, *, progress: Say | None = None
) -> NDArray[np.float64]:
    """``stations`` re-solved around each patch of unseen cells until every cell is seen.

    The window reaches ``window`` times the patch's median radius and takes every unseen
    cell within that reach, so nearby holes are closed together. Where that is more than
    HOLE_CELLS_MAX cells (a few stations with lake-sized footprints), a set cover would grow
    with the square of the cells, so those are closed by :func:`repair` instead.
    """
    return _closed(survey, stations, window, progress).stations()


def _closed(survey: Survey, stations: NDArray[np.float64], window: float, progress: Say | None) -> Cover:
    """:func:`close_holes`, as the Cover it ends with (removed stations in it, not alive)."""
    cover = Cover.of(survey, stations)
    patches = cover.unseen_patches()
    with task(progress, 'adaptive: closing holes', len(patches)) as advance:
        for patch in patches:
            advance(1)
            if not np.any(cover.counts[patch] == 0):  # an earlier window saw to it
                continue
            rows, cols = np.unravel_index(patch, survey.surveyed.shape)
            radius = float(np.median(survey.radius[rows, cols]))
            x, y = (float(v) for v in survey.bathy.centres(rows.mean(), cols.mean())[0])
            unseen = cover.unseen_near(x, y, window * radius)
            if unseen.size <= HOLE_CELLS_MAX:
                resolve_window(cover, x, y, window * radius, radius, unseen)
    if np.any(cover.counts[survey.surveyed.ravel()] == 0):
        return _repaired(survey, cover)
    return cover


def repair(survey: Survey, stations: NDArray[np.float64]) -> NDArray[np.float64]:
    """``stations`` plus one station per unseen patch, repeated until every cell is seen. A
    patch off the reachable water (shallows seen from beside them, an obstacle's keep-out) gets
    its station at the nearest reachable cell centre; a patch that not even that sees is left
    (the coverage report counts it)."""
    return _repaired(survey, Cover.of(survey, stations)).stations()


def _repaired(survey: Survey, cover: Cover) -> Cover:
    """:func:`repair` of the live stations of ``cover``, which is edited and returned."""
    shape = survey.surveyed.shape
    structure = np.ones((3, 3), dtype=bool)
    left = -1
    while True:
        unseen = survey.surveyed & (cover.counts.reshape(shape) == 0)
        if not unseen.any() or int(unseen.sum()) == left:
            break
        left = int(unseen.sum())
        labels, n = ndimage.label(unseen, structure=structure)
        flat = np.flatnonzero(labels)
        lab = labels.ravel()[flat]
        xy = survey.bathy.centres(*np.unravel_index(flat, shape))
        w = survey.radius.ravel()[flat] ** -2.0
        mass = np.bincount(lab, w, minlength=n + 1)
        cx = np.bincount(lab, w * xy[:, 0], minlength=n + 1) / np.maximum(mass, 1e-300)
        cy = np.bincount(lab, w * xy[:, 1], minlength=n + 1) / np.maximum(mass, 1e-300)
        d = np.hypot(xy[:, 0] - cx[lab], xy[:, 1] - cy[lab])
        order = np.lexsort((d, lab))
        first = order[np.r_[True, lab[order][1:] != lab[order][:-1]]]
        for station in survey.snap_to_navigable(xy[first]):
            cover.add_nearby(station[None, :])
    return cover


def prune(survey: Survey, stations: NDArray[np.float64]) -> NDArray[np.float64]:
    """``stations`` without those whose seen cells are all seen by some other station."""
    return _pruned(Cover.of(survey, stations))


def _pruned(cover: Cover) -> NDArray[np.float64]:
    """:func:`prune` of the live stations of ``cover`` (in their order, as Cover.of would hold them)."""
    live = np.flatnonzero(cover.alive)
    for i in live[np.argsort([len(cover.cells[i]) for i in live], kind='stable')]:
        cells = cover.cells[i]
        if cells.size == 0 or cover.counts[cells].min() >= 2:
            cover.remove(np.array([i]))
    return cover.stations()
