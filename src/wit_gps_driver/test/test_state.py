"""Readings from packets: fix status, covariance, altitude, velocity, ENU orientation."""

import math

import pytest

from wit_gps_driver.core import protocol as p
from wit_gps_driver.core.state import (
    FIX,
    NO_FIX,
    FixReading,
    GpsImuState,
    ImuReading,
    Settings,
    VelocityReading,
    euler_from_quaternion,
    quaternion_from_euler,
)

S = 1_000_000_000


def epoch(st, stamp, lonlat=(-81.2, 34.05), sats=(9, 1.8, 0.9, 1.5), height=110.0):
    """Feed one epoch in the module's order (position, motion, satellites); the fixes it completed."""
    out = st.update(p.LonLat(*lonlat), stamp)
    out += st.update(p.GpsMotion(height, 0.0, 0.0), stamp + 1000)
    if sats is not None:
        out += st.update(p.Satellites(*sats), stamp + 2000)
    return [r for r in out if isinstance(r, FixReading)]


def test_fix_status_covariance_and_altitude():
    st = GpsImuState(Settings(uere_m=4.0, geoid_separation_m=-31.0))
    assert st.update(p.LonLat(-81.2, 34.05), 0) == []  # held until its epoch is complete
    (first,) = st.flush()
    assert first.status == FIX and math.isnan(first.altitude) and first.covariance_type == 0  # nothing known yet
    (fix,) = epoch(st, 1 * S)
    assert fix.stamp == 1 * S  # stamped when the position arrived
    assert fix.status == FIX and fix.altitude == pytest.approx(79.0)  # this epoch's height
    assert fix.covariance[0] == pytest.approx((0.9 * 4.0) ** 2) and fix.covariance[8] == pytest.approx((1.5 * 4.0) ** 2)
    assert fix.covariance_type == 1
    assert epoch(st, 2 * S, sats=(2, 9.0, 9.0, 9.0))[0].status == NO_FIX  # too few satellites
    assert epoch(st, 3 * S, lonlat=(0.0, 0.0))[0].status == NO_FIX  # a zero position is never valid
    assert epoch(st, 10 * S, sats=None) == []  # waits for the 0x5A that ends its epochs
    (late,) = st.flush()  # the line went quiet: judged on the last satellites, which are stale
    assert late.status == NO_FIX and late.stamp == 10 * S and st.flush() == []


def test_each_fix_is_judged_on_its_own_epoch():
    st = GpsImuState()
    assert epoch(st, 0)[0].status == FIX
    # outage: the module repeats its last position, but the epoch's own 0x5A says 2 satellites
    assert epoch(st, 1 * S, sats=(2, 9.0, 9.0, 9.0))[0].status == NO_FIX
    assert epoch(st, 2 * S, sats=(2, 9.0, 9.0, 9.0))[0].status == NO_FIX
    # the first good epoch after the outage is a fix at once
    assert epoch(st, 3 * S)[0].status == FIX


def test_a_module_not_sending_satellites_is_not_waited_for():
    st = GpsImuState()
    imu = [p.Acceleration(0.0, 0.0, 9.8, 20.0), p.Angles(0.0, 0.0, 0.0, 0)]
    for rec in imu:
        st.update(rec, 0)
    assert epoch(st, 0, sats=None) == []  # the epoch's end is not known yet
    assert [type(r) for r in st.update(imu[0], S // 10)] == [FixReading]  # the next epoch began
    for rec in imu[1:]:
        st.update(rec, S // 10)
    (fix,) = epoch(st, S // 5, sats=None)  # the epoch ends with 0x58 now: let go without waiting
    assert fix.stamp == S // 5 and fix.status == FIX


def test_pipeline_lets_a_held_position_go_after_the_hold_time():
    from wit_gps_driver.core.pipeline import WitPipeline, config_from

    pipe = WitPipeline(config_from({})[0], baud=115200)
    assert pipe.hold_ns == round((0.01 + 330 / 115200) * 1e9)
    assert pipe.feed(p.encode_record(p.LonLat(-81.2, 34.05)), 5 * S) == []
    assert pipe.flush(5 * S + pipe.hold_ns - 1) == []
    (fix,) = pipe.flush(5 * S + pipe.hold_ns)
    assert fix.stamp == 5 * S and fix.longitude == pytest.approx(-81.2)


def test_velocity_east_north():
    st = GpsImuState()
    (v,) = st.update(p.GpsMotion(0.0, 90.0, 5.0), 0)
    assert isinstance(v, VelocityReading) and (v.east, v.north) == pytest.approx((5.0, 0.0))
    (v,) = st.update(p.GpsMotion(0.0, 180.0, 2.0), 0)
    assert (v.east, v.north) == pytest.approx((0.0, -2.0))


def yaw_of(r: ImuReading) -> float:
    x, y, z, w = r.orientation
    return euler_from_quaternion(w, x, y, z)[2]


@pytest.mark.parametrize(
    'settings, module_yaw, enu_yaw',
    [
        (Settings(), 0.0, 90.0),  # module 0 = north = ENU 90°
        (Settings(), math.radians(90.0), 180.0),  # CCW module yaw: facing west
        (Settings(declination_deg=10.0), 0.0, 80.0),  # magnetic north is 10° east of true north
        (Settings(yaw_sign=-1.0), math.radians(90.0), 0.0),  # a clockwise module: 90° = east
        (Settings(yaw_zero_deg=0.0), 0.5, math.degrees(0.5)),  # module already ENU
    ],
)
def test_enu_yaw(settings, module_yaw, enu_yaw):
    st = GpsImuState(settings)
    st.update(p.Acceleration(0.0, 0.0, 9.8, 20.0), 0)
    (imu,) = st.update(p.Angles(0.0, 0.0, module_yaw, 0), 0)
    wrapped = (math.degrees(yaw_of(imu)) - enu_yaw + 180.0) % 360.0 - 180.0
    assert wrapped == pytest.approx(0.0, abs=1e-9)
    assert imu.linear_acceleration == (0.0, 0.0, 9.8)
    assert imu.angular_velocity_covariance[0] == -1.0  # REP 145: no gyro packet yet


def test_quaternion_source_and_euler_round_trip():
    for r, pch, y in [(0.1, -0.2, 2.5), (-0.3, 0.4, -1.0)]:
        x, yy, z, w = quaternion_from_euler(r, pch, y)
        assert euler_from_quaternion(w, x, yy, z) == pytest.approx((r, pch, y))
    st = GpsImuState(Settings(orientation_source='quaternion', yaw_zero_deg=0.0))
    assert st.update(p.Angles(0.0, 0.0, 1.0, 0), 0) == []
    half = 0.3
    (imu,) = st.update(p.Quaternion(math.cos(half), 0.0, 0.0, math.sin(half)), 0)
    assert yaw_of(imu) == pytest.approx(2 * half)


def test_time_reference_and_mag():
    st = GpsImuState()
    (t,) = st.update(p.UtcTime(2026, 6, 1, 14, 30, 45, 500), 7)
    assert t.stamp == 7 and t.time_ref == 1_780_324_245_500_000_000
    assert st.update(p.UtcTime(2000, 0, 0, 0, 0, 0, 0), 7) == []
    (m,) = st.update(p.MagneticField(1e-5, 2e-5, 3e-5, 0.0), 7)
    assert m.field == (1e-5, 2e-5, 3e-5)
    assert not isinstance(m, FixReading)


def test_yaw_sign_is_plus_or_minus_one():
    from lakecover_common.errors import LakecoverError
    from wit_gps_driver.core.pipeline import config_from

    assert config_from({'yaw_sign': -1.0})[1]['yaw_sign'] == -1.0
    with pytest.raises(LakecoverError, match=r'yaw_sign must be one of 1\.0, -1\.0, got 0\.5'):
        config_from({'yaw_sign': 0.5})
