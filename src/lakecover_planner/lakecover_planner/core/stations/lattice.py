"""Hexagonal station lattices laid in a depth-warped plane.

The warp stretches each axis by 1/r (r = footprint radius): U = ∫ dx / r along every row,
then V = ∫ dy / r along every line of constant U. Where r is constant this is a similarity,
so a hexagonal lattice of spacing √3·c in (U, V) maps back to the thinnest disc covering
(c = 1); where r varies slowly the lattice spacing follows √3·r.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from lakecover_planner.core.survey import Survey

SQRT3 = float(np.sqrt(3.0))


def warped_hex(survey: Survey, scale: float, radius: NDArray[np.float64] | None = None) -> NDArray[np.float64]:
    """Hex lattice points (K×2, grid units) of spacing √3·scale·r over the navigable water.

    ``radius`` overrides the footprint radii (e.g. a constant for the uniform baseline);
    cells off the survey take the largest radius so that they cost few lattice points.
    """
    b = survey.bathy
    base = survey.radius if radius is None else radius
    r = np.where(survey.surveyed, base, np.nanmax(base[survey.surveyed]))[::-1]  # row 0 = south
    xs, ys = b.xs(), b.ys()[::-1]
    dx, dy = abs(b.dx), abs(b.dy)
    if b.dx < 0:
        xs, r = xs[::-1], r[:, ::-1]
    x_edges = np.concatenate([[xs[0] - dx / 2], xs + dx / 2])
    y_edges = np.concatenate([[ys[0] - dy / 2], ys + dy / 2])
    u_rows = np.concatenate([np.zeros((r.shape[0], 1)), np.cumsum(dx / r, axis=1)], axis=1)
    u_max = float(u_rows[:, -1].max())
    u_grid = np.linspace(0.0, u_max, max(int(u_max * 4) + 2, 2))
    x_at = np.stack([np.interp(u_grid, u_rows[i], x_edges, right=np.nan) for i in range(r.shape[0])])
    col = np.clip(np.nan_to_num((x_at - xs[0]) / dx, nan=0.0).round().astype(np.intp), 0, len(xs) - 1)
    r_at = np.where(np.isnan(x_at), np.nanmax(r), r[np.arange(r.shape[0])[:, None], col])
    v_cols = np.concatenate([np.zeros((1, len(u_grid))), np.cumsum(dy / r_at, axis=0)], axis=0)

    step_u, step_v = SQRT3 * scale, 1.5 * scale
    v_max = float(v_cols[-1].max())
    out: list[tuple[float, float]] = []
    for k, v in enumerate(np.arange(0.5 * scale, v_max + scale, step_v)):
        us = np.arange((k % 2) * step_u / 2, u_max + step_u, step_u)
        j = np.minimum(np.searchsorted(u_grid, us), len(u_grid) - 1)
        for u, jj in zip(us, j, strict=False):
            column = v_cols[:, jj]
            if v > column[-1]:
                continue
            y = float(np.interp(v, column, y_edges))
            i = min(max(int((y - y_edges[0]) / dy), 0), r.shape[0] - 1)
            x = float(np.interp(u, u_rows[i], x_edges, right=np.nan))
            if np.isfinite(x):
                out.append((x, y))
    return _onto_water(survey, np.asarray(out, dtype=np.float64).reshape(-1, 2), step_u * float(np.nanmin(r)))


def _onto_water(survey: Survey, pts: NDArray[np.float64], reach: float) -> NDArray[np.float64]:
    """Lattice points off navigable water moved to the nearest navigable cell when one is
    within ``reach`` (so shores and grid edges stay covered), dropped otherwise."""
    snapped = survey.snap_to_navigable(pts)
    moved = np.hypot(*(snapped - pts).T)
    return np.unique(snapped[moved <= reach], axis=0)
