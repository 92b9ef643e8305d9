"""An offline command's output folder, written whole or not at all.

Everything goes into a scratch folder beside ``DIR``, which then replaces ``DIR`` (an earlier
``DIR`` is renamed aside and removed), so ``DIR`` never holds a partial result or a stale file
of an earlier run, whatever Ctrl-C or an error does meanwhile. A folder that holds files of
something else is refused, not mixed into.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from lakecover_common.errors import LakecoverError
from lakecover_common.interrupts import sigint_deferred


def check_out_dir(out_dir: str | Path, marker: str, what: str) -> Path:
    """``out_dir`` as a Path if it is new, empty or an earlier output of this kind (it holds
    ``marker``, e.g. plan.json for ``what`` = 'a plan'), with a writable parent; else
    LakecoverError. Meant to be called before the work, so a bad folder costs nothing."""
    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise LakecoverError(f'--out {out} is a file, not a folder')
    if out.is_dir() and any(out.iterdir()) and not (out / marker).is_file():
        raise LakecoverError(f'--out {out} holds files that are not {what}; give a new or empty folder')
    parent = out.resolve().parent
    while not parent.exists():
        parent = parent.parent
    if not parent.is_dir() or not os.access(parent, os.W_OK | os.X_OK):
        raise LakecoverError(f'--out {out}: cannot write in {parent}')
    return out


@contextmanager
def written_whole(out_dir: str | Path, marker: str, what: str) -> Iterator[Path]:
    """A scratch folder to write into; on a clean exit of the block it becomes ``out_dir``
    (checked as by check_out_dir). On an error or Ctrl-C the scratch is removed and
    ``out_dir`` is left as it was."""
    out = check_out_dir(out_dir, marker, what)
    out.parent.mkdir(parents=True, exist_ok=True)
    scratch = Path(tempfile.mkdtemp(prefix=f'.{out.name}.new-', dir=out.parent))
    try:
        yield scratch
        _swap_in(scratch, out)
    finally:
        shutil.rmtree(scratch, ignore_errors=True)


def _swap_in(scratch: Path, out: Path) -> None:
    """``scratch`` renamed to ``out``; an earlier ``out`` is renamed aside first, then removed.
    A Ctrl-C during the swap is too late to matter and is dropped (the result is complete), so
    ``out`` is always one whole result; before it, it cancels the write (nothing written)."""
    old = out.with_name(f'.{out.name}.old-{os.getpid()}') if out.exists() else None
    with sigint_deferred() as caught:
        if caught:
            raise KeyboardInterrupt
        if old is not None:
            out.rename(old)
        scratch.rename(out)
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)
