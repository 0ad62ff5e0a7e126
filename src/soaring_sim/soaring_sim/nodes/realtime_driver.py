"""Real time: the vehicle steps on the wall clock at ``rate_hz`` with an integration step of
1 / rate_hz (``dt_s`` is ignored).

Start-up: state 0 is published and the tick clock starts when its command arrives, so that the
loop is known to be matched over DDS (the wait that lockstep reports as ``first_step_s``) and
discovery is not counted as stepping. Then tick n is due at t0 + n / rate_hz (t0: command 0
taken) and publishes state n; in between, the node waits for commands with a timeout (in the
EventsExecutor or on its wait set: ``hop_executor``), taking them as they come, and holds the
newest (zero-order hold). It never waits for the controller again. State k+1 is the step from
state k with the command held at tick k+1: worked out as soon as the command answering state k
arrives (the held one cannot change before the tick), else at the tick with the older command
held. Each tick publishes /bird/state at once; /clock and /bird/odom follow when that state's
command is in (or after the next state), off the loop's critical path.

Counted (see soaring_sim.nodes.realtime_clock): missed deadlines (a tick starting more than one
period late; late ticks run back to back, none is skipped), stale steps (the held command does
not answer the state the step starts from) and the latency of every command after command 0
(publishing state k to taking the command stamped with its time). After the last state the
node waits up to FINAL_COMMAND_WAIT_S for its answer, so the bag holds it.
"""

from __future__ import annotations

import math
import time
from typing import TYPE_CHECKING, Any

from soaring_common.hop import InputMessage
from soaring_common.signals import StopRequest
from soaring_common.spin import spin_until
from soaring_sim.nodes.realtime_clock import (
    CommandLatency,
    HeldCommand,
    TickSchedule,
    realtime_report,
)

if TYPE_CHECKING:
    from soaring_sim.nodes.dynamics_node import DynamicsNode, NextState, Outgoing

FINAL_COMMAND_WAIT_S = 0.5
"""How long to wait for the command answering the last state."""
HOUSEKEEPING_S = 0.05


class RealtimeDriver:
    """Steps the node on its tick clock with the newest command held."""

    def __init__(self, node: DynamicsNode) -> None:
        self.node = node
        self.held = HeldCommand()
        self.latency = CommandLatency()
        self.schedule: TickSchedule | None = None
        self.stale_steps = 0
        self.commands_received = 0
        self.finish_by: float | None = None
        """The last state is out; wait for its command until then."""
        self.ahead: tuple[NextState, Outgoing] | None = None
        """State k+1 and its messages, worked out before its tick."""
        self.trailing: Outgoing = []
        """Clock and odometry of state k, published once its command is in (or after the
        next state), so that they do not compete with the loop's messages."""

    def published(self, stamp_ns: int) -> None:
        """State ``stamp_ns`` went out (timed once the clock runs)."""
        if self.schedule is not None:
            self.latency.published(stamp_ns, time.monotonic())

    def on_command(self, stamp_ns: int, msg: InputMessage, now_s: float) -> None:
        """Count and time a command and hold it if it is the newest; once state k is answered,
        publish its clock and odometry and work out state k+1."""
        node = self.node
        self.commands_received += 1
        self.latency.received(stamp_ns, now_s)
        if stamp_ns <= node.stamp_ns:  # a state of this run
            self.held.offer(stamp_ns, node.finite_command(msg))
        if stamp_ns != node.stamp_ns:
            return
        self.publish_trailing()
        if self.finish_by is not None:  # the last state answered
            node.done = True
            return
        if self.schedule is None:  # state 0 answered: the clock starts
            self.schedule = TickSchedule(t0_s=now_s, period_s=node.vehicle.dt_s)
        if self.ahead is None:  # the next step can be worked out before its tick
            self.ahead = self.prepare_tick()

    def prepare_tick(self) -> tuple[NextState, Outgoing]:
        """State k+1 with the held command and its messages, ready to publish at the tick."""
        node = self.node
        nxt = node.prepare_next(self.held.u_CL_per_s)
        return nxt, list(node.outgoing(node.k + 1))

    def wake_at(self) -> float:
        """Monotonic time of the next thing to do (none before state 0's command has started
        the clock)."""
        if self.schedule is None:
            return math.inf
        return self.finish_by if self.finish_by is not None else self.schedule.deadline_s

    def tick(self, now_s: float) -> None:
        """At or after a deadline: take the tick and publish the next state (worked out when
        the command answering state k arrived, else now with the held command)."""
        node = self.node
        if self.finish_by is not None:
            node.done = now_s >= self.finish_by
            return
        self.schedule.take(now_s)
        if self.ahead is None:  # no answer to state k yet: fly on the held command
            if node.reason is None:  # a step, not the start of a lap
                self.stale_steps += not self.held.answers(node.stamp_ns)
            self.ahead = self.prepare_tick()
        (nxt, outgoing), self.ahead = self.ahead, None
        unanswered, self.trailing = self.trailing, outgoing[1:]
        node.advance(nxt, outgoing[:1])
        node.send(unanswered)  # state k's clock and odometry, its command not in yet
        if node.final:
            self.finish_by = time.monotonic() + FINAL_COMMAND_WAIT_S

    def publish_trailing(self) -> None:
        """Publish the clock and odometry of state k if still held back."""
        trailing, self.trailing = self.trailing, []
        self.node.send(trailing)

    def run(self, stop: StopRequest) -> None:
        """Step on the tick clock until done, taking commands while waiting for each tick.

        Housekeeping runs in the slack of a tick, once the latest state has been answered, so
        that it never delays a command in flight; when no answer comes it runs HOUSEKEEPING_S
        late at most.
        """
        node = self.node
        node.get_logger().info(f'real time at {node.config.rate_hz:g} Hz: step '
                               f'{node.vehicle.dt_s * 1e3:g} ms (dt_s ignored)')
        spin_until(node, [node.command_sub],
                   lambda: node.done or node.error is not None or stop.requested,
                   housekeeping_s=HOUSEKEEPING_S, deadline_s=self.wake_at,
                   on_deadline=self.tick,
                   housekeeping_now=lambda: self.ahead is not None or self.schedule is None,
                   executor=node.hop_executor)

    def report(self) -> dict[str, Any]:
        """The real-time figures, once the clock has started."""
        if self.schedule is None:
            return {}
        return {'rate_hz': self.node.config.rate_hz} | realtime_report(
            self.schedule, self.latency, stale_steps=self.stale_steps,
            commands_received=self.commands_received)
