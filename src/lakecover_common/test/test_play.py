"""lakecover_common.play on a real ROS 2 graph: a bag's sensor messages reach a best-effort
subscriber of another participant from the very first one (the player waits for discovery),
and a reliable one gets every message, however fast they go."""

import math
from pathlib import Path

from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import NavSatFix

from lakecover_common import ros
from lakecover_common.bag import read_bag
from lakecover_common.graph_testing import Probe
from lakecover_common.messages import stamp_ns
from lakecover_common.play import BagPlayer

DRIVE = Path(__file__).resolve().parents[3] / 'bags' / 'drive_sample_expected'
SECONDS = 0.95  # of fixes played: the first ten at 10 Hz


def test_a_short_play_reaches_a_subscriber_from_its_first_message():
    fixes = list(read_bag(DRIVE, ['/gps/fix']))
    want = [stamp_ns(m.msg.header.stamp) for m in fixes if m.stamp - fixes[0].stamp <= SECONDS * 1e9]
    with Probe('listener') as listener, Probe('player') as player:
        got = listener.subscribe('/gps/fix', NavSatFix, ros.SENSOR_QOS)

        def wait(seconds: float) -> None:
            listener.spin_for(seconds / 2)
            player.spin_for(seconds / 2)

        sent = BagPlayer(player.node, DRIVE, ['/gps/fix'], duration=SECONDS).play(wait)
        assert sent == len(want) >= 5
        assert listener.spin_until(lambda: len(got) >= sent, 5.0)
        assert [stamp_ns(m.header.stamp) for m in got] == want


def test_a_reliable_reader_gets_every_message_of_a_play_as_fast_as_it_goes():
    """The player offers reliable delivery with history for the play, so a reader that asks
    for it (a node with ``qos_overrides``) loses none of 1,762 fixes sent with no pause."""
    want = [stamp_ns(m.msg.header.stamp) for m in read_bag(DRIVE, ['/gps/fix'])]
    reliable = QoSProfile(depth=len(want), reliability=ReliabilityPolicy.RELIABLE)
    with Probe('listener') as listener, Probe('player') as player:
        got = listener.subscribe('/gps/fix', NavSatFix, reliable)
        sent = BagPlayer(player.node, DRIVE, ['/gps/fix'], rate=math.inf).play(player.spin_for)
        assert sent == len(want) > 1000
        assert listener.spin_until(lambda: len(got) >= sent, 30.0), len(got)
        assert [stamp_ns(m.header.stamp) for m in got] == want
