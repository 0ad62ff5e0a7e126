"""The sensor: measures J_edot or J_Wdot from each /bird/state and publishes /sensor/measurement.

Parameters: ``objective`` (edot | wdot), ``noise_sigma`` (units of J: m/s for edot, m/s^2 for
Wdot), ``seed`` (int, seeds the noise). The node exits once the vehicle it measures is gone.
"""

from __future__ import annotations

import sys

import numpy as np
import rclpy
from rclpy.duration import Duration
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from sensor_msgs.msg import JointState

from soaring_common.contract import LINK_QOS, MEASUREMENT_TOPIC, STATE_TOPIC
from soaring_common.params import declare_all, fail
from soaring_common.spin import spin_until

from .measurement import MEASUREMENT_NAMES, SOURCE_QUANTITY, NoiseModel, check_objective, measure
from .messages import measurement_msg, quantity_from_state

NODE_NAME = 'wind_sensor'
DEFAULTS = {'objective': 'edot', 'noise_sigma': 0.0, 'seed': 0}
DOCS = {
    'objective': "'edot' (energy rate, m/s) or 'wdot' (wind shear rate, m/s^2)",
    'noise_sigma': 'standard deviation of additive Gaussian noise, units of J',
    'seed': 'seed of the noise generator (int >= 0)',
}


class SensorNode(Node):
    """One measurement per state, stamped with the state's time."""

    def __init__(self) -> None:
        super().__init__(NODE_NAME)
        values = declare_all(self, DEFAULTS, DOCS)
        self.objective = check_objective(str(values['objective']))
        self.noise = NoiseModel(sigma=float(values['noise_sigma']))
        if not isinstance(values['seed'], int) or values['seed'] < 0:
            raise ValueError(f"seed must be an integer >= 0, got {values['seed']!r}")
        self.rng = np.random.default_rng(values['seed'])
        self.quantity = SOURCE_QUANTITY[self.objective]
        self.name = MEASUREMENT_NAMES[self.objective]
        self.pub = self.create_publisher(JointState, MEASUREMENT_TOPIC, LINK_QOS)
        self.sub = self.create_subscription(JointState, STATE_TOPIC, self.on_state, LINK_QOS)
        self.seen_vehicle = False
        self.done = False
        self.create_timer(0.2, self.watch_vehicle)

    def on_state(self, state: JointState) -> None:
        self.seen_vehicle = True
        J = float(measure(quantity_from_state(state, self.quantity), self.noise, self.rng))
        self.pub.publish(measurement_msg(state, self.name, J))

    def watch_vehicle(self) -> None:
        """Finish once the vehicle that was publishing /bird/state has left the graph."""
        if self.seen_vehicle and self.count_publishers(self.sub.topic_name) == 0:
            self.done = True


def main(argv: list[str] | None = None) -> None:
    rclpy.init(args=argv if argv is not None else sys.argv)
    try:
        node = SensorNode()
    except (ValueError, TypeError) as exc:
        fail(NODE_NAME, f'bad parameter: {exc}')
    try:
        spin_until(node, [node.sub], lambda: node.done)
    except (KeyboardInterrupt, ExternalShutdownException):
        rclpy.try_shutdown()
        sys.exit(130)
    node.pub.wait_for_all_acked(Duration(seconds=5.0))
    node.get_logger().info('vehicle gone; sensor exiting')
    node.destroy_node()
    rclpy.try_shutdown()


if __name__ == '__main__':
    main()
