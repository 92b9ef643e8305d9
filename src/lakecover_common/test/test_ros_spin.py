"""``ros.spin`` and the stop signals: a spinning node stops where rclpy checks, not wherever
Python is; a callback that blocks is interrupted after ``ros.GRACE``; a teardown runs to its end.

Each case runs a node in a child process (signals are per process) and signals it at a known
moment: while a callback works or sleeps, while the node is being made or being destroyed.
"""

from __future__ import annotations

import os
import random
import signal
import subprocess
import sys
import time

import pytest

NODE = """
import sys, time
from rclpy.node import Node
from lakecover_common import ros

MODE = sys.argv[1]

class Node_(Node):
    def __init__(self):
        super().__init__('stop_test')
        if MODE == 'starting':
            print('starting', flush=True)
            time.sleep(30)
        self.started = False
        self.create_timer(0.05, self.work)

    def work(self):
        if self.started:
            return
        self.started = True
        print('busy', flush=True)
        try:
            if MODE == 'work':  # pure Python for 1 s, well within ros.GRACE
                end = time.monotonic() + 1.0
                while time.monotonic() < end:
                    pass
            elif MODE == 'stuck':
                end = time.monotonic() + 30.0
                while time.monotonic() < end:
                    pass
            elif MODE == 'sleep':
                time.sleep(30)
        except KeyboardInterrupt:
            print('interrupted', flush=True)
            raise
        print('finished', flush=True)

    def destroy_node(self):
        print('destroying', flush=True)
        if MODE == 'slow_destroy':
            time.sleep(1.5)
        print('destroyed', flush=True)
        super().destroy_node()

raise SystemExit(ros.spin(Node_, 'stop_test', sys.argv[2:] or None))
"""


def _run(mode: str, signals: list[tuple[str, int]], args: tuple[str, ...] = ()) -> tuple[int, str]:
    """Start the node; for each (line, signal), wait for the line it prints, then send the
    signal. Its exit code and all it printed (within 20 s: a node left running fails the test)."""
    env = {
        **os.environ,
        'ROS_PYTHON_CHECK_FIELDS': '1',
        'ROS_AUTOMATIC_DISCOVERY_RANGE': 'LOCALHOST',
        'ROS_DOMAIN_ID': str(random.SystemRandom().randint(1, 100)),
    }
    proc = subprocess.Popen(
        [sys.executable, '-u', '-c', NODE, mode, *args],
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    lines: list[str] = []
    try:
        for wanted, sig in signals:
            while wanted not in lines:
                line = proc.stdout.readline()
                assert line, ''.join(lines)
                lines.append(line.strip())
            time.sleep(0.2)
            proc.send_signal(sig)
        rest, _ = proc.communicate(timeout=20)
        return proc.returncode, '\n'.join(lines) + '\n' + rest
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.communicate()


@pytest.mark.parametrize(
    ('mode', 'signals', 'ends'),
    [
        ('work', [('busy', signal.SIGINT)], 'finished'),  # a SIGINT lets the running callback finish
        ('work', [('busy', signal.SIGTERM)], 'finished'),  # a SIGTERM does the same
        ('stuck', [('busy', signal.SIGINT), ('busy', signal.SIGINT)], 'interrupted'),  # a second one interrupts it
        ('sleep', [('busy', signal.SIGINT)], 'interrupted'),  # blocked past the grace (else 30 s: past the 20)
    ],
    ids=['sigint-finishes', 'sigterm-finishes', 'second-sigint-interrupts', 'blocked-past-grace-interrupted'],
)
def test_a_stop_signal_while_a_callback_runs_ends_it_as_due_then_exits_0(mode, signals, ends):
    code, out = _run(mode, signals)
    assert code == 0, out
    other = {'finished': 'interrupted', 'interrupted': 'finished'}[ends]
    assert ends in out and other not in out and 'destroyed' in out, out
    assert 'Traceback' not in out, out


def test_a_signal_while_the_node_is_destroyed_lets_the_teardown_end():
    code, out = _run('slow_destroy', [('busy', signal.SIGINT), ('destroying', signal.SIGINT)])
    assert code == 0, out
    assert 'destroyed' in out and 'Traceback' not in out, out


def test_a_sigint_while_the_node_is_made_stops_it_at_once():
    code, out = _run('starting', [('starting', signal.SIGINT)])
    assert code == 0, out
    assert 'busy' not in out and 'Traceback' not in out, out


def test_ros_args_rcl_cannot_read_are_one_line_and_exit_2(tmp_path):
    missing = tmp_path / 'missing.yaml'
    code, out = _run('work', [], ('--ros-args', '--params-file', str(missing)))
    assert code == 2, out
    assert 'Traceback' not in out and 'busy' not in out, out
    fatal = [line for line in out.splitlines() if '[FATAL]' in line]
    assert len(fatal) == 1 and str(missing) in fatal[0] and '.c:' not in fatal[0], out
