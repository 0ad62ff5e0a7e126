"""Signals as requests, for a node that must finish its work before it exits (the recorder).

rclpy's own handlers shut the context down on SIGINT/SIGTERM, after which nothing more can be
taken from DDS, and raise KeyboardInterrupt wherever the interpreter happens to be (possibly in
the middle of writing a chunk). A node that owns a file instead initialises rclpy with
``SignalHandlerOptions.NO`` and installs a StopRequest: the first signal asks it to finish, a
second one asks it to finish now.
"""

from __future__ import annotations

import signal
import time
from collections.abc import Sequence
from types import FrameType

import rclpy
from rclpy.duration import Duration
from rclpy.publisher import Publisher
from rclpy.signals import SignalHandlerOptions

from soaring_common.command_errors import note_interrupt

FLUSH_TIMEOUT_S = 10.0
"""How long a node that is done waits, in all, for its subscribers to acknowledge what it
published. A recorder starved of CPU can lag the run by a second or more; a dead subscriber is
unmatched within DDS's lease, and the graph's supervisor stops the run sooner."""


class StopRequest:
    """Counts SIGINT/SIGTERM; never raises from the handler."""

    def __init__(self, signals: tuple[int, ...] = (signal.SIGINT, signal.SIGTERM)) -> None:
        self.count = 0
        self.first_at: float | None = None
        for sig in signals:
            signal.signal(sig, self._handle)

    def _handle(self, signum: int, frame: FrameType | None) -> None:
        self.count += 1
        if self.first_at is None:
            self.first_at = time.monotonic()

    @property
    def requested(self) -> bool:
        """A signal has arrived: finish what is in flight, then exit."""
        return self.count > 0

    @property
    def urgent(self) -> bool:
        """A second signal has arrived: exit now."""
        return self.count > 1

    def seconds_since(self) -> float:
        """Seconds since the first signal (0 when none has arrived)."""
        return 0.0 if self.first_at is None else time.monotonic() - self.first_at

    @staticmethod
    def ignore_further(signals: tuple[int, ...] = (signal.SIGINT, signal.SIGTERM)) -> None:
        """Let nothing interrupt the final close of a file."""
        for sig in signals:
            signal.signal(sig, signal.SIG_IGN)


def init_with_stop_request(argv: Sequence[str]) -> StopRequest:
    """rclpy.init without rclpy's signal handlers; signals become a StopRequest instead."""
    rclpy.init(args=list(argv), signal_handler_options=SignalHandlerOptions.NO)
    return StopRequest()


def flush_publishers(publishers: Sequence[Publisher],
                     timeout_s: float = FLUSH_TIMEOUT_S) -> list[str]:
    """Wait, ``timeout_s`` in all, until every matched reliable subscriber (the recorder above
    all) has acknowledged what was published: samples still unacknowledged when a process exits
    are lost. Returns the topics not acknowledged in time (for the caller to warn of)."""
    deadline = time.monotonic() + timeout_s
    late = []
    for pub in publishers:
        left_s = max(deadline - time.monotonic(), 0.0)
        if not pub.wait_for_all_acked(Duration(nanoseconds=int(left_s * 1e9))):
            late.append(pub.topic_name)
    return late


def interrupt_on_signals() -> None:
    """SIGINT and SIGTERM raise KeyboardInterrupt in a command, so it stops cleanly (nodes
    stopped, bags closed, finished work kept), even when started with SIGINT ignored, as a
    background job of a script is."""
    def handler(signum: int, frame: FrameType | None) -> None:
        note_interrupt(signum)
        raise KeyboardInterrupt

    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, handler)
