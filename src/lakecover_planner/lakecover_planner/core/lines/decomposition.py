"""Boustrophedon cell decomposition of the surveyed area, for lines along a direction.

The survey masks are resampled onto a raster turned to the line direction φ (u along the
lines, v across, one bathymetry cell step apart). Each raster row splits into runs of
surveyed cells; runs of neighbouring rows that overlap one-to-one belong to the same cell,
and a cell ends where a run splits or merges (an island, a bay, excluded shallows): the
raster form of the boustrophedon decomposition (Choset 2000). Every cell is monotone
across v, so each line offset meets it in one run.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from lakecover_planner.core.survey import Survey


@dataclass(frozen=True)
class Frame:
    """A raster turned by φ: u = x·cosφ + y·sinφ, v = −x·sinφ + y·cosφ, samples at u0 + i·h, v0 + j·h."""

    phi: float
    u0: float
    v0: float
    h: float
    shape: tuple[int, int]  # (rows along v, columns along u)

    def to_xy(self, u: NDArray[np.float64], v: NDArray[np.float64]) -> NDArray[np.float64]:
        c, s = math.cos(self.phi), math.sin(self.phi)
        u, v = np.asarray(u, dtype=np.float64), np.asarray(v, dtype=np.float64)
        return np.column_stack([u * c - v * s, u * s + v * c])


@dataclass(frozen=True)
class Raster:
    """The survey resampled onto a :class:`Frame` (nearest bathymetry cell)."""

    frame: Frame
    surveyed: NDArray[np.bool_]
    navigable: NDArray[np.bool_]
    radius: NDArray[np.float64]  # footprint radius, NaN off the surveyed cells


@dataclass(frozen=True)
class Cell:
    """Rows j (consecutive) of a raster and the surveyed run [lo, hi] (columns) in each."""

    rows: NDArray[np.intp]
    lo: NDArray[np.intp]
    hi: NDArray[np.intp]

    @property
    def area_cells(self) -> int:
        return int(np.sum(self.hi - self.lo + 1))


Cells = NDArray[np.bool_] | tuple[NDArray[np.intp], NDArray[np.intp]]  # a grid mask, or (rows, cols)


def raster(survey: Survey, phi: float, within: Cells | None = None) -> Raster:
    """The survey masks on a raster turned to φ, over the surveyed cells (of ``within`` if given:
    a grid mask, or the rows and columns of the cells, which is quicker for a small part)."""
    b = survey.bathy
    h = min(abs(b.dx), abs(b.dy))
    rows, cols = np.nonzero(survey.surveyed if within is None else within) if not isinstance(within, tuple) else within
    r0, c0 = int(rows.min()), int(cols.min())
    local = np.zeros((int(rows.max()) - r0 + 1, int(cols.max()) - c0 + 1), dtype=bool)
    local[rows - r0, cols - c0] = True
    xy = b.centres(rows, cols)
    c, s = math.cos(phi), math.sin(phi)
    u = xy[:, 0] * c + xy[:, 1] * s
    v = -xy[:, 0] * s + xy[:, 1] * c
    u0, v0 = float(u.min()) - h, float(v.min()) - h
    nu = math.ceil((float(u.max()) + h - u0) / h) + 1
    nv = math.ceil((float(v.max()) + h - v0) / h) + 1
    frame = Frame(phi, u0, v0, h, (nv, nu))
    gu = u0 + h * np.arange(nu)
    gv = v0 + h * np.arange(nv)
    px = gu[None, :] * c - gv[:, None] * s
    py = gu[None, :] * s + gv[:, None] * c
    xmin, ymin, xmax, ymax = b.bounds()
    inside = (px >= xmin) & (px <= xmax) & (py >= ymin) & (py <= ymax)
    r, cc = b.cell_of(px, py)
    lr, lc = r - r0, cc - c0
    ok = inside & (lr >= 0) & (lr < local.shape[0]) & (lc >= 0) & (lc < local.shape[1])
    member = np.zeros_like(ok)
    member[ok] = local[lr[ok], lc[ok]]
    return Raster(frame, member, inside & survey.station_water[r, cc], np.where(inside, survey.radius[r, cc], np.nan))


def _runs(row: NDArray[np.bool_]) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """Starts and ends (inclusive) of the True runs of a row."""
    d = np.diff(np.concatenate([[0], row.view(np.int8), [0]]))
    return np.flatnonzero(d == 1), np.flatnonzero(d == -1) - 1


def decompose(mask: NDArray[np.bool_]) -> list[Cell]:
    """Boustrophedon cells of a raster mask (rows = v), each a chain of one-to-one overlapping runs."""
    cells: list[list[tuple[int, int, int]]] = []
    prev_lo = prev_hi = np.zeros(0, dtype=np.intp)
    prev_cell: list[int] = []
    d = np.diff(np.pad(mask, ((0, 0), (1, 1))).view(np.int8), axis=1)
    sr, sc = np.nonzero(d == 1)  # row-major: runs in row order, left to right
    _, ec = np.nonzero(d == -1)
    bounds = np.searchsorted(sr, np.arange(mask.shape[0] + 1))
    for j in range(mask.shape[0]):
        lo, hi = sc[bounds[j] : bounds[j + 1]], ec[bounds[j] : bounds[j + 1]] - 1
        # run i of this row overlaps run k of the previous row when lo_i <= hi_k and lo_k <= hi_i
        ov = (lo[:, None] <= prev_hi[None, :]) & (prev_lo[None, :] <= hi[:, None])
        up = ov.sum(axis=1)
        down = ov.sum(axis=0)
        cell_of_run = []
        for i in range(len(lo)):
            if up[i] == 1:
                k = int(np.flatnonzero(ov[i])[0])
                if down[k] == 1:
                    cid = prev_cell[k]
                    cells[cid].append((j, int(lo[i]), int(hi[i])))
                    cell_of_run.append(cid)
                    continue
            cells.append([(j, int(lo[i]), int(hi[i]))])
            cell_of_run.append(len(cells) - 1)
        prev_lo, prev_hi, prev_cell = lo, hi, cell_of_run
    out = []
    for chain in cells:
        a = np.asarray(chain, dtype=np.intp)
        out.append(Cell(a[:, 0], a[:, 1], a[:, 2]))
    return out


def cell_mask(shape: tuple[int, int], cell: Cell) -> NDArray[np.bool_]:
    """A cell as a boolean raster."""
    m = np.zeros(shape, dtype=bool)
    for j, a, b in zip(cell.rows, cell.lo, cell.hi, strict=True):
        m[j, a : b + 1] = True
    return m
