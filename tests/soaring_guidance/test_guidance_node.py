"""The guidance node as its own process, fed states by this test over DDS: each state answered
by the law's command for it, NaN states held, bad settings refused in one line."""

from __future__ import annotations

import math
import subprocess
import sys
import time

import pytest
import rclpy
from rclpy.node import Node
from sensor_msgs.msg import JointState

from soaring_common.contract import GUIDANCE_TOPIC, LINK_QOS, STATE_TOPIC, stamp_ns_of, time_msg
from soaring_guidance.law import Guide, default_settings, guidance_params

pytestmark = pytest.mark.graph

NAMES = ('n', 'z', 'gamma', 'x', 'V_a', 'phi', 'psi')
"""A state's names in an order of this test's own: the node reads them by name."""


def _state(stamp_ns: int, values: dict[str, float]) -> JointState:
    msg = JointState()
    msg.header.stamp = time_msg(stamp_ns)
    msg.name = list(NAMES)
    msg.position = [values.get(name, 0.0) for name in NAMES]
    return msg


def test_each_state_is_answered_by_the_laws_command(ros_domain: int) -> None:
    node_process = subprocess.Popen(
        [sys.executable, '-m', 'soaring_guidance.guidance_node', '--ros-args',
         '-p', 'pullup_heading_deg:=25.0', '-p', 'phi_max_deg:=70.0',
         '-p', 'roll_rate_max_degps:=80.0'],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    context = rclpy.Context()
    rclpy.init(context=context)
    answers: dict[int, JointState] = {}
    feed = [(k * 10_000_000, {'psi': math.radians(-40.0 + 8.0 * k), 'phi': 0.3, 'z': 1.4,
                              'V_a': 20.0, 'gamma': 0.01 * k, 'n': 2.1}) for k in range(11)]
    feed.append((110_000_000, {'psi': math.nan, 'phi': 0.3, 'z': 1.4, 'V_a': 20.0,
                              'gamma': 0.0, 'n': 2.1}))
    try:
        node = Node('guidance_test_feeder', context=context)
        pub = node.create_publisher(JointState, STATE_TOPIC, LINK_QOS)
        node.create_subscription(JointState, GUIDANCE_TOPIC,
                                 lambda msg: answers.__setitem__(stamp_ns_of(msg.header.stamp),
                                                                 msg), LINK_QOS)
        executor = rclpy.executors.SingleThreadedExecutor(context=context)
        executor.add_node(node)
        deadline = time.monotonic() + 20
        while pub.get_subscription_count() < 1 and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.05)
        for stamp_ns, values in feed:
            pub.publish(_state(stamp_ns, values))
        while len(answers) < len(feed) and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.1)
        node.destroy_node()
    finally:
        rclpy.try_shutdown(context=context)
    try:
        output, _ = node_process.communicate(timeout=10)
    finally:
        if node_process.poll() is None:
            node_process.kill()
    assert sorted(answers) == [stamp for stamp, _ in feed], output
    params = guidance_params(default_settings() | {'pullup_heading_deg': 25.0},
                             phi_max_deg=70.0, roll_rate_max_degps=80.0)
    guide = Guide(params, feed[0][1]['psi'])
    for stamp_ns, v in feed[:-1]:
        u, target = guide.command(stamp_ns / 1e9, v['psi'], v['phi'], v['z'], v['V_a'],
                                  v['gamma'], v['n'])
        msg = answers[stamp_ns]
        assert list(msg.name) == ['phi', 'phase', 'cycle']
        assert (msg.velocity[0], msg.position[0]) == (u, target)
        assert (msg.position[1], msg.position[2]) == (guide.phase, guide.cycle)
    assert guide.cycle == 1  # the lower turn reached 25 deg at 40 ms: a cycle began
    assert answers[110_000_000].velocity[0] == 0.0  # an unreadable state: the bank held
    assert node_process.returncode == 0, output
    assert '1 unreadable states were held' in output


@pytest.mark.parametrize('argument, named', [
    ('level_height_m:=0.5', 'level_height_m'),
    ('shape:=spiral', 'shape'),
    ('top_bank_deg:=120.0', 'top_bank_deg'),
])
def test_a_bad_setting_is_refused_in_one_line(argument: str, named: str) -> None:
    result = subprocess.run([sys.executable, '-m', 'soaring_guidance.guidance_node',
                             '--ros-args', '-p', argument], capture_output=True, text=True,
                            timeout=60)
    assert result.returncode == 2, result.stdout + result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and named in lines[0], result.stderr


def test_help_lists_every_setting_with_its_default() -> None:
    result = subprocess.run([sys.executable, '-m', 'soaring_guidance.guidance_node', '--help'],
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 0
    for name in default_settings():
        assert name in result.stdout, name
    assert 'phi_max_deg' in result.stdout and 'roll_rate_max_degps' in result.stdout
