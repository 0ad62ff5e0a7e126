"""Bookkeeping of the dynamics node's real-time mode, without ROS: the tick schedule, the held
command and the command latencies.

- **Schedule.** Tick n is due at t0 + n / rate_hz (absolute deadlines, so waking late never
  shifts later ticks). A tick that starts more than one period after its deadline, i.e. after
  the following tick was already due, is a **missed deadline**: the scheduler fell behind. Late
  ticks are not skipped; they run back to back until the schedule is caught up, so simulated
  time stays locked to the wall clock.
- **Held command.** Zero-order hold on the newest command received (by stamp); 0 until the first
  arrives (the dynamics node starts its clock on the command answering state 0). A step is
  **stale** when the held command does not answer the state it starts from.
- **Latency.** For every command that arrives, wall time from publishing the state it answers
  (by stamp) to taking the command.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from soaring_common.settings import Setting
from soaring_sim.core.config import ClimbConfig, validate
from soaring_sim.nodes.messages import Command

REALTIME_TARGET_SETTINGS: dict[str, Setting] = {s.name: s for s in (
    Setting(name='max_missed_pct', kind=float, default=0.1, unit='%', low=0.0,
            doc='share of steps whose deadline a real-time run may miss before it warns'),
    Setting(name='max_p99_latency_ms', kind=float, default=2.0, unit='ms', low=0.0,
            low_open=True, doc='p99 command latency above which a real-time run warns'),
)}
"""What a real-time run is held to (soaring demo warns, bench_realtime gives a verdict)."""


def realtime_misses(done: dict[str, Any], *, max_missed_pct: float,
                    max_p99_latency_ms: float) -> list[str]:
    """What a real-time run's report (the dynamics node's figures) misses of its targets, one
    phrase each ([] when it meets them)."""
    steps = max(1, int(done.get('steps') or 0))
    missed_pct = 100.0 * float(done.get('missed_deadlines') or 0) / steps
    p99 = float(done.get('latency_ms_p99', math.nan))
    out = []
    if missed_pct > max_missed_pct:
        out.append(f'missed {missed_pct:.2f}% of its deadlines (target <= {max_missed_pct:g}%)')
    if not (math.isfinite(p99) and p99 < max_p99_latency_ms):
        out.append(f'p99 command latency {p99:.3g} ms (target < {max_p99_latency_ms:g} ms)')
    return out


MAX_PENDING = 10_000
"""States remembered while awaiting their command (oldest forgotten first)."""


def stepping_config(config: ClimbConfig) -> ClimbConfig:
    """``config`` with the step its mode integrates: dt_s in lockstep, 1 / rate_hz in real time
    (where dt_s is ignored)."""
    if config.mode != 'realtime':
        return config
    return validate(dataclasses.replace(config, dt_s=1.0 / config.rate_hz))


@dataclass(kw_only=True)
class TickSchedule:
    """Absolute deadlines t0 + n * period_s, with the missed ones counted."""

    t0_s: float
    period_s: float
    ticks: int = 1
    """Index of the next tick due (tick 0, at t0, is the start)."""
    missed: int = 0
    lateness_max_s: float = 0.0

    @property
    def deadline_s(self) -> float:
        """When the next tick is due."""
        return self.t0_s + self.ticks * self.period_s

    def take(self, now_s: float) -> bool:
        """Account the next tick as started at ``now_s``; True when its deadline was missed."""
        lateness_s = now_s - self.deadline_s
        self.ticks += 1
        self.lateness_max_s = max(self.lateness_max_s, lateness_s)
        missed = lateness_s > self.period_s
        self.missed += missed
        return missed


@dataclass
class HeldCommands:
    """Zero-order hold on the newest command of each command topic (by stamp), joined: the
    topics' lift rates and roll rates summed (soaring_sim.nodes.messages.Command); 0 before
    any."""

    topics: int = 1
    held: list[tuple[int | None, Command]] = field(default_factory=list)

    def __post_init__(self) -> None:
        self.held = [(None, Command(0.0, 0.0))] * self.topics

    def offer(self, index: int, stamp_ns: int, command: Command) -> bool:
        """Hold topic ``index``'s command if it is newer than the one held; True when held."""
        stamp, _ = self.held[index]
        if stamp is not None and stamp_ns <= stamp:
            return False
        self.held[index] = (stamp_ns, command)
        return True

    @property
    def joined(self) -> Command:
        """The held commands, summed channel by channel."""
        return Command(sum(c.u_CL_per_s for _, c in self.held),
                       sum(c.u_phi_radps for _, c in self.held))

    def answers(self, stamp_ns: int) -> bool:
        """Whether every topic's held command answers the state stamped ``stamp_ns``."""
        return all(stamp == stamp_ns for stamp, _ in self.held)


@dataclass
class CommandLatency:
    """Wall time from publishing each state to receiving the command stamped with its time."""

    published_at_s: dict[int, float] = field(default_factory=dict)
    latencies_ms: list[float] = field(default_factory=list)

    def published(self, stamp_ns: int, now_s: float) -> None:
        """State ``stamp_ns`` went out at ``now_s``."""
        self.published_at_s[stamp_ns] = now_s
        if len(self.published_at_s) > MAX_PENDING:
            del self.published_at_s[next(iter(self.published_at_s))]

    def received(self, stamp_ns: int, now_s: float) -> float | None:
        """Latency in ms of the command answering ``stamp_ns`` taken at ``now_s`` (None for a
        state not published here or already answered)."""
        sent_s = self.published_at_s.pop(stamp_ns, None)
        if sent_s is None:
            return None
        latency_ms = (now_s - sent_s) * 1e3
        self.latencies_ms.append(latency_ms)
        return latency_ms

    def percentiles_ms(self) -> dict[str, float]:
        """latency_ms_p50, _p99 and _max (NaN when no command arrived)."""
        if not self.latencies_ms:
            return {'latency_ms_p50': math.nan, 'latency_ms_p99': math.nan,
                    'latency_ms_max': math.nan}
        p50, p99 = np.percentile(self.latencies_ms, [50.0, 99.0])
        return {'latency_ms_p50': float(p50), 'latency_ms_p99': float(p99),
                'latency_ms_max': float(np.max(self.latencies_ms))}


def realtime_report(schedule: TickSchedule, latency: CommandLatency, *, stale_steps: int,
                    commands_received: int) -> dict[str, Any]:
    """The real-time figures of a run, as the dynamics node reports them in its ``done`` line."""
    return {'missed_deadlines': schedule.missed,
            'stale_steps': stale_steps, 'commands_received': commands_received,
            'lateness_ms_max': schedule.lateness_max_s * 1e3} | latency.percentiles_ms()
