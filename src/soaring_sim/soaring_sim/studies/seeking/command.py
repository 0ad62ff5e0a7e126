"""``soaring seeking``: does the ESC's feedback seek, whatever its dither's phase? Wide log
grids of omega, a1 and a2 on the Fig. 2 climbs, each tuning flown at eight dither phases with
its feedback, its dither alone and from every C_L0, judged by the gap it closes.

    soaring seeking --out runs/seeking          # the full grid at eight phases (minutes)
    soaring seeking --quick --out runs/seek-q   # a coarse grid, a fast look
    soaring seeking --phases 0 180 --out runs/seek-2   # two phases only
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import sys
import time
from pathlib import Path
from typing import Any

from esc_controller.law import GAIN_SETTINGS
from soaring_common import jsonio, progress
from soaring_common.cli import (
    OneLineParser,
    add_setting_options,
    finite_float,
    parse_assignments,
)
from soaring_common.command_errors import refusing, run_command
from soaring_common.outputs import output_dir
from soaring_common.signals import interrupt_on_signals
from soaring_sim.core.adaptation import ADAPTATION_CL0
from soaring_sim.core.compiled.engine import ENGINES
from soaring_sim.core.config import CLIMB_SETTINGS, config_from_mapping
from soaring_sim.core.paper_reading import ESC_REGIMES
from soaring_sim.core.seeking_criteria import FLOOR_SETTINGS, Floors
from soaring_sim.studies.seeking.grid import GAIN_AXES, Axis, default_axes
from soaring_sim.studies.seeking.study import ENGINE, PHASES_DEG

PROG = 'soaring seeking'
QUICK_STEP = {'omega_radps': 4.0, 'a1': 8.0, 'a2': 8.0}
"""``--quick``: each axis thinned to one value per this factor."""
REFERENCES = {name: regime.gains for name, regime in ESC_REGIMES.items()}
"""Tunings shown beside the grid's: the named ESC regimes (paper_reading.ESC_REGIMES)."""


def build_parser() -> argparse.ArgumentParser:
    first, examples = __doc__.split('\n\n', 1)
    parser = OneLineParser(prog=PROG, description=first.split(': ', 1)[1],
                           epilog='examples:\n' + examples.rstrip())
    parser.add_argument('--out', type=Path, default=Path('runs/seeking'),
                        help='output directory (seeking.json, seeking_tunings.csv, figures)')
    parser.add_argument('--phases', nargs='+', type=finite_float, default=list(PHASES_DEG),
                        metavar='DEG', help='dither phases every tuning flies (default: 0 45 '
                                            '... 315); a tuning seeks only at every one')
    add_setting_options(parser, FLOOR_SETTINGS.values())
    parser.add_argument('--engine', choices=ENGINES, default=ENGINE,
                        help='batch engine (a compiled one falls back to numpy without numba)')
    parser.add_argument('--quick', action='store_true',
                        help='a coarse grid (every 4th omega, every 3rd a1 and a2)')
    parser.add_argument('--no-widen', action='store_true',
                        help='do not widen an axis whose best tuning lies on its edge')
    parser.add_argument('--no-optimum', action='store_true',
                        help='skip the Fig. 2g optimum at the nearest miss\'s t_f')
    parser.add_argument('--no-figures', action='store_true', help='skip the figures')
    parser.add_argument('--set', action='append', default=[], metavar='KEY=VALUE',
                        help='override a setting of every Fig. 2 climb (not the gains, C_L0, '
                             'the dither phase or the bias)')
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    interrupt_on_signals()
    return run_command(PROG, lambda: _checked_run(args))


def _checked_run(args: argparse.Namespace) -> int:
    """``_run`` once the settings of ``args`` are checked (a bad one is refused)."""
    with refusing(ValueError):
        overrides = parse_assignments(args.set)
        fixed = [k for k in overrides
                 if k in GAIN_AXES or k in ('CL0', 'dither_phase_deg', 'bias')]
        if fixed:
            raise ValueError(f'--set may not set {", ".join(fixed)}: the study varies it')
        config_from_mapping(overrides)  # each value checked by its declaration
        floors = Floors(**{name: getattr(args, name) for name in FLOOR_SETTINGS})
        phases = tuple(dict.fromkeys(GAIN_SETTINGS['dither_phase_deg'].check(p, '--phases')
                                     for p in args.phases))
    output_dir(args.out)
    return _run(args, overrides, floors, phases)


def quick_axes(quick: bool, dt_s: float) -> dict[str, Axis]:
    """The grid's axes; ``quick``: each thinned to one value per QUICK_STEP factor."""
    axes = default_axes(dt_s)
    if not quick:
        return axes
    thinned = {}
    for name, axis in axes.items():
        every = max(1, round(math.log(QUICK_STEP[name]) / math.log(axis.ratio)))
        thinned[name] = dataclasses.replace(axis, values=axis.values[::every],
                                            ratio=axis.ratio ** every)
    return thinned


def _run(args: argparse.Namespace, overrides: dict[str, Any], floors: Floors,
         phases: tuple[float, ...]) -> int:
    from soaring_sim.studies.seeking import output
    from soaring_sim.studies.seeking.analysis import analyse
    from soaring_sim.studies.seeking.study import fig2_climbs, run

    began = time.perf_counter()
    dt_s = float(overrides.get('dt_s', CLIMB_SETTINGS['dt_s'].default))
    axes = quick_axes(args.quick, dt_s)
    print(f'{PROG}: ' + output.axes_line(axes, phases, len(fig2_climbs()), len(ADAPTATION_CL0))
          + '; a tuning seeks when it passes every criterion (docs/seeking.md) at every '
            'phase, and with J offset by its range')
    with progress.Stages(f'{PROG}: ', unit='climb') as stages:
        study = run(axes, phases=phases, floors=floors, engine=args.engine,
                    widen=not args.no_widen, overrides=overrides, progress=stages)
        report = analyse(study, floors, out=args.out, optimum=not args.no_optimum,
                         figures=not args.no_figures, progress=stages)
    (args.out / 'seeking.json').write_text(jsonio.dumps(report))
    written = ['seeking.json', 'seeking_tunings.csv'] + report['figures']
    print(f'wrote {args.out}/' + ', '.join(written)
          + f' ({study.climbs_flown:,} climbs flown, {time.perf_counter() - began:.0f} s)')
    return 0


if __name__ == '__main__':
    sys.exit(main())
