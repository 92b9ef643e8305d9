"""An offline command's output folder, written whole or not at all.

Everything goes into a scratch folder beside ``DIR``, which then replaces ``DIR`` (an earlier
``DIR`` is renamed aside and removed), so ``DIR`` never holds a partial result or a stale file
of an earlier run, whatever Ctrl-C or an error does meanwhile. Because the old ``DIR`` goes,
only a folder that holds nothing but this command's own outputs is replaced (and a GIS's
``<output>.aux.xml`` beside one of them): one with any other file (notes, photos, a recorded
bag, the command's own input) is refused before the work, not emptied. ``DIR`` given as a
symbolic link is written where the link points, and keeps its permission bits.
"""

from __future__ import annotations

import os
import secrets
import shutil
from collections.abc import Collection, Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path

from lakecover_common.errors import LakecoverError
from lakecover_common.interrupts import sigint_deferred

SHOWN = 3  # foreign names an error lists
SIDECAR = '.aux.xml'  # what GDAL and QGIS write beside a raster they opened (statistics, styles)


def check_out_dir(
    out_dir: str | Path, marker: str, what: str, owned: Collection[str], inputs: Sequence[str | Path] = ()
) -> Path:
    """``out_dir``, resolved, if it is new, empty or an earlier output of this kind (it holds
    ``marker``, e.g. plan.json for ``what`` = 'a plan', and nothing but the ``owned`` names),
    has a writable parent, and holds none of the command's ``inputs`` (files it reads or will
    write itself, such as a state file); else LakecoverError. Meant to be called before the
    work, so a bad folder costs nothing."""
    given = Path(out_dir)
    out = Path(os.path.realpath(given))
    if out.exists() and not out.is_dir():
        raise LakecoverError(f'--out {given} is a file, not a folder')
    cwd = Path.cwd().resolve()
    if out == cwd or out in cwd.parents:  # the file system's root among them
        raise LakecoverError(f'--out {given} is or holds the current folder: give a folder beside it or below it')
    for path in inputs:
        real = Path(os.path.realpath(path))
        if real == out or out in real.parents:
            raise LakecoverError(f'--out {given} holds {path}, and {what} replaces the folder whole: keep it elsewhere')
    if out.is_dir():
        names = sorted(item.name for item in out.iterdir())
        foreign = [n for n in names if n not in owned and n.removesuffix(SIDECAR) not in owned]
        if names and (foreign or not (out / marker).is_file()):
            listed = ', '.join(foreign[:SHOWN]) + (', ...' if len(foreign) > SHOWN else '')
            also = f' ({listed})' if foreign else ''
            raise LakecoverError(f'--out {given} holds files that are not {what}{also}; give a new or empty folder')
    parent = out.parent
    while not parent.exists():
        parent = parent.parent
    if not parent.is_dir() or not os.access(parent, os.W_OK | os.X_OK):
        raise LakecoverError(f'--out {given}: cannot write in {parent}')
    return out


@contextmanager
def written_whole(
    out_dir: str | Path, marker: str, what: str, owned: Collection[str], inputs: Sequence[str | Path] = ()
) -> Iterator[Path]:
    """A scratch folder to write into; on a clean exit of the block it becomes ``out_dir``
    (checked as by check_out_dir). On an error or Ctrl-C the scratch is removed and
    ``out_dir`` is left as it was."""
    out = check_out_dir(out_dir, marker, what, owned, inputs)
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
        scratch = _scratch_beside(out)
    except OSError as exc:
        raise LakecoverError(f'--out {out_dir}: cannot make a folder in {out.parent}: {exc.strerror}') from None
    try:
        yield scratch
        stray = [item.name for item in scratch.iterdir() if item.name not in owned]
        if stray:  # a writer's mistake: the next run would refuse the folder
            raise LakecoverError(f'internal: {what} wrote files it does not own: {", ".join(stray)}')
        _swap_in(scratch, out)
    finally:
        shutil.rmtree(scratch, ignore_errors=True)


def _scratch_beside(out: Path) -> Path:
    """A new empty folder beside ``out`` (a short hidden name, so a long ``out`` name still fits),
    with ``out``'s permission bits if it exists, else the umask's (os.mkdir applies it)."""
    while True:
        scratch = out.with_name(f'.lakecover-new-{secrets.token_hex(4)}')
        try:
            os.mkdir(scratch, 0o777)
        except FileExistsError:
            continue
        if out.is_dir():
            shutil.copymode(out, scratch)
        return scratch


def _swap_in(scratch: Path, out: Path) -> None:
    """``scratch`` renamed to ``out``; an earlier ``out`` is renamed aside first, then removed.
    A Ctrl-C during the swap is too late to matter and is dropped (the result is complete), so
    ``out`` is always one whole result; before it, it cancels the write (nothing written)."""
    # a random name, not the pid: one left by a killed run (pid 1 on every run in a container) blocked the next
    old = out.with_name(f'.lakecover-old-{secrets.token_hex(4)}') if out.exists() else None
    with sigint_deferred() as caught:
        if caught:
            raise KeyboardInterrupt
        if old is not None:
            out.rename(old)
        scratch.rename(out)
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)
