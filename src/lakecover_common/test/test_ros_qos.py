"""lakecover_common.ros.overridable_subscription on rclpy: the standard ``qos_overrides``
parameters set a subscription's QoS at start-up; the given profile is not changed; a bad
override is one LakecoverError naming the parameter."""

import pytest
import rclpy
from rclpy.parameter import Parameter
from rclpy.qos import HistoryPolicy, ReliabilityPolicy
from std_msgs.msg import String

from lakecover_common import ros
from lakecover_common.errors import LakecoverError

PREFIX = 'qos_overrides./gps/fix.subscription'


CONTEXT = rclpy.Context()  # its own, as graph_testing.Probe's: other tests init the default one


@pytest.fixture(scope='module', autouse=True)
def context():
    rclpy.init(context=CONTEXT)
    yield
    rclpy.shutdown(context=CONTEXT)


def subscribe(**overrides):
    node = rclpy.create_node(
        'qos_probe',
        context=CONTEXT,
        parameter_overrides=[Parameter(f'{PREFIX}.{k}', value=v) for k, v in overrides.items()],
    )
    try:
        return ros.overridable_subscription(node, String, 'gps/fix', lambda _msg: None, ros.SENSOR_QOS).qos_profile
    finally:
        node.destroy_node()


def test_no_override_keeps_the_profile():
    assert subscribe() == ros.SENSOR_QOS


def test_overrides_set_reliability_depth_and_history_and_leave_the_given_profile_alone():
    got = subscribe(reliability='reliable', depth=7)
    assert (got.reliability, got.depth, got.history) == (ReliabilityPolicy.RELIABLE, 7, HistoryPolicy.KEEP_LAST)
    assert subscribe(history='keep_all').history == HistoryPolicy.KEEP_ALL
    assert ros.SENSOR_QOS.reliability == ReliabilityPolicy.BEST_EFFORT and ros.SENSOR_QOS.depth == 5


@pytest.mark.parametrize(
    ('overrides', 'message'),
    [
        ({'depth': 0}, f'{PREFIX}.depth must be in [1, 2147483647], got 0'),
        ({'depth': -3}, f'{PREFIX}.depth must be in [1, 2147483647], got -3'),
        ({'depth': 2**31}, f'{PREFIX}.depth must be in [1, 2147483647], got 2147483648'),
        ({'reliability': 'sometimes'}, f'{PREFIX}: Unexpected QoS override for policy `reliability`: `sometimes`'),
        ({'depth': 'ten'}, f"{PREFIX}: Trying to set parameter '{PREFIX}.depth' to 'ten' of type 'STRING'"),
    ],
)
def test_a_bad_override_is_one_line_naming_the_parameter(overrides, message):
    with pytest.raises(LakecoverError) as err:
        subscribe(**overrides)
    assert str(err.value).startswith(message) and '\n' not in str(err.value)


def test_a_depth_is_free_with_keep_all():
    assert subscribe(history='keep_all', depth=0).history == HistoryPolicy.KEEP_ALL
