"""A survey drive: a planner plan on the sample lake, the boat driving it, and what it meets.

The plan comes from the planner core, in either mode: a path of waypoints, dwelling ``dwell``
s at every station (a lines plan has none: the boat logs while it drives). The scene puts a
moored buoy on one leg, sends a boat across the route, and lets the radar see the shoreline.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

from lakecover_common.errors import LakecoverError
from lakecover_planner.core.lines.plan import LinesPlan
from lakecover_planner.core.navmap import navigable_grid
from lakecover_planner.core.planner import Plan, make_plan
from lakecover_planner.core.samples import SAMPLE_LAKE_ORIGIN
from lakecover_planner.core.survey import make_survey
from lakecover_sim.core.drive import BoatModel, NavError, Waypoint
from lakecover_sim.core.gps import GpsFaults, GpsNoise
from lakecover_sim.core.radar import MovingBoat, Scene

T0_NS = 1_781_000_000 * 1_000_000_000  # 2026-06-09 10:13:20 UTC
# x 198..240 m, y 194..228 m from the sample lake's lower-left corner, east of the big island
DRIVE_AREA = Path(str(resources.files('lakecover_sim') / 'data' / 'drive_area.geojson'))
# the nodes' parameters on the simulated boat (the monitor knows the radar mount)
DRIVE_PARAMS = Path(str(resources.files('lakecover_sim') / 'data' / 'drive.yaml'))


@dataclass(frozen=True)
class DriveScenario:
    """Everything a drive depends on; the same scenario gives the same drive, byte for byte."""

    plan_options: Mapping[str, Any]
    boat: BoatModel = field(default_factory=BoatModel)
    nav: NavError = field(default_factory=NavError)
    noise: GpsNoise = field(default_factory=GpsNoise)
    faults: GpsFaults = field(default_factory=GpsFaults)
    buoy_leg: int | None = None  # a moored buoy half-way along this leg of the route
    crossing: tuple[float, float] | None = None  # a boat crosses the route at this time (s), at this speed (m/s)
    shoreline: bool = True
    seed: int = 1
    t0_ns: int = T0_NS


SAMPLE_DRIVE = DriveScenario(
    plan_options={
        'sample': 'lake',
        'half_angle_deg': 30.0,
        'min_depth': 3.0,
        'dwell': 4.0,
        'speed': 1.5,
        'start_x': SAMPLE_LAKE_ORIGIN[0] + 196.0,
        'start_y': SAMPLE_LAKE_ORIGIN[1] + 192.0,
        'boundary': str(DRIVE_AREA),
    },
    boat=BoatModel(speed=1.5, current=(0.12, -0.08)),
    faults=GpsFaults(dropout=(30.0, 32.0), outage=(50.0, 54.0)),
    buoy_leg=4,
    crossing=(20.0, 2.0),
)


# the same drive in lines mode: a 4 m turning radius (the boat turns at 3.4 m at 1.5 m/s and
# 25 °/s), the buoy half-way along the first survey line
SAMPLE_LINES_DRIVE = dataclasses.replace(
    SAMPLE_DRIVE, plan_options={**SAMPLE_DRIVE.plan_options, 'mode': 'lines', 'turn_radius': 4.0}, buoy_leg=45
)
DRIVES = {'stations': SAMPLE_DRIVE, 'lines': SAMPLE_LINES_DRIVE}


def plan_drive(scenario: DriveScenario) -> Plan | LinesPlan:
    """The scenario's plan (the planner core)."""
    return make_plan(scenario.plan_options)


def mission(plan: Plan | LinesPlan) -> list[Waypoint]:
    """The plan's route in the map frame, with the plan's dwell at every station (none in lines mode)."""
    dwell = float(plan.options['dwell'])
    return [
        Waypoint(float(x), float(y), dwell if s else 0.0) for (x, y), s in zip(plan.map_route, plan.dwells, strict=True)
    ]


def make_scene(scenario: DriveScenario, plan: Plan | LinesPlan, route: list[Waypoint]) -> Scene:
    """Buoy on the chosen leg, a boat crossing the route, the shoreline from the lake's water."""
    buoys: tuple[tuple[float, float], ...] = ()
    if scenario.buoy_leg is not None:
        if not 0 <= scenario.buoy_leg < len(route) - 1:
            raise LakecoverError(f'the route has no leg {scenario.buoy_leg}')
        a, b = route[scenario.buoy_leg], route[scenario.buoy_leg + 1]
        buoys = ((0.5 * (a.x + b.x), 0.5 * (a.y + b.y)),)
    boats: tuple[MovingBoat, ...] = ()
    if scenario.crossing is not None:
        t_cross, v = scenario.crossing
        boats = (_crossing_boat(route, t_cross, v, scenario.boat.speed),)
    water = None
    if scenario.shoreline:
        lake = make_survey(plan.survey.bathy, half_angle_deg=plan.options['half_angle_deg'], min_depth=0.0)
        water = navigable_grid(lake, plan.datum)
    return Scene(buoys, boats, water)


def _crossing_boat(route: list[Waypoint], t_cross: float, v: float, speed: float) -> MovingBoat:
    """A boat that crosses the route square to it at ``t_cross`` s, where the Jetyak would be
    then at survey speed with its dwells (it is a little later: it accelerates and turns),
    from 30 m on one side to 30 m on the other."""
    left = t_cross
    for a, b in itertools.pairwise(route):
        leg = math.hypot(b.x - a.x, b.y - a.y)
        need = leg / speed + b.dwell
        if left <= need or b is route[-1]:
            f = min(1.0, left * speed / leg) if leg > 0 else 0.0
            cx, cy = a.x + f * (b.x - a.x), a.y + f * (b.y - a.y)
            nx, ny = -(b.y - a.y) / max(leg, 1e-9), (b.x - a.x) / max(leg, 1e-9)
            half = 30.0 / v
            return MovingBoat(cx - 30.0 * nx, cy - 30.0 * ny, v * nx, v * ny, t_cross - half, t_cross + half)
        left -= need
    raise LakecoverError('the route is empty')
