"""The recorder: raw subscriptions to the run's topics, written to an MCAP rosbag2 bag.

What is stored is the serialized message exactly as it crossed DDS, timestamped with the
message's own stamp (simulation time). The run's settings go into custom_data['soaring.run'].
The bag is closed (metadata.yaml written) on Ctrl-C, SIGTERM, or once every publisher it was
recording has left the graph.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState

from soaring_common.contract import (CLOCK_TOPIC, COMMAND_TOPIC, LINK_DEPTH, LINK_QOS,
                                     MEASUREMENT_TOPIC, ODOM_TOPIC, STATE_TOPIC)
from soaring_common.params import declare_all, fail
from soaring_common.spin import spin_until

from .bag_io import RUN_KEY, BagError, BagRecorder, cdr_leading_stamp_ns, reliable_qos
from .config import ClimbConfig, config_from_mapping
from .version import code_version

NODE_NAME = 'recorder'
TOPICS = {
    CLOCK_TOPIC: (Clock, 'rosgraph_msgs/msg/Clock'),
    STATE_TOPIC: (JointState, 'sensor_msgs/msg/JointState'),
    ODOM_TOPIC: (Odometry, 'nav_msgs/msg/Odometry'),
    MEASUREMENT_TOPIC: (JointState, 'sensor_msgs/msg/JointState'),
    COMMAND_TOPIC: (JointState, 'sensor_msgs/msg/JointState'),
}
IDLE_BEFORE_CLOSE_S = 0.5
BATCH_S = 0.02
"""The recorder is off the lockstep critical path: it takes what has queued every 20 ms rather
than waking for each message, leaving the CPU to the loop."""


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
    """Writes every message of TOPICS to the bag at ``bag_path``."""

    def __init__(self) -> None:
        super().__init__(NODE_NAME)
        defaults = ClimbConfig().as_dict() | {'bag_path': ''}
        values = declare_all(self, defaults, {'bag_path': 'directory of the new bag'})
        bag_path = str(values.pop('bag_path'))
        if not bag_path:
            raise ValueError('bag_path is required')
        config = config_from_mapping(values)
        qos = reliable_qos(depth=LINK_DEPTH, transient_local=True)
        try:
            self.bag = BagRecorder(Path(bag_path), {RUN_KEY: json.dumps(run_metadata(config))})
        except BagError as exc:
            raise ValueError(str(exc)) from None
        self.subs = []
        for topic, (msg_type, type_name) in TOPICS.items():
            self.bag.add_topic(topic, type_name, qos)
            self.subs.append(self.create_subscription(
                msg_type, topic, self._writer_for(topic), LINK_QOS, raw=True))
        self.seen_publisher = False
        self.announced: set[str] = set()
        self.last_message = time.monotonic()
        self.done = False
        self.create_timer(0.1, self.watch_publishers)

    def _writer_for(self, topic: str):
        def write(data: bytes) -> None:
            self.last_message = time.monotonic()
            self.bag.write(topic, cdr_leading_stamp_ns(data), data)
        return write

    def watch_publishers(self) -> None:
        """Report each topic's first publisher; close once all are gone and all is quiet."""
        counts = {topic: self.count_publishers(topic) for topic in TOPICS}
        for topic, count in counts.items():
            if count and topic not in self.announced:
                self.announced.add(topic)
                print(f'{NODE_NAME}: publisher seen on {topic}', flush=True)
        publishers = sum(counts.values())
        if publishers:
            self.seen_publisher = True
        elif self.seen_publisher and time.monotonic() - self.last_message > IDLE_BEFORE_CLOSE_S:
            self.done = True


def main(argv: list[str] | None = None) -> None:
    rclpy.init(args=argv if argv is not None else sys.argv)
    try:
        node = RecorderNode()
    except ValueError as exc:
        fail(NODE_NAME, f'bad parameter: {exc}')
    print(f'{NODE_NAME}: ready', flush=True)
    code = 0
    try:
        spin_until(node, node.subs, lambda: node.done, batch_s=BATCH_S)
    except (KeyboardInterrupt, ExternalShutdownException):
        code = 130
    finally:
        node.bag.close()
    counts = ', '.join(f'{topic} {n}' for topic, n in node.bag.counts.items())
    print(f'{NODE_NAME}: bag closed ({counts})', flush=True)
    rclpy.try_shutdown()
    sys.exit(code)


if __name__ == '__main__':
    main()
