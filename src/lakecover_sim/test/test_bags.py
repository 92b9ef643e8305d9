"""The committed drive bag is the simulator's output, and its replay equals the stored outputs."""

from collections import Counter
from pathlib import Path

import pytest

from lakecover_common.bag import read_raw
from lakecover_sim.cli import main as sim_main
from lakecover_sim.replay import main as replay_main

BAGS = Path(__file__).resolve().parents[3] / 'bags'
DRIVE = BAGS / 'drive_sample'
EXPECTED = BAGS / 'drive_sample_expected'
LINES_DRIVE = BAGS / 'drive_sample_lines'
PARAMS = Path(__file__).resolve().parents[1] / 'lakecover_sim' / 'data' / 'drive.yaml'


def records(path):
    return [(m.topic, m.stamp, m.data) for m in read_raw(path)]


@pytest.mark.parametrize(('mode', 'bag'), [('stations', DRIVE), ('lines', LINES_DRIVE)])
def test_committed_drive_bag_is_regenerated_exactly(tmp_path, mode, bag):
    assert sim_main(['--out', str(tmp_path / 'drive'), '--mode', mode]) == 0
    got, want = records(tmp_path / 'drive'), records(bag)
    assert len(got) == len(want) > 10_000
    assert got == want


def test_whole_pipeline_replay_equals_the_stored_outputs(tmp_path):
    assert replay_main([str(DRIVE), '--out', str(tmp_path / 'out'), '--params', str(PARAMS)]) == 0
    got, want = records(tmp_path / 'out'), records(EXPECTED)
    assert len(got) == len(want) > 10_000
    assert got == want


def test_stored_outputs_show_the_drive():
    from lakecover_common.bag import read_bag

    count = Counter()
    stops, skipped, no_fix = [], 0, 0
    for m in read_bag(EXPECTED):
        count[m.topic] += 1
        if m.topic == '/obstacle_monitor/stop':
            stops.append(m.msg.data)
        if m.topic == '/gps/fix' and m.msg.status.status < 0:
            no_fix += 1
        if m.topic == '/diagnostics':
            values = {kv.key: kv.value for kv in m.msg.status[0].values}
            skipped = max(skipped, int(values.get('skipped_stations', 0)))
    seconds = count['/imu/data'] / 50.0
    assert count['/gps/fix'] == pytest.approx(10.0 * (seconds - 2.0), abs=3)  # 10 Hz but for a 2 s dropout
    assert no_fix == 40  # the 4 s outage with the last position repeated
    assert count['/radar/scan'] == pytest.approx(20.0 * seconds, abs=2)
    assert True in stops and skipped >= 1  # the buoy on the path: stop, and a station skipped


def test_replay_of_a_missing_bag_is_one_line_exit_2(tmp_path, capsys):
    assert replay_main([str(tmp_path / 'nope'), '--out', str(tmp_path / 'o')]) == 2
    assert capsys.readouterr().err.count('\n') == 1
