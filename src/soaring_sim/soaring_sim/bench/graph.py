"""Benchmark of the lockstep graph against the in-process loop of the same climb.

Prints steps per wall second and the real-time factor (simulated s per wall s) of the graph with
its nodes pinned (the loop's three nodes on one CPU, the recorder on the others: the default)
and placed by the OS, runs of the two alternating, and of the in-process loop, with their
ratios, all measured in one run so that a noisy shared machine affects them alike.
"""

from __future__ import annotations

import statistics
import sys
import tempfile
import time
from pathlib import Path

from soaring_common.cli import OneLineParser
from soaring_sim.core.climb import fly_climb
from soaring_sim.core.config import ClimbConfig, config_from_mapping
from soaring_sim.graph.launcher import GraphRun, run_graph
from soaring_sim.graph.supervisor import GraphError


def _graph_run(config: ClimbConfig, pin_cpus: bool) -> GraphRun:
    with tempfile.TemporaryDirectory() as tmp:
        return run_graph(config, Path(tmp) / 'run', progress=False, pin_cpus=pin_cpus)


def _in_process_steps_per_s(config: ClimbConfig, min_wall_s: float = 2.0) -> tuple[float, int]:
    started = time.perf_counter()
    loops = 0
    while time.perf_counter() - started < min_wall_s or loops < 3:
        trajectory = fly_climb(config)
        loops += 1
    steps = len(trajectory.t_s) - 1
    return steps * loops / (time.perf_counter() - started), steps


def main(argv: list[str] | None = None) -> int:
    parser = OneLineParser(prog='bench_graph', description=__doc__)
    parser.add_argument('--repeats', type=int, default=3,
                        help='graph runs of each placement (default 3)')
    parser.add_argument('--dt-s', type=float, default=0.005,
                        help='integration step in s (default 0.005, i.e. 200 Hz)')
    parser.add_argument('--target-rtf', type=float, default=5.0,
                        help='real-time factor the graph should reach (default 5)')
    args = parser.parse_args(argv)
    if args.repeats < 1:
        print('bench_graph: --repeats must be >= 1', file=sys.stderr)
        return 2
    try:
        config = config_from_mapping({'dt_s': args.dt_s})
    except ValueError as exc:
        print(f'bench_graph: {exc}', file=sys.stderr)
        return 2
    rates: dict[bool, list[float]] = {True: [], False: []}
    placement = None
    for i in range(args.repeats):
        for pinned in (True, False):
            try:
                run = _graph_run(config, pinned)
            except GraphError as exc:
                print(f'bench_graph: graph failed: {exc}', file=sys.stderr)
                return 3
            placement = placement or run.placement
            steps, wall_s = run.done['steps'], run.done['wall_s']
            rates[pinned].append(steps / wall_s)
            print(f'graph run {i + 1}/{args.repeats} {"pinned" if pinned else "OS-placed"}: '
                  f'{steps} steps in {wall_s:.3f} s wall -> {steps / wall_s:.0f} steps/s, '
                  f'rtf {run.done["t_f_s"] / wall_s:.2f} (first command after '
                  f'{run.done["first_step_s"] * 1e3:.1f} ms)', flush=True)
    loop_rate, loop_steps = _in_process_steps_per_s(config)
    pinned_rate = statistics.median(rates[True])
    print(f'\nclimb: {config.species}, J_{config.objective}, phi {config.phi_deg:g} deg, '
          f'dt {config.dt_s * 1e3:g} ms ({1 / config.dt_s:g} Hz), {loop_steps} steps')
    print(f'pinned: {placement.describe() if placement else "not possible here (one CPU)"}')
    print(f'{"driver":<28}{"steps/s":>10}{"rtf":>9}')
    for label, rate in (('lockstep graph, pinned', pinned_rate),
                        ('lockstep graph, OS-placed', statistics.median(rates[False])),
                        ('in-process loop', loop_rate)):
        print(f'{label:<28}{rate:>10.0f}{rate * config.dt_s:>9.2f}')
    print(f'pinned / OS-placed: {pinned_rate / statistics.median(rates[False]):.2f}; '
          f'in-process / pinned graph: {loop_rate / pinned_rate:.1f}  (medians of '
          f'{args.repeats} runs each, whole climb including the first command)')
    verdict = 'met' if pinned_rate * config.dt_s >= args.target_rtf else 'MISSED'
    print(f'target: graph rtf >= {args.target_rtf:g} at {1 / config.dt_s:g} Hz (default '
          f'placement): {verdict}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
