"""The rclpy internals soaring_common.private_apis relies on: present, pinned, and behaving as
the lockstep loop needs. An rclpy upgrade that changes one of them fails here."""

from __future__ import annotations

import re
import time
from collections.abc import Iterator
from importlib.metadata import version
from pathlib import Path

import pytest
import rclpy
from rclpy.context import Context
from rclpy.node import Node
from std_msgs.msg import String

from soaring_common import private_apis
from soaring_common.private_apis import RCLError, SubscriptionWaitSet, take

LOCK = Path(__file__).resolve().parents[2] / 'requirements.lock'


def test_the_checked_rclpy_is_the_pinned_and_installed_one() -> None:
    pins = re.findall(rf'^{re.escape(private_apis.RCLPY_DISTRIBUTION)}==(\S+)$',
                      LOCK.read_text(), flags=re.MULTILINE)
    assert pins == [private_apis.RCLPY_VERSION], (
        'requirements.lock pins another rclpy: re-check private_apis.py against it, then bump '
        'RCLPY_VERSION')
    assert version(private_apis.RCLPY_DISTRIBUTION) == private_apis.RCLPY_VERSION


def test_a_missing_internal_is_named_at_once() -> None:
    with pytest.raises(private_apis.PrivateApiError, match=r'WaitSet\.no_such_call.*7\.1\.6'):
        private_apis._require(private_apis._impl.WaitSet, 'rclpy_implementation.WaitSet',
                              ('wait', 'no_such_call'))


@pytest.fixture
def node(ros_domain: int) -> Iterator[Node]:
    context = Context()
    rclpy.init(context=context)
    node = rclpy.create_node('private_apis_test', context=context)
    try:
        yield node
    finally:
        node.destroy_node()
        rclpy.try_shutdown(context=context)


def test_the_wait_set_wakes_on_a_message_and_take_returns_it_once(node: Node) -> None:
    pub = node.create_publisher(String, 'private_apis', 10)
    sub = node.create_subscription(String, 'private_apis', lambda _: None, 10)
    raw = node.create_subscription(String, 'private_apis', lambda _: None, 10, raw=True)
    wait_set = SubscriptionWaitSet(node.context, 2)

    started = time.monotonic()
    wait_set.wait([sub, raw], 200_000_000)  # nothing published: the timeout ends the wait
    assert time.monotonic() - started >= 0.15
    assert take(sub) is None and take(raw) is None

    deadline = time.monotonic() + 10.0
    while pub.get_subscription_count() < 2 and time.monotonic() < deadline:
        time.sleep(0.01)
    pub.publish(String(data='hi'))
    started = time.monotonic()
    wait_set.wait([sub, raw], 10_000_000_000)
    assert time.monotonic() - started < 5.0  # woken by the message, not the 10 s timeout
    time.sleep(0.05)  # the other subscription's copy
    assert take(sub) == String(data='hi')
    assert take(raw) == b'\x00\x01\x00\x00\x03\x00\x00\x00hi\x00'  # CDR, as it crossed DDS
    assert take(sub) is None and take(raw) is None


def test_rclpy_raises_rcl_error_when_rcl_refuses_a_publish(node: Node) -> None:
    pub = node.create_publisher(String, 'private_apis', 10)
    rclpy.shutdown(context=node.context)
    with pytest.raises(RCLError, match='Failed to publish'):
        pub.publish(String(data='late'))
