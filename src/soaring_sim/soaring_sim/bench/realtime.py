"""Benchmark of the real-time mode: the graph flown on the wall clock at --rate-hz for
--duration-s (new laps of the climb from the initial state while time remains).

Prints the steps flown, missed deadlines (ticks started more than one period late) as a count
and a share of the steps, steps flown on a stale command, and the command latency (publishing
state k to receiving the command stamped with its time) at p50, p99 and max, against the
targets. It prints figures; it is not a pass/fail test (exit 0 whatever the verdicts).

``--compare NAME ...`` measures alternatives of the nodes' inputs against the default in rounds
(soaring_sim.bench.setups; --repeats rounds of --duration-s each) and prints, per set-up, the
medians of missed deadlines and of the p99 latency over the rounds:

{alternatives}
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import sys
import tempfile
from pathlib import Path
from typing import Any

from soaring_common.cli import OneLineParser
from soaring_common.command_errors import failing, refusing, run_command
from soaring_common.exit_codes import EXIT_RUN_FAILED
from soaring_common.outputs import output_dir
from soaring_sim.bench.setups import (
    DEFAULT,
    HOP_ALTERNATIVES,
    describe,
    graph_run,
    rounds,
)
from soaring_sim.core.config import ClimbConfig, config_from_mapping
from soaring_sim.graph.launcher import run_graph
from soaring_sim.graph.supervisor import GraphError

__doc__ = __doc__.format(alternatives=describe(HOP_ALTERNATIVES))

START_UP_ALLOWANCE_S = 120.0
"""Wall time allowed on top of --duration-s before the run is abandoned."""


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(prog='soaring bench_realtime', description=__doc__)
    parser.add_argument('--rate-hz', type=float, default=500.0,
                        help='steps per wall second; the step is 1 / rate (default 500)')
    parser.add_argument('--duration-s', type=float, default=60.0,
                        help='simulated (= wall) time to fly, s (default 60)')
    parser.add_argument('--target-missed-pct', type=float, default=0.1,
                        help='largest share of missed deadlines, %% of steps (default 0.1)')
    parser.add_argument('--target-p99-ms', type=float, default=2.0,
                        help='p99 command latency must stay below this, ms (default 2)')
    parser.add_argument('--compare', nargs='+', choices=sorted(HOP_ALTERNATIVES), default=[],
                        metavar='NAME', help='alternatives to measure against the default in '
                                             f'rounds ({", ".join(HOP_ALTERNATIVES)})')
    parser.add_argument('--repeats', type=int, default=3,
                        help='rounds of --compare (default 3)')
    parser.add_argument('--out', type=Path, default=None,
                        help='keep the run (bag, logs, params) here instead of a temporary dir')
    return parser


def report_lines(done: dict[str, Any], *, target_missed_pct: float,
                 target_p99_ms: float) -> list[str]:
    """The benchmark's figures and verdicts from the dynamics node's ``done`` report."""
    steps = int(done['steps'])
    missed_pct = 100.0 * done['missed_deadlines'] / steps
    stale_pct = 100.0 * done['stale_steps'] / steps
    p99_ms = done['latency_ms_p99']

    def verdict(ok: bool) -> str:
        return 'met' if ok else 'MISSED'

    return [
        f'real-time graph at {done["rate_hz"]:g} Hz (step {done["dt_s"] * 1e3:g} ms): '
        f'{steps} steps ({done["laps"]} laps) in {done["wall_s"]:.2f} s wall, '
        f't_f {done["t_f_s"]:.3f} s, end {done["reason"]}',
        f'missed deadlines   {done["missed_deadlines"]} ({missed_pct:.3f}% of steps; largest '
        f'lateness {done["lateness_ms_max"]:.2f} ms)',
        f'stale steps        {done["stale_steps"]} ({stale_pct:.3f}% of steps)',
        f'commands received  {done["commands_received"]}',
        f'command latency    p50 {done["latency_ms_p50"]:.3f} ms, p99 {p99_ms:.3f} ms, '
        f'max {done["latency_ms_max"]:.3f} ms',
        f'target: missed deadlines <= {target_missed_pct:g}% of steps: '
        f'{verdict(missed_pct <= target_missed_pct)}',
        f'target: p99 latency < {target_p99_ms:g} ms: '
        f'{verdict(math.isfinite(p99_ms) and p99_ms < target_p99_ms)}',
    ]


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    return run_command('soaring bench_realtime', lambda: _bench(args))


def _bench(args: argparse.Namespace) -> int:
    """The run (or rounds) of ``args`` and their figures; raises CommandEnd on bad input or a
    failed graph (soaring_common.command_errors)."""
    with refusing(ValueError):
        config = config_from_mapping({'mode': 'realtime', 'rate_hz': args.rate_hz})
        if not (math.isfinite(args.duration_s) and args.duration_s > 0.0):
            raise ValueError(f'--duration-s must be > 0, got {args.duration_s!r}')
    if args.out is not None:
        output_dir(args.out)
    if args.compare:
        return compare(config, args)
    print(f'soaring bench_realtime: flying {config.species} J_{config.objective} at '
          f'{config.rate_hz:g} Hz for {args.duration_s:g} s ...', flush=True)
    load_before = os.getloadavg()[0]
    with tempfile.TemporaryDirectory() as tmp:
        out = args.out if args.out is not None else Path(tmp) / 'run'
        with failing(GraphError, prefix='graph failed: ', code=EXIT_RUN_FAILED):
            run = run_graph(config, out, timeout_s=args.duration_s + START_UP_ALLOWANCE_S,
                            progress=False, node_params={'run_for_s': args.duration_s})
    if run.interrupted or 'latency_ms_p99' not in run.done:
        print('soaring bench_realtime: the run did not finish', file=sys.stderr)
        return 3
    for line in report_lines(run.done, target_missed_pct=args.target_missed_pct,
                             target_p99_ms=args.target_p99_ms):
        print(line)
    print(f'machine: {os.cpu_count()} cores, 1-min load average {load_before:.2f} before the '
          f'run, {os.getloadavg()[0]:.2f} after (other work competes with the graph)')
    return 0


def compare(config: ClimbConfig, args: argparse.Namespace) -> int:
    """The default and ``args.compare`` in rounds: missed deadlines and p99 latency of each."""
    if args.repeats < 1:
        print('soaring bench_realtime: --repeats must be >= 1', file=sys.stderr)
        return 2
    setups = {'default': DEFAULT} | {name: HOP_ALTERNATIVES[name] for name in args.compare}
    missed: dict[str, list[float]] = {name: [] for name in setups}
    p99: dict[str, list[float]] = {name: [] for name in setups}
    for i, name in rounds(list(args.compare), args.repeats):
        with failing(GraphError, prefix=f'graph failed ({name}): ', code=EXIT_RUN_FAILED):
            run = graph_run(config, setups[name], args.duration_s,
                            timeout_s=args.duration_s + START_UP_ALLOWANCE_S)
        done = run.done
        if 'latency_ms_p99' not in done:
            print(f'soaring bench_realtime: the {name} run did not finish', file=sys.stderr)
            return 3
        missed[name].append(100.0 * done['missed_deadlines'] / done['steps'])
        p99[name].append(done['latency_ms_p99'])
        print(f'round {i + 1}/{args.repeats} {name:<14} {done["steps"]} steps: missed '
              f'{missed[name][-1]:.3f}%, latency p50 {done["latency_ms_p50"]:.3f} ms, p99 '
              f'{p99[name][-1]:.3f} ms, max {done["latency_ms_max"]:.2f} ms', flush=True)
    print(f'\nreal time at {config.rate_hz:g} Hz, {args.duration_s:g} s per run, medians of '
          f'{args.repeats} rounds (targets: missed <= {args.target_missed_pct:g}%, p99 < '
          f'{args.target_p99_ms:g} ms)')
    print(f'{"set-up":<16}{"missed %":>10}{"p99 ms":>9}  fewer misses than the default in')
    for name in setups:
        fewer = sum(a < b for a, b in zip(missed[name], missed['default'], strict=True))
        print(f'{name:<16}{statistics.median(missed[name]):>10.3f}'
              f'{statistics.median(p99[name]):>9.3f}'
              + ('' if name == 'default' else f'  {fewer} of {args.repeats} rounds'))
    return 0


if __name__ == '__main__':
    sys.exit(main())
