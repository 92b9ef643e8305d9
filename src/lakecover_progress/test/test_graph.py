"""The installed progress node as its own process on a real ROS 2 graph, fed the committed drive.

Its latched outputs reach a subscriber that comes late and agree with the offline progress
over the same fixes; the Trigger service replans the unseen rest from the boat's position,
and the remainder with what was seen covers every surveyed cell; SIGINT ends it cleanly. A
node stopped mid-drive and started again with its state file carries on where it stopped;
with another plan it starts fresh and says so.
"""

import functools
import json
import math
from pathlib import Path

import numpy as np
import pytest
from nav_msgs.msg import OccupancyGrid
from nav_msgs.msg import Path as PathMsg
from rclpy.qos import ReliabilityPolicy
from std_msgs.msg import String
from std_srvs.srv import Trigger

from lakecover_common import ros
from lakecover_common.backend import RclpyBackend
from lakecover_common.bag import read_bag
from lakecover_common.graph_testing import NodeProcess, Probe
from lakecover_common.messages import fix_fields, path_msg, path_poses
from lakecover_common.params import load_ros_params
from lakecover_common.play import BagPlayer
from lakecover_planner.core.coverage import seen_counts
from lakecover_progress.bagfeed import apply
from lakecover_progress.core.mapgrid import MapGrid
from lakecover_progress.core.progress import Progress
from lakecover_progress.core.state import StateFile, read

ROOT = Path(__file__).resolve().parents[3]
DECODED = ROOT / 'bags' / 'drive_sample_expected'  # the drive's replay: fixes, path, datum
DATA = ROOT / 'src' / 'lakecover_sim' / 'lakecover_sim' / 'data'
PARAMS = {**load_ros_params(DATA / 'drive.yaml', 'lakecover_progress'), 'boundary': str(DATA / 'drive_area.geojson')}
TOPICS = ('/lakecover/path', '/lakecover/datum', '/gps/fix')
# the node meets the player's fixes reliably (the standard QoS override), so a loaded machine
# loses none and its counts can be held to the offline progress's exactly
RELIABLE_FIXES = {'qos_overrides./gps/fix.subscription.reliability': 'reliable'}
SECONDS = 60.0  # of the drive played, at RATE × its speed
RATE = 4.0
CATCH_UP = 15.0  # s the node is given after the last fix to count it


@functools.cache
def valid_fixes():
    """(ns into the drive, header stamp ns) of each valid fix of the drive, read once."""
    fixes = list(read_bag(DECODED, TOPICS[2:]))
    return [(m.stamp - fixes[0].stamp, fix_fields(m.msg)[0]) for m in fixes if fix_fields(m.msg)[3]]


def boat_time(until):
    """The boat time (s) a progress reports once it has every valid fix of the drive's first
    ``until`` s: from the first valid fix's stamp to the last one's."""
    stamps = [stamp for into, stamp in valid_fixes() if into <= until * 1e9]
    return (stamps[-1] - stamps[0]) / 1e9


def play_drive(probe, node, start=0.0, seconds=SECONDS):
    """The plan and datum first (latched), once the node has them the fixes from ``start`` s
    into the drive for ``seconds`` s, RATE × their speed; returns once the node's progress
    counts the last of them (a loaded machine may hold the node back by seconds), or after
    CATCH_UP s without (the callers' checks against the offline progress then fail)."""
    progress = probe.subscribe('lakecover/progress', String, ros.LATCHED_QOS)
    BagPlayer(probe.node, DECODED, TOPICS[:2]).play(probe.spin_for)
    assert probe.spin_until(lambda: progress), node.output  # it publishes once it has both
    BagPlayer(probe.node, DECODED, TOPICS[2:], start=start, duration=seconds, rate=RATE).play(probe.spin_for)
    want = boat_time(start + seconds)
    probe.spin_until(lambda: json.loads(progress[-1].data)['boat_time_s'] >= want - 1e-6, timeout=CATCH_UP)
    probe.spin_for(1.0)  # a few publish periods more, for the other latched outputs
    return progress


def offline_progress(params):
    """The core's progress over the messages play_drive sends (the node gets no safe path here either)."""
    p = Progress(params)
    t0 = None
    for m in read_bag(DECODED, TOPICS):
        t0 = m.stamp if t0 is None and m.topic == '/gps/fix' else t0
        if t0 is None or m.stamp - t0 <= SECONDS * 1e9:
            apply(p, m)
    return p


@pytest.fixture(scope='module')
def offline():
    return offline_progress(PARAMS)


def test_latched_outputs_reach_a_late_subscriber_and_match_offline(offline):
    params = {**PARAMS, **RELIABLE_FIXES, 'replan_on_skip': False, 'publish_period': 0.2}
    with Probe() as probe, NodeProcess('lakecover_progress', 'progress', params=params) as node:
        play_drive(probe, node)
        (sub,) = probe.node.get_subscriptions_info_by_topic('/gps/fix')
        assert sub.qos_profile.reliability == ReliabilityPolicy.RELIABLE  # the override took
        seen = probe.subscribe('lakecover/seen', OccupancyGrid, ros.LATCHED_QOS)
        progress = probe.subscribe('lakecover/progress', String, ros.LATCHED_QOS)
        remaining = probe.subscribe('lakecover/path_remaining', PathMsg, ros.LATCHED_QOS)
        assert probe.spin_until(lambda: seen and progress and remaining), node.output
        got = json.loads(progress[-1].data)
        want = offline.summary()
        assert got['visited'] == want.visited >= 2
        assert got['seen_cells'] == want.seen_cells > 0  # every fix arrived
        assert got['fraction_seen'] == pytest.approx(want.fraction_seen, abs=1e-6)
        grid = np.asarray(seen[-1].data, dtype=np.int8)
        assert int((grid > 0).sum()) > 0 and int((grid == -1).sum()) > 0  # seen cells; no lakebed elsewhere
        live = [(p.x, p.y, p.yaw) for p in path_poses(remaining[-1])]
        assert live == [pytest.approx((p.x, p.y, p.yaw), abs=1e-9) for p in offline.remaining()]


def test_trigger_replans_the_unseen_rest(offline):
    params = {**PARAMS, **RELIABLE_FIXES, 'replan_on_skip': False, 'publish_period': 0.2}
    with Probe() as probe, NodeProcess('lakecover_progress', 'progress', params=params) as node:
        remaining = probe.subscribe('lakecover/path_remaining', PathMsg, ros.LATCHED_QOS)
        progress = play_drive(probe, node)
        assert json.loads(progress[-1].data)['seen_cells'] == offline.summary().seen_cells  # every fix arrived
        before = len(remaining)
        answer = probe.call(Trigger, '/lakecover_progress/replan', Trigger.Request(), timeout=60.0)
        assert answer.success, answer.message
        assert probe.spin_until(lambda: len(remaining) > before), node.output
        poses = path_poses(remaining[-1])
        frames = offline.frames
        boat = frames.grid_to_map(*offline.position)[0]
        assert math.dist((poses[0].x, poses[0].y), boat) < 0.01  # from where the boat is
        stations = frames.map_to_grid([p.x for p in poses[1:]], [p.y for p in poses[1:]])
        covered = offline.seen() | (seen_counts(offline.survey, stations) > 0)
        assert covered[offline.survey.surveyed].all()


def test_trigger_replans_the_rest_as_survey_lines_in_lines_mode():
    from lakecover_planner.core.lines.sweep import swept

    params = {**PARAMS, 'mode': 'lines', 'turn_radius': 4.0}
    offline = offline_progress(params)
    node_params = {**params, **RELIABLE_FIXES, 'replan_on_skip': False, 'publish_period': 0.2}
    with Probe() as probe, NodeProcess('lakecover_progress', 'progress', params=node_params) as node:
        remaining = probe.subscribe('lakecover/path_remaining', PathMsg, ros.LATCHED_QOS)
        progress = play_drive(probe, node)
        assert json.loads(progress[-1].data)['seen_cells'] == offline.summary().seen_cells
        before = len(remaining)
        answer = probe.call(Trigger, '/lakecover_progress/replan', Trigger.Request(), timeout=60.0)
        assert answer.success and 'survey lines' in answer.message, answer.message
        assert probe.spin_until(lambda: len(remaining) > before), node.output
        poses = path_poses(remaining[-1])
        frames = offline.frames
        assert math.dist((poses[0].x, poses[0].y), frames.grid_to_map(*offline.position)[0]) < 0.01
        path = frames.map_to_grid([p.x for p in poses], [p.y for p in poses])
        covered = offline.seen() | swept(offline.survey, path)
        assert covered[offline.survey.surveyed].all()


def test_a_node_stopped_during_a_replan_abandons_it_and_exits_clean(tmp_path):
    """SIGINT while ~/replan runs: the final state is written at once, the replan is not followed,
    and the node exits 0 with no traceback well before ros2 launch's SIGKILL, 10 s after its
    SIGINT (the teardown once ran under the replan, and the process then waited it out)."""
    state = tmp_path / 'progress_state.npz'
    params = {**PARAMS, 'mode': 'lines', 'turn_radius': 4.0}
    node_params = {**params, **RELIABLE_FIXES, 'replan_on_skip': False, 'publish_period': 0.2}
    node_params['state_file'] = str(state)
    with Probe() as probe, NodeProcess('lakecover_progress', 'progress', params=node_params) as node:
        play_drive(probe, node, seconds=20.0)
        client = probe.node.create_client(Trigger, '/lakecover_progress/replan')
        assert probe.spin_until(client.service_is_ready), node.output
        client.call_async(Trigger.Request())
        assert probe.spin_until(lambda: 'cells to survey' in node.output, timeout=30.0), node.output
        assert node.stop(timeout=9.0) == 0, node.output
        assert 'progress state written' in node.output and 'replanned' not in node.output, node.output
    assert read(state)[0]['format']  # whole: its format is read back


CUT = 30.05  # s into the drive: the node is stopped here (between two fixes)


def test_a_node_stopped_mid_drive_carries_on_from_its_state_file(offline, tmp_path):
    """Stopped with SIGINT after CUT s of fixes and started again, the node resumes from its
    state file, and after the rest of the fixes its seen grid and remainder are those of one
    uninterrupted run (the offline progress over the same fixes)."""
    state = tmp_path / 'state' / 'progress_state.npz'
    params = {
        **PARAMS,
        **RELIABLE_FIXES,
        'replan_on_skip': False,
        'publish_period': 0.2,
        'state_file': str(state),
        'state_period': 0.5,
    }
    with Probe() as probe:
        with NodeProcess('lakecover_progress', 'progress', params=params) as node:
            progress = play_drive(probe, node, seconds=CUT)
            assert 0 < json.loads(progress[-1].data)['seen_cells'] < offline.summary().seen_cells
            assert f'no state in {state} yet: starting fresh' in node.output
            node.stop()
            node.check_clean_exit()  # SIGINT: exit 0, no traceback
            assert f'progress state written to {state}' in node.output and state.exists()
        with NodeProcess('lakecover_progress', 'progress', params=params) as node:
            seen = probe.subscribe('lakecover/seen', OccupancyGrid, ros.LATCHED_QOS)
            remaining = probe.subscribe('lakecover/path_remaining', PathMsg, ros.LATCHED_QOS)
            progress = play_drive(probe, node, start=CUT, seconds=SECONDS - CUT)
            assert f'resumed from {state} (saved ' in node.output, node.output
            assert probe.spin_until(lambda: seen and remaining), node.output
            got = json.loads(progress[-1].data)
            want = offline.summary()
            assert (got['seen_cells'], got['visited'], got['passed']) == (want.seen_cells, want.visited, want.passed)
            grid = MapGrid.of(offline.frames).values(offline.counts, offline.survey.surveyed)
            assert np.array_equal(np.asarray(seen[-1].data, dtype=np.int8), grid.ravel())
            live = [(p.x, p.y, p.yaw) for p in path_poses(remaining[-1])]
            assert live == [pytest.approx((p.x, p.y, p.yaw), abs=1e-9) for p in offline.remaining()]


def test_a_node_started_with_the_state_of_another_plan_starts_fresh_and_says_so(offline, tmp_path):
    """The state file holds the committed drive's progress; the node is given that plan backwards:
    it says so in one line, keeps the file aside, and its remainder is the whole new plan."""
    state = tmp_path / 'progress_state.npz'
    keeper = StateFile(state, lambda _: None, lambda _: None)
    keeper.resume(offline)
    assert keeper.save(offline) and offline.summary().seen_cells > 0
    backwards = offline.plan[::-1]
    params = {**PARAMS, 'replan_on_skip': False, 'publish_period': 0.2, 'state_file': str(state)}
    with Probe() as probe, NodeProcess('lakecover_progress', 'progress', params=params) as node:
        remaining = probe.subscribe('lakecover/path_remaining', PathMsg, ros.LATCHED_QOS)
        progress = probe.subscribe('lakecover/progress', String, ros.LATCHED_QOS)
        plan = probe.publisher('lakecover/path', PathMsg, ros.LATCHED_QOS)
        plan.publish(path_msg(RclpyBackend(), 0, 'map', backwards))
        BagPlayer(probe.node, DECODED, TOPICS[1:2]).play(probe.spin_for)  # the datum
        assert probe.spin_until(lambda: remaining and progress), node.output
        aside = tmp_path / 'progress_state.other.npz'
        line = f'{state} holds the progress of another plan: starting fresh, kept as {aside}'
        assert node.output.count(line) == 1, node.output
        assert aside.exists() and 'resumed' not in node.output
        assert [(p.x, p.y) for p in path_poses(remaining[-1])] == [(p.x, p.y) for p in backwards]
        assert json.loads(progress[-1].data)['seen_cells'] == 0


def test_a_state_file_that_is_a_directory_is_one_line_and_exit_2(tmp_path):
    node = NodeProcess('lakecover_progress', 'progress', params={**PARAMS, 'state_file': str(tmp_path)}).start()
    assert node.wait(timeout=30) == 2, node.output
    node.check_clean_exit(code=2)
    assert f'state_file {tmp_path} is a directory' in node.output


def test_a_state_file_that_cannot_be_written_is_one_warning_and_the_node_goes_on(tmp_path):
    (tmp_path / 'not_a_dir').write_text('')
    state = tmp_path / 'not_a_dir' / 'progress_state.npz'
    params = {**PARAMS, 'replan_on_skip': False, 'publish_period': 0.2, 'state_file': str(state), 'state_period': 0.2}
    with Probe() as probe, NodeProcess('lakecover_progress', 'progress', params=params) as node:
        progress = play_drive(probe, node, seconds=20.0)  # a station visited at 13.8 s
        assert json.loads(progress[-1].data)['seen_cells'] > 0  # it went on counting
        assert node.output.count(f'cannot write the state file {state}') == 1, node.output


def test_a_qos_override_that_names_no_policy_is_one_line_and_exit_2():
    params = {**PARAMS, 'qos_overrides./gps/fix.subscription.reliability': 'sometimes'}
    node = NodeProcess('lakecover_progress', 'progress', params=params).start()
    assert node.wait(timeout=30) == 2, node.output
    node.check_clean_exit(code=2)
    line = 'qos_overrides./gps/fix.subscription: Unexpected QoS override for policy `reliability`: `sometimes`'
    assert line in node.output
