"""Coverage progress along the boat's real track: which lakebed cells the sensor has seen.

Grids are metric (the planner's georeferenced grids are: UTM), so grid units are metres.
The sensor model is the planner's (a cone of ``half_angle_deg`` from ``draft`` sees a disc of
radius ``(depth − draft)·tanθ``; water shallower than ``min_depth`` is not surveyed), on the
same bathymetry grid, so "seen" means what the planner means by it.

* ``stations`` mode: a waypoint of the path is being surveyed while valid fixes put the boat
  within ``dwell_tolerance`` m of it (fixes outside it, or none, for up to 1 s do not break
  the dwell, but do not count either); once it has stayed there ``dwell`` s the station is
  *visited* and the cells seen from the mean of those fixes count one more time. The waypoint
  the boat is heading for that it comes near but leaves sooner is *passed* (pass points are
  passed by design); coming near a later one on the way there (a transit from the ramp) leaves
  it pending. Waypoints the boat leaves behind, when a later one is visited or passed, are
  *skipped*, with the reason (the obstacle monitor dropped them from its safe path, or the
  boat did not come within the tolerance).
* ``lines`` mode: every valid fix sees its footprint; a cell's count goes up once per pass
  (fixes in a row that see it count once).

With ``imu_tilt`` the footprint of each fix is shifted by the boat's roll and pitch from the
latest IMU orientation (at most 0.5 s old; :mod:`.tilt`): the sensor looks along the boat's
down axis, so a list moves what it sees sideways by depth · tan(tilt).

Waypoints are the path's poses in order; what is left is the pending waypoints from the
first one not yet done, and the time it takes at survey ``speed`` with ``dwell`` at each.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from lakecover_common.errors import LakecoverError
from lakecover_common.geodesy import Datum
from lakecover_common.messages import Pose2D
from lakecover_common.params import ParamSpec, validate
from lakecover_planner.core.bathymetry import boundary_mask
from lakecover_planner.core.coverage import seen_by
from lakecover_planner.core.lines.plan import LinesPlan
from lakecover_planner.core.planner import METHODS, Plan, load_input, make_plan, resolve_options, survey_for
from lakecover_planner.core.planner import PARAMS as PLAN_PARAMS
from lakecover_planner.core.survey import NothingReachable, Survey
from lakecover_progress.core.frames import GridFrames
from lakecover_progress.core.tilt import footprint_shift

MODES = ('stations', 'lines')
REUSE = 'reuse'
PENDING, VISITED, PASSED, SKIPPED = 0, 1, 2, 3
IMU_MAX_AGE_NS = 500_000_000  # an orientation older than this (from the fix) is not used
MAX_FIX_GAP_NS = 1_000_000_000  # a dwell survives fixes outside the tolerance, or none, this long
NEAREST = 8  # waypoints looked at around each fix

PARAMS: tuple[ParamSpec, ...] = (
    *PLAN_PARAMS,
    ParamSpec(
        'dwell_tolerance', 2.0, 'a station counts while the boat is within this of it (m)', low=0.0, open_low=True
    ),
    ParamSpec(
        'replan_method',
        REUSE,
        "replanning the rest: 'reuse' keeps the plan's pending stations that still see unseen cells, fills "
        "the holes and drops the redundant ones (seconds); a station method plans the rest anew ('': the "
        "planner's method)",
        choices=(REUSE, '', *METHODS),
    ),
    ParamSpec(
        'imu_tilt',
        True,
        "shift each footprint by the boat's roll and pitch from imu/data (the sensor looks along the "
        "boat's down axis); without a recent orientation the footprint is under the boat",
    ),
    ParamSpec(
        'keep_out',
        10.0,
        'a replan keeps stations and legs this far from each waypoint skipped for an obstacle (m; the '
        "monitor's clearance plus the obstacle's size; 0: off)",
        low=0.0,
    ),
)
# the live node's own parameters (it declares PARAMS + NODE_PARAMS); an offline run ignores them
NODE_PARAMS: tuple[ParamSpec, ...] = (
    ParamSpec('publish_period', 1.0, 'seconds between publications of what changed', low=0.05, high=60.0),
    ParamSpec('replan_on_skip', True, 'replan once the boat has left a station the monitor dropped'),
    ParamSpec(
        'state_file',
        '',
        'file the seen counts and waypoint progress are kept in, to carry on from after a restart with the same '
        "plan (~: the home directory; '': not kept)",
    ),
    ParamSpec(
        'state_period',
        5.0,
        'seconds between writes of the state file, when something changed (also written on shutdown)',
        low=0.1,
        high=3600.0,
    ),
)


class ObstructedRest(LakecoverError):
    """What is still unseen cannot be seen without going near an obstacle the monitor skipped."""

    def __init__(self, message: str, cells: int) -> None:
        super().__init__(message)
        self.cells = cells  # the unseen surveyed cells left


@dataclass(frozen=True)
class Summary:
    """What has been done so far."""

    fraction_seen: float  # of the surveyed cells
    seen_cells: int
    surveyed_cells: int
    visited: int  # stations dwelt at
    passed: int  # waypoints come near without the dwell
    skipped: int
    pending: int
    remaining_time_s: float  # at survey speed, dwells included
    boat_time_s: float  # from the first valid fix to the last
    distance_m: float  # along the valid fixes

    def as_dict(self) -> dict[str, float | int]:
        return dict(vars(self))


@dataclass
class _Dwell:
    index: int
    start: int
    last: int
    sx: float = 0.0
    sy: float = 0.0
    n: int = 0


class Progress:
    """Seen cells, waypoint states and what is left; fed the datum, the path and fixes in time order."""

    def __init__(self, values: Mapping[str, Any], survey: Survey | None = None) -> None:
        own = {s.name for s in PARAMS} - {s.name for s in PLAN_PARAMS}
        v = validate(PARAMS, values)
        self.options = v
        self.plan_options = resolve_options({k: x for k, x in v.items() if k not in own})
        self.survey = survey or survey_of(self.plan_options)
        self.counts = np.zeros(self.survey.surveyed.shape, dtype=np.int32)
        self._last_pass = np.full(self.counts.size, -2, dtype=np.int64)
        self._fix_index = 0
        self.frames: GridFrames | None = None
        self.plan: list[Pose2D] = []  # the planner's path, as received (poses may be a replan of it)
        self.poses: list[Pose2D] = []
        self.grid_xy = np.zeros((0, 2))
        self.state = np.zeros(0, dtype=np.int8)
        self.reasons: dict[int, str] = {}
        self.cursor = 0
        self.dropped: set[int] = set()  # waypoints the monitor's safe path leaves out now
        self.ever_dropped: set[int] = set()  # ... or left out at some time on this path
        self.totals = {'visited': 0, 'passed': 0, 'skipped': 0, 'dropped': 0}  # dropped: skipped for the monitor
        self.history: list[dict[str, Any]] = []  # visited / skipped waypoints of earlier paths too
        self.obstacles: list[tuple[float, float]] = []  # waypoints skipped for an obstacle there (grid units)
        self.position: tuple[float, float] | None = None  # grid units
        self.track: list[tuple[float, float]] = []  # every valid fix, grid units
        self._track_array = np.zeros((0, 2))  # the track as of the latest snapshot (grown, not rebuilt)
        self._tree: cKDTree | None = None
        self._orientation: tuple[int, tuple[float, float, float, float]] | None = None  # (stamp, x y z w)
        self._dwell: _Dwell | None = None
        self._first: int | None = None
        self._last: int | None = None
        self.distance = 0.0
        self._carried_to: int | None = None  # after a restore: the last fix the state held (ns)
        self.repeated = 0  # fixes not counted again: the state held them already

    # inputs -------------------------------------------------------------------------------------

    def on_datum(self, latitude: float, longitude: float, altitude: float = 0.0) -> None:
        """The map frame's datum; the same one again (a planner that restarted) changes nothing."""
        datum = Datum(float(latitude), float(longitude), float(altitude))
        if self.frames is not None and self.frames.datum == datum:
            return
        self.frames = GridFrames(self.survey.bathy, datum)
        if self.poses:
            self.follow(self.poses)

    def on_path(self, poses: Sequence[Pose2D]) -> None:
        """The planner's plan: its waypoints start pending. The same plan again (a planner that
        restarted, or a bag split that starts with it) changes nothing: a replan of it being
        followed and the waypoints done are kept."""
        poses = list(poses)
        if poses == self.plan:
            return
        self.plan = poses
        self.follow(poses)

    def follow(self, poses: Sequence[Pose2D]) -> None:
        """A path to follow (the plan, or a replanned remainder): its waypoints start pending."""
        self.poses = list(poses)
        n = len(self.poses)
        self.state = np.zeros(n, dtype=np.int8)
        self.reasons = {}
        self.cursor = 0
        self.dropped, self.ever_dropped = set(), set()
        self._dwell = None
        if self.frames is None or n == 0:
            self.grid_xy, self._tree = np.zeros((0, 2)), None
            return
        self.grid_xy = self.frames.map_to_grid([p.x for p in self.poses], [p.y for p in self.poses])
        self._tree = cKDTree(self.grid_xy)

    def on_safe_path(self, poses: Sequence[Pose2D]) -> None:
        """The monitor's safe path: waypoints missing from it are being skipped for an obstacle."""
        kept = {(round(p.x, 3), round(p.y, 3)) for p in poses}
        self.dropped = {i for i, p in enumerate(self.poses) if (round(p.x, 3), round(p.y, 3)) not in kept}
        self.ever_dropped |= self.dropped

    def on_imu(self, stamp: int, orientation: tuple[float, float, float, float] | None) -> None:
        """The boat's orientation (quaternion x, y, z, w of base_link in ENU; None: the IMU gives none)."""
        self._orientation = None if orientation is None else (stamp, orientation)

    def footprint(self, x: float, y: float, stamp: int) -> tuple[float, float] | None:
        """The middle of the footprint (grid units) seen from the boat at (x, y) at ``stamp``:
        under the boat, or shifted by its tilt (``imu_tilt``, :mod:`.tilt`; the grid's axes are
        taken as east and north); None when it is tilted too far to count."""
        o = self._orientation
        if not self.options['imu_tilt'] or o is None or abs(stamp - o[0]) > IMU_MAX_AGE_NS:
            return x, y
        r, c = self.survey.bathy.cell_of(np.array([x]), np.array([y]))
        height = float(self.survey.bathy.depth[r[0], c[0]]) - self.plan_options['draft']
        if not (math.isfinite(height) and height > 0.0):
            return x, y
        shift = footprint_shift(o[1], height)
        return None if shift is None else (x + shift[0], y + shift[1])

    def on_fix(self, stamp: int, latitude: float, longitude: float, valid: bool) -> None:
        """One GPS fix (ns, deg); fixes without a valid position only break a dwell. After a
        :meth:`restore`, fixes no later than the last one it held are not counted again (a bag
        replayed twice)."""
        if self._carried_to is not None and stamp <= self._carried_to:
            self.repeated += 1
            return
        if not valid or self.frames is None:
            return
        x, y = self.frames.fix_to_grid(longitude, latitude)[0]
        x, y = float(x), float(y)
        if self.position is not None and self._last is not None:
            self.distance += math.hypot(x - self.position[0], y - self.position[1])
        self.position = (x, y)
        self.track.append(self.position)
        self._first = stamp if self._first is None else self._first
        self._last = stamp
        self._fix_index += 1
        foot = self.footprint(x, y, stamp)
        if self.options['mode'] == 'lines' and foot is not None:
            self._see_along(*foot)
        near = self._near(x, y)
        if self.options['mode'] == 'lines':
            if near is not None:
                self._finish(near, VISITED)
            return
        self._dwell_at(near, stamp, foot)

    # the two modes ------------------------------------------------------------------------------

    def _see_along(self, x: float, y: float) -> None:
        cells = seen_by(self.survey, x, y)
        new = cells[self._last_pass[cells] < self._fix_index - 1]
        self.counts.ravel()[new] += 1
        self._last_pass[cells] = self._fix_index

    def _near(self, x: float, y: float) -> int | None:
        """The first pending waypoint within the tolerance (None if none)."""
        if self._tree is None:
            return None
        tol = self.options['dwell_tolerance']
        k = min(NEAREST, len(self.poses))
        dist, idx = self._tree.query((x, y), k=k, distance_upper_bound=tol)
        found = [int(i) for d, i in zip(np.atleast_1d(dist), np.atleast_1d(idx), strict=True) if math.isfinite(d)]
        pending = sorted(i for i in found if self.state[i] == PENDING)
        return pending[0] if pending else None

    def _dwell_at(self, near: int | None, stamp: int, foot: tuple[float, float] | None) -> None:
        d = self._dwell
        if d is not None and near != d.index:
            if near is None and stamp - d.last <= MAX_FIX_GAP_NS:
                return  # a fix just outside the tolerance (GPS noise) does not end the dwell
            if d.index == self._next_due():  # left before the dwell was done
                self._finish(d.index, PASSED, (d.last - d.start) / 1e9)
            d = self._dwell = None  # (passing a later station on the way is no sign of progress)
        if near is None:
            return
        if d is not None and stamp - d.last > MAX_FIX_GAP_NS:
            d = self._dwell = _Dwell(near, stamp, stamp)  # no valid fix for a while: start again
        if d is None:
            d = self._dwell = _Dwell(near, stamp, stamp)
        d.last = stamp
        if foot is not None:
            d.sx, d.sy, d.n = d.sx + foot[0], d.sy + foot[1], d.n + 1
        if (stamp - d.start) / 1e9 >= self.options['dwell']:
            if d.n:
                self.counts.ravel()[seen_by(self.survey, d.sx / d.n, d.sy / d.n)] += 1
            self._dwell = None
            self._finish(d.index, VISITED)

    def _next_due(self) -> int | None:
        """The first pending waypoint the monitor does not leave out now: where the boat is heading."""
        return next(
            (i for i in range(self.cursor, len(self.poses)) if self.state[i] == PENDING and i not in self.dropped),
            None,
        )

    def _finish(self, index: int, state: int, dwelt: float | None = None) -> None:
        """Waypoint ``index`` is done (visited or passed); pending ones before it are skipped.
        One the monitor dropped (at any time) and the boat only passed counts as skipped for it;
        ``dwelt`` is how long a passed one had valid fixes within the tolerance (s)."""
        if state == PASSED and index in self.ever_dropped:
            self._skip(index, 'dropped by the obstacle monitor')
            self.cursor = max(self.cursor, index + 1)
            return
        self.state[index] = state
        self.totals['visited' if state == VISITED else 'passed'] += 1
        entry = {'pose': self.poses[index], 'state': 'visited' if state == VISITED else 'passed'}
        if dwelt is not None:
            entry['dwelt_s'] = round(dwelt, 2)
        self.history.append(entry)
        for i in range(self.cursor, index):
            if self.state[i] == PENDING:
                self._skip(
                    i, 'dropped by the obstacle monitor' if i in self.ever_dropped else 'not reached within tolerance'
                )
        self.cursor = max(self.cursor, index + 1)

    def _skip(self, index: int, why: str) -> None:
        if index in self.ever_dropped:
            self.obstacles.append((float(self.grid_xy[index, 0]), float(self.grid_xy[index, 1])))
        self.state[index] = SKIPPED
        self.reasons[index] = why
        self.totals['skipped'] += 1
        self.totals['dropped'] += index in self.ever_dropped
        self.history.append({'pose': self.poses[index], 'state': 'skipped', 'reason': why})

    # outputs ------------------------------------------------------------------------------------

    def seen(self) -> NDArray[np.bool_]:
        """Surveyed cells seen at least once."""
        return self.survey.surveyed & (self.counts > 0)

    def remaining(self) -> list[Pose2D]:
        """The pending waypoints from the first one not yet done, in order."""
        return [p for i, p in enumerate(self.poses) if i >= self.cursor and self.state[i] == PENDING]

    def remaining_time(self) -> float:
        """Seconds to drive the remaining waypoints from the boat at survey speed, with the dwells."""
        rest = [i for i in range(self.cursor, len(self.poses)) if self.state[i] == PENDING]
        if not rest:
            return 0.0
        pts = self.grid_xy[rest]
        if self.position is not None:
            pts = np.vstack([self.position, pts])
        length = float(np.hypot(*np.diff(pts, axis=0).T).sum())
        dwell = self.options['dwell'] if self.options['mode'] == 'stations' else 0.0
        return length / self.options['speed'] + dwell * len(rest)

    def summary(self) -> Summary:
        seen = int(self.seen().sum())
        total = int(self.survey.surveyed.sum())
        pending = int(np.count_nonzero(self.state[self.cursor :] == PENDING))
        boat = 0.0 if self._first is None else (self._last - self._first) / 1e9
        return Summary(
            seen / total,
            seen,
            total,
            self.totals['visited'],
            self.totals['passed'],
            self.totals['skipped'],
            pending,
            self.remaining_time(),
            boat,
            self.distance,
        )

    # carrying on after a restart (core/state.py writes these to the state file) -----------------

    def snapshot(self) -> tuple[dict[str, Any], dict[str, NDArray[Any]]]:
        """Everything a restarted progress needs to carry on as if it had never stopped: (values
        JSON can hold, arrays), copies taken now. Of the per-pass marks of lines mode only the
        cells the latest fix saw matter (a pass goes on only from one fix to the next)."""
        d = self._dwell
        new = np.array(self.track[len(self._track_array) :], dtype=np.float64).reshape(-1, 2)
        self._track_array = np.concatenate([self._track_array, new])
        values = {
            'fix_index': self._fix_index,
            'first': self._first,
            'last': self._last,
            'distance': self.distance,
            'position': self.position,
            'cursor': self.cursor,
            'reasons': {str(i): why for i, why in self.reasons.items()},
            'dropped': sorted(self.dropped),
            'ever_dropped': sorted(self.ever_dropped),
            'totals': dict(self.totals),
            'history': [{**h, 'pose': [h['pose'].x, h['pose'].y, h['pose'].yaw]} for h in self.history],
            'obstacles': [list(o) for o in self.obstacles],
            'dwell': None if d is None else dataclasses.asdict(d),
            'orientation': None if self._orientation is None else [self._orientation[0], *self._orientation[1]],
        }
        arrays = {
            'counts': self.counts.copy(),
            'last_cells': np.flatnonzero(self._last_pass == self._fix_index),
            'track': self._track_array,
            'plan': _pose_array(self.plan),
            'poses': _pose_array(self.poses),
            'state': self.state.copy(),
        }
        return values, arrays

    def restore(self, values: Mapping[str, Any], arrays: Mapping[str, NDArray[Any]]) -> None:
        """Carry on from a :meth:`snapshot` taken on this survey and datum (core/state.py checks
        that); ValueError, before anything changes, when the pieces do not fit together."""
        counts = np.asarray(arrays['counts'])
        plan, poses = _poses_of(arrays['plan']), _poses_of(arrays['poses'])
        state = np.asarray(arrays['state'])
        last = np.asarray(arrays['last_cells'])
        track = np.asarray(arrays['track'], dtype=np.float64)
        if counts.shape != self.counts.shape or counts.dtype.kind != 'i' or (counts < 0).any():
            raise ValueError(f"seen counts of shape {counts.shape}, not the grid's {self.counts.shape}")
        if state.shape != (len(poses),) or not np.isin(state, (PENDING, VISITED, PASSED, SKIPPED)).all():
            raise ValueError('waypoint states do not match the path')
        if last.ndim != 1 or (last.size and (last.min() < 0 or last.max() >= counts.size)):
            raise ValueError('per-pass marks outside the grid')
        if track.ndim != 2 or track.shape[1] != 2:
            raise ValueError('the track is not a list of points')
        d, o = values['dwell'], values['orientation']
        dwell = None if d is None else _Dwell(**d)
        if dwell is not None and not 0 <= dwell.index < len(poses):
            raise ValueError('the dwell is at a waypoint the path does not have')
        position = values['position']
        fields = {
            'plan': plan,
            'counts': counts.astype(np.int32),
            '_fix_index': int(values['fix_index']),
            'track': [(float(x), float(y)) for x, y in track],
            '_track_array': track.copy(),
            '_first': None if values['first'] is None else int(values['first']),
            '_last': None if values['last'] is None else int(values['last']),
            'distance': float(values['distance']),
            'position': None if position is None else (float(position[0]), float(position[1])),
            'cursor': int(values['cursor']),
            'reasons': {int(i): str(why) for i, why in values['reasons'].items()},
            'dropped': {int(i) for i in values['dropped']},
            'ever_dropped': {int(i) for i in values['ever_dropped']},
            'totals': {k: int(values['totals'][k]) for k in self.totals},
            'history': [{**h, 'pose': Pose2D(*map(float, h['pose']))} for h in values['history']],
            'obstacles': [(float(x), float(y)) for x, y in values['obstacles']],
            '_dwell': dwell,
            '_orientation': None if o is None else (int(o[0]), tuple(float(q) for q in o[1:5])),
        }
        self.follow(poses)  # the followed path placed on the grid, then its progress
        vars(self).update(fields)
        self.state = state.astype(np.int8)
        self._last_pass = np.full(self.counts.size, -2, dtype=np.int64)
        self._last_pass[last] = self._fix_index
        self._carried_to = self._last

    # replanning ---------------------------------------------------------------------------------

    def replan(self, say: Callable[[str], None] | None = None) -> Plan | LinesPlan:
        """Plan the still-unseen cells from the boat's position (see :class:`ReplanRequest`)."""
        return self.replan_request().run(say)

    def replan_request(self) -> ReplanRequest:
        """What a replan needs, taken now (a node takes it under its lock and plans outside it)."""
        if self.position is None or self.frames is None:
            raise LakecoverError('no valid fix yet: the boat position to replan from is unknown')
        return ReplanRequest(
            self.survey,
            self.replan_options(),
            self.frames,
            self.position,
            self.seen(),
            self.pending_stations(),
            self.keep_out(),
            self.options['keep_out'],
        )

    def keep_out(self) -> NDArray[np.bool_] | None:
        """Cells within ``keep_out`` of a waypoint skipped for an obstacle, or left out of the
        monitor's safe path now (None if there is none). Each disc stops a cell short of the
        boat: it is there, and the replan starts from there."""
        radius = self.options['keep_out']
        points = self.obstacles + [tuple(self.grid_xy[i]) for i in sorted(self.dropped) if self.state[i] == PENDING]
        if not points or radius <= 0:
            return None
        bathy = self.survey.bathy
        cell = max(abs(bathy.dx), abs(bathy.dy))
        rows, cols = np.indices(bathy.depth.shape)
        xy = bathy.centres(rows.ravel(), cols.ravel())
        mask = np.zeros(len(xy), dtype=bool)
        for p in points:
            r = radius if self.position is None else min(radius, math.dist(p, self.position) - cell)
            mask |= np.hypot(xy[:, 0] - p[0], xy[:, 1] - p[1]) <= r
        return mask.reshape(bathy.depth.shape) if mask.any() else None

    def replan_options(self) -> dict[str, Any]:
        """The planner's options for replanning: its own, but for a ``replan_method`` station method."""
        method = self.options['replan_method']
        return dict(self.plan_options, method=method) if method not in ('', REUSE) else dict(self.plan_options)

    def pending_stations(self) -> NDArray[np.float64] | None:
        """The pending waypoints (grid units) to replan from with ``replan_method`` 'reuse', else
        None (also in lines mode: a line plan is planned afresh)."""
        if self.options['replan_method'] != REUSE or self.options['mode'] == 'lines':
            return None
        pending = [i for i in range(self.cursor, len(self.poses)) if self.state[i] == PENDING]
        return self.grid_xy[pending]


@dataclass(frozen=True)
class ReplanRequest:
    """A replan of the unseen cells from the boat's position, with what it keeps out of."""

    survey: Survey
    plan_options: Mapping[str, Any]
    frames: GridFrames
    position: tuple[float, float]  # grid units
    seen: NDArray[np.bool_]
    reuse: NDArray[np.float64] | None
    keep_out: NDArray[np.bool_] | None
    keep_out_m: float

    def run(self, say: Callable[[str], None] | None = None) -> Plan | LinesPlan:
        """The plan of the rest (:func:`replan_rest`); when only cells within the keep-out of
        obstacles are left, :class:`ObstructedRest` says so."""
        try:
            return replan_rest(
                self.survey, self.plan_options, self.frames, self.position, self.seen, say, self.reuse, self.keep_out
            )
        except NothingReachable as e:
            if self.keep_out is None:
                raise
            unseen = int((self.survey.surveyed & ~self.seen).sum())
            raise ObstructedRest(
                f'the {unseen} unseen cells lie within {self.keep_out_m} m of obstacles the monitor '
                'skipped, or out of reach: nothing left to plan',
                unseen,
            ) from e


def replan_rest(
    survey: Survey,
    plan_options: Mapping[str, Any],
    frames: GridFrames,
    position: tuple[float, float],
    seen: NDArray[np.bool_],
    say: Callable[[str], None] | None = None,
    reuse: NDArray[np.float64] | None = None,
    keep_out: NDArray[np.bool_] | None = None,
) -> Plan | LinesPlan:
    """Plan the cells not ``seen`` from ``position`` (grid units) with the planner core and the
    same options, from the ``reuse`` stations if given, keeping out of the ``keep_out`` cells;
    the plan's ``map_route`` is in the map frame of ``frames``."""
    if not (survey.surveyed & ~seen).any():
        raise LakecoverError('every surveyed cell has been seen: nothing left to plan')
    opts = dict(plan_options, start_x=position[0], start_y=position[1], closed=False)
    plan = make_plan(opts, say, seen=seen, reuse=reuse, keep_out=keep_out)
    xy = frames.grid_to_map(plan.grid_route[:, 0], plan.grid_route[:, 1])
    return dataclasses.replace(plan, datum=frames.datum, map_route=xy)


def _pose_array(poses: Sequence[Pose2D]) -> NDArray[np.float64]:
    return np.array([(p.x, p.y, p.yaw) for p in poses], dtype=np.float64).reshape(-1, 3)


def _poses_of(a: NDArray[Any]) -> list[Pose2D]:
    a = np.asarray(a, dtype=np.float64)
    if a.ndim != 2 or a.shape[1] != 3:
        raise ValueError('a path is not a list of (x, y, yaw)')
    return [Pose2D(float(x), float(y), float(yaw)) for x, y, yaw in a]


def survey_of(plan_options: Mapping[str, Any]) -> Survey:
    """The planner's survey (sensor model, masks) for the options, as make_plan builds it."""
    bathy = load_input(plan_options)
    mask = boundary_mask(bathy, plan_options['boundary']) if plan_options['boundary'] else None
    return survey_for(plan_options, bathy, mask)
