"""ROS parameters declared from settings: the descriptor a real ROS client reads back over the
describe_parameters service (what ``ros2 param describe`` shows), and a value out of range
refused in one line."""

from __future__ import annotations

import math

import pytest
import rclpy
from rcl_interfaces.srv import DescribeParameters
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node

from soaring_common.params import declare_settings
from soaring_common.settings import Setting

RATE = Setting(name='rate_hz', kind=float, default=200.0, unit='Hz', low=0.0, low_open=True,
               high=1000.0, doc='steps per wall second')
DEPTH = Setting(name='depth', kind=int, default=10, low=1, doc='history depth')
MODE = Setting(name='mode', kind=str, default='lockstep', choices=('lockstep', 'realtime'),
               doc='how the vehicle steps')


@pytest.fixture
def context(ros_domain: int):
    ctx = rclpy.Context()
    yield ctx
    ctx.try_shutdown()


def _describe(context: rclpy.Context, args: list[str]) -> list:
    rclpy.init(context=context, args=['test', '--ros-args', *args])
    server = Node('described', context=context)
    declare_settings(server, [RATE, DEPTH, MODE])
    client_node = Node('asking', context=context)
    client = client_node.create_client(DescribeParameters, '/described/describe_parameters')
    assert client.wait_for_service(timeout_sec=10.0)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(server)
    executor.add_node(client_node)
    future = client.call_async(DescribeParameters.Request(names=['rate_hz', 'depth', 'mode']))
    executor.spin_until_future_complete(future, timeout_sec=10.0)
    return future.result().descriptors


def test_ros_reads_back_the_range_unit_and_words(context: rclpy.Context) -> None:
    rate, depth, mode = _describe(context, [])
    assert (rate.floating_point_range[0].from_value, rate.floating_point_range[0].to_value) \
        == (0.0, 1000.0)
    assert rate.description == 'steps per wall second [Hz]'
    assert rate.additional_constraints == 'in (0, 1000]'
    assert depth.integer_range[0].from_value == 1
    assert depth.integer_range[0].to_value == 2**63 - 1
    assert not mode.floating_point_range and not mode.integer_range
    assert mode.additional_constraints == 'one of lockstep, realtime'


@pytest.mark.parametrize(('override', 'message'), [
    ('rate_hz:=2000.0', 'rate_hz must lie in (0, 1000], got 2000.0'),  # refused by rclpy first
    ('rate_hz:=0.0', 'rate_hz must lie in (0, 1000], got 0.0'),  # the open bound: by the check
    ('rate_hz:=fast', "rate_hz must be a number, got 'fast'"),
    ('depth:=0', 'depth must be an integer >= 1, got 0'),
    ('mode:=sometimes', "unknown mode 'sometimes' (known: lockstep, realtime)"),
])
def test_a_value_out_of_range_is_one_line(context: rclpy.Context, override: str,
                                          message: str) -> None:
    rclpy.init(context=context, args=['test', '--ros-args', '-p', override])
    node = Node('refusing', context=context)
    with pytest.raises(ValueError) as refused:
        declare_settings(node, [RATE, DEPTH, MODE])
    assert str(refused.value) == message


def test_an_integer_literal_is_taken_for_a_float(context: rclpy.Context) -> None:
    rclpy.init(context=context, args=['test', '--ros-args', '-p', 'rate_hz:=500'])
    values = declare_settings(Node('typed', context=context), [RATE])
    assert values == {'rate_hz': 500.0} and isinstance(values['rate_hz'], float)
    assert math.isfinite(values['rate_hz'])
