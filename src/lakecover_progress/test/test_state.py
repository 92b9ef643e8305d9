"""The state file: a progress cut in two at any moment and carried on from its file ends exactly
as one that never stopped; another plan or survey, or a damaged file, starts fresh with one line
and keeps the file aside; writes are atomic."""

import json
import zipfile
from pathlib import Path

import numpy as np
import pytest

from lakecover_common.bag import read_bag
from lakecover_common.errors import LakecoverError
from lakecover_common.messages import Pose2D
from lakecover_common.params import load_ros_params, validate
from lakecover_progress.bagfeed import apply
from lakecover_progress.core import state as state_mod
from lakecover_progress.core.progress import NODE_PARAMS, Progress
from lakecover_progress.core.state import StateFile, state_path

ROOT = Path(__file__).resolve().parents[3]
DATA = ROOT / 'src' / 'lakecover_sim' / 'lakecover_sim' / 'data'
PARAMS = {**load_ros_params(DATA / 'drive.yaml', 'lakecover_progress'), 'boundary': str(DATA / 'drive_area.geojson')}
S = 1_000_000_000


@pytest.fixture(scope='module')
def messages():
    """The committed drive's decoded inputs: fixes, IMU, plan, datum, the monitor's safe path."""
    return list(read_bag(ROOT / 'bags' / 'drive_sample_expected'))


class Said:
    def __init__(self):
        self.lines, self.warnings = [], []

    def file(self, path):
        return StateFile(path, self.lines.append, self.warnings.append)


def fed(params, msgs, state=None):
    p = Progress(params)
    for m in msgs:
        apply(p, m)
        if state is not None:
            state.resume(p)
    return p


def latched(msgs):
    """What a restarted node gets at once: the latest path, datum and safe path (transient-local)."""
    return list({m.topic: m for m in msgs if m.topic != '/gps/fix' and m.topic != '/imu/data'}.values())


def same(a, b):
    """Two progresses agree in everything they report and carry."""
    assert np.array_equal(a.counts, b.counts)
    assert a.summary() == b.summary()
    assert a.history == b.history and a.reasons == b.reasons and a.totals == b.totals
    assert a.remaining() == b.remaining() and a.track == b.track


@pytest.mark.parametrize('mode', ['stations', 'lines'])
@pytest.mark.parametrize('cut_s', [20.0, 'mid-dwell', 131.0])
def test_a_progress_cut_in_two_ends_as_one_that_never_stopped(messages, tmp_path, mode, cut_s, mid_dwell):
    params = {**PARAMS, 'mode': mode, 'turn_radius': 4.0} if mode == 'lines' else PARAMS
    t0 = next(m.stamp for m in messages if m.topic == '/gps/fix')
    cut = mid_dwell(PARAMS, messages) if cut_s == 'mid-dwell' else t0 + round(cut_s * S)
    whole = fed(params, messages)
    said = Said()
    state = said.file(tmp_path / 's.npz')
    first = fed(params, [m for m in messages if m.stamp <= cut], state)
    assert said.lines == [f'no state in {tmp_path / "s.npz"} yet: starting fresh']
    assert state.save(first)
    rest = [*latched([m for m in messages if m.stamp <= cut]), *(m for m in messages if m.stamp > cut)]
    said = Said()
    second = fed(params, rest, said.file(tmp_path / 's.npz'))
    assert len(said.lines) == 1 and said.lines[0].startswith(f'resumed from {tmp_path / "s.npz"} (saved ')
    assert f'{first.summary().seen_cells} of {first.summary().surveyed_cells} cells seen' in said.lines[0]
    assert not said.warnings
    same(second, whole)
    assert whole.summary().seen_cells > first.summary().seen_cells > 0


def test_a_cut_in_the_middle_of_a_dwell_carries_the_dwell_on(messages, tmp_path, mid_dwell):
    """A cut while the boat is dwelling at a station (the case above includes it) carries the dwell on."""
    cut = mid_dwell(PARAMS, messages)
    first = fed(PARAMS, [m for m in messages if m.stamp <= cut])
    assert first._dwell is not None and first._dwell.n > 0
    values, arrays = first.snapshot()
    again = Progress(PARAMS)
    for m in latched([m for m in messages if m.stamp <= cut]):
        apply(again, m)
    again.restore(json.loads(json.dumps(values)), arrays)  # as the file holds it
    assert again._dwell == first._dwell


def test_the_file_holds_no_more_seen_than_was_seen_when_written(messages, tmp_path):
    """A node that crashes after a write has lost the fixes since, never gained any."""
    t0 = next(m.stamp for m in messages if m.topic == '/gps/fix')
    said = Said()
    state = said.file(tmp_path / 's.npz')
    p = fed(PARAMS, [m for m in messages if m.stamp <= t0 + 90 * S], state)
    state.save(p)
    at_write = p.counts.copy()
    for m in messages:
        if m.stamp > t0 + 90 * S:
            apply(p, m)
    assert (p.counts > at_write).any()  # it went on seeing, and crashed without writing
    again = fed(PARAMS, latched(messages), said.file(tmp_path / 's.npz'))
    assert np.array_equal(again.counts, at_write)


def a_saved_file(messages, path, params=PARAMS):
    state = StateFile(path, lambda _: None, lambda _: None)
    p = fed(params, messages[: len(messages) // 2], state)
    assert state.save(p)
    return p


@pytest.mark.parametrize(
    'change, what',
    [
        ('plan', 'another plan'),
        ('datum', 'another plan'),
        ('half_angle_deg', 'other survey parameters'),
        ('dwell', 'other survey parameters'),
    ],
)
def test_another_plan_or_survey_starts_fresh_in_one_line_and_keeps_the_file(messages, tmp_path, change, what):
    path = tmp_path / 'progress_state.npz'
    a_saved_file(messages, path)
    kept = path.read_bytes()
    params = dict(PARAMS)
    msgs = latched(messages)
    if change == 'plan':  # one waypoint 1 cm further east
        p0 = Progress(PARAMS)
        apply(p0, next(m for m in msgs if m.topic == '/lakecover/path'))
        poses = [Pose2D(p0.plan[0].x + 0.01, p0.plan[0].y, p0.plan[0].yaw), *p0.plan[1:]]
    elif change == 'datum':
        (datum,) = [m for m in msgs if m.topic == '/lakecover/datum']
        datum.msg.latitude += 1e-7
    else:
        params[change] = params.get(change, 10.0) + 1.0
    said = Said()
    state = said.file(path)
    p = Progress(params)
    for m in msgs:
        apply(p, m)
        if change == 'plan' and m.topic == '/lakecover/path':
            p.on_path(poses)
        assert not state.resume(p)
    aside = tmp_path / 'progress_state.other.npz'
    assert said.lines == [f'{path} holds the progress of {what}: starting fresh, kept as {aside}']
    assert not said.warnings and not path.exists() and aside.read_bytes() == kept
    assert not p.counts.any() and p.remaining() == p.poses and not p.history


def truncated(data, _tmp_path):
    return data[: len(data) // 2]


def garbage(_data, _tmp_path):
    return b'not a state file\n' * 10


def other_version(data, tmp_path):
    with np.load(tmp_path / 'x.npz') as z:
        arrays = {k: z[k] for k in z.files}
    meta = json.loads(str(arrays['meta'][()]))
    meta['header']['version'] = 99
    arrays['meta'] = np.array(json.dumps(meta))
    np.savez(tmp_path / 'y.npz', **arrays)
    return (tmp_path / 'y.npz').read_bytes()


def missing_counts(data, tmp_path):
    with np.load(tmp_path / 'x.npz') as z:
        arrays = {k: z[k] for k in z.files if k != 'counts'}
    np.savez(tmp_path / 'y.npz', **arrays)
    return (tmp_path / 'y.npz').read_bytes()


def wrong_grid(data, tmp_path):
    with np.load(tmp_path / 'x.npz') as z:
        arrays = {k: z[k] for k in z.files}
    arrays['counts'] = arrays['counts'][1:]
    np.savez(tmp_path / 'y.npz', **arrays)
    return (tmp_path / 'y.npz').read_bytes()


@pytest.mark.parametrize(
    'damage, why',
    [
        (truncated, 'BadZipFile'),
        (garbage, 'ValueError'),
        (other_version, 'format version 99, this is version 1'),
        (missing_counts, "KeyError: 'counts'"),
        (wrong_grid, 'not the grid'),
    ],
)
def test_a_damaged_file_is_one_warning_starts_fresh_and_is_kept(messages, tmp_path, damage, why):
    a_saved_file(messages, tmp_path / 'x.npz')
    path = tmp_path / 'progress_state.npz'
    data = damage((tmp_path / 'x.npz').read_bytes(), tmp_path)
    path.write_bytes(data)
    said = Said()
    p = fed(PARAMS, latched(messages), said.file(path))
    aside = tmp_path / 'progress_state.unreadable.npz'
    assert not said.lines and len(said.warnings) == 1, said.warnings
    assert said.warnings[0].startswith(f'{path} is unreadable (') and why in said.warnings[0]
    assert said.warnings[0].endswith(f'): starting fresh, kept as {aside}')
    assert aside.read_bytes() == data and not path.exists()
    assert not p.counts.any() and p.remaining() == p.poses  # fresh: the whole plan


def test_a_failed_write_leaves_the_old_file_whole_and_no_temporary_file(messages, tmp_path, monkeypatch):
    path = tmp_path / 'progress_state.npz'
    p = a_saved_file(messages, path)
    old = path.read_bytes()

    def disk_full(f, **arrays):
        f.write(b'PK partial')
        raise OSError(28, 'No space left on device')

    monkeypatch.setattr(state_mod.np, 'savez_compressed', disk_full)
    with pytest.raises(LakecoverError, match=f'cannot write the state file {path}: No space left on device'):
        state_mod.write(path, state_mod.capture(p))
    assert path.read_bytes() == old and sorted(tmp_path.iterdir()) == [path]
    # a write that a crash cut short leaves its temporary file: the next start removes it
    (tmp_path / '.progress_state.npz.k3j2.tmp').write_bytes(b'PK partial')
    monkeypatch.undo()
    said = Said()
    again = fed(PARAMS, latched(messages), said.file(path))
    assert sorted(tmp_path.iterdir()) == [path] and said.lines[0].startswith('resumed from')
    assert np.array_equal(again.counts, p.counts)


def test_state_file_parameter(tmp_path, monkeypatch):
    monkeypatch.setenv('HOME', str(tmp_path))
    assert state_path('') is None and state_path('  ') is None
    assert state_path('~/.ros/lakecover/progress_state.npz') == tmp_path / '.ros/lakecover/progress_state.npz'
    with pytest.raises(LakecoverError, match='is a directory'):
        state_path(str(tmp_path))
    specs = {s.name: s for s in NODE_PARAMS}
    assert validate(NODE_PARAMS, {})['state_file'] == '' and specs['state_period'].default == 5.0
    with pytest.raises(LakecoverError, match='state_period'):
        validate(NODE_PARAMS, {'state_period': 0.0})


def test_the_same_plan_or_datum_again_changes_nothing(messages):
    """A planner that restarts republishes its latched plan and datum: the progress, and a replan
    being followed, are kept (before, the waypoints all started pending again)."""
    p = fed(PARAMS, messages[: len(messages) // 2])
    done, remaining = p.totals.copy(), p.remaining()
    assert p.totals['visited'] >= 2 and len(remaining) < len(p.plan)
    for m in latched(messages):
        apply(p, m)
    assert p.totals == done and p.remaining() == remaining
    p.follow(remaining[1:])  # a replan
    for m in latched(messages):
        apply(p, m)
    assert p.remaining() == remaining[1:]


def test_the_file_is_a_plain_zip_of_arrays_read_without_pickle(messages, tmp_path):
    path = tmp_path / 'progress_state.npz'
    a_saved_file(messages, path)
    with zipfile.ZipFile(path) as z:
        assert sorted(z.namelist()) == sorted(
            f'{k}.npy' for k in ('meta', 'counts', 'last_cells', 'track', 'plan', 'poses', 'state')
        )
    header, _values, arrays = state_mod.read(path)
    assert header['format'] == 'lakecover_progress state' and header['version'] == 1
    assert set(header['identity']) == {'plan', 'survey'} and arrays['counts'].dtype == np.int32
