"""The boat model against cases worked by hand, and the sensors' streams against their definitions."""

import math

import numpy as np
import pytest

from lakecover_common.geodesy import Datum, EnuFrame
from lakecover_common.gridmap import WaterGrid
from lakecover_sim.core.drive import STEP_S, Boat, BoatModel, NavError, Waypoint, drive
from lakecover_sim.core.gps import GpsFaults, GpsNoise, WitSensor
from lakecover_sim.core.radar import Scene, cycles_in_step, radar_cycle, shore_points
from wit_gps_driver.core.pipeline import WitPipeline, config_from
from wit_gps_driver.core.state import FixReading, ImuReading

T0 = 1_781_000_000 * 1_000_000_000


def test_straight_run_reaches_survey_speed_and_stops_at_the_end():
    boat = BoatModel(speed=1.5, max_accel=0.5)
    track = drive([Waypoint(0.0, 0.0), Waypoint(100.0, 0.0)], boat, tail=1.0)
    assert np.max(track.vx) == pytest.approx(1.5)
    # 3 s (2.25 m) to reach 1.5 m/s at 0.5 m/s²; braking from 2.25 m out, it is at 1.0 m/s when it
    # arrives 1 m short (1 s, 1.25 m); cruise 95.5 m at 1.5 m/s; then the 1 s tail
    assert track.duration == pytest.approx(3.0 + 95.5 / 1.5 + 1.0 + 1.0, abs=0.1)
    assert np.allclose(track.y, 0.0) and abs(track.x[-1] - 100.0) <= boat.arrive_radius


def test_dwell_holds_station_against_the_current():
    boat = BoatModel(current=(0.3, 0.0))
    track = drive([Waypoint(0.0, 0.0), Waypoint(30.0, 0.0, dwell=20.0), Waypoint(30.0, 30.0)], boat)
    held = track.holding
    assert held.sum() * STEP_S == pytest.approx(20.0, abs=2 * STEP_S)
    dist = np.hypot(track.x[held] - 30.0, track.y[held])
    assert dist.max() < 1.5  # pulled back to the station while the current pushes east


def test_cross_current_is_steered_back_to_the_line():
    boat = BoatModel(current=(0.0, 0.3))
    track = drive([Waypoint(0.0, 0.0), Waypoint(200.0, 0.0)], boat)
    mid = (track.x > 50) & (track.x < 150)
    # line-of-sight guidance holds a steady offset e with v_cross = u·e/sqrt(e²+L²): e ≈ 1.24 m here
    e = 0.3 * boat.lookahead / math.sqrt(1.5**2 - 0.3**2)
    assert np.abs(track.y[mid]).max() == pytest.approx(e, rel=0.2)


def test_turn_rate_is_limited():
    boat = BoatModel(max_yaw_rate=math.radians(20.0))
    track = drive([Waypoint(0.0, 0.0), Waypoint(40.0, 0.0), Waypoint(40.0, -40.0)], boat)
    assert np.abs(track.yaw_rate).max() <= math.radians(20.0) + 1e-9
    assert np.abs(track.yaw_rate).max() > math.radians(15.0)


def test_a_dense_path_is_followed_sample_by_sample_in_a_cross_current():
    boat = BoatModel(current=(0.0, 0.4))
    path = [Waypoint(float(x), 0.0) for x in range(0, 101)]  # a survey line sampled every 1 m
    b = Boat(path, boat, nav=None)
    while not b.finished and b.k < 20_000:
        b.step()
    # every sample is reached in order (past it along its leg, the boat need not come within
    # 1 m: it holds ~1.7 m downstream of the line), with no loop back: the straight-run time
    assert b.done == path
    assert b.k * STEP_S < 3.0 + 97.75 / 1.5 + 5.0


def test_pure_pursuit_on_a_sampled_circle_holds_the_textbook_radius():
    r, ahead = 20.0, 6.0
    ring = [Waypoint(r * math.cos(a), r * math.sin(a)) for a in np.arange(0.0, 4 * math.pi, 1.0 / r)]
    track = drive(ring, BoatModel(lookahead=ahead))
    radius = np.hypot(track.x, track.y)[(track.t > 30.0) & (track.t < track.duration - 30.0)]
    # aiming at the path point `ahead` away while on a concentric circle: rho² + ahead² = r²
    assert float(np.median(radius)) == pytest.approx(math.sqrt(r * r - ahead * ahead), abs=0.3)


def test_a_sharp_corner_is_turned_at_not_cut():
    track = drive([Waypoint(0.0, 0.0), Waypoint(40.0, 0.0), Waypoint(40.0, 40.0)], BoatModel())
    assert np.hypot(track.x - 40.0, track.y).min() <= 1.0  # the corner is reached


def decode(reads):
    config, _ = config_from({})
    pipe = WitPipeline(config)
    out = []
    for stamp, data in reads:
        out += pipe.feed(data, stamp)
    return out, pipe


def states(path, **kw):
    boat = Boat(path, BoatModel(), **kw)
    out = []
    while not boat.finished or len(out) < 10:
        out.append(boat.step())
    return out + [boat.step() for _ in range(250)]


def test_wit_stream_rates_noise_dropout_and_outage():
    enu = EnuFrame(Datum(34.05, -81.2, 0.0))
    track = states([Waypoint(0.0, 0.0), Waypoint(120.0, 0.0)], nav=NavError(sigma=0.8, tau=60.0))
    faults = GpsFaults(dropout=(10.0, 12.0), outage=(20.0, 25.0))
    sensor = WitSensor(enu, T0, noise=GpsNoise(white=0.3), faults=faults)
    readings, pipe = decode([sensor.read(s) for s in track])
    assert pipe.stream.bad == 0
    fixes = [r for r in readings if isinstance(r, FixReading)]
    imus = [r for r in readings if isinstance(r, ImuReading)]
    seconds = len(track) * STEP_S
    assert len(imus) == len(track)  # 50 Hz
    t = np.array([(f.stamp - T0) / 1e9 for f in fixes])
    assert not np.any((t >= 10.0) & (t < 12.0))  # the dropout sends nothing
    assert len(fixes) == round(10.0 * (seconds - 2.0))  # 10 Hz otherwise
    out = [f for f, s in zip(fixes, t, strict=True) if 20.0 <= s < 25.0]
    assert len(out) == 50 and all(f.status < 0 for f in out)
    assert len({(f.latitude, f.longitude) for f in out}) == 1  # the last position, repeated
    good = [(f, round(s / STEP_S)) for f, s in zip(fixes, t, strict=True) if not 20.0 <= s < 25.0]
    e, n, _ = enu.to_enu([f.longitude for f, _ in good], [f.latitude for f, _ in good])
    # the fix is the truth + the offset the autopilot steered on + 0.3 m white noise
    wander = np.array([(track[k].x + track[k].ex, track[k].y + track[k].ey) for _, k in good])
    white = np.hypot(e - wander[:, 0], n - wander[:, 1])
    assert float(np.sqrt(np.mean(white**2))) == pytest.approx(0.3 * math.sqrt(2), rel=0.15)
    offset = np.hypot([s.ex for s in track], [s.ey for s in track])
    assert 0.1 < float(np.sqrt(np.mean(offset**2))) < 3.0


def test_radar_sees_shore_and_buoy_through_the_driver_encoding():
    water = np.ones((200, 100), dtype=bool)
    water[:, 70:] = False  # land from x = 70 m
    grid = WaterGrid(0.0, 0.0, 1.0, water)
    pts = shore_points(grid, 30.0, 100.0, 0.0, 100.0)  # 40 m to the shore ahead, 80 m at ±60°
    assert len(pts) == 13 and all(70.0 <= x <= 70.5 for x, _ in pts)
    state = states([Waypoint(30.0, 100.0), Waypoint(31.5, 100.0)])[0]
    frames = radar_cycle(state, Scene(buoys=((40.0, 100.0),), water=grid, mount=(0.0, 0.0, 0.0)))
    assert len(frames) == 1 + 13 + 1 and frames[-1][0] == 0x500 + 63
    # 20 Hz cycles over 50 Hz steps: 0, 50, 100 ms start in steps 0, 2 (40-60 ms), 5 (100-120 ms)
    assert [list(cycles_in_step(k)) for k in range(6)] == [[0], [], [1], [], [], [2]]
