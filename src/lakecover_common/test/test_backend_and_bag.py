"""The conversion layer through rosbags types, and bag round trips."""

import math

import numpy as np
import pytest

from lakecover_common.backend import RosbagsBackend
from lakecover_common.bag import BagWriter, read_bag
from lakecover_common.errors import LakecoverError
from lakecover_common.messages import (
    DIAG_WARN,
    Pose2D,
    diagnostic_array_msg,
    navsatfix_msg,
    path_msg,
    path_poses,
    quaternion_yaw,
    stamp_ns,
    yaw_quaternion,
)
from lakecover_common.types import typestore


@pytest.fixture
def backend():
    return RosbagsBackend(typestore())


def test_strict_backend_rejects_what_rclpy_rejects(backend):
    with pytest.raises(TypeError, match='float64'):
        backend.new('geometry_msgs/msg/Point', x=np.float64(1.0))
    with pytest.raises(TypeError, match='float64'):
        backend.new('geometry_msgs/msg/Point', x=1)  # an int in a float field
    with pytest.raises(TypeError, match='uint32'):
        backend.new('builtin_interfaces/msg/Time', sec=0, nanosec=np.int64(3))
    with pytest.raises(TypeError, match=r'backend\.array'):
        backend.new('sensor_msgs/msg/NavSatFix', position_covariance=[0.0] * 9)
    with pytest.raises(TypeError, match='no field'):
        backend.new('geometry_msgs/msg/Point', w=1.0)


def test_defaults_fill_unset_fields(backend):
    fix = backend.new('sensor_msgs/msg/NavSatFix')
    assert fix.latitude == 0.0 and fix.header.frame_id == '' and fix.position_covariance.shape == (9,)


def test_yaw_quaternion_round_trip(backend):
    for yaw in (-3.0, -1.0, 0.0, 0.5, 3.1):
        q = yaw_quaternion(backend, yaw)
        assert math.isclose(math.hypot(q.z, q.w), 1.0)
        assert math.isclose(quaternion_yaw(q), yaw, abs_tol=1e-12)


def test_path_and_fix_through_a_bag(tmp_path, backend):
    poses = [Pose2D(0.0, 0.0, 0.0), Pose2D(3.0, 4.0, math.atan2(4, 3))]
    stamp = 1_700_000_000_123_456_789
    bag = tmp_path / 'bag'
    fix = navsatfix_msg(
        backend,
        stamp,
        'gps',
        latitude=34.05,
        longitude=-81.2,
        altitude=110.0,
        covariance=(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 4.0),
        covariance_type=2,
    )
    diag = diagnostic_array_msg(backend, stamp, [('x', 'hw', DIAG_WARN, 'msg', {'k': 1})])
    with BagWriter(bag) as w:
        w.write('/path', path_msg(backend, stamp, 'map', poses), stamp, qos='latched')
        w.write('/fix', fix, stamp + 1, qos='sensor')
        w.write('/diagnostics', diag, stamp + 2)
    assert (bag / 'metadata.yaml').exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ['bag']
    assert (bag / 'bag_0.mcap').exists() or any(f.suffix == '.mcap' and 'partial' not in f.name for f in bag.iterdir())
    got = list(read_bag(bag))
    assert [m.topic for m in got] == ['/path', '/fix', '/diagnostics']
    back = path_poses(got[0].msg)
    assert [(p.x, p.y) for p in back] == [(0.0, 0.0), (3.0, 4.0)]
    assert math.isclose(back[1].yaw, math.atan2(4, 3))
    assert stamp_ns(got[0].msg.header.stamp) == stamp
    assert got[1].msg.longitude == -81.2 and got[1].msg.position_covariance[8] == 4.0
    assert got[2].msg.status[0].level == DIAG_WARN and got[2].msg.status[0].values[0].value == '1'
    meta = (bag / 'metadata.yaml').read_text()
    assert 'storage_identifier: mcap' in meta
    assert 'durability: 1' in meta  # transient-local offered for the path


def test_failed_write_leaves_no_bag(tmp_path, backend):
    bag = tmp_path / 'bag'
    with pytest.raises(RuntimeError), BagWriter(bag) as w:
        w.write('/p', path_msg(backend, 0, 'map', []), 0)
        raise RuntimeError('boom')
    assert list(tmp_path.iterdir()) == []


def test_existing_bag_is_not_overwritten(tmp_path):
    (tmp_path / 'bag').mkdir()
    with pytest.raises(LakecoverError, match='already exists'):
        BagWriter(tmp_path / 'bag')


def test_extra_types_registered(backend):
    scan = backend.new('radar_msgs/msg/RadarScan', returns=[backend.new('radar_msgs/msg/RadarReturn', range=1.5)])
    raw = typestore().serialize_cdr(scan, 'radar_msgs/msg/RadarScan')
    assert typestore().deserialize_cdr(raw, 'radar_msgs/msg/RadarScan').returns[0].range == 1.5


def test_not_a_bag(tmp_path):
    with pytest.raises(LakecoverError, match='not a rosbag2 bag'):
        list(read_bag(tmp_path))
