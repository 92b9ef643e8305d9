"""can_msgs and radar_msgs as scripts/build_ros_interfaces.sh builds them, on the real rclpy.

Checked: the classes' fields are the definitions' (lakecover_common.types), rclpy's CDR of hand-built
messages equals hand-computed bytes and rosbags' bytes, a fresh process finds them with sys.path
alone (no LD_LIBRARY_PATH), and a RadarScan and a Frame cross DDS between two other processes.
"""

from __future__ import annotations

import os
import random
import signal
import struct
import subprocess
import sys

import numpy as np
import pytest
import rclpy.serialization
from builtin_interfaces.msg import Time
from std_msgs.msg import Header

from lakecover_common.errors import LakecoverError
from lakecover_common.ros_env import (
    BUILD_SCRIPT,
    interfaces_prefix,
    interfaces_site_packages,
    ros_interfaces_env,
    use_ros_interfaces,
)
from lakecover_common.types import typestore

# No field needs alignment padding: Fast-CDR leaves padding bytes unwritten (whatever the buffer
# held), so only padding-free messages have deterministic bytes to compare with rosbags' zeros.
FRAME_CDR = bytes.fromhex(
    '00010000'  # encapsulation: CDR little-endian
    '01000000 02000000'  # header.stamp sec=1, nanosec=2
    '04000000 63616e00'  # header.frame_id 'can' (length with NUL)
    '23010000'  # id 0x123
    '00 01 00 08'  # is_rtr, is_extended, is_error, dlc
    '0102030405060708'  # data
)
RETURNS = ((12.5, 0.25, -0.125, 1.5, 40.0), (3.0, -0.5, 0.0, -2.0, 7.75))
SCAN_CDR = (
    bytes.fromhex('00010000 03000000 04000000 0c000000')  # encapsulation, stamp 3 s 4 ns, frame_id length 12
    + b'radar_front\x00'
    + struct.pack('<I', len(RETURNS))
    + b''.join(struct.pack('<5f', *values) for values in RETURNS)
)

PUBLISHER = """
import sys
from rclpy.node import Node
from rclpy.serialization import deserialize_message
from can_msgs.msg import Frame
from radar_msgs.msg import RadarScan
from lakecover_common import ros

class Talker(Node):
    def __init__(self):
        super().__init__('interfaces_talker')
        scan = deserialize_message(bytes.fromhex(sys.argv[1]), RadarScan)
        frame = deserialize_message(bytes.fromhex(sys.argv[2]), Frame)
        pubs = [(self.create_publisher(RadarScan, 'scan', 10), scan)]
        pubs.append((self.create_publisher(Frame, 'can_rx', 10), frame))
        self.create_timer(0.1, lambda: [pub.publish(msg) for pub, msg in pubs])
        print('talking', flush=True)

raise SystemExit(ros.spin(Talker, 'interfaces_talker'))
"""
SUBSCRIBER = """
import rclpy
from rclpy.serialization import serialize_message
from can_msgs.msg import Frame
from radar_msgs.msg import RadarScan
rclpy.init()
node = rclpy.create_node('interfaces_listener')
got = {}
node.create_subscription(RadarScan, 'scan', lambda msg: got.setdefault('scan', msg), 10)
node.create_subscription(Frame, 'can_rx', lambda msg: got.setdefault('frame', msg), 10)
while len(got) < 2:
    rclpy.spin_once(node, timeout_sec=0.5)
print(serialize_message(got['scan']).hex(), serialize_message(got['frame']).hex())
node.destroy_node()
rclpy.shutdown()
"""


@pytest.fixture(scope='module', autouse=True)
def interfaces() -> None:
    """Put the built packages on this process's path (fails, naming the build script, when missing)."""
    try:
        use_ros_interfaces()
    except LakecoverError as err:
        pytest.fail(str(err))


def rclpy_frame():
    from can_msgs.msg import Frame

    header = Header(stamp=Time(sec=1, nanosec=2), frame_id='can')
    return Frame(header=header, id=0x123, is_extended=True, dlc=8, data=[1, 2, 3, 4, 5, 6, 7, 8])


def rclpy_scan(frame_id: str = 'radar_front'):
    from radar_msgs.msg import RadarReturn, RadarScan

    returns = [
        RadarReturn(range=r, azimuth=az, elevation=el, doppler_velocity=v, amplitude=a) for r, az, el, v, a in RETURNS
    ]
    return RadarScan(header=Header(stamp=Time(sec=3, nanosec=4), frame_id=frame_id), returns=returns)


def rosbags_header(sec: int, nanosec: int, frame_id: str):
    types = typestore().types
    stamp = types['builtin_interfaces/msg/Time'](sec=sec, nanosec=nanosec)
    return types['std_msgs/msg/Header'](stamp=stamp, frame_id=frame_id)


def child_env() -> dict[str, str]:
    """This process's environment for a ROS child on an isolated localhost graph."""
    env = {**os.environ, **ros_interfaces_env(), 'ROS_PYTHON_CHECK_FIELDS': '1', 'PYTHONUNBUFFERED': '1'}
    env.setdefault('ROS_DOMAIN_ID', str(random.SystemRandom().randint(1, 100)))
    env.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    return env


def test_classes_have_the_definitions_fields():
    from can_msgs.msg import Frame
    from radar_msgs.msg import RadarReturn, RadarScan

    assert Frame.get_fields_and_field_types() == {
        'header': 'std_msgs/Header',
        'id': 'uint32',
        'is_rtr': 'boolean',
        'is_extended': 'boolean',
        'is_error': 'boolean',
        'dlc': 'uint8',
        'data': 'uint8[8]',
    }
    assert RadarScan.get_fields_and_field_types() == {
        'header': 'std_msgs/Header',
        'returns': 'sequence<radar_msgs/RadarReturn>',
    }
    assert RadarReturn.get_fields_and_field_types() == dict.fromkeys(
        ('range', 'azimuth', 'elevation', 'doppler_velocity', 'amplitude'), 'float'
    )


def test_frame_cdr_is_rosbags_cdr():
    store = typestore()
    frame = store.types['can_msgs/msg/Frame'](
        header=rosbags_header(1, 2, 'can'),
        id=0x123,
        is_rtr=False,
        is_extended=True,
        is_error=False,
        dlc=8,
        data=np.arange(1, 9, dtype=np.uint8),
    )
    assert bytes(store.serialize_cdr(frame, 'can_msgs/msg/Frame')) == FRAME_CDR
    assert rclpy.serialization.serialize_message(rclpy_frame()) == FRAME_CDR


def test_radar_scan_cdr_is_rosbags_cdr():
    store = typestore()
    radar_return = store.types['radar_msgs/msg/RadarReturn']
    scan = store.types['radar_msgs/msg/RadarScan'](
        header=rosbags_header(3, 4, 'radar_front'), returns=[radar_return(*values) for values in RETURNS]
    )
    assert bytes(store.serialize_cdr(scan, 'radar_msgs/msg/RadarScan')) == SCAN_CDR
    assert rclpy.serialization.serialize_message(rclpy_scan()) == SCAN_CDR


def test_padded_cdr_reads_back_in_rosbags():
    """A frame_id that needs padding before the sequence: the same message, whatever the padding holds."""
    data = rclpy.serialization.serialize_message(rclpy_scan('radar'))
    scan = typestore().deserialize_cdr(data, 'radar_msgs/msg/RadarScan')
    assert scan.header.frame_id == 'radar'
    assert (scan.header.stamp.sec, scan.header.stamp.nanosec) == (3, 4)
    got = [(r.range, r.azimuth, r.elevation, r.doppler_velocity, r.amplitude) for r in scan.returns]
    assert got == list(RETURNS)


def test_sys_path_alone_finds_them_in_a_fresh_process():
    """Set in-process before rclpy is imported, no LD_LIBRARY_PATH: RPATH and preloaded typesupports do the rest."""
    site = str(interfaces_site_packages())
    env = {key: value for key, value in child_env().items() if key not in ('LD_LIBRARY_PATH', 'AMENT_PREFIX_PATH')}
    env.pop('_ROS_WHEELS_BOOTSTRAP_COMPLETE', None)
    env['PYTHONPATH'] = os.pathsep.join(p for p in env.get('PYTHONPATH', '').split(os.pathsep) if p and p != site)
    code = (
        'import os\n'
        'from lakecover_common.ros_env import use_ros_interfaces\n'
        'use_ros_interfaces()\n'
        'import rclpy.serialization\n'
        'from can_msgs.msg import Frame\n'
        'from std_msgs.msg import Header\n'
        f'assert {str(interfaces_prefix() / "lib")!r} not in os.environ["LD_LIBRARY_PATH"].split(os.pathsep)\n'
        "frame = Frame(header=Header(frame_id='can'), id=7, dlc=1, data=[9, 0, 0, 0, 0, 0, 0, 0])\n"
        'print(rclpy.serialization.serialize_message(frame).hex())\n'
    )
    run = subprocess.run([sys.executable, '-c', code], env=env, capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stderr
    assert bytes.fromhex(run.stdout.strip()) == bytes.fromhex(
        '00010000 00000000 00000000 04000000 63616e00 07000000 00000001 0900000000000000'
    )


def test_scan_and_frame_cross_dds_between_two_processes():
    env = child_env()
    talker = subprocess.Popen(
        [sys.executable, '-c', PUBLISHER, SCAN_CDR.hex(), FRAME_CDR.hex()],
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        listener = subprocess.run(
            [sys.executable, '-c', SUBSCRIBER], env=env, capture_output=True, text=True, timeout=60
        )
    finally:
        talker.send_signal(signal.SIGINT)
        talker_out, talker_err = talker.communicate(timeout=30)
    assert listener.returncode == 0, listener.stderr
    assert listener.stdout.split() == [SCAN_CDR.hex(), FRAME_CDR.hex()]
    assert talker.returncode == 0, talker_err
    assert 'talking' in talker_out
    assert 'Traceback' not in talker_err + listener.stderr


def test_missing_build_names_the_script(monkeypatch, tmp_path):
    monkeypatch.setattr(sys, 'prefix', str(tmp_path))
    monkeypatch.setattr('lakecover_common.ros_env._provided_elsewhere', lambda: False)
    with pytest.raises(LakecoverError, match=BUILD_SCRIPT):
        ros_interfaces_env()
