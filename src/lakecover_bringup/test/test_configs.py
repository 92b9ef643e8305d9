"""Every shipped parameters file is accepted by the node it is for (same tables as the nodes),
config/jetyak.yaml has exactly one section per boat node plus the preflight's limits, and the
progress node's planner options there are the planner's own."""

import math
from pathlib import Path

import pytest
import yaml

from lakecover_bringup.core.boat import NODES
from lakecover_bringup.core.tables import PREFLIGHT_SECTION, TABLES
from lakecover_common.params import load_ros_params, validate
from lakecover_planner.core.planner import PARAMS as PLANNER

ROOT = Path(__file__).resolve().parents[3]
JETYAK = ROOT / 'config/jetyak.yaml'
FILES = [
    (ROOT / 'src/lakecover_planner/config/plan.yaml', 'lakecover_planner'),
    (ROOT / 'src/wit_gps_driver/config/driver.yaml', 'wit_gps_driver'),
    (ROOT / 'src/dragonfly_radar_driver/config/driver.yaml', 'dragonfly_radar_driver'),
    (ROOT / 'src/obstacle_monitor/config/monitor.yaml', 'obstacle_monitor'),
    (ROOT / 'src/lakecover_progress/config/progress.yaml', 'lakecover_progress'),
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


def planner_options_apart(path: Path) -> dict[str, tuple]:
    """Planner parameters whose value (given or default) differs between the lakecover_planner
    and lakecover_progress sections of ``path``: name → (planner's, progress node's)."""
    planner = validate(PLANNER, load_ros_params(path, 'lakecover_planner'))
    progress = validate(TABLES['lakecover_progress'], load_ros_params(path, 'lakecover_progress'))

    def same(a, b) -> bool:
        return a == b or (isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b))

    return {k: (v, progress[k]) for k, v in planner.items() if not same(v, progress[k])}


def test_the_progress_node_sees_and_replans_with_the_planners_options():
    """It declares the planner's parameters; rcl's parser is not trusted with YAML anchors, so the
    section repeats them: every one must resolve to the planner section's value."""
    assert planner_options_apart(JETYAK) == {}


@pytest.mark.parametrize(
    'old, new, apart',
    [
        ('half_angle_deg: 15.0', 'half_angle_deg: 20.0', {'half_angle_deg': (15.0, 20.0)}),
        ('    nav_depth: 0.8\n', '', {'nav_depth': (0.8, 'nan')}),  # left to its default in one section
    ],
    ids=['a changed value', 'a missing one'],
)
def test_a_progress_section_apart_from_the_planner_is_caught(tmp_path, old, new, apart):
    text = JETYAK.read_text()
    at = text.index(old, text.index('\nlakecover_progress:'))  # in the progress section
    copy = tmp_path / 'jetyak.yaml'
    copy.write_text(text[:at] + new + text[at + len(old) :])
    assert {k: tuple(str(x) for x in v) for k, v in planner_options_apart(copy).items()} == {
        k: tuple(str(x) for x in v) for k, v in apart.items()
    }
