"""Lockstep: state k is published, and step k is integrated only once the command stamped with
state k's time arrives on /esc/command, so a run is deterministic.

The vehicle exits when the climb ends (after the command answering the last state), or with a
one-line reason when its controller goes silent for ``command_timeout_s``.
"""

from __future__ import annotations

from collections.abc import Callable

from soaring_common.hop import InputMessage
from soaring_common.signals import StopRequest
from soaring_common.spin import spin_hop
from soaring_sim.nodes.stepping import Stepping


class LockstepDriver:
    """Integrates step k when the command answering state k arrives; ignores other stamps."""

    def __init__(self, node: Stepping) -> None:
        self.node = node
        self.finished = False
        """The command answering the last state is in: the run is over."""

    def on_command(self, stamp_ns: int, msg: InputMessage, now_s: float) -> bool:
        """Step on the command answering the state last published; whether it did answer it."""
        node = self.node
        if stamp_ns != node.stamp_ns:
            return False
        if node.final:
            self.finished = True
            return True
        node.publish_next(node.prepare_next(node.finite_command(msg)))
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
