"""The QoS a topic was offered with, as recorded in a bag, turned into an rclpy QoSProfile."""

from __future__ import annotations

from typing import Any

import yaml
from rclpy.qos import (
    DurabilityPolicy,
    HistoryPolicy,
    LivelinessPolicy,
    QoSProfile,
    ReliabilityPolicy,
)

DEFAULT_DEPTH = 10
"""Depth used when the recorded profile says 0 or has no KEEP_LAST depth (as ros2 bag does)."""


def recorded_profiles(offered: Any) -> list[dict[str, Any]]:
    """The recorded offered_qos_profiles as a list of dicts (older bags store a YAML string)."""
    if offered is None or offered == '':
        return []
    if isinstance(offered, str):
        offered = yaml.safe_load(offered)
    if isinstance(offered, dict):
        offered = [offered]
    return [p for p in offered or [] if isinstance(p, dict)]


def playback_qos(offered: Any) -> QoSProfile:
    """A profile matching what the recorded publisher offered (its first profile).

    History is not part of QoS matching, so the player chooses it: a reliable volatile topic is
    played with KEEP_ALL, so that a burst of messages (a bag records many at one instant) never
    overwrites one a subscriber has not acknowledged yet; otherwise keep-last with the recorded
    depth (for a transient-local topic that is what a late subscriber gets).
    """
    profiles = recorded_profiles(offered)
    profile = profiles[0] if profiles else {}
    depth = int(profile.get('depth') or 0) or DEFAULT_DEPTH
    reliability = _enum(ReliabilityPolicy, profile.get('reliability'),
                        ReliabilityPolicy.RELIABLE)
    durability = _enum(DurabilityPolicy, profile.get('durability'), DurabilityPolicy.VOLATILE)
    keep_all = (reliability == ReliabilityPolicy.RELIABLE
                and durability == DurabilityPolicy.VOLATILE)
    return QoSProfile(
        history=HistoryPolicy.KEEP_ALL if keep_all else HistoryPolicy.KEEP_LAST, depth=depth,
        reliability=reliability, durability=durability,
        liveliness=_enum(LivelinessPolicy, profile.get('liveliness'), LivelinessPolicy.AUTOMATIC),
    )


def _enum(kind: Any, value: Any, default: Any) -> Any:
    """A policy from its recorded number or name; SYSTEM_DEFAULT/UNKNOWN fall back to default."""
    try:
        policy = kind(int(value)) if not isinstance(value, str) else kind[value.upper()]
    except (KeyError, ValueError, TypeError):
        return default
    return default if policy.name in ('SYSTEM_DEFAULT', 'UNKNOWN', 'BEST_AVAILABLE') else policy
