"""DDS stays on loopback: with ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST a node joins no
multicast group (Fast DDS's discovery group 239.255.0.1), while with SUBNET it does."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from soaring_sim.graph.launcher import ros_environment

pytestmark = pytest.mark.graph
DISCOVERY_GROUP_HEX = '0100FFEF'
"""239.255.0.1 as /proc/net/igmp prints it (little-endian hex)."""
PROBE = ('import rclpy, time; rclpy.init(); n = rclpy.create_node("loopback_probe"); '
         'time.sleep(1.5); print(open("/proc/net/igmp").read())')


def _groups_joined_by_a_node(discovery_range: str) -> str:
    env = dict(os.environ, ROS_AUTOMATIC_DISCOVERY_RANGE=discovery_range)
    result = subprocess.run([sys.executable, '-c', PROBE], capture_output=True, text=True,
                            timeout=30, env=env)
    assert result.returncode == 0, result.stderr
    return result.stdout


@pytest.mark.skipif(not Path('/proc/net/igmp').exists(), reason='needs /proc/net/igmp')
def test_localhost_range_joins_no_multicast_group(ros_domain: int) -> None:
    assert DISCOVERY_GROUP_HEX not in _groups_joined_by_a_node('LOCALHOST')
    # The check can see a join: the same node on the subnet range joins the discovery group.
    assert DISCOVERY_GROUP_HEX in _groups_joined_by_a_node('SUBNET')


def test_graph_environment_defaults_to_loopback_and_keeps_the_domain() -> None:
    env = ros_environment({'ROS_DOMAIN_ID': '17'})
    assert env['ROS_AUTOMATIC_DISCOVERY_RANGE'] == 'LOCALHOST'
    assert env['ROS_DOMAIN_ID'] == '17'
    assert ros_environment({'ROS_AUTOMATIC_DISCOVERY_RANGE': 'SUBNET'})[
        'ROS_AUTOMATIC_DISCOVERY_RANGE'] == 'SUBNET'
