"""Benchmark of the lockstep graph against the in-process loop of the same climb.

Prints steps per wall second and the real-time factor (simulated s per wall s) of each, and
their ratio, all measured in one run so that a noisy shared machine affects both alike.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time
from pathlib import Path

from .climb import fly_climb
from .config import config_from_mapping
from .graph import GraphError, run_graph


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog='bench_graph', description=__doc__)
    parser.add_argument('--repeats', type=int, default=3, help='graph runs (default 3)')
    parser.add_argument('--dt-s', type=float, default=0.005,
                        help='integration step in s (default 0.005, i.e. 200 Hz)')
    parser.add_argument('--target-rtf', type=float, default=5.0,
                        help='real-time factor the graph should reach (default 5)')
    args = parser.parse_args(argv)
    try:
        config = config_from_mapping({'dt_s': args.dt_s})
    except ValueError as exc:
        print(f'bench_graph: {exc}', file=sys.stderr)
        return 2
    rates, rtfs, steady_rates = [], [], []
    for i in range(args.repeats):
        with tempfile.TemporaryDirectory() as tmp:
            try:
                run = run_graph(config, Path(tmp) / 'run', progress=False)
            except GraphError as exc:
                print(f'bench_graph: graph failed: {exc}', file=sys.stderr)
                return 3
        steps, wall_s, t_f = run.done['steps'], run.done['wall_s'], run.done['t_f_s']
        rates.append(steps / wall_s)
        rtfs.append(t_f / wall_s)
        steady_rates.append(run.done['steady_steps_per_s'])
        print(f'graph run {i + 1}/{args.repeats}: {steps} steps in {wall_s:.3f} s wall '
              f'-> {steps / wall_s:.0f} steps/s, rtf {t_f / wall_s:.2f} '
              f'(first command after {run.done["first_step_s"] * 1e3:.1f} ms; '
              f'{steady_rates[-1]:.0f} steps/s after it)', flush=True)
    started = time.perf_counter()
    loops = 0
    while time.perf_counter() - started < 2.0 or loops < 3:
        trajectory = fly_climb(config)
        loops += 1
    loop_wall_s = (time.perf_counter() - started) / loops
    loop_steps = len(trajectory.t_s) - 1
    t_f = trajectory.t_s[-1]
    graph_rate = statistics.median(rates)
    graph_rtf = statistics.median(rtfs)
    print(f'\nclimb: {config.species}, J_{config.objective}, phi {config.phi_deg:g} deg, '
          f'dt {config.dt_s * 1e3:g} ms ({1 / config.dt_s:g} Hz), {loop_steps} steps, '
          f't_f {t_f:.3f} s')
    print(f'{"driver":<22}{"steps/s":>12}{"rtf":>10}')
    print(f'{"lockstep graph (med.)":<22}{graph_rate:>12.0f}{graph_rtf:>10.2f}')
    steady = statistics.median(steady_rates)
    print(f'{"  after 1st command":<22}{steady:>12.0f}{steady * config.dt_s:>10.2f}')
    print(f'{"in-process loop":<22}{loop_steps / loop_wall_s:>12.0f}{t_f / loop_wall_s:>10.2f}')
    print(f'in-process / graph speed ratio: {(loop_steps / loop_wall_s) / graph_rate:.1f}')
    verdict = 'met' if graph_rtf >= args.target_rtf else 'MISSED'
    print(f'target: graph rtf >= {args.target_rtf:g} at {1 / config.dt_s:g} Hz over the whole '
          f'climb (median of {args.repeats}): {verdict}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
