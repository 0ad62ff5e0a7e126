"""The calibration: the Fig. 2 misfit, the staged search on the batch engine, sensitivity."""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.paper_reading import FIG2_STATES, fig2_config
from soaring_sim.core.seeking_criteria import Floors
from soaring_sim.studies.calibration.search import ROLL_SETS, Grids, search, widest_met
from soaring_sim.studies.calibration.study import fig2_errors, fig2_misfit, sensitivity
from soaring_sim.studies.fig2.study import fly_in_process, plan

PAPER = {'WAN': (58.0, 107.0), 'BBA': (34.0, 50.0), 'GHA': (35.0, 51.0)}
"""Fig. 2 caption, typed from the paper."""


def _rows(scale: float, t_f_s: float = 3.26) -> list[dict[str, object]]:
    """Rows whose gains span each species' published range times ``scale``."""
    rows = []
    for species, (lo, hi) in PAPER.items():
        for objective in ('edot', 'wdot'):
            for phi, gain in ((0.0, hi), (10.0, (lo + hi) / 2), (20.0, lo)):
                rows.append({'species': species, 'objective': objective, 'phi_deg': phi,
                             't_f_s': t_f_s, 'delta_E_J': gain * scale, 'CL_min': 0.5,
                             'CL_max': 1.4, 'n_max': 2.0, 'across_wind_m': phi,
                             'upwind_m': 30.0, 'end_reason': 'climb_end'})
    return rows


def test_misfit_is_below_the_met_threshold_only_when_every_target_is_met() -> None:
    assert max(fig2_errors(_rows(1.0))) <= 1.0
    assert fig2_misfit(_rows(1.0)) < 1.1
    assert fig2_misfit(_rows(1.3)) > 1.1          # every gain 30% high: range target missed
    assert fig2_misfit(_rows(1.0, t_f_s=2.0)) > 1.1  # WAN climb 39% short
    # 20% high at both ends: each range end is off by 0.2 / 0.15 tolerances
    assert math.isclose(max(fig2_errors(_rows(1.2))), 0.2 / 0.15)


def test_the_search_scores_as_flying_each_candidate_alone_does() -> None:
    """Two tunings x two grid states, searched on the batch engine; the pick's errors over the
    0-20 deg roll set must be those of its climbs flown one at a time with fly_climb and scored
    by fig2_errors (a second route to the same answer), and each species' state the better of
    the two by that route."""
    fields = ('VW_ref_mps', 'z0_m', 'V0_mps', 'CL0')
    defaults = ClimbConfig()
    grids = Grids(gains=np.array([[defaults.omega_radps, a1, defaults.a2]
                                  for a1 in (defaults.a1, defaults.a1 * 2)]),
                  states=np.array([[FIG2_STATES[s][k] for k in fields] for s in ('WAN', 'BBA')]))
    result = search(fig2_config('WAN'), grids, workers=1)
    picks = result.best_per_set['0-20/5']
    assert picks, 'the calibrated set-up must survive its own search'
    pick = picks[0]
    roll = ROLL_SETS['0-20/5']
    base = dataclasses.replace(fig2_config('WAN'), **pick.gains)

    def worst(species: str, state: dict[str, float]) -> float:
        rows = [fly_in_process(c).row() for c in plan(base, species=[species], phi_deg=roll,
                                                         states={species: state})]
        if any(r['end_reason'] != 'climb_end' or not 0.0 < r['CL_min'] <= r['CL_max'] < 1.5
               for r in rows):
            return math.inf
        return max(fig2_errors(rows))

    for species in ('WAN', 'BBA', 'GHA'):
        alone = {tuple(s): worst(species, dict(zip(fields, map(float, s), strict=True)))
                 for s in grids.states}
        chosen = tuple(pick.states[species][k] for k in fields)
        assert alone[chosen] == min(alone.values())
    by_hand = max(worst(n, pick.states[n]) for n in ('WAN', 'BBA', 'GHA'))
    assert math.isclose(pick.worst, by_hand, rel_tol=1e-9)


def test_each_stage_announces_the_climbs_it_flies() -> None:
    """calibrate's stage lines come from the counts a stage reports: its first report already
    carries the whole stage's total (every species' part), which is what its climbs, counted as
    the engine returns them, add up to, and what the search says it flew."""
    fields = ('VW_ref_mps', 'z0_m', 'V0_mps', 'CL0')
    defaults = ClimbConfig()
    grids = Grids(gains=np.array([[defaults.omega_radps, a1, defaults.a2]
                                  for a1 in (defaults.a1, defaults.a1 * 2)]),
                  states=np.array([[FIG2_STATES[s][k] for k in fields] for s in ('WAN', 'BBA')]))
    reports: dict[str, list[tuple[int, int]]] = {}
    result = search(fig2_config('WAN'), grids, workers=1,
                    progress=lambda stage, done, total: reports.setdefault(stage, []).append(
                        (done, total)))
    assert list(reports) == list(result.flown_per_stage)
    for stage, seen in reports.items():
        totals = {total for _, total in seen}
        assert len(totals) == 1, (stage, seen)  # announced once, never grown
        (total,) = totals
        steps = [b - a for (a, _), (b, _) in zip([(0, 0), *seen], seen, strict=False)]
        assert all(step > 0 for step in steps) and sum(steps) == total, (stage, seen)
        assert result.flown_per_stage[stage] == total
    assert reports['1 featured climb'][-1][1] == len(grids.gains) * len(grids.states)
    assert len(reports['2 pure windward climb']) >= 3  # one part per species, one stage


def test_widest_met_takes_the_largest_bank_that_meets_every_target() -> None:
    from soaring_sim.studies.calibration.search import Pick, SearchResult

    def pick(roll: str, worst: float) -> Pick:
        return Pick(roll_set=roll, gains={}, states={}, errors=[worst])
    result = SearchResult(best_per_set={'0-20/5': [pick('0-20/5', 0.5)],
                                        '0-30/10': [pick('0-30/10', 0.9)],
                                        '0-40/10': [pick('0-40/10', 1.5)]},
                          best_shared_per_set={}, flown_per_stage={})
    assert widest_met(result).roll_set == '0-30/10'


def test_sensitivity_flies_each_value_for_each_species_and_objective() -> None:
    base = dataclasses.replace(fig2_config('BBA'), dt_s=0.01)
    gains = sensitivity(base, 'a2', [0.05, 0.2], species=['BBA'],
                        states={'BBA': FIG2_STATES['BBA']})
    assert set(gains) == {('BBA', 'edot'), ('BBA', 'wdot')}
    assert all(len(series) == 2 and all(g > 0 for g in series) for series in gains.values())


LOOSE = Floors(adaptation_floor=-5.0, closure_floor=-5.0, feedback_closure_floor=-5.0,
               sign_test=False, limit_share_max=1.0)
"""Floors loose enough that some tunings seek at every phase and some do not."""


def test_the_seeking_floors_are_the_adaptation_test_at_every_phase_flown_alone() -> None:
    """floors_pass keeps a tuning exactly when its featured climb, flown one at a time with
    fly_climb (core.adaptation with fly_each) from every C_L0 at each phase and again with J
    offset by + and - its range, passes every criterion each time (four phases here)."""
    from soaring_sim.core.adaptation import adaptation
    from soaring_sim.core.fly_many import fly_each
    from soaring_sim.studies.calibration.seeking_search import floors_pass
    from soaring_sim.vehicles import fly_climb
    phases = (0.0, 90.0, 180.0, 270.0)
    base = dataclasses.replace(fig2_config('WAN', 'wdot', 10.0), dt_s=0.01)
    tunings = np.array([[2.0, 1.024, 0.32], [10.0, 0.05, 1.0], [22.6, 0.512, 1.28]])
    kept = floors_pass(tunings, base, objectives=['wdot'], floors=LOOSE, phases=phases,
                       engine='numpy')
    held = fly_climb(dataclasses.replace(base, a1=0.0, a2=0.0)).column('Wdot')
    J_range = float(held.max() - held.min())
    for (omega, a1, a2), keep in zip(tunings, kept, strict=True):
        tuned = dataclasses.replace(base, omega_radps=omega, a1=a1, a2=a2)
        configs = [dataclasses.replace(tuned, dither_phase_deg=p, bias=b)
                   for p in phases for b in (0.0, J_range, -J_range)]
        tests = adaptation(configs, fly=fly_each)
        fig2_state = [fly_climb(c).end_reason == 'climb_end' for c in configs]
        assert bool(keep) == all(t.seeks(LOOSE) for t in tests) and all(fig2_state)
    assert kept.tolist() == [False, True, True]  # both outcomes are exercised


def test_the_seeking_ranking_scores_each_state_as_fig2_errors_do() -> None:
    """rank over two grid states: the pick's errors are fig2 species_errors (plus n / 3 and the
    featured t_f) of the climbs flown one at a time, at the chosen state of each species."""
    from soaring_sim.studies.calibration.seeking_search import SCREEN_DT_S, rank
    from soaring_sim.studies.fig2.study import featured_errors, species_errors
    from soaring_sim.vehicles import fly_climb
    tuning = np.array([[10.0, 0.05, 1.0]])
    states = np.array([[14.0, 2.5, 20.0, 1.0], [10.0, 1.5, 20.0, 1.0]])
    (pick,) = rank(tuning, states, objectives=['wdot'], floors=LOOSE, engine='numpy')
    for species, state in pick.states.items():
        rows = []
        for objective in ('edot', 'wdot'):
            for phi in (0.0, 5.0, 10.0, 15.0, 20.0):
                config = fig2_config(species, objective, phi, dt_s=SCREEN_DT_S, omega_radps=10.0,
                                     a1=0.05, a2=1.0, **state)
                flown = fly_climb(config)
                E = flown.column('E')
                rows.append({'species': species, 'objective': objective, 'phi_deg': phi,
                             't_f_s': float(flown.t_s[-1]), 'delta_E_J': float(E[-1] - E[0]),
                             'n_max': float(flown.column('n').max()),
                             'end_reason': flown.end_reason})
        by_hand = species_errors(species, rows) + [max(r['n_max'] for r in rows) / 3.0]
        if species == 'WAN':
            by_hand += featured_errors(rows)
        assert any(np.allclose(pick.errors[i:i + len(by_hand)], by_hand, rtol=1e-9)
                   for i in range(len(pick.errors) - len(by_hand) + 1)), species
