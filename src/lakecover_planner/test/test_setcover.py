"""Window re-solves as set cover: hand-made instances with known optima, and the invariants
on a real grid (coverage never lost, counts kept exact)."""

import numpy as np
from scipy.sparse import csr_matrix

from lakecover_planner.core.bathymetry import Bathymetry
from lakecover_planner.core.coverage import Cover, seen_by, seen_counts
from lakecover_planner.core.stations.adaptive import close_holes
from lakecover_planner.core.stations.lattice import SQRT3
from lakecover_planner.core.stations.setcover import _cover_matrix, _fewest, _greedy, _packing, resolve_window
from lakecover_planner.core.survey import make_survey


def incidence(sets: list[set[int]], n_rows: int) -> csr_matrix:
    rows = [r for s in sets for r in sorted(s)]
    cols = [j for j, s in enumerate(sets) for _ in s]
    return csr_matrix((np.ones(len(rows)), (rows, cols)), shape=(n_rows, len(sets)))


# Six elements; the two halves {0,1,2} and {3,4,5} cover them, the pairs need three.
HALVES = incidence([{0, 3}, {1, 4}, {2, 5}, {0, 1, 2}, {3, 4, 5}], 6)


def test_fewest_finds_the_two_halves():
    assert list(_fewest(HALVES, limit=3)) == [3, 4]


def test_fewest_gives_up_when_the_lp_bound_cannot_beat_the_limit():
    assert _fewest(HALVES, limit=2) is None


def test_packing_bounds_the_cover_from_below():
    # Rows 0 and 4 share no set ({0,3} and {1,4}, {0,1,2} and {3,4,5}), and any third row shares one with them.
    assert _packing(HALVES) == 2
    # Three disjoint pairs: one row of each.
    pairs = incidence([{0, 1}, {2, 3}, {4, 5}], 6)
    assert _packing(pairs) == 3
    # A row no set covers is no part of a packing.
    assert _packing(incidence([{0}, {1}], 3)) == 2


def test_fewest_skips_the_lp_only_when_its_answer_is_known():
    assert _fewest(incidence([{0, 1}, {2, 3}, {4, 5}], 6), limit=3) is None  # packing 3: three sets needed
    assert list(_fewest(incidence([{0, 1}, {2, 3}, {4, 5}, {0, 1, 2, 3}], 6), limit=3)) == [2, 3]


def test_greedy_covers_what_the_given_columns_leave():
    given = incidence([{0, 1, 2}], 6)
    sets = incidence([{0, 3}, {1, 4}, {2, 5}, {3, 4, 5}], 6)
    assert list(_greedy(sets, np.array([1.0, 1.0, 1.0, 4.0]), given=given)) == [3]
    # By weight the pairs come first, and each is then the only one to see its element.
    assert list(_greedy(sets, np.array([4.0, 3.0, 2.0, 1.0]), given=given)) == [0, 1, 2]


def test_greedy_drops_columns_made_redundant_by_later_ones():
    sets = incidence([{0, 3}, {1, 4}, {2, 5}, {0, 1, 2}, {3, 4, 5}], 6)
    # {0,3} is taken first by weight, then the two halves, which make it redundant.
    assert list(_greedy(sets, np.array([5.0, 1.0, 1.0, 4.0, 3.0]))) == [3, 4]


def flat_survey(depth: float = 1.0, size: int = 60):
    """A square of constant depth: θ = 45° makes the footprint radius equal the depth."""
    grid = np.full((size, size), depth)
    return make_survey(Bathymetry(grid, 0.5, size - 0.5, 1.0, -1.0, None, 'flat'), half_angle_deg=45.0)


def hex_covering(r: float, size: int) -> np.ndarray:
    """Hexagonal stations of spacing √3·r over the square (snapped inside at the far edges)."""
    pts = []
    for k, y in enumerate(np.arange(0.0, size + 1.5 * r, 1.5 * r)):
        for x in np.arange((k % 2) * SQRT3 * r / 2, size + SQRT3 * r, SQRT3 * r):
            pts.append((min(x, size - 0.5), min(y, size - 0.5)))
    return np.unique(np.asarray(pts), axis=0)


def assert_counts_exact(cover: Cover) -> None:
    fresh = seen_counts(cover.survey, cover.stations()).ravel()
    assert np.array_equal(fresh, cover.counts)
    assert fresh[cover.survey.surveyed.ravel()].min() >= 1


def test_a_duplicated_station_is_resolved_away():
    survey = flat_survey(depth=8.0)
    stations = hex_covering(8.0, 60)
    doubled = np.vstack([stations, stations[10:11] + 0.5])
    cover = Cover.of(survey, doubled)
    change = resolve_window(cover, *doubled[-1], 3.0 * 8.0, 8.0)
    assert change <= -1
    assert_counts_exact(cover)


def test_a_hole_is_closed_without_losing_coverage():
    survey = flat_survey(depth=8.0)
    stations = hex_covering(7.6, 60)  # 5 % of slack, as a settled plan has
    holed = np.delete(stations, 12, axis=0)
    assert seen_counts(survey, holed)[survey.surveyed].min() == 0
    closed = close_holes(survey, holed, 3.0)
    assert seen_counts(survey, closed)[survey.surveyed].min() >= 1
    assert len(closed) <= len(stations)  # at most the station taken out comes back


def test_cover_matrix_matches_the_footprints_of_each_candidate():
    # A sloping bed with land holes, so radii differ cell by cell; candidates on and off cell centres,
    # a few exactly a cell's radius away (on its rim: seen, as seen_by has it).
    rng = np.random.default_rng(7)
    depth = 2.0 + 6.0 * rng.random((40, 50))
    depth[10:14, 20:30] = np.nan
    survey = make_survey(Bathymetry(depth, 0.5, 39.5, 1.0, -1.0, None, 'bumpy'), half_angle_deg=45.0)
    elements = np.sort(rng.choice(np.flatnonzero(survey.surveyed), 300, replace=False))
    candidates = np.vstack([rng.uniform(0.0, 50.0, (200, 2)), survey.bathy.centres(*divmod(elements[:5], 50))])
    ex, ey = survey.bathy.centres(*divmod(elements[5], 50))[0]
    candidates = np.vstack([candidates, [[ex + survey.radius.ravel()[elements[5]], ey]]])
    matrix = _cover_matrix(survey, candidates, elements).toarray()
    expected = np.zeros((len(elements), len(candidates)))
    for j, (x, y) in enumerate(candidates):
        expected[:, j] = np.isin(elements, seen_by(survey, float(x), float(y)))
    assert expected.sum() > 500 and expected[5, -1] == 1.0
    assert np.array_equal(matrix, expected)
