"""``soaring calibrate --reading dither-dominated``: the search without floors
(``soaring_sim.studies.calibration.search``) over a gain grid and the Table 2 grid states, its
ranking printed, the widest roll set that meets every Fig. 2 target checked at the default step
and written to calibration.json (with sensitivity.png)."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path
from typing import Any

from soaring_common import progress
from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.paper_reading import GAMMA0_DEG, PSI0_DEG, fig2_config
from soaring_sim.studies.calibration.search import (
    GAIN_GRID,
    ROLL_SETS,
    Grids,
    Pick,
    SearchResult,
    describe,
    min_omega_radps,
    search,
    widest_met,
)
from soaring_sim.studies.calibration.study import fig2_misfit, fig2_rows, table2_states
from soaring_sim.studies.fig2.study import check_targets

QUICK_GAINS = {'omega_radps': (5.0, 20.0, 80.0), 'a1': (0.1, 0.3, 1.0), 'a2': (0.01, 0.1, 1.0)}
"""``--quick``: a 27-tuning grid for a fast look (and the tests)."""
BASE = ClimbConfig(gamma0_deg=GAMMA0_DEG, psi0_deg=PSI0_DEG)
"""The climb every candidate flies, but for its gains and initial state."""


def grids_for(quick: bool, periods: float) -> Grids:
    """The (tuning, initial state) grids: tunings whose dither completes ``periods`` periods
    in the climb; ValueError when none does."""
    grids = Grids.product(QUICK_GAINS if quick else GAIN_GRID, table2_states(quick),
                          omega_min_radps=min_omega_radps(periods))
    if not len(grids.gains):
        raise ValueError('no tuning of the grid has that many dither periods')
    return grids


def calibrate_dither_dominated(out: Path, grids: Grids, *, periods: float, quick: bool,
                               shared_state: bool, workers: int, sensitivity: bool) -> None:
    """Search ``grids``, print the ranking and the pick, write ``out``/calibration.json (and
    sensitivity.png of the pick unless ``sensitivity`` is False)."""
    out.mkdir(parents=True, exist_ok=True)
    print(f'soaring calibrate: {len(grids.gains)} tunings (omega >= '
          f'{min_omega_radps(periods):.3g} rad/s: {periods:g} dither periods in 3.26 s) x '
          f'{len(grids.states)} grid states (gamma0 {BASE.gamma0_deg:g} deg, psi0 '
          f'{BASE.psi0_deg:g} deg); adopting '
          f'{"one shared state" if shared_state else "a state per species"}')
    with progress.Stages('soaring calibrate: stage ', unit='climb') as stages:
        result = search(BASE, grids, workers=workers, progress=stages)
    print_ranking(result)
    pick = widest_met(result, shared_state)
    report = {'shared_state': shared_state, 'quick': quick, 'min_dither_periods': periods,
              **result_report(result)}
    if pick is None:
        print('no roll set meets every target; the best of each is listed above')
    else:
        print(f'picked (widest roll set meeting every target): {describe(pick)}')
        chosen = dataclasses.replace(fig2_config('WAN'), **pick.gains)
        report['picked'] = dataclasses.asdict(pick) | {
            'misfit_at_default_step': check_at_default_step(chosen, pick)}
        if sensitivity:
            from soaring_sim.studies.calibration.sensitivity_plot import plot_sensitivity
            plot_sensitivity(chosen, pick.states, out / 'sensitivity.png')
    (out / 'calibration.json').write_text(json.dumps(report, indent=2) + '\n')
    print(f'wrote {out}/calibration.json'
          + ('' if pick is None or not sensitivity else ', sensitivity.png'))


def print_ranking(result: SearchResult) -> None:
    """The climbs flown per stage and the best candidate of each roll set, both ways."""
    print('climbs flown per stage: ' + ', '.join(
        f'{k} {v:,}' for k, v in result.flown_per_stage.items()))
    for shared in (False, True):
        which = 'one state for all species' if shared else 'a state per species'
        print(f'best per roll set, {which} (at dt {BASE.dt_s:g} s; worst error <= 1 meets '
              'every target):')
        for name, picks in result.ranked(shared).items():
            print(f'  {describe(picks[0])}' if picks else f'  roll {name} deg: no candidate left')


def result_report(result: SearchResult) -> dict[str, Any]:
    """What calibration.json keeps of the search."""
    return {'flown_per_stage': result.flown_per_stage,
            'best_per_set': {k: [dataclasses.asdict(p) for p in v]
                             for k, v in result.best_per_set.items()},
            'best_shared_per_set': {k: [dataclasses.asdict(p) for p in v]
                                    for k, v in result.best_shared_per_set.items()}}


def check_at_default_step(chosen: ClimbConfig, pick: Pick) -> float:
    """Fly ``pick`` (gains in ``chosen``) at the default step, print its misfit and each Fig. 2
    target's check and how to adopt it; the misfit."""
    rows = fig2_rows(chosen, phi_deg=ROLL_SETS[pick.roll_set], states=pick.states)
    misfit = fig2_misfit(rows)
    print(f'at the default step dt {chosen.dt_s:g} s: misfit {misfit:.3f}')
    for check in check_targets(rows):
        print('  ' + check.line())
    print('to adopt it: gains in esc_controller.law.DEFAULT_GAINS, states and roll angles '
          'in soaring_sim.core.paper_reading (FIG2_STATES, FIG2_PHI_DEG)')
    return misfit
