"""``calibrate_esc``: rerun the choice of the one ESC tuning, and plot how sensitive it is.

By default: a seeded random search of SEARCH_BOUNDS scored by the Fig. 2 misfit, a Nelder-Mead
refinement of the best, then energy gain against the dither frequency and against each gain
(three species, both objectives, phi = 10 deg), with the defaults marked.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import sys
from pathlib import Path

import matplotlib

matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from tqdm import tqdm  # noqa: E402

from .calibration import SEARCH_BOUNDS, fig2_misfit, fig2_rows, random_search, refine, sensitivity  # noqa: E402
from .config import ClimbConfig  # noqa: E402
from .fig2 import check_targets  # noqa: E402

SWEEPS = {
    'omega_radps': np.geomspace(5.0, 120.0, 13),
    'a1': np.geomspace(0.1, 4.0, 13),
    'a2': np.geomspace(0.02, 1.0, 13),
}
LINE_STYLE = {'edot': '-', 'wdot': '--'}
SPECIES_COLOR = {'WAN': 'tab:blue', 'BBA': 'tab:green', 'GHA': 'tab:orange'}


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog='calibrate_esc', description=__doc__.split('\n')[0].split(': ', 1)[1],
        formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    parser.add_argument('--out', type=Path, default=Path('runs/calibration'),
                        help='output directory (calibration.json, sensitivity.png)')
    parser.add_argument('--search', type=int, default=300, metavar='N',
                        help='random tunings to score (0 skips the search and refinement)')
    parser.add_argument('--refine', type=int, default=200, metavar='N',
                        help='Nelder-Mead evaluations from the best random tuning (0 skips)')
    parser.add_argument('--seed', type=int, default=1, help='seed of the random search')
    parser.add_argument('--workers', type=int, default=os.cpu_count() or 1,
                        help='processes for the random search')
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    if args.search < 0 or args.refine < 0 or args.workers < 1:
        print('calibrate_esc: --search and --refine must be >= 0, --workers >= 1',
              file=sys.stderr)
        return 2
    args.out.mkdir(parents=True, exist_ok=True)
    defaults = ClimbConfig()
    report: dict[str, object] = {'bounds': SEARCH_BOUNDS, 'seed': args.seed}
    if args.search:
        ranked = random_search(
            defaults, count=args.search, seed=args.seed, workers=args.workers,
            progress=lambda it: tqdm(it, total=args.search + 1, desc='random search',
                                     unit='tuning', file=sys.stderr, disable=None))
        best = ranked[0]
        print(f'random search: best misfit {best.misfit:.3f} of {len(ranked)} tunings')
        if args.refine:
            bar = tqdm(total=args.refine, desc='refine (Nelder-Mead)', unit='tuning',
                       file=sys.stderr, disable=None)

            def tick(n: int, misfit: float) -> None:
                bar.update(1)
                bar.set_postfix(misfit=f'{misfit:.3f}')

            best = min(best, refine(defaults, best.settings, max_evaluations=args.refine,
                                    progress=tick), key=lambda c: c.misfit)
            bar.close()
        report['best'] = {'misfit_screened': best.misfit, 'settings': best.settings}
        chosen = dataclasses.replace(defaults, **best.settings)
        rows = fig2_rows(chosen)
        report['best']['misfit_at_default_step'] = fig2_misfit(rows)
        print('best tuning (set these as ClimbConfig defaults to adopt it):')
        for name, value in best.settings.items():
            print(f'  {name} = {value:.4g}   (current default {getattr(defaults, name):.4g})')
        for check in check_targets(rows):
            print('  ' + check.line())
    current_rows = fig2_rows(defaults)
    report['defaults'] = {'misfit': fig2_misfit(current_rows),
                          'settings': {n: getattr(defaults, n) for n in SEARCH_BOUNDS}}
    print(f'current defaults: misfit {fig2_misfit(current_rows):.3f} '
          '(below 1.1 only when every Fig. 2 target is met)')
    plot_sensitivity(defaults, args.out / 'sensitivity.png')
    (args.out / 'calibration.json').write_text(json.dumps(report, indent=2) + '\n')
    print(f'wrote {args.out}/sensitivity.png, calibration.json')
    return 0


def plot_sensitivity(base: ClimbConfig, path: Path) -> Path:
    """delta_E at phi = 10 deg against each swept setting, the default marked."""
    fig, axes = plt.subplots(1, len(SWEEPS), figsize=(5 * len(SWEEPS), 4.2),
                             constrained_layout=True)
    for ax, (name, values) in zip(axes, tqdm(SWEEPS.items(), desc='sensitivity sweeps',
                                             file=sys.stderr, disable=None)):
        gains = sensitivity(base, name, values)
        for (species, objective), series in gains.items():
            ax.plot(values, series, LINE_STYLE[objective], color=SPECIES_COLOR[species],
                    label=f'{species} J_{objective}', marker='.')
        ax.axvline(getattr(base, name), color='k', lw=0.8, ls=':', label='default')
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
