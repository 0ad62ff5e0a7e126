"""The recorder: raw subscriptions to the run's topics, written to an MCAP rosbag2 bag.

What is stored is the serialized message exactly as it crossed DDS, timestamped with the
message's own stamp (simulation time). The run's settings go into custom_data['soaring.run'].
The bag is closed (metadata.yaml written) once every publisher it was recording has left the
graph. Ctrl-C or SIGTERM asks it to finish: it goes on taking what is in flight until its
publishers are gone (at most DRAIN_MAX_S), so an interrupted run loses nothing it published; a
second signal closes the bag at once.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import rclpy
from nav_msgs.msg import Odometry
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState

from soaring_common.contract import (
    CLOCK_TOPIC,
    COMMAND_TOPIC,
    INNER_LOOP_TOPIC,
    LINK_DEPTH,
    LINK_QOS,
    MEASUREMENT_TOPIC,
    ODOM_TOPIC,
    STATE_TOPIC,
)
from soaring_common.params import EXIT_INTERRUPTED, declare_settings, exit_on_help, fail
from soaring_common.settings import Setting
from soaring_common.signals import StopRequest
from soaring_common.spin import spin_until
from soaring_sim.bags.run_bag import (
    RUN_KEY,
    BagError,
    BagRecorder,
    cdr_leading_stamp_ns,
    reliable_qos,
)
from soaring_sim.core.config import CLIMB_SETTINGS, ClimbConfig, config_from_mapping
from soaring_sim.core.version import code_version

NODE_NAME = 'recorder'
TOPICS = {
    CLOCK_TOPIC: (Clock, 'rosgraph_msgs/msg/Clock'),
    STATE_TOPIC: (JointState, 'sensor_msgs/msg/JointState'),
    ODOM_TOPIC: (Odometry, 'nav_msgs/msg/Odometry'),
    MEASUREMENT_TOPIC: (JointState, 'sensor_msgs/msg/JointState'),
    COMMAND_TOPIC: (JointState, 'sensor_msgs/msg/JointState'),
}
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
)}
SETTINGS = (*CLIMB_SETTINGS.values(), *BAG_SETTINGS.values())
SUMMARY = 'records the five topics of a run, raw, to a rosbag2 MCAP bag'


def bag_options(values: dict[str, object]) -> dict[str, object]:
    """BagRecorder's keyword arguments from the recorder's bag parameters (each checked by its
    declaration when declared); ValueError when bag_path is missing."""
    if not values['bag_path']:
        raise ValueError('bag_path is required')
    return {'compress': values['compression'] == 'zstd',
            'max_bag_size_bytes': values['max_bag_size'],
            'max_bag_duration_ns': round(values['max_bag_duration'] * 1e9)}


def run_metadata(config: ClimbConfig) -> dict[str, object]:
    """The JSON object stored under custom_data['soaring.run']."""
    airframe = config.airframe()
    return config.as_dict() | {
        'm_kg': airframe.m_kg, 'S_m2': airframe.S_m2, 'AR': airframe.AR,
        'VW_ref': config.VW_ref_mps, 'z_ref': config.z_ref_m, 'h0': config.h0_m,
        'esc_gains': {'omega_radps': config.omega_radps, 'a1': config.a1, 'a2': config.a2},
        'code_version': code_version(),
    }


class RecorderNode(Node):
    """Writes every message of TOPICS (and /bird/inner_loop for a JSBSim vehicle) to the bag at
    ``bag_path``."""

    def __init__(self, stop: StopRequest) -> None:
        super().__init__(NODE_NAME)
        self.stop = stop
        values = declare_settings(self, SETTINGS)
        bag = {name: values.pop(name) for name in BAG_SETTINGS}
        storage = bag_options(bag)
        config = config_from_mapping(values)
        qos = reliable_qos(depth=LINK_DEPTH, transient_local=True)
        try:
            self.bag = BagRecorder(Path(str(bag['bag_path'])),
                                   {RUN_KEY: json.dumps(run_metadata(config))}, **storage)
        except BagError as exc:
            raise ValueError(str(exc)) from None
        self.subs = []
        self.topics = dict(TOPICS)
        if config.vehicle != 'point_mass':  # its inner loops are part of the run
            self.topics[INNER_LOOP_TOPIC] = (JointState, 'sensor_msgs/msg/JointState')
        for topic, (msg_type, type_name) in self.topics.items():
            self.bag.add_topic(topic, type_name, qos)
            self.subs.append(self.create_subscription(
                msg_type, topic, self._writer_for(topic), LINK_QOS, raw=True))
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
            self.bag.write(topic, cdr_leading_stamp_ns(data), data)
        return write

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
    try:
        spin_until(node, node.subs, node.done, batch_s=BATCH_S)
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
