"""The progress's state file: what a restarted node (or a replay of the rest of a drive) carries on from.

One ``.npz`` (numpy's zip of arrays, read without pickle): the seen counts, the waypoint
progress of the path followed (a replan of the plan included), the track and the dwell under
way (:meth:`Progress.snapshot`), a JSON header with the format ``VERSION`` and the identity of
the plan: a SHA-256 of the planner's waypoints and datum, and one of the survey (bathymetry
grid, footprint radii, the cells to survey, the options that decide what counts as seen). It
is written whole to a temporary file beside it and moved over it (``os.replace``), so a crash
or a power cut leaves the old file or the new one, never half of one; the snapshot is taken at
one instant, so the file never holds more seen than had been seen.

On start, once the plan and the datum are known, :meth:`StateFile.resume` carries on from
the file only when both identities match; a file of another plan or survey, of another
format version, or unreadable is said in one line and moved aside (``NAME.other.npz``,
``NAME.unreadable.npz``): the progress starts fresh and nothing recorded is lost.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import tempfile
import time
import zipfile
import zlib
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from lakecover_common.errors import LakecoverError
from lakecover_progress.core.progress import Progress

FORMAT = 'lakecover_progress state'
VERSION = 1
# the options that decide what counts as seen and when a waypoint is done (the sensor model's
# are in the survey's radii and masks); speed, the replan options and the node's own are not
SEEN_OPTIONS = ('mode', 'dwell', 'dwell_tolerance', 'imu_tilt', 'half_angle_deg', 'draft', 'min_depth')
# what reading a damaged or foreign file raises (numpy's zip reader, JSON, the checks of restore)
_UNREADABLE = (OSError, ValueError, TypeError, KeyError, IndexError, AttributeError, EOFError)
_UNREADABLE += (zipfile.BadZipFile, zlib.error)


def state_path(text: str) -> Path | None:
    """The state file a ``state_file`` parameter names (``~`` expanded; '' → None: none kept);
    LakecoverError when it names a directory."""
    if not text.strip():
        return None
    path = Path(text.strip()).expanduser()
    if path.is_dir():
        raise LakecoverError(f'state_file {path} is a directory: name a file (e.g. {path}/progress_state.npz)')
    return path


def _digest(*parts: bytes | str) -> str:
    h = hashlib.sha256()
    for part in parts:
        data = part.encode() if isinstance(part, str) else part
        h.update(len(data).to_bytes(8, 'little'))
        h.update(data)
    return h.hexdigest()


def identity(progress: Progress) -> dict[str, str]:
    """The plan's identity (the planner's waypoints and the datum) and the survey's (grid,
    footprint radii, cells to survey, the options deciding what is seen), as SHA-256 hex."""
    if progress.frames is None:
        raise LakecoverError('no datum yet: the plan cannot be placed')
    d = progress.frames.datum
    plan = np.array([(p.x, p.y, p.yaw) for p in progress.plan], dtype='<f8')
    survey = progress.survey
    b = survey.bathy
    grid = json.dumps([b.shape, b.x0, b.y0, b.dx, b.dy, b.crs])
    options = json.dumps({k: progress.options[k] for k in SEEN_OPTIONS}, sort_keys=True)
    return {
        'plan': _digest(plan.tobytes(), np.array([d.latitude, d.longitude, d.altitude], dtype='<f8').tobytes()),
        'survey': _digest(
            grid,
            options,
            np.ascontiguousarray(survey.radius, dtype='<f8').tobytes(),
            np.packbits(survey.surveyed).tobytes(),
        ),
    }


@dataclass(frozen=True)
class Capture:
    """A progress at one instant, ready to be written (taken under a node's lock, written outside it)."""

    header: dict[str, Any]
    values: dict[str, Any]
    arrays: dict[str, NDArray[Any]]


def capture(progress: Progress) -> Capture:
    values, arrays = progress.snapshot()
    header = {'format': FORMAT, 'version': VERSION, 'identity': identity(progress), 'saved_unix': time.time()}
    return Capture(header, values, arrays)


def write(path: Path, snap: Capture) -> None:
    """Write ``snap`` to ``path`` atomically (a temporary file beside it, flushed to disk, then
    moved over it); LakecoverError, with ``path`` left as it was, when that fails."""
    meta = np.array(json.dumps({'header': snap.header, 'values': snap.values}))
    tmp = None
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=path.parent, prefix=f'.{path.name}.', suffix='.tmp', delete=False) as f:
            tmp = Path(f.name)
            np.savez_compressed(f, meta=meta, **snap.arrays)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
        tmp = None
    except OSError as exc:
        raise LakecoverError(f'cannot write the state file {path}: {exc.strerror or exc}') from exc
    finally:
        if tmp is not None:
            with contextlib.suppress(OSError):
                tmp.unlink()


def read(path: Path) -> tuple[dict[str, Any], dict[str, Any], dict[str, NDArray[Any]]]:
    """(header, values, arrays) of a state file; ValueError (or another of the errors a damaged
    file raises, see ``_UNREADABLE``) when it is not one of this format and version."""
    with np.load(path, allow_pickle=False) as z:
        arrays = {k: z[k] for k in z.files}
    meta = json.loads(str(arrays.pop('meta')[()]))
    header, values = meta['header'], meta['values']
    if header.get('format') != FORMAT:
        raise ValueError('not a progress state file')
    if header.get('version') != VERSION:
        raise ValueError(f'format version {header.get("version")}, this is version {VERSION}')
    return header, values, arrays


def _age(seconds: float) -> str:
    if seconds < 120:
        return f'{seconds:.0f} s'
    return f'{seconds / 60:.0f} min' if seconds < 7200 else f'{seconds / 3600:.1f} h'


class StateFile:
    """One progress's state file: carried on from once, when the plan and datum are first known,
    and written on request (a node: every ``state_period`` s and on shutdown; a replay: at its end).
    ``say`` gets the one line about what was found, ``warn`` the ones about what is wrong."""

    def __init__(self, path: Path, say: Callable[[str], None], warn: Callable[[str], None]) -> None:
        self.path = path
        self.say, self.warn = say, warn
        self.tried = False  # resume has looked at the file (it does so once)
        self.resumed = False

    def resume(self, progress: Progress) -> bool:
        """Once the progress has its plan and datum (the first call then): carry on from the file
        when it holds this plan and survey; True if it did."""
        if self.tried or not progress.plan or progress.frames is None:
            return False
        self.tried = True
        for tmp in self.path.parent.glob(f'.{self.path.name}.*.tmp'):  # of a write a crash cut short
            with contextlib.suppress(OSError):
                tmp.unlink()
        if not self.path.exists():
            self.say(f'no state in {self.path} yet: starting fresh')
            return False
        try:
            header, values, arrays = read(self.path)
            mine = identity(progress)
            theirs = header['identity']
            if theirs != mine:
                what = 'another plan' if theirs.get('plan') != mine['plan'] else 'other survey parameters'
                self._aside('other', f'holds the progress of {what}')
                return False
            progress.restore(values, arrays)
        except _UNREADABLE as exc:
            self._aside('unreadable', f'is unreadable ({type(exc).__name__}: {exc})', warn=True)
            return False
        s = progress.summary()
        age = _age(max(0.0, time.time() - float(header.get('saved_unix', time.time()))))
        self.say(
            f'resumed from {self.path} (saved {age} ago): {s.seen_cells} of {s.surveyed_cells} cells seen, '
            f'{s.visited} visited, {s.passed} passed, {s.skipped} skipped, {s.pending} waypoints left'
        )
        self.resumed = True
        return True

    def _aside(self, tag: str, why: str, warn: bool = False) -> None:
        """Move the file out of the way (kept, replacing an older one of the same tag) and say why."""
        aside = self.path.with_name(f'{self.path.stem}.{tag}{self.path.suffix}')
        try:
            os.replace(self.path, aside)
            kept = f'kept as {aside}'
        except OSError as exc:
            kept = f'could not move it aside ({exc.strerror or exc}): it will be overwritten'
        line = f'{self.path} {why}: starting fresh, {kept}'
        if warn:  # one call site per severity: rclpy refuses a site that changes it
            self.warn(line)
        else:
            self.say(line)

    def save(self, progress: Progress) -> bool:
        """Write the progress now (:func:`capture` then :func:`write`), but not before the file was
        looked at for a resume (it would be lost to a progress without its plan); True if written."""
        if not self.tried:
            return False
        write(self.path, capture(progress))
        return True
