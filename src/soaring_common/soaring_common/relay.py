"""The shape of the sensor and the ESC: one JointState in, one JointState out per message, and
an exit once the upstream publisher has left the graph.

Both topics are remappable as usual (``--ros-args -r /sensor/measurement:=/uav/J``) and the QoS
of both is set by the parameters ``qos_reliability``, ``qos_durability`` and ``qos_depth``
(defaults: the project's reliable, transient-local links of depth 10,000); how the input is
served, by ``hop_executor``, ``hop_qos`` and ``hop_input`` (soaring_common.hop)."""

from __future__ import annotations

import gc
import sys
from collections.abc import Callable, Iterable

import rclpy
from rclpy.node import Node
from sensor_msgs.msg import JointState

from .contract import LINK_QOS_SETTINGS, link_qos
from .hop import HOP_SETTINGS, InputMessage, input_callback, input_qos
from .params import EXIT_INTERRUPTED, declare_settings, exit_on_help, fail
from .settings import Setting
from .settings_report import report_settings
from .signals import flush_publishers, init_with_stop_request
from .spin import spin_hop

RELAY_SETTINGS = (*LINK_QOS_SETTINGS.values(), *HOP_SETTINGS.values())
"""What every relay declares beside its own settings."""


class RelayNode(Node):
    """Answers every message of ``input_topic`` with ``respond(msg)`` on ``output_topic``, and
    reports its own ``settings`` (not the relay's) on /run/settings as ``role``."""

    def __init__(self, name: str, *, input_topic: str, output_topic: str,
                 settings: Iterable[Setting], role: str) -> None:
        super().__init__(name)
        own = tuple(settings)
        self.parameters = declare_settings(self, [*own, *RELAY_SETTINGS])
        self.settings_report = report_settings(
            self, role, {s.name: self.parameters[s.name] for s in own})
        qos = link_qos(str(self.parameters['qos_reliability']),
                       str(self.parameters['qos_durability']), self.parameters['qos_depth'])
        self.hop_executor = str(self.parameters['hop_executor'])
        self.pub = self.create_publisher(JointState, output_topic, qos)
        callback, raw = input_callback(str(self.parameters['hop_input']), self._on_input)
        self.sub = self.create_subscription(JointState, input_topic, callback,
                                            input_qos(str(self.parameters['hop_qos']), qos),
                                            raw=raw)
        self.seen_upstream = False
        self.done = False
        self.create_timer(0.2, self._watch_upstream)

    def respond(self, msg: InputMessage) -> JointState | bytes:
        """The answer to one input message (a message, or one serialized by soaring_common.wire)."""
        raise NotImplementedError

    def farewell(self) -> str:
        """What the node logs when it leaves."""
        return 'upstream gone; exiting'

    def _on_input(self, msg: InputMessage) -> None:
        self.seen_upstream = True
        self.pub.publish(self.respond(msg))

    def _watch_upstream(self) -> None:
        if self.seen_upstream and self.count_publishers(self.sub.topic_name) == 0:
            self.done = True


def run_relay(make_node: Callable[[], RelayNode], name: str, settings: Iterable[Setting],
              summary: str, argv: list[str] | None = None) -> None:
    """Process main of a relay: ``--help`` lists ``settings``; refuse bad parameters, serve
    until upstream leaves or a signal."""
    argv = argv if argv is not None else sys.argv
    exit_on_help(name, argv, [*settings, *RELAY_SETTINGS], summary)
    stop = init_with_stop_request(argv)
    try:
        node = make_node()
    except (ValueError, TypeError) as exc:
        fail(name, f'bad parameter: {exc}')
    gc.freeze()  # what was set up stays out of the collector's full passes (soaring_common.spin)
    spin_hop(node.hop_executor, node, [node.sub], lambda: node.done or stop.requested)
    flush_publishers([node.pub])
    node.get_logger().info('interrupted; exiting' if stop.requested else node.farewell())
    node.destroy_node()
    rclpy.try_shutdown()
    if stop.requested:
        sys.exit(EXIT_INTERRUPTED)
