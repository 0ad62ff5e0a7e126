"""The recorder: raw subscriptions to the run's topics, written to an MCAP rosbag2 bag.

What is stored is the serialized message exactly as it crossed DDS, timestamped with the
message's own stamp (simulation time). The run's settings are learned from the nodes that fly
it: each reports its own on the latched /run/settings (recorded, stamped 0), and the recorder
writes their union into custom_data['soaring.run'] (``bags.run_meta``), naming what no node
reported; it keeps no settings of its own but the bag's. The vehicle's /run/end says how the run
ended (recorded, stamped with the last state's time).
The bag is closed (metadata.yaml written) once every publisher it was recording has left the
graph. Ctrl-C or SIGTERM asks it to finish: it goes on taking what is in flight until its
publishers are gone (at most DRAIN_MAX_S), so an interrupted run loses nothing it published; a
second signal closes the bag at once.
"""

from __future__ import annotations

import gc
import json
import sys
import time
from pathlib import Path
from typing import Any

import rclpy
from nav_msgs.msg import Odometry
from rclpy.node import Node
from rclpy.serialization import deserialize_message
from rclpy.signals import SignalHandlerOptions
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_msgs.msg import String

from soaring_common.contract import (
    CLOCK_TOPIC,
    COMMAND_TOPIC,
    END_TOPIC,
    GUIDANCE_TOPIC,
    INNER_LOOP_TOPIC,
    LINK_DEPTH,
    LINK_QOS,
    MEASUREMENT_TOPIC,
    ODOM_TOPIC,
    SETTINGS_TOPIC,
    STATE_TOPIC,
)
from soaring_common.node_set import loop_topics
from soaring_common.params import EXIT_INTERRUPTED, declare_settings, exit_on_help, fail
from soaring_common.run_settings import parse_report
from soaring_common.settings import Setting
from soaring_common.settings_report import RECORDER_SETTINGS_QOS, SETTINGS_QOS
from soaring_common.signals import StopRequest
from soaring_common.spin import spin_wait_set
from soaring_sim.bags.run_bag import (
    RUN_KEY,
    BagError,
    BagRecorder,
    cdr_leading_stamp_ns,
    reliable_qos,
)
from soaring_sim.bags.run_meta import run_metadata
from soaring_sim.core.config import CLIMB_SETTINGS

NODE_NAME = 'recorder'
TOPIC_TYPES = {
    CLOCK_TOPIC: (Clock, 'rosgraph_msgs/msg/Clock'),
    STATE_TOPIC: (JointState, 'sensor_msgs/msg/JointState'),
    ODOM_TOPIC: (Odometry, 'nav_msgs/msg/Odometry'),
    MEASUREMENT_TOPIC: (JointState, 'sensor_msgs/msg/JointState'),
    COMMAND_TOPIC: (JointState, 'sensor_msgs/msg/JointState'),
    GUIDANCE_TOPIC: (JointState, 'sensor_msgs/msg/JointState'),
}
"""The message type of every loop topic."""


def loop_topic_types(flight: str) -> dict[str, tuple[Any, str]]:
    """The links of a ``flight`` (soaring_common.node_set.loop_topics), each in the bag from
    the start, in the order the contract lists them."""
    wanted = set(loop_topics(flight))
    return {topic: kind for topic, kind in TOPIC_TYPES.items() if topic in wanted}

REPORT_TOPICS = {SETTINGS_TOPIC: (String, 'std_msgs/msg/String'),
                 END_TOPIC: (String, 'std_msgs/msg/String')}
"""The nodes' reports: what they fly with, and how the run ended."""
LATE_TOPICS = {INNER_LOOP_TOPIC: (JointState, 'sensor_msgs/msg/JointState')}
"""Topics only a vehicle with inner loops publishes (the JSBSim glider): subscribed once the
vehicle's report names such a vehicle (the link is transient-local, so its history from step 0
arrives then) and in the bag from their first message. An idle subscription from the start cost
the recorder enough, for a point-mass run at 5,000 steps/s, to fall hundreds of messages
behind."""
IDLE_BEFORE_CLOSE_S = 0.5
IDLE_AFTER_SIGNAL_S = 0.2
DRAIN_MAX_S = 2.0
CHUNK_PERIOD_S = 0.5
"""A chunk is closed and flushed this often, so a SIGKILL loses at most this much of the run."""
BATCH_S = 0.02
"""The recorder is off the lockstep critical path: it takes what has queued every 20 ms rather
than waking for each message, leaving the CPU to the loop."""


BAG_SETTINGS: dict[str, Setting] = {s.name: s for s in (
    Setting(name='bag_path', kind=str, default='', doc='directory of the new bag (required; '
            'must not exist)'),
    Setting(name='compression', kind=str, default='zstd', choices=('zstd', 'none'),
            doc="MCAP chunk compression (zstd: as ros2 bag record's zstd_fast preset)"),
    Setting(name='max_bag_size', kind=int, default=0, unit='bytes', low=0,
            doc='start a new MCAP file once the current one reaches this size, as ros2 bag '
                'record --max-bag-size (0: one file)'),
    Setting(name='max_bag_duration', kind=float, default=0.0, unit='s', low=0.0,
            doc='start a new MCAP file once the current one spans this much log (simulation) '
                'time, as ros2 bag record --max-bag-duration (0: no limit)'),
    CLIMB_SETTINGS['flight'],
)}
SETTINGS = tuple(BAG_SETTINGS.values())
SUMMARY = ('records the run\'s loop topics (five for a climb, six for a flight of cycles) and '
           'its nodes\' /run/settings and /run/end reports, raw, to a rosbag2 MCAP bag; the '
           'run\'s settings come from those reports')


def bag_options(values: dict[str, object]) -> dict[str, object]:
    """BagRecorder's keyword arguments from the recorder's bag parameters (each checked by its
    declaration when declared); ValueError when bag_path is missing."""
    if not values['bag_path']:
        raise ValueError('bag_path is required')
    return {'compress': values['compression'] == 'zstd',
            'max_bag_size_bytes': values['max_bag_size'],
            'max_bag_duration_ns': round(values['max_bag_duration'] * 1e9)}


class RecorderNode(Node):
    """Writes every message of its flight's loop topics (and /bird/inner_loop for a JSBSim
    vehicle) to the bag at ``bag_path``."""

    def __init__(self, stop: StopRequest) -> None:
        super().__init__(NODE_NAME)
        self.stop = stop
        values = declare_settings(self, SETTINGS)
        storage = bag_options(values)
        self.reports: list[dict[str, Any]] = []
        try:
            self.bag = BagRecorder(Path(str(self.get_parameter('bag_path').value)),
                                   {RUN_KEY: json.dumps(run_metadata([]))}, **storage)
        except BagError as exc:
            raise ValueError(str(exc)) from None
        self.subs = []
        self.topics = loop_topic_types(str(values['flight']))
        self.latest_stamp_ns = 0
        link = reliable_qos(depth=LINK_DEPTH, transient_local=True)
        for topic, (msg_type, type_name) in self.topics.items():
            self.bag.add_topic(topic, type_name, link)
            self.subs.append(self.create_subscription(
                msg_type, topic, self._writer_for(topic), LINK_QOS, raw=True))
        reports = reliable_qos(depth=SETTINGS_QOS.depth, transient_local=True)
        for topic, (msg_type, type_name) in REPORT_TOPICS.items():
            self.bag.add_topic(topic, type_name, reports)
            self.subs.append(self.create_subscription(
                msg_type, topic, self._report_writer_for(topic), RECORDER_SETTINGS_QOS,
                raw=True))
        self.link_qos = link
        self.resubscribe = False
        """A subscription was added: the spin loop must take it among its hot ones."""
        self.topics |= REPORT_TOPICS
        self.seen_publisher = False
        self.announced: set[str] = set()
        self.last_message = time.monotonic()
        self.publishers_left = 0
        self.finished = False
        self.create_timer(0.1, self.watch_publishers)
        self.create_timer(CHUNK_PERIOD_S, self.bag.flush_chunk)

    def _writer_for(self, topic: str):
        def write(data: bytes) -> None:
            self.last_message = time.monotonic()
            stamp = cdr_leading_stamp_ns(data)
            self.latest_stamp_ns = max(self.latest_stamp_ns, stamp)
            self.bag.write(topic, stamp, data)
        return write

    def _late_writer_for(self, topic: str, type_name: str, qos: Any):
        write_message = self._writer_for(topic)  # once, not a new closure per message

        def write(data: bytes) -> None:
            if topic not in self.bag.counts:
                self.bag.add_topic(topic, type_name, qos)
                self.topics[topic] = LATE_TOPICS[topic]
            write_message(data)
        return write

    def _report_writer_for(self, topic: str):
        def write(data: bytes) -> None:
            self.last_message = time.monotonic()
            # a settings report belongs to the start of the run, the end to its last state
            stamp = 0 if topic == SETTINGS_TOPIC else self.latest_stamp_ns
            self.bag.write(topic, stamp, data)
            if topic == SETTINGS_TOPIC:
                self.learn(deserialize_message(data, String).data)
        return write

    def learn(self, text: str) -> None:
        """Take one node's settings report into the bag's run settings."""
        try:
            self.reports.append(parse_report(text))
        except ValueError as exc:
            self.get_logger().warning(str(exc))
            return
        meta = run_metadata(self.reports)
        self.bag.set_custom_data(RUN_KEY, json.dumps(meta))
        if meta.get('vehicle', 'point_mass') != 'point_mass':
            self.subscribe_late()

    def subscribe_late(self) -> None:
        """Subscribe to LATE_TOPICS (once)."""
        for topic, (msg_type, type_name) in LATE_TOPICS.items():
            if any(sub.topic_name == topic for sub in self.subs):
                continue
            self.subs.append(self.create_subscription(
                msg_type, topic, self._late_writer_for(topic, type_name, self.link_qos),
                LINK_QOS, raw=True))
            self.resubscribe = True

    def watch_publishers(self) -> None:
        """Report each topic's first publisher; close once all are gone and all is quiet."""
        counts = {topic: self.count_publishers(topic) for topic in self.topics}
        for topic, count in counts.items():
            if count and topic not in self.announced:
                self.announced.add(topic)
                print(f'{NODE_NAME}: publisher seen on {topic}', flush=True)
        self.publishers_left = sum(counts.values())
        if self.publishers_left:
            self.seen_publisher = True
        elif self.seen_publisher and self.quiet_s() > IDLE_BEFORE_CLOSE_S:
            self.finished = True

    def quiet_s(self) -> float:
        """Seconds since the last message arrived."""
        return time.monotonic() - self.last_message

    def done(self) -> bool:
        """The run is over, or a signal asked to finish and what was in flight has arrived."""
        if self.finished or self.stop.urgent:
            return True
        if not self.stop.requested:
            return False
        drained = self.publishers_left == 0 and self.quiet_s() > IDLE_AFTER_SIGNAL_S
        return drained or self.stop.seconds_since() > DRAIN_MAX_S


def main(argv: list[str] | None = None) -> None:
    argv = argv if argv is not None else sys.argv
    exit_on_help(NODE_NAME, argv, SETTINGS, SUMMARY)
    rclpy.init(args=argv, signal_handler_options=SignalHandlerOptions.NO)
    stop = StopRequest()
    try:
        node = RecorderNode(stop)
    except ValueError as exc:
        fail(NODE_NAME, f'bad parameter: {exc}')
    print(f'{NODE_NAME}: ready', flush=True)
    gc.freeze()  # what was set up stays out of the collector's full passes (soaring_common.spin)
    try:
        while True:  # spun again, with its new subscription, when one was added
            spin_wait_set(node, list(node.subs), lambda: node.done() or node.resubscribe,
                          batch_s=BATCH_S)
            if node.done():
                break
            node.resubscribe = False
    finally:
        StopRequest.ignore_further()
        node.bag.close()
    code = EXIT_INTERRUPTED if stop.requested else 0
    counts = ', '.join(f'{topic} {n}' for topic, n in node.bag.counts.items())
    print(f'{NODE_NAME}: bag closed ({counts})', flush=True)
    rclpy.try_shutdown()
    sys.exit(code)


if __name__ == '__main__':
    main()
