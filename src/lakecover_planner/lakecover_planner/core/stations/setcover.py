"""Local re-solves of a station set as a small set-cover problem.

A window of the plan (the stations near a point) is taken out; the cells only they saw,
plus any unseen cells given, become the elements of a set-cover problem whose sets are the
footprints of candidate positions (the old stations, the given cells, the window's centre
and a lattice of cell centres at a third of the local radius). Its LP relaxation, solved with HiGHS, bounds how few
stations can do the window's work; when that bound allows fewer than the window had, the LP
solution is rounded greedily and the cheaper of the rounded and the old arrangement is put
back. Every element stays covered, so coverage never falls.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import linprog
from scipy.sparse import csc_matrix, csr_matrix

from lakecover_planner.core.coverage import Cover, seen_within
from lakecover_planner.core.survey import Survey

CANDIDATE_PITCH = 1.0 / 3.0  # candidate lattice pitch, in local radii
CANDIDATE_MARGIN = 0.7  # candidates reach this many local radii beyond the window's stations
FOOTPRINT_BATCH = 128  # candidates whose footprints are computed together


def resolve_window(
    cover: Cover, x: float, y: float, reach: float, radius: float, unseen: NDArray[np.intp] | None = None
) -> int:
    """Re-solve the stations within ``reach`` of (x, y) together with any ``unseen`` cells.

    ``radius`` is the local footprint radius (grid units), which sizes the candidate lattice.
    Returns the change in the station count (negative when stations were saved).
    """
    survey = cover.survey
    b = survey.bathy
    unseen = np.zeros(0, dtype=np.intp) if unseen is None else unseen
    window = cover.near(x, y, reach)
    old = cover.xy[window]
    cover.remove(window)
    cells = np.unique(np.concatenate([cover.cells[i] for i in window] + [unseen]))
    elements = cells[cover.counts[cells] == 0]
    if elements.size == 0:
        return -len(window)
    rows, cols = np.unravel_index(unseen, survey.surveyed.shape)
    at_cells = b.centres(rows, cols)
    centre = survey.snap_to_navigable(np.array([[x, y]]))
    candidates = np.vstack([old, at_cells, centre, _lattice(survey, np.vstack([old, at_cells, centre]), radius)])
    matrix = _distinct_rows(_cover_matrix(survey, candidates, elements))
    k = len(old)
    extra = _greedy(matrix[:, k:], np.zeros(matrix.shape[1] - k), given=matrix[:, :k])
    kept = np.concatenate([np.arange(k), k + extra])  # the old stations, plus what the cells need
    chosen = _fewest(matrix, limit=len(kept))
    chosen = kept if chosen is None else chosen
    cover.add_nearby(candidates[chosen])
    return len(chosen) - len(window)


def _lattice(survey: Survey, around: NDArray[np.float64], radius: float) -> NDArray[np.float64]:
    """Navigable cell centres on a lattice of pitch CANDIDATE_PITCH·radius around some points."""
    b = survey.bathy
    pitch = max(CANDIDATE_PITCH * radius, abs(b.dx), abs(b.dy))
    lo = around.min(axis=0) - CANDIDATE_MARGIN * radius
    hi = around.max(axis=0) + CANDIDATE_MARGIN * radius
    gx, gy = np.meshgrid(np.arange(lo[0], hi[0] + pitch / 2, pitch), np.arange(lo[1], hi[1] + pitch / 2, pitch))
    pts = np.column_stack([gx.ravel(), gy.ravel()])
    pts = pts[survey.over_water(pts)]
    rows, cols = b.cell_of(pts[:, 0], pts[:, 1])
    flat = np.unique(rows * survey.surveyed.shape[1] + cols)
    return b.centres(*np.unravel_index(flat, survey.surveyed.shape))


def _cover_matrix(survey: Survey, candidates: NDArray[np.float64], elements: NDArray[np.intp]) -> csr_matrix:
    """Elements × candidates incidence: which candidate sees which element (as :func:`.coverage.seen_by`
    finds, with its float formulas, computed over the elements only)."""
    b = survey.bathy
    rows, cols = np.unravel_index(elements, survey.surveyed.shape)
    ys, xs = b.y0 + b.dy * rows, b.x0 + b.dx * cols
    r = survey.radius.ravel()[elements]
    r2 = seen_within(r)
    cand = np.asarray(candidates, dtype=np.float64).reshape(-1, 2)
    hit_rows, hit_cols = [], []
    for j0 in range(0, len(cand), FOOTPRINT_BATCH):
        part = cand[j0 : j0 + FOOTPRINT_BATCH]
        d2 = (ys[None, :] - part[:, 1, None]) ** 2 + (xs[None, :] - part[:, 0, None]) ** 2
        j, i = np.nonzero(d2 <= r2[None, :])  # candidate by candidate, elements in order
        hit_rows.append(i)
        hit_cols.append(j + j0)
    r_, c_ = np.concatenate(hit_rows), np.concatenate(hit_cols)
    return csr_matrix((np.ones(len(r_)), (r_, c_)), shape=(len(elements), len(cand)))


def _distinct_rows(matrix: csr_matrix) -> csr_matrix:
    """``matrix`` without repeated rows (cells seen by exactly the same candidates)."""
    keys = matrix @ np.random.default_rng(0).random((matrix.shape[1], 2))
    _, first = np.unique(keys.round(9), axis=0, return_index=True)
    return matrix[np.sort(first)]


def _fewest(matrix: csr_matrix, *, limit: int) -> NDArray[np.intp] | None:
    """Columns covering every row, fewer than ``limit``, or None when the LP bound or the
    rounding cannot beat it."""
    if _packing(matrix) >= limit:  # no cover, nor the LP, has fewer: the LP would say so, more slowly
        return None
    n = matrix.shape[1]
    lp = linprog(np.ones(n), A_ub=-matrix, b_ub=-np.ones(matrix.shape[0]), bounds=(0.0, 1.0), method='highs-ipm')
    if lp.x is None or math.ceil(lp.fun - 1e-6) >= limit:
        return None
    chosen = _greedy(matrix, lp.x)
    return chosen if len(chosen) < limit else None


def _packing(matrix: csr_matrix) -> int:
    """How many rows a greedy packing takes (rows no column covers two of; rows in fewer columns
    first): a lower bound on every cover, and on the LP relaxation (sum its constraints over them)."""
    m = csr_matrix(matrix)
    used = np.zeros(m.shape[1], dtype=bool)
    taken = 0
    for i in np.argsort(np.diff(m.indptr), kind='stable'):
        cols = m.indices[m.indptr[i] : m.indptr[i + 1]]
        if cols.size and not used[cols].any():
            used[cols] = True
            taken += 1
    return taken


def _greedy(matrix: csr_matrix, weight: NDArray[np.float64], given: csr_matrix | None = None) -> NDArray[np.intp]:
    """Columns taken in falling ``weight`` until every row not covered by ``given`` is covered,
    then those made redundant by later ones dropped."""
    m = csc_matrix(matrix)
    covered = np.zeros(m.shape[0], dtype=bool) if given is None else np.asarray(given.sum(axis=1)).ravel() > 0
    chosen = []
    for j in np.argsort(-weight, kind='stable'):
        if covered.all():
            break
        rows = m.indices[m.indptr[j] : m.indptr[j + 1]]
        if rows.size and not covered[rows].all():
            chosen.append(j)
            covered[rows] = True
    base = np.zeros(m.shape[0], dtype=np.int64) if given is None else np.asarray(given.sum(axis=1)).ravel()
    counts = base + np.asarray(m[:, chosen].sum(axis=1)).ravel()
    kept = []
    for j in reversed(chosen):
        rows = m.indices[m.indptr[j] : m.indptr[j + 1]]
        if counts[rows].min() >= 2:
            counts[rows] -= 1
        else:
            kept.append(j)
    return np.asarray(sorted(kept), dtype=np.intp)
