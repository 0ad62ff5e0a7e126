"""What each node of a run reports on /run/settings, and the run's settings merged from the
reports (no ROS here: the recorder, the bag readers and the tests use it alike).

A report is one JSON object: ``{"node": "/dynamics", "role": "vehicle", "settings": {...}}``,
the node's fully qualified name, its part of the run (ROLES) and the values of the settings it
flies with (each node reads its own settings: the vehicle the plant's, the sensor the
objective and faults, the ESC its gains). A run's settings are the union of its reports; a
setting that no report gives is unknown, and a setting two reports give differently is a
conflict (both are named, never filled in with defaults).
"""

from __future__ import annotations

import json
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any

SETTINGS_MSGTYPE = 'std_msgs/msg/String'
ROLES = ('vehicle', 'sensor', 'esc', 'guidance')


def report_text(node: str, role: str, settings: Mapping[str, Any]) -> str:
    """The JSON text a node publishes on /run/settings."""
    if role not in ROLES:
        raise ValueError(f'unknown role {role!r} (known: {", ".join(ROLES)})')
    return json.dumps({'node': node, 'role': role, 'settings': dict(settings)}, sort_keys=True)


def parse_report(text: str) -> dict[str, Any]:
    """One report from its JSON text; ValueError with one line when it is not one."""
    try:
        report = json.loads(text)
    except json.JSONDecodeError as exc:
        raise ValueError(f'a /run/settings message is not JSON: {exc}') from None
    if not (isinstance(report, dict) and isinstance(report.get('settings'), dict)
            and report.get('role') in ROLES and isinstance(report.get('node'), str)):
        raise ValueError('a /run/settings message is not a {node, role, settings} report')
    return report


@dataclass(kw_only=True)
class RunSettings:
    """The settings a run's nodes reported: values, who gave each, and what is missing."""

    values: dict[str, Any] = field(default_factory=dict)
    sources: dict[str, str] = field(default_factory=dict)
    """setting -> the node that reported it"""
    nodes: dict[str, str] = field(default_factory=dict)
    """node -> its role"""
    conflicts: list[str] = field(default_factory=list)

    def unknown(self, names: Iterable[str]) -> list[str]:
        """The settings of ``names`` that no node reported."""
        return [n for n in names if n not in self.values]


def merge_reports(reports: Iterable[Mapping[str, Any]]) -> RunSettings:
    """The run's settings from its nodes' reports (a node that reports twice counts once, its
    last report winning)."""
    latest = {r['node']: r for r in reports}
    merged = RunSettings()
    for node, report in latest.items():
        merged.nodes[node] = report['role']
        for name, value in report['settings'].items():
            if name in merged.values and merged.values[name] != value:
                merged.conflicts.append(f'{name}: {merged.sources[name]} says '
                                        f'{merged.values[name]!r}, {node} says {value!r}')
                continue
            merged.values[name] = value
            merged.sources[name] = node
    return merged
