"""``compare_vehicles``: fly one climb with the point-mass model and with a JSBSim aircraft,
each three ways (the ESC, its dither alone and constant C_L); write comparison.csv,
comparison.md and comparison.png and print the table and one three-way line per vehicle.

The climb is the aircraft's default set-up (soaring_sim.jsbsim.climb_setup) with ``--set``
overrides of any climb setting. Bad input: one line, exit 2.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from soaring_common.cli import OneLineParser, parse_assignments
from soaring_common.command_errors import refusing, run_command
from soaring_common.tables import markdown_table, write_csv
from soaring_sim.core.config import config_from_mapping
from soaring_sim.jsbsim.climb_setup import climb_setup
from soaring_sim.jsbsim.compare import TABLE_COLUMNS, Flights, ablation_of, compare, comparison_rows
from soaring_sim.jsbsim.names import JSBSIM_VEHICLES

PROG = 'soaring compare_vehicles'


def build_parser() -> OneLineParser:
    parser = OneLineParser(prog=PROG, description=__doc__.split('\n\n')[0].split(': ', 1)[1])
    parser.add_argument('--vehicle', choices=JSBSIM_VEHICLES, default=JSBSIM_VEHICLES[0],
                        help=f'the JSBSim aircraft (default {JSBSIM_VEHICLES[0]})')
    parser.add_argument('--out', type=Path, default=Path('runs/compare_vehicles'),
                        help='output directory (default runs/compare_vehicles)')
    parser.add_argument('--set', dest='settings', action='append', default=[],
                        metavar='KEY=VALUE', help='any climb setting, e.g. --set VW_ref_mps=7')
    parser.add_argument('--no-figure', action='store_true', help='skip comparison.png')
    return parser


def three_way_lines(flights: Flights) -> list[str]:
    """One line per vehicle: its ESC, dither-alone and constant-C_L gains and the share."""
    return [f'{vehicle}: {ablation_of(parts).line()}'
            for vehicle, parts in flights.items()]


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    return run_command(PROG, lambda: _compare(args))


def _compare(args: argparse.Namespace) -> int:
    """Fly and write the comparison of ``args``; a bad setting is refused."""
    with refusing(ValueError):
        config = config_from_mapping(climb_setup(args.vehicle)
                                     | parse_assignments(args.settings)
                                     | {'vehicle': args.vehicle})
        flights = compare(config)
    args.out.mkdir(parents=True, exist_ok=True)
    rows = comparison_rows(flights)
    write_csv(rows, args.out / 'comparison.csv', TABLE_COLUMNS)
    table = markdown_table(rows, TABLE_COLUMNS)
    lines = ''.join(f'\n{line}\n' for line in three_way_lines(flights))
    (args.out / 'comparison.md').write_text(table + lines)
    if not args.no_figure:
        from soaring_sim.jsbsim.plot import plot_comparison

        plot_comparison(flights, args.out / 'comparison.png')
    print(table, end='')
    for line in three_way_lines(flights):
        print(line)
    return 0


if __name__ == '__main__':
    sys.exit(main())
