"""The one low-latency spin loop of the project's nodes.

rclpy's executors rebuild their wait set on every ``spin_once``, which costs about 180 us per
message hop here (measured: 620 us against 260 us for a ping-pong round trip between two
processes). This loop waits on the hot subscriptions with one persistent wait set and hands
everything else (timers, parameter services, events) to a normal executor every
``housekeeping_s`` (``spin_wait_set``). A node with a clock of its own (the vehicle in real
time) also gives a ``Deadline`` to wake at and what to do then.

The loop's nodes (vehicle, sensor, ESC) serve the same way on rclpy's experimental
EventsExecutor by default (``spin_events``; their parameter ``hop_executor``, soaring_common.hop,
chooses through ``spin_hop``), which took raw inputs faster still; the recorder keeps the wait
set. Each node's main freezes what it set up out of the garbage collector (``gc.freeze()``)
before it spins, so that a full collection does not hold a message up for tens of ms.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any

import rclpy
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.subscription import Subscription

from .private_apis import SubscriptionWaitSet, take


def _always() -> bool:
    return True


@dataclass(frozen=True)
class Deadline:
    """A clock of the node's own (the vehicle in real time): ``due_s()`` (monotonic s) is when
    ``run(now_s)`` is next due."""

    due_s: Callable[[], float]
    run: Callable[[float], None]


NO_DEADLINE = Deadline(due_s=lambda: math.inf, run=lambda now_s: None)
"""Nothing to do at a time of the node's own."""


def spin_wait_set(node: Node, hot: Sequence[Subscription], done: Callable[[], bool], *,
                  housekeeping_s: float = 0.05, batch_s: float = 0.0,
                  deadline: Deadline = NO_DEADLINE,
                  housekeeping_now: Callable[[], bool] = _always) -> None:
    """Serve ``hot`` subscriptions with one persistent wait set until ``done()``.

    ``batch_s`` > 0 trades latency for fewer wake-ups: after a message arrives the loop waits
    that long and then takes everything queued (for a node off the critical path).

    At ``deadline.due_s()`` the hot subscriptions are drained first, then ``deadline.run``.
    Housekeeping (timers, services, events) is due every ``housekeeping_s`` and runs when
    ``housekeeping_now()`` allows (a node keeps it out of a message's critical path that way),
    or ``housekeeping_s`` late at the most.

    Raises ExternalShutdownException when ROS is shut down first (rclpy's SIGINT/SIGTERM
    handler does that), so callers treat a signal the same way however it arrived.
    """
    wait_set = SubscriptionWaitSet(node.context, len(hot))
    due_s = time.monotonic()
    with _serving(node, SingleThreadedExecutor(context=node.context)) as housekeeper:
        while rclpy.ok(context=node.context) and not done():
            now = time.monotonic()
            if _tick_if_due(now, hot, deadline):
                continue
            latest_s = due_s + housekeeping_s
            if now >= due_s and (housekeeping_now() or now >= latest_s):
                housekeeper.spin_once(timeout_sec=0.0)
                due_s = time.monotonic() + housekeeping_s
                continue
            wake_s = min(deadline.due_s(), due_s if now < due_s else latest_s)
            wait_set.wait(hot, max(0, int((wake_s - now) * 1e9)))
            if not rclpy.ok(context=node.context):
                break
            if batch_s:
                time.sleep(batch_s)
            for sub in hot:
                drain(sub)


def spin_events(node: Node, hot: Sequence[Subscription], done: Callable[[], bool], *,
                longest_wait_s: float = 0.05, deadline: Deadline = NO_DEADLINE) -> None:
    """Serve ``hot`` subscriptions (and the node's timers and services, whenever due) with
    rclpy's experimental EventsExecutor until ``done()``, checked at least every
    ``longest_wait_s``; at ``deadline.due_s()`` the hot subscriptions are drained first, then
    ``deadline.run``. Raises ExternalShutdownException as ``spin_wait_set`` does."""
    from rclpy.experimental import EventsExecutor

    with _serving(node, EventsExecutor(context=node.context)) as executor:
        # The executor hears of messages that arrive from now on; one that came in between
        # two spins (the vehicle's first command, between connecting and stepping) is taken
        # here.
        for sub in hot:
            drain(sub)
        while rclpy.ok(context=node.context) and not done():
            now = time.monotonic()
            if _tick_if_due(now, hot, deadline):
                continue
            executor.spin_once(timeout_sec=min(deadline.due_s() - now, longest_wait_s))


def spin_hop(executor: str, node: Node, hot: Sequence[Subscription], done: Callable[[], bool],
             *, housekeeping_s: float = 0.05, deadline: Deadline = NO_DEADLINE) -> None:
    """Serve ``hot`` until ``done()`` with the loop a node's ``hop_executor`` names
    (soaring_common.hop): 'wait_set' (``spin_wait_set``, housekeeping every
    ``housekeeping_s``) or 'events' (``spin_events``, ``done()`` checked at least every
    ``housekeeping_s``)."""
    if executor == 'events':
        spin_events(node, hot, done, longest_wait_s=housekeeping_s, deadline=deadline)
    elif executor == 'wait_set':
        spin_wait_set(node, hot, done, housekeeping_s=housekeeping_s, deadline=deadline)
    else:
        raise ValueError(f'hop_executor must be one of events, wait_set, got {executor!r}')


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


def _tick_if_due(now: float, hot: Sequence[Subscription], deadline: Deadline) -> bool:
    """At or past the deadline: take what came in first, then ``deadline.run(now)``; whether
    it was due."""
    if now < deadline.due_s():
        return False
    for sub in hot:
        drain(sub)
    deadline.run(now)
    return True


def drain(sub: Subscription) -> None:
    """Take and handle every message waiting on ``sub``."""
    while (msg := take(sub)) is not None:
        sub.callback(msg)
