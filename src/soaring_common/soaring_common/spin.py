"""A low-latency spin loop for nodes on the lockstep critical path.

rclpy's executors rebuild their wait set on every ``spin_once``, which costs about 180 us per
message hop here (measured: 620 us against 260 us for a ping-pong round trip between two
processes). This loop waits on the hot subscriptions with one persistent wait set and hands
everything else (timers, parameter services, events) to a normal executor every
``housekeeping_s``.
"""

from __future__ import annotations

import gc
import time
from collections.abc import Callable, Sequence

import rclpy
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.subscription import Subscription

from .private_apis import SubscriptionWaitSet, take


def spin_until(node: Node, hot: Sequence[Subscription], done: Callable[[], bool], *,
               housekeeping_s: float = 0.05, batch_s: float = 0.0) -> None:
    """Serve ``hot`` subscriptions with low latency until ``done()``.

    ``batch_s`` > 0 trades latency for fewer wake-ups: after a message arrives the loop waits
    that long and then takes everything queued (for a node off the critical path).

    Raises ExternalShutdownException when ROS is shut down first (rclpy's SIGINT/SIGTERM
    handler does that), so callers treat a signal the same way however it arrived.

    What the node set up before (imports, type stores, templates) is frozen out of the garbage
    collector first, so that a full collection does not hold a message up for tens of ms.
    """
    gc.freeze()
    executor = SingleThreadedExecutor(context=node.context)
    executor.add_node(node)
    wait_set = SubscriptionWaitSet(node.context, len(hot))
    next_housekeeping = time.monotonic()
    try:
        while rclpy.ok(context=node.context) and not done():
            timeout_ns = max(0, int((next_housekeeping - time.monotonic()) * 1e9))
            wait_set.wait(hot, timeout_ns)
            if not rclpy.ok(context=node.context):
                break
            if batch_s:
                time.sleep(batch_s)
            for sub in hot:
                drain(sub)
            if time.monotonic() >= next_housekeeping and rclpy.ok(context=node.context):
                executor.spin_once(timeout_sec=0.0)
                next_housekeeping = time.monotonic() + housekeeping_s
    except Exception:
        if rclpy.ok(context=node.context):
            raise
    finally:
        executor.remove_node(node)
        executor.shutdown(timeout_sec=0.0)
    if not rclpy.ok(context=node.context):
        raise ExternalShutdownException()


def drain(sub: Subscription) -> None:
    """Take and handle every message waiting on ``sub``."""
    while (msg := take(sub)) is not None:
        sub.callback(msg)
