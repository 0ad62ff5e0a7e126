"""The ESC node as its own process, fed by this test over DDS."""

from __future__ import annotations

import math
import subprocess
import sys
import time

import pytest
import rclpy
from rclpy.node import Node
from sensor_msgs.msg import JointState

from esc_controller.law import EscGains, lift_rate_command
from soaring_common.contract import (
    COMMAND_TOPIC,
    LINK_QOS,
    MEASUREMENT_TOPIC,
    stamp_ns_of,
    time_msg,
)

pytestmark = pytest.mark.graph


def _measurement(stamp_ns: int, value: float) -> JointState:
    msg = JointState()
    msg.header.stamp = time_msg(stamp_ns)
    msg.name = ['J_edot']
    msg.position = [value]
    return msg


def test_nan_measurement_never_becomes_a_nan_command(ros_domain: int) -> None:
    esc = subprocess.Popen([sys.executable, '-m', 'esc_controller.esc_node', '--ros-args',
                            '-p', 'omega_radps:=20.0', '-p', 'a1:=1.0', '-p', 'a2:=0.1'],
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    context = rclpy.Context()
    rclpy.init(context=context)
    commands: dict[int, float] = {}
    try:
        node = Node('esc_test_feeder', context=context)
        pub = node.create_publisher(JointState, MEASUREMENT_TOPIC, LINK_QOS)

        def on_command(msg: JointState) -> None:
            commands[stamp_ns_of(msg.header.stamp)] = msg.velocity[0]

        node.create_subscription(JointState, COMMAND_TOPIC, on_command, LINK_QOS)
        executor = rclpy.executors.SingleThreadedExecutor(context=context)
        executor.add_node(node)
        feed = [(10_000_000, 0.5), (20_000_000, math.nan), (30_000_000, math.inf),
                (40_000_000, -0.25)]
        for stamp_ns, value in feed:
            pub.publish(_measurement(stamp_ns, value))
        deadline = time.monotonic() + 15
        while len(commands) < len(feed) and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.1)
        assert sorted(commands) == [stamp for stamp, _ in feed]
        gains = EscGains(omega_radps=20.0, a1=1.0, a2=0.1)
        held = {10_000_000: 0.5, 20_000_000: 0.5, 30_000_000: 0.5, 40_000_000: -0.25}
        for stamp_ns, J in held.items():
            assert math.isfinite(commands[stamp_ns])
            assert commands[stamp_ns] == float(lift_rate_command(stamp_ns / 1e9, J, gains))
        node.destroy_node()
    finally:
        rclpy.try_shutdown(context=context)
    try:
        output, _ = esc.communicate(timeout=10)  # leaves by itself once its sensor is gone
    finally:
        if esc.poll() is None:
            esc.kill()
    assert esc.returncode == 0, output
    assert '2 non-finite measurements were held' in output


def test_help_lists_the_documented_defaults_and_ranges() -> None:
    """``esc_node --help`` prints the documented defaults (typed here from docs/nodes.md: the one
    tuning omega 10 rad/s, a1 0.05, a2 1; QoS depth 10,000) with each gain's range."""
    result = subprocess.run([sys.executable, '-m', 'esc_controller.esc_node', '--help'],
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stderr
    rows = {line.split('`')[1]: [cell.strip() for cell in line.split('|')[1:-1]]
            for line in result.stdout.splitlines() if line.startswith('| `')}
    assert rows['omega_radps'][1:4] == ['rad/s', '`10`', '> 0']
    assert rows['a1'][2:4] == ['`0.05`', '>= 0']
    assert rows['a2'][2:4] == ['`1`', '>= 0']
    assert rows['dither_phase_deg'][1:4] == ['deg', '`0`', 'in [-360, 360]']
    assert rows['qos_depth'][1:4] == ['messages', '`10000`', '>= 1']


def test_remapped_best_effort_esc_answers_a_vehicle_of_its_own(ros_domain: int) -> None:
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    esc = subprocess.Popen([sys.executable, '-m', 'esc_controller.esc_node', '--ros-args',
                            '-r', '/sensor/measurement:=/uav/edot',
                            '-r', '/esc/command:=/uav/cl_rate',
                            '-p', 'qos_reliability:=best_effort',
                            '-p', 'qos_durability:=volatile', '-p', 'qos_depth:=5'],
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    context = rclpy.Context()
    rclpy.init(context=context)
    commands: list[float] = []
    try:
        node = Node('uav_stand_in', context=context)
        qos = QoSProfile(depth=5, reliability=ReliabilityPolicy.BEST_EFFORT,
                         durability=DurabilityPolicy.VOLATILE)
        pub = node.create_publisher(JointState, '/uav/edot', qos)
        node.create_subscription(JointState, '/uav/cl_rate',
                                 lambda m: commands.append(m.velocity[0]), qos)
        executor = rclpy.executors.SingleThreadedExecutor(context=context)
        executor.add_node(node)
        deadline = time.monotonic() + 20
        while not commands and time.monotonic() < deadline:
            if pub.get_subscription_count():
                pub.publish(_measurement(5_000_000, 0.3))
            executor.spin_once(timeout_sec=0.05)
        assert commands, 'no command on the remapped topic'
        node.destroy_node()
    finally:
        rclpy.try_shutdown(context=context)
        esc.terminate()
        esc.communicate(timeout=10)


def test_bad_qos_parameter_is_refused_in_one_line() -> None:
    result = subprocess.run([sys.executable, '-m', 'esc_controller.esc_node', '--ros-args',
                             '-p', 'qos_reliability:=sometimes'],
                            capture_output=True, text=True, timeout=30)
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and 'qos_reliability' in lines[0], result.stderr
