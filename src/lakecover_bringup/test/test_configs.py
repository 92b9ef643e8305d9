"""Every shipped parameters file is accepted by the node it is for (same tables as the nodes), and
config/jetyak.yaml has exactly one section per boat node plus the preflight's limits."""

from pathlib import Path

import pytest
import yaml

from lakecover_bringup.core.boat import NODES
from lakecover_bringup.core.tables import PREFLIGHT_SECTION, TABLES
from lakecover_common.params import load_ros_params, validate

ROOT = Path(__file__).resolve().parents[3]
JETYAK = ROOT / 'config/jetyak.yaml'
FILES = [
    (ROOT / 'src/lakecover_planner/config/plan.yaml', 'lakecover_planner'),
    (ROOT / 'src/wit_gps_driver/config/driver.yaml', 'wit_gps_driver'),
    (ROOT / 'src/dragonfly_radar_driver/config/driver.yaml', 'dragonfly_radar_driver'),
    (ROOT / 'src/obstacle_monitor/config/monitor.yaml', 'obstacle_monitor'),
    *((JETYAK, node) for node in TABLES),
]


@pytest.mark.parametrize('path, node', FILES, ids=[f'{p.name}:{n}' for p, n in FILES])
def test_parameters_file_is_valid(path, node):
    values = load_ros_params(path, node)
    assert values
    validate(TABLES[node], values)


def test_jetyak_yaml_has_a_section_for_every_boat_node_and_no_other():
    sections = set(yaml.safe_load(JETYAK.read_text()))
    assert sections == {n.name for n in NODES} | {PREFLIGHT_SECTION}
    assert set(TABLES) == sections


def test_the_bringup_share_carries_the_one_jetyak_yaml():
    link = ROOT / 'src/lakecover_bringup/config/jetyak.yaml'
    assert link.is_symlink() and link.resolve() == JETYAK.resolve()
