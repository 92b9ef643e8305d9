"""The topics the boat's RViz view subscribes, as the launch test and the whole-boat graph test read them."""

from pathlib import Path

import pytest
import yaml

RVIZ = Path(__file__).resolve().parents[1] / 'rviz/jetyak.rviz'
RVIZ_TYPES = {  # RViz display class → the message type it subscribes
    'rviz_default_plugins/Map': 'nav_msgs/msg/OccupancyGrid',
    'rviz_default_plugins/Path': 'nav_msgs/msg/Path',
    'rviz_default_plugins/LaserScan': 'sensor_msgs/msg/LaserScan',
    'rviz_default_plugins/MarkerArray': 'visualization_msgs/msg/MarkerArray',
}


@pytest.fixture(scope='session')
def rviz_config() -> dict:
    return yaml.safe_load(RVIZ.read_text())


@pytest.fixture(scope='session')
def rviz_topics(rviz_config) -> dict[str, tuple[str, str, str]]:
    """Topic → (message type, durability, reliability) of every display that subscribes one."""
    shown = {}
    for display in rviz_config['Visualization Manager']['Displays']:
        if 'Topic' in display:
            topic = display['Topic']
            shown[topic['Value']] = (
                RVIZ_TYPES[display['Class']],
                topic['Durability Policy'],
                topic['Reliability Policy'],
            )
    return shown
