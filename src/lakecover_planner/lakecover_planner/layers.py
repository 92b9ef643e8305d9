"""The layers of a plan's maps (plan.png and plan.html), given explicitly so any mask can be fed in."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from lakecover_planner.core.bathymetry import Bathymetry
from lakecover_planner.core.coverage import CoverageReport
from lakecover_planner.core.planner import Plan
from lakecover_planner.export import station_radii


@dataclass(frozen=True)
class MapLayers:
    """Everything drawn on a plan's map, in grid units; masks are grid-shaped.

    ``surveyed``: cells to be seen; ``shallows``: water left out as shallower than the min
    depth or the draft; ``unreachable``: water the boat cannot reach; ``outside``: water
    outside the survey boundary (neither of those, nor surveyed); ``unseen``: surveyed
    cells no station sees; ``counts``: how many stations see each cell; ``navigable``: water
    at least ``nav_depth`` deep, where stations and the route may go.
    """

    bathy: Bathymetry
    surveyed: NDArray[np.bool_]
    shallows: NDArray[np.bool_]
    unreachable: NDArray[np.bool_]
    outside: NDArray[np.bool_]
    unseen: NDArray[np.bool_]
    counts: NDArray[np.int32]
    navigable: NDArray[np.bool_]
    nav_depth: float
    stations: NDArray[np.float64]  # K×2, tour order
    radii: NDArray[np.float64]  # footprint radius of each station (grid units)
    route: NDArray[np.float64]  # the boat's route, pass points included
    start: tuple[float, float] | None
    title: str
    caption: str


def plan_layers(plan: Plan, *, unreachable: NDArray[np.bool_] | None = None) -> MapLayers:
    """The map layers of ``plan``; ``unreachable`` (grid-shaped) marks water the boat cannot
    reach (default: the survey's water to survey that it cannot reach)."""
    survey = plan.survey
    b = survey.bathy
    if unreachable is None:
        unreachable = survey.unreachable_surveyed
    blocked = np.zeros(b.shape, dtype=bool) if unreachable is None else np.asarray(unreachable, dtype=bool)
    with np.errstate(invalid='ignore'):  # NaN depths off the water
        deep = b.water & (b.depth >= survey.min_depth) & (b.depth > survey.draft)
    return MapLayers(
        bathy=b,
        surveyed=survey.surveyed,
        shallows=b.water & ~deep & ~blocked,
        unreachable=blocked,
        outside=deep & ~survey.surveyed & ~blocked,
        unseen=survey.surveyed & (plan.counts == 0),
        counts=plan.counts,
        navigable=survey.navigable,
        nav_depth=survey.nav_depth,
        stations=plan.stations,
        radii=station_radii(plan),
        route=plan.route.xy,
        start=plan.start,
        title=(
            f'{b.name}: {plan.options["method"]} plan, θ = {survey.half_angle_deg:g}°, '
            f'min depth {survey.min_depth:g} m, draft {survey.draft:g} m'
        ),
        caption=caption(plan),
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
