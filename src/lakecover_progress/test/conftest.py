"""Moments of the committed station drive that the state-file tests cut it at, found from the
drive itself (so they hold when the drive bags are regenerated)."""

import pytest

from lakecover_progress.bagfeed import apply
from lakecover_progress.core.progress import Progress

DWELL_FIXES = 5  # fixes into a dwell at which the cut falls


def _mid_dwell(params, messages) -> int:
    """The stamp (ns) of the fix at which the boat has been dwelling at a station for DWELL_FIXES
    fixes, the first time after it visited one (so something is seen by then): a cut there must
    carry the dwell on."""
    p = Progress(params)
    for m in messages:
        apply(p, m)
        if m.topic == '/gps/fix' and p.totals['visited'] and p._dwell is not None and p._dwell.n >= DWELL_FIXES:
            return m.stamp
    raise AssertionError('the drive never dwells at a station')


@pytest.fixture
def mid_dwell():
    """``mid_dwell(params, messages)``: see :func:`_mid_dwell`."""
    return _mid_dwell
