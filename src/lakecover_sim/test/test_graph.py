"""``lakecover-replay`` against the live nodes: the committed drive bag played onto a real ROS 2 graph.

The WIT driver reads the recorded bytes from a pty (the module's serial line), the radar
driver takes the recorded can_msgs/Frame messages (``interface: topic``), the monitor takes
what they publish and the planner's latched topics, all as their own processes, fed by
lakecover_common.play. Every decoded message equals the offline replay's, field for field
but for the header stamps (live, a driver stamps what it reads with its clock). The monitor
reacts to wall-clock stamps, so its outputs are compared where timing cannot move them.
"""

from pathlib import Path

import numpy as np
from geometry_msgs.msg import TwistStamped
from nav_msgs.msg import Path as PathMsg
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rclpy.serialization import serialize_message
from sensor_msgs.msg import Imu, LaserScan, MagneticField, NavSatFix, TimeReference

from lakecover_common.bag import BagMessage, read_raw
from lakecover_common.graph_testing import NodeProcess, Probe
from lakecover_common.play import BagPlayer
from lakecover_common.ros_env import use_ros_interfaces
from lakecover_common.testing import PtyDevice
from lakecover_common.types import typestore
from lakecover_sim.core.scenario import DRIVE_PARAMS
from lakecover_sim.replay import PipelineReplay, node_params
from wit_gps_driver.messages import RAW_TOPIC

use_ros_interfaces()  # can_msgs and radar_msgs, here and in the node processes
from radar_msgs.msg import RadarScan  # noqa: E402

DRIVE = Path(__file__).resolve().parents[3] / 'bags' / 'drive_sample'
SECONDS = 20.0
DECODED = {
    '/gps/fix': NavSatFix,
    '/gps/vel': TwistStamped,
    '/imu/data': Imu,
    '/imu/mag': MagneticField,
    '/gps/time_reference': TimeReference,
    '/radar/scan': LaserScan,
    '/radar/targets': RadarScan,
}
EVERYTHING = QoSProfile(depth=10_000, reliability=ReliabilityPolicy.BEST_EFFORT)
LATCHED_ALL = QoSProfile(
    depth=1000, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL
)


def plain(msg, msgtype):
    """A message of either runtime as it goes on the wire (through CDR: float32 fields rounded),
    in nested plain values, header stamps left out."""
    store = typestore()
    data = store.serialize_cdr(msg, msgtype) if hasattr(msg, '__msgtype__') else serialize_message(msg)
    msg = store.deserialize_cdr(data, msgtype)

    def walk(v, name=''):
        if hasattr(v, '__dataclass_fields__'):
            return {
                k: walk(getattr(v, k), k) for k in v.__dataclass_fields__ if not (k == 'stamp' and name == 'header')
            }
        if isinstance(v, np.ndarray):
            return v.tolist()
        if isinstance(v, list):
            return [walk(x) for x in v]
        return v

    return walk(msg)


def offline_outputs(seconds):
    replay = PipelineReplay(node_params(DRIVE_PARAMS))
    msgs = list(read_raw(DRIVE))
    t0 = msgs[0].stamp
    out = {}
    store = typestore()
    for m in msgs:
        if m.stamp - t0 > seconds * 1e9:
            break
        for o in replay.feed(BagMessage(m.topic, m.msgtype, m.stamp, store.deserialize_cdr(m.data, m.msgtype))):
            out.setdefault(o.topic, []).append(o.msg)
    return out


def test_live_nodes_decode_the_drive_as_lakecover_replay_does(tmp_path):
    device = PtyDevice(tmp_path / 'wit')
    nodes = [
        NodeProcess('wit_gps_driver', 'driver', params_file=DRIVE_PARAMS, params={'port': device.link}),
        NodeProcess('dragonfly_radar_driver', 'driver', params_file=DRIVE_PARAMS),
        NodeProcess('obstacle_monitor', 'monitor', params_file=DRIVE_PARAMS),
    ]
    store = typestore()
    with Probe() as probe:
        got = {t: probe.subscribe(t, cls, EVERYTHING) for t, cls in DECODED.items()}
        safe = probe.subscribe('/lakecover/path_safe', PathMsg, LATCHED_ALL)
        try:
            for n in nodes:
                n.start()
            assert probe.spin_until(lambda: all(probe.node.count_publishers(t) for t in DECODED), 30.0), [
                n.output for n in nodes
            ]
            player = BagPlayer(probe.node, DRIVE, duration=SECONDS)

            def to_serial(m):
                if m.topic == RAW_TOPIC:
                    device.send(bytes(store.deserialize_cdr(m.data, m.msgtype).data))

            player.play(probe.spin_for, on_message=to_serial)
            probe.spin_for(2.0)
        finally:
            for n in nodes:
                n.stop()
            device.unplug()
        for n in nodes:
            n.check_clean_exit()
    want = offline_outputs(SECONDS)
    for topic, cls in DECODED.items():
        msgtype = cls.__module__.split('.')[0] + '/msg/' + cls.__name__
        live = [plain(m, msgtype) for m in got[topic]]
        offline = [plain(m, msgtype) for m in want[topic]]
        # sensor-data QoS is best effort: under load a message may be lost on the way, but every
        # one that arrives is the offline one, in the same order
        assert len(offline) > 0 and len(live) >= len(offline) - max(1, len(offline) // 100), (topic, len(live))
        rest = iter(offline)
        unmatched = [i for i, a in enumerate(live) if not any(a == b for b in rest)]
        assert not unmatched, (topic, unmatched[:5], live[unmatched[0]], offline[min(unmatched[0], len(offline) - 1)])
    # the monitor: the plan's own message first (nothing rerouted yet), then reroutes as the scans come
    assert plain(safe[0], 'nav_msgs/msg/Path') == plain(want['/lakecover/path_safe'][0], 'nav_msgs/msg/Path')
    assert len(safe) > 1 and len(want['/lakecover/path_safe']) > 1
