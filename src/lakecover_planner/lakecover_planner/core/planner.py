"""The planning pipeline: options → bathymetry → survey → stations → tour → :class:`Plan`
(or, with ``mode: lines``, survey lines → drivable path → :class:`~.lines.plan.LinesPlan`)."""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from lakecover_common.errors import LakecoverError
from lakecover_common.geodesy import Datum, EnuFrame
from lakecover_common.gridmap import WaterGrid
from lakecover_common.params import ParamSpec, validate
from lakecover_common.progress import Say, warn
from lakecover_planner.core.bathymetry import Bathymetry, boundary_mask, load_bathymetry, seen_mask
from lakecover_planner.core.coverage import CoverageReport, coarse_cells, report, seen_counts
from lakecover_planner.core.lines.plan import LinesPlan, plan_lines_path
from lakecover_planner.core.lines.sweep import sweep_report
from lakecover_planner.core.navmap import navigable_grid
from lakecover_planner.core.passage import Route, water_route
from lakecover_planner.core.route import SOLVERS, order_stations
from lakecover_planner.core.samples import SAMPLES, load_sample
from lakecover_planner.core.stations import adaptive, sigma, uniform
from lakecover_planner.core.stations.reuse import reuse_stations
from lakecover_planner.core.survey import Survey, make_survey
from lakecover_planner.core.waterdist import MAX_WATER_STATIONS, water_distances

METHODS = ('adaptive', 'uniform', 'sigma1d', 'sigma2d', 'sigma2d-sqrt')
MODES = ('stations', 'lines')
NAN = float('nan')

PARAMS: tuple[ParamSpec, ...] = (
    ParamSpec(
        'bathymetry', '', 'bathymetry file: GeoTIFF, ESRI .asc, BAG .bag, S-102 .h5, CSV/XYZ soundings, .npy/.npz'
    ),
    ParamSpec('sample', '', 'bundled sample lakebed instead of a file', choices=('', *SAMPLES)),
    ParamSpec('elevation', False, 'the file holds elevations (m, up), not depths'),
    ParamSpec('water_level', 0.0, 'water surface elevation (m) when reading elevations'),
    ParamSpec('all_water', False, 'accept a grid with no land or nodata cell at all'),
    ParamSpec('uncertainty_k', 0.0, 'plan on depth - k sigma of a BAG/S-102 uncertainty band (shallow side)', low=0.0),
    ParamSpec('crs', '', 'CRS of a file that has none (e.g. EPSG:32617)'),
    ParamSpec('cell_size', 0.0, 'grid step (m) for soundings and plain arrays; 0 = automatic', low=0.0),
    ParamSpec('boundary', '', 'GeoJSON polygon(s) restricting the survey area (lon/lat)'),
    ParamSpec('seen', '', 'raster of cells already seen (lakecover-progress seen.tif): plan only the rest'),
    ParamSpec('nodata', '', 'value that marks land or no data in a file that declares none (e.g. -9999, nan)'),
    ParamSpec(
        'min_depth',
        NAN,
        'water shallower than this (m) is not surveyed (default: draft + sensor_min_range)',
        low=0.0,
    ),
    ParamSpec('sensor_min_range', 0.5, 'closest range (m) the sensor measures (its blanking distance)', low=0.0),
    ParamSpec(
        'nav_depth',
        NAN,
        'stations and route keep to water at least this deep (m); NaN = draft + 0.5 m margin',
        low=0.0,
    ),
    ParamSpec(
        'half_angle_deg', 15.0, 'sensor cone half-angle (deg)', low=0.0, high=89.0, open_low=True, open_high=True
    ),
    ParamSpec('draft', 0.0, 'transducer depth below the surface (m)', low=0.0),
    ParamSpec(
        'coverage_margin',
        0.0,
        'plan with footprints this fraction of a cell smaller, so the bed that near every cell centre is seen',
        low=0.0,
        high=0.7071,
    ),
    ParamSpec(
        'coverage_subgrid',
        4,
        'adaptive: also see the points of a k x k sub-grid of every cell (stations moved); 0 = cell centres only',
        low=0,
        high=8,
    ),
    ParamSpec('method', 'adaptive', 'station placement method', choices=METHODS),
    ParamSpec(
        'points', 0, 'station count knob (sigma2d*: grid points, sigma1d: slices); 0 = minimal full coverage', low=0
    ),
    ParamSpec('start_x', NAN, 'start (dock) x in grid units; NaN = start at the first station'),
    ParamSpec('start_y', NAN, 'start (dock) y in grid units; NaN = start at the first station'),
    ParamSpec('closed', False, 'return to the start at the end of the tour'),
    ParamSpec('speed', 1.5, 'survey speed between stations (m/s)', low=0.0, open_low=True),
    ParamSpec('dwell', 10.0, 'time spent at each station (s)', low=0.0),
    ParamSpec('route_solver', 'fast-tsp', 'tour solver', choices=SOLVERS),
    ParamSpec('route_budget', 0.0, 'tour solver time budget (s); 0 = automatic', low=0.0),
    ParamSpec('frame_id', 'map', 'frame of the published path (ENU at the datum)'),
    ParamSpec(
        'mode', 'stations', 'stations: stop-and-look stations; lines: survey lines logged on the move', choices=MODES
    ),
    ParamSpec(
        'overlap', 0.1, 'lines: fraction by which neighbouring swaths overlap', low=0.0, high=1.0, open_high=True
    ),
    ParamSpec('turn_radius', 5.0, 'lines: smallest turning radius of the boat (grid units)', low=0.0, open_low=True),
    ParamSpec('path_spacing', 0.0, 'lines: spacing of the published path samples; 0 = turn radius / 4', low=0.0),
)


@dataclass(frozen=True)
class Plan:
    """A coverage plan: stations in tour order and everything needed to report and publish it."""

    options: dict[str, Any]
    survey: Survey
    stations: NDArray[np.float64]  # tour order, grid units
    start: tuple[float, float] | None
    closed: bool
    coverage: CoverageReport
    counts: NDArray[np.int32]
    route: Route  # start, stations and pass points around land and shallows, grid units
    planning_time_s: float
    datum: Datum | None
    map_route: NDArray[np.float64]  # the route in the map frame (ENU m at the datum; grid units without one)
    route_lonlat: NDArray[np.float64] | None
    navigable: WaterGrid  # where the boat may go, in the map frame
    ordering: str = 'straight-line'  # the distances the tour was ordered on: 'straight-line' or 'water'
    warnings: tuple[str, ...] = ()  # everything the user must know, also in plan.json and the diagnostics

    @property
    def lonlat(self) -> NDArray[np.float64] | None:
        """WGS 84 lon/lat of the stations, in tour order (None without a CRS)."""
        return None if self.route_lonlat is None else self.route_lonlat[self.route.is_station]

    @property
    def grid_route(self) -> NDArray[np.float64]:
        """The route as the boat drives it (start, stations, pass points; grid units)."""
        return self.route.xy

    @property
    def dwells(self) -> NDArray[np.bool_]:
        """Which points of the route are stations, where the boat holds station for ``dwell`` s."""
        return self.route.is_station

    @property
    def tour_length(self) -> float:
        """Length of the boat's route, pass points included (grid units)."""
        return self.route.length

    @property
    def survey_time_s(self) -> float:
        """Estimated boat time: route length / speed + dwell per station."""
        return self.tour_length / self.options['speed'] + self.options['dwell'] * len(self.stations)

    def summary(self) -> str:
        """One line for logs and diagnostics."""
        c = self.coverage
        return f'{c.stations} stations, coverage {100 * c.coverage:.2f} %, overlap {100 * c.overlap:.1f} %'

    def report(self) -> dict[str, Any]:
        """Everything a person or a script wants to know about the plan."""
        o = self.options
        return {
            'method': o['method'],
            'half_angle_deg': o['half_angle_deg'],
            'draft': o['draft'],
            'min_depth': o['min_depth'],
            'excluded_shallow_area': self.survey.excluded_area,
            'nav_depth': self.survey.nav_depth,
            'navigable_area': float(self.survey.navigable.sum() * self.survey.bathy.cell_area),
            'reachable_area': float(self.survey.station_water.sum() * self.survey.bathy.cell_area),
            'unreachable_surveyed_area': self.survey.unreachable_area,
            'cell_size': abs(self.survey.bathy.dx),
            'smallest_footprint_radius': self.survey.true_r_min,
            'resolved_footprint_radius': self.survey.resolved_radius,
            'raised_footprint_cells': self.survey.raised_cells,
            **self.coverage.as_dict(),
            'tour_length': self.tour_length,
            'ordering': self.ordering,
            'closed': self.closed,
            'speed': o['speed'],
            'dwell': o['dwell'],
            'survey_time_s': self.survey_time_s,
            'planning_time_s': self.planning_time_s,
            'units': self.survey.bathy.units,
            'warnings': list(self.warnings),
        }


def survey_warnings(survey: Survey, start: tuple[float, float] | None) -> list[str]:
    """What a surveyor must know about the plan before trusting it."""
    out = []
    if survey.unreachable_area > 0:
        u = survey.bathy.units
        out.append(
            f'{survey.unreachable_area:.6g} {u}² of water to survey is not reachable from '
            + ('the start' if start is not None else 'the basin holding the most water to survey')
            + f' at nav depth {survey.nav_depth:g} and is left out of the plan'
        )
    if coarse_cells(survey):
        cell = max(abs(survey.bathy.dx), abs(survey.bathy.dy))
        out.append(
            f'{cell:g} {survey.bathy.units} cells are coarser than the smallest footprint radius '
            f'({survey.r_min:.3g}): coverage is judged at cell centres only, and the plan is measured '
            'against the cell-centre bound, not N*'
        )
    return out


def resolve_options(values: Mapping[str, Any]) -> dict[str, Any]:
    """Checked options: table defaults, overlaid with ``values``."""
    opts = validate(PARAMS, values)
    if bool(opts['bathymetry']) == bool(opts['sample']):
        raise LakecoverError('give exactly one of a bathymetry file or a sample')
    if math.isnan(opts['start_x']) != math.isnan(opts['start_y']):
        raise LakecoverError('start needs both x and y')
    if math.isnan(opts['min_depth']):
        opts['min_depth'] = opts['draft'] + opts['sensor_min_range']
    return opts


def load_input(opts: Mapping[str, Any]) -> Bathymetry:
    """The bathymetry the options name."""
    if opts['sample']:
        return load_sample(opts['sample'])
    return load_bathymetry(
        opts['bathymetry'],
        elevation=opts['elevation'],
        water_level=opts['water_level'],
        crs=opts['crs'] or None,
        cell_size=opts['cell_size'] or None,
        all_water=opts['all_water'],
        uncertainty_k=opts['uncertainty_k'],
        nodata=opts['nodata'] or None,
    )


def place_stations(survey: Survey, method: str, points: int, say: Callable[[str], None]) -> NDArray[np.float64]:
    """Unordered stations (K×2, grid units) by the named method."""
    if method == 'adaptive':
        return adaptive.plan_adaptive(survey, progress=say)
    if method == 'uniform':
        return uniform.plan_uniform(survey)
    if method == 'sigma1d':
        return sigma.plan_sigma1d(survey, slices=points)
    if method == 'sigma2d':
        return sigma.plan_sigma2d(survey, points=points)
    return sigma.plan_sigma2d_sqrt(survey, points=points)


def start_of(opts: Mapping[str, Any]) -> tuple[float, float] | None:
    """The start (dock) of resolved options, grid units; None without one."""
    return None if math.isnan(opts['start_x']) else (opts['start_x'], opts['start_y'])


def survey_for(
    opts: Mapping[str, Any],
    bathy: Bathymetry,
    boundary: NDArray[np.bool_] | None,
    keep_out: NDArray[np.bool_] | None = None,
) -> Survey:
    """The survey (sensor model, masks) that resolved options describe on ``bathy``; cells
    outside ``boundary`` (if given) need not be seen, cells in ``keep_out`` may not be entered."""
    return make_survey(
        bathy,
        half_angle_deg=opts['half_angle_deg'],
        draft=opts['draft'],
        min_depth=opts['min_depth'],
        boundary=boundary,
        nav_depth=opts['nav_depth'],
        start=start_of(opts),
        margin_cells=opts['coverage_margin'],
        keep_out=keep_out,
        subgrid=opts['coverage_subgrid'],
    )


def make_plan(
    values: Mapping[str, Any],
    say: Say | None = None,
    seen: NDArray[np.bool_] | None = None,
    reuse: NDArray[np.float64] | None = None,
    keep_out: NDArray[np.bool_] | None = None,
) -> Plan | LinesPlan:
    """Plan a survey from options (see :data:`PARAMS`); ``say`` receives progress lines and
    warnings (a :class:`~lakecover_common.progress.Reporter` also shows counted progress).

    Cells already seen (``seen``, on the bathymetry grid, or the ``seen`` raster option) are
    left out of the survey: only the rest is planned (the boat still navigates over them).
    ``reuse``: stations of an earlier plan (K×2, grid units) to start from instead of placing
    anew (:func:`~lakecover_planner.core.stations.reuse.reuse_stations`). ``keep_out``: cells
    the boat may not enter (obstacles met on an earlier drive), on the bathymetry grid."""
    say = say or (lambda _text: None)
    warnings: list[str] = []

    def caution(text: str) -> None:
        warnings.append(text)
        warn(say, text)

    t0 = time.perf_counter()
    opts = resolve_options(values)
    bathy = load_input(opts)
    mask = boundary_mask(bathy, opts['boundary']) if opts['boundary'] else None
    if opts['seen']:
        seen = seen_mask(bathy, opts['seen']) | (False if seen is None else seen)
    if seen is not None:
        mask = ~seen if mask is None else mask & ~seen
    start = start_of(opts)
    survey = survey_for(opts, bathy, mask, keep_out)
    what = 'survey lines' if opts['mode'] == 'lines' else f'method {opts["method"]}'
    say(f'{bathy.name}: {int(survey.surveyed.sum())} cells to survey, {what}')
    for text in survey_warnings(survey, start):
        caution(text)
    if bathy.crs is None:
        caution('no CRS: the plan is in grid units, with no datum, lon/lat, plan.geojson or mission.waypoints')
    if survey.raised_cells:
        caution(_raised_text(survey))
    if opts['mode'] == 'lines':
        return _lines_plan(opts, survey, start, t0, say, warnings)
    if reuse is not None:
        stations = reuse_stations(survey, reuse)
        say(f'{len(stations)} stations from the {len(reuse)} of the earlier plan, holes filled')
    else:
        stations = place_stations(survey, opts['method'], opts['points'], say)
    if len(stations) == 0:
        raise LakecoverError('the method placed no station')
    say(f'ordering {len(stations)} stations')
    stations, route, ordering = order_on_water(survey, stations, start, opts, say)
    counts = seen_counts(survey, stations)
    coverage = report(survey, stations, counts)
    if coverage.unseen_cells:
        caution(
            f'{coverage.unseen_cells} surveyed cells ({coverage.unseen_cells * bathy.cell_area:.4g} '
            f'{_area_units(bathy)}, {100 * (1 - coverage.coverage):.2f} %) are seen by no station'
        )
    datum, map_route, route_lonlat = _georeference(bathy, route.xy)
    return Plan(
        opts,
        survey,
        stations,
        start,
        opts['closed'],
        coverage,
        counts,
        route,
        time.perf_counter() - t0,
        datum,
        map_route,
        route_lonlat,
        navigable_grid(survey, datum),
        ordering,
        tuple(warnings),
    )


def _area_units(bathy: Bathymetry) -> str:
    return 'm²' if bathy.units == 'm' else f'{bathy.units} units²'


def _raised_text(survey: Survey) -> str:
    """The warning for footprints smaller than the grid resolves."""
    b = survey.bathy
    n = survey.raised_cells
    share = n / max(int(survey.surveyed.sum()), 1)
    return (
        f'{n} surveyed cells ({100 * share:.1f} %, {n * b.cell_area:.4g} {_area_units(b)}) have footprints smaller '
        f'than a {max(abs(b.dx), abs(b.dy)):g} {b.units} cell resolves (down to {survey.true_r_min:.3g} {b.units}): '
        f'they are planned with footprint radius {survey.resolved_radius:.3g} {b.units}, so there a station sees '
        'the cell centre, not all of the lakebed in the cell; use a finer grid or a larger --min-depth'
    )


def _lines_plan(
    opts: dict[str, Any],
    survey: Survey,
    start: tuple[float, float] | None,
    t0: float,
    say: Say,
    warnings: list[str],
) -> LinesPlan:
    """The lines mode (core/lines): the drivable covering path, georeferenced like the station tour."""
    drv, seen, before, step = plan_lines_path(opts, survey, start, say)
    coverage = sweep_report(survey, seen)
    stuck = int(drv.unreachable.sum())
    if stuck:
        warnings.append(
            f'{stuck} surveyed cells ({stuck * survey.bathy.cell_area:.4g} {_area_units(survey.bathy)}) are '
            f'unreachable at turn radius {opts["turn_radius"]:g}: no path bending no tighter than that reaches a '
            'point that sees them'
        )
        warn(say, warnings[-1])
    if coverage.unseen_cells > stuck:
        warnings.append(f'{coverage.unseen_cells - stuck} surveyed cells are seen by no part of the path')
        warn(say, warnings[-1])
    for note in drv.notes:
        warnings.append(note)
        warn(say, note)
    xy, _, kind, waypoint = drv.drive.arrays()
    datum, map_route, route_lonlat = _georeference(survey.bathy, xy)
    d = drv.drive
    return LinesPlan(
        opts, survey, start, xy, kind, waypoint, d.lines, coverage, seen, before,
        d.turning_length, step, time.perf_counter() - t0, datum, map_route, route_lonlat,
        navigable_grid(survey, datum), tuple(warnings), stuck,
    )  # fmt: skip


def order_on_water(
    survey: Survey,
    stations: NDArray[np.float64],
    start: tuple[float, float] | None,
    opts: Mapping[str, Any],
    say: Callable[[str], None],
    water: bool = True,
) -> tuple[NDArray[np.float64], Route, str]:
    """Stations in tour order, the route over water, and the distances the order was found on.

    The tour is ordered on straight lines first. Where land lies across some of its legs (and
    the stations are few enough: :data:`MAX_WATER_STATIONS`), it is ordered again on water
    distances, and the shorter of the two routes is kept. ``water=False`` keeps the first.
    """
    closed = opts['closed']

    def solve(distances: NDArray[np.float32] | None) -> tuple[NDArray[np.float64], Route, int]:
        tour = order_stations(
            stations,
            start=start,
            closed=closed,
            solver=opts['route_solver'],
            budget_s=opts['route_budget'] or None,
            distances=distances,
        )
        ordered = stations[tour.order]
        points, is_station = _visits(ordered, start, closed)
        route = water_route(survey, points, is_station)
        return ordered, route, len(route.xy) - len(points)

    ordered, route, passes = solve(None)
    ordering = 'straight-line'
    if passes and water and len(stations) <= MAX_WATER_STATIONS:
        say(f'land lies across legs of the straight-line tour: ordering on water distances ({len(stations)} stations)')
        nodes = stations if start is None else np.vstack([np.asarray(start, dtype=np.float64)[None, :], stations])
        w_ordered, w_route, w_passes = solve(water_distances(survey, nodes))
        if w_route.length < route.length:
            ordered, route, passes, ordering = w_ordered, w_route, w_passes, 'water'
    if passes:
        say(f'{passes} pass points keep the route off land and shallows')
    return ordered, route, ordering


def _visits(
    stations: NDArray[np.float64], start: tuple[float, float] | None, closed: bool
) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """Route points in visiting order (start, stations, back to the start or the first station
    if closed) and which of them are stations."""
    if start is None:
        flags = np.concatenate([np.ones(len(stations), dtype=bool), [False] * closed])
        return (np.vstack([stations, stations[:1]]) if closed else stations), flags
    home = np.asarray(start, dtype=np.float64)[None, :]
    points = np.vstack([home, stations, home] if closed else [home, stations])
    flags = np.concatenate([[False], np.ones(len(stations), dtype=bool), [False] * closed])
    return points, flags


def _georeference(
    bathy: Bathymetry, xy: NDArray[np.float64]
) -> tuple[Datum | None, NDArray[np.float64], NDArray[np.float64] | None]:
    """Datum (centre of the grid), and the points in the map frame and in lon/lat."""
    if bathy.crs is None:
        return None, xy.copy(), None
    xmin, ymin, xmax, ymax = bathy.bounds()
    lon0, lat0 = bathy.to_lonlat(0.5 * (xmin + xmax), 0.5 * (ymin + ymax))
    datum = Datum(round(float(lat0), 7), round(float(lon0), 7), 0.0)
    lon, lat = bathy.to_lonlat(xy[:, 0], xy[:, 1])
    e, n, _ = EnuFrame(datum).to_enu(lon, lat, 0.0)
    return datum, np.column_stack([e, n]), np.column_stack([lon, lat])
