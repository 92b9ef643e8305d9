"""Freed memory handed back to the operating system before a step that sets the peak.

glibc's malloc keeps what numpy frees in its heap for the process to reuse: once large arrays
have come and gone its thresholds adapt, and up to 64 MB at the heap's top (and any free pages
within it) stay with the process, counted in its resident memory though nothing uses them. On
the 1 M-cell plan that was 24–75 MB, varying from run to run, when the route's two n² distance
matrices (ours and the solver's copy) were made on top. :func:`trim` hands it back first
(malloc_trim, as Dask's workers do), so such a peak is what is in use plus that step. Without
glibc it does nothing.
"""

from __future__ import annotations

import ctypes
import functools
from collections.abc import Callable


@functools.cache
def _malloc_trim() -> Callable[[int], int] | None:
    """glibc's malloc_trim, or None where the C library has none."""
    try:
        fn = ctypes.CDLL(None).malloc_trim
    except (AttributeError, OSError, TypeError):
        return None
    fn.argtypes, fn.restype = [ctypes.c_size_t], ctypes.c_int
    return fn


def trim() -> None:
    """Hand the heap's free memory back to the operating system (a no-op without glibc)."""
    fn = _malloc_trim()
    if fn is not None:
        fn(0)
