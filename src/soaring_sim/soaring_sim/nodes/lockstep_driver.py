"""Lockstep: state k is published, and step k is integrated only once the commands stamped with
state k's time have arrived on every command topic of the flight (/esc/command, and
/guidance/command in a flight of cycles), joined into one command, so a run is deterministic.

The vehicle exits when the flight ends (after the commands answering the last state), or with a
one-line reason when its controllers go silent for ``command_timeout_s``.
"""

from __future__ import annotations

from collections.abc import Callable

from soaring_common.hop import InputMessage
from soaring_common.signals import StopRequest
from soaring_common.spin import spin_hop
from soaring_sim.nodes.messages import Command
from soaring_sim.nodes.stepping import Stepping


class LockstepDriver:
    """Integrates step k when every command topic has answered state k; ignores other stamps."""

    def __init__(self, node: Stepping) -> None:
        self.node = node
        self.finished = False
        """The commands answering the last state are in: the run is over."""
        self.parts: dict[int, Command] = {}
        """The answers to the state last published, by command topic."""

    def on_command(self, stamp_ns: int, index: int, msg: InputMessage, now_s: float) -> bool:
        """Take command topic ``index``'s answer; step once every topic has answered the state
        last published. Whether the message answered it."""
        node = self.node
        if stamp_ns != node.stamp_ns:
            return False
        self.parts[index] = node.finite_part(msg)
        if len(self.parts) < node.command_count:
            return True
        joined = Command(sum(p.u_CL_per_s for p in self.parts.values()),
                         sum(p.u_phi_radps for p in self.parts.values()))
        self.parts = {}
        if node.final:
            self.finished = True
            return True
        node.publish_next(node.prepare_next(joined))
        return True

    def run(self, stop: StopRequest, failed: Callable[[], bool]) -> None:
        """Serve commands until the run is over, ``failed()`` or is stopped."""
        node = self.node
        spin_hop(node.hop_executor, node.ros_node, node.hot_subscriptions,
                 lambda: self.finished or failed() or stop.requested)

    def publish_trailing(self) -> None:
        """Nothing is held back: each state's messages go out together."""

    def report(self) -> dict[str, object]:
        """Nothing beyond the node's own figures."""
        return {}
