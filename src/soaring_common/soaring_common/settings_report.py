"""Each node says what it flies with: one latched report on /run/settings
(``soaring_common.run_settings``), which the recorder records and writes into the bag."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from rclpy.node import Node
from rclpy.publisher import Publisher
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import String

from .run_settings import report_text
from .topics import SETTINGS_TOPIC

SETTINGS_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                          reliability=ReliabilityPolicy.RELIABLE,
                          durability=DurabilityPolicy.TRANSIENT_LOCAL)
"""Each publisher keeps its one report for any subscriber that joins later (the recorder)."""
RECORDER_SETTINGS_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=100,
                                   reliability=ReliabilityPolicy.RELIABLE,
                                   durability=DurabilityPolicy.TRANSIENT_LOCAL)
"""The recorder's subscription: every node's report."""


def report_settings(node: Node, role: str, settings: Mapping[str, Any]) -> Publisher:
    """Publish ``node``'s report once, latched; keep the returned publisher alive as long as
    the node (a destroyed publisher takes its report with it)."""
    publisher = node.create_publisher(String, SETTINGS_TOPIC, SETTINGS_QOS)
    publisher.publish(String(data=report_text(node.get_fully_qualified_name(), role, settings)))
    return publisher
