"""soaring_bag play: a real ros2-recorded bag republished over DDS to a subscriber here."""

from __future__ import annotations

import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import rclpy
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rosbags.rosbag2 import StoragePlugin, Writer
from std_msgs.msg import String

from conftest import FIXTURES
from soaring_sim.bag_io import TYPESTORE, reliable_qos
from soaring_sim.bagtools.messages import iter_raw
from soaring_sim.bagtools.play import make_plan

pytestmark = pytest.mark.graph
TALKER = FIXTURES / 'rosbag2' / 'talker'
needs_fixtures = pytest.mark.skipif(not TALKER.exists(), reason='shared fixtures not present')
PLAY = [sys.executable, '-m', 'soaring_sim.bagtools.cli', 'play']


class _Listener:
    """A subscriber in this process that notes each message and when the player sent it (the DDS
    source timestamp, in s): the player's timing, free of this process's own wake-up delays."""

    def __init__(self, topic: str) -> None:
        self.context = rclpy.Context()
        rclpy.init(context=self.context)
        self.node = Node('play_listener', context=self.context)
        self.received: list[tuple[float, str]] = []
        qos = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
        self.node.create_subscription(
            String, topic, self._note, qos)
        self.executor = rclpy.executors.SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)

    def _note(self, msg: String, info: dict[str, int]) -> None:
        self.received.append((info['source_timestamp'] / 1e9, msg.data))

    def spin_until(self, proc: subprocess.Popen[str], count: int, timeout_s: float) -> None:
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline and (len(self.received) < count
                                               or proc.poll() is None):
            self.executor.spin_once(timeout_sec=0.001)

    def close(self) -> None:
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)


def _play(*args: str) -> subprocess.Popen[str]:
    return subprocess.Popen([*PLAY, *args, '--wait-for-subscribers', '1'],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


@needs_fixtures
def test_talker_plays_its_ten_messages_in_order_with_recorded_gaps(ros_domain: int) -> None:
    recorded = [m for m in iter_raw([TALKER / 'talker.mcap'], topics={'/topic'})]
    listener = _Listener('/topic')
    proc = _play(str(TALKER), '--topics', '/topic')
    try:
        listener.spin_until(proc, 10, timeout_s=30)
    finally:
        listener.close()
        _, stderr = proc.communicate(timeout=10)
    assert proc.returncode == 0, stderr
    assert len(listener.received) == 10
    datas = [d for _, d in listener.received]
    assert datas == [f'Hello, world! {i}' for i in range(10)], datas
    got_gaps_s = np.diff([t for t, _ in listener.received])
    recorded_gaps_s = np.diff([m.log_time_ns for m in recorded]) / 1e9
    assert np.max(np.abs(got_gaps_s - recorded_gaps_s)) < 0.005, (got_gaps_s, recorded_gaps_s)


@needs_fixtures
def test_rate_remap_and_start_offset(ros_domain: int) -> None:
    recorded = [m for m in iter_raw([TALKER / 'talker.mcap'], topics={'/topic'})]
    offset_s = (recorded[4].log_time_ns - recorded[0].log_time_ns) / 1e9 - 0.01
    listener = _Listener('/chatter')
    proc = _play(str(TALKER), '--topics', '/topic', '--remap', '/topic:=/chatter', '--rate', '4',
                 '--start-offset', f'{offset_s + (recorded[0].log_time_ns - _start_ns()) / 1e9}')
    try:
        listener.spin_until(proc, 6, timeout_s=30)
    finally:
        listener.close()
        proc.communicate(timeout=10)
    assert [d for _, d in listener.received] == [f'Hello, world! {i}' for i in range(4, 10)]
    got_gaps_s = np.diff([t for t, _ in listener.received])
    recorded_gaps_s = np.diff([m.log_time_ns for m in recorded[4:]]) / 1e9 / 4
    assert np.max(np.abs(got_gaps_s - recorded_gaps_s)) < 0.005


def _start_ns() -> int:
    from soaring_sim.bagtools.inspect import summarize
    return summarize(TALKER).start_ns


def test_unknown_types_are_named_and_the_rest_plays(tmp_path: Path, ros_domain: int) -> None:
    bag = tmp_path / 'mixed'
    writer = Writer(bag, version=9, storage_plugin=StoragePlugin.MCAP)
    writer.open()
    qos = [reliable_qos(depth=10, transient_local=False)]
    known = writer.add_connection('/words', 'std_msgs/msg/String', typestore=TYPESTORE,
                                  offered_qos_profiles=qos)
    alien = writer.add_connection('/alien', 'alien_msgs/msg/Thing', msgdef='int32 value\n',
                                  rihs01='RIHS01_' + '1' * 64, offered_qos_profiles=qos)
    string = TYPESTORE.types['std_msgs/msg/String']
    for i in range(3):
        stamp = 1_000_000_000 + i * 50_000_000
        writer.write(known, stamp,
                     TYPESTORE.serialize_cdr(string(data=f'w{i}'), string.__msgtype__))
        writer.write(alien, stamp, b'\x00\x01\x00\x00\x07\x00\x00\x00')
    writer.close()
    plan = make_plan(bag)
    assert plan.unknown_types == {'/alien': 'alien_msgs/msg/Thing'}
    listener = _Listener('/words')
    proc = _play(str(bag))
    try:
        listener.spin_until(proc, 3, timeout_s=30)
    finally:
        listener.close()
        _, stderr = proc.communicate(timeout=10)
    assert proc.returncode == 0, stderr
    assert 'alien_msgs/msg/Thing' in stderr and '/alien' in stderr
    assert [d for _, d in listener.received] == ['w0', 'w1', 'w2']


@needs_fixtures
@pytest.mark.parametrize('args, reason', [
    (['--rate', '0'], '--rate'),
    (['--rate', 'nan'], '--rate'),
    (['--topics', '/nope'], 'not in the bag'),
    (['--remap', 'topic'], '--remap'),
    (['--start-offset', '-1'], '--start-offset'),
])
def test_bad_play_options_get_one_line(args: list[str], reason: str, ros_domain: int) -> None:
    result = subprocess.run([*PLAY, str(TALKER), *args], capture_output=True, text=True,
                            timeout=30)
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and reason in lines[0], result.stderr


@needs_fixtures
def test_a_bag_of_only_unknown_types_says_so(ros_domain: int) -> None:
    result = subprocess.run([*PLAY, str(FIXTURES / 'rosbag2' / 'cdr_test')],
                            capture_output=True, text=True, timeout=30)
    assert result.returncode == 1
    assert 'test_msgs/msg/Arrays' in result.stderr and 'nothing to play' in result.stderr
