"""The message contract of the graph: topic names and frames (from ``.topics``, which needs no
ROS), QoS, and how stamps are read and written."""

from __future__ import annotations

from builtin_interfaces.msg import Time
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from .settings import Setting
from .simtime import split_stamp, stamp_ns_of
from .topics import (  # noqa: F401  (re-exported: the contract's names live in .topics)
    BODY_FRAME,
    CLOCK_TOPIC,
    COMMAND_NAME,
    COMMAND_TOPIC,
    END_TOPIC,
    GUIDANCE_NAMES,
    GUIDANCE_TOPIC,
    INNER_LOOP_TOPIC,
    MEASUREMENT_TOPIC,
    ODOM_TOPIC,
    ROLL_NAME,
    SEEKING_GUIDANCE_NAMES,
    SETTINGS_TOPIC,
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


_RELIABILITIES = {'reliable': ReliabilityPolicy.RELIABLE,
                  'best_effort': ReliabilityPolicy.BEST_EFFORT}
_DURABILITIES = {'transient_local': DurabilityPolicy.TRANSIENT_LOCAL,
                 'volatile': DurabilityPolicy.VOLATILE}
LINK_QOS_SETTINGS: dict[str, Setting] = {s.name: s for s in (
    Setting(name='qos_reliability', kind=str, default='reliable', choices=tuple(_RELIABILITIES),
            doc='reliability of both the subscription and the publisher'),
    Setting(name='qos_durability', kind=str, default='transient_local',
            choices=tuple(_DURABILITIES), doc='durability of both topics'),
    Setting(name='qos_depth', kind=int, default=LINK_DEPTH, unit='messages', low=1,
            doc='history depth (keep last)'),
)}


def link_qos(reliability: str, durability: str, depth: int) -> QoSProfile:
    """A keep-last profile from parameter values; ValueError with one line when wrong."""
    settings = LINK_QOS_SETTINGS
    reliability = settings['qos_reliability'].check(reliability)
    durability = settings['qos_durability'].check(durability)
    depth = settings['qos_depth'].check(depth)
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=depth,
                      reliability=_RELIABILITIES[reliability],
                      durability=_DURABILITIES[durability])
