"""Where the graph's node processes run: the loop's three nodes on one CPU, the recorder on the
others.

A lockstep step is serial (state -> measurement -> command), so the dynamics, sensor and ESC
never need two CPUs at once. On one CPU their hand-offs are same-CPU wake-ups (no
inter-processor interrupt, warm caches) and the recorder, which takes every message of the run,
has the other CPUs to itself; on this 2-core machine that made the lockstep graph 1.2-1.9x
faster in most runs, most when the shared host was slow (``bench_graph`` measures both
placements in one run). Real-time runs are
not pinned (see ``graph.run_graph``).
"""

from __future__ import annotations

import os
from dataclasses import dataclass

LOOP_NODES = ('dynamics', 'wind_sensor', 'esc_controller')


@dataclass(frozen=True)
class CpuPlacement:
    """CPU sets of the loop's nodes and of the recorder."""

    loop: frozenset[int]
    recorder: frozenset[int]

    def of(self, node: str) -> frozenset[int]:
        return self.loop if node in LOOP_NODES else self.recorder

    def describe(self) -> str:
        return (f'loop nodes on CPU {",".join(map(str, sorted(self.loop)))}, recorder on CPU '
                f'{",".join(map(str, sorted(self.recorder)))}')


def split_cpus(available: set[int] | None = None) -> CpuPlacement | None:
    """The last usable CPU for the loop, the others for the recorder; None where there is a
    single CPU or the platform cannot pin processes."""
    if available is None:
        if not hasattr(os, 'sched_getaffinity'):
            return None
        available = os.sched_getaffinity(0)
    cpus = sorted(available)
    if len(cpus) < 2:
        return None
    return CpuPlacement(loop=frozenset(cpus[-1:]), recorder=frozenset(cpus[:-1]))
