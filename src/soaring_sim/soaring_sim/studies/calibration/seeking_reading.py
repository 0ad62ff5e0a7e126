"""``soaring calibrate`` (the seeking reading): only tunings whose feedback seeks on the
featured climb (every criterion of core.seeking_criteria at every dither phase, and with J
offset by its range: the seeking study's judgement) are ranked
(``soaring_sim.studies.calibration.seeking_search``), the best few confirmed at the default
step, the pick's Fig. 2 targets checked three ways and written to calibration.json (with
sensitivity.png)."""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from soaring_common import jsonio, progress
from soaring_sim.core.paper_reading import FIG2_PHI_DEG, fig2_config
from soaring_sim.core.seeking_criteria import Floors
from soaring_sim.studies.calibration.search import Pick, describe
from soaring_sim.studies.calibration.seeking_search import floors_pass, rank, states_grid
from soaring_sim.studies.calibration.study import fig2_misfit, fig2_rows, table2_states
from soaring_sim.studies.fig2.mechanism import ablated_rows
from soaring_sim.studies.fig2.study import check_targets, fig2_errors, fly_in_process, plan
from soaring_sim.studies.seeking.command import quick_axes
from soaring_sim.studies.seeking.grid import as_array, tunings_of
from soaring_sim.studies.seeking.study import PHASES_DEG

CONFIRM_PICKS = 3
"""The best picks flown again at the default step."""
FEATURED = fig2_config('WAN', 'edot', 10.0)
"""The featured climb the floors are tested on."""


def calibrate_seeking(out: Path, floors: Floors, *, objectives: Sequence[str], quick: bool,
                      sensitivity: bool) -> None:
    """The seeking reading (module docstring): print what it finds, write
    ``out``/calibration.json (and sensitivity.png unless ``sensitivity`` is False)."""
    out.mkdir(parents=True, exist_ok=True)
    tunings = as_array(tunings_of(quick_axes(quick, FEATURED.dt_s)))
    J = ' and '.join('J_' + ('edot' if o == 'edot' else 'Wdot') for o in objectives)
    print(f'soaring calibrate (seeking): {len(tunings):,} tunings of the seeking grid on the '
          f'featured climb from C_L0 0.5-1.5 at {len(PHASES_DEG)} dither phases with {J}; a '
          f'tuning seeks when it passes every criterion of docs/seeking.md at every phase and '
          f'with J offset by its range (gap closure >= {floors.closure_floor:g}, feedback '
          f'closure >= {floors.feedback_closure_floor:g}, adaptation >= '
          f'{floors.adaptation_floor:g}, dither swing <= {floors.dither_swing_max:g}, ...)')
    progress.say('soaring calibrate: flying every tuning on the featured climb at every phase '
                 'from every C_L0, with the ESC and its dither alone ...')
    keep = floors_pass(tunings, FEATURED, objectives=objectives, floors=floors)
    report: dict[str, object] = {'reading': 'seeking', 'floors': floors.__dict__,
                                 'floor_objectives': objectives,
                                 'tunings': len(tunings), 'passing': int(keep.sum())}
    print(f'{int(keep.sum())} tunings seek at every phase')
    if not keep.any():
        print(f'no tuning of the grid seeks on the featured climb with {J} at every dither '
              'phase: nothing to adopt (the default stays the dither-dominated regime; '
              'docs/seeking.md)')
        (out / 'calibration.json').write_text(jsonio.dumps(report))
        return
    picks = ranked(tunings[keep], objectives, floors, quick)
    misfit, lost, pick, rows = confirmed_best(picks, objectives, floors)
    met = max(fig2_errors(rows)) <= 1.0
    print(f'picked (the best of {min(len(picks), CONFIRM_PICKS)} confirmed at dt '
          f'{FEATURED.dt_s:g} s): {describe(pick)}; misfit at the default step {misfit:.3f}; '
          f'the floors {"hold" if not lost else "DO NOT hold"} at its WAN state')
    ablated, by_esc = three_way_check(pick, floors, met)
    report |= {'picks': [dataclasses.asdict(p) for p in picks[:10]],
               'picked': dataclasses.asdict(pick) | {'misfit_at_default_step': misfit,
                                                     'floors_hold': not lost, 'met': met,
                                                     'reproduced_by_esc': by_esc,
                                                     'rows': ablated}}
    (out / 'calibration.json').write_text(jsonio.dumps(report))
    if sensitivity:
        from soaring_sim.studies.calibration.sensitivity_plot import plot_sensitivity
        plot_sensitivity(dataclasses.replace(fig2_config('WAN'), **pick.gains), pick.states,
                         out / 'sensitivity.png')
    print(f'wrote {out}/calibration.json' + ('' if not sensitivity else ', sensitivity.png'))


def ranked(tunings: np.ndarray, objectives: Sequence[str], floors: Floors,
           quick: bool) -> list[Pick]:
    """The seeking ``tunings`` ranked over the grid states (best misfit first, progress on
    stderr); the best five printed."""
    states = states_grid(table2_states(quick))
    with progress.Stages('soaring calibrate: ', unit='tuning') as stages:
        picks = rank(tunings, states, objectives=objectives, floors=floors,
                     progress=lambda done, total: stages(
                         'ranking the seeking tunings over the grid states', done, total))
    print(f'best picks at dt 0.01 s (roll {FIG2_PHI_DEG[0]:g}-{FIG2_PHI_DEG[-1]:g} deg; worst '
          'error <= 1 meets every target):')
    for pick in picks[:5]:
        print(f'  {describe(pick)}')
    return picks


def confirmed_best(picks: Sequence[Pick], objectives: Sequence[str], floors: Floors
                   ) -> tuple[float, bool, Pick, list[dict[str, Any]]]:
    """The best CONFIRM_PICKS of ``picks`` flown at the default step: (misfit, whether the
    floors are lost at its WAN state, pick, its Fig. 2 rows) of the best, one whose floors
    hold first."""
    confirmed = []
    for pick in progress.bar(picks[:CONFIRM_PICKS], unit='pick', desc='soaring calibrate: '
                             f'confirming the best picks at dt {FEATURED.dt_s:g} s'):
        chosen = dataclasses.replace(fig2_config('WAN'), **pick.gains)
        rows = fig2_rows(chosen, phi_deg=FIG2_PHI_DEG, states=pick.states)
        featured = dataclasses.replace(fig2_config('WAN', 'edot', 10.0, **pick.states['WAN']),
                                       **pick.gains)
        seeks = bool(floors_pass(np.array([[pick.gains[k] for k in ('omega_radps', 'a1', 'a2')]]),
                                 featured, objectives=objectives, floors=floors)[0])
        confirmed.append((fig2_misfit(rows), not seeks, pick, rows))
    return min(confirmed, key=lambda c: (c[1], c[0]))


def three_way_check(pick: Pick, floors: Floors, met: bool) -> tuple[list[dict[str, Any]], bool]:
    """Fly ``pick``'s Fig. 2 climbs three ways and print each target's check and whether the
    ESC reproduces them; (the rows, whether every target is the ESC's)."""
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
    return ablated, by_esc
