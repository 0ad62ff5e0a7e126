"""The message contract of the graph: topic names and frames (from ``.topics``, which needs no
ROS), QoS, and how stamps are read and written."""

from __future__ import annotations

from builtin_interfaces.msg import Time
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from .simtime import split_stamp, stamp_ns_of
from .topics import (  # noqa: F401  (re-exported: the contract's names live in .topics)
    BODY_FRAME,
    CLOCK_TOPIC,
    COMMAND_NAME,
    COMMAND_TOPIC,
    MEASUREMENT_TOPIC,
    ODOM_TOPIC,
    STATE_TOPIC,
    WORLD_FRAME,
)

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


LINK_QOS_DEFAULTS = {'qos_reliability': 'reliable', 'qos_durability': 'transient_local',
                     'qos_depth': LINK_DEPTH}
LINK_QOS_DOCS = {
    'qos_reliability': "'reliable' or 'best_effort' (both the subscription and the publisher)",
    'qos_durability': "'transient_local' or 'volatile'",
    'qos_depth': 'history depth (keep last), an integer >= 1',
}


def link_qos(reliability: str, durability: str, depth: int) -> QoSProfile:
    """A keep-last profile from parameter values; ValueError with one line when wrong."""
    reliabilities = {'reliable': ReliabilityPolicy.RELIABLE,
                     'best_effort': ReliabilityPolicy.BEST_EFFORT}
    durabilities = {'transient_local': DurabilityPolicy.TRANSIENT_LOCAL,
                    'volatile': DurabilityPolicy.VOLATILE}
    if reliability not in reliabilities:
        raise ValueError(f"qos_reliability must be 'reliable' or 'best_effort', "
                         f'got {reliability!r}')
    if durability not in durabilities:
        raise ValueError(f"qos_durability must be 'transient_local' or 'volatile', "
                         f'got {durability!r}')
    if isinstance(depth, bool) or not isinstance(depth, int) or depth < 1:
        raise ValueError(f'qos_depth must be an integer >= 1, got {depth!r}')
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=depth,
                      reliability=reliabilities[reliability], durability=durabilities[durability])
