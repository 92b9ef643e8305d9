"""Play a rosbag2 bag onto a live ROS 2 graph: every message's recorded CDR bytes, with its timing.

``rclpy`` publishers accept serialised bytes, so nothing is decoded on the way: what the live
nodes receive is bit for bit what was recorded. Topics recorded transient-local (paths,
datum, grids) are offered transient-local, the rest volatile. Every topic is offered
reliable, with history for the whole play: a best-effort reader (as sensor streams have)
gets them best effort, and one made reliable (``qos_overrides``) loses none, however
loaded the machine. Imports rclpy, so only ROS processes and graph tests use it::

    python -m lakecover_common.play BAG [--rate 2] [--topics /gps/raw /radar/can_frames]
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from collections.abc import Callable, Iterable, Sequence
from pathlib import Path
from typing import Any

from rclpy.qos import QoSProfile, ReliabilityPolicy

from lakecover_common import ros
from lakecover_common.backend import RclpyBackend
from lakecover_common.bag import RawMessage, read_raw
from lakecover_common.errors import LakecoverError

PROG = 'lakecover-play'

PLAY_HISTORY = 1000  # messages a topic keeps for a reliable reader that falls behind (25 s of fixes at 4×)
LIVE_QOS = QoSProfile(depth=PLAY_HISTORY, reliability=ReliabilityPolicy.RELIABLE)
QOS = {'latched': ros.LATCHED_QOS, 'sensor': LIVE_QOS, 'default': LIVE_QOS}
MATCH_TIMEOUT = 5.0  # s to wait before the first message for every topic to have a subscriber


class BagPlayer:
    """Publishes a bag's messages from ``node``: ``start`` s into the bag, for ``duration`` s,
    at ``rate`` × the recorded speed (``math.inf``: as fast as possible)."""

    def __init__(
        self,
        node: Any,
        bag: str | Path,
        topics: Iterable[str] | None = None,
        *,
        start: float = 0.0,
        duration: float = math.inf,
        rate: float = 1.0,
    ) -> None:
        if not rate > 0:
            raise LakecoverError(f'rate must be > 0, got {rate}')
        self.node = node
        self.rate = rate
        msgs = list(read_raw(bag, topics))
        t0 = msgs[0].stamp if msgs else 0
        lo, hi = t0 + start * 1e9, t0 + (start + duration) * 1e9
        # latched topics recorded before the window still hold when it starts
        self.messages = [m for m in msgs if lo <= m.stamp <= hi or (m.qos == 'latched' and m.stamp < lo)]
        self._backend = RclpyBackend()
        self._pubs: dict[str, Any] = {}

    def publisher(self, m: RawMessage) -> Any:
        """The publisher of ``m``'s topic (made on first use, with the QoS it was recorded with)."""
        pub = self._pubs.get(m.topic)
        if pub is None:
            pub = self.node.create_publisher(self._backend.msg_class(m.msgtype), m.topic, QOS[m.qos])
            self._pubs[m.topic] = pub
        return pub

    def play(
        self,
        wait: Callable[[float], None] = time.sleep,
        on_message: Callable[[RawMessage], None] | None = None,
    ) -> int:
        """Publish every message at its time (``wait(s)`` passes the time between them: a test
        hands in its probe's spin); ``on_message`` sees each one as it is published. The count.
        First it waits up to MATCH_TIMEOUT s until every topic has a subscriber."""
        if not self.messages:
            return 0
        for m in self.messages:
            self.publisher(m)  # every publisher exists before the first message ...
        end = time.monotonic() + MATCH_TIMEOUT  # ... and has met its subscribers, if it has any by then: what a
        while time.monotonic() < end and any(p.get_subscription_count() == 0 for p in self._pubs.values()):
            wait(0.05)  # best-effort publisher sends before discovery is lost
        live = [m.stamp for m in self.messages if m.qos != 'latched']
        t0 = min(live) if live else self.messages[0].stamp
        begin = time.monotonic()
        for m in self.messages:
            if math.isfinite(self.rate):
                due = begin + max(0, m.stamp - t0) / 1e9 / self.rate
                while (delay := due - time.monotonic()) > 0:
                    wait(delay)
            self._pubs[m.topic].publish(m.data)
            if on_message is not None:
                on_message(m)
        return len(self.messages)


def _main(argv: Sequence[str] | None) -> int:
    import rclpy

    ap = argparse.ArgumentParser(prog=PROG, description=__doc__.splitlines()[0].split(': ', 1)[1])
    ap.add_argument('bag', type=Path)
    ap.add_argument('--rate', type=float, default=1.0, help='playback speed (× recorded)')
    ap.add_argument('--topics', nargs='+', help='topics to play (default: all)')
    ap.add_argument('--start', type=float, default=0.0, help='seconds into the bag to start at')
    args = ap.parse_args(argv)
    rclpy.init()
    node = rclpy.create_node('lakecover_play')
    try:
        player = BagPlayer(node, args.bag, args.topics, start=args.start, rate=args.rate)
        n = player.play(lambda s: rclpy.spin_once(node, timeout_sec=s))
        print(f'lakecover-play: {n} messages', file=sys.stderr)
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    from lakecover_common import cli

    sys.exit(cli.run(_main, prog=PROG))
