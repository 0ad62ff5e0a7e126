"""``fig2``: fly the paper's Fig. 2 study and write its figure, table, step study and target checks.

    fig2 --out runs/fig2            # in-process loop, all three species, both objectives
                                    # (each species from its grid state, paper_reading)
    fig2 --graph --species WAN      # through the ROS 2 graph, one bag per climb
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from tqdm import tqdm

from soaring_common.cli import OneLineParser, parse_assignments
from soaring_common.params import EXIT_BAD_INPUT, EXIT_INTERRUPTED
from soaring_common.signals import interrupt_on_signals
from soaring_sim.bags.run_bag import BagError
from soaring_sim.core.config import ClimbConfig, config_from_mapping
from soaring_sim.core.paper_reading import fig2_state
from soaring_sim.core.version import code_version
from soaring_sim.graph.supervisor import GraphError
from soaring_sim.studies.fig2.plot import plot_fig2
from soaring_sim.studies.fig2.study import (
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
        prog='fig2', description=__doc__.split('\n')[0].split(': ', 1)[1],
        formatter_class=argparse.ArgumentDefaultsHelpFormatter)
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
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    interrupt_on_signals()
    try:
        assignments = parse_assignments(args.set)
        base = config_from_mapping(ClimbConfig().as_dict() | assignments)
        states = species_states(args.species, set(assignments))
        configs = plan(base, species=args.species, objectives=args.objectives,
                       phi_deg=args.phi_deg, states=states)
    except ValueError as exc:
        print(f'fig2: {exc}', file=sys.stderr)
        return EXIT_BAD_INPUT
    args.out.mkdir(parents=True, exist_ok=True)
    fly = graph_flyer(args.out / 'graph_runs') if args.graph else fly_in_process
    mode = 'ROS 2 graph' if args.graph else 'in-process loop'
    bar = _progress(f'flying ({mode})')
    try:
        runs = fly_all(configs, fly, progress=bar)
    except (GraphError, BagError) as exc:
        print(f'fig2: run failed: {exc}', file=sys.stderr)
        return EXIT_RUN_FAILED
    except KeyboardInterrupt:
        print('fig2: interrupted', file=sys.stderr)
        return EXIT_INTERRUPTED
    rows = [run.row() for run in runs]
    write_table(rows, args.out / 'fig2_table.csv', args.out / 'fig2_table.md')
    plot_fig2(runs, args.out / 'fig2.png')
    checks = check_targets(rows)
    report: dict[str, Any] = {'mode': mode, 'code_version': code_version(),
                              'tuning': _tuning(base), 'states': states, 'rows': rows,
                              'targets': [c.__dict__ for c in checks]}
    print(markdown_table(rows))
    for check in checks:
        print(check.line())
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
    (args.out / 'fig2_report.json').write_text(json.dumps(report, indent=2) + '\n')
    print(f'wrote {args.out}/fig2.png, fig2_table.csv, fig2_table.md, fig2_report.json')
    return 0


def species_states(species: list[str], overridden: set[str]) -> dict[str, dict[str, float]]:
    """Each species' Fig. 2 grid state (paper_reading.fig2_state), less what ``--set`` set."""
    return {name: {k: v for k, v in fig2_state(name).items() if k not in overridden}
            for name in species}


def _tuning(config: ClimbConfig) -> dict[str, Any]:
    """The settings every run shares (all but species, objective and roll angle)."""
    shared = config.as_dict()
    for key in ('species', 'objective', 'phi_deg'):
        shared.pop(key)
    return shared


def _progress(label: str):
    return lambda items: tqdm(list(items), desc=label, unit='climb', file=sys.stderr,
                              disable=None)


if __name__ == '__main__':
    sys.exit(main())
