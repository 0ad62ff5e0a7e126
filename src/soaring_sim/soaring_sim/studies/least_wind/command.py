"""``soaring least_wind``: the least VW_ref that sustains dynamic soaring, per species and
controller, beside the periodic optimal cycle of least wind; the ratio is the headline.

Writes into --out: least_wind.csv (the table), flights.csv (every flight of the scan and the
bisection), optima.json (the optimal cycles), least_wind.json (the plan and the table) and
least_wind.png.
"""

from __future__ import annotations

import argparse
import csv
import json
import sys
import time
from contextlib import ExitStack
from datetime import datetime
from pathlib import Path
from typing import Any

import numpy as np

from soaring_common.cli import OneLineParser, parse_assignments, positive_float
from soaring_common.command_errors import refusing, run_command
from soaring_common.outputs import output_dir
from soaring_common.signals import interrupt_on_signals
from soaring_sim.core.compiled.flight_engine import FLIGHT_ENGINES
from soaring_sim.core.paper_reading import DEFAULT_REGIME, REGIME_NAMES
from soaring_sim.soar.controllers import CONTROLLERS
from soaring_sim.soar.defaults import SOAR_DEFAULTS
from soaring_sim.studies.least_wind.study import SPECIES, Plan

QUICK = {'winds': (10.0, 22.0, 2.0), 'horizon_s': 300.0, 'dt_s': 0.01, 'tolerance_mps': 0.25}


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(
        prog='soaring least_wind',
        description='The least wind that sustains dynamic soaring: per species and controller, '
                    'the lowest VW_ref at which a flight of cycles (soaring soar\'s, on a batch '
                    'engine) holds its horizon and loses no energy over its last ten cycles '
                    '(a scan of VW_ref, then bisection), beside the periodic optimal cycle of '
                    'least VW_ref under the same bounds (optimal.cycle_ocp). Prints the table '
                    'and the ratio controller / optimum.',
        epilog='Examples: soaring least_wind; soaring least_wind --quick --out runs/lw-q; '
               'soaring least_wind --species WAN --controllers constant esc. docs/cycles.md.')
    parser.add_argument('--out', type=Path, default=None,
                        help='output directory (default: runs/least-wind-<time>)')
    parser.add_argument('--species', nargs='+', default=list(SPECIES),
                        help=f'species (default {" ".join(SPECIES)})')
    parser.add_argument('--controllers', nargs='+', choices=CONTROLLERS, default=list(CONTROLLERS),
                        help='controllers (soaring_sim.soar.controllers; default all)')
    parser.add_argument('--winds', nargs=3, type=float, metavar=('LOW', 'HIGH', 'STEP'),
                        default=(8.0, 30.0, 1.0), help='the scan of VW_ref, m/s (default 8 30 1)')
    parser.add_argument('--tolerance', type=positive_float, default=0.05, dest='tolerance_mps',
                        help='bisection to this, m/s (default 0.05)')
    parser.add_argument('--horizon-s', type=positive_float,
                        default=float(SOAR_DEFAULTS['t_max_s']),
                        help=f'each flight\'s horizon, s (default {SOAR_DEFAULTS["t_max_s"]:g})')
    parser.add_argument('--dt-s', type=positive_float, default=0.00125,
                        help='integration step, s (default 0.00125, the graph\'s)')
    parser.add_argument('--regime', choices=REGIME_NAMES, default=DEFAULT_REGIME,
                        help='the C_L law\'s gains (esc, dither, both)')
    parser.add_argument('--set', dest='settings', action='append', default=[], metavar='KEY=VALUE',
                        help='any other setting of every flight; repeatable')
    parser.add_argument('--quick', action='store_true',
                        help='a coarse look: winds 10-22 by 2, a 300 s horizon at dt 0.01 s, '
                             'bisection to 0.25 m/s (about a minute once compiled)')
    parser.add_argument('--engine', choices=FLIGHT_ENGINES, default='compiled',
                        help='batch engine (default compiled)')
    where = parser.add_mutually_exclusive_group()
    where.add_argument('--no-dask', action='store_true',
                       help='fly each batch in this process on the kernel\'s own threads')
    where.add_argument('--scheduler', help='address of a running Dask scheduler')
    parser.add_argument('--workers', type=int, default=None,
                        help='Dask workers of the local cluster (default: one per core)')
    return parser


def plan_of(args: argparse.Namespace) -> Plan:
    """The study's Plan from the command line (ValueError, one line, on a bad one)."""
    low, high, step = QUICK['winds'] if args.quick else args.winds
    if not (0.0 < low <= high and step > 0.0):
        raise ValueError(f'--winds needs 0 < LOW <= HIGH and STEP > 0, got {low:g} {high:g} '
                         f'{step:g}')
    settings = parse_assignments(args.settings)
    for name in ('species', 'VW_ref_mps', 't_max_s', 'dt_s', 'flight'):
        if name in settings:
            raise ValueError(f'{name} is the study\'s own; not with --set {name}=...')
    from soaring_sim.core.species import species_name

    plan = Plan(species=tuple(species_name(s) for s in args.species),
                controllers=tuple(dict.fromkeys(args.controllers)),
                winds_mps=tuple(float(v) for v in np.arange(low, high + 1e-9, step)),
                tolerance_mps=QUICK['tolerance_mps'] if args.quick else args.tolerance_mps,
                horizon_s=QUICK['horizon_s'] if args.quick else args.horizon_s,
                dt_s=QUICK['dt_s'] if args.quick else args.dt_s, regime=args.regime,
                settings=tuple(settings.items()))
    for s in plan.species:
        plan.base(s)  # every setting checked before anything flies
    return plan


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    interrupt_on_signals()
    return run_command('soaring least_wind', lambda: _least_wind(args))


def _least_wind(args: argparse.Namespace) -> int:
    from soaring_sim.studies.least_wind.flying import batch_flyer
    from soaring_sim.studies.least_wind.study import least_wind_table, optimum, study

    with refusing(ValueError):
        plan = plan_of(args)
    out = output_dir(args.out or Path('runs') / f'least-wind-{datetime.now():%Y%m%d-%H%M%S}')
    started = time.perf_counter()

    def say(stage: str, count: int) -> None:
        print(f'least_wind: {stage}: {count} flights of {plan.horizon_s:g} s at dt '
              f'{plan.dt_s:g} s ({time.perf_counter() - started:.0f} s so far) ...',
              file=sys.stderr, flush=True)

    print(f'least_wind: the optimal cycles of {", ".join(plan.species)} (C_L free and held at '
          f'C_L0) ...', file=sys.stderr, flush=True)
    optima = {}
    for s in plan.species:
        cl0 = plan.base(s).CL0
        optima[s] = {'free': optimum(s, plan).as_dict(),
                     'fixed': optimum(s, plan, CL_fixed=cl0).as_dict()}
    if 'schedule' in plan.controllers:
        print('least_wind: the held schedule\'s reference flights fly in process as each '
              'batch is set up', file=sys.stderr, flush=True)
    with ExitStack() as stack:
        client = None
        if not args.no_dask and args.engine != 'numpy':
            from soaring_sim.sweep.run import dask_client

            client = stack.enter_context(dask_client(scheduler=args.scheduler,
                                                     workers=args.workers, in_process=True))
        result = study(plan, batch_flyer(args.engine, client), progress=say)
    table = least_wind_table(result, optima, plan)
    _write(out, plan, result, table, optima)
    print(f'least_wind: done in {time.perf_counter() - started:.0f} s -> {out}',
          file=sys.stderr)
    for line in table_lines(table):
        print(line)
    return 0


def table_lines(table: list[dict[str, Any]]) -> list[str]:
    """The least-wind table as aligned text."""
    lines = [f'{"species":<7} {"controller":<18} {"least VW_ref":>12} {"optimum":>8} '
             f'{"ratio":>6} {"opt. C_L held":>13} {"ratio":>6} {"up to":>6} {"n_max":>6} '
             f'{"cycle s":>7}']

    def num(value: Any, fmt: str) -> str:
        return format(value, fmt) if value is not None else 'none'
    for r in table:
        lines.append(f'{r["species"]:<7} {r["controller"]:<18} '
                     f'{num(r["least_VW_ref_mps"], "12.2f"):>12} '
                     f'{r["optimum_VW_ref_mps"]:8.2f} {num(r["ratio"], "6.3f"):>6} '
                     f'{r["optimum_fixed_CL_VW_ref_mps"]:13.2f} '
                     f'{num(r["ratio_fixed_CL"], "6.3f"):>6} '
                     f'{num(r["sustains_up_to_mps"], "6.1f"):>6} {num(r["n_max"], "6.2f"):>6} '
                     f'{num(r["mean_cycle_s"], "7.2f"):>7}')
    return lines


def _write(out: Path, plan: Plan, result: dict[str, Any], table: list[dict[str, Any]],
           optima: dict[str, Any]) -> None:
    from soaring_sim.soar.outputs import json_safe
    from soaring_sim.studies.least_wind.plot import plot_least_wind

    flown = result['scan'] + result['bisection']
    for name, rows in (('least_wind.csv', table), ('flights.csv', flown)):
        with (out / name).open('w', newline='') as stream:
            writer = csv.DictWriter(stream, fieldnames=list(rows[0]))
            writer.writeheader()
            writer.writerows(rows)
    (out / 'optima.json').write_text(json.dumps(json_safe(optima), indent=2) + '\n')
    plan_row = {k: v for k, v in vars(plan).items() if k != 'settings'} | {
        'settings': dict(plan.settings), 'soar_defaults': SOAR_DEFAULTS}
    (out / 'least_wind.json').write_text(json.dumps(json_safe(
        {'plan': plan_row, 'table': table}), indent=2) + '\n')
    plot_least_wind(out / 'least_wind.png', flown, table, horizon_s=plan.horizon_s)


if __name__ == '__main__':
    sys.exit(main())
