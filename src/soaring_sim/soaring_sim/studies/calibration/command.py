"""``soaring calibrate``: choose the Fig. 2 set-up and the one ESC tuning on the batch engine.

Two readings (``--reading``). ``seeking`` (the default): only tunings whose feedback seeks on
the featured climb (the criteria of ``core.seeking_criteria`` at every dither phase, as the
seeking study judges them, over its grid) are ranked, each species taking its best Table 2
grid state (``soaring_sim.studies.calibration.seeking_search``); the best is adopted whether
or not it meets the Fig. 2 targets, and the command says which it misses. ``dither-dominated``: the
earlier search without floors (``soaring_sim.studies.calibration.search``): every (tuning,
initial state) pair of its gain grid and the Table 2 grid through staged screens, each
candidate roll-angle set ranked, the widest that meets every Fig. 2 target taken. Either way
the pick is checked at the default step and the gain's sensitivity to each gain is plotted.
``--shared-state`` asks for one initial state for all three species (dither-dominated).
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from soaring_common.cli import OneLineParser, add_setting_options, finite_float, whole_number
from soaring_common.command_errors import refusing, run_command
from soaring_common.outputs import output_dir
from soaring_sim.core.seeking_criteria import FLOOR_SETTINGS, Floors

PROG = 'soaring calibrate'
READINGS = ('seeking', 'dither-dominated')
OBJECTIVES = ('edot', 'wdot')
MAX_DITHER_PERIODS = 1e3
"""``--min-dither-periods`` is below this."""


def dither_periods(text: str) -> float:
    """An argparse type: a number of dither periods in [0, MAX_DITHER_PERIODS)."""
    value = finite_float(text)
    if not 0.0 <= value < MAX_DITHER_PERIODS:
        raise argparse.ArgumentTypeError(f'{text!r} is not in [0, {MAX_DITHER_PERIODS:g})')
    return value


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(
        prog=PROG, description=__doc__.split('\n')[0].split(': ', 1)[1])
    parser.add_argument('--out', type=Path, default=Path('runs/calibration'),
                        help='output directory (calibration.json, sensitivity.png)')
    parser.add_argument('--reading', choices=READINGS, default=READINGS[0],
                        help='seeking: rank only tunings that pass the floors; '
                             'dither-dominated: the search without floors')
    add_setting_options(parser, FLOOR_SETTINGS.values(), 'seeking reading: ')
    parser.add_argument('--floor-objectives', nargs='+', choices=OBJECTIVES, default=['edot'],
                        help='seeking reading: the objectives a tuning must seek with on the '
                             'featured climb')
    parser.add_argument('--workers', type=whole_number(1), default=os.cpu_count() or 1,
                        help='processes flying the batches')
    parser.add_argument('--shared-state', action='store_true',
                        help='one initial state for all three species (default: one each)')
    parser.add_argument('--quick', action='store_true',
                        help='a 27-tuning gain grid and every 4th grid state (a fast look)')
    parser.add_argument('--min-dither-periods', type=dither_periods, default=None, metavar='N',
                        help='leave out tunings whose dither completes fewer than N periods in '
                             'the 3.26 s climb (default: search.MIN_DITHER_PERIODS, 5; 0 '
                             'keeps every tuning)')
    parser.add_argument('--no-sensitivity', action='store_true',
                        help='skip the sensitivity plot')
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    return run_command(PROG, lambda: _calibrate(args))


def _calibrate(args: argparse.Namespace) -> int:
    """Run the reading ``args`` asks for (module docstring)."""
    output_dir(args.out)
    if args.reading == 'seeking':
        from soaring_sim.studies.calibration.seeking_reading import calibrate_seeking

        floors = Floors(**{name: getattr(args, name) for name in FLOOR_SETTINGS})
        calibrate_seeking(args.out, floors, objectives=args.floor_objectives, quick=args.quick,
                          sensitivity=not args.no_sensitivity)
        return 0
    from soaring_sim.studies.calibration.dither_reading import (
        calibrate_dither_dominated,
        grids_for,
    )
    from soaring_sim.studies.calibration.search import MIN_DITHER_PERIODS

    periods = MIN_DITHER_PERIODS if args.min_dither_periods is None else args.min_dither_periods
    with refusing(ValueError):
        grids = grids_for(args.quick, periods)
    calibrate_dither_dominated(args.out, grids, periods=periods, quick=args.quick,
                               shared_state=args.shared_state, workers=args.workers,
                               sensitivity=not args.no_sensitivity)
    return 0


if __name__ == '__main__':
    sys.exit(main())
