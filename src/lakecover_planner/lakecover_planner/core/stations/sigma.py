"""The thesis's σ-transform methods, kept so that results can be compared with it.

* :func:`sigma_1d` — thesis §2.1: σ(x) = ∫₀ˣ dt / (2·ρ(t)) counts stations along a line where
  ρ is the half-width a station sees; n = ⌈σ(L)⌉ stations sit at σ⁻¹ of evenly spaced values.
* :func:`plan_sigma1d` — §2.1 applied in slices of a 2-D lake, n raised per slice until the
  slice is seen (the thesis's iteration), the slice count found by exponential+binary search.
* :func:`plan_sigma2d` — §2.2 exactly as published: r = f²/∬f², h₁(x) = ∫r(x,t)dt,
  u = ∫₀ˣh₁, v = ∫₀ʸ r/h₁, stations σ(Γ) for a k×k grid Γ on the unit square R.
* :func:`plan_sigma2d_sqrt` — the thesis's proposed fix σ = σ₂∘σ₁, each a 1-D transform with
  Jacobian √r along one axis (x, then y), applied to Γ the same way.

R is the bounding box of the grid, normalised to the unit square; off-survey cells have r = 0.
Stations that fall off navigable water are moved to the nearest navigable cell.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from lakecover_planner.core.coverage import seen_counts
from lakecover_planner.core.stations.search import minimal_count
from lakecover_planner.core.survey import Survey


def sigma_1d(half_width: NDArray[np.float64], step: float) -> NDArray[np.float64]:
    """σ at the cell edges of a line of cells: σ(x) = ∫₀ˣ dt / (2ρ(t)), ρ = seen half-width."""
    return np.concatenate([[0.0], np.cumsum(step / (2.0 * half_width))])


def stations_1d(half_width: NDArray[np.float64], x_edges: NDArray[np.float64], n: int) -> NDArray[np.float64]:
    """n positions σ⁻¹((k + ½)·σ(L)/n), k = 0..n−1, along a line of cells."""
    sig = sigma_1d(half_width, float(x_edges[1] - x_edges[0]))
    targets = (np.arange(n) + 0.5) * sig[-1] / n
    return np.interp(targets, sig, x_edges)


def _grid_view(survey: Survey) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Depth (0 off the survey) with rows south→north and columns west→east, and the axes."""
    b = survey.bathy
    depth = np.where(survey.surveyed, b.depth - survey.draft, 0.0)
    xs, ys = b.xs(), b.ys()
    if b.dy < 0:
        depth, ys = depth[::-1], ys[::-1]
    if b.dx < 0:
        depth, xs = depth[:, ::-1], xs[::-1]
    return depth, xs, ys


def plan_sigma1d(survey: Survey, *, slices: int = 0) -> NDArray[np.float64]:
    """σ-transform per horizontal slice; ``slices`` = 0 searches the minimal slice count."""
    b = survey.bathy
    _, _xs, ys = _grid_view(survey)
    height = float(ys[-1] - ys[0] + abs(b.dy))

    def plan(m: int) -> NDArray[np.float64] | None:
        h = height / m
        out = []
        for k in range(m):
            y_lo, y_hi = ys[0] - abs(b.dy) / 2 + k * h, ys[0] - abs(b.dy) / 2 + (k + 1) * h
            rows = np.flatnonzero((survey.bathy.ys() >= y_lo) & (survey.bathy.ys() < y_hi))
            if rows.size == 0:
                continue
            pts = _slice_stations(survey, rows, 0.5 * (y_lo + y_hi), h)
            if pts is None:
                return None
            out.append(pts)
        return np.vstack(out) if out else np.zeros((0, 2))

    if slices <= 0:
        slices = minimal_count(lambda m: plan(m) is not None, start=max(1, int(height / (2 * survey.r_max))))
    result = plan(slices)
    if result is None:
        raise ValueError(f'{slices} slices are too wide for the shallowest footprint')
    return result


def _slice_stations(survey: Survey, rows: NDArray[np.intp], y_mid: float, h: float) -> NDArray[np.float64] | None:
    """Stations on the slice's centre line seeing every surveyed cell of ``rows``, or None if a
    footprint is narrower than the slice."""
    b = survey.bathy
    r = survey.radius[rows]
    col_r = np.where(np.any(survey.surveyed[rows], axis=0), np.nanmin(np.where(np.isnan(r), np.inf, r), axis=0), np.nan)
    reach = col_r**2 - (h / 2) ** 2
    wet = np.isfinite(col_r)
    if np.any(wet & (reach <= 0)):
        return None
    half = np.sqrt(np.where(wet, reach, 1.0))
    target = np.zeros(survey.surveyed.shape, dtype=bool)
    target[rows] = survey.surveyed[rows]
    out = []
    cols = np.flatnonzero(wet)
    if cols.size == 0:
        return np.zeros((0, 2))
    runs = np.split(cols, np.flatnonzero(np.diff(cols) > 1) + 1)
    for run in runs:
        x_edges = b.x0 + b.dx * np.concatenate([[run[0] - 0.5], run + 0.5])
        if b.dx < 0:
            x_edges = x_edges[::-1]
        hw = half[run] if b.dx > 0 else half[run][::-1]
        n = max(1, math.ceil(sigma_1d(hw, abs(b.dx))[-1]))
        run_target = np.zeros_like(target)
        run_target[:, run] = target[:, run]
        while True:
            xs = stations_1d(hw, x_edges, n)
            pts = survey.snap_to_navigable(np.column_stack([xs, np.full(n, y_mid)]))
            if np.all(seen_counts(survey, pts)[run_target] > 0) or n > 4 * len(run):
                break
            n += 1
        out.append(pts)
    return np.vstack(out)


def _unit_square_tables(survey: Survey) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """r = f²/∬f² on the unit square, with the cell-edge coordinates in [0, 1] of both axes."""
    depth, xs, ys = _grid_view(survey)
    r = depth**2
    r = r / r.mean()
    return r, np.linspace(0.0, 1.0, len(xs) + 1), np.linspace(0.0, 1.0, len(ys) + 1)


def _to_grid(survey: Survey, uv: NDArray[np.float64]) -> NDArray[np.float64]:
    xmin, ymin, xmax, ymax = survey.bathy.bounds()
    pts = np.column_stack([xmin + uv[:, 0] * (xmax - xmin), ymin + uv[:, 1] * (ymax - ymin)])
    return np.unique(survey.snap_to_navigable(pts), axis=0)  # points snapped onto one cell count once


def _column_cdf(density: NDArray[np.float64]) -> NDArray[np.float64]:
    """Per-column normalised cumulative integral at row edges (identity where a column is 0)."""
    cum = np.concatenate([np.zeros((1, density.shape[1])), np.cumsum(density, axis=0)], axis=0)
    total = cum[-1]
    flat = np.linspace(0.0, 1.0, density.shape[0] + 1)[:, None]
    return np.where(total > 0, cum / np.where(total > 0, total, 1.0), flat)


def _grid_points(k: int) -> NDArray[np.float64]:
    centres = (np.arange(k) + 0.5) / k
    gx, gy = np.meshgrid(centres, centres)
    return np.column_stack([gx.ravel(), gy.ravel()])


def sigma2d_map(survey: Survey, pts: NDArray[np.float64]) -> NDArray[np.float64]:
    """σ(x, y) = (u(x), v(x, y)) of §2.2 for unit-square points (det J_σ = r)."""
    r, xe, ye = _unit_square_tables(survey)
    h1 = r.mean(axis=0)  # ∫₀¹ r(x, t) dt per column
    u_edges = np.concatenate([[0.0], np.cumsum(h1) / len(h1)])
    v_tab = _column_cdf(r)  # ∫₀ʸ r/h₁ dt per column, at row edges
    col = np.clip((pts[:, 0] * r.shape[1]).astype(np.intp), 0, r.shape[1] - 1)
    u = np.interp(pts[:, 0], xe, u_edges)
    v = np.array([np.interp(y, ye, v_tab[:, c]) for y, c in zip(pts[:, 1], col, strict=False)])
    return np.column_stack([u, v])


def sigma2d_sqrt_map(survey: Survey, pts: NDArray[np.float64]) -> NDArray[np.float64]:
    """σ₂∘σ₁: σ₁ stretches x by √r per row, σ₂ stretches y by √r per σ₁-column."""
    r, xe, ye = _unit_square_tables(survey)
    s = np.sqrt(r)
    u_tab = _column_cdf(s.T).T  # per row, normalised ∫₀ˣ √r, at column edges
    row = np.clip((pts[:, 1] * r.shape[0]).astype(np.intp), 0, r.shape[0] - 1)
    u = np.array([np.interp(x, xe, u_tab[i]) for x, i in zip(pts[:, 0], row, strict=False)])
    # √r seen along a σ₁-column: at each row, the x whose σ₁ image is u.
    u_grid = (np.arange(r.shape[1]) + 0.5) / r.shape[1]
    x_back = np.stack([np.interp(u_grid, u_tab[i], xe) for i in range(r.shape[0])])
    cols = np.clip((x_back * r.shape[1]).astype(np.intp), 0, r.shape[1] - 1)
    s_back = s[np.arange(r.shape[0])[:, None], cols]
    v_tab = _column_cdf(s_back)
    ucol = np.clip((u * r.shape[1]).astype(np.intp), 0, r.shape[1] - 1)
    v = np.array([np.interp(y, ye, v_tab[:, c]) for y, c in zip(pts[:, 1], ucol, strict=False)])
    return np.column_stack([u, v])


def _plan_grid_map(survey: Survey, points: int, mapping) -> NDArray[np.float64]:
    def stations(k: int) -> NDArray[np.float64]:
        return _to_grid(survey, mapping(survey, _grid_points(k)))

    if points > 0:
        return stations(max(1, round(math.sqrt(points))))

    def covers(k: int) -> bool:
        return bool(np.all(seen_counts(survey, stations(k))[survey.surveyed] > 0))

    k = minimal_count(covers, start=max(1, int(math.sqrt(points or 1))), limit=4096)
    return stations(k)


def plan_sigma2d(survey: Survey, *, points: int = 0) -> NDArray[np.float64]:
    """§2.2 as published on a k×k grid; ``points`` = 0 searches the minimal covering k."""
    return _plan_grid_map(survey, points, sigma2d_map)


def plan_sigma2d_sqrt(survey: Survey, *, points: int = 0) -> NDArray[np.float64]:
    """The √r-per-axis fix on a k×k grid; ``points`` = 0 searches the minimal covering k."""
    return _plan_grid_map(survey, points, sigma2d_sqrt_map)
