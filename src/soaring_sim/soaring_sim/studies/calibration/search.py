"""The search behind the Fig. 2 set-up: initial conditions from the Table 2 grid, one universal
ESC tuning from a log grid of gains, and the roll angles, all flown on the batch engine.

Every candidate is a (tuning, initial state) pair from the grids. Stages, each on the survivors
of the one before; the first two screen at ``SCREEN_DT_S`` with ``SCREEN_SLACK`` times the
tolerances, the third flies at the configured step (the default), so the ranking is that of the
climbs ``fig2`` flies:

1. the featured climb, WAN with J_edot at phi = 10 deg, for every pair: it must end at the top
   of the climb with n < 3, its C_L never held at a limit (the ESC's C_L stays within the
   paper's 0-1.5 by itself), and t_f near the paper's 3.26 s;
2. each species with J_edot at phi = 0 (the pure windward climb, the top of its gain range):
   the gain near the species' published upper end;
3. every roll angle of ``PHI_CANDIDATES_DEG`` with both objectives for the pairs left.

Each roll-angle set of ``ROLL_SETS`` is then scored with the Fig. 2 errors
(``fig2.species_errors``): per tuning, each species takes its best grid state (and, ranked
apart, one state serving all three), and the tuning's misfit is that of the three.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
from collections.abc import Callable, Iterable, Mapping, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from typing import Any

import numpy as np

from soaring_sim.core.batch import fly_batch
from soaring_sim.core.climb import END_REASONS
from soaring_sim.core.config import ClimbConfig
from soaring_sim.studies.fig2.study import (
    N_LIMIT,
    PAPER_DELTA_E_J,
    PAPER_WAN_TF_S,
    RANGE_TOLERANCE,
    SPECIES,
    TF_TOLERANCE,
    featured_errors,
    species_errors,
)

SCREEN_DT_S = 0.01
"""Stages 1 and 2 fly at 10 ms (4x the default step), stage 3 at the configured step."""
SCREEN_SLACK = 1.5
"""Stages 1 and 2 keep what lies within 1.5 times a target's tolerance: a coarse step moves
t_f and delta_E by a few percent, most where C_L rides its limits."""
GAIN_GRID: dict[str, tuple[float, ...]] = {
    'omega_radps': (2.5, 5.0, 7.5, 10.0, 15.0, 20.0, 30.0, 40.0, 60.0, 80.0),
    'a1': (0.05, 0.1, 0.2, 0.3, 0.4, 0.6, 0.8, 1.2, 1.6, 3.2),
    'a2': (0.01, 0.03, 0.1, 0.2, 0.3, 0.6, 1.0),
}
"""A wide log-spaced box of the three gains (the paper gives none)."""
MIN_DITHER_PERIODS = 5
"""Tunings whose dither completes fewer periods than this in the featured climb (3.26 s) are
left out: the ESC's "trial and error" search (the paper's Remark 3) and its averaging need a
dither fast against the climb; with a period near the climb's length C_L just swings once."""
STATE_FIELDS = ('VW_ref_mps', 'z0_m', 'V0_mps', 'CL0')
PHI_CANDIDATES_DEG = tuple(float(p) for p in range(0, 50, 5))
ROLL_SETS: dict[str, tuple[float, ...]] = {
    f'0-{top}/{step}': tuple(float(p) for p in range(0, top + 1, step))
    for step, tops in ((5, (20, 25, 30, 35, 40, 45)), (10, (20, 30, 40))) for top in tops
}
"""Roll-angle sets a Fig. 2 may show: from the pure windward climb (0) through the featured
10 deg, in steps of 5 or 10 deg, up to at most the grid's 45 deg."""
CLIMB_END = END_REASONS.index('climb_end') + 1
CHUNK_CLIMBS = 6000


@dataclass(frozen=True, kw_only=True)
class Grids:
    """The candidates: gain sets (rows omega, a1, a2) and initial states (rows in STATE_FIELDS)."""

    gains: np.ndarray
    states: np.ndarray

    @classmethod
    def product(cls, gains: Mapping[str, Sequence[float]],
                states: Mapping[str, Sequence[float]], *, omega_min_radps: float = 0.0) -> Grids:
        """Every combination of the gain values (omega at least ``omega_min_radps``) and of
        the state values."""
        omegas = [w for w in gains['omega_radps'] if w >= omega_min_radps]
        axes = [omegas, *(gains[k] for k in list(GAIN_GRID)[1:])]
        return cls(gains=np.array(list(itertools.product(*axes))).reshape(-1, 3),
                   states=np.array(list(itertools.product(*(states[k] for k in STATE_FIELDS)))))


def min_omega_radps(periods: float) -> float:
    """The lowest dither frequency completing ``periods`` periods in the paper's 3.26 s."""
    return 2.0 * math.pi * periods / PAPER_WAN_TF_S


@dataclass(frozen=True, kw_only=True)
class Flown:
    """What the batch engine gives for each (gain index, state index) pair flown."""

    delta_E_J: np.ndarray
    t_f_s: np.ndarray
    n_max: np.ndarray
    end_code: np.ndarray
    CL_inside: np.ndarray
    """C_L stayed strictly inside its limits: the limits never acted on the ESC's C_L."""

    def valid(self) -> np.ndarray:
        """Complete climbs (top of the climb reached) with n below the limit and C_L never
        held at a limit."""
        return (self.end_code == CLIMB_END) & (self.n_max < N_LIMIT) & self.CL_inside


def _fly_chunk(args: tuple[ClimbConfig, np.ndarray, np.ndarray, np.ndarray]
               ) -> tuple[np.ndarray, ...]:
    base, gains, states, phi_deg = args
    configs = [
        dataclasses.replace(base, omega_radps=float(g[0]), a1=float(g[1]), a2=float(g[2]),
                            VW_ref_mps=float(s[0]), z0_m=float(s[1]), V0_mps=float(s[2]),
                            CL0=float(s[3]), phi_deg=float(p))
        for g, s, p in zip(gains, states, phi_deg, strict=True)]
    result = fly_batch(configs)
    inside = (result.CL_min > base.CL_min) & (result.CL_max < base.CL_max)
    return result.delta_E_J, result.t_f_s, result.n_max, result.end_code, inside


def fly_pairs(base: ClimbConfig, grids: Grids, gain_index: np.ndarray, state_index: np.ndarray,
              phi_deg: np.ndarray | float, *, pool: ProcessPoolExecutor | None,
              progress: Callable[[int], None] = lambda n: None) -> Flown:
    """Fly each (gain, state, roll angle) of the index arrays with ``base``'s other settings."""
    count = len(gain_index)
    phi = np.broadcast_to(np.asarray(phi_deg, dtype=np.float64), (count,))
    jobs = [(base, grids.gains[gain_index[i:i + CHUNK_CLIMBS]],
             grids.states[state_index[i:i + CHUNK_CLIMBS]], phi[i:i + CHUNK_CLIMBS])
            for i in range(0, count, CHUNK_CLIMBS)]
    results: Iterable[tuple[np.ndarray, ...]] = (
        map(_fly_chunk, jobs) if pool is None else pool.map(_fly_chunk, jobs))
    parts = []
    for part in results:
        parts.append(part)
        progress(len(part[0]))
    if not parts:
        empty = np.zeros(0)
        return Flown(delta_E_J=empty, t_f_s=empty, n_max=empty, end_code=empty.astype(np.int8),
                     CL_inside=empty.astype(bool))
    columns = [np.concatenate(c) for c in zip(*parts, strict=True)]
    return Flown(delta_E_J=columns[0], t_f_s=columns[1], n_max=columns[2], end_code=columns[3],
                 CL_inside=columns[4])


@dataclass(frozen=True, kw_only=True)
class Pick:
    """One tuning with a grid state per species, and its Fig. 2 misfit over a roll set."""

    roll_set: str
    gains: dict[str, float]
    states: dict[str, dict[str, float]]
    errors: list[float]

    @property
    def worst(self) -> float:
        return max(self.errors)

    @property
    def misfit(self) -> float:
        return max(self.errors) + 0.1 * float(np.mean(self.errors))


@dataclass(frozen=True, kw_only=True)
class SearchResult:
    """The best picks per roll set, ranked, with a state per species (``best_per_set``) and
    with one state for all (``best_shared_per_set``), and the climbs flown per stage."""

    best_per_set: dict[str, list[Pick]]
    best_shared_per_set: dict[str, list[Pick]]
    flown_per_stage: dict[str, int]

    def ranked(self, shared_state: bool) -> dict[str, list[Pick]]:
        return self.best_shared_per_set if shared_state else self.best_per_set


@dataclass(frozen=True)
class _Part:
    """Climbs of one stage sharing a config: the gain and state indices, and the roll angle
    (one for all, or one per climb)."""

    config: ClimbConfig
    gains: np.ndarray
    states: np.ndarray
    phi_deg: np.ndarray | float


def search(base: ClimbConfig, grids: Grids, *, species: Sequence[str] = SPECIES,
           workers: int = 1, keep_per_set: int = 5,
           progress: Callable[[str, int, int], None] = lambda stage, n, total: None,
           ) -> SearchResult:
    """The staged search (module docstring). ``base`` gives every setting the grids do not.
    ``progress(stage, done, total)`` counts each stage's climbs, ``total`` the whole stage's
    from its first call (a stage's parts, one per species or species-objective, are planned
    before any flies)."""
    screen = dataclasses.replace(base, dt_s=SCREEN_DT_S, t_max_s=min(base.t_max_s, 10.0))
    n_gains, n_states = len(grids.gains), len(grids.states)
    flown: dict[str, int] = {}
    pool = ProcessPoolExecutor(workers) if workers > 1 else None
    try:
        def run(stage: str, parts: Sequence[_Part]) -> list[Flown]:
            """Fly every part of ``stage``, counted against the stage's total."""
            total = sum(len(part.gains) for part in parts)
            done = [0]

            def tick(n: int) -> None:
                done[0] += n
                progress(stage, done[0], total)
            flown[stage] = total
            return [fly_pairs(part.config, grids, part.gains, part.states, part.phi_deg,
                              pool=pool, progress=tick) for part in parts]

        g_all, s_all = (a.ravel() for a in np.meshgrid(np.arange(n_gains), np.arange(n_states),
                                                       indexing='ij'))
        (featured,) = run('1 featured climb', [_Part(dataclasses.replace(
            screen, species='WAN', objective='edot'), g_all, s_all, 10.0)])
        ok = featured.valid() & (np.abs(featured.t_f_s / PAPER_WAN_TF_S - 1.0)
                                 <= SCREEN_SLACK * TF_TOLERANCE)
        windward = []
        for name in species:
            g, s = (g_all[ok], s_all[ok]) if name == 'WAN' else (g_all, s_all)
            if name != 'WAN':
                g_keep = np.unique(g_all[ok])
                inside = np.isin(g, g_keep)
                g, s = g[inside], s[inside]
            windward.append(_Part(dataclasses.replace(screen, species=name, objective='edot'),
                                  g, s, 0.0))
        candidates: dict[str, np.ndarray] = {}
        for name, part, top in zip(species, windward, run('2 pure windward climb', windward),
                                   strict=True):
            hi = PAPER_DELTA_E_J[name][1]
            near = top.valid() & (np.abs(top.delta_E_J / hi - 1.0)
                                  <= SCREEN_SLACK * RANGE_TOLERANCE)
            candidates[name] = np.stack([part.gains[near], part.states[near]], axis=1)
        reps = len(PHI_CANDIDATES_DEG)
        keys = [(name, objective) for name in species if len(candidates[name])
                for objective in ('edot', 'wdot')]
        every_roll = [_Part(dataclasses.replace(base, species=name, objective=objective,
                                                t_max_s=screen.t_max_s),
                            np.repeat(candidates[name][:, 0], reps),
                            np.repeat(candidates[name][:, 1], reps),
                            np.tile(PHI_CANDIDATES_DEG, len(candidates[name])))
                      for name, objective in keys]
        table: dict[tuple[str, str], dict[tuple[int, int], Flown]] = {}
        for (name, objective), out in zip(keys, run('3 every roll angle', every_roll),
                                          strict=True):
            pairs = candidates[name]
            shaped = {f: getattr(out, f).reshape(len(pairs), reps)
                      for f in ('delta_E_J', 't_f_s', 'n_max', 'end_code', 'CL_inside')}
            table[(name, objective)] = {
                (int(gi), int(si)): Flown(**{f: v[j] for f, v in shaped.items()})
                for j, (gi, si) in enumerate(pairs)}
    finally:
        if pool is not None:
            pool.shutdown()
    best = {shared: {name: _rank(roll, grids, table, species, shared)[:keep_per_set]
                     for name, roll in ROLL_SETS.items()} for shared in (False, True)}
    return SearchResult(best_per_set=best[False], best_shared_per_set=best[True],
                        flown_per_stage=flown)


def rows_of(species: str, flown: Mapping[str, Flown], roll: Sequence[float]
            ) -> list[dict[str, Any]]:
    """Fig. 2 table rows (the columns the targets need) of one species' climbs over ``roll``."""
    rows = []
    for objective, climbs in flown.items():
        for phi in roll:
            j = PHI_CANDIDATES_DEG.index(phi)
            rows.append({'species': species, 'objective': objective, 'phi_deg': phi,
                         't_f_s': float(climbs.t_f_s[j]), 'delta_E_J': float(climbs.delta_E_J[j]),
                         'n_max': float(climbs.n_max[j]),
                         'CL_inside': bool(climbs.CL_inside[j]),
                         'end_reason': END_REASONS[int(climbs.end_code[j]) - 1]})
    return rows


def _rank(roll: Sequence[float], grids: Grids,
          table: Mapping[tuple[str, str], Mapping[tuple[int, int], Flown]],
          species: Sequence[str], shared_state: bool) -> list[Pick]:
    """Best pick per tuning over one roll set, best first."""
    errors: dict[str, dict[int, dict[int, list[float]]]] = {}
    for name in species:
        edot, wdot = table.get((name, 'edot'), {}), table.get((name, 'wdot'), {})
        per: dict[int, dict[int, list[float]]] = {}
        for (g, s), climbs in edot.items():
            if (g, s) not in wdot:
                continue
            rows = rows_of(name, {'edot': climbs, 'wdot': wdot[(g, s)]}, roll)
            if any(r['end_reason'] != 'climb_end' or not r['CL_inside'] for r in rows):
                continue
            errs = species_errors(name, rows) + [max(r['n_max'] for r in rows) / N_LIMIT]
            if name == 'WAN':
                errs += featured_errors(rows)
            per.setdefault(g, {})[s] = errs
        errors[name] = per
    picks = []
    for g in set.intersection(*(set(errors[n]) for n in species)) if species else set():
        if shared_state:
            common = set.intersection(*(set(errors[n][g]) for n in species))
            if not common:
                continue
            s_best = min(common, key=lambda s: max(max(errors[n][g][s]) for n in species))
            chosen = {n: s_best for n in species}
        else:
            chosen = {n: min(errors[n][g], key=lambda s, n=n: max(errors[n][g][s]))
                      for n in species}
        errs = [e for n in species for e in errors[n][g][chosen[n]]]
        picks.append(Pick(
            roll_set=next(k for k, v in ROLL_SETS.items() if tuple(v) == tuple(roll)),
            gains=dict(zip(GAIN_GRID, map(float, grids.gains[g]), strict=True)),
            states={n: dict(zip(STATE_FIELDS, map(float, grids.states[chosen[n]]), strict=True))
                    for n in species},
            errors=errs))
    return sorted(picks, key=lambda p: p.misfit)


def widest_met(result: SearchResult, shared_state: bool = False) -> Pick | None:
    """The pick of the widest roll set (largest bank, then most angles) that meets every
    target (every error at most 1), or None."""
    met = [picks[0] for picks in result.ranked(shared_state).values()
           if picks and picks[0].worst <= 1.0]
    if not met:
        return None
    return max(met, key=lambda p: (max(ROLL_SETS[p.roll_set]), len(ROLL_SETS[p.roll_set]),
                                   -p.misfit))


def describe(pick: Pick) -> str:
    """One line: roll set, gains, states, worst error and misfit."""
    gains = ', '.join(f'{k} {v:g}' for k, v in pick.gains.items())
    states = '; '.join(f'{n}: ' + ', '.join(f'{k} {v:g}' for k, v in s.items())
                       for n, s in pick.states.items())
    return (f'roll {pick.roll_set} deg | {gains} | {states} | worst error {pick.worst:.3f}, '
            f'misfit {pick.misfit:.3f}')

