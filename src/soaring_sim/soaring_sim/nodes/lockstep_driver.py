"""Lockstep: state k is published, and step k is integrated only once the command stamped with
state k's time arrives on /esc/command, so a run is deterministic.

The vehicle exits when the climb ends (after the command answering the last state), or with a
one-line reason when its controller goes silent for ``command_timeout_s``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from soaring_common.hop import InputMessage
from soaring_common.signals import StopRequest
from soaring_common.spin import spin_until

if TYPE_CHECKING:
    from soaring_sim.nodes.dynamics_node import DynamicsNode


class LockstepDriver:
    """Integrates step k when the command answering state k arrives; ignores other stamps."""

    def __init__(self, node: DynamicsNode) -> None:
        self.node = node

    def on_command(self, stamp_ns: int, msg: InputMessage, now_s: float) -> None:
        node = self.node
        if stamp_ns != node.stamp_ns:
            return
        if node.final:
            node.done = True
            return
        node.advance(node.prepare_next(node.finite_command(msg)))

    def run(self, stop: StopRequest) -> None:
        """Serve commands until the run is done, fails or is stopped."""
        node = self.node
        spin_until(node, [node.command_sub],
                   lambda: node.done or node.error is not None or stop.requested,
                   executor=node.hop_executor)

    def published(self, stamp_ns: int) -> None:
        """Nothing to time: lockstep waits for every command."""

    def publish_trailing(self) -> None:
        """Nothing is held back: each state's messages go out together."""

    def report(self) -> dict[str, object]:
        """Nothing beyond the node's own figures."""
        return {}
