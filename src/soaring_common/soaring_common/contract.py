"""The message contract of the graph: topic names, QoS, and how stamps are read and written."""

from __future__ import annotations

from builtin_interfaces.msg import Time
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from .simtime import split_stamp, stamp_ns_of

CLOCK_TOPIC = '/clock'
STATE_TOPIC = '/bird/state'
ODOM_TOPIC = '/bird/odom'
MEASUREMENT_TOPIC = '/sensor/measurement'
COMMAND_TOPIC = '/esc/command'
COMMAND_NAME = 'C_L'
"""/esc/command is a JointState with name [C_L] and velocity [dC_L/dt in 1/s]."""

LINK_DEPTH = 10000
LINK_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_LAST,
    depth=LINK_DEPTH,
    reliability=ReliabilityPolicy.RELIABLE,
    durability=DurabilityPolicy.TRANSIENT_LOCAL,
)
"""QoS of every link: reliable, and transient-local so that a node or recorder that joins late
still gets the run from its first message (volatile subscribers such as Foxglove still match)."""


def time_msg(stamp_ns: int) -> Time:
    """builtin_interfaces/Time of a nanosecond stamp."""
    sec, nanosec = split_stamp(stamp_ns)
    return Time(sec=sec, nanosec=nanosec)


__all__ = ['stamp_ns_of', 'time_msg']
