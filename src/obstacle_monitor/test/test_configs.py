"""Every shipped parameters file is accepted by the node it is for (same tables as the nodes)."""

from pathlib import Path

import pytest

from dragonfly_radar_driver.core.pipeline import PARAMS as RADAR
from lakecover_common.params import load_ros_params, validate
from lakecover_planner.core.planner import PARAMS as PLANNER
from obstacle_monitor.core.monitor import PARAMS as MONITOR
from wit_gps_driver.core.pipeline import PARAMS as GPS

ROOT = Path(__file__).resolve().parents[3]
TABLES = {
    'lakecover_planner': PLANNER,
    'wit_gps_driver': GPS,
    'dragonfly_radar_driver': RADAR,
    'obstacle_monitor': MONITOR,
}
FILES = [
    (ROOT / 'src/lakecover_planner/config/plan.yaml', 'lakecover_planner'),
    (ROOT / 'src/wit_gps_driver/config/driver.yaml', 'wit_gps_driver'),
    (ROOT / 'src/dragonfly_radar_driver/config/driver.yaml', 'dragonfly_radar_driver'),
    (ROOT / 'src/obstacle_monitor/config/monitor.yaml', 'obstacle_monitor'),
    *((ROOT / 'config/jetyak.yaml', node) for node in TABLES),
]


@pytest.mark.parametrize('path, node', FILES, ids=[f'{p.name}:{n}' for p, n in FILES])
def test_parameters_file_is_valid(path, node):
    values = load_ros_params(path, node)
    assert values
    validate(TABLES[node], values)
