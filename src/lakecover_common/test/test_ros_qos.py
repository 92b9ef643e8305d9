"""lakecover_common.ros.overridable_subscription and overridable_publisher on rclpy: the standard
``qos_overrides`` parameters set the QoS at start-up; the given profile is not changed; a bad
override is one LakecoverError naming the parameter."""

import pytest
import rclpy
from rclpy.parameter import Parameter
from rclpy.qos import HistoryPolicy, ReliabilityPolicy
from std_msgs.msg import String

from lakecover_common import ros
from lakecover_common.errors import LakecoverError

CONTEXT = rclpy.Context()  # its own, as graph_testing.Probe's: other tests init the default one
ENTITIES = ['subscription', 'publisher']


@pytest.fixture(scope='module', autouse=True)
def context():
    rclpy.init(context=CONTEXT)
    yield
    rclpy.shutdown(context=CONTEXT)


def create(entity, **overrides):
    """The QoS a /gps/fix ``entity`` made with SENSOR_QOS gets under ``overrides``."""
    prefix = f'qos_overrides./gps/fix.{entity}'
    node = rclpy.create_node(
        'qos_probe',
        context=CONTEXT,
        parameter_overrides=[Parameter(f'{prefix}.{k}', value=v) for k, v in overrides.items()],
    )
    try:
        if entity == 'subscription':
            made = ros.overridable_subscription(node, String, 'gps/fix', lambda _msg: None, ros.SENSOR_QOS)
        else:
            made = ros.overridable_publisher(node, String, 'gps/fix', ros.SENSOR_QOS)
        return made.qos_profile
    finally:
        node.destroy_node()


@pytest.mark.parametrize('entity', ENTITIES)
def test_no_override_keeps_the_profile(entity):
    assert create(entity) == ros.SENSOR_QOS


@pytest.mark.parametrize('entity', ENTITIES)
def test_overrides_set_reliability_depth_and_history_and_leave_the_given_profile_alone(entity):
    got = create(entity, reliability='reliable', depth=7)
    assert (got.reliability, got.depth, got.history) == (ReliabilityPolicy.RELIABLE, 7, HistoryPolicy.KEEP_LAST)
    assert create(entity, history='keep_all').history == HistoryPolicy.KEEP_ALL
    assert ros.SENSOR_QOS.reliability == ReliabilityPolicy.BEST_EFFORT and ros.SENSOR_QOS.depth == 5


@pytest.mark.parametrize('entity', ENTITIES)
@pytest.mark.parametrize(
    ('overrides', 'message'),
    [
        ({'depth': 0}, '{p}.depth must be in [1, 2147483647], got 0'),
        ({'depth': -3}, '{p}.depth must be in [1, 2147483647], got -3'),
        ({'depth': 2**31}, '{p}.depth must be in [1, 2147483647], got 2147483648'),
        ({'reliability': 'sometimes'}, '{p}: Unexpected QoS override for policy `reliability`: `sometimes`'),
        ({'depth': 'ten'}, "{p}: Trying to set parameter '{p}.depth' to 'ten' of type 'STRING'"),
        ({'reliability': 'unknown'}, '{p}.reliability must be one of system_default, reliable, best_effort, '),
        ({'history': 'unknown'}, '{p}.history must be one of system_default, keep_last, keep_all, got unknown'),
        ({'history': 'keep_all', 'depth': -1}, '{p}.depth must be in [0, 2147483647], got -1'),
        ({'history': 'system_default', 'depth': 2**31}, '{p}.depth must be in [0, 2147483647], got 2147483648'),
    ],
)
def test_a_bad_override_is_one_line_naming_the_parameter(entity, overrides, message):
    with pytest.raises(LakecoverError) as err:
        create(entity, **overrides)
    text = str(err.value)
    assert text.startswith(message.format(p=f'qos_overrides./gps/fix.{entity}')) and '\n' not in text


@pytest.mark.parametrize('entity', ENTITIES)
def test_a_depth_is_free_with_keep_all(entity):
    assert create(entity, history='keep_all', depth=0).history == HistoryPolicy.KEEP_ALL


def test_fixed_after_start_refuses_changes_but_keeps_the_overrides_made_before_it():
    node = rclpy.create_node(
        'fixed_probe',
        context=CONTEXT,
        parameter_overrides=[Parameter('qos_overrides./gps/fix.publisher.depth', value=9)],
    )
    try:
        node.declare_parameter('baud', 115200)
        made = ros.overridable_publisher(node, String, 'gps/fix', ros.SENSOR_QOS)
        ros.fixed_after_start(node, 'driver')
        (result,) = node.set_parameters([Parameter('baud', value=9600)])
        assert not result.successful and result.reason == 'restart the driver to change its parameters'
        assert node.get_parameter('baud').value == 115200 and made.qos_profile.depth == 9
    finally:
        node.destroy_node()
