"""The search behind the seeking reading: the tuning closest to Fig. 2 among those whose
feedback seeks, with a Table 2 grid state per species.

1. floors: every tuning of the grid flies the featured climb (WAN, phi = 10 deg, from its
   Fig. 2 state) as the seeking study flies it (every C_L0 of the adaptation test, every
   dither phase, the ESC and its dither alone, J offset by its range) with each objective of
   ``floor_objectives``; a tuning is kept when it seeks with each
   (``studies.seeking.study.phase_robust_seekers``);
2. states: each kept tuning flies every species from every Table 2 grid state (VW_ref, z0, V0,
   C_L0) at the Fig. 2 roll angles with both objectives, at ``SCREEN_DT_S``; a WAN state is a
   candidate only where the tuning still seeks from its wind, height and speed;
3. ranking: under each tuning each species takes its best state (the Fig. 2 errors of
   ``fig2.species_errors``, the featured t_f, n < 3, every climb complete); the tuning's misfit
   is the largest error plus a tenth of the mean, as in ``search``.

No screen on the Fig. 2 targets comes before the ranking (``search`` screens on t_f and the top
gain first): the floors leave few tunings, and the ranking must score them even when none comes
near a target. The command confirms the best picks at the default step.
"""

from __future__ import annotations

import dataclasses
import itertools
from collections.abc import Callable, Mapping, Sequence

import numpy as np

from soaring_sim.core.adaptation import ADAPTATION_CL0
from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.fly_many import fly_many
from soaring_sim.core.paper_reading import FIG2_PHI_DEG, fig2_config
from soaring_sim.core.seeking_criteria import DEFAULT_FLOORS, Floors
from soaring_sim.studies.calibration.search import STATE_FIELDS, Pick
from soaring_sim.studies.fig2.study import N_LIMIT, SPECIES, featured_errors, species_errors
from soaring_sim.studies.seeking.study import ENGINE, PHASES_DEG, phase_robust_seekers

SCREEN_DT_S = 0.01
ROLL_SET = '0-20/5'
CHUNK = 20_000


def floors_pass(tunings: np.ndarray, base: ClimbConfig, *, objectives: Sequence[str],
                floors: Floors = DEFAULT_FLOORS, phases: Sequence[float] = PHASES_DEG,
                engine: str = ENGINE) -> np.ndarray:
    """Which tunings (rows omega, a1, a2) seek on ``base``'s climb (a WAN climb at 10 deg)
    with every objective of ``objectives``, as the seeking study judges it: every criterion at
    every phase, and with J offset by its range."""
    state = {name: getattr(base, name) for name in STATE_FIELDS if name != 'CL0'}
    return phase_robust_seekers(tunings, objectives=objectives, floors=floors, phases=phases,
                                overrides=state | {'dt_s': base.dt_s}, engine=engine)


def _fly(configs: list[ClimbConfig], engine: str) -> dict[str, np.ndarray]:
    parts = [fly_many(configs[i:i + CHUNK], engine=engine) for i in range(0, len(configs), CHUNK)]
    return {'delta_E_J': np.concatenate([p.delta_E_J for p in parts]),
            't_f_s': np.concatenate([p.t_f_s for p in parts]),
            'n_max': np.concatenate([p.n_max for p in parts]),
            'complete': np.concatenate([np.array(p.end_reasons) == 'climb_end' for p in parts])}


def wan_state_floors(tuning: Sequence[float], states: np.ndarray, *, objectives: Sequence[str],
                     floors: Floors, engine: str) -> np.ndarray:
    """Per grid state (rows STATE_FIELDS), whether ``tuning`` still seeks on the featured
    climb from its wind, height and speed (at the screening step)."""
    triples = sorted({tuple(s[:3]) for s in states})
    passing = set()
    for t in triples:
        base = dataclasses.replace(fig2_config('WAN', 'edot', 10.0), dt_s=SCREEN_DT_S,
                                   VW_ref_mps=float(t[0]), z0_m=float(t[1]), V0_mps=float(t[2]))
        if floors_pass(np.asarray([tuning], dtype=float), base, objectives=objectives,
                       floors=floors, engine=engine)[0]:
            passing.add(t)
    return np.array([tuple(s[:3]) in passing for s in states])


def rank(tunings: np.ndarray, states: np.ndarray, *, objectives: Sequence[str],
         floors: Floors = DEFAULT_FLOORS, species: Sequence[str] = SPECIES,
         phi_deg: Sequence[float] = FIG2_PHI_DEG, engine: str = 'compiled',
         progress: Callable[[int, int], None] = lambda done, total: None) -> list[Pick]:
    """Stages 2 and 3 for every tuning of ``tunings``: the picks, best misfit first."""
    picks = []
    for t, tuning in enumerate(tunings):
        chosen: dict[str, dict[str, float]] = {}
        errors: list[float] = []
        for name in species:
            rows = _species_rows(name, tuning, states, phi_deg, engine)
            allowed = (wan_state_floors(tuning, states, objectives=objectives, floors=floors,
                                        engine=engine) if name == 'WAN'
                       else np.ones(len(states), dtype=bool))
            scored = [(max(e), e, s) for s, e in enumerate(_state_errors(name, rows))
                      if allowed[s]]
            if not scored:
                break
            _, best, s = min(scored, key=lambda item: item[0])
            chosen[name] = dict(zip(STATE_FIELDS, map(float, states[s]), strict=True))
            errors += best
        else:
            picks.append(Pick(roll_set=ROLL_SET, gains=dict(zip(
                ('omega_radps', 'a1', 'a2'), map(float, tuning), strict=True)),
                states=chosen, errors=errors))
        progress(t + 1, len(tunings))
    return sorted(picks, key=lambda p: p.misfit)


def _species_rows(name: str, tuning: Sequence[float], states: np.ndarray,
                  phi_deg: Sequence[float], engine: str) -> list[list[dict[str, object]]]:
    """Per grid state, the Fig. 2 rows of one species under one tuning (screening step)."""
    rows: list[list[dict[str, object]]] = [[] for _ in states]
    for objective in ('edot', 'wdot'):
        base = dataclasses.replace(fig2_config(name, objective, 10.0), dt_s=SCREEN_DT_S,
                                   omega_radps=float(tuning[0]), a1=float(tuning[1]),
                                   a2=float(tuning[2]))
        configs = [dataclasses.replace(base, phi_deg=float(p), **dict(zip(
            STATE_FIELDS, map(float, s), strict=True))) for s in states for p in phi_deg]
        flown = _fly(configs, engine)
        for i, (s, p) in enumerate(itertools.product(range(len(states)), phi_deg)):
            rows[s].append({'species': name, 'objective': objective, 'phi_deg': float(p),
                            't_f_s': float(flown['t_f_s'][i]),
                            'delta_E_J': float(flown['delta_E_J'][i]),
                            'n_max': float(flown['n_max'][i]),
                            'end_reason': 'climb_end' if flown['complete'][i] else 'other'})
    return rows


def _state_errors(name: str, rows: list[list[dict[str, object]]]) -> list[list[float]]:
    """The Fig. 2 errors of each state's rows (a complete climb everywhere, or 5 for each
    that is not)."""
    out = []
    for state_rows in rows:
        errors = species_errors(name, state_rows) + [
            max(float(r['n_max']) for r in state_rows) / N_LIMIT]
        if name == 'WAN':
            errors += featured_errors(state_rows)
        if any(r['end_reason'] != 'climb_end' for r in state_rows):
            errors.append(5.0)
        out.append(errors)
    return out


def states_grid(states: Mapping[str, Sequence[float]]) -> np.ndarray:
    """Every combination of the state values (rows STATE_FIELDS)."""
    return np.array(list(itertools.product(*(states[k] for k in STATE_FIELDS))), dtype=float)


__all__ = ['ADAPTATION_CL0', 'ROLL_SET', 'floors_pass', 'rank', 'states_grid',
           'wan_state_floors']
