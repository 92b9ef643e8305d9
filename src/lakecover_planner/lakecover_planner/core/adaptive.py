"""``adaptive``: our best station set, near the thinnest covering.

1. A hexagonal lattice in the depth-warped plane (:mod:`lattice`): the thinnest covering
   where depth is constant, distorted where it varies.
2. Relaxation of that lattice over the surveyed cells: Lloyd steps with weight r⁻⁴ (in 2-D
   a centroidal Voronoi tessellation puts points at density ∝ weight^½ = r⁻², so each
   station's cell gets an area ∝ r², as in a thinnest covering; starting from the lattice
   keeps it regular), then L_p steps (p = 4.5) that weigh each cell's far corners more.
3. Refinement: every station is pulled by the cells of its Voronoi region lying beyond τ·r,
   and stations are added at the largest unseen patches until all are seen.

Both the plain lattice and the relaxed one then get an exact repair (a station on every
remaining unseen patch; a station over a cell always sees it) and a prune (stations whose
every seen cell is seen by another one are dropped, smallest footprints first); the
smaller full covering is kept, then polished (stations nudged to overlap less, coverage
kept) and pruned again, repeated while a round removes 2 % of the stations (three at most).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray
from scipy import ndimage
from scipy.spatial import cKDTree

from lakecover_planner.core.coverage import footprints, n_star, seen_by, seen_by_each
from lakecover_planner.core.lattice import warped_hex
from lakecover_planner.core.survey import Survey

Say = Callable[[str], None]

LLOYD_ITERATIONS = 30
LP_POWER = 4.5  # exponent of the second relaxation
LP_ITERATIONS = 30
REFINE_ITERATIONS = 40
REFINE_SETTLE = 12  # iterations of the refinement after stations are added
REFINE_TAU = 0.89  # pull stations toward cells beyond this fraction of their radius
REFINE_FULL_EVERY = 12  # iterations between full re-checks of every cell
REFINE_WATCH = 0.75  # cells nearer than this (in radii) are not re-checked in between
GROW_ROUNDS = 25
GROW_DONE = 0.01  # stop growing when fewer patches than this fraction of the stations remain
GROW_FRACTION = 3  # tenths of the unseen patches that get a new station each round
POLISH_STEPS = (0.5, 0.3, 0.15)  # trial moves, in station radii
POLISH_PASSES = 3
POLISH_ROUNDS = 3  # polish + prune rounds at most ...
POLISH_GAIN = 0.02  # ... repeated while a round removes at least this fraction of the stations
POLISH_LARGE = 5000  # stations beyond which one pass at one step is made
CELLS_PER_STATION_RELAX = 40  # a CVT needs few cells per station
CELLS_PER_STATION_GROW = 250  # hole finding needs many more


def plan_adaptive(survey: Survey, *, progress: Say | None = None) -> NDArray[np.float64]:
    """Stations (K×2, grid units) that see every surveyed cell, K close to N*."""
    say = progress or (lambda _text: None)
    bound = n_star(survey)
    lattice = warped_hex(survey, 1.0)
    candidates: list[tuple[str, Callable[[], NDArray[np.float64]]]] = [
        ('lattice', lambda: lattice),
        ('relaxed lattice', lambda: grow(survey, relax(survey, lattice))),
    ]
    best: NDArray[np.float64] | None = None
    for label, build in candidates:
        stations = prune(survey, repair(survey, build()))
        say(f'adaptive: {label}: {len(stations)} stations ({len(stations) / bound:.3f} N*)')
        if best is None or len(stations) < len(best):
            best = stations
    assert best is not None
    rounds = 1 if len(best) > POLISH_LARGE else POLISH_ROUNDS
    for _ in range(rounds):
        before = len(best)
        best = prune(survey, polish(survey, best))
        say(f'adaptive: polished: {len(best)} stations ({len(best) / bound:.3f} N*)')
        if before - len(best) < POLISH_GAIN * before:
            break
    return best


def polish(survey: Survey, stations: NDArray[np.float64]) -> NDArray[np.float64]:
    """Stations nudged, one at a time, to where they overlap their neighbours least.

    Each station tries 8 directions at POLISH_STEPS of its own radius and takes the position
    that adds the fewest cells seen twice, provided it still sees every cell no other station
    sees; so coverage stays complete and the overlap only falls. Large plans get one pass
    at one step, to stay within the planning-time budget.
    """
    stations = np.array(stations, dtype=np.float64)
    fps = list(footprints(survey, stations))
    counts = np.zeros(survey.surveyed.size, dtype=np.int32)
    for cells in fps:
        counts[cells] += 1
    mark = np.zeros(survey.surveyed.size, dtype=bool)
    b = survey.bathy
    large = len(stations) > POLISH_LARGE
    steps = POLISH_STEPS[1:2] if large else POLISH_STEPS  # large plans: the middle step only
    angles = np.linspace(0.0, 2.0 * np.pi, 8, endpoint=False)
    unit = np.column_stack([np.cos(angles), np.sin(angles)])
    rows, cols = b.cell_of(stations[:, 0], stations[:, 1])
    radius = np.nan_to_num(survey.radius[rows, cols], nan=survey.r_min)
    for _ in range(1 if large else POLISH_PASSES):
        moved = 0
        for i in range(len(stations)):
            old = fps[i]
            counts[old] -= 1
            needed = old[counts[old] == 0]
            best_cost, best_cells, best_xy = np.count_nonzero(counts[old] == 1), old, stations[i]
            tries = np.vstack([stations[i] + f * radius[i] * unit for f in steps])
            tr, tc = b.cell_of(tries[:, 0], tries[:, 1])
            tries = tries[survey.navigable[tr, tc]]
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
        if moved == 0:
            break
    return stations


def _sample_cells(survey: Survey, count: int, per_station: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Surveyed cell centres and radii, strided to about ``per_station`` cells per station."""
    stride = max(1, int(np.sqrt(survey.surveyed.sum() / (per_station * count))))
    mask = np.zeros_like(survey.surveyed)
    mask[stride // 2 :: stride, stride // 2 :: stride] = True
    mask &= survey.surveyed
    if mask.sum() < count:
        mask = survey.surveyed
    rows, cols = np.nonzero(mask)
    b = survey.bathy
    return np.column_stack([b.x0 + cols * b.dx, b.y0 + rows * b.dy]), survey.radius[rows, cols]


def relax(
    survey: Survey,
    stations: NDArray[np.float64],
    *,
    iterations: int = LLOYD_ITERATIONS,
    lp_iterations: int = LP_ITERATIONS,
) -> NDArray[np.float64]:
    """``stations`` moved by weighted Lloyd steps, then by L_p steps (p = LP_POWER).

    Both minimise Σ ρ(x)·|x − s(x)|^p over the surveyed cells, for which the optimal station
    density is ∝ ρ^(2/(2+p)); ρ = r^−(2+p) makes it r⁻² in both. Lloyd (p = 2) spreads the
    stations evenly; larger p weighs the far corners of each Voronoi cell more, closer to the
    covering criterion max |x − s|/r. Each L_p step is an iteratively reweighted centroid.
    """
    count = len(stations)
    pts, r = _sample_cells(survey, count, CELLS_PER_STATION_RELAX)
    for power, steps in ((2.0, iterations), (LP_POWER, lp_iterations)):
        rho = r ** -(2.0 + power)
        for _ in range(steps):
            d, label = cKDTree(stations).query(pts, workers=-1)
            weight = rho if power == 2.0 else rho * np.maximum(d, 1e-12) ** (power - 2.0)
            mass = np.bincount(label, weight, minlength=count)
            alive = mass > 0
            new = stations.copy()
            new[alive, 0] = np.bincount(label, weight * pts[:, 0], minlength=count)[alive] / mass[alive]
            new[alive, 1] = np.bincount(label, weight * pts[:, 1], minlength=count)[alive] / mass[alive]
            new = survey.snap_to_navigable(new)
            shift = float(np.max(np.hypot(*(new - stations).T)))
            stations = new
            if shift < 0.01 * survey.r_min:
                break
    return stations


def refine(
    survey: Survey,
    stations: NDArray[np.float64],
    pts: NDArray[np.float64],
    r: NDArray[np.float64],
    *,
    iterations: int = REFINE_ITERATIONS,
    tau: float | None = None,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Stations moved toward the cells of their Voronoi regions lying beyond ``tau``·r.

    Each step moves a station by half the mean shortfall (d − τr) along the directions of
    its far cells, so far cells on opposite sides balance. Returns the stations and every
    cell's distance to its nearest station in radii.
    """
    tau = REFINE_TAU if tau is None else tau
    k = len(stations)
    watch = np.arange(len(pts))
    for it in range(iterations):
        if it % REFINE_FULL_EVERY == 0:
            watch = np.arange(len(pts))
        d, lab = cKDTree(stations).query(pts[watch], workers=-1)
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
    d, _ = cKDTree(stations).query(pts, workers=-1)
    return stations, d / r


def grow(survey: Survey, stations: NDArray[np.float64], *, rounds: int = GROW_ROUNDS) -> NDArray[np.float64]:
    """Refine, then add stations at the largest unseen patches, until no sampled cell is unseen
    (the exact repair afterwards sees to the cells between samples)."""
    pts, r = _sample_cells(survey, len(stations), CELLS_PER_STATION_GROW)
    for i in range(rounds):
        # Later rounds only settle the few stations just added.
        stations, e = refine(survey, stations, pts, r, iterations=REFINE_ITERATIONS if i == 0 else REFINE_SETTLE)
        centres = _patch_centres(survey, pts, e > 1.0)
        if len(centres) <= GROW_DONE * len(stations):
            break  # the last few patches go to the exact repair
        stations = np.vstack(
            [stations, survey.snap_to_navigable(centres[: max(1, len(centres) * GROW_FRACTION // 10)])]
        )
    return stations


def _patch_centres(survey: Survey, pts: NDArray[np.float64], unseen: NDArray[np.bool_]) -> NDArray[np.float64]:
    """Centres of the connected unseen patches, largest first."""
    b = survey.bathy
    rows, cols = b.cell_of(pts[unseen, 0], pts[unseen, 1])
    grid = np.zeros(survey.surveyed.shape, dtype=bool)
    grid[rows, cols] = True
    labels, n = ndimage.label(grid, structure=np.ones((3, 3), dtype=bool))
    if n == 0:
        return np.zeros((0, 2))
    index = np.arange(1, n + 1)
    sizes = ndimage.sum_labels(grid, labels, index)
    centre = np.asarray(ndimage.center_of_mass(grid, labels, index)).reshape(-1, 2)[np.argsort(-sizes)]
    return np.column_stack([b.x0 + centre[:, 1] * b.dx, b.y0 + centre[:, 0] * b.dy])


def repair(survey: Survey, stations: NDArray[np.float64]) -> NDArray[np.float64]:
    """``stations`` plus one station per unseen patch, repeated until every cell is seen."""
    shape = survey.surveyed.shape
    counts = np.zeros(survey.surveyed.size, dtype=np.int32)
    for cells in footprints(survey, stations):
        counts[cells] += 1
    added: list[tuple[float, float]] = []
    b = survey.bathy
    structure = np.ones((3, 3), dtype=bool)
    while True:
        unseen = survey.surveyed & (counts.reshape(shape) == 0)
        if not unseen.any():
            break
        labels, n = ndimage.label(unseen, structure=structure)
        flat = np.flatnonzero(labels)
        lab = labels.ravel()[flat]
        rows, cols = np.unravel_index(flat, shape)
        xy = np.column_stack([b.x0 + cols * b.dx, b.y0 + rows * b.dy])
        w = survey.radius.ravel()[flat] ** -2.0
        mass = np.bincount(lab, w, minlength=n + 1)
        cx = np.bincount(lab, w * xy[:, 0], minlength=n + 1) / np.maximum(mass, 1e-300)
        cy = np.bincount(lab, w * xy[:, 1], minlength=n + 1) / np.maximum(mass, 1e-300)
        d = np.hypot(xy[:, 0] - cx[lab], xy[:, 1] - cy[lab])
        order = np.lexsort((d, lab))
        first = order[np.r_[True, lab[order][1:] != lab[order][:-1]]]
        for x, y in xy[first]:
            counts[seen_by(survey, float(x), float(y))] += 1
            added.append((float(x), float(y)))
    if not added:
        return stations
    return np.vstack([stations, np.asarray(added)])


def prune(survey: Survey, stations: NDArray[np.float64]) -> NDArray[np.float64]:
    """``stations`` without those whose seen cells are all seen by some other station."""
    fps = list(footprints(survey, stations))
    counts = np.zeros(survey.surveyed.size, dtype=np.int32)
    for cells in fps:
        counts[cells] += 1
    keep = np.ones(len(stations), dtype=bool)
    for i in np.argsort([len(c) for c in fps], kind='stable'):
        cells = fps[i]
        if cells.size == 0 or counts[cells].min() >= 2:
            counts[cells] -= 1
            keep[i] = False
    return stations[keep]
