"""Survey lines at overlap 0, where neighbouring swaths only just meet: straight lines at
constant depth, and shore rings placed again nearer to the edge cells they missed
(core/lines/rings), against answers worked out by hand."""

import math
from types import SimpleNamespace

import numpy as np
import pytest
from scipy import ndimage

from lakecover_planner.core.bathymetry import Bathymetry
from lakecover_planner.core.lines import polyline
from lakecover_planner.core.lines.pattern import plan_region
from lakecover_planner.core.lines.plan import _cost
from lakecover_planner.core.lines.rings import (
    EDGE_MARGIN_CELLS,
    FIT_MARGIN_CELLS,
    QUANTUM_DIGITS,
    SLACK,
    _pieces,
    _pull_in,
    shore_rings,
)
from lakecover_planner.core.lines.sweep import sweep_report, swept
from lakecover_planner.core.lines.tour import Drive
from lakecover_planner.core.survey import make_survey

TAN = math.degrees(math.atan(0.5))  # half angle with tanθ = 0.5: depth 10 gives r = 5


def _pond(rows: int, cols: int) -> Bathymetry:
    """Depth 10 inside a border of land (NaN), 1 m cells, centres x = 0.5 … and y = … 0.5 (row 0 at the top)."""
    depth = np.full((rows, cols), 10.0)
    depth[[0, -1], :] = np.nan
    depth[:, [0, -1]] = np.nan
    return Bathymetry(depth, 0.5, rows - 0.5, 1.0, -1.0, None, 'pond')


def test_constant_depth_at_overlap_0_lines_2r_apart_see_every_cell_centre():
    # water y = 1.5 … 40.5, r = 5: the first line sees down to the bottom row, 1.5 + 5 = 6.5, then every
    # 2r = 10: 16.5, 26.5, 36.5, whose swath reaches 41.5 ≥ 40.5, so 4 lines; a centre is at most 5 from one
    survey = make_survey(_pond(42, 62), half_angle_deg=TAN)
    (cell,) = plan_region(survey, 0.0, overlap=0.0, turn_radius=3.0)[0]
    assert [ln.offset for ln in cell.lines] == pytest.approx([6.5, 16.5, 26.5, 36.5], abs=1e-9)
    seen = np.logical_or.reduce([swept(survey, ln.polyline()) for ln in cell.lines])
    assert sweep_report(survey, seen).coverage == 1.0


def test_a_ring_is_pulled_in_where_it_misses_an_edge_cell_by_less_than_its_reach():
    survey = make_survey(_pond(42, 62), half_angle_deg=TAN)
    edge = np.zeros_like(survey.surveyed)
    edge[40, 1:-1] = True  # the bottom row of water, y = 1.5
    base = np.full(edge.shape, 0.95 * 5.0 - 0.5)
    missed = np.zeros_like(edge)
    missed[40, 30] = True  # the cell at (30.5, 1.5)
    ring = np.column_stack([np.arange(10.5, 50.75, 0.5), np.full(81, 6.75)])  # 5.25 from the row: misses it by 0.25
    cut = np.zeros_like(base)
    assert _pull_in(survey, missed, edge, [ring], base, cut)
    # the edge cells within the reach 4.25 of (30.5, 1.5) are x = 26.5 … 34.5 (columns 26 … 34): those nine
    # get their reach cut by the miss 0.25 plus the margin; a second call adds the new miss to that cut
    hand = np.zeros_like(base)
    hand[40, 26:35] = 0.25 + FIT_MARGIN_CELLS
    assert cut == pytest.approx(hand, abs=1e-12)
    assert _pull_in(survey, missed, edge, [ring], base, cut)
    hand[40, 26:35] = 2 * (0.25 + FIT_MARGIN_CELLS)
    assert cut == pytest.approx(hand, abs=1e-12)
    # a ring 11 − 1.5 = 9.5 away misses by 4.5, more than the reach 4.25: that is a cut piece, not a bend
    far = ring + np.array([0.0, 11.0 - 6.75])
    cut = np.zeros_like(base)
    assert not _pull_in(survey, missed, edge, [far], base, cut)
    assert not cut.any()


def test_refitting_the_first_ring_of_a_square_pond_sees_the_edge_cells_it_missed():
    survey = make_survey(_pond(62, 62), half_angle_deg=TAN)  # water x, y = 1.5 … 60.5
    edge = survey.surveyed & ~ndimage.binary_erosion(survey.surveyed)
    reach = (1 - SLACK) * 5.0 - EDGE_MARGIN_CELLS  # 4.25 from the edge cells at overlap 0
    corners = np.zeros_like(edge)
    corners[[1, 1, 60, 60], [1, 60, 1, 60]] = True
    plain, seen0 = shore_rings(survey, survey.surveyed, 0.0, 1.0, 1, (0.0, 0.0), 0.25, fits=0)
    # unfitted, the ring lies at least 4.25 from every edge cell, so its corner at least 4.25·√2 = 6.01 > 5
    # from the corner cell (1.5, 1.5): the four corner cells are missed, and more cells beside them
    assert reach * math.sqrt(2) > 5.0
    missed0 = edge & ~seen0
    assert (missed0 & corners).sum() == 4 and missed0.sum() > 4
    fitted, seen3 = shore_rings(survey, survey.surveyed, 0.0, 1.0, 1, (0.0, 0.0), 0.25, fits=3)
    missed3 = edge & ~seen3
    assert missed3.sum() < missed0.sum() and not (missed3 & ~corners).any()  # at most the corner cells are left
    assert len(fitted) == 1 and np.all(polyline.bend_radii(fitted[0]) >= 1.0)
    # pulled in only near the corners: along the middle of the bottom side (x = 21 … 41, more than a reach
    # plus the corner's missed cells away from them) both rings lie at y = 1.5 + 4.25 = 5.75
    for ring in (plain[0], fitted[0]):
        mid = ring[(np.abs(ring[:, 0] - 31.0) < 10.0) & (ring[:, 1] < 20.0)]
        assert len(mid) and mid[:, 1] == pytest.approx(1.5 + reach, abs=1e-6)
    assert polyline.length(fitted[0]) > polyline.length(plain[0])


def test_a_candidate_drive_that_leaves_fewer_cells_unreachable_is_kept_before_a_shorter_one():
    def drive(length: float, unreachable: int) -> SimpleNamespace:
        d = Drive(1.0, xy=[np.array([[0.0, 0.0], [length, 0.0]])])
        return SimpleNamespace(drive=d, unreachable=np.arange(4) < unreachable)

    shorter_gives_up, longer_whole, longest_whole = drive(10.0, 1), drive(12.0, 0), drive(13.0, 0)
    ranked = sorted([shorter_gives_up, longest_whole, longer_whole], key=_cost)
    assert ranked == [longer_whole, longest_whole, shorter_gives_up]
    assert _cost(longer_whole) == (0, 12.0)
    assert _cost(shorter_gives_up) == (1, 10.0)


def test_last_bit_noise_in_a_contour_no_nearer_a_rounding_boundary_does_not_change_its_ring_pieces():
    # numpy/scipy versions differ in the last bits of the smoothed field and so of its contour (about 1e-10 m
    # at UTM coordinates); the pieces are rounded first, so a contour none of whose coordinates lies within
    # 1e-9 of a rounding boundary (checked) moved by 1e-10 gives the same pieces, bit for bit, while one
    # moved by 1e-3 (a real change) gives different ones (without the rounding the noise changes them too)
    survey = make_survey(_pond(42, 62), half_angle_deg=TAN)
    t = np.linspace(0.0, 2.0 * math.pi, 241)
    contour = np.column_stack([31.0 + 15.0 * np.cos(t), 21.0 + 12.0 * np.sin(t)])
    contour[-1] = contour[0]
    scaled = contour * 10.0**QUANTUM_DIGITS
    assert np.abs(scaled - np.floor(scaled) - 0.5).min() * 10.0**-QUANTUM_DIGITS > 1e-9

    def pieces(line):
        return _pieces(survey, line, 3.0, 0.5, (31.0, 9.0))

    plain = pieces(contour)
    assert plain and sum(polyline.length(p) for p in plain) > 2 * math.pi * 12.0
    noisy = contour + np.random.default_rng(3).choice([-1e-10, 1e-10], size=contour.shape)
    noisy[-1] = noisy[0]
    assert all(np.array_equal(a, b) for a, b in zip(pieces(noisy), plain, strict=True))
    moved = contour + 1e-3
    assert not all(np.array_equal(a, b) for a, b in zip(pieces(moved), plain, strict=True))
