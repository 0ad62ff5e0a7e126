"""Benchmark of the lockstep graph: its default set-up against alternatives, in interleaved
runs, beside the in-process loop of the same climb.

    bench_graph                                   # default against every alternative
    bench_graph --compare wait-set best-effort    # only these
    bench_graph --repeats 6 --run-for-s 40

Each round flies the default graph and then each alternative, the order rotating from round
to round (soaring_sim.bench.setups), so that a slow period of the shared machine hits them
alike; every alternative is reported with the median of its steps per second and the median of
its ratio to the default run of the same round. The rate is the steady one, after the first
command (which also waits for the sensor-ESC link to be discovered). The alternatives:

{alternatives}
"""

from __future__ import annotations

import argparse
import statistics
import sys

from soaring_common.cli import OneLineParser, positive_float
from soaring_common.command_errors import CommandEnd, failing, refusing, run_command
from soaring_common.exit_codes import EXIT_BAD_INPUT, EXIT_RUN_FAILED
from soaring_common.hop import HOP_SETTINGS
from soaring_sim.bench.reference_loop import in_process_steps_per_s
from soaring_sim.bench.setups import DEFAULT, HOP_ALTERNATIVES, SetUp, describe, graph_run, rounds
from soaring_sim.core.config import config_from_mapping
from soaring_sim.graph.supervisor import GraphError

ALTERNATIVES = {'os-placed': SetUp('the nodes placed by the OS, not pinned (the default pins the '
                                   "loop's three nodes to one CPU and the recorder to the "
                                   'others: soaring_sim.graph.cpus)', pin_cpus=False),
                **HOP_ALTERNATIVES}
__doc__ = __doc__.format(alternatives=describe(ALTERNATIVES))


def main(argv: list[str] | None = None) -> int:
    parser = OneLineParser(prog='soaring bench_graph', description=__doc__)
    parser.add_argument('--compare', nargs='*', choices=sorted(ALTERNATIVES),
                        default=list(ALTERNATIVES), metavar='NAME',
                        help=f'alternatives to measure against the default '
                             f'(default: all of {", ".join(ALTERNATIVES)})')
    parser.add_argument('--repeats', type=int, default=3,
                        help='rounds: runs of each set-up (default 3)')
    parser.add_argument('--run-for-s', type=positive_float, default=20.0,
                        help='simulated seconds per run, flown in laps of the climb '
                             '(default 20)')
    parser.add_argument('--dt-s', type=positive_float, default=0.005,
                        help='integration step in s (default 0.005, i.e. 200 Hz)')
    parser.add_argument('--target-rtf', type=positive_float, default=8.0,
                        help='real-time factor the default graph should reach (default 8)')
    args = parser.parse_args(argv)
    return run_command('soaring bench_graph', lambda: _bench(args))


def _bench(args: argparse.Namespace) -> int:
    """The rounds of ``args`` and their table; raises CommandEnd on bad input or a failed
    graph (soaring_common.command_errors)."""
    if args.repeats < 1:
        raise CommandEnd(EXIT_BAD_INPUT, '--repeats must be >= 1')
    with refusing(ValueError):
        config = config_from_mapping({'dt_s': args.dt_s})
    setups = {'default': DEFAULT} | {name: ALTERNATIVES[name] for name in args.compare}
    rates: dict[str, list[float]] = {name: [] for name in setups}
    placement = None
    for i, name in rounds(list(args.compare), args.repeats):
        with failing(GraphError, prefix=f'graph failed ({name}): ', code=EXIT_RUN_FAILED):
            run = graph_run(config, setups[name], args.run_for_s)
        if name == 'default':
            placement = placement or run.placement
        rate = run.done['steady_steps_per_s']
        rates[name].append(rate)
        print(f'round {i + 1}/{args.repeats} {name:<12} {run.done["steps"]} steps in '
              f'{run.done["wall_s"]:.2f} s wall: {rate:.0f} steps/s steady, rtf '
              f'{rate * config.dt_s:.2f}', flush=True)
    loop_rate = in_process_steps_per_s(config)
    default_rate = statistics.median(rates['default'])
    print(f'\nclimb: {config.species}, J_{config.objective}, phi {config.phi_deg:g} deg, '
          f'dt {config.dt_s * 1e3:g} ms ({1 / config.dt_s:g} Hz), {args.run_for_s:g} s '
          f'simulated per run')
    hop = ', '.join(f'{s.name} {s.default}' for s in HOP_SETTINGS.values())
    print(f'default: {placement.describe() if placement else "not pinned (one CPU)"}; {hop}')
    print(f'{"set-up":<16}{"steps/s":>9}{"rtf":>7}{"ratio":>8}  faster than the default in')
    print(f'{"default":<16}{default_rate:>9.0f}{default_rate * config.dt_s:>7.2f}{1:>8.2f}')
    for name in args.compare:
        ratios = [a / b for a, b in zip(rates[name], rates['default'], strict=True)]
        rate = statistics.median(rates[name])
        faster = sum(r > 1 for r in ratios)
        print(f'{name:<16}{rate:>9.0f}{rate * config.dt_s:>7.2f}'
              f'{statistics.median(ratios):>8.2f}  {faster} of {len(ratios)} rounds')
    print(f'{"in-process loop":<16}{loop_rate:>9.0f}{loop_rate * config.dt_s:>7.2f}'
          f'{loop_rate / default_rate:>8.1f}')
    print('(medians over the rounds; ratio: the median of each round\'s rate over the default '
          'rate of the same round)')
    verdict = 'met' if default_rate * config.dt_s >= args.target_rtf else 'MISSED'
    print(f'target: default graph rtf >= {args.target_rtf:g} at {1 / config.dt_s:g} Hz: '
          f'{verdict} ({default_rate * config.dt_s:.2f})')
    return 0


if __name__ == '__main__':
    sys.exit(main())
