"""soaring bag play: real ros2-recorded bags (one of them split into five files) and the
project's own split run bag republished over DDS to a subscriber here."""

from __future__ import annotations

import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import rclpy
import yaml
from mcap.reader import make_reader
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rosbags.rosbag2 import StoragePlugin, Writer
from std_msgs.msg import String

from conftest import FIXTURES
from soaring_common.exit_codes import EXIT_BAD_INPUT
from soaring_sim.bags import play as play_module
from soaring_sim.bags.command import build_parser as cli_parser
from soaring_sim.bags.inspect import summarize
from soaring_sim.bags.messages import iter_raw, message_class
from soaring_sim.bags.play import build_parser, first_log_time_ns, make_plan
from soaring_sim.bags.run_bag import TYPESTORE, reliable_qos

pytestmark = pytest.mark.graph
TALKER = FIXTURES / 'rosbag2' / 'talker'
PLAY = [sys.executable, '-m', 'soaring_sim.bags.command', 'play']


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
    from soaring_sim.bags.inspect import summarize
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


def test_an_offset_past_the_end_of_the_bag_is_refused(ros_domain: int) -> None:
    """The talker bag's messages span 4.531 s (its metadata.yaml, typed here): an offset of
    100 s would publish nothing, so it is refused before playing."""
    result = subprocess.run([*PLAY, str(TALKER), '--start-offset', '100'], capture_output=True,
                            text=True, timeout=30)
    assert (result.returncode, result.stderr) == (
        EXIT_BAD_INPUT, 'soaring bag play: --start-offset 100 s is past the end of the bag: '
                        'its messages span 4.531 s\n')


def test_a_play_that_publishes_nothing_says_so(tmp_path: Path, ros_domain: int) -> None:
    """Inside the bag's span but after the last message of the one topic played (the talker's
    /parameter_events has none): nothing is published, and the command says so."""
    result = subprocess.run([*PLAY, str(TALKER), '--topics', '/parameter_events'],
                            capture_output=True, text=True, timeout=30)
    assert result.returncode == EXIT_BAD_INPUT, result.stderr
    assert result.stderr.strip().splitlines()[-1] == (
        'soaring bag play: published nothing: the topics played have no message at or after '
        '--start-offset 0 s')


def test_a_file_of_random_bytes_gets_the_line_bag_info_gives(tmp_path: Path,
                                                             ros_domain: int) -> None:
    """A bag whose metadata.yaml is sound but whose file is random bytes: play refuses it
    before playing, in bag info's words (one line for every reader, docs/bags.md)."""
    bag = tmp_path / 'random'
    shutil.copytree(TALKER, bag)
    (bag / 'talker.mcap').write_bytes(np.random.default_rng(5).bytes(5000))
    info = subprocess.run([*PLAY[:-1], 'info', str(bag)], capture_output=True, text=True,
                          timeout=30)
    played = subprocess.run([*PLAY, str(bag)], capture_output=True, text=True, timeout=30)
    line = f'cannot read {bag}/talker.mcap: it is not an MCAP file (no MCAP magic at its start)'
    assert (played.returncode, played.stderr) == (EXIT_BAD_INPUT,
                                                  f'soaring bag play: {line}\n')
    assert info.returncode == EXIT_BAD_INPUT and info.stderr.startswith(
        f'soaring bag info: {line}')


def test_a_bag_of_only_unknown_types_says_so(ros_domain: int) -> None:
    result = subprocess.run([*PLAY, str(FIXTURES / 'rosbag2' / 'cdr_test')],
                            capture_output=True, text=True, timeout=30)
    assert result.returncode == EXIT_BAD_INPUT == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert 'test_msgs/msg/Arrays' in lines[0] and 'nothing to play' in lines[0]


def _recorded(bag: Path) -> dict[str, list[tuple[int, bytes]]]:
    """Every message of every MCAP file of ``bag`` as (log time, bytes) per topic, read with the
    mcap reader alone (not the code under test)."""
    per_topic: dict[str, list[tuple[int, bytes]]] = {}
    for path in bag.glob('*.mcap'):
        with path.open('rb') as handle:
            for _, channel, message in make_reader(handle).iter_messages(log_time_order=False):
                per_topic.setdefault(channel.topic, []).append((message.log_time, message.data))
    return per_topic


def _statistics(bag: Path) -> tuple[dict[str, int], dict[str, str], int]:
    """Message count per topic summed over the files' MCAP statistics records, each topic's
    type, and the first log time of any file."""
    counts: dict[str, int] = {}
    types: dict[str, str] = {}
    first = []
    for path in bag.glob('*.mcap'):
        with path.open('rb') as handle:
            summary = make_reader(handle).get_summary()
        for channel_id, n in summary.statistics.channel_message_counts.items():
            channel = summary.channels[channel_id]
            counts[channel.topic] = counts.get(channel.topic, 0) + n
            types[channel.topic] = summary.schemas[channel.schema_id].name
        first.append(summary.statistics.message_start_time)
    return counts, types, min(first)


class _RawListener(_Listener):
    """Raw subscriptions to several topics here; notes (DDS source timestamp in ns, topic, bytes)
    of every message, deep enough (KEEP_LAST 20,000) to lose nothing of a burst (spin_until and
    close as _Listener's)."""

    def __init__(self, topics: dict[str, type]) -> None:
        self.context = rclpy.Context()
        rclpy.init(context=self.context)
        self.node = Node('split_listener', context=self.context)
        self.received: list[tuple[int, str, bytes]] = []
        qos = QoSProfile(depth=20000, reliability=ReliabilityPolicy.RELIABLE)
        for topic, msg_type in topics.items():
            self.node.create_subscription(msg_type, topic, self._noter(topic), qos, raw=True)
        self.executor = rclpy.executors.SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)

    def _noter(self, topic: str):
        def note(data: bytes, info: dict[str, int]) -> None:
            self.received.append((info['source_timestamp'], topic, bytes(data)))
        return note


WBAG = FIXTURES / 'rosbag2' / 'wbag'
SPLIT_RUN = FIXTURES / 'soaring' / 'split_run'


def test_the_fixtures_are_split_bags_and_wbag_metadata_starts_late() -> None:
    """What the next test relies on: several files, and wbag's metadata.yaml naming the start of
    its last file (2623 ns) while its files begin at 1000 ns."""
    assert len(list(WBAG.glob('*.mcap'))) == 5 and len(list(SPLIT_RUN.glob('*.mcap'))) == 4
    meta = yaml.safe_load((WBAG / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    assert meta['starting_time']['nanoseconds_since_epoch'] == 2623
    counts, _, first = _statistics(WBAG)
    assert first == 1000 and sum(counts.values()) == 6074
    assert counts['HHH'] == 726 and counts['AAA'] == 804


@pytest.mark.parametrize('bag, remaps', [
    (WBAG, {'AAA': '/a', 'BBB': '/b'}),  # two --remap options: both apply
    (SPLIT_RUN, {}),
], ids=['wbag', 'split_run'])
def test_a_split_bag_plays_every_message_in_log_time_order_with_its_gaps(
        bag: Path, remaps: dict[str, str], ros_domain: int) -> None:
    counts, types, _ = _statistics(bag)
    recorded = _recorded(bag)
    assert {t: len(m) for t, m in recorded.items()} == counts
    published = {t: remaps.get(t, t if t.startswith('/') else f'/{t}') for t in counts}
    # DDS may pad a CDR payload to a multiple of 4 bytes: match payloads without trailing zeros
    log_time = {(published[t], data.rstrip(b'\0')): stamp for t, msgs in recorded.items()
                for stamp, data in msgs}
    assert len(log_time) == sum(counts.values()), 'payloads must be unique to match them'
    listener = _RawListener({published[t]: message_class(types[t]) for t in counts})
    remap_args = [a for old, new in remaps.items() for a in ('--remap', f'{old}:={new}')]
    proc = _play(str(bag), *remap_args)
    try:
        listener.spin_until(proc, sum(counts.values()), timeout_s=90)
    finally:
        listener.close()
        _, stderr = proc.communicate(timeout=10)
    assert proc.returncode == 0, stderr
    got: dict[str, int] = {}
    for _, topic, _ in listener.received:
        got[topic] = got.get(topic, 0) + 1
    assert got == {published[t]: n for t, n in counts.items()}, stderr
    in_send_order = sorted(listener.received, key=lambda r: r[0])
    stamps = np.array([log_time[(topic, data.rstrip(b'\0'))] for _, topic, data in in_send_order])
    assert np.all(np.diff(stamps) >= 0), 'not played in log-time order'
    sent_s = np.array([r[0] for r in in_send_order]) / 1e9
    lateness_s = (sent_s - sent_s[0]) - (stamps - stamps[0]) / 1e9
    assert lateness_s.min() > -0.002, 'a message went out before its recorded time'
    if (stamps[-1] - stamps[0]) / 1e9 > 1.0:
        # a bag that lasts (2.82 s): its gaps are kept; (wbag's 6,074 messages lie within 2 us,
        # so it is one burst, sent as fast as the player can publish)
        assert np.median(lateness_s) < 0.01 and lateness_s.max() < 0.25, lateness_s.max()


def test_repeated_remap_and_topics_options_add_up() -> None:
    args = build_parser().parse_args([str(WBAG), '--topics', 'AAA', '--topics', 'BBB', 'CCC',
                                      '--remap', 'AAA:=/a', '--remap', 'BBB:=/b'])
    assert args.topics == ['AAA', 'BBB', 'CCC'] and args.remap == ['AAA:=/a', 'BBB:=/b']
    plan = make_plan(args.bag, topics=args.topics, remaps=args.remap)
    assert plan.remap == {'AAA': '/a', 'BBB': '/b', 'CCC': 'CCC'}
    via_cli = cli_parser().parse_args(['play', str(WBAG), '--remap', 'AAA:=/a',
                                       '--remap', 'BBB:=/b'])
    assert via_cli.remap == ['AAA:=/a', 'BBB:=/b']


def test_the_start_offset_counts_from_the_files_first_message() -> None:
    summary = summarize(WBAG)
    assert summary.start_ns == 2623  # what metadata.yaml says
    assert first_log_time_ns(summary) == _statistics(WBAG)[2] == 1000


def test_a_file_damaged_mid_play_is_refused_with_exit_2(tmp_path: Path, ros_domain: int) -> None:
    bag = tmp_path / 'cut'
    shutil.copytree(SPLIT_RUN, bag)
    last = bag / 'split_run_3.mcap'
    with last.open('rb') as handle:  # cut the last file in the middle of its last chunk
        chunk = make_reader(handle).get_summary().chunk_indexes[-1]
    last.write_bytes(last.read_bytes()[: chunk.chunk_start_offset + chunk.chunk_length // 2])
    result = subprocess.run([*PLAY, str(bag), '--rate', '50'], capture_output=True, text=True,
                            timeout=60)
    assert result.returncode == EXIT_BAD_INPUT, result.stderr
    assert 'split_run_3.mcap' in result.stderr.strip().splitlines()[-1], result.stderr


def test_a_sample_refused_by_a_full_history_is_retried_not_dropped(
        monkeypatch: pytest.MonkeyPatch) -> None:
    class FullForAWhile:
        topic_name = '/burst'

        def __init__(self) -> None:
            self.refusals, self.published = 3, []

        def publish(self, data: bytes) -> None:
            if self.refusals:
                self.refusals -= 1
                raise play_module.RCLError('Failed to publish: cannot publish data')
            self.published.append(data)

    class NoStop:
        requested = False

    pub = FullForAWhile()
    play_module._publish(pub, b'x', NoStop())
    assert pub.published == [b'x'] and pub.refusals == 0
    monkeypatch.setattr(play_module, 'PUBLISH_RETRY_S', 0.05)
    pub = FullForAWhile()
    pub.refusals = 10**9
    with pytest.raises(play_module.SubscribersTooSlow, match='/burst'):
        play_module._publish(pub, b'y', NoStop())
