"""``fig2``: fly the paper's Fig. 2 study and write its figure, table, step study and target checks.

Every climb is also flown with its dither alone (a1 = 0) and with C_L held at C_L0, and from
every C_L0 of the adaptation test; each target met says whether the ESC (feedback share at the
floor in every climb it draws on) or the dither met it.

    fig2 --out runs/fig2            # in-process loop, all three species, both objectives
                                    # (each species from its grid state, paper_reading)
    fig2 --graph --species WAN      # through the ROS 2 graph, one bag per climb
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from soaring_common import jsonio, progress
from soaring_common.cli import (
    OneLineParser,
    add_setting_options,
    parse_assignments,
    refuse_set_of_options,
)
from soaring_common.command_errors import failing, refusing, run_command
from soaring_common.outputs import output_dir
from soaring_common.signals import interrupt_on_signals
from soaring_sim.bags.run_bag import BagError
from soaring_sim.core.config import ClimbConfig, config_from_mapping
from soaring_sim.core.paper_reading import (
    DEFAULT_REGIME,
    REGIME_NAMES,
    esc_regime,
    fig2_state,
)
from soaring_sim.core.seeking_criteria import FLOOR_SETTINGS, Floors
from soaring_sim.core.version import code_version
from soaring_sim.graph.supervisor import GraphError
from soaring_sim.studies.fig2.mechanism import (
    ADAPTATION_SUMMARY_COLUMNS,
    ADAPTATION_TABLE_COLUMNS,
    ablated_rows,
    ablation_lines,
    adaptation_line,
    adaptation_tables,
)
from soaring_sim.studies.fig2.plot import plot_fig2, plot_fig2_adaptation
from soaring_sim.studies.fig2.study import (
    ABLATED_COLUMNS,
    OBJECTIVES,
    PHI_DEG,
    SPECIES,
    check_targets,
    fly_all,
    fly_in_process,
    graph_flyer,
    markdown_table,
    plan,
    step_study,
    write_table,
)

EXIT_RUN_FAILED = 3
STEP_STUDY_FACTOR = 10
STEP_STUDY_LIMIT = 0.005


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(
        prog='soaring fig2', description=__doc__.split('\n')[0].split(': ', 1)[1])
    parser.add_argument('--out', type=Path, default=Path('runs/fig2'),
                        help='output directory (figure, table, step study, targets)')
    parser.add_argument('--graph', action='store_true',
                        help='fly every climb through the ROS 2 graph (one bag per climb)')
    parser.add_argument('--species', nargs='+', default=list(SPECIES), metavar='NAME',
                        help='species to fly')
    parser.add_argument('--objectives', nargs='+', default=list(OBJECTIVES), choices=OBJECTIVES,
                        help='measured objectives')
    parser.add_argument('--phi-deg', nargs='+', type=float, default=list(PHI_DEG),
                        metavar='DEG', help='fixed roll angles')
    parser.add_argument('--set', action='append', default=[], metavar='KEY=VALUE',
                        help='override a ClimbConfig default for every run (repeatable)')
    parser.add_argument('--no-step-study', action='store_true',
                        help=f'skip flying every run again at a {STEP_STUDY_FACTOR}x smaller step')
    parser.add_argument('--regime', choices=REGIME_NAMES, default=DEFAULT_REGIME,
                        help='the ESC tuning and the grid states it was calibrated with '
                             '(soaring_sim.core.paper_reading.ESC_REGIMES); --set overrides '
                             'its gains and states')
    parser.add_argument('--no-adaptation', action='store_true',
                        help='skip flying every climb from C_L0 = 0.5 ... 1.5')
    add_setting_options(parser, FLOOR_SETTINGS.values())
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    interrupt_on_signals()
    return run_command('soaring fig2', lambda: _fig2(args))


def _fig2(args: argparse.Namespace) -> int:
    """Fly, write and check the Fig. 2 climbs of ``args``; raises CommandEnd on bad input or a
    failed run (soaring_common.command_errors)."""
    with refusing(ValueError):
        floors = Floors(**{name: getattr(args, name) for name in FLOOR_SETTINGS})
        assignments = parse_assignments(args.set)
        refuse_set_of_options(assignments, {'species': '--species', 'objective': '--objectives',
                                            'phi_deg': '--phi-deg'})
        regime = esc_regime(args.regime)
        base = config_from_mapping(ClimbConfig().as_dict() | regime.gains | assignments)
        states = species_states(args.species, set(assignments), regime.name)
        configs = plan(base, species=args.species, objectives=args.objectives,
                       phi_deg=args.phi_deg, states=states)
    output_dir(args.out)
    fly = graph_flyer(args.out / 'graph_runs') if args.graph else fly_in_process
    mode = 'ROS 2 graph' if args.graph else 'in-process loop'
    with failing(GraphError, BagError, prefix='run failed: ', code=EXIT_RUN_FAILED):
        runs = fly_all(configs, fly, progress=_progress(f'flying ({mode})'))
    print('soaring fig2: flying each climb again with its dither alone and with constant C_L ...',
          file=sys.stderr)
    rows = ablated_rows(runs, floors)
    write_table(rows, args.out / 'fig2_table.csv', args.out / 'fig2_table.md', ABLATED_COLUMNS)
    plot_fig2(runs, args.out / 'fig2.png')
    checks = check_targets(rows, floors)
    report: dict[str, Any] = {'mode': mode, 'code_version': code_version(),
                              'regime': args.regime,
                              'tuning': _tuning(base), 'states': states, 'rows': rows,
                              'floors': floors.__dict__,
                              'targets': [c.__dict__ for c in checks]}
    print(markdown_table(rows, ABLATED_COLUMNS))
    for line in ablation_lines(rows, floors):
        print(line)
    for check in checks:
        print(check.line())
    if not args.no_adaptation:
        print('soaring fig2: flying each climb from C_L0 = 0.5 ... 1.5 (adaptation) ...',
              file=sys.stderr)
        tests, adaptation_rows, summary = adaptation_tables(configs, floors)
        write_table(adaptation_rows, args.out / 'fig2_adaptation.csv',
                    args.out / 'fig2_adaptation.md', ADAPTATION_TABLE_COLUMNS)
        plot_fig2_adaptation(configs, tests, args.out / 'fig2_adaptation.png')
        print(markdown_table(summary, ADAPTATION_SUMMARY_COLUMNS))
        print(adaptation_line(summary, floors))
        report['adaptation'] = {'rows': adaptation_rows, 'summary': summary}
    if not args.no_step_study:
        study = step_study(configs, factor=STEP_STUDY_FACTOR,
                           progress=_progress(f'step study (dt/{STEP_STUDY_FACTOR})'))
        worst = max(study, key=lambda r: r['relative_difference'])
        met = worst['relative_difference'] < STEP_STUDY_LIMIT
        line = (f'[{"met" if met else "MISSED"}] step study: delta_E at dt and dt/'
                f'{STEP_STUDY_FACTOR} differ by {STEP_STUDY_LIMIT:.1%} or less in every run: '
                f'largest {worst["relative_difference"]:.3%} ({worst["species"]} '
                f'J_{worst["objective"]} phi={worst["phi_deg"]:g})')
        print(line)
        report['step_study'] = study
        report['targets'].append({'target': 'step study', 'measured': line, 'met': met})
    (args.out / 'fig2_report.json').write_text(jsonio.dumps(report))
    print(f'wrote {args.out}/fig2.png, fig2_table.csv, fig2_table.md, fig2_report.json'
          + ('' if args.no_adaptation else ', fig2_adaptation.csv, .md, .png'))
    return 0


def species_states(species: list[str], overridden: set[str],
                   regime: str = DEFAULT_REGIME) -> dict[str, dict[str, float]]:
    """Each species' Fig. 2 grid state in ``regime`` (paper_reading.fig2_state), less what
    ``--set`` set."""
    return {name: {k: v for k, v in fig2_state(name, regime).items() if k not in overridden}
            for name in species}


def _tuning(config: ClimbConfig) -> dict[str, Any]:
    """The settings every run shares (all but species, objective and roll angle)."""
    shared = config.as_dict()
    for key in ('species', 'objective', 'phi_deg'):
        shared.pop(key)
    return shared


def _progress(label: str):
    """Climbs counted on stderr: a bar on a terminal, a few lines elsewhere
    (soaring_common.progress)."""
    return progress.each(f'soaring fig2: {label}', unit='climb')


if __name__ == '__main__':
    sys.exit(main())
