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
from collections.abc import Callable
from typing import Any

from soaring_common.hop import InputMessage
from soaring_common.signals import StopRequest
from soaring_common.spin import Deadline, spin_events, spin_wait_set
from soaring_sim.nodes.realtime_clock import (
    CommandLatency,
    HeldCommands,
    TickSchedule,
    realtime_report,
)
from soaring_sim.nodes.stepping import NextState, Outgoing, Stepping

FINAL_COMMAND_WAIT_S = 0.5
"""How long to wait for the command answering the last state."""
HOUSEKEEPING_S = 0.05


class RealtimeDriver:
    """Steps the node on its tick clock with the newest command held."""

    def __init__(self, node: Stepping) -> None:
        self.node = node
        self.finished = False
        """The last state is answered (or its wait is over): the run is over."""
        self.held = HeldCommands(node.command_count)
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

    def on_command(self, stamp_ns: int, index: int, msg: InputMessage, now_s: float) -> bool:
        """Count and time a command of command topic ``index`` and hold it if it is that
        topic's newest; once every topic has answered state k, publish its clock and odometry
        and work out state k+1. Every command counts as progress (True)."""
        node = self.node
        self.commands_received += 1
        self.latency.received(stamp_ns, now_s)
        if stamp_ns <= node.stamp_ns:  # a state of this run
            self.held.offer(index, stamp_ns, node.finite_part(msg))
        if stamp_ns != node.stamp_ns or not self.held.answers(stamp_ns):
            return True
        self.publish_trailing()
        if self.finish_by is not None:  # the last state answered
            self.finished = True
            return True
        if self.schedule is None:  # state 0 answered: the clock starts
            self.schedule = TickSchedule(t0_s=now_s, period_s=node.dt_s)
        if self.ahead is None:  # the next step can be worked out before its tick
            self.ahead = self.prepare_tick()
        return True

    def prepare_tick(self) -> tuple[NextState, Outgoing]:
        """State k+1 with the held command and its messages, ready to publish at the tick."""
        node = self.node
        nxt = node.prepare_next(self.held.joined)
        return nxt, node.next_outgoing()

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
            self.finished = now_s >= self.finish_by
            return
        self.schedule.take(now_s)
        if self.ahead is None:  # no answer to state k yet: fly on the held command
            if not node.starts_lap:  # a step, not the start of a lap
                self.stale_steps += not self.held.answers(node.stamp_ns)
            self.ahead = self.prepare_tick()
        (nxt, outgoing), self.ahead = self.ahead, None
        unanswered, self.trailing = self.trailing, outgoing[1:]
        sent_s = time.monotonic()
        node.publish_next(nxt, outgoing[:1])
        self.latency.published(node.stamp_ns, sent_s)
        node.send(unanswered)  # state k's clock and odometry, its command not in yet
        if node.final:
            self.finish_by = time.monotonic() + FINAL_COMMAND_WAIT_S

    def publish_trailing(self) -> None:
        """Publish the clock and odometry of state k if still held back."""
        trailing, self.trailing = self.trailing, []
        self.node.send(trailing)

    def run(self, stop: StopRequest, failed: Callable[[], bool]) -> None:
        """Step on the tick clock until done, taking commands while waiting for each tick.

        Housekeeping runs in the slack of a tick, once the latest state has been answered, so
        that it never delays a command in flight; when no answer comes it runs HOUSEKEEPING_S
        late at most.
        """
        node = self.node
        ros_node = node.ros_node
        ros_node.get_logger().info(f'real time at {node.rate_hz:g} Hz: step '
                                   f'{node.dt_s * 1e3:g} ms (dt_s ignored)')
        hot = node.hot_subscriptions
        deadline = Deadline(due_s=self.wake_at, run=self.tick)

        def over() -> bool:
            return self.finished or failed() or stop.requested
        if node.hop_executor == 'wait_set':
            spin_wait_set(ros_node, hot, over, housekeeping_s=HOUSEKEEPING_S, deadline=deadline,
                          housekeeping_now=lambda: self.ahead is not None or self.schedule is None)
        else:  # the EventsExecutor runs timers and services itself, whenever they are due
            spin_events(ros_node, hot, over, longest_wait_s=HOUSEKEEPING_S, deadline=deadline)

    def report(self) -> dict[str, Any]:
        """The real-time figures, once the clock has started."""
        if self.schedule is None:
            return {}
        return {'rate_hz': self.node.rate_hz} | realtime_report(
            self.schedule, self.latency, stale_steps=self.stale_steps,
            commands_received=self.commands_received)
