"""memory.trim: the heap's freed memory handed back to the operating system (glibc)."""

import subprocess
import sys
from pathlib import Path

import pytest

from lakecover_common import memory

# In a fresh process: a 16 MB array freed raises glibc's mmap threshold to 16 MB, so six 8 MB
# arrays made next come from the heap, and a small one after them; once the six are freed their
# 48 MB lie below it in the heap and stay with the process, counted in its resident memory.
SCRIPT = """
import numpy as np
from lakecover_common.memory import trim

def rss_mb():
    with open('/proc/self/status') as f:
        return next(int(line.split()[1]) for line in f if line.startswith('VmRSS')) / 1024

big = np.ones(2 << 20)
del big
parts = [np.ones(1 << 20) for _ in range(6)]
keep = np.ones(1 << 14)
before = rss_mb()
del parts
kept = rss_mb()
trim()
print(before, kept, rss_mb(), keep.size)
"""


@pytest.mark.skipif(
    memory._malloc_trim() is None or not Path('/proc/self/status').exists(),
    reason='trim is a no-op without glibc, and resident memory is read from Linux /proc',
)
def test_trim_hands_back_the_freed_heap() -> None:
    out = subprocess.run([sys.executable, '-c', SCRIPT], check=True, capture_output=True, text=True).stdout
    before, kept, after, _ = (float(v) for v in out.split())
    assert kept > before - 8.0  # glibc kept the freed 48 MB
    assert after < kept - 40.0  # trim gave them back
