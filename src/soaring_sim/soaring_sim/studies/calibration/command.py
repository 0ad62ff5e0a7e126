"""``soaring calibrate``: choose the Fig. 2 set-up and the one ESC tuning on the batch engine.

Two readings (``--reading``). ``seeking`` (the default): only tunings whose feedback seeks on
the featured climb (the adaptation and feedback-share floors of ``core.ablation``, over the
seeking study's grid) are ranked, each species taking its best Table 2 grid state
(``soaring_sim.studies.calibration.seeking_search``); the best is adopted whether or not it
meets the Fig. 2 targets, and the command says which it misses. ``dither-dominated``: the
earlier search without floors (``soaring_sim.studies.calibration.search``): every (tuning,
initial state) pair of its gain grid and the Table 2 grid through staged screens, each
candidate roll-angle set ranked, the widest that meets every Fig. 2 target taken. Either way
the pick is checked at the default step and the gain's sensitivity to each gain is plotted.
``--shared-state`` asks for one initial state for all three species (dither-dominated).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import sys
from pathlib import Path

from soaring_common import jsonio, progress
from soaring_common.cli import OneLineParser, add_setting_options
from soaring_common.exit_codes import EXIT_BAD_INPUT
from soaring_sim.core.ablation import FLOOR_SETTINGS, Floors
from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.paper_reading import GAMMA0_DEG, PSI0_DEG, TABLE2_PENNYCUICK_STATES

READINGS = ('seeking', 'dither-dominated')
OBJECTIVES = ('edot', 'wdot')
CONFIRM_PICKS = 3
"""Seeking reading: the best picks flown again at the default step."""

QUICK_GAINS = {'omega_radps': (5.0, 20.0, 80.0), 'a1': (0.1, 0.3, 1.0), 'a2': (0.01, 0.1, 1.0)}
"""``--quick``: a 27-tuning grid for a fast look (and the tests)."""


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(
        prog='soaring calibrate', description=__doc__.split('\n')[0].split(': ', 1)[1])
    parser.add_argument('--out', type=Path, default=Path('runs/calibration'),
                        help='output directory (calibration.json, sensitivity.png)')
    parser.add_argument('--reading', choices=READINGS, default=READINGS[0],
                        help='seeking: rank only tunings that pass the floors; '
                             'dither-dominated: the search without floors')
    add_setting_options(parser, FLOOR_SETTINGS.values(), 'seeking reading: ')
    parser.add_argument('--floor-objectives', nargs='+', choices=OBJECTIVES, default=['edot'],
                        help='seeking reading: the objectives a tuning must seek with on the '
                             'featured climb')
    parser.add_argument('--workers', type=int, default=os.cpu_count() or 1,
                        help='processes flying the batches')
    parser.add_argument('--shared-state', action='store_true',
                        help='one initial state for all three species (default: one each)')
    parser.add_argument('--quick', action='store_true',
                        help='a 27-tuning gain grid and every 4th grid state (a fast look)')
    parser.add_argument('--min-dither-periods', type=float, default=None, metavar='N',
                        help='leave out tunings whose dither completes fewer than N periods in '
                             'the 3.26 s climb (default: search.MIN_DITHER_PERIODS, 5; 0 '
                             'keeps every tuning)')
    parser.add_argument('--no-sensitivity', action='store_true',
                        help='skip the sensitivity plot')
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    if args.workers < 1 or not (args.min_dither_periods is None
                                or 0.0 <= args.min_dither_periods < 1e3):
        print('soaring calibrate: --workers must be >= 1 and --min-dither-periods in [0, 1000)',
              file=sys.stderr)
        return EXIT_BAD_INPUT
    if args.reading == 'seeking':
        return _seeking(args, Floors(**{name: getattr(args, name) for name in FLOOR_SETTINGS}))
    from soaring_sim.studies.calibration.search import (
        GAIN_GRID,
        MIN_DITHER_PERIODS,
        Grids,
        describe,
        min_omega_radps,
        search,
        widest_met,
    )
    from soaring_sim.studies.calibration.study import fig2_misfit, fig2_rows
    from soaring_sim.studies.fig2.study import check_targets
    periods = MIN_DITHER_PERIODS if args.min_dither_periods is None else args.min_dither_periods
    args.out.mkdir(parents=True, exist_ok=True)
    base = ClimbConfig(gamma0_deg=GAMMA0_DEG, psi0_deg=PSI0_DEG)
    states = ({k: v[::4] if k == 'z0_m' else v for k, v in TABLE2_PENNYCUICK_STATES.items()}
              if args.quick else TABLE2_PENNYCUICK_STATES)
    grids = Grids.product(QUICK_GAINS if args.quick else GAIN_GRID, states,
                          omega_min_radps=min_omega_radps(periods))
    if not len(grids.gains):
        print('soaring calibrate: no tuning of the grid has that many dither periods',
              file=sys.stderr)
        return EXIT_BAD_INPUT
    print(f'soaring calibrate: {len(grids.gains)} tunings (omega >= '
          f'{min_omega_radps(periods):.3g} rad/s: {periods:g} dither periods in 3.26 s) x '
          f'{len(grids.states)} grid states (gamma0 {base.gamma0_deg:g} deg, psi0 '
          f'{base.psi0_deg:g} deg); adopting '
          f'{"one shared state" if args.shared_state else "a state per species"}')
    with progress.Stages('soaring calibrate: stage ', unit='climb') as stages:
        result = search(base, grids, workers=args.workers, progress=stages)
    print('climbs flown per stage: ' + ', '.join(
        f'{k} {v:,}' for k, v in result.flown_per_stage.items()))
    for shared in (False, True):
        which = 'one state for all species' if shared else 'a state per species'
        print(f'best per roll set, {which} (at dt {base.dt_s:g} s; worst error <= 1 meets '
              'every target):')
        for name, picks in result.ranked(shared).items():
            print(f'  {describe(picks[0])}' if picks else f'  roll {name} deg: no candidate left')
    pick = widest_met(result, args.shared_state)
    report: dict[str, object] = {
        'shared_state': args.shared_state, 'quick': args.quick,
        'min_dither_periods': periods,
        'flown_per_stage': result.flown_per_stage,
        'best_per_set': {k: [dataclasses.asdict(p) for p in v]
                         for k, v in result.best_per_set.items()},
        'best_shared_per_set': {k: [dataclasses.asdict(p) for p in v]
                                for k, v in result.best_shared_per_set.items()}}
    if pick is None:
        print('no roll set meets every target; the best of each is listed above')
    else:
        from soaring_sim.core.paper_reading import fig2_config
        from soaring_sim.studies.calibration.search import ROLL_SETS
        print(f'picked (widest roll set meeting every target): {describe(pick)}')
        chosen = dataclasses.replace(fig2_config('WAN'), **pick.gains)
        rows = fig2_rows(chosen, phi_deg=ROLL_SETS[pick.roll_set], states=pick.states)
        print(f'at the default step dt {chosen.dt_s:g} s: misfit {fig2_misfit(rows):.3f}')
        for check in check_targets(rows):
            print('  ' + check.line())
        print('to adopt it: gains in esc_controller.law.DEFAULT_GAINS, states and roll angles '
              'in soaring_sim.core.paper_reading (FIG2_STATES, FIG2_PHI_DEG)')
        report['picked'] = dataclasses.asdict(pick) | {'misfit_at_default_step':
                                                       fig2_misfit(rows)}
        if not args.no_sensitivity:
            plot_sensitivity(chosen, pick.states, args.out / 'sensitivity.png')
    (args.out / 'calibration.json').write_text(json.dumps(report, indent=2) + '\n')
    print(f'wrote {args.out}/calibration.json'
          + ('' if pick is None or args.no_sensitivity else ', sensitivity.png'))
    return 0


def _seeking(args: argparse.Namespace, floors: Floors) -> int:
    """The seeking reading (module docstring)."""
    from soaring_sim.core.ablation import adaptation
    from soaring_sim.core.paper_reading import FIG2_PHI_DEG, fig2_config
    from soaring_sim.studies.calibration.search import describe
    from soaring_sim.studies.calibration.seeking_search import floors_pass, rank, states_grid
    from soaring_sim.studies.calibration.study import fig2_misfit, fig2_rows
    from soaring_sim.studies.fig2.mechanism import ablated_rows
    from soaring_sim.studies.fig2.study import check_targets, fig2_errors, fly_in_process, plan
    from soaring_sim.studies.seeking.command import _axes
    from soaring_sim.studies.seeking.grid import as_array, tunings_of

    args.out.mkdir(parents=True, exist_ok=True)
    base = fig2_config('WAN', 'edot', 10.0)
    tunings = as_array(tunings_of(_axes(args.quick, base.dt_s)))
    J = ' and '.join('J_' + ('edot' if o == 'edot' else 'Wdot') for o in args.floor_objectives)
    print(f'soaring calibrate (seeking): {len(tunings):,} tunings of the seeking grid on the '
          f'featured climb from C_L0 0.5-1.5 with {J}; seeking: adaptation >= '
          f'{floors.adaptation_floor:g}, share from C_L0 0.5 >= {floors.share_floor:+.0%}, '
          f'dither swing <= {floors.dither_swing_max:g}')
    progress.say('soaring calibrate: flying every tuning on the featured climb from every C_L0, '
                 'with the ESC and its dither alone (the floors) ...')
    keep = floors_pass(tunings, base, objectives=args.floor_objectives, floors=floors)
    report: dict[str, object] = {'reading': 'seeking', 'floors': floors.__dict__,
                                 'floor_objectives': args.floor_objectives,
                                 'tunings': len(tunings), 'passing': int(keep.sum())}
    print(f'{int(keep.sum())} tunings seek')
    if not keep.any():
        print(f'no tuning of the grid seeks on the featured climb with {J}: nothing to adopt '
              '(the default stays the dither-dominated regime; README, "What the ESC\'s '
              'feedback does")')
        (args.out / 'calibration.json').write_text(jsonio.dumps(report))
        return 0
    states = states_grid({k: v[::4] if k == 'z0_m' else v
                          for k, v in TABLE2_PENNYCUICK_STATES.items()}
                         if args.quick else TABLE2_PENNYCUICK_STATES)
    with progress.bar(desc='soaring calibrate: ranking the seeking tunings over the grid states',
                      unit='tuning', total=int(keep.sum())) as ranked:
        picks = rank(tunings[keep], states, objectives=args.floor_objectives, floors=floors,
                     progress=lambda done, total: ranked.update(done - ranked.n))
    print(f'best picks at dt 0.01 s (roll {FIG2_PHI_DEG[0]:g}-{FIG2_PHI_DEG[-1]:g} deg; worst '
          'error <= 1 meets every target):')
    for pick in picks[:5]:
        print(f'  {describe(pick)}')
    confirmed = []
    for pick in progress.bar(picks[:CONFIRM_PICKS], unit='pick', desc='soaring calibrate: '
                             f'confirming the best picks at dt {base.dt_s:g} s'):
        chosen = dataclasses.replace(fig2_config('WAN'), **pick.gains)
        rows = fig2_rows(chosen, phi_deg=FIG2_PHI_DEG, states=pick.states)
        featured = dataclasses.replace(fig2_config('WAN', 'edot', 10.0, **pick.states['WAN']),
                                       **pick.gains)
        seeks = all(t.seeks(floors) for t in adaptation(
            [dataclasses.replace(featured, objective=o) for o in args.floor_objectives]))
        confirmed.append((fig2_misfit(rows), not seeks, pick, rows))
    misfit, lost, pick, rows = min(confirmed, key=lambda c: (c[1], c[0]))
    met = max(fig2_errors(rows)) <= 1.0
    print(f'picked (the best of {len(confirmed)} confirmed at dt {base.dt_s:g} s): '
          f'{describe(pick)}; misfit at the default step {misfit:.3f}; the floors '
          f'{"hold" if not lost else "DO NOT hold"} at its WAN state')
    runs = [fly_in_process(c) for c in plan(dataclasses.replace(fig2_config('WAN'),
                                                                **pick.gains),
                                            phi_deg=FIG2_PHI_DEG, states=pick.states)]
    ablated = ablated_rows(runs, floors)
    checks = check_targets(ablated, floors)
    for check in checks:
        print('  ' + check.line())
    by_esc = all(c.met and c.by == 'ESC' for c in checks)
    shares = [r['feedback_share'] for r in ablated]
    print(('every Fig. 2 target met' if met else 'some Fig. 2 targets missed (above)')
          + f'; feedback share at the Fig. 2 states {min(shares):+.0%} to {max(shares):+.0%}: '
          + ('every target reproduced by the ESC' if by_esc else
             'not reproduced by the ESC (a target counts as the ESC\'s only with every share '
             f'at the {floors.share_floor:+.0%} floor)'))
    print('to adopt it: a regime of soaring_sim.core.paper_reading.ESC_REGIMES with these gains '
          'and states (the default regime\'s gains are also esc_controller.law.GAIN_SETTINGS\' '
          'defaults)')
    report |= {'picks': [dataclasses.asdict(p) for p in picks[:10]],
               'picked': dataclasses.asdict(pick) | {'misfit_at_default_step': misfit,
                                                     'floors_hold': not lost, 'met': met,
                                                     'reproduced_by_esc': by_esc,
                                                     'rows': ablated}}
    (args.out / 'calibration.json').write_text(jsonio.dumps(report))
    if not args.no_sensitivity:
        plot_sensitivity(dataclasses.replace(fig2_config('WAN'), **pick.gains), pick.states,
                         args.out / 'sensitivity.png')
    print(f'wrote {args.out}/calibration.json'
          + ('' if args.no_sensitivity else ', sensitivity.png'))
    return 0


SWEEPS = {'omega_radps': (5.0, 10.0, 20.0, 40.0, 80.0, 160.0),
          'a1': (0.05, 0.1, 0.2, 0.4, 0.8, 1.6), 'a2': (0.01, 0.03, 0.1, 0.3, 1.0, 3.0)}
LINE_STYLE = {'edot': '-', 'wdot': '--'}
SPECIES_COLOR = {'WAN': 'tab:blue', 'BBA': 'tab:green', 'GHA': 'tab:orange'}


def plot_sensitivity(base: ClimbConfig, states: dict[str, dict[str, float]],
                     path: Path) -> Path:
    """delta_E at phi = 10 deg against each gain, the chosen value marked."""
    import matplotlib

    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    from soaring_sim.studies.calibration.study import sensitivity
    fig, axes = plt.subplots(1, len(SWEEPS), figsize=(5 * len(SWEEPS), 4.2),
                             constrained_layout=True)
    sweeps = progress.bar(SWEEPS.items(), desc='soaring calibrate: sensitivity sweeps',
                          unit='sweep')
    for (name, values), ax in zip(sweeps, axes, strict=False):  # sweeps first: its bar ends
        gains = sensitivity(base, name, values, states=states)
        for (species, objective), series in gains.items():
            ax.plot(values, series, LINE_STYLE[objective], color=SPECIES_COLOR[species],
                    label=f'{species} J_{objective}', marker='.')
        ax.axvline(getattr(base, name), color='k', lw=0.8, ls=':', label='chosen')
        ax.set_xscale('log')
        ax.set_xlabel(name)
        ax.set_ylabel('delta_E (J) at phi = 10 deg')
        ax.grid(alpha=0.3, which='both')
    axes[0].legend(fontsize=8)
    fig.suptitle('Energy gain of the windward climb against the ESC tuning')
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


if __name__ == '__main__':
    sys.exit(main())
