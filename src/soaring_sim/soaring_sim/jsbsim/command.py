"""``compare_vehicles``: fly one climb with the point-mass model and with a JSBSim aircraft
under the same ESC; write comparison.csv, comparison.md and comparison.png and print the table.

The climb is the aircraft's default set-up (soaring_sim.jsbsim.climb_setup) with ``--set``
overrides of any climb setting. Bad input: one line, exit 2.
"""

from __future__ import annotations

import sys
from pathlib import Path

from soaring_common.cli import OneLineParser, parse_assignments
from soaring_common.exit_codes import EXIT_BAD_INPUT
from soaring_common.tables import markdown_table, write_csv
from soaring_sim.core.config import config_from_mapping
from soaring_sim.core.species import VEHICLES
from soaring_sim.jsbsim.climb_setup import climb_setup
from soaring_sim.jsbsim.compare import TABLE_COLUMNS, compare, summary_row

PROG = 'compare_vehicles'
JSBSIM_VEHICLES = tuple(v for v in VEHICLES if v != 'point_mass')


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


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        config = config_from_mapping(climb_setup(args.vehicle)
                                     | parse_assignments(args.settings)
                                     | {'vehicle': args.vehicle})
        flights = compare(config)
    except ValueError as exc:
        print(f'{PROG}: {exc}', file=sys.stderr)
        return EXIT_BAD_INPUT
    args.out.mkdir(parents=True, exist_ok=True)
    rows = [summary_row(trajectory, name) for name, trajectory in flights.items()]
    write_csv(rows, args.out / 'comparison.csv', TABLE_COLUMNS)
    table = markdown_table(rows, TABLE_COLUMNS)
    (args.out / 'comparison.md').write_text(table)
    if not args.no_figure:
        from soaring_sim.jsbsim.plot import plot_comparison

        plot_comparison(flights, args.out / 'comparison.png')
    print(table, end='')
    return 0


if __name__ == '__main__':
    sys.exit(main())
