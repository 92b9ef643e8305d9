"""Analytic checks: 1-D σ-transform, hexagonal spacing, the coverage evaluator, N*, search."""

import math

import numpy as np
import pytest

from lakecover_planner.core.bathymetry import Bathymetry
from lakecover_planner.core.coverage import n_star, report, seen_by, seen_by_each, seen_counts
from lakecover_planner.core.stations.lattice import warped_hex
from lakecover_planner.core.stations.search import minimal_count
from lakecover_planner.core.stations.sigma import sigma_1d, stations_1d
from lakecover_planner.core.survey import make_survey


def flat(depth: float, rows: int, cols: int, step: float) -> Bathymetry:
    """Constant depth on a north-up grid whose lower-left corner is (0, 0)."""
    return Bathymetry(np.full((rows, cols), depth), step / 2, (rows - 0.5) * step, step, -step, None, 'flat')


def test_sigma_1d_on_a_linear_lakebed():
    # depth 1 + x on [0, 1]: σ(1) = ∫ dx / (2 (1+x) tanθ) = ln 2 / (2 tanθ)
    tan = math.tan(math.radians(10.0))
    n = 20000
    edges = np.linspace(0.0, 1.0, n + 1)
    half = (1.0 + 0.5 * (edges[1:] + edges[:-1])) * tan
    sig = sigma_1d(half, 1.0 / n)
    assert sig[-1] == pytest.approx(math.log(2.0) / (2.0 * tan), rel=1e-8)
    # σ⁻¹(t) = exp(2 tanθ t) − 1, so station k of m sits at exp(2 tanθ (k+½) σ(1)/m) − 1
    m = math.ceil(sig[-1])
    xs = stations_1d(half, edges, m)
    expect = np.exp(2 * tan * (np.arange(m) + 0.5) * sig[-1] / m) - 1.0
    assert np.allclose(xs, expect, atol=1e-6)


def test_constant_depth_gives_hexagonal_spacing():
    b = flat(depth=1.0, rows=200, cols=200, step=0.01)  # 2 × 2 square
    s = make_survey(b, half_angle_deg=math.degrees(math.atan(0.1)))  # r = 0.1 everywhere
    pts = warped_hex(s, 1.0)
    from scipy.spatial import cKDTree

    d, _ = cKDTree(pts).query(pts, k=7)
    inner = np.all((pts > 0.3) & (pts < 1.7), axis=1)
    assert np.allclose(d[inner, 1:], math.sqrt(3) * 0.1, rtol=1e-3)  # six neighbours at √3·r
    counts = seen_counts(s, pts)
    gx, gy = np.meshgrid(b.xs(), b.ys())
    interior = (gx > 0.1) & (gx < 1.9) & (gy > 0.1) & (gy < 1.9)
    assert counts[interior].min() >= 1  # the thinnest covering leaves no gap inside
    assert np.mean(counts[interior] >= 2) == pytest.approx(0.209, abs=0.01)  # its 20.9 % lens overlap


def test_evaluator_on_a_hand_computed_case():
    # 5×5 unit cells, depth 1, θ = 45° → r = 1: the centre station sees itself and its 4 neighbours
    b = Bathymetry(np.ones((5, 5)), 0.5, 4.5, 1.0, -1.0)
    s = make_survey(b, half_angle_deg=45.0)
    cells = seen_by(s, 2.5, 2.5)
    assert sorted(cells.tolist()) == [7, 11, 12, 13, 17]
    counts = seen_counts(s, np.array([[2.5, 2.5], [3.5, 2.5]]))
    rep = report(s, np.array([[2.5, 2.5], [3.5, 2.5]]), counts)
    # union = 5 + 5 − 2 shared cells = 8 of 25 seen; 2 seen twice; mean times seen = 10/25
    assert rep.coverage == pytest.approx(8 / 25) and rep.overlap == pytest.approx(2 / 25)
    assert rep.redundancy == pytest.approx(10 / 25 - 1) and rep.unseen_cells == 17


def test_seen_by_is_every_cell_within_its_radius_by_brute_force():
    # a bed of shallows beside one deep hole (r_max 8× the median radius) and land: seen_by and
    # seen_by_each look in the window of the largest radius near the station only, and find, in
    # order, every cell with d² ≤ r²(1 + 1e-9) among all the cells
    rng = np.random.default_rng(5)
    depth = 1.0 + rng.random((60, 70))
    depth[40:44, 50:54] = 12.0
    depth[10:14, 5:30] = np.nan
    b = Bathymetry(depth, 0.5, 59.5, 1.0, -1.0)
    s = make_survey(b, half_angle_deg=45.0)
    rows, cols = np.nonzero(np.isfinite(s.radius))
    xy = b.centres(rows, cols)
    flat_idx = rows * 70 + cols
    r2 = s.radius[rows, cols] ** 2 * (1 + 1e-9)

    def brute(x, y):
        d2 = (xy[:, 1] - y) ** 2 + (xy[:, 0] - x) ** 2
        return flat_idx[d2 <= r2]

    stations = np.vstack([rng.random((40, 2)) * [70, 60], [[51.7, 17.2], [35.0, 11.5], [3.0, 58.0]]])
    for x, y in stations:
        assert np.array_equal(seen_by(s, float(x), float(y)), brute(x, y))
    for k in range(0, len(stations), 4):
        group = stations[k] + rng.normal(size=(6, 2)) * 3.0
        for got, (x, y) in zip(seen_by_each(s, group), group, strict=True):
            assert np.array_equal(got, brute(x, y))
    hole = {r * 70 + c for r in range(40, 44) for c in range(50, 54)}  # all within r = 12 of the station in it
    assert s.r_max > 7 * np.median(s.radius[rows, cols]) and hole <= set(seen_by(s, 51.7, 17.2).tolist())


def test_draft_shrinks_the_footprint():
    b = Bathymetry(np.full((5, 5), 2.0), 0.5, 4.5, 1.0, -1.0)
    s = make_survey(b, half_angle_deg=45.0, draft=1.0)  # r = (2 − 1)·tan45° = 1
    assert len(seen_by(s, 2.5, 2.5)) == 5


def test_n_star_constant_depth():
    b = flat(depth=1.0, rows=100, cols=100, step=0.01)
    s = make_survey(b, half_angle_deg=math.degrees(math.atan(0.05)))
    assert n_star(s) == pytest.approx(1.0 / (1.5 * math.sqrt(3) * 0.05**2), rel=1e-9)


def test_minimal_count_search():
    calls = []

    def covers(n):
        calls.append(n)
        return n >= 37

    assert minimal_count(covers) == 37
    assert len(calls) <= 2 * math.ceil(math.log2(37)) + 2
    with pytest.raises(ValueError):
        minimal_count(lambda n: False, limit=64)
