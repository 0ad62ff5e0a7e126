"""``compare_vehicles``: fly one climb with the point-mass model and with a JSBSim aircraft,
each three ways (the ESC, its dither alone and constant C_L); write comparison.csv,
comparison.md and comparison.png and print the table and one three-way line per vehicle; then
the JSBSim aircraft's natural modes and how its inner loop follows a C_L swing at the ESC's
dither frequency (soaring_sim.jsbsim.modes, tracking; ``--no-checks`` skips them).

The climb is the aircraft's default set-up (soaring_sim.jsbsim.climb_setup: a bird of the paper
flies its species' featured Fig. 2 climb) with ``--set`` overrides of any climb setting.
``--species WAN`` is ``--vehicle jsbsim:WAN``. Bad input: one line, exit 2.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from soaring_common.cli import OneLineParser, parse_assignments, refuse_set_of_options
from soaring_common.command_errors import refusing, run_command
from soaring_common.outputs import output_dir
from soaring_common.tables import markdown_table, write_csv
from soaring_sim.core.config import config_from_mapping
from soaring_sim.jsbsim.birds.spec import BIRDS
from soaring_sim.jsbsim.climb_setup import climb_setup
from soaring_sim.jsbsim.compare import TABLE_COLUMNS, Flights, ablation_of, compare, comparison_rows
from soaring_sim.jsbsim.names import JSBSIM_PREFIX, JSBSIM_VEHICLES

PROG = 'soaring compare_vehicles'


def build_parser() -> OneLineParser:
    parser = OneLineParser(prog=PROG, description=__doc__.split('\n\n')[0].split(': ', 1)[1])
    which = parser.add_mutually_exclusive_group()
    which.add_argument('--vehicle', choices=JSBSIM_VEHICLES, default=JSBSIM_VEHICLES[0],
                       help=f'the JSBSim aircraft (default {JSBSIM_VEHICLES[0]})')
    which.add_argument('--species', choices=tuple(BIRDS),
                       help='a bird of the paper as a JSBSim aircraft against the point mass of '
                            'the same species (the same as --vehicle jsbsim:SPECIES)')
    parser.add_argument('--out', type=Path, default=Path('runs/compare_vehicles'),
                        help='output directory (default runs/compare_vehicles)')
    parser.add_argument('--set', dest='settings', action='append', default=[],
                        metavar='KEY=VALUE', help='any climb setting, e.g. --set VW_ref_mps=7')
    parser.add_argument('--no-figure', action='store_true', help='skip comparison.png')
    parser.add_argument('--no-checks', action='store_true',
                        help='skip the modes and the inner-loop tracking')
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
    vehicle = f'{JSBSIM_PREFIX}{args.species}' if args.species else args.vehicle
    with refusing(ValueError):
        assignments = parse_assignments(args.settings)
        refuse_set_of_options(assignments, {'vehicle': '--species' if args.species
                                            else '--vehicle'})
        config = config_from_mapping(climb_setup(vehicle) | assignments | {'vehicle': vehicle})
    output_dir(args.out)
    with refusing(ValueError):
        flights = compare(config)
    rows = comparison_rows(flights)
    write_csv(rows, args.out / 'comparison.csv', TABLE_COLUMNS)
    table = markdown_table(rows, TABLE_COLUMNS)
    lines = ''.join(f'\n{line}\n' for line in three_way_lines(flights))
    (args.out / 'comparison.md').write_text(table + lines)
    if not args.no_figure:
        from soaring_sim.jsbsim.plot import plot_comparison

        plot_comparison(flights, args.out / 'comparison.png', config.airframe(),
                        vehicle.removeprefix(JSBSIM_PREFIX))
    print(table, end='')
    for line in three_way_lines(flights):
        print(line)
    if not args.no_checks:
        checks = check_lines(vehicle.removeprefix(JSBSIM_PREFIX), config.omega_radps)
        (args.out / 'checks.txt').write_text('\n'.join(checks) + '\n')
        for line in checks:
            print(line)
    return 0


def check_lines(aircraft: str, dither_radps: float) -> list[str]:
    """The modes of ``aircraft`` and its C_L tracking at the dither frequency and over the
    sweep, in words."""
    from soaring_sim.jsbsim.modes import longitudinal_modes, roll_mode
    from soaring_sim.jsbsim.tracking import SWEEP_RADPS, bandwidth_radps, track

    CL = 0.8 if aircraft in BIRDS else 0.6
    short, phugoid = longitudinal_modes(aircraft, CL)
    lines = [f'{aircraft} trimmed at C_L {CL}, surfaces held: {short.text()}; '
             f'{phugoid.text()}; {roll_mode(aircraft, CL).text()}']
    sweep = [track(aircraft, w, CL0=CL) for w in sorted({*SWEEP_RADPS, dither_radps})]
    at = next(p for p in sweep if p.omega_radps == dither_radps)
    bandwidth = bandwidth_radps(sweep)
    shown = f'{bandwidth:g} rad/s' if bandwidth != float('inf') else \
        f'above {max(SWEEP_RADPS):g} rad/s'
    lines.append(f'{aircraft} C_L loop, a 0.1 swing about C_L {CL} at the ESC\'s dither '
                 f'{at.text()}; bandwidth {shown}')
    return lines


if __name__ == '__main__':
    sys.exit(main())
