"""Minimal count for full coverage: exponential then binary search (thesis §2.2)."""

from __future__ import annotations

from collections.abc import Callable


def minimal_count(covers: Callable[[int], bool], start: int = 1, limit: int = 1 << 20) -> int:
    """Smallest n >= ``start`` with ``covers(n)``, assuming coverage only improves with n.

    Doubles n until it covers, then bisects between the last failure and that success.
    Raises ValueError if nothing up to ``limit`` covers.
    """
    lo, hi = start - 1, max(start, 1)
    while not covers(hi):
        lo = hi
        hi *= 2
        if hi > limit:
            raise ValueError(f'no count up to {limit} covers')
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if covers(mid):
            hi = mid
        else:
            lo = mid
    return hi
