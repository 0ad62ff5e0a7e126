"""The real-time bookkeeping without ROS: absolute deadlines, the held command, latencies."""

from __future__ import annotations

import math

import pytest

from soaring_sim.bench.realtime import report_lines
from soaring_sim.core.config import ClimbConfig
from soaring_sim.nodes.messages import Command
from soaring_sim.nodes.realtime_clock import (
    MAX_PENDING,
    CommandLatency,
    HeldCommands,
    TickSchedule,
    realtime_report,
    stepping_config,
)


def test_deadlines_are_absolute_and_a_tick_late_by_more_than_a_period_is_missed() -> None:
    schedule = TickSchedule(t0_s=10.0, period_s=0.002)
    assert schedule.deadline_s == pytest.approx(10.002)
    assert not schedule.take(10.0025)  # 0.5 ms late: on time
    assert schedule.deadline_s == pytest.approx(10.004)  # not shifted by the late wake-up
    assert schedule.take(10.0065)  # 2.5 ms late
    assert not schedule.take(10.0066)  # the catch-up tick, due at 10.006
    assert schedule.missed == 1
    assert schedule.lateness_max_s == pytest.approx(0.0025)
    assert schedule.ticks == 4


def test_schedule_does_not_drift_over_many_ticks() -> None:
    schedule = TickSchedule(t0_s=1000.0, period_s=1 / 500)
    for _ in range(30_000):
        schedule.take(schedule.deadline_s)
    assert schedule.deadline_s == pytest.approx(1000.0 + 30_001 / 500, abs=1e-9)
    assert schedule.missed == 0


def test_held_command_is_the_newest_by_stamp_and_zero_before_any() -> None:
    held = HeldCommands(1)
    assert held.joined == Command(0.0, 0.0) and not held.answers(0)
    assert held.offer(0, 5, Command(0.3, 0.0))
    assert not held.offer(0, 4, Command(-1.0, 0.0))  # an older answer never replaces a newer one
    assert held.joined == Command(0.3, 0.0)
    assert held.answers(5) and not held.answers(6)


def test_held_commands_of_two_topics_join_and_answer_only_together() -> None:
    """The ESC's lift rate (with a roll ESC's 0.1 rad/s) and the guidance's roll rate: summed
    channel by channel; a state is answered once both topics hold its stamp."""
    held = HeldCommands(2)
    held.offer(0, 7, Command(0.3, 0.1))
    assert not held.answers(7)
    held.offer(1, 7, Command(0.0, -0.5))
    assert held.answers(7) and held.joined == pytest.approx(Command(0.3, -0.4))
    held.offer(1, 8, Command(0.0, 0.2))
    assert not held.answers(8) and held.joined == pytest.approx(Command(0.3, 0.3))


def test_latency_is_timed_per_stamp_once() -> None:
    latency = CommandLatency()
    latency.published(0, 1.000)
    latency.published(2_000_000, 1.002)
    assert latency.received(2_000_000, 1.0035) == pytest.approx(1.5)
    assert latency.received(2_000_000, 1.004) is None  # a duplicate
    assert latency.received(7, 1.004) is None  # never published
    assert latency.received(0, 1.004) == pytest.approx(4.0)
    figures = latency.percentiles_ms()
    assert figures['latency_ms_max'] == pytest.approx(4.0)
    assert figures['latency_ms_p50'] == pytest.approx(2.75)


def test_pending_states_are_bounded() -> None:
    latency = CommandLatency()
    for k in range(MAX_PENDING + 5):
        latency.published(k, float(k))
    assert len(latency.published_at_s) == MAX_PENDING
    assert latency.received(0, 1.0) is None


def test_report_of_a_run_without_commands_has_nan_latencies() -> None:
    report = realtime_report(TickSchedule(t0_s=0.0, period_s=0.005), CommandLatency(),
                             stale_steps=3, commands_received=0)
    assert report['missed_deadlines'] == 0 and report['stale_steps'] == 3
    assert all(math.isnan(report[k]) for k in ('latency_ms_p50', 'latency_ms_p99',
                                               'latency_ms_max'))


def test_real_time_steps_one_over_rate_and_lockstep_keeps_dt() -> None:
    assert stepping_config(ClimbConfig(mode='realtime', rate_hz=500.0)).dt_s == 0.002
    assert stepping_config(ClimbConfig(dt_s=0.001, rate_hz=500.0)).dt_s == 0.001


def test_benchmark_report_gives_figures_and_verdicts() -> None:
    done = {'steps': 30_000, 'laps': 11, 'wall_s': 60.02, 't_f_s': 60.0, 'reason': 'run_for_s',
            'rate_hz': 500.0, 'dt_s': 0.002, 'missed_deadlines': 45, 'stale_steps': 300,
            'commands_received': 29_990, 'lateness_ms_max': 4.0, 'latency_ms_p50': 0.9,
            'latency_ms_p99': 1.5, 'latency_ms_max': 6.0}
    text = '\n'.join(report_lines(done, target_missed_pct=0.1, target_p99_ms=2.0))
    assert '45 (0.150% of steps' in text and '300 (1.000% of steps)' in text
    assert 'missed deadlines <= 0.1% of steps: MISSED' in text
    assert 'p99 latency < 2 ms: met' in text
