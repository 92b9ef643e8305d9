"""The tracked nearest stations against a brute force over every station and against scipy's query."""

import numpy as np
import pytest

from lakecover_planner.core.stations.nearest import Tracker, nearest


def brute(stations, pts):
    """Squared distance of every point to every station (the same float formulas as the KD-tree)."""
    dx = pts[:, 0, None] - stations[None, :, 0]
    dy = pts[:, 1, None] - stations[None, :, 1]
    return dx * dx + dy * dy


def walk(rng, stations, steps, *, lattice):
    """Stations moved step by step: most a little, some not at all, a few jumping far; on a
    lattice, every position is a multiple of 0.5, so many points lie exactly between two."""
    out = [stations.copy()]
    for _ in range(steps):
        s = out[-1].copy()
        size = rng.choice([0.0, 0.05, 0.3, 1.5], size=len(s), p=[0.5, 0.3, 0.18, 0.02])
        s += size[:, None] * rng.normal(size=s.shape)
        if lattice:
            s = np.round(s * 2.0) / 2.0
        out.append(s)
    return out


@pytest.mark.parametrize('reach', [6.0, 2.0])
@pytest.mark.parametrize('lattice', [False, True])
@pytest.mark.parametrize('seed', [0, 1, 2])
def test_tracked_nearest_is_the_query_and_the_brute_force_at_every_step(seed, lattice, reach):
    # reach 6: most points' second station lies beyond it (the query returns none); reach 2: many
    # points have no station within it (queried again without)
    rng = np.random.default_rng(seed)
    side = 40
    gy, gx = np.mgrid[0:side, 0:side]
    pts = np.column_stack([gx.ravel() + 0.5, gy.ravel() + 0.5]).astype(float)
    start = rng.uniform(0, side, size=(60, 2))
    if lattice:
        start = np.round(start * 2.0) / 2.0
    track = Tracker(pts, reach=reach, tile=2.5)
    ties = beyond = lone = 0
    for stations in walk(rng, start, 25, lattice=lattice):
        d, label = track(stations)
        d0, label0 = nearest(stations, pts, reach)
        assert np.array_equal(d, d0) and np.array_equal(label, label0) and label.dtype == label0.dtype
        d2 = brute(stations, pts)
        low = d2.min(axis=1)
        assert np.array_equal(d, np.sqrt(low))
        assert np.all(d2[np.arange(len(pts)), label] == low)
        ties += int(np.count_nonzero(np.count_nonzero(d2 == low[:, None], axis=1) > 1))
        beyond += int(np.count_nonzero(d > reach))
        lone += int(np.count_nonzero(np.partition(d2, 1, axis=1)[:, 1] > reach**2))
    assert lone > 1000 and (beyond > 1000 or reach > 5.0)  # both of the query's answers beyond reach are met
    if lattice:
        assert ties > 100  # the case really has points with two nearest stations
    assert track.queried < 0.6 * 26 * len(pts)  # and the tracker really skips queries


def test_tracker_starts_again_when_the_station_count_changes():
    rng = np.random.default_rng(5)
    pts = rng.uniform(0, 30, size=(500, 2))
    track = Tracker(pts, tile=3.0)
    for count in (20, 20, 21, 1, 21):
        stations = rng.uniform(0, 30, size=(count, 2))
        d, label = track(stations)
        low = brute(stations, pts).min(axis=1)
        assert np.array_equal(d, np.sqrt(low))
        assert np.array_equal(label, nearest(stations, pts)[1])


def test_tracked_nearest_of_changing_subsets_is_the_query():
    rng = np.random.default_rng(7)
    gy, gx = np.mgrid[0:30, 0:30]
    pts = np.column_stack([gx.ravel() + 0.5, gy.ravel() + 0.5]).astype(float)
    track = Tracker(pts, reach=5.0, tile=2.0)
    for i, stations in enumerate(walk(rng, np.round(rng.uniform(0, 30, size=(40, 2)) * 2.0) / 2.0, 30, lattice=True)):
        if i % 6 == 0:  # all points, then a watched subset that shrinks, as in refine
            idx = np.arange(len(pts))
            watch = np.sort(rng.choice(len(pts), size=400, replace=False))
        else:
            watch = watch[rng.random(len(watch)) < 0.95]
            idx = watch
        d, label = track(stations, idx)
        d0, label0 = nearest(stations, pts[idx], 5.0)
        assert np.array_equal(d, d0) and np.array_equal(label, label0)
        assert np.array_equal(d, np.sqrt(brute(stations, pts[idx]).min(axis=1)))
    assert track.queried < 0.6 * (5 * len(pts) + 25 * 400)
