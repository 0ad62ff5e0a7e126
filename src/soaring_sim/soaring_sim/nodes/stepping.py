"""What a driver of the dynamics node may call and read: the ``Stepping`` interface.

The dynamics node (dynamics_node.py) publishes states and steps its vehicle; a driver
(lockstep_driver.py, realtime_driver.py) decides when. A driver sees the node only through
``Stepping`` and says that the run is over through its own ``finished`` flag; it never sets
the node's state.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any, Protocol

from rclpy.node import Node
from rclpy.publisher import Publisher

from soaring_common.hop import InputMessage
from soaring_sim.nodes.messages import Command

Outgoing = list[tuple[Publisher, Any]]
"""Messages to publish in order, each with its publisher."""


@dataclass(frozen=True, kw_only=True)
class NextState:
    """State k+1, already taken by the vehicle, before it is published."""

    reason: str | None
    """Why the climb ends at this state, or None."""
    new_lap: bool
    """The initial state again, after a climb that ended before run_for_s."""


class Stepping(Protocol):
    """The dynamics node as its driver sees it."""

    @property
    def stamp_ns(self) -> int:
        """Stamp of the state last published, ns."""

    @property
    def final(self) -> bool:
        """The state last published ends the run."""

    @property
    def starts_lap(self) -> bool:
        """The next ``prepare_next`` begins a new lap (the climb ended at the last state)."""

    @property
    def dt_s(self) -> float:
        """The vehicle's step, s."""

    @property
    def rate_hz(self) -> float:
        """Real time: steps per wall second."""

    @property
    def ros_node(self) -> Node:
        """The node to spin (its timers and services run while a driver waits)."""

    @property
    def hot_subscriptions(self) -> list[Any]:
        """The subscriptions on the loop's critical path (the command topics)."""

    @property
    def hop_executor(self) -> str:
        """How to wait for them (soaring_common.hop: 'events' or 'wait_set')."""

    @property
    def command_count(self) -> int:
        """How many command topics answer each state (the ESC's, and the guidance's in a
        flight of cycles)."""

    def finite_part(self, msg: InputMessage) -> Command:
        """A command message's part of the command, each channel 0 where it is not finite."""

    def prepare_next(self, command: Command) -> NextState:
        """Take the vehicle to state k+1 (a step with the command held, or a new lap)."""

    def next_outgoing(self) -> Outgoing:
        """The messages of the vehicle's present state as state k+1, /bird/state first."""

    def publish_next(self, nxt: NextState, outgoing: Iterable[tuple[Publisher, Any]] | None
                     = None) -> None:
        """Make ``nxt`` state k+1 and publish it (``outgoing``: its messages, if built)."""

    def send(self, outgoing: Iterable[tuple[Publisher, Any]]) -> None:
        """Publish messages in order."""
