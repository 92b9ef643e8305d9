"""``ros.spin`` and SIGINT: a spinning node stops where rclpy checks, not wherever Python is.

Each case runs a node in a child process (signals are per process) and sends it SIGINT at a
known moment: while a callback runs pure Python for a few seconds, or while the node is still
being made.
"""

from __future__ import annotations

import os
import random
import signal
import subprocess
import sys
import time

NODE = """
import sys, time
from rclpy.node import Node
from lakecover_common import ros

class Busy(Node):
    def __init__(self):
        super().__init__('busy')
        if sys.argv[1] == 'starting':
            print('starting', flush=True)
            time.sleep(30)
        self.started = False
        self.create_timer(0.05, self.work)

    def work(self):
        if self.started:
            return
        self.started = True
        print('busy', flush=True)
        end = time.monotonic() + 3.0
        try:
            while time.monotonic() < end:
                pass
        except KeyboardInterrupt:
            print('interrupted', flush=True)
            raise
        print('finished', flush=True)

raise SystemExit(ros.spin(Busy, 'busy'))
"""


def _run(phase: str, signals: int) -> tuple[int, str]:
    """Start the node, wait for ``phase``'s line, send ``signals`` SIGINTs 0.3 s apart; its exit
    code and all it printed (within 20 s: a node left asleep or spinning fails the test)."""
    env = {
        **os.environ,
        'ROS_PYTHON_CHECK_FIELDS': '1',
        'ROS_AUTOMATIC_DISCOVERY_RANGE': 'LOCALHOST',
        'ROS_DOMAIN_ID': str(random.SystemRandom().randint(1, 100)),
    }
    proc = subprocess.Popen(
        [sys.executable, '-u', '-c', NODE, phase], env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True
    )
    try:
        lines = []
        while (line := proc.stdout.readline()) and line.strip() != phase:
            lines.append(line)
        assert line, ''.join(lines)
        lines.append(line)
        for i in range(signals):
            if i:
                time.sleep(0.3)
            proc.send_signal(signal.SIGINT)
        rest, _ = proc.communicate(timeout=20)
        return proc.returncode, ''.join(lines) + rest
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.communicate()


def test_a_sigint_lets_the_running_callback_finish_then_exits_0():
    code, out = _run('busy', 1)
    assert code == 0, out
    assert 'finished' in out and 'interrupted' not in out, out
    assert 'Traceback' not in out, out


def test_a_second_sigint_interrupts_the_callback():
    code, out = _run('busy', 2)
    assert code == 0, out
    assert 'interrupted' in out and 'finished' not in out, out
    assert 'Traceback' not in out, out


def test_a_sigint_while_the_node_is_made_stops_it_at_once():
    code, out = _run('starting', 1)
    assert code == 0, out
    assert 'busy' not in out and 'Traceback' not in out, out
