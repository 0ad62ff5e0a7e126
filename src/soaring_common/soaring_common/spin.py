"""The one low-latency spin loop of the project's nodes.

rclpy's executors rebuild their wait set on every ``spin_once``, which costs about 180 us per
message hop here (measured: 620 us against 260 us for a ping-pong round trip between two
processes). This loop waits on the hot subscriptions with one persistent wait set and hands
everything else (timers, parameter services, events) to a normal executor every
``housekeeping_s``. A node with a clock of its own (the vehicle in real time) also gives a
deadline to wake at and what to do then.

The loop's nodes (vehicle, sensor, ESC) run the same loop on rclpy's experimental
EventsExecutor by default (``executor='events'``, their parameter ``hop_executor``,
soaring_common.hop), which took raw inputs faster still; the recorder keeps the wait set.
"""

from __future__ import annotations

import gc
import math
import time
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from typing import Any

import rclpy
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.subscription import Subscription

from .private_apis import SubscriptionWaitSet, take


def _never() -> float:
    return math.inf


def _always() -> bool:
    return True


def spin_until(node: Node, hot: Sequence[Subscription], done: Callable[[], bool], *,
               housekeeping_s: float = 0.05, batch_s: float = 0.0,
               deadline_s: Callable[[], float] = _never,
               on_deadline: Callable[[float], None] | None = None,
               housekeeping_now: Callable[[], bool] = _always,
               executor: str = 'wait_set') -> None:
    """Serve ``hot`` subscriptions with low latency until ``done()``.

    ``executor`` 'events' serves them with rclpy's experimental EventsExecutor instead (the
    node's timers and services too; ``batch_s`` and ``housekeeping_now`` then do not apply):
    an alternative that ``bench_graph --compare`` measures (soaring_common.hop).

    ``batch_s`` > 0 trades latency for fewer wake-ups: after a message arrives the loop waits
    that long and then takes everything queued (for a node off the critical path).

    ``deadline_s()`` (monotonic s) is when ``on_deadline(now)`` is next due; the hot
    subscriptions are drained first. Housekeeping is due every ``housekeeping_s`` and runs
    when ``housekeeping_now()`` allows (a node keeps it out of a message's critical path that
    way), or ``housekeeping_s`` late at the most.

    Raises ExternalShutdownException when ROS is shut down first (rclpy's SIGINT/SIGTERM
    handler does that), so callers treat a signal the same way however it arrived.

    What the node set up before (imports, type stores, templates) is frozen out of the garbage
    collector first, so that a full collection does not hold a message up for tens of ms.
    """
    gc.freeze()
    if executor == 'events':
        _spin_events(node, hot, done, deadline_s, on_deadline, housekeeping_s)
        return
    wait_set = SubscriptionWaitSet(node.context, len(hot))
    due_s = time.monotonic()
    with _serving(node, SingleThreadedExecutor(context=node.context)) as housekeeper:
        while rclpy.ok(context=node.context) and not done():
            now = time.monotonic()
            if _tick_if_due(now, hot, deadline_s, on_deadline):
                continue
            latest_s = due_s + housekeeping_s
            if now >= due_s and (housekeeping_now() or now >= latest_s):
                housekeeper.spin_once(timeout_sec=0.0)
                due_s = time.monotonic() + housekeeping_s
                continue
            wake_s = min(deadline_s(), due_s if now < due_s else latest_s)
            wait_set.wait(hot, max(0, int((wake_s - now) * 1e9)))
            if not rclpy.ok(context=node.context):
                break
            if batch_s:
                time.sleep(batch_s)
            for sub in hot:
                drain(sub)


def _spin_events(node: Node, hot: Sequence[Subscription], done: Callable[[], bool],
                 deadline_s: Callable[[], float], on_deadline: Callable[[float], None] | None,
                 longest_wait_s: float) -> None:
    """spin_until on rclpy's EventsExecutor: its callbacks run inside ``spin_once``."""
    from rclpy.experimental import EventsExecutor

    with _serving(node, EventsExecutor(context=node.context)) as executor:
        # The executor hears of messages that arrive from now on; one that came in between
        # two spins (the vehicle's first command, between connecting and stepping) is taken
        # here.
        for sub in hot:
            drain(sub)
        while rclpy.ok(context=node.context) and not done():
            now = time.monotonic()
            if _tick_if_due(now, hot, deadline_s, on_deadline):
                continue
            executor.spin_once(timeout_sec=min(deadline_s() - now, longest_wait_s))


@contextmanager
def _serving(node: Node, executor: Any) -> Iterator[Any]:
    """``executor`` serves ``node`` inside. An error raised once ROS is shut down is the
    shutdown's doing and is dropped; leaving after a shutdown raises
    ExternalShutdownException."""
    executor.add_node(node)
    try:
        yield executor
    except Exception:
        if rclpy.ok(context=node.context):
            raise
    finally:
        executor.remove_node(node)
        executor.shutdown(timeout_sec=0.0)
    if not rclpy.ok(context=node.context):
        raise ExternalShutdownException()


def _tick_if_due(now: float, hot: Sequence[Subscription], deadline_s: Callable[[], float],
                 on_deadline: Callable[[float], None] | None) -> bool:
    """At or past the deadline: take what came in first, then ``on_deadline(now)``; whether
    it was due."""
    if now < deadline_s():
        return False
    for sub in hot:
        drain(sub)
    on_deadline(now)
    return True


def drain(sub: Subscription) -> None:
    """Take and handle every message waiting on ``sub``."""
    while (msg := take(sub)) is not None:
        sub.callback(msg)
