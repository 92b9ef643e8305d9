"""Hand-computed frames, cycle assembly and the azimuth-ordered scan."""

import math

import pytest

from dragonfly_radar_driver.core.protocol import CycleAssembler, Target, cycle_frames, decode_slot, encode_slot
from dragonfly_radar_driver.core.scan import ScanConfig, build_scan

# range 12.34 m → w0 = 1234 = 0x04D2; velocity −1.50 m/s → s14(−150) = 0x3F6A;
# acceleration −0.50 m/s² → s10(−10) = 0x3F6; azimuth −12.3° → s11(−123) = 0x785;
# power −20 dB → (−20 + 40)/0.1 = 200; d1 = 0x3F6 | 0x785 << 10 | 200 << 21 = 0x191E17F6.
FRAME = bytes.fromhex('d2 04 6a 3f f6 17 1e 19')
MS = 1_000_000


def test_hand_computed_slot():
    t = decode_slot(5, FRAME)
    assert t.slot == 5
    assert (t.range, t.velocity, t.acceleration, t.azimuth_deg, t.power_db) == pytest.approx(
        (12.34, -1.5, -0.5, -12.3, -20.0)
    )
    assert encode_slot(t) == FRAME


def test_positive_fields_and_empty_slot():
    t = Target(0, 327.67, 81.91, 25.55, 102.3, 11.1)
    back = decode_slot(0, encode_slot(t))
    assert (back.range, back.velocity, back.acceleration, back.azimuth_deg, back.power_db) == pytest.approx(
        (327.67, 81.91, 25.55, 102.3, 11.1)
    )
    assert decode_slot(0, bytes(8)) is None  # range 0: empty
    assert decode_slot(0, bytes.fromhex('00 80 ff ff ff ff ff ff')) is None  # bit 15 is not range


def test_cycle_closes_on_slot_63_and_clears():
    asm = CycleAssembler()
    frames = cycle_frames([Target(0, 10.0, 0, 0, 0, 0), Target(7, 20.0, 0, 0, 5, 0)])
    out = [asm.feed(i, d, k * MS) for k, (i, d) in enumerate(frames)]
    assert out[:-1] == [None, None] and out[-1].stamp == 2 * MS
    assert [t.slot for t in out[-1].targets] == [0, 7]
    # the next cycle without slot 7: that target is gone
    frames = cycle_frames([Target(0, 11.0, 0, 0, 0, 0)])
    cycle = [asm.feed(i, d, 50 * MS + k) for k, (i, d) in enumerate(frames)][-1]
    assert [t.range for t in cycle.targets] == [pytest.approx(11.0)]


def test_foreign_ids_and_other_radar_ids():
    asm = CycleAssembler(radar_id=1)  # ids 0x540..0x57F
    assert asm.feed(0x500, FRAME, 0) is None and asm.feed(0x123, FRAME, 0) is None
    assert asm.feed(0x580, FRAME, 0) is None and asm.foreign == 3
    asm.feed(0x540 + 3, FRAME, 1)
    cycle = asm.feed(0x57F, bytes(8), 2)
    assert [t.slot for t in cycle.targets] == [3]


def test_cycle_that_never_closes_is_dropped():
    asm = CycleAssembler()
    asm.feed(0x500, FRAME, 0)  # its slot 63 is lost
    asm.feed(0x500, FRAME, 50 * MS)  # slot 0 again: a new cycle began
    assert asm.incomplete == 1
    asm.feed(0x501, FRAME, 400 * MS)  # 350 ms after the open cycle began: stale
    assert asm.incomplete == 2
    cycle = asm.feed(0x53F, bytes(8), 401 * MS)
    assert [t.slot for t in cycle.targets] == [1]
    assert not asm.overdue(500 * MS) and asm.overdue(552 * MS)  # 150 ms without a closed cycle


def test_scan_bins_by_azimuth_nearest_wins_and_threshold():
    cfg = ScanConfig()
    assert cfg.readings == 121
    targets = [
        Target(0, 15.0, 0, 0, -10.0, -5.0),  # → reading 50
        Target(1, 9.0, 0, 0, -10.4, -10.0),  # nearest to −10° too, and closer: wins reading 50
        Target(2, 7.0, 0, 0, 30.0, -45.0),  # below −40 dB: dropped
        Target(3, 20.0, 0, 0, 60.0, 0.0),  # angle_max is a reading (index 120)
        Target(4, 20.0, 0, 0, 70.0, 0.0),  # outside the field of view
        Target(5, 150.0, 0, 0, 0.0, 0.0),  # beyond range_max
    ]
    scan = build_scan(targets, cfg)
    assert len(scan.ranges) == 121
    assert scan.ranges[50] == 9.0 and scan.intensities[50] == -10.0
    assert scan.ranges[120] == 20.0
    assert math.isinf(scan.ranges[90]) and math.isinf(scan.ranges[60])
    assert sum(math.isfinite(r) for r in scan.ranges) == 2


def test_azimuth_sign_and_offset():
    t = Target(0, 5.0, 0, 0, 20.0, 0)
    assert ScanConfig().angle(t) == pytest.approx(math.radians(20.0))  # vendor CCW positive (REP 103)
    flipped = ScanConfig(azimuth_sign=-1.0, azimuth_offset=math.radians(5.0))
    assert flipped.angle(t) == pytest.approx(math.radians(-15.0))
    assert build_scan([t], flipped).ranges[45] == 5.0  # −15° is reading 45


def test_azimuth_sign_is_plus_or_minus_one():
    from dragonfly_radar_driver.core.pipeline import config_from
    from lakecover_common.errors import LakecoverError

    assert config_from({'azimuth_sign': -1.0})[1]['azimuth_sign'] == -1.0
    with pytest.raises(LakecoverError, match=r'azimuth_sign must be one of 1\.0, -1\.0, got 0\.5'):
        config_from({'azimuth_sign': 0.5})
