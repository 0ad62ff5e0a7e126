"""``robustness``: fly one climb over a range of one sensor fault with several seeds, through the
ROS 2 graph (default) or the in-process loop, and tabulate and plot the energy gain.

    robustness --fault noise_sigma --values 0 0.05 0.1 --seeds 0 1 2 --in-process
    robustness --fault delay_steps --range 0 20 5 --set noise_sigma=0.05 --out runs/delay

Every run is also flown, in this process (``fly_climb``) whatever the mode, with the dither
alone (a1 = 0) and with constant C_L (a1 = a2 = 0), the same fault, value and seed: each row
gets delta_E_dither_J, delta_E_constant_J, feedback_share and gain_over_constant_J beside its
delta_E_J, and the summary their means per value.

Writes into --out: runs.csv (one row per run), summary.csv (one row per fault value),
robustness.png (delta_E against the fault value), settings.json, and in graph mode one
directory per run under graph_runs/ (bag, params.yaml, logs).
"""

from __future__ import annotations

import argparse
import json
import sys
import textwrap
from collections.abc import Callable, Iterable
from datetime import datetime
from pathlib import Path
from typing import Any

from soaring_common import progress
from soaring_common.cli import (
    OneLineParser,
    finite_float,
    parse_assignments,
    positive_float,
    whole_number,
)
from soaring_common.command_errors import CommandEnd, failing, refusing, run_command
from soaring_common.outputs import output_dir
from soaring_common.params import EXIT_BAD_INPUT
from soaring_common.signals import interrupt_on_signals
from soaring_sim.bags.run_bag import BagError
from soaring_sim.core.config import ClimbConfig, config_from_mapping
from soaring_sim.core.version import code_version
from soaring_sim.graph.supervisor import GraphError
from soaring_sim.studies.robustness.study import (
    ABLATION_MODE,
    FAULTS,
    RUN_COLUMNS,
    SUMMARY_COLUMNS,
    Case,
    fault_values,
    fly_all,
    fly_in_process,
    format_table,
    graph_flyer,
    plan,
    plot_robustness,
    summarise,
    write_csv,
)
from wind_sensor.faults import FAULT_SETTINGS

PROG = 'soaring robustness'
EXIT_RUN_FAILED = 3
DEFAULT_SEEDS = (0, 1, 2)


DESCRIPTION = ('Fly one windward climb over a range of one sensor fault with several seeds, '
               'through the ROS 2 graph (default) or the in-process loop; each run is also '
               'flown in process with the dither alone (a1 = 0) and with constant C_L '
               '(a1 = a2 = 0). Writes every run to runs.csv, a per-value summary to '
               'summary.csv and delta_E against the fault value to robustness.png, and prints '
               'the summary.')
EPILOG = ('faults (units of J: m/s for edot, m/s^2 for wdot), applied in the order delay, bias, '
          'noise, quantisation, dropout:\n'
          + '\n'.join(f'  {s.name:<13} {s.doc} ({s.unit + ", " if s.unit else ""}'
                       f'{s.range_text()})' for s in FAULT_SETTINGS.values())
          + """

examples:
  robustness --fault noise_sigma --values 0 0.05 0.1 --seeds 0 1 2 --in-process
  robustness --fault dropout_prob --range 0 0.5 6 --seeds 0 1 2 3 --set phi_deg=20
  robustness --fault delay_steps --range 0 20 5 --set noise_sigma=0.05 --in-process

the seeds change only the noise and the dropouts: sweep bias, delay_steps or quant_step
with --set noise_sigma=... to see them together
""")




def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(prog=PROG, description=textwrap.fill(DESCRIPTION),
                     epilog=EPILOG)
    parser.add_argument('--fault', required=True, choices=FAULTS, metavar='FAULT',
                        help=f'the fault to vary: {", ".join(FAULTS)}')
    parser.add_argument('--values', nargs='+', type=finite_float, default=[], metavar='V',
                        help='fault values to fly')
    parser.add_argument('--range', nargs=3, type=finite_float, default=None,
                        metavar=('MIN', 'MAX', 'COUNT'),
                        help='COUNT evenly spaced values from MIN to MAX (with --values: both)')
    parser.add_argument('--seeds', nargs='+', type=whole_number(0), default=list(DEFAULT_SEEDS),
                        metavar='SEED', help='seeds of the sensor generator; one run per seed '
                        f'and value (default: {" ".join(map(str, DEFAULT_SEEDS))})')
    parser.add_argument('--in-process', action='store_true',
                        help='fly the same cores in this process (fast, no bags) instead of '
                             'the ROS 2 graph')
    parser.add_argument('--set', dest='settings', action='append', default=[],
                        metavar='KEY=VALUE',
                        help='any other ClimbConfig setting for every run, e.g. phi_deg=20 '
                             'or objective=wdot (repeatable)')
    parser.add_argument('--out', type=Path, default=None, metavar='DIR',
                        help='output directory (default: runs/robustness-<fault>-<time>)')
    parser.add_argument('--timeout-s', type=positive_float, default=300.0, metavar='S',
                        help='give up on one graph run after this wall time (default: 300)')
    return parser


def _span(args: argparse.Namespace) -> tuple[float, float, int] | None:
    if args.range is None:
        return None
    low, high, count = args.range
    if count != int(count):
        raise ValueError(f'--range COUNT must be a whole number, got {count:g}')
    return low, high, int(count)


def _cases(args: argparse.Namespace) -> tuple[ClimbConfig, list[Case]]:
    settings = parse_assignments(args.settings)
    for name in (args.fault, 'seed'):
        if name in settings:
            option = '--fault' if name == args.fault else '--seeds'
            raise ValueError(f'--set {name} conflicts with {option}; vary it there')
    base = config_from_mapping(ClimbConfig().as_dict() | settings)
    values = fault_values(args.fault, args.values, _span(args))
    return base, plan(base, args.fault, values, args.seeds)


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    interrupt_on_signals()
    return run_command(PROG, lambda: _robustness(args))


def _robustness(args: argparse.Namespace) -> int:
    """Fly, tabulate and plot the cases of ``args``; raises CommandEnd on bad input or a
    failed run (soaring_common.command_errors)."""
    with refusing(ValueError):
        base, cases = _cases(args)
    out = args.out or Path('runs') / f'robustness-{args.fault}-{datetime.now():%Y%m%d-%H%M%S}'
    output_dir(out)
    mode = 'in-process' if args.in_process else 'graph'
    if not args.in_process:
        taken = [c for c in cases if (out / 'graph_runs' / c.label() / 'bag').exists()]
        if taken:
            raise CommandEnd(EXIT_BAD_INPUT, f'{out / "graph_runs" / taken[0].label() / "bag"} '
                                             'already exists; choose another --out')
    fly = fly_in_process if args.in_process else graph_flyer(out / 'graph_runs', args.timeout_s)
    with failing(GraphError, BagError, prefix='run failed: ', code=EXIT_RUN_FAILED):
        rows = fly_all(cases, fly, mode, progress=_progress(f'{args.fault} ({mode})'))
    table = summarise(rows)
    write_csv(rows, out / 'runs.csv', RUN_COLUMNS)
    write_csv(table, out / 'summary.csv', SUMMARY_COLUMNS)
    plot_robustness(rows, out / 'robustness.png', fault=args.fault, config=base, mode=mode)
    (out / 'settings.json').write_text(json.dumps(_settings(args, base, cases, mode), indent=2)
                                       + '\n')
    seeds = f'{len(args.seeds)} seed{"s" if len(args.seeds) != 1 else ""}'
    print(f'{base.species} J_{base.objective} phi={base.phi_deg:g} deg, {args.fault} over '
          f'{len(table)} values x {seeds} ({mode})')
    print(format_table(table, args.fault))
    print(f'wrote {out}/runs.csv, summary.csv, robustness.png, settings.json')
    return 0


def _progress(label: str) -> Callable[[Iterable[Case]], Iterable[Case]]:
    """Runs counted on stderr: a bar on a terminal, a few lines elsewhere
    (soaring_common.progress)."""
    return progress.each(f'{PROG}: {label}', unit='run')


def _settings(args: argparse.Namespace, base: ClimbConfig, cases: list[Case],
              mode: str) -> dict[str, Any]:
    return {'fault': args.fault, 'values': sorted({c.value for c in cases}),
            'seeds': list(args.seeds), 'mode': mode,
            'ablation': f'dither alone (a1 = 0) and constant C_L (a1 = a2 = 0), {ABLATION_MODE}',
            'base': base.as_dict(),
            'code_version': code_version()}


if __name__ == '__main__':
    sys.exit(main())
