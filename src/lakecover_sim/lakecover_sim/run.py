"""A simulated drive in closed loop with the boat's own software.

Every step the boat's sensors send what they see (:class:`WitSensor` bytes, radar cycles),
and those go, in receive-time order, through the same offline pipeline as
``lakecover-replay`` (both drivers and the obstacle monitor). When the monitor publishes a new
safe path the boat follows it from the first waypoint after the last one it has reached, so
a buoy on the route becomes a detour and skipped stations, as on the water. Replaying the
recorded bag gives the same outputs the boat reacted to.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from dragonfly_radar_driver.messages import FRAMES_TOPIC, frame_msg
from lakecover_common.backend import RosbagsBackend
from lakecover_common.bag import BagMessage
from lakecover_common.errors import LakecoverError
from lakecover_common.geodesy import EnuFrame
from lakecover_common.messages import Pose2D, path_poses
from lakecover_common.types import typestore
from lakecover_planner.core.lines.plan import LinesPlan
from lakecover_planner.core.planner import Plan
from lakecover_planner.messages import plan_datum, plan_navigable, plan_path
from lakecover_sim.core.drive import STEP_S, Boat, Track, Waypoint, track_of
from lakecover_sim.core.gps import WitSensor
from lakecover_sim.core.radar import CYCLE_PERIOD_NS, Scene, cycles_in_step, frame_stamps, radar_cycle
from lakecover_sim.core.scenario import DRIVE_PARAMS, SAMPLE_DRIVE, DriveScenario, make_scene, mission, plan_drive
from lakecover_sim.replay import PipelineReplay, node_params
from wit_gps_driver.messages import RAW_TOPIC, raw_message

PATH_TOPIC, DATUM_TOPIC, NAVIGABLE_TOPIC = '/lakecover/path', '/lakecover/datum', '/lakecover/navigable'
SAFE_TOPIC = '/lakecover/path_safe'
RADAR_FRAME_ID = 'radar_link'
TAIL_S = 2.0  # recorded after the last waypoint


@dataclass(frozen=True)
class Drive:
    """A simulated drive: the plan, the boat's true track, and what the sensors sent."""

    scenario: DriveScenario
    plan: Plan | LinesPlan
    mission: list[Waypoint]
    track: Track
    scene: Scene
    planner: list[tuple[str, Any]]  # (topic, message) latched at the start
    wit: list[tuple[int, bytes]]  # (stamp, bytes) of each serial read
    radar: list[tuple[int, list[tuple[int, bytes]]]]  # (first-frame stamp, frames) of each cycle


def follow(boat: Boat, poses: Sequence[Pose2D], dwell_at: dict[tuple[float, float], float]) -> None:
    """Make the boat follow a new safe path from the first waypoint after the last it reached
    (poses that are planned stations keep their dwell; detour poses have none)."""
    new = [Waypoint(p.x, p.y, dwell_at.get((p.x, p.y), 0.0)) for p in poses]
    reached = {(w.x, w.y) for w in boat.done}
    last = max((j for j, w in enumerate(new) if (w.x, w.y) in reached), default=-1)
    boat.set_path(new, last + 1)


def simulate(
    scenario: DriveScenario = SAMPLE_DRIVE,
    plan: Plan | LinesPlan | None = None,
    *,
    max_time: float = 36_000.0,
    scene: Scene | None = None,
    on_output: Callable[[Any], None] | None = None,
) -> Drive:
    """Plan (unless given) and drive one scenario in closed loop with the drivers and monitor,
    in the scenario's scene (unless one is given: the same buoy on a later drive, say).
    ``on_output`` sees every output of the pipeline (lakecover_sim.replay.Out) as it happens."""
    plan = plan or plan_drive(scenario)
    if plan.datum is None:
        raise LakecoverError('the drive simulator needs a georeferenced bathymetry (a datum)')
    route = mission(plan)
    scene = scene or make_scene(scenario, plan, route)
    backend = RosbagsBackend(typestore())
    t0 = scenario.t0_ns
    planner = [
        (PATH_TOPIC, plan_path(backend, plan, t0)),
        (DATUM_TOPIC, plan_datum(backend, plan, t0)),
        (NAVIGABLE_TOPIC, plan_navigable(backend, plan, t0)),
    ]
    boat = Boat(route, scenario.boat, nav=scenario.nav, seed=scenario.seed)
    sensor = WitSensor(EnuFrame(plan.datum), t0, noise=scenario.noise, faults=scenario.faults, seed=scenario.seed)
    pipeline = PipelineReplay(node_params(DRIVE_PARAMS))
    dwell_at = {(w.x, w.y): w.dwell for w in route if w.dwell > 0}

    def feed(topic: str, msg: Any, stamp: int) -> None:
        for out in pipeline.feed(BagMessage(topic, msg.__msgtype__, stamp, msg)):
            if on_output is not None:
                on_output(out)
            if out.topic == SAFE_TOPIC:
                follow(boat, path_poses(out.msg), dwell_at)

    for topic, msg in planner:
        feed(topic, msg, t0)
    states, reads, cycles = [], [], []
    done_at = None
    while boat.k * STEP_S <= max_time:
        k = boat.k
        if done_at is None and boat.finished:
            done_at = k * STEP_S
        if done_at is not None and k * STEP_S - done_at >= TAIL_S:
            break
        state = boat.step()
        states.append(state)
        stamp, data = sensor.read(state)
        reads.append((stamp, data))
        feed(RAW_TOPIC, raw_message(backend, data), stamp)
        for c in cycles_in_step(k):
            start = t0 + c * CYCLE_PERIOD_NS
            frames = radar_cycle(state, scene)
            cycles.append((start, frames))
            for fs, (can_id, payload) in zip(frame_stamps(start, frames), frames, strict=True):
                feed(FRAMES_TOPIC, frame_msg(backend, can_id, payload, fs, RADAR_FRAME_ID), fs)
    return Drive(scenario, plan, route, track_of(states), scene, planner, reads, cycles)
