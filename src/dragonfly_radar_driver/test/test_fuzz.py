"""Random frames never raise; decoding covers every field's range."""

from hypothesis import given, settings
from hypothesis import strategies as st

from dragonfly_radar_driver.core.protocol import CycleAssembler, decode_slot
from dragonfly_radar_driver.core.scan import ScanConfig, build_scan


@settings(max_examples=300, deadline=None)
@given(st.lists(st.tuples(st.integers(0, 0x7FF), st.binary(max_size=8), st.integers(0, 10**9)), max_size=300))
def test_random_frames_never_raise(frames):
    asm = CycleAssembler()
    for can_id, data, stamp in sorted(frames, key=lambda f: f[2]):
        cycle = asm.feed(can_id, data, stamp)
        if cycle is not None:
            scan = build_scan(cycle.targets, ScanConfig())
            assert len(scan.ranges) == 121
            for t in cycle.targets:
                assert 0 < t.range <= 327.67 and -102.4 <= t.azimuth_deg <= 102.3 and -91.2 <= t.power_db <= 11.1


@given(st.binary(min_size=8, max_size=8))
def test_any_slot_decodes_within_ranges(data):
    t = decode_slot(0, data)
    if t is not None:
        assert -81.92 <= t.velocity <= 81.91 and -25.6 <= t.acceleration <= 25.55
