"""The extremum-seeking controller: /sensor/measurement in, /esc/command (dC_L/dt) out.

Parameters (all doubles, > 0): ``omega_radps`` dither angular frequency in rad/s, ``a1`` gain on
the J-weighted dither, ``a2`` amplitude of the plain dither. A non-finite measurement is replaced
by the last finite one (0 before any), so a NaN never becomes a NaN command. The node exits once
the sensor it listens to has left the graph.
"""

from __future__ import annotations

import math
import sys

import rclpy
from rclpy.duration import Duration
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from sensor_msgs.msg import JointState

from soaring_common.contract import COMMAND_TOPIC, LINK_QOS, MEASUREMENT_TOPIC
from soaring_common.params import declare_all, fail
from soaring_common.spin import spin_until

from .law import EscGains, lift_rate_command
from .messages import command_msg, measured_value, measurement_time_s

NODE_NAME = 'esc_controller'
DEFAULTS = {'omega_radps': 20.0, 'a1': 1.0, 'a2': 0.1}
DOCS = {
    'omega_radps': 'dither angular frequency, rad/s',
    'a1': 'gain of the J-weighted dither sin(omega t)',
    'a2': 'amplitude of the plain dither cos(omega t)',
}


class EscNode(Node):
    """One command per measurement, stamped with the measured state's time."""

    def __init__(self) -> None:
        super().__init__(NODE_NAME)
        values = declare_all(self, DEFAULTS, DOCS)
        try:
            self.gains = EscGains(**{k: float(v) for k, v in values.items()})
        except TypeError:
            raise ValueError(f'ESC gains must be numbers, got {values}') from None
        self.last_finite_J = 0.0
        self.non_finite_count = 0
        self.pub = self.create_publisher(JointState, COMMAND_TOPIC, LINK_QOS)
        self.sub = self.create_subscription(JointState, MEASUREMENT_TOPIC, self.on_measurement,
                                            LINK_QOS)
        self.seen_sensor = False
        self.done = False
        self.create_timer(0.2, self.watch_sensor)

    def on_measurement(self, measurement: JointState) -> None:
        self.seen_sensor = True
        J = measured_value(measurement)
        if math.isfinite(J):
            self.last_finite_J = J
        else:
            self.non_finite_count += 1
            J = self.last_finite_J
        u = float(lift_rate_command(measurement_time_s(measurement), J, self.gains))
        self.pub.publish(command_msg(measurement, u))

    def watch_sensor(self) -> None:
        """Finish once the sensor that was publishing has left the graph."""
        if self.seen_sensor and self.count_publishers(self.sub.topic_name) == 0:
            self.done = True


def main(argv: list[str] | None = None) -> None:
    rclpy.init(args=argv if argv is not None else sys.argv)
    try:
        node = EscNode()
    except ValueError as exc:
        fail(NODE_NAME, f'bad parameter: {exc}')
    try:
        spin_until(node, [node.sub], lambda: node.done)
    except (KeyboardInterrupt, ExternalShutdownException):
        rclpy.try_shutdown()
        sys.exit(130)
    node.pub.wait_for_all_acked(Duration(seconds=5.0))
    if node.non_finite_count:
        node.get_logger().warning(f'{node.non_finite_count} non-finite measurements were held')
    node.get_logger().info('sensor gone; ESC exiting')
    node.destroy_node()
    rclpy.try_shutdown()


if __name__ == '__main__':
    main()
