"""``fig2g``: optimal windward climbs for several t_f_max beside the ESC climb (Fig. 2g).

    fig2g --out runs/optimal        # WAN at 10 deg: t_f_max 1, 2, t_f_ESC, 6 s; species gaps
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from soaring_common.params import EXIT_BAD_INPUT, EXIT_INTERRUPTED
from soaring_common.signals import interrupt_on_signals

from .config import ClimbConfig, config_from_mapping
from .graph_cli import parse_assignments
from .version import code_version

EXIT_SOLVE_FAILED = 3


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog='fig2g', description=__doc__.split('\n')[0].split(': ', 1)[1],
        formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    parser.add_argument('--out', type=Path, default=Path('runs/optimal'),
                        help='output directory (figure, tables, report)')
    parser.add_argument('--species', default='WAN', help='species of the t_f_max study')
    parser.add_argument('--phi-deg', type=float, default=10.0, help='fixed roll angle')
    parser.add_argument('--t-f-max-s', nargs='+', type=float, default=[1.0, 2.0, 6.0],
                        metavar='S', help="final-time bounds (the ESC's t_f is always added)")
    parser.add_argument('--intervals', type=int, default=argparse.SUPPRESS,
                        help='Hermite-Simpson intervals (default: climb_ocp.N_INTERVALS, 60)')
    parser.add_argument('--set', action='append', default=[], metavar='KEY=VALUE',
                        help='override a ClimbConfig default (repeatable)')
    parser.add_argument('--no-species', action='store_true',
                        help='skip the per-species ESC-versus-optimum gaps')
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    interrupt_on_signals()
    try:
        settings = ClimbConfig().as_dict() | parse_assignments(args.set)
        config = config_from_mapping(settings | {'species': args.species,
                                                 'phi_deg': args.phi_deg})
        if any(t <= 0.05 for t in args.t_f_max_s):
            raise ValueError('every --t-f-max-s must exceed 0.05 s')
        if getattr(args, 'intervals', 4) < 4:
            raise ValueError(f'--intervals must be >= 4, got {args.intervals}')
    except ValueError as exc:
        print(f'fig2g: {exc}', file=sys.stderr)
        return EXIT_BAD_INPUT
    try:
        from .optimal import climb_ocp
        from .optimal.fig2g import GAP_COLUMNS, TABLE_COLUMNS, run_study, species_gaps, write_table
        from .optimal.fig2g_plot import plot_fig2g
    except ImportError as exc:
        print(f'fig2g: CasADi is needed ({exc}); pip install casadi', file=sys.stderr)
        return EXIT_BAD_INPUT
    n = getattr(args, 'intervals', None) or climb_ocp.N_INTERVALS
    args.out.mkdir(parents=True, exist_ok=True)

    def progress(line: str) -> None:
        print(line, file=sys.stderr, flush=True)

    try:
        progress(f'fig2g: {config.species} at phi {config.phi_deg:g} deg, {n} intervals')
        study = run_study(config, fixed_t_f_max_s=args.t_f_max_s, n_intervals=n,
                          progress=progress)
        write_table(study.rows, TABLE_COLUMNS, args.out / 'fig2g_table.csv',
                    args.out / 'fig2g_table.md')
        plot_fig2g(study, args.out / 'fig2g.png')
        gaps = []
        if not args.no_species:
            progress('species gaps at t_f_max = t_f_ESC (phi as above, default settings)')
            base = config_from_mapping(settings | {'phi_deg': args.phi_deg})
            gaps = species_gaps(base, n_intervals=n, progress=progress)
            write_table(gaps, GAP_COLUMNS, args.out / 'fig2g_species.csv',
                        args.out / 'fig2g_species.md')
    except KeyboardInterrupt:
        print('fig2g: interrupted', file=sys.stderr)
        return EXIT_INTERRUPTED
    except (RuntimeError, ValueError) as exc:
        print(f'fig2g: solve failed: {exc}', file=sys.stderr)
        return EXIT_SOLVE_FAILED
    report = {'code_version': code_version(), 'config': config.as_dict(), 'intervals': n,
              'rows': study.rows, 'species_gaps': gaps}
    (args.out / 'fig2g_report.json').write_text(json.dumps(report, indent=2) + '\n')
    from .fig2 import markdown_table
    print(markdown_table(study.rows, TABLE_COLUMNS))
    if gaps:
        print(markdown_table(gaps, GAP_COLUMNS))
    failed = [r for r in study.rows + gaps if r.get('success') is False]
    for row in failed:
        print(f'fig2g: IPOPT did not succeed: {row["status"]}', file=sys.stderr)
    names = 'fig2g.png, fig2g_table.csv, fig2g_table.md, fig2g_report.json'
    print(f'wrote {args.out}/{names}' + (', fig2g_species.csv, fig2g_species.md' if gaps else ''))
    return EXIT_SOLVE_FAILED if failed else 0


if __name__ == '__main__':
    sys.exit(main())
