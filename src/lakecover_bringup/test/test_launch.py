"""The whole-boat launch: its arguments set real parameters, the launch file builds where
``launch`` is installed, and the RViz file shows the topics the nodes publish, with their types."""

import importlib.util
from pathlib import Path

import pytest
import yaml

from dragonfly_radar_driver.messages import SCAN_TOPIC
from lakecover_bringup.core.boat import DEVICE_ARGUMENTS, NODES, overrides
from lakecover_bringup.core.tables import PREFLIGHT_SECTION, TABLES
from lakecover_common.params import validate
from obstacle_monitor.messages import MARKERS_TOPIC, NAVIGABLE_TOPIC, PATH_TOPIC, SAFE_TOPIC

PKG = Path(__file__).resolve().parents[1]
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
    assert names == ['params_file', *(a.name for a in DEVICE_ARGUMENTS), 'rviz']
    context = LaunchContext()
    context.launch_configurations.update(dict.fromkeys(names, ''))
    context.launch_configurations.update(params_file=str(PKG / 'config/jetyak.yaml'), gps_port='/dev/ttyUSB3')
    (opaque,) = [e for e in description.entities if isinstance(e, OpaqueFunction)]
    nodes = opaque.execute(context)
    assert [(n.node_package, n.node_executable) for n in nodes] == [(n.package, n.executable) for n in NODES]


RVIZ_TYPES = {  # RViz display class → the message type it subscribes
    'rviz_default_plugins/Map': 'nav_msgs/msg/OccupancyGrid',
    'rviz_default_plugins/Path': 'nav_msgs/msg/Path',
    'rviz_default_plugins/LaserScan': 'sensor_msgs/msg/LaserScan',
    'rviz_default_plugins/MarkerArray': 'visualization_msgs/msg/MarkerArray',
}
# what the nodes publish (their node.py/messages.py) and with which durability/reliability
PUBLISHED = {
    NAVIGABLE_TOPIC: ('nav_msgs/msg/OccupancyGrid', 'Transient Local', 'Reliable'),
    PATH_TOPIC: ('nav_msgs/msg/Path', 'Transient Local', 'Reliable'),
    SAFE_TOPIC: ('nav_msgs/msg/Path', 'Transient Local', 'Reliable'),
    SCAN_TOPIC: ('sensor_msgs/msg/LaserScan', 'Volatile', 'Best Effort'),
    MARKERS_TOPIC: ('visualization_msgs/msg/MarkerArray', 'Volatile', 'Reliable'),
}


def test_rviz_file_shows_the_boat_topics_with_matching_types_and_qos():
    config = yaml.safe_load((PKG / 'rviz/jetyak.rviz').read_text())
    manager = config['Visualization Manager']
    assert manager['Global Options']['Fixed Frame'] == 'map'
    shown = {}
    for display in manager['Displays']:
        if 'Topic' in display:
            topic = display['Topic']
            shown[topic['Value']] = (
                RVIZ_TYPES[display['Class']],
                topic['Durability Policy'],
                topic['Reliability Policy'],
            )
    assert shown == PUBLISHED
