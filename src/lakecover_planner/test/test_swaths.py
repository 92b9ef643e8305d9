"""Swath polygons of survey lines (export_lines): the union of a line's footprint discs, valid
and oriented as RFC 7946 asks, against hand-worked areas, a brute-force raster count and the
coverage evaluator; the PNG draws them (plot_lines.swath_path)."""

import math

import matplotlib.pyplot as plt
import numpy as np
import pytest
import shapely
from matplotlib.collections import PathCollection
from shapely.geometry import Polygon, shape

from lakecover_planner.core.bathymetry import Bathymetry, write_depth_geotiff
from lakecover_planner.core.lines.sweep import swept
from lakecover_planner.core.planner import make_plan
from lakecover_planner.core.survey import make_survey
from lakecover_planner.export_lines import (
    OUTLINE_TOLERANCE,
    footprint_union,
    lines_geojson,
    polygon_rings,
    swath_polygons,
)
from lakecover_planner.plot_lines import swath_path


def _distance_to(line, points):
    """Distance from each of ``points`` (…×2) to the polyline ``line`` (K×2), by GEOS."""
    points = np.asarray(points)
    flat = shapely.points(points.reshape(-1, 2))
    return shapely.distance(shapely.LineString(line), flat).reshape(points.shape[:-1])


def _u_turn():
    """Out along y = −1 from x = 0 to 10, round a half circle of radius 1, back along y = 1."""
    t = np.linspace(-np.pi / 2, np.pi / 2, 20)[1:-1]
    out, back = np.linspace(0.0, 10.0, 11), np.linspace(10.0, 0.0, 11)
    return np.vstack([np.column_stack([out, out * 0 - 1]), np.column_stack([10 + np.cos(t), np.sin(t)]),
                      np.column_stack([back, back * 0 + 1])])  # fmt: skip


def _flat(depth, rows=40, cols=60):
    """A flat lakebed, 1 m cells, centres at x = 0.5 … cols − 0.5, y = 0.5 … rows − 0.5."""
    return Bathymetry(np.full((rows, cols), depth), 0.5, rows - 0.5, 1.0, -1.0, None, 'flat')


def test_a_straight_line_of_constant_depth_sees_a_stadium():
    survey = make_survey(_flat(5.0), half_angle_deg=45.0)  # r = 5 m everywhere
    line = np.array([[10.0, 20.0], [50.0, 20.0]])
    polygons = swath_polygons(survey, line)
    assert len(polygons) == 1 and len(polygons[0]) == 1  # one polygon, no hole
    ring = polygons[0][0]
    area = Polygon(ring)
    assert area.is_valid and area.exterior.is_ccw and np.array_equal(ring[0], ring[-1])
    r, length, tol = 5.0, 40.0, OUTLINE_TOLERANCE * 1.0
    hand = 2 * r * length + math.pi * r**2  # a 10 × 40 rectangle and two half discs: 478.54 m²
    reach = _distance_to(line, ring)
    assert reach.max() <= r + 1e-9 and reach.min() >= r - tol  # the outline within a quarter cell, never outside
    assert hand - tol * (2 * length + 2 * math.pi * r) <= area.area <= hand  # inside by at most tol · perimeter
    assert area.area == pytest.approx(hand, rel=0.005)  # 476.54: the round ends are 16-gons
    assert len(ring) <= 2 * 10 + 1  # no vertex between the ends: 9 on each end at r = 20 tolerances


def test_a_line_bent_tighter_than_its_footprint_sees_one_valid_area_without_a_fold():
    """A U-turn of radius 1 under a footprint of radius 3: the two offset edges (the old swath
    ring) cross each other; the union of the discs is one valid polygon that fills the inside of
    the turn, with the area of a brute-force count of the points within 3 of the line."""
    line = _u_turn()
    tangent = np.gradient(line, axis=0)
    normal = np.column_stack([-tangent[:, 1], tangent[:, 0]]) / np.hypot(*tangent.T)[:, None]
    folded = Polygon(np.vstack([line + 3 * normal, (line - 3 * normal)[::-1]]))
    assert not folded.is_valid  # what the offset edges give: a self-intersecting ring
    area = footprint_union(line, np.full(len(line), 3.0), 0.05)
    assert isinstance(area, Polygon) and area.is_valid and not area.interiors and area.exterior.is_ccw
    assert area.contains(shapely.Point(10.0, 0.0))  # the centre of the turn, 1 from the line
    step = 0.02  # brute force: centres of 0.02 × 0.02 squares over x in [−4, 15], y in [−5, 5]
    x, y = np.meshgrid(np.arange(-4.0, 15.0, step) + step / 2, np.arange(-5.0, 5.0, step) + step / 2)
    counted = np.sum(_distance_to(line, np.stack([x.ravel(), y.ravel()], axis=-1)) <= 3.0) * step**2
    assert area.area == pytest.approx(counted, rel=0.005)  # 16-gon-free: the discs sag 0.025 at most
    assert counted > 2 * 3 * 10 + math.pi * 9 / 2  # more than one straight part and its round end: the turn counts


def test_a_closed_ring_line_sees_an_annulus_with_a_clockwise_hole():
    """A line round a circle of radius 10 (a shore ring) with footprint radius 3: an annulus of
    area π(13² − 7²) = 4π·10·3 = 377.0, its hole clockwise as RFC 7946 asks."""
    t = np.linspace(0.0, 2 * np.pi, 181)
    ring_line = np.column_stack([10 * np.cos(t), 10 * np.sin(t)])
    area = footprint_union(ring_line, np.full(len(t), 3.0), 0.1)
    assert isinstance(area, Polygon) and area.is_valid and len(area.interiors) == 1
    assert area.exterior.is_ccw and not area.interiors[0].is_ccw
    assert area.area == pytest.approx(4 * math.pi * 10 * 3, rel=0.01)
    hole = np.asarray(area.interiors[0].coords)
    assert np.hypot(*hole.T) == pytest.approx(7.0, abs=0.1)  # the inner edge lies r inside the ring


def test_swath_radius_follows_the_lakebed_below_each_sample():
    """A line over a step from 4 m to 8 m deep (θ = 45°): the swath is 8 wide over the shallow
    half and 16 over the deep half."""
    depth = np.full((40, 60), 4.0)
    depth[:, 30:] = 8.0  # x ≥ 30
    survey = make_survey(Bathymetry(depth, 0.5, 39.5, 1.0, -1.0, None, 'step'), half_angle_deg=45.0)
    area = Polygon(*swath_polygons(survey, np.array([[10.0, 20.0], [50.0, 20.0]]))[0][:1])
    for x, half_width in ((20.0, 4.0), (40.0, 8.0)):
        across = area.intersection(shapely.LineString([(x, 0.0), (x, 40.0)]))
        assert across.length == pytest.approx(2 * half_width, abs=1e-9)


@pytest.fixture(scope='module')
def flat_pond_plan(tmp_path_factory):
    """A lines plan of a flat 4 m pond (1 m cells, UTM 17N) with a square island, θ = 30°
    (r = 2.31 m everywhere)."""
    depth = np.full((40, 60), 4.0)
    depth[15:25, 25:35] = depth[0, :] = -1.0
    where = tmp_path_factory.mktemp('flat-pond') / 'pond.tif'
    write_depth_geotiff(where, depth, 'EPSG:32617', (481500.0, 3767640.0), 1.0, nodata=-1.0)
    options = {'bathymetry': str(where), 'half_angle_deg': 30.0, 'mode': 'lines', 'turn_radius': 2.0}
    return make_plan(options | {'start_x': 481505.0, 'start_y': 3767605.0})


def test_swaths_are_the_cells_the_coverage_evaluator_counts_where_the_lakebed_is_flat(flat_pond_plan):
    """Each line's swath holds exactly the surveyed cell centres the evaluator sees from that
    line, except centres within the outline tolerance of its rim; every swath is valid."""
    plan = flat_pond_plan
    survey = plan.survey
    rows, cols = np.nonzero(survey.surveyed)
    centres = survey.bathy.centres(rows, cols)
    tol = OUTLINE_TOLERANCE * 1.0
    assert len(plan.lines) > 3
    for line in plan.lines:
        polygons = swath_polygons(survey, line)
        area = shapely.MultiPolygon([Polygon(rings[0], rings[1:]) for rings in polygons])
        assert area.is_valid
        inside = shapely.contains_xy(area, centres[:, 0], centres[:, 1])
        seen = swept(survey, line)[rows, cols]
        assert seen.any()
        differ = centres[inside != seen]
        rim = np.abs(_distance_to(line, differ) - survey.r_max) if len(differ) else np.zeros(0)
        assert np.all(rim <= tol + 1e-9), rim.max()  # r = 2.31 m everywhere: only rim cells may differ


def test_geojson_swaths_are_valid_rfc_7946_polygons(flat_pond_plan):
    """In lon/lat: closed rings, exteriors counter-clockwise, holes clockwise, valid, one per line."""
    features = lines_geojson(flat_pond_plan)['features']
    swaths = [f['geometry'] for f in features if f['properties']['kind'] == 'swath']
    assert len(swaths) == len(flat_pond_plan.lines)
    for geometry in swaths:
        polygons = [geometry['coordinates']] if geometry['type'] == 'Polygon' else geometry['coordinates']
        assert geometry['type'] in ('Polygon', 'MultiPolygon')
        for rings in polygons:
            assert all(ring[0] == ring[-1] and len(ring) >= 4 for ring in rings)
            assert -81.21 < rings[0][0][0] < -81.19 and 34.0 < rings[0][0][1] < 34.1
            assert shapely.LinearRing(rings[0]).is_ccw and not any(shapely.LinearRing(h).is_ccw for h in rings[1:])
        assert shape(geometry).is_valid


def test_png_swath_of_a_line_bending_tighter_than_its_footprint_is_the_area_it_sees():
    """A U-turn of radius 1 under a footprint of radius 3, then round a circle of radius 5: the
    drawn swath is every point within 3 of the line (pixels against distances), the hole of the
    ring (radius 2) left empty."""
    t = np.linspace(-np.pi / 2, 3 * np.pi / 2, 91)
    ring = np.column_stack([-5 + 5 * np.cos(t), 5 * np.sin(t) + 6])  # from (−5, 1) round (−5, 6)
    line = np.vstack([ring, _u_turn()])

    def drawn(collection):  # 600×400 px over x in [−12, 18], y in [−5, 15]: 20 px per unit
        fig = plt.figure(figsize=(6, 4), dpi=100)
        ax = fig.add_axes((0, 0, 1, 1), xlim=(-12, 18), ylim=(-5, 15))
        ax.axis('off')
        ax.add_collection(collection)
        fig.canvas.draw()
        image = np.asarray(fig.canvas.buffer_rgba())[..., 0] < 128
        plt.close(fig)
        return image

    x, y = np.meshgrid(-12 + (np.arange(600) + 0.5) / 20, 15 - (np.arange(400) + 0.5) / 20)
    seen = _distance_to(line, np.stack([x, y], axis=-1)) <= 3.0
    area = polygon_rings(footprint_union(line, np.full(len(line), 3.0), 0.05))
    assert [len(rings) for rings in area] == [2]  # one polygon, one hole
    swath = drawn(PathCollection([swath_path(area)], facecolor='black', edgecolor='none'))
    assert np.sum(swath != seen) < 0.01 * seen.sum()  # edge pixels
    hole = np.hypot(x + 5, y - 6) < 1.9
    assert hole.sum() > 4000 and not swath[hole].any()
