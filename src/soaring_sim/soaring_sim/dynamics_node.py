"""The vehicle: integrates the point-mass model and publishes /clock, /bird/state and /bird/odom.

Lockstep: state k is published, and step k is integrated only once the command stamped with
state k's time arrives on /esc/command, so a run is deterministic. The node exits when the
climb ends (after the command answering the last state), or with a one-line reason when its
controller goes silent.
"""

from __future__ import annotations

import json
import math
import sys
import time

import rclpy
from rclpy.node import Node
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState

from soaring_common.contract import (CLOCK_TOPIC, COMMAND_TOPIC, LINK_QOS, ODOM_TOPIC,
                                     STATE_TOPIC, stamp_ns_of)
from soaring_common.params import EXIT_INTERRUPTED, EXIT_PEER_LOST, declare_all, fail
from soaring_common.signals import flush_publishers, init_with_stop_request
from soaring_common.simtime import stamp_seconds, step_stamp_ns
from soaring_common.spin import spin_until

from .climb import Plant, initial_state, step_vehicle
from .config import ClimbConfig, config_from_mapping
from .derived import derived_quantities
from .messages import clock_msg, command_from_msg, odom_msg, state_msg
from .model import ground_velocity_mps

NODE_NAME = 'dynamics'
PLANT_FIELDS = (
    'species', 'm_kg', 'S_m2', 'AR', 'VW_ref_mps', 'z_ref_m', 'h0_m', 'z0_m', 'V0_mps',
    'gamma0_deg', 'psi0_deg', 'phi_deg', 'CL0', 'CL_min', 'CL_max', 'dt_s', 't_max_s',
    'V_min_mps',
)
PARAMETER_DOCS = {
    'species': 'WAN (=WAN_a), WAN_a, BBA, GHA or WAN_b (supplement Table 1)',
    'm_kg': 'mass override in kg; 0 = species value',
    'S_m2': 'wing area override in m^2; 0 = species value',
    'AR': 'aspect ratio override; 0 = species value',
    'VW_ref_mps': 'reference wind speed at z_ref_m, m/s',
    'z_ref_m': 'reference height of the log wind profile, m',
    'h0_m': 'roughness height of the log wind profile, m',
    'z0_m': 'initial height, m',
    'V0_mps': 'initial airspeed, m/s',
    'gamma0_deg': 'initial flight path angle, deg',
    'psi0_deg': 'initial heading, deg (90 = straight upwind)',
    'phi_deg': 'fixed roll angle, deg',
    'CL0': 'initial lift coefficient',
    'CL_min': 'lower limit of C_L',
    'CL_max': 'upper limit of C_L',
    'dt_s': 'integration step, s',
    't_max_s': 'time limit of a climb, s',
    'V_min_mps': 'airspeed at which the climb counts as stalled, m/s',
    'required_state_subscribers': 'subscribers of /bird/state to wait for before step 0',
    'command_timeout_s': 'wall time without a command after which the run is abandoned, s',
}


class DynamicsNode(Node):
    """Publishes state k, waits for command k, integrates, repeats."""

    def __init__(self) -> None:
        super().__init__(NODE_NAME)
        defaults = {name: getattr(ClimbConfig(), name) for name in PLANT_FIELDS}
        defaults |= {'required_state_subscribers': 1, 'command_timeout_s': 10.0}
        values = declare_all(self, defaults, PARAMETER_DOCS)
        self.required_subscribers = int(values.pop('required_state_subscribers'))
        self.command_timeout_s = float(values.pop('command_timeout_s'))
        if not self.command_timeout_s > 0.0:
            raise ValueError(f'command_timeout_s must be > 0, got {self.command_timeout_s!r}')
        self.config = config_from_mapping(values)
        self.plant = Plant.from_config(self.config)
        self.x = initial_state(self.config)
        self.k = 0
        self.stamp_ns = 0
        self.reason: str | None = None
        self.done = False
        self.error: str | None = None
        self.started = False
        self.first_command_at = math.nan
        self.last_progress = time.monotonic()
        self.clock_pub = self.create_publisher(Clock, CLOCK_TOPIC, LINK_QOS)
        self.state_pub = self.create_publisher(JointState, STATE_TOPIC, LINK_QOS)
        self.odom_pub = self.create_publisher(Odometry, ODOM_TOPIC, LINK_QOS)
        self.command_sub = self.create_subscription(JointState, COMMAND_TOPIC, self.on_command,
                                                    LINK_QOS)
        self.create_timer(0.05, self.supervise)

    def supervise(self) -> None:
        """Start once the graph is connected; abandon the run if commands stop coming."""
        now = time.monotonic()
        if not self.started:
            if (self.count_subscribers(self.state_pub.topic_name) >= self.required_subscribers
                    and self.count_publishers(self.command_sub.topic_name) >= 1):
                self.started = True
                self.last_progress = now
                self.publish_state()
            elif now - self.last_progress > self.command_timeout_s:
                self.error = 'no sensor/ESC found on /bird/state and /esc/command'
            return
        if now - self.last_progress > self.command_timeout_s:
            esc_present = self.count_publishers(self.command_sub.topic_name) > 0
            missing = 'sensor or ESC node silent' if esc_present else 'ESC node gone'
            self.error = (f'no command for state {self.k} within {self.command_timeout_s:g} s '
                          f'({missing})')

    def publish_state(self) -> None:
        self.stamp_ns = step_stamp_ns(self.k, self.plant.dt_s)
        derived = derived_quantities(self.x, self.plant.airframe, self.plant.wind)
        # State first: it is on the critical path of the loop; clock and odometry are not.
        self.state_pub.publish(state_msg(self.stamp_ns, self.x, derived))
        self.clock_pub.publish(clock_msg(self.stamp_ns))
        self.odom_pub.publish(odom_msg(self.stamp_ns, self.x,
                                       ground_velocity_mps(self.x, self.plant.wind)))

    def on_command(self, msg: JointState) -> None:
        """Integrate step k with the command answering state k; ignore any other stamp."""
        if not self.started or self.done or stamp_ns_of(msg.header.stamp) != self.stamp_ns:
            return
        self.last_progress = time.monotonic()
        if self.k == 0:
            self.first_command_at = self.last_progress
        if self.reason is not None:
            self.done = True
            return
        u = command_from_msg(msg)
        if not math.isfinite(u):
            self.get_logger().warning(f'non-finite command at step {self.k}; holding C_L')
            u = 0.0
        self.x, self.reason = step_vehicle(self.x, u, self.k, self.plant)
        self.k += 1
        self.publish_state()

    def flush(self) -> None:
        """Wait until every subscriber has acknowledged what was published."""
        flush_publishers([self.clock_pub, self.state_pub, self.odom_pub])


def main(argv: list[str] | None = None) -> None:
    stop = init_with_stop_request(argv if argv is not None else sys.argv)
    try:
        node = DynamicsNode()
    except ValueError as exc:
        fail(NODE_NAME, f'bad parameter: {exc}')
    spin_until(node, [node.command_sub],
               lambda: node.started or node.error is not None or stop.requested)
    started = time.monotonic()
    if node.started and not stop.requested:
        print(f'{NODE_NAME}: graph connected; stepping', flush=True)
        spin_until(node, [node.command_sub],
                   lambda: node.done or node.error is not None or stop.requested)
    if stop.requested:
        print(f'{NODE_NAME}: interrupted at step {node.k}', file=sys.stderr, flush=True)
        node.flush()
        node.destroy_node()
        rclpy.try_shutdown()
        sys.exit(EXIT_INTERRUPTED)
    if node.error is not None:
        fail(NODE_NAME, node.error, EXIT_PEER_LOST)
    finished = time.monotonic()
    wall_s = finished - started
    # Steps after the first: the first command also waits for the sensor-ESC link to be
    # discovered, a start-up cost rather than a stepping one.
    stepping_s = finished - node.first_command_at
    node.flush()
    t_f = stamp_seconds(node.stamp_ns)
    node.get_logger().info(f'climb ended ({node.reason}) after {node.k} steps, t_f = {t_f:.3f} s')
    done = {'reason': node.reason, 'steps': node.k, 't_f_s': t_f, 'wall_s': wall_s,
            'first_step_s': wall_s - stepping_s, 'steady_steps_per_s': (node.k - 1) / stepping_s}
    print(f'{NODE_NAME}: done {json.dumps(done)}', flush=True)
    node.destroy_node()
    rclpy.try_shutdown()


if __name__ == '__main__':
    main()
