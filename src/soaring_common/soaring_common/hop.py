"""How a node of the loop serves its input (the sensor's /bird/state, the ESC's
/sensor/measurement, the vehicle's /esc/command): the executor that spins it, the QoS of its
input subscription and whether it takes message objects or bytes.

Each is a switch that ``bench_graph --compare`` and ``bench_realtime --compare`` measure against
the defaults in interleaved rounds; the defaults are what measured fastest here (docs/speed.md's
"Speed" section has the figures).
The publishers keep the link QoS whatever is chosen, so the recorder's own reliable
subscription still records every message.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.serialization import deserialize_message
from sensor_msgs.msg import JointState

from .settings import Setting
from .wire import JointStateReader, JointStateView

InputMessage = JointState | JointStateView
"""What an input callback gets: rclpy's message, or the same fields read from its bytes."""
EXECUTORS = ('events', 'wait_set')
HOP_QOS_CHOICES = ('link', 'best_effort')
INPUTS = ('message', 'raw')
HOP_SETTINGS: dict[str, Setting] = {s.name: s for s in (
    Setting(name='hop_executor', kind=str, default='events', choices=EXECUTORS,
            doc="what serves the input: events (rclpy's experimental EventsExecutor) or "
                'wait_set (one persistent rcl wait set, soaring_common.spin)'),
    Setting(name='hop_qos', kind=str, default='link', choices=HOP_QOS_CHOICES,
            doc='QoS of the input subscription: link (the link QoS) or best_effort (best '
                'effort, volatile, depth 1; publishers keep the link QoS)'),
    Setting(name='hop_input', kind=str, default='raw', choices=INPUTS,
            doc="how the input is taken: message (rclpy's message object) or raw (its bytes, "
                'read by soaring_common.wire.JointStateReader)'),
)}

BEST_EFFORT_HOP = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                             reliability=ReliabilityPolicy.BEST_EFFORT,
                             durability=DurabilityPolicy.VOLATILE)
"""A reliable, transient-local publisher matches it; in lockstep one message is in flight."""


def input_qos(hop_qos: str, link: QoSProfile) -> QoSProfile:
    """The input subscription's QoS for a ``hop_qos`` choice ('link': ``link`` itself)."""
    return BEST_EFFORT_HOP if HOP_SETTINGS['hop_qos'].check(hop_qos) == 'best_effort' else link


def input_callback(hop_input: str,
                   handle: Callable[[Any], None]) -> tuple[Callable[[Any], None], bool]:
    """(callback, raw) of a JointState input subscription for a ``hop_input`` choice:
    ``handle`` gets the message, or for 'raw' a JointStateView with the same fields (bytes
    the reader cannot read are deserialized by rclpy)."""
    if HOP_SETTINGS['hop_input'].check(hop_input) == 'message':
        return handle, False
    reader = JointStateReader()

    def on_bytes(data: bytes) -> None:
        view = reader.read(data)
        handle(view if view is not None else deserialize_message(data, JointState))
    return on_bytes, True

