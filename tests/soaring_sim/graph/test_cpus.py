"""Placement of the graph's processes on CPUs."""

from __future__ import annotations

import os
import sys

import pytest

from soaring_sim.graph.cpus import CpuPlacement, split_cpus
from soaring_sim.graph.launcher import ros_environment
from soaring_sim.graph.supervisor import Supervisor


def test_the_last_cpu_takes_the_loop_and_the_others_the_recorder() -> None:
    assert split_cpus({0, 1}) == CpuPlacement(loop=frozenset({1}), recorder=frozenset({0}))
    placement = split_cpus({5, 0, 2})
    assert placement.of('dynamics') == placement.of('wind_sensor') == frozenset({5})
    assert placement.of('esc_controller') == frozenset({5})
    assert placement.of('recorder') == frozenset({0, 2})
    assert placement.describe() == 'loop nodes on CPU 5, recorder on CPU 0,2'
    assert split_cpus({3}) is None


@pytest.mark.skipif(not hasattr(os, 'sched_getaffinity') or len(os.sched_getaffinity(0)) < 2,
                    reason='needs two CPUs to pin to')
def test_a_started_node_runs_on_its_cpus_at_its_niceness(tmp_path) -> None:
    cpu = max(os.sched_getaffinity(0))
    sup = Supervisor(tmp_path, ros_environment())
    sup.start('probe', [sys.executable, '-c',
                        'import os; print(sorted(os.sched_getaffinity(0)), os.nice(0))'],
              niceness=3, cpus=frozenset({cpu}))
    assert sup.procs['probe'].wait(timeout=30) == 0
    assert sup.log_text('probe').split() == [f'[{cpu}]', str(os.nice(0) + 3)]
