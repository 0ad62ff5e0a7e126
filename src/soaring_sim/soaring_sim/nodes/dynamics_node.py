"""The vehicle node: flies a Vehicle (soaring_sim.core.vehicle: the point-mass bird or a JSBSim
aircraft, setting ``vehicle``) and publishes /clock, /bird/state and /bird/odom (and
/bird/inner_loop for a vehicle with inner loops), answering the commands of its flight's
command topics (soaring_common.node_set: /esc/command, and /guidance/command in a flight of
cycles), joined per stamp: the lift rate and the roll rates summed.

How it steps is its driver's job, chosen by the ``mode`` setting: lockstep
(soaring_sim.nodes.lockstep_driver, the default: each step waits for the command answering the
state) or real time (soaring_sim.nodes.realtime_driver: steps on the wall clock at
``rate_hz``). Both serve their commands with the one spin loop of soaring_common.spin.

``run_for_s`` (a parameter of this node only, default 0 = one climb) keeps the vehicle flying:
a climb that ends before t = run_for_s is followed by a new lap, whose first state is the
initial state again (the physics and its lap-local time restart; stamps keep counting); the run
ends at the first state at or after run_for_s, with end reason ``run_for_s`` unless the climb
ended there too. ``laps`` in the report counts the climbs begun. A controller silent for
``command_timeout_s`` (also at start) ends the run (exit 3).

At the end the node prints ``dynamics: done {json}`` (reason, steps, laps, t_f_s, wall_s, and in
real time the driver's figures), which the launcher reads; when interrupted in real time it
prints the same figures as ``dynamics: stopped {json}`` before its one-line reason.
``dynamics_node --help`` lists the parameters.
"""

from __future__ import annotations

import gc
import json
import math
import sys
import time
from collections.abc import Iterable, Iterator
from typing import Any

import rclpy
from nav_msgs.msg import Odometry
from rclpy.node import Node
from rclpy.publisher import Publisher
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_msgs.msg import String

from soaring_common.contract import (
    CLOCK_TOPIC,
    END_TOPIC,
    INNER_LOOP_TOPIC,
    LINK_QOS,
    ODOM_TOPIC,
    STATE_TOPIC,
    stamp_ns_of,
)
from soaring_common.hop import HOP_SETTINGS, InputMessage, input_callback, input_qos
from soaring_common.node_set import command_topics
from soaring_common.params import (
    EXIT_INTERRUPTED,
    EXIT_PEER_LOST,
    declare_settings,
    exit_on_help,
    fail,
)
from soaring_common.settings import Setting
from soaring_common.settings_report import SETTINGS_QOS, report_settings
from soaring_common.signals import FLUSH_TIMEOUT_S, flush_publishers, init_with_stop_request
from soaring_common.simtime import stamp_seconds, step_stamp_ns
from soaring_common.spin import spin_hop
from soaring_sim.core.config import CLIMB_SETTINGS, config_from_mapping
from soaring_sim.core.vehicle import Vehicle
from soaring_sim.nodes.lockstep_driver import LockstepDriver
from soaring_sim.nodes.messages import Command, ValuesWire, VehicleWire, command_part
from soaring_sim.nodes.realtime_clock import stepping_config
from soaring_sim.nodes.realtime_driver import RealtimeDriver
from soaring_sim.nodes.stepping import NextState, Outgoing
from soaring_sim.vehicles import make_vehicle

NODE_NAME = 'dynamics'
SUMMARY = ('integrates the vehicle and publishes /clock, /bird/state and /bird/odom, one step '
           'per /esc/command (lockstep) or on the wall clock (realtime)')
PLANT_FIELDS = (
    'species', 'vehicle', 'm_kg', 'S_m2', 'AR', 'VW_ref_mps', 'z_ref_m', 'h0_m', 'z0_m', 'V0_mps',
    'gamma0_deg', 'psi0_deg', 'phi_deg', 'CL0', 'CL_min', 'CL_max', 'dt_s', 't_max_s',
    'V_min_mps', 'mode', 'rate_hz', 'flight', 'phi_max_deg', 'roll_rate_max_degps', 'z_floor_m',
    'VW_change_s', 'VW_after_mps', 'VW_ramp_s',
)
"""The climb settings the vehicle uses (soaring_sim.core.config.CLIMB_SETTINGS)."""
NODE_SETTINGS: dict[str, Setting] = {s.name: s for s in (
    Setting(name='required_state_subscribers', kind=int, default=1, low=0,
            doc='subscribers of /bird/state to wait for before step 0'),
    Setting(name='command_timeout_s', kind=float, default=10.0, unit='s', low=0.0,
            low_open=True, doc='wall time without a command after which the run is abandoned'),
    Setting(name='run_for_s', kind=float, default=0.0, unit='s', low=0.0,
            doc='keep flying new laps of the climb until this simulated time; 0 = one climb'),
    *HOP_SETTINGS.values(),
)}
SETTINGS = (*(CLIMB_SETTINGS[name] for name in PLANT_FIELDS), *NODE_SETTINGS.values())
RUN_FOR_REASON = 'run_for_s'
"""End reason of a run cut at run_for_s in the middle of a climb."""
STOPPED_PREFIX = f'{NODE_NAME}: stopped '
PROGRESS_PREFIX = f'{NODE_NAME}: progress '
PROGRESS_EVERY_S = 10.0
"""A long flight (over LONG_FLIGHT_S of simulated time) says how far it has flown this often
(wall time), for the launcher's progress lines."""
LONG_FLIGHT_S = 60.0

DRIVERS = {'lockstep': LockstepDriver, 'realtime': RealtimeDriver}
"""The driver of each ``mode`` (soaring_sim.core.config.MODES)."""


class DynamicsNode(Node):
    """Publishes the vehicle's state k and steps it on the commands its driver hands over."""

    def __init__(self) -> None:
        super().__init__(NODE_NAME)
        values = declare_settings(self, SETTINGS)
        node_values = {name: values.pop(name) for name in NODE_SETTINGS}
        self.settings_report = report_settings(self, 'vehicle', values)
        self.end_pub = self.create_publisher(String, END_TOPIC, SETTINGS_QOS)
        self.required_subscribers = node_values['required_state_subscribers']
        self.command_timeout_s = node_values['command_timeout_s']
        self.config = stepping_config(config_from_mapping(values))
        self.vehicle: Vehicle = make_vehicle(self.config)
        run_for_s = node_values['run_for_s']
        self.last_k = math.ceil(run_for_s / self.vehicle.dt_s - 1e-6) if run_for_s else None
        """Index of the last state when run_for_s is set."""
        self.k = 0
        self.laps = 1
        self.stamp_ns = 0
        self.reason: str | None = None
        self.error: str | None = None
        self.started = False
        self.first_command_at = math.nan
        self.last_progress = time.monotonic()
        self.wire = VehicleWire()
        self.clock_pub = self.create_publisher(Clock, CLOCK_TOPIC, LINK_QOS)
        self.state_pub = self.create_publisher(JointState, STATE_TOPIC, LINK_QOS)
        self.odom_pub = self.create_publisher(Odometry, ODOM_TOPIC, LINK_QOS)
        loops = self.vehicle.inner_loops
        self.inner_pub = (self.create_publisher(JointState, INNER_LOOP_TOPIC, LINK_QOS)
                          if loops is not None else None)
        self.inner_wire = ValuesWire(loops.names) if loops is not None else None
        self.hop_executor = str(node_values['hop_executor'])
        self.command_subs = []
        for index, topic in enumerate(command_topics(self.config.flight)):
            callback, raw = input_callback(node_values['hop_input'],
                                           lambda msg, index=index: self.on_command(index, msg))
            self.command_subs.append(self.create_subscription(
                JointState, topic, callback, input_qos(node_values['hop_qos'], LINK_QOS),
                raw=raw))
        self.driver = DRIVERS[self.config.mode](self)
        self.create_timer(0.05, self.supervise)
        if self.config.t_max_s > LONG_FLIGHT_S:
            self.create_timer(PROGRESS_EVERY_S, self.say_progress)

    def say_progress(self) -> None:
        """One line of how far the flight has flown (simulated s, steps)."""
        if self.started:
            print(PROGRESS_PREFIX + json.dumps({'t_s': stamp_seconds(self.stamp_ns),
                                                'steps': self.k}), flush=True)

    def supervise(self) -> None:
        """Start once the graph is connected; abandon the run if commands stop coming."""
        now = time.monotonic()
        if not self.started:
            if (self.count_subscribers(self.state_pub.topic_name) >= self.required_subscribers
                    and all(self.count_publishers(sub.topic_name) >= 1
                            for sub in self.command_subs)):
                self.started = True
                self.last_progress = now
                self.publish_state()
            elif now - self.last_progress > self.command_timeout_s:
                topics = ' and '.join(sub.topic_name for sub in self.command_subs)
                self.error = f'no controllers found on /bird/state and {topics}'
            return
        if now - self.last_progress > self.command_timeout_s:
            gone = [sub.topic_name for sub in self.command_subs
                    if self.count_publishers(sub.topic_name) == 0]
            missing = (f'nothing publishes {", ".join(gone)}' if gone
                       else 'a controller is silent')
            self.error = (f'no command for state {self.k} within {self.command_timeout_s:g} s '
                          f'({missing})')

    @property
    def final(self) -> bool:
        """The state last published ends the run."""
        return self.reason is not None if self.last_k is None else self.k >= self.last_k

    @property
    def end_reason(self) -> str | None:
        """Why the run ended: the climb's reason, or run_for_s when cut mid-climb."""
        return self.reason if self.reason is not None or self.last_k is None else RUN_FOR_REASON

    def outgoing(self, k: int) -> Iterator[tuple[Publisher, Any]]:
        """The messages of the vehicle's present state as state k, /bird/state first: it is on
        the critical path of the loop; clock and odometry are not (built lazily, so lockstep
        publishes the state at once)."""
        stamp_ns = step_stamp_ns(k, self.vehicle.dt_s)
        state = self.vehicle.report()
        yield self.state_pub, self.wire.state_bytes(stamp_ns, state.x, state.derived)
        yield self.clock_pub, self.wire.clock_bytes(stamp_ns)
        yield self.odom_pub, self.wire.odom_bytes(stamp_ns, state.x, state.ground_velocity_mps)
        if self.inner_pub is not None:
            yield self.inner_pub, self.inner_wire.values_bytes(
                stamp_ns, self.vehicle.inner_loops.values().values())

    # -- the Stepping interface (soaring_sim.nodes.stepping) --------------------------------------
    @property
    def starts_lap(self) -> bool:
        """The next ``prepare_next`` begins a new lap."""
        return self.reason is not None

    @property
    def dt_s(self) -> float:
        """The vehicle's step, s."""
        return self.vehicle.dt_s

    @property
    def rate_hz(self) -> float:
        """Real time: steps per wall second."""
        return self.config.rate_hz

    @property
    def ros_node(self) -> Node:
        """This node, to spin."""
        return self

    @property
    def hot_subscriptions(self) -> list[Any]:
        """The command topics' subscriptions."""
        return list(self.command_subs)

    @property
    def command_count(self) -> int:
        """How many command topics answer each state."""
        return len(self.command_subs)

    def next_outgoing(self) -> Outgoing:
        """The messages of the vehicle's present state as state k+1."""
        return list(self.outgoing(self.k + 1))

    def publish_state(self, outgoing: Iterable[tuple[Publisher, Any]] | None = None) -> None:
        """Publish state k (``outgoing``: its messages when already built)."""
        self.stamp_ns = step_stamp_ns(self.k, self.vehicle.dt_s)
        self.send(outgoing if outgoing is not None else self.outgoing(self.k))

    @staticmethod
    def send(outgoing: Iterable[tuple[Publisher, Any]]) -> None:
        """Publish messages in order."""
        for pub, msg in outgoing:
            pub.publish(msg)

    def prepare_next(self, command: Command) -> NextState:
        """Take the vehicle to state k+1: one step with the command held, or back to its
        initial state for a new lap when the climb ended at state k."""
        if self.reason is not None:
            self.vehicle.reset()
            return NextState(reason=None, new_lap=True)
        return NextState(reason=self.vehicle.step(command.u_CL_per_s, command.u_phi_radps),
                         new_lap=False)

    def publish_next(self, nxt: NextState,
                     outgoing: Iterable[tuple[Publisher, Any]] | None = None) -> None:
        """Make ``nxt`` state k+1 and publish it."""
        self.laps += nxt.new_lap
        self.reason = nxt.reason
        self.k += 1
        self.publish_state(outgoing)

    def on_command(self, index: int, msg: InputMessage) -> None:
        """Hand command topic ``index``'s message to the driver (lockstep answers only the
        state last published)."""
        if not self.started or self.driver.finished:
            return
        stamp_ns = stamp_ns_of(msg.header.stamp)
        now = time.monotonic()
        if self.driver.on_command(stamp_ns, index, msg, now):  # it counts as progress
            self.last_progress = now
            if math.isnan(self.first_command_at):
                self.first_command_at = now

    def finite_part(self, msg: InputMessage) -> Command:
        """A command message's part of the command; a channel that is not finite is 0 (C_L
        or the bank held)."""
        part = command_part(msg)
        if not all(math.isfinite(u) for u in part):
            self.get_logger().warning(f'non-finite command at step {self.k}; holding it')
            part = Command(*(u if math.isfinite(u) else 0.0 for u in part))
        return part

    def report(self) -> dict[str, Any]:
        """Mode, step and laps, with the driver's figures."""
        return {'mode': self.config.mode, 'dt_s': self.vehicle.dt_s,
                'laps': self.laps} | self.driver.report()

    def report_end(self, reason: str, **details: Any) -> None:
        """Say on /run/end (latched) how the run ended: ``reason`` (a climb end, run_for_s,
        ``interrupted`` or ``failed``), the steps flown and t_f."""
        end = {'reason': reason, 'steps': self.k, 't_f_s': stamp_seconds(self.stamp_ns)}
        self.end_pub.publish(String(data=json.dumps(end | details)))

    def flush(self) -> None:
        """Publish what is held back, then wait until every subscriber has acknowledged what
        was published."""
        self.driver.publish_trailing()
        late = flush_publishers([p for p in (self.clock_pub, self.state_pub, self.odom_pub,
                                             self.inner_pub, self.end_pub) if p is not None])
        if late:  # said, not silent: a subscriber (the recorder) may miss their last messages
            print(f'{NODE_NAME}: warning: not every subscriber acknowledged {", ".join(late)} '
                  f'within {FLUSH_TIMEOUT_S:g} s', file=sys.stderr, flush=True)


def main(argv: list[str] | None = None) -> None:
    argv = argv if argv is not None else sys.argv
    exit_on_help(NODE_NAME, argv, SETTINGS, SUMMARY)
    stop = init_with_stop_request(argv)
    try:
        node = DynamicsNode()
    except ValueError as exc:
        fail(NODE_NAME, f'bad parameter: {exc}')
    gc.freeze()  # what was set up stays out of the collector's full passes (soaring_common.spin)
    spin_hop(node.hop_executor, node, node.hot_subscriptions,
             lambda: node.started or node.error is not None or stop.requested)
    started = time.monotonic()
    if node.started and not stop.requested:
        print(f'{NODE_NAME}: graph connected; stepping', flush=True)
        node.driver.run(stop, failed=lambda: node.error is not None)
    if stop.requested:
        if node.driver.report():  # real time, once its clock has started
            print(f'{STOPPED_PREFIX}{json.dumps(node.report() | {"steps": node.k})}', flush=True)
        print(f'{NODE_NAME}: interrupted at step {node.k}', file=sys.stderr, flush=True)
        node.flush()
        node.report_end('interrupted')
        flush_publishers([node.end_pub])
        node.destroy_node()
        rclpy.try_shutdown()
        sys.exit(EXIT_INTERRUPTED)
    if node.error is not None:
        node.report_end('failed', error=node.error)
        flush_publishers([node.end_pub])
        fail(NODE_NAME, node.error, EXIT_PEER_LOST)
    finished = time.monotonic()
    wall_s = finished - started
    # Steps after the first: the first command also waits for the sensor-ESC link to be
    # discovered, a start-up cost rather than a stepping one.
    stepping_s = finished - node.first_command_at
    node.flush()
    t_f = stamp_seconds(node.stamp_ns)
    reason = node.end_reason
    node.report_end(str(reason))
    flush_publishers([node.end_pub])
    node.get_logger().info(f'climb ended ({reason}) after {node.k} steps, t_f = {t_f:.3f} s')
    done = {'reason': reason, 'steps': node.k, 't_f_s': t_f, 'wall_s': wall_s,
            'first_step_s': wall_s - stepping_s,
            'steady_steps_per_s': (node.k - 1) / stepping_s} | node.report()
    print(f'{NODE_NAME}: done {json.dumps(done)}', flush=True)
    node.destroy_node()
    rclpy.try_shutdown()


if __name__ == '__main__':
    main()
