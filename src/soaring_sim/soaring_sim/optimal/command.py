"""``fig2g``: optimal windward climbs for several t_f_max beside the ESC climb (Fig. 2g).

    fig2g --out runs/optimal                     # every reading; figure and verdicts: caption
    fig2g --out runs/optimal --reading esc-warm  # one reading only

Every ESC climb (the study's and each species') is also flown with the dither alone (a1 = 0)
and with constant C_L (a1 = a2 = 0); the tables carry those gains, the feedback share and the
gains over constant C_L, and one line per ESC climb is printed.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from soaring_common import progress as bars
from soaring_common.cli import (
    OneLineParser,
    finite_float,
    parse_assignments,
    refuse_set_of_options,
    whole_number,
)
from soaring_common.command_errors import CommandEnd, failing, refusing, run_command
from soaring_common.exit_codes import EXIT_BAD_INPUT, EXIT_RUN_FAILED
from soaring_common.outputs import output_dir
from soaring_common.signals import interrupt_on_signals
from soaring_sim.core.config import ClimbConfig, config_from_mapping
from soaring_sim.core.paper_reading import fig2_config
from soaring_sim.core.version import code_version
from soaring_sim.optimal.ocp_args import add_ocp_arguments
from soaring_sim.optimal.readings import DEFAULT_READING, READINGS, T_F_MIN_S

PROG = 'soaring fig2g'
EXIT_SOLVE_FAILED = EXIT_RUN_FAILED
ALL_READINGS = 'all'
MIN_INTERVALS = 4
DESCRIPTION = (
    'Optimal windward climbs (direct collocation, CasADi + IPOPT) for t_f_max = 1, 2, t_f_ESC '
    'and 6 s beside the ESC climb, the paper\'s Fig. 2g, under each reading of how its GPOPS-II '
    'runs were posed: ' + '; '.join(f'{r.name}: {r.summary}' for r in READINGS.values())
    + f'. Default: all readings, {DEFAULT_READING} first (its figure is fig2g.png); then, per '
    'ESC climb, its gain beside the dither alone (a1 = 0) and constant C_L (a1 = a2 = 0), and '
    'one verdict line per caption statement and reading.')


def _bound_s(text: str) -> float:
    value = finite_float(text)
    if not value > T_F_MIN_S:
        raise argparse.ArgumentTypeError(f'{text!r} must exceed {T_F_MIN_S:g} s')
    return value



def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(prog=PROG, description=DESCRIPTION)
    parser.add_argument('--out', type=Path, default=Path('runs/optimal'),
                        help='output directory (figures, tables, report)')
    parser.add_argument('--reading', choices=[*READINGS, ALL_READINGS], default=ALL_READINGS,
                        help='which problem to solve (see above)')
    add_ocp_arguments(parser, species_help='species of the t_f_max study', number=finite_float,
                      bound_s=_bound_s, intervals=whole_number(MIN_INTERVALS))
    parser.add_argument('--set', action='append', default=[], metavar='KEY=VALUE',
                        help='override a setting of the base config (repeatable)')
    parser.add_argument('--no-species', action='store_true',
                        help='skip the per-species ESC-versus-optimum gaps')
    return parser


def config_for(species: str, phi_deg: float, overrides: dict[str, Any]) -> ClimbConfig:
    """The checked config of one species' climb: its Fig. 2 set-up
    (``paper_reading.fig2_config``), then the ``--set`` overrides, at roll angle ``phi_deg``."""
    base = fig2_config(species, 'edot', phi_deg)
    return config_from_mapping(base.as_dict() | overrides
                               | {'species': species, 'phi_deg': phi_deg})


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    interrupt_on_signals()
    return run_command(PROG, lambda: _fig2g(args))


def _fig2g(args: argparse.Namespace) -> int:
    """Solve, write and print the study of ``args``; raises CommandEnd on bad input or a
    failed solve (soaring_common.command_errors)."""
    readings = list(READINGS) if args.reading == ALL_READINGS else [args.reading]
    readings.sort(key=lambda name: name != DEFAULT_READING)  # the default reading first
    with refusing(ValueError, KeyError):
        overrides = parse_assignments(args.set)
        refuse_set_of_options(overrides, {'species': '--species', 'phi_deg': '--phi-deg'})
        config = config_for(args.species, args.phi_deg, overrides)
    try:
        from soaring_sim.optimal import climb_ocp
        from soaring_sim.optimal.fig2g import (
            GAP_COLUMNS,
            SPECIES,
            TABLE_COLUMNS,
            markdown_table,
            run_study,
            species_gaps,
            three_way_lines,
            write_table,
        )
        from soaring_sim.optimal.fig2g_plot import plot_fig2g
        from soaring_sim.optimal.fig2g_verdict import caption_verdicts, tally
    except ImportError as exc:
        raise CommandEnd(EXIT_BAD_INPUT, f'CasADi is needed ({exc}); pip install casadi') \
            from exc
    n = getattr(args, 'intervals', None) or climb_ocp.N_INTERVALS
    output_dir(args.out)

    def progress(line: str) -> None:
        bars.say(line)

    source = 'paper_reading.fig2_config'
    figures = {name: 'fig2g.png' if i == 0 else f'fig2g_{name}.png'
               for i, name in enumerate(readings)}
    gap_solves = 0 if args.no_species else len(SPECIES) * len(readings)
    progress(f'{PROG}: {config.species} at phi {config.phi_deg:g} deg ({source}), {n} '
             f'intervals, readings {", ".join(readings)}')
    # at most: each fixed bound and the ESC's t_f per reading, then the species' gaps
    solves = bars.bar(desc=f'{PROG}: solving', unit='solve', total=len(readings) * (
        len(set(args.t_f_max_s)) + 1) + gap_solves)
    try:
        with failing(RuntimeError, ValueError, prefix='solve failed: ', code=EXIT_SOLVE_FAILED):
            study = run_study(config, readings=readings, fixed_t_f_max_s=args.t_f_max_s,
                              n_intervals=n, progress=progress, solved=solves.update)
            solves.total = solves.n + gap_solves  # the ESC's t_f may be one of the fixed bounds
            write_table(study.rows, TABLE_COLUMNS, args.out / 'fig2g_table.csv',
                        args.out / 'fig2g_table.md')
            for name, file_name in figures.items():
                plot_fig2g(study, args.out / file_name, name)
            gaps = []
            if not args.no_species:
                progress('species gaps at t_f_max = t_f_ESC (phi and --set as above)')
                gaps = species_gaps(lambda name: config_for(name, args.phi_deg, overrides),
                                    readings=readings, n_intervals=n, progress=progress,
                                    solved=solves.update)
                write_table(gaps, GAP_COLUMNS, args.out / 'fig2g_species.csv',
                            args.out / 'fig2g_species.md')
    finally:
        solves.close()
    verdicts = caption_verdicts(study.rows, readings, study.esc.t_f_s, study.esc.delta_E_J,
                                (config.CL_min, config.CL_max))
    report = {'code_version': code_version(), 'config': config.as_dict(),
              'base_config': source, 'intervals': n,
              'readings': {name: vars(READINGS[name]) for name in readings},
              'figures': figures, 'rows': study.rows, 'species_gaps': gaps,
              'verdicts': [vars(v) for v in verdicts]}
    (args.out / 'fig2g_report.json').write_text(json.dumps(report, indent=2) + '\n')
    print(markdown_table(study.rows, TABLE_COLUMNS))
    if gaps:
        print(markdown_table(gaps, GAP_COLUMNS))
    for line in three_way_lines(study, gaps):
        print(line)
    for line in [v.line() for v in verdicts] + tally(verdicts, readings):
        print(line)
    failed = [r for r in study.rows + gaps if r.get('success') is False]
    for row in failed:
        print(f'{PROG}: IPOPT did not succeed ({row["reading"]}): {row["status"]}',
              file=sys.stderr)
    names = ', '.join([*figures.values(), 'fig2g_table.csv', 'fig2g_table.md',
                       'fig2g_report.json']
                      + (['fig2g_species.csv', 'fig2g_species.md'] if gaps else []))
    print(f'wrote {args.out}/{{{names}}}')
    return EXIT_SOLVE_FAILED if failed else 0


if __name__ == '__main__':
    sys.exit(main())
