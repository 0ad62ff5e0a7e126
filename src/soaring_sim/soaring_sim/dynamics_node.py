"""The vehicle: integrates the point-mass model and publishes /clock, /bird/state and /bird/odom.

Two modes (ROS parameter ``mode``, a ClimbConfig setting):

- ``lockstep`` (default): state k is published, and step k is integrated only once the command
  stamped with state k's time arrives on /esc/command, so a run is deterministic. The node
  exits when the climb ends (after the command answering the last state), or with a one-line
  reason when its controller goes silent for ``command_timeout_s``.
- ``realtime``: the vehicle steps on the wall clock at ``rate_hz`` with an integration step of
  1 / rate_hz (``dt_s`` is ignored). Start-up: state 0 is published and the tick clock starts
  when its command arrives, so that the loop is known to be matched over DDS (the wait that
  lockstep reports as ``first_step_s``) and discovery is not counted as stepping. Then tick n
  is due at t0 + n / rate_hz (t0: command 0 taken) and publishes state n; in between, the
  node waits on its wait set with a timeout, taking commands as they come, and holds the
  newest (zero-order hold). It never waits for the controller again. State k+1 is the RK4
  step from state k with the command held at tick k+1: worked out as soon as the command
  answering state k arrives (the held one cannot change before the tick), else at the tick
  with the older command held. Each tick publishes /bird/state at once; /clock and
  /bird/odom follow when that state's command is in (or after the next state), off the loop's
  critical path.

  Counted (see ``soaring_sim.realtime``): missed deadlines (a tick starting more than one
  period late; late ticks run back to back, none is skipped), stale steps (the held command
  does not answer the state the step starts from) and the latency of every command after
  command 0 (publishing state k to taking the command stamped with its time). After the last
  state the node waits up to FINAL_COMMAND_WAIT_S for its answer, so the bag holds it. A
  controller silent for ``command_timeout_s`` (also at start) ends the run (exit 3).

``run_for_s`` (a parameter of this node only, default 0 = one climb) keeps the vehicle flying:
a climb that ends before t = run_for_s is followed by a new lap, whose first state is the
initial state again (the physics and its lap-local time restart; stamps keep counting); the run
ends at the first state at or after run_for_s, with end reason ``run_for_s`` unless the climb
ended there too. ``laps`` in the report counts the climbs begun.

At the end the node prints ``dynamics: done {json}`` (reason, steps, laps, t_f_s, wall_s, and in
real time the figures above), which the launcher reads; when interrupted in real time it prints
the same figures as ``dynamics: stopped {json}`` before its one-line reason.
"""

from __future__ import annotations

import gc
import json
import math
import sys
import time
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from typing import Any

import rclpy
from nav_msgs.msg import Odometry
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.publisher import Publisher
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState

from soaring_common.contract import (
    CLOCK_TOPIC,
    COMMAND_TOPIC,
    LINK_QOS,
    ODOM_TOPIC,
    STATE_TOPIC,
    stamp_ns_of,
)
from soaring_common.params import EXIT_INTERRUPTED, EXIT_PEER_LOST, declare_all, fail
from soaring_common.private_apis import SubscriptionWaitSet
from soaring_common.signals import StopRequest, flush_publishers, init_with_stop_request
from soaring_common.simtime import stamp_seconds, step_stamp_ns
from soaring_common.spin import drain, spin_until

from .climb import Plant, initial_state, step_vehicle
from .config import ClimbConfig, config_from_mapping
from .derived import derived_quantities
from .messages import VehicleWire, command_from_msg
from .model import FloatArray, ground_velocity_rows, on_one_state
from .realtime import CommandLatency, HeldCommand, TickSchedule, realtime_report, stepping_config

NODE_NAME = 'dynamics'
PLANT_FIELDS = (
    'species', 'm_kg', 'S_m2', 'AR', 'VW_ref_mps', 'z_ref_m', 'h0_m', 'z0_m', 'V0_mps',
    'gamma0_deg', 'psi0_deg', 'phi_deg', 'CL0', 'CL_min', 'CL_max', 'dt_s', 't_max_s',
    'V_min_mps', 'mode', 'rate_hz',
)
RUN_FOR_REASON = 'run_for_s'
"""End reason of a run cut at run_for_s in the middle of a climb."""
FINAL_COMMAND_WAIT_S = 0.5
"""Real time: how long to wait for the command answering the last state."""
HOUSEKEEPING_S = 0.05
STOPPED_PREFIX = f'{NODE_NAME}: stopped '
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
    'dt_s': 'integration step, s (lockstep; real time steps 1 / rate_hz)',
    't_max_s': 'time limit of a climb, s',
    'V_min_mps': 'airspeed at which the climb counts as stalled, m/s',
    'required_state_subscribers': 'subscribers of /bird/state to wait for before step 0',
    'command_timeout_s': 'wall time without a command after which the run is abandoned, s',
    'mode': "'lockstep' (wait for each command) or 'realtime' (step on the wall clock)",
    'rate_hz': 'real time: steps per wall second (the step is 1 / rate_hz)',
    'run_for_s': 'keep flying new laps of the climb until this simulated time, s; 0 = one climb',
}


@dataclass(frozen=True, kw_only=True)
class NextState:
    """State k+1 worked out from state k, before it is published."""

    x: FloatArray
    reason: str | None
    """Why the climb ends at this state, or None."""
    new_lap: bool
    """The initial state again, after a climb that ended before run_for_s."""


class DynamicsNode(Node):
    """Lockstep: publishes state k, waits for command k, integrates, repeats. Real time: steps
    on its tick clock with the newest command held (driven by spin_realtime)."""

    def __init__(self) -> None:
        super().__init__(NODE_NAME)
        defaults = {name: getattr(ClimbConfig(), name) for name in PLANT_FIELDS}
        defaults |= {'required_state_subscribers': 1, 'command_timeout_s': 10.0, 'run_for_s': 0.0}
        values = declare_all(self, defaults, PARAMETER_DOCS)
        self.required_subscribers = int(values.pop('required_state_subscribers'))
        self.command_timeout_s = float(values.pop('command_timeout_s'))
        if not self.command_timeout_s > 0.0:
            raise ValueError(f'command_timeout_s must be > 0, got {self.command_timeout_s!r}')
        run_for_s = float(values.pop('run_for_s'))
        if not (math.isfinite(run_for_s) and run_for_s >= 0.0):
            raise ValueError(f'run_for_s must be finite and >= 0, got {run_for_s!r}')
        self.config = stepping_config(config_from_mapping(values))
        self.realtime = self.config.mode == 'realtime'
        self.plant = Plant.from_config(self.config)
        self.last_k = math.ceil(run_for_s / self.plant.dt_s - 1e-6) if run_for_s else None
        """Index of the last state when run_for_s is set."""
        self.x = initial_state(self.config)
        self.k = 0
        self.lap_k0 = 0
        """Index of the current lap's first state."""
        self.laps = 1
        self.stamp_ns = 0
        self.reason: str | None = None
        self.done = False
        self.error: str | None = None
        self.started = False
        self.first_command_at = math.nan
        self.last_progress = time.monotonic()
        self.held = HeldCommand()
        self.latency = CommandLatency()
        self.schedule: TickSchedule | None = None
        self.stale_steps = 0
        self.commands_received = 0
        self.finish_by: float | None = None
        """Real time: the last state is out; wait for its command until then."""
        self.ahead: tuple[NextState, list[tuple[Publisher, Any]]] | None = None
        """Real time: state k+1 and its messages, worked out before its tick."""
        self.trailing: list[tuple[Publisher, Any]] = []
        """Real time: clock and odometry of state k, published once its command is in (or
        after the next state), so that they do not compete with the loop's messages."""
        self.wire = VehicleWire()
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

    @property
    def final(self) -> bool:
        """The state last published ends the run."""
        return self.reason is not None if self.last_k is None else self.k >= self.last_k

    @property
    def end_reason(self) -> str | None:
        """Why the run ended: the climb's reason, or run_for_s when cut mid-climb."""
        return self.reason if self.reason is not None or self.last_k is None else RUN_FOR_REASON

    def outgoing(self, k: int, x: FloatArray) -> Iterator[tuple[Publisher, Any]]:
        """The messages of state k, /bird/state first: it is on the critical path of the loop;
        clock and odometry are not (built lazily, so lockstep publishes the state at once)."""
        stamp_ns = step_stamp_ns(k, self.plant.dt_s)
        derived = derived_quantities(x, self.plant.airframe, self.plant.wind)
        yield self.state_pub, self.wire.state_bytes(stamp_ns, x, derived)
        yield self.clock_pub, self.wire.clock_bytes(stamp_ns)
        yield self.odom_pub, self.wire.odom_bytes(
            stamp_ns, x, on_one_state(ground_velocity_rows, x, 3, self.plant.wind))

    def publish_state(self, outgoing: Iterable[tuple[Publisher, Any]] | None = None) -> None:
        """Publish state k (``outgoing``: its messages when already built)."""
        self.stamp_ns = step_stamp_ns(self.k, self.plant.dt_s)
        if self.schedule is not None:  # real time, after the start-up handshake
            self.latency.published(self.stamp_ns, time.monotonic())
        _publish(outgoing if outgoing is not None else self.outgoing(self.k, self.x))

    def publish_trailing(self) -> None:
        """Real time: publish the clock and odometry of state k if still held back."""
        trailing, self.trailing = self.trailing, []
        _publish(trailing)

    def prepare_next(self, u_CL_per_s: float) -> NextState:
        """State k+1: one RK4 step from state k with the command held, or the initial state of
        a new lap when the climb ended at state k."""
        if self.reason is not None:
            return NextState(x=initial_state(self.config), reason=None, new_lap=True)
        x, reason = step_vehicle(self.x, u_CL_per_s, self.k - self.lap_k0, self.plant)
        return NextState(x=x, reason=reason, new_lap=False)

    def advance(self, nxt: NextState,
                outgoing: Iterable[tuple[Publisher, Any]] | None = None) -> None:
        """Make ``nxt`` state k+1 and publish it."""
        if nxt.new_lap:
            self.lap_k0 = self.k + 1
            self.laps += 1
        self.x, self.reason = nxt.x, nxt.reason
        self.k += 1
        self.publish_state(outgoing)

    def prepare_tick(self, u_CL_per_s: float) -> tuple[NextState, list[tuple[Publisher, Any]]]:
        """Real time: state k+1 and its messages, ready to publish at the tick."""
        nxt = self.prepare_next(u_CL_per_s)
        return nxt, list(self.outgoing(self.k + 1, nxt.x))

    def on_command(self, msg: JointState) -> None:
        """Lockstep: integrate step k with the command answering state k; ignore any other
        stamp. Real time: hold the newest command and time it."""
        if not self.started or self.done:
            return
        stamp_ns = stamp_ns_of(msg.header.stamp)
        if self.realtime:
            self.take_command(stamp_ns, msg)
            return
        if stamp_ns != self.stamp_ns:
            return
        self.last_progress = time.monotonic()
        if self.k == 0:
            self.first_command_at = self.last_progress
        if self.final:
            self.done = True
            return
        self.advance(self.prepare_next(self.finite_command(msg)))

    def finite_command(self, msg: JointState) -> float:
        """dC_L/dt of a command, 0 (C_L held) when it is not finite."""
        u = command_from_msg(msg)
        if not math.isfinite(u):
            self.get_logger().warning(f'non-finite command at step {self.k}; holding C_L')
            u = 0.0
        return u

    def take_command(self, stamp_ns: int, msg: JointState) -> None:
        """Real time: count and time a command and hold it if it is the newest; once state k
        is answered, publish its clock and odometry and work out state k+1."""
        now = time.monotonic()
        self.last_progress = now
        self.commands_received += 1
        if math.isnan(self.first_command_at):
            self.first_command_at = now
        self.latency.received(stamp_ns, now)
        if stamp_ns <= self.stamp_ns:  # a state of this run
            self.held.offer(stamp_ns, self.finite_command(msg))
        if stamp_ns != self.stamp_ns:
            return
        self.publish_trailing()
        if self.finish_by is not None:  # the last state answered
            self.done = True
            return
        if self.schedule is None:  # state 0 answered: the clock starts
            self.schedule = TickSchedule(t0_s=now, period_s=self.plant.dt_s)
        if self.ahead is None:  # the next step can be worked out before its tick
            self.ahead = self.prepare_tick(self.held.u_CL_per_s)

    def wake_at(self) -> float:
        """Monotonic time of the next thing to do in real time (none before state 0's command
        has started the clock)."""
        if self.schedule is None:
            return math.inf
        return self.finish_by if self.finish_by is not None else self.schedule.deadline_s

    def tick(self, now_s: float) -> None:
        """Real time, at or after a deadline: take the tick and publish the next state (worked
        out when the command answering state k arrived, else now with the held command)."""
        if self.finish_by is not None:
            self.done = now_s >= self.finish_by
            return
        self.schedule.take(now_s)
        if self.ahead is None:  # no answer to state k yet: fly on the held command
            if self.reason is None:  # an RK4 step, not the start of a lap
                self.stale_steps += not self.held.answers(self.stamp_ns)
            self.ahead = self.prepare_tick(self.held.u_CL_per_s)
        (nxt, outgoing), self.ahead = self.ahead, None
        unanswered, self.trailing = self.trailing, outgoing[1:]
        self.advance(nxt, outgoing[:1])
        _publish(unanswered)  # state k's clock and odometry, its command not in yet
        if self.final:
            self.finish_by = time.monotonic() + FINAL_COMMAND_WAIT_S

    def report(self) -> dict[str, Any]:
        """Mode, step and laps, with the real-time figures in real time."""
        out = {'mode': self.config.mode, 'dt_s': self.plant.dt_s, 'laps': self.laps}
        if self.realtime and self.schedule is not None:
            out |= {'rate_hz': self.config.rate_hz} | realtime_report(
                self.schedule, self.latency, stale_steps=self.stale_steps,
                commands_received=self.commands_received)
        return out

    def flush(self) -> None:
        """Publish what is held back, then wait until every subscriber has acknowledged what
        was published."""
        self.publish_trailing()
        flush_publishers([self.clock_pub, self.state_pub, self.odom_pub])


def spin_realtime(node: DynamicsNode, stop: StopRequest) -> None:
    """Step ``node`` on its tick clock until done, taking commands while waiting for each tick
    (one persistent wait set, as soaring_common.spin).

    Housekeeping (timers, parameter services) is due every HOUSEKEEPING_S and runs in the slack
    of a tick, once the latest state has been answered, so that it never delays a command in
    flight; when no answer comes it runs HOUSEKEEPING_S late at most. The collector's long-lived
    objects are frozen first, so that a full collection does not stall a tick for ~15 ms.
    """
    gc.freeze()
    executor = SingleThreadedExecutor(context=node.context)
    executor.add_node(node)
    hot = [node.command_sub]
    wait_set = SubscriptionWaitSet(node.context, len(hot))
    due_s = time.monotonic() + HOUSEKEEPING_S
    try:
        while (rclpy.ok(context=node.context) and not node.done and node.error is None
               and not stop.requested):
            now = time.monotonic()
            if now >= node.wake_at():
                drain(node.command_sub)
                node.tick(now)
                continue
            latest = due_s + HOUSEKEEPING_S
            if now >= due_s and (node.ahead is not None or node.schedule is None
                                 or now >= latest):
                executor.spin_once(timeout_sec=0.0)
                due_s = time.monotonic() + HOUSEKEEPING_S
                continue
            wake_s = min(node.wake_at(), due_s if now < due_s else latest)
            wait_set.wait(hot, max(0, int((wake_s - now) * 1e9)))
            drain(node.command_sub)
    finally:
        executor.remove_node(node)
        executor.shutdown(timeout_sec=0.0)


def _publish(outgoing: Iterable[tuple[Publisher, Any]]) -> None:
    for pub, msg in outgoing:
        pub.publish(msg)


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
        if node.realtime:
            node.get_logger().info(f'real time at {node.config.rate_hz:g} Hz: step '
                                   f'{node.plant.dt_s * 1e3:g} ms (dt_s ignored)')
            spin_realtime(node, stop)
        else:
            spin_until(node, [node.command_sub],
                       lambda: node.done or node.error is not None or stop.requested)
    if stop.requested:
        if node.realtime and node.schedule is not None:
            print(f'{STOPPED_PREFIX}{json.dumps(node.report() | {"steps": node.k})}', flush=True)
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
    reason = node.end_reason
    node.get_logger().info(f'climb ended ({reason}) after {node.k} steps, t_f = {t_f:.3f} s')
    done = {'reason': reason, 'steps': node.k, 't_f_s': t_f, 'wall_s': wall_s,
            'first_step_s': wall_s - stepping_s,
            'steady_steps_per_s': (node.k - 1) / stepping_s} | node.report()
    print(f'{NODE_NAME}: done {json.dumps(done)}', flush=True)
    node.destroy_node()
    rclpy.try_shutdown()


if __name__ == '__main__':
    main()
