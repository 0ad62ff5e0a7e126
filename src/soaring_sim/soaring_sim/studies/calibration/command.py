"""``calibrate_esc``: choose the Fig. 2 set-up and the one ESC tuning on the batch engine.

Flies every (tuning, initial state) pair of the gain grid and the Table 2 grid through the
stages of ``soaring_sim.studies.calibration.search``, ranks each candidate roll-angle set,
takes the widest that meets every Fig. 2 target, checks it at the default step and plots
the gain's sensitivity to each gain around it. ``--shared-state`` asks for one initial
state for all three species.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import sys
from pathlib import Path

from tqdm import tqdm

from soaring_common.cli import OneLineParser
from soaring_common.exit_codes import EXIT_BAD_INPUT
from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.paper_reading import GAMMA0_DEG, PSI0_DEG, TABLE2_PENNYCUICK_STATES

QUICK_GAINS = {'omega_radps': (5.0, 20.0, 80.0), 'a1': (0.1, 0.3, 1.0), 'a2': (0.01, 0.1, 1.0)}
"""``--quick``: a 27-tuning grid for a fast look (and the tests)."""


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(
        prog='calibrate_esc', description=__doc__.split('\n')[0].split(': ', 1)[1],
        formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    parser.add_argument('--out', type=Path, default=Path('runs/calibration'),
                        help='output directory (calibration.json, sensitivity.png)')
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
        print('calibrate_esc: --workers must be >= 1 and --min-dither-periods in [0, 1000)',
              file=sys.stderr)
        return EXIT_BAD_INPUT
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
        print('calibrate_esc: no tuning of the grid has that many dither periods',
              file=sys.stderr)
        return EXIT_BAD_INPUT
    print(f'calibrate_esc: {len(grids.gains)} tunings (omega >= '
          f'{min_omega_radps(periods):.3g} rad/s: {periods:g} dither periods in 3.26 s) x '
          f'{len(grids.states)} grid states (gamma0 {base.gamma0_deg:g} deg, psi0 '
          f'{base.psi0_deg:g} deg); adopting '
          f'{"one shared state" if args.shared_state else "a state per species"}')
    bars: dict[str, tqdm] = {}

    def progress(stage: str, done: int, total: int) -> None:
        bar = bars.get(stage)
        if bar is None:
            bar = bars[stage] = tqdm(desc=f'stage {stage}', unit='climb', file=sys.stderr,
                                     disable=None, total=0)
        bar.total = max(bar.total, total)
        bar.n = done
        bar.refresh()

    result = search(base, grids, workers=args.workers, progress=progress)
    for bar in bars.values():
        bar.close()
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
    for ax, (name, values) in zip(axes, tqdm(SWEEPS.items(), desc='sensitivity sweeps',
                                             file=sys.stderr, disable=None), strict=False):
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
