"""The layers of a plan's maps (plan.png and plan.html), given explicitly so any mask can be fed in.

Both modes share the areas (:class:`AreaLayers`, :func:`area_layers`); stations add their
footprints and tour (:class:`MapLayers`), survey lines their path and swaths (:class:`LinesLayers`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from lakecover_planner.core.bathymetry import Bathymetry
from lakecover_planner.core.coverage import CoverageReport
from lakecover_planner.core.lines.plan import LinesPlan
from lakecover_planner.core.lines.sweep import Holiday
from lakecover_planner.core.planner import Plan
from lakecover_planner.core.survey import Survey
from lakecover_planner.export import station_radii
from lakecover_planner.export_lines import Rings, swath_polygons


@dataclass(frozen=True)
class AreaLayers:
    """What every plan's map draws, in grid units; masks are grid-shaped.

    ``surveyed``: cells to be seen; ``shallows``: water left out as shallower than the min
    depth or the draft; ``unreachable``: water the boat cannot reach; ``outside``: water
    outside the survey boundary (neither of those, nor surveyed); ``unseen``: surveyed
    cells the plan does not see; ``navigable``: water at least ``nav_depth`` deep, where
    stations, the route and the path may go.
    """

    bathy: Bathymetry
    surveyed: NDArray[np.bool_]
    shallows: NDArray[np.bool_]
    unreachable: NDArray[np.bool_]
    outside: NDArray[np.bool_]
    unseen: NDArray[np.bool_]
    navigable: NDArray[np.bool_]
    nav_depth: float
    start: tuple[float, float] | None
    title: str
    caption: str


@dataclass(frozen=True)
class MapLayers(AreaLayers):
    """A station plan's map: the areas, and the stations with their footprints and the tour.
    ``counts``: how many stations see each cell."""

    counts: NDArray[np.int32]
    stations: NDArray[np.float64]  # K×2, tour order
    radii: NDArray[np.float64]  # footprint radius of each station (grid units)
    route: NDArray[np.float64]  # the boat's route, pass points included


@dataclass(frozen=True)
class LinesLayers(AreaLayers):
    """A lines plan's map: the areas, and the drivable path with its survey lines and swaths."""

    path: NDArray[np.float64]  # N×2, the drivable path as sampled (plan.json's ``path``)
    lines: list[NDArray[np.float64]]  # survey lines as driven (polylines)
    swaths: list[Rings]  # the lakebed each line sees: its polygons' rings (export_lines.swath_polygons)
    waypoints: NDArray[np.float64]  # K×2, the mission's points: line ends and points along the turns
    repaired: list[Holiday]  # holidays the sweep left, visited by repair runs


def area_layers(survey: Survey, unreachable: NDArray[np.bool_] | None) -> dict[str, Any]:
    """The areas of ``survey``'s map (AreaLayers keywords); ``unreachable`` (grid-shaped) marks
    water the boat cannot reach (default: the survey's water to survey that it cannot reach)."""
    b = survey.bathy
    if unreachable is None:
        unreachable = survey.unreachable_surveyed
    blocked = np.zeros(b.shape, dtype=bool) if unreachable is None else np.asarray(unreachable, dtype=bool)
    with np.errstate(invalid='ignore'):  # NaN depths off the water
        deep = b.water & (b.depth >= survey.min_depth) & (b.depth > survey.draft)
    return {
        'bathy': b,
        'surveyed': survey.surveyed,
        'shallows': b.water & ~deep & ~blocked,
        'unreachable': blocked,
        'outside': deep & ~survey.surveyed & ~blocked,
        'navigable': survey.navigable,
        'nav_depth': survey.nav_depth,
    }


def survey_terms(survey: Survey) -> str:
    """The sensor and depth settings, for a map's title."""
    return f'θ = {survey.half_angle_deg:g}°, min depth {survey.min_depth:g} m, draft {survey.draft:g} m'


def plan_layers(plan: Plan, *, unreachable: NDArray[np.bool_] | None = None) -> MapLayers:
    """The map layers of ``plan``; ``unreachable`` (grid-shaped) marks water the boat cannot
    reach (default: the survey's water to survey that it cannot reach)."""
    survey = plan.survey
    return MapLayers(
        **area_layers(survey, unreachable),
        unseen=survey.surveyed & (plan.counts == 0),
        counts=plan.counts,
        stations=plan.stations,
        radii=station_radii(plan),
        route=plan.route.xy,
        start=plan.start,
        title=f'{survey.bathy.name}: {plan.options["method"]} plan, {survey_terms(survey)}',
        caption=caption(plan),
    )


def lines_layers(plan: LinesPlan, *, unreachable: NDArray[np.bool_] | None = None) -> LinesLayers:
    """The map layers of a lines plan (``unreachable`` as for :func:`plan_layers`); the start
    is where the path begins."""
    survey = plan.survey
    return LinesLayers(
        **area_layers(survey, unreachable),
        unseen=survey.surveyed & ~plan.seen,
        path=plan.path,
        lines=list(plan.lines),
        swaths=[swath_polygons(survey, poly) for poly in plan.lines],
        waypoints=plan.path[plan.waypoint],
        repaired=list(plan.holidays_before_repair),
        start=plan.start if plan.start is not None else (float(plan.path[0, 0]), float(plan.path[0, 1])),
        title=(
            f'{survey.bathy.name}: survey lines, {survey_terms(survey)}, '
            f'turn radius {plan.options["turn_radius"]:g} {survey.bathy.units}'
        ),
        caption=lines_caption(plan),
    )


def length_text(value: float, units: str) -> str:
    """A length for people: m or km when metric, else in the grid's own units."""
    if units == 'm':
        return f'{value / 1000:.2f} km' if value >= 2000 else f'{value:.0f} m'
    return f'{value:.3g} ({units} side = 1)' if units == 'unit square' else f'{value:.3g} {units}'


def area_text(value: float, units: str) -> str:
    """An area for people: m², ha or km² when metric, else in grid units squared."""
    if units == 'm':
        if value >= 1e6:
            return f'{value / 1e6:.2f} km²'
        return f'{value / 1e4:.2f} ha' if value >= 1e4 else f'{value:.0f} m²'
    return f'{value:.3g} of the unit square' if units == 'unit square' else f'{value:.3g} {units}²'


def against_bound(rep: CoverageReport) -> str:
    """The station count against its lower bound: N*, or the cell-centre bound where cells are
    coarser than the smallest footprint (N* is no bound there)."""
    if rep.bound_kind == 'cell_centres':
        return f'{rep.stations_per_bound:.3f} × the cell-centre bound {rep.bound:,.0f}; N* is no bound on this grid'
    return f'{rep.stations_per_n_star:.3f} × N* = {rep.n_star:,.0f}'


def caption(plan: Plan) -> str:
    """The coverage figures under the map."""
    rep = plan.coverage
    b = plan.survey.bathy
    u = b.units
    hours = plan.survey_time_s / 3600
    lines = [
        f'{rep.stations:,} stations ({against_bound(rep)}); '
        f'coverage {100 * rep.coverage:.2f} % of {rep.surveyed_cells:,} surveyed cells '
        f'({area_text(rep.surveyed_area, u)}), {rep.unseen_cells:,} unseen; '
        f'overlap {100 * rep.overlap:.1f} % (seen twice or more), redundancy {100 * rep.redundancy:.1f} %',
        f'tour {length_text(plan.tour_length, u)}, survey time {hours:.2f} h '
        f'at {plan.options["speed"]:g} m/s with {plan.options["dwell"]:g} s per station; '
        f'shallows left out: {area_text(plan.survey.excluded_area, u)}',
    ]
    if plan.survey.raised_cells:
        lines.append(
            f'{plan.survey.raised_cells:,} cells have footprints smaller than the grid resolves: planned with '
            f'radius {plan.survey.resolved_radius:.3g} {u}'
        )
    return '\n'.join(lines)


def lines_caption(plan: LinesPlan) -> str:
    """The summary under a lines plan's map: coverage, path length against L*, turning, time."""
    rep = plan.report()
    u = plan.survey.bathy.units
    repaired = len(plan.holidays_before_repair)
    lines = [
        f'{rep["lines"]:,} survey lines; coverage {100 * rep["coverage"]:.2f} % of {rep["surveyed_cells"]:,} '
        f'surveyed cells ({area_text(rep["surveyed_area"], u)}), {rep["unseen_cells"]:,} unseen in '
        f'{rep["holidays"]:,} holidays; {repaired:,} holidays the sweep left visited by repair runs',
        f'path {length_text(rep["path_length"], u)} = {rep["path_per_l_star"]:.3f} L* '
        f'(L* = {length_text(rep["l_star"], u)}), {100 * rep["turning_share"]:.1f} % of it turning; '
        f'survey time {rep["survey_time_s"] / 3600:.2f} h at {rep["speed"]:g} m/s; '
        f'shallows left out: {area_text(plan.survey.excluded_area, u)}',
    ]
    if plan.sharp_corners:
        lines.append(f'{plan.sharp_corners:,} path samples bend tighter than the turn radius')
    return '\n'.join(lines)
