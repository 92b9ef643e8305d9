"""The whole-boat launch: its arguments set real parameters, the launch file builds where
``launch`` is installed, and the RViz file shows the topics the nodes publish, with their types
and QoS (checked against the live publishers in test_graph.py)."""

import importlib.util
from pathlib import Path

import numpy as np
import pytest

from dragonfly_radar_driver.messages import SCAN_TOPIC
from lakecover_bringup.core.boat import DEVICE_ARGUMENTS, FOLLOW_REMAINING, NODES, overrides, remappings
from lakecover_bringup.core.tables import PREFLIGHT_SECTION, TABLES
from lakecover_common.bag import read_bag
from lakecover_common.params import load_ros_params, validate
from lakecover_progress.bagfeed import apply
from lakecover_progress.core.progress import Progress
from lakecover_progress.core.state import StateFile
from lakecover_progress.messages import REMAINING_TOPIC, SEEN_TOPIC
from obstacle_monitor.messages import MARKERS_TOPIC, NAVIGABLE_TOPIC, PATH_TOPIC, SAFE_TOPIC

PKG = Path(__file__).resolve().parents[1]
ROOT = PKG.parents[1]
EXAMPLES = {'gps_port': '/dev/jetyak/gps', 'can_interface': 'slcan', 'can_channel': 'can1', 'bag_folder': '/data/b'}


def test_every_boat_node_has_a_parameter_table():
    assert {n.name for n in NODES} == set(TABLES) - {PREFLIGHT_SECTION}


@pytest.mark.parametrize('arg', DEVICE_ARGUMENTS, ids=[a.name for a in DEVICE_ARGUMENTS])
def test_device_arguments_set_real_parameters(arg):
    assert arg.parameter in {s.name for s in TABLES[arg.node]}
    assert validate(TABLES[arg.node], {arg.parameter: EXAMPLES[arg.name]})[arg.parameter] == EXAMPLES[arg.name]


def test_empty_device_arguments_keep_the_parameters_file():
    assert overrides({'gps_port': '/dev/ttyUSB3', 'can_channel': '', 'can_interface': 'slcan'}) == {
        'wit_gps_driver': {'port': '/dev/ttyUSB3'},
        'dragonfly_radar_driver': {'interface': 'slcan'},
    }
    assert overrides({}) == {}


def test_follow_remaining_points_only_the_monitor_at_the_progress_remainder():
    remap = [(PATH_TOPIC.lstrip('/'), REMAINING_TOPIC.lstrip('/'))]  # the topics the two nodes use
    assert remappings('obstacle_monitor', 'true') == remappings('obstacle_monitor', 'True') == remap
    assert remappings('obstacle_monitor', '1') == remap
    for node in NODES:
        assert remappings(node.name, 'false') == remappings(node.name, '0') == []
        if node.name != 'obstacle_monitor':
            assert remappings(node.name, 'true') == []
    assert FOLLOW_REMAINING.node in {n.name for n in NODES}
    with pytest.raises(ValueError, match="follow_remaining must be true or false, not 'yes'"):
        remappings('obstacle_monitor', 'yes')


def test_a_restarted_progress_node_carries_on_only_with_its_state_file(tmp_path):
    """What follow_remaining depends on. Over the committed drive, the progress after 100 s has
    stations done and a shorter remainder. A progress node started afresh at that moment gets the
    plan, datum and safe path (latched) and a second of fixes: without a state file its remainder,
    the first it publishes, is the whole plan again with nothing seen (a monitor following it would
    send the boat back to the first station); with the state file written at the cut, it carries
    on exactly as the progress that never stopped. The boat's jetyak.yaml keeps one."""
    data = ROOT / 'src/lakecover_sim/lakecover_sim/data'
    params = load_ros_params(data / 'drive.yaml', 'lakecover_progress') | {'boundary': str(data / 'drive_area.geojson')}
    messages = list(read_bag(ROOT / 'bags/drive_sample_expected'))
    fixes = [m.stamp for m in messages if m.topic == '/gps/fix']
    cut = fixes[0] + 100_000_000_000
    before, after, resumed = Progress(params), Progress(params), Progress(params)
    kept = StateFile(tmp_path / 'progress_state.npz', lambda _: None, lambda _: None)
    for m in messages:
        if m.stamp <= cut:
            apply(before, m)
            kept.resume(before)
    assert kept.save(before)
    latched = {m.topic: m for m in messages if m.stamp <= cut and m.topic != '/gps/fix'}  # what a restart gets
    second = [m for m in messages if m.topic == '/gps/fix' and cut < m.stamp <= cut + 10**9]
    kept = StateFile(tmp_path / 'progress_state.npz', lambda _: None, lambda _: None)
    for m in [*latched.values(), *second]:
        apply(after, m)
        apply(resumed, m)
        kept.resume(resumed)
    plan = [(q.x, q.y) for q in after.poses]
    assert before.totals['visited'] >= 3 and len(before.remaining()) < len(plan)
    assert [(q.x, q.y) for q in after.remaining()] == plan and not after.seen().any()
    for m in second:
        apply(before, m)
    assert kept.resumed and resumed.remaining() == before.remaining()
    assert np.array_equal(resumed.counts, before.counts)
    assert load_ros_params(ROOT / 'config/jetyak.yaml', 'lakecover_progress')['state_file']


def test_launch_file_builds_its_description():
    """Needs ROS 2's launch and launch_ros (not on PyPI): runs under colcon test on a ROS machine."""
    pytest.importorskip('launch_ros')
    from launch import LaunchContext
    from launch.actions import OpaqueFunction

    spec = importlib.util.spec_from_file_location('jetyak_launch', PKG / 'launch/jetyak.launch.py')
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    description = module.generate_launch_description()
    names = [a.name for a in description.get_launch_arguments()]
    assert names == ['params_file', *(a.name for a in DEVICE_ARGUMENTS), FOLLOW_REMAINING.name, 'rviz']
    context = LaunchContext()
    context.launch_configurations.update(dict.fromkeys(names, ''))
    context.launch_configurations.update(params_file=str(PKG / 'config/jetyak.yaml'), gps_port='/dev/ttyUSB3')
    context.launch_configurations[FOLLOW_REMAINING.name] = 'false'
    (opaque,) = [e for e in description.entities if isinstance(e, OpaqueFunction)]
    nodes = opaque.execute(context)
    assert [(n.node_package, n.node_executable) for n in nodes] == [(n.package, n.executable) for n in NODES]


# what the nodes publish (their node.py/messages.py) and with which durability/reliability
PUBLISHED = {
    NAVIGABLE_TOPIC: ('nav_msgs/msg/OccupancyGrid', 'Transient Local', 'Reliable'),
    PATH_TOPIC: ('nav_msgs/msg/Path', 'Transient Local', 'Reliable'),
    SAFE_TOPIC: ('nav_msgs/msg/Path', 'Transient Local', 'Reliable'),
    SCAN_TOPIC: ('sensor_msgs/msg/LaserScan', 'Volatile', 'Best Effort'),
    MARKERS_TOPIC: ('visualization_msgs/msg/MarkerArray', 'Volatile', 'Reliable'),
    SEEN_TOPIC: ('nav_msgs/msg/OccupancyGrid', 'Transient Local', 'Reliable'),
    REMAINING_TOPIC: ('nav_msgs/msg/Path', 'Transient Local', 'Reliable'),
}


def test_rviz_file_shows_the_boat_topics_with_matching_types_and_qos(rviz_config, rviz_topics):
    """The live publishers are checked against the same file in test_graph.py."""
    assert rviz_config['Visualization Manager']['Global Options']['Fixed Frame'] == 'map'
    assert rviz_topics == PUBLISHED
