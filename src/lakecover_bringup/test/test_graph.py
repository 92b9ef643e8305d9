"""The recorder and the live preflight on a real ROS 2 graph, each node its own process.

The recorder writes what is published into size-rotated bags that read_bag reads, each with the
latched path; a disk below its floor stops it with an ERROR while it stays up. The whole boat
(planner on a small pond, the GPS driver on a pty playing the module, the radar driver behind an
SLCAN adapter on a pty, the monitor, the progress node and the recorder, as jetyak.launch.py
starts them) is judged by ``preflight`` listening live, and again from the bag it recorded. With
``follow_remaining`` the monitor follows the progress node's remainder, replans included.
"""

import array
import json
import math
import subprocess
import threading

import numpy as np
import yaml
from diagnostic_msgs.msg import DiagnosticArray
from mcap.reader import make_reader
from nav_msgs.msg import Path
from pyproj import Transformer
from rclpy.qos import DurabilityPolicy, ReliabilityPolicy
from sensor_msgs.msg import NavSatFix, NavSatStatus
from std_msgs.msg import Header, UInt8MultiArray
from std_srvs.srv import Trigger

from dragonfly_radar_driver.core.protocol import cycle_frames
from dragonfly_radar_driver.simulate import SlcanAdapter
from lakecover_bringup.core.boat import NODES, remappings
from lakecover_bringup.core.recording import DIAGNOSTIC_NAME
from lakecover_common import ros
from lakecover_common.bag import read_bag
from lakecover_common.geodesy import Datum, EnuFrame
from lakecover_common.graph_testing import NodeProcess, Probe, install_space, node_environment
from lakecover_common.messages import path_poses
from lakecover_common.ros_env import use_ros_interfaces
from lakecover_common.testing import PtyDevice
from lakecover_planner.core.bathymetry import write_depth_geotiff
from lakecover_progress.cli import main as progress_report
from lakecover_progress.messages import (
    DATUM_TOPIC,
    FIX_TOPIC,
    PATH_TOPIC,
    PROGRESS_TOPIC,
    REMAINING_TOPIC,
    SAFE_TOPIC,
    SEEN_TOPIC,
)
from lakecover_progress.messages import DIAGNOSTIC_NAME as PROGRESS_DIAGNOSTIC
from wit_gps_driver.core import protocol as p

use_ros_interfaces()  # radar_msgs and can_msgs (built by scripts/build_ros_interfaces.sh), for every node started

ERROR = 2


def recorder_status(diags: list) -> tuple[int, str, dict[str, str]] | None:
    """(level, message, values) of the recorder's latest diagnostic status, if any came."""
    found = [s for a in diags for s in a.status if s.name == DIAGNOSTIC_NAME]
    if not found:
        return None
    s = found[-1]
    return s.level[0], s.message, {kv.key: kv.value for kv in s.values}


def test_recorder_writes_rotating_bags_that_read_back(tmp_path):
    folder = tmp_path / 'bags'
    params = {'folder': str(folder), 'max_bag_mb': 0.02, 'min_free_mb': 0.0}
    with Probe() as probe, NodeProcess('lakecover_bringup', 'recorder', params=params) as node:
        diags = probe.subscribe('/diagnostics', DiagnosticArray, ros.DEFAULT_QOS)
        raw = probe.publisher('gps/raw', UInt8MultiArray, ros.SENSOR_QOS)
        path = probe.publisher('lakecover/path', Path, ros.LATCHED_QOS)
        assert probe.spin_until(lambda: raw.get_subscription_count() > 0 and path.get_subscription_count() > 0)
        path.publish(Path(header=Header(frame_id='map')))
        probe.spin_for(0.5)
        for k in range(100):  # 100 × ~530 bytes into 20 kB bags: 3 bags
            raw.publish(UInt8MultiArray(data=array.array('B', [k] * 500)))
            probe.spin_for(0.02)

        def recorded() -> bool:
            st = recorder_status(diags)
            return st is not None and int(st[2]['messages']) >= 101

        assert probe.spin_until(recorded), node.output
        level, message, values = recorder_status(diags)
        assert values.get('not_recorded', '') == ''  # every recorded type is installed
        assert values['compression'] == 'zstd'  # the default
        assert level == 0, message
    bags = sorted(folder.iterdir())
    assert len(bags) == 3 and all((b / 'metadata.yaml').is_file() for b in bags)
    raws = [bytes(m.msg.data) for b in bags for m in read_bag(b, ['/gps/raw'])]
    assert raws == [bytes([k] * 500) for k in range(100)]  # every message, in order, across the bags
    for bag in bags:  # each bag carries the latched path, so it replays alone
        assert [m.msg.header.frame_id for m in read_bag(bag, ['/lakecover/path'])] == ['map']
        with (bag / f'{bag.name}.mcap').open('rb') as f:  # its chunks zstd-compressed, as the mcap library reads
            assert {c.compression for c in make_reader(f).get_summary().chunk_indexes} == {'zstd'}


def test_recorder_stops_at_the_disk_floor_and_stays_up(tmp_path):
    folder = tmp_path / 'bags'
    params = {'folder': str(folder), 'min_free_mb': 1.0e9}  # a petabyte: no disk here has that free
    with Probe() as probe, NodeProcess('lakecover_bringup', 'recorder', params=params) as node:
        diags = probe.subscribe('/diagnostics', DiagnosticArray, ros.DEFAULT_QOS)
        raw = probe.publisher('gps/raw', UInt8MultiArray, ros.SENSOR_QOS)
        assert probe.spin_until(lambda: raw.get_subscription_count() > 0)
        for _ in range(5):
            raw.publish(UInt8MultiArray(data=array.array('B', [1, 2, 3])))
            probe.spin_for(0.1)

        def stopped() -> bool:
            st = recorder_status(diags)
            return st is not None and st[0] == ERROR

        assert probe.spin_until(stopped), node.output
        _level, message, values = recorder_status(diags)
        assert message.startswith('recording stopped: ') and message.endswith('below the 1000000000 MB floor')
        assert values['messages'] == '0' and int(values['dropped']) >= 1
        assert node.running
        assert node.wait_for_output('recording stopped', timeout=5.0)  # logged as an error once
    assert list(folder.iterdir()) == []


# --- the whole boat, judged live -------------------------------------------------------------

UTM17N = 'EPSG:32617'
TOP_LEFT = (481_500.0, 3_767_800.0)  # m, UTM 17N (Lake Murray, SC)
# at the ramp: on the slipway 2.5 m west of the water, so farther than the progress node's
# dwell_tolerance (2 m) from every station (a boat left within it of one for a dwell would count
# that station visited and every one before it skipped: a WARN, so NO-GO); a mooring post 13 m east
BOAT_UTM = (481_500.5, 3_767_780.0)
POST = (20, 13)  # row, col of the one dry cell in the water


def pond(folder) -> str:
    """A 50 m × 40 m pond on a 1 m grid, 4 m deep, land along its west edge and a post in the water."""
    depth = np.full((40, 50), 4.0)
    depth[:, :3] = 0.0
    depth[POST] = 0.0
    path = folder / 'pond.tif'
    write_depth_geotiff(path, depth, UTM17N, TOP_LEFT, 1.0)
    return str(path)


class Boat(threading.Thread):
    """The module (a fix with 9 satellites at HDOP 0.9, the IMU angles) every 0.1 s on the GPS
    pty, and an empty radar cycle every 50 ms through the SLCAN adapter once it is opened."""

    def __init__(self, gps: PtyDevice, can: SlcanAdapter) -> None:
        super().__init__(daemon=True)
        lon, lat = Transformer.from_crs(UTM17N, 'EPSG:4326', always_xy=True).transform(*BOAT_UTM)
        records = (
            p.Angles(0.0, 0.0, 0.0, 0),
            p.LonLat(lon, lat),
            p.GpsMotion(110.0, 0.0, 0.0),
            p.Satellites(9, 1.5, 0.9, 1.2),
        )
        self.epoch = b''.join(p.encode_record(r) for r in records)
        self.cycle = cycle_frames([])
        self.gps, self.can, self.done = gps, can, threading.Event()

    def run(self) -> None:
        k = 0
        while not self.done.wait(0.05):
            k += 1
            if k % 2 == 0:
                self.gps.send(self.epoch)
            if any(c.startswith('O') for c in self.can.commands):
                for can_id, data in self.cycle:
                    self.can.send(can_id, data)


DURABILITY = {DurabilityPolicy.TRANSIENT_LOCAL: 'Transient Local', DurabilityPolicy.VOLATILE: 'Volatile'}
RELIABILITY = {ReliabilityPolicy.RELIABLE: 'Reliable', ReliabilityPolicy.BEST_EFFORT: 'Best Effort'}


def publishers(probe: Probe, topics) -> dict[str, list[tuple[str, str, str]]]:
    """Topic → (type, durability, reliability) of each of its publishers on the graph."""
    return {
        t: [
            (i.topic_type, DURABILITY[i.qos_profile.durability], RELIABILITY[i.qos_profile.reliability])
            for i in probe.node.get_publishers_info_by_topic(t)
        ]
        for t in topics
    }


def test_live_preflight_on_the_whole_boat(tmp_path, rviz_topics):
    gps, can = PtyDevice(tmp_path / 'gps'), SlcanAdapter(tmp_path / 'slcan')
    boat = Boat(gps, can)
    boat.start()
    planning = {'bathymetry': pond(tmp_path), 'half_angle_deg': 30.0, 'min_depth': 1.0}  # the progress node's too
    params = {
        'lakecover_planner': planning,
        'wit_gps_driver': {'port': gps.link},
        'dragonfly_radar_driver': {'interface': 'slcan', 'channel': can.link, 'bitrate': 500_000},
        'obstacle_monitor': {},
        'lakecover_progress': planning,
        'lakecover_recorder': {'folder': str(tmp_path / 'bags'), 'min_free_mb': 0.0},
    }
    assert list(params) == [n.name for n in NODES]  # every boat node, in the launch's order
    procs = [  # as the launch starts them, follow_remaining left at its default
        NodeProcess(n.package, n.executable, params=params[n.name], remap=dict(remappings(n.name, 'false')))
        for n in NODES
    ]
    try:
        for proc in procs:
            proc.start()
        assert procs[0].wait_for_output('published', timeout=90), procs[0].output
        with Probe() as probe:  # what RViz subscribes is published with the type and QoS it expects
            assert probe.spin_until(lambda: all(publishers(probe, rviz_topics).values()), timeout=30)
            live = publishers(probe, rviz_topics)
            assert live == {t: [shown] for t, shown in rviz_topics.items()}, live
        install = install_space()
        preflight = install / 'lakecover_bringup' / 'lib' / 'lakecover_bringup' / 'preflight'
        out = subprocess.run(
            [str(preflight), '--duration', '6'],
            env=node_environment(install),
            capture_output=True,
            text=True,
            timeout=120,
        )
    finally:
        for proc in reversed(procs):  # the recorder first: its bag ends with every node still up
            proc.stop()
        boat.done.set()
        boat.join()
        gps.unplug()
        can.unplug()
    for proc in procs:
        proc.check_clean_exit()
    lines = statuses(out.stdout)
    report = out.stdout + out.stderr
    assert lines.keys() == {'nodes', 'gps', 'radar', 'path', 'reachable', 'heading', 'disk'}, report
    for name in ('gps', 'radar', 'path', 'reachable', 'disk'):
        assert lines[name] == 'PASS', report
    assert lines['heading'] == 'SKIP', report  # the boat is not moving
    assert 'fix, 9 satellites, HDOP 0.9' in out.stdout
    assert lines['nodes'] == 'PASS', report
    assert out.stdout.splitlines()[-1] == 'GO' and out.returncode == 0
    # the drive was recorded: the preflight on the recorded bag comes to the same verdict
    (bag,) = sorted((tmp_path / 'bags').iterdir())
    again = subprocess.run(
        [str(preflight), '--bag', str(bag)], env=node_environment(install), capture_output=True, text=True, timeout=120
    )
    assert statuses(again.stdout) == lines, again.stdout + again.stderr
    assert again.returncode == out.returncode
    # ... and it replays with the progress node's outputs: its diagnostics, the seen grid, the
    # progress line and the remainder: at the ramp, all of the plan
    topics = (PATH_TOPIC, SEEN_TOPIC, PROGRESS_TOPIC, REMAINING_TOPIC)
    recorded = {t: [m.msg for m in read_bag(bag, [t])] for t in topics}
    assert all(recorded.values()), {t: len(v) for t, v in recorded.items()}
    diags = [s for m in read_bag(bag, ['/diagnostics']) for s in m.msg.status if s.name == PROGRESS_DIAGNOSTIC]
    assert diags and all(s.level == 0 for s in diags)
    plan, rest = ([(q.x, q.y) for q in path_poses(recorded[t][-1])] for t in (PATH_TOPIC, REMAINING_TOPIC))
    done = json.loads(recorded[PROGRESS_TOPIC][-1].data)
    assert (done['visited'], done['passed'], done['skipped'], done['seen_cells']) == (0, 0, 0, 0)  # at the ramp
    assert len(plan) > 1 and rest == plan  # so all of the plan is still to do
    seen = np.array(recorded[SEEN_TOPIC][-1].data)
    assert seen.size >= 50 * 40 and set(seen) == {-1, 0}  # nothing seen; land and the post: no lakebed
    # the offline report reads the boat's bag with the boat's section (node-only parameters too)
    section = {'lakecover_progress': {'ros__parameters': {**planning, 'publish_period': 1.0, 'replan_on_skip': True}}}
    (tmp_path / 'boat.yaml').write_text(yaml.safe_dump(section))
    args = [str(bag), '--out', str(tmp_path / 'report'), '--params-file', str(tmp_path / 'boat.yaml'), '--no-plot']
    assert progress_report(args) == 0
    report = json.loads((tmp_path / 'report' / 'progress.json').read_text())
    assert report['surveyed_cells'] == done['surveyed_cells'] > 0


def statuses(report: str) -> dict[str, str]:
    """Check name → PASS/FAIL/SKIP of a preflight report."""
    return {line.split()[1]: line.split()[0] for line in report.splitlines()[:-1]}


def test_follow_remaining_makes_the_monitor_drive_the_replanned_rest(tmp_path):
    """With follow_remaining:=true the monitor's safe path is the progress node's remainder: the
    plan at first, and after a Trigger the rest replanned from the boat (open water: no detour)."""
    planning = {'bathymetry': pond(tmp_path), 'half_angle_deg': 30.0, 'min_depth': 1.0}
    given = {'lakecover_planner': planning, 'obstacle_monitor': {}, 'lakecover_progress': planning}
    nodes = [n for n in NODES if n.name in given]
    procs = [
        NodeProcess(n.package, n.executable, params=given[n.name], remap=dict(remappings(n.name, 'true')))
        for n in nodes
    ]
    lon, lat = Transformer.from_crs(UTM17N, 'EPSG:4326', always_xy=True).transform(481_530.5, 3_767_770.5)
    try:
        for proc in procs:
            proc.start()
        with Probe() as probe:
            safe = probe.subscribe(SAFE_TOPIC, Path, ros.LATCHED_QOS)
            remaining = probe.subscribe(REMAINING_TOPIC, Path, ros.LATCHED_QOS)
            plan = probe.subscribe(PATH_TOPIC, Path, ros.LATCHED_QOS)
            datum = probe.subscribe(DATUM_TOPIC, NavSatFix, ros.LATCHED_QOS)

            def xy(msgs) -> list[tuple[float, float]]:
                return [(round(q.x, 3), round(q.y, 3)) for q in path_poses(msgs[-1])] if msgs else []

            assert probe.spin_until(lambda: datum and plan and xy(safe) == xy(plan) == xy(remaining), timeout=120), (
                procs[0].output + procs[2].output
            )
            fix = probe.publisher(FIX_TOPIC, NavSatFix, ros.SENSOR_QOS)
            assert probe.spin_until(lambda: fix.get_subscription_count() >= 2)  # the monitor and the progress node
            for _ in range(10):  # the boat out on the pond, 27 m east of the west shore
                stamp = probe.node.get_clock().now().to_msg()
                head, status = Header(stamp=stamp, frame_id='gps'), NavSatStatus(status=NavSatStatus.STATUS_FIX)
                fix.publish(NavSatFix(header=head, status=status, latitude=lat, longitude=lon))
                probe.spin_for(0.1)
            answer = probe.call(Trigger, '/lakecover_progress/replan', Trigger.Request(), timeout=90.0)
            assert answer.success, answer.message
            assert probe.spin_until(lambda: xy(remaining) != xy(plan) and xy(safe) == xy(remaining), timeout=30)
            start = path_poses(safe[-1])[0]
            d = datum[-1]
    finally:
        for proc in reversed(procs):
            proc.stop()
    for proc in procs:
        proc.check_clean_exit()
    east, north, _ = EnuFrame(Datum(d.latitude, d.longitude, d.altitude)).to_enu(lon, lat)
    boat = (float(east), float(north))  # the map frame is ENU at the plan's datum
    assert math.dist((start.x, start.y), boat) < 0.1  # the rest is planned from where the boat is
