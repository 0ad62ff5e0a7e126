"""How the one ESC tuning was chosen: a misfit against the paper's Fig. 2 figures, a seeded
search that minimises it, and sensitivity sweeps of the energy gain against each gain.

The misfit is the largest of the Fig. 2 targets' errors, each divided by its tolerance (so a value
below 1 meets every target), plus a tenth of their mean to break ties.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.optimize import minimize

from .config import ClimbConfig
from .fig2 import (
    N_LIMIT,
    OBJECTIVE_TOLERANCE,
    PAPER_DELTA_E_J,
    PAPER_WAN_TF_S,
    PHI_DEG,
    RANGE_TOLERANCE,
    SPECIES,
    TF_TOLERANCE,
    by_bank,
    featured_wan_row,
    fly_in_process,
    objective_pairs,
    plan,
    range_offsets,
)

SEARCH_BOUNDS: dict[str, tuple[float, float]] = {
    'omega_radps': (10.0, 60.0), 'a1': (0.3, 3.0), 'a2': (0.03, 1.0),
    'V0_mps': (14.0, 18.0), 'gamma0_deg': (8.0, 16.0), 'z0_m': (0.5, 2.0),
    'CL0': (0.4, 0.8), 'VW_ref_mps': (8.0, 12.0),
}
"""What the search may change (all shared by every species, roll angle and objective): a box
around the hand-tuned start, where one-at-a-time scans showed every climb gaining energy."""
LOG_SCALED = frozenset({'omega_radps', 'a1', 'a2'})
SCREEN_DT_S = 0.01
"""The search screens at a 10 ms step (4x the default); the chosen tuning is then checked at
dt_s."""


def fig2_rows(base: ClimbConfig, *, phi_deg: Sequence[float] = PHI_DEG) -> list[dict[str, Any]]:
    """The Fig. 2 table rows of ``base`` (in-process)."""
    return [fly_in_process(config).row() for config in plan(base, phi_deg=phi_deg)]


def fig2_errors(rows: Sequence[dict[str, Any]]) -> list[float]:
    """Each Fig. 2 target's error divided by its tolerance (<= 1 means met)."""
    errors: list[float] = []
    for species in PAPER_DELTA_E_J:
        mine = [r for r in rows if r['species'] == species]
        if not mine:
            continue
        _, _, off_lo, off_hi = range_offsets(species, mine)
        errors += [abs(off_lo) / RANGE_TOLERANCE, abs(off_hi) / RANGE_TOLERANCE]
        for edot_gain, wdot_gain in objective_pairs(mine).values():
            errors.append(abs(wdot_gain / edot_gain - 1) / OBJECTIVE_TOLERANCE
                          if edot_gain > 0 else 10.0)
        for objective in ('edot', 'wdot'):
            ordered = [r['delta_E_J'] for r in by_bank(mine, objective)]
            rises = sum(max(0.0, b - a) for a, b in zip(ordered, ordered[1:]))
            errors.append(rises / max(1.0, abs(ordered[0])) * 10.0 if ordered else 0.0)
    wan = featured_wan_row(rows)
    if wan is not None:
        errors.append(abs(wan['t_f_s'] / PAPER_WAN_TF_S - 1) / TF_TOLERANCE)
    errors.append(max(r['n_max'] for r in rows) / N_LIMIT)
    if any(r['end_reason'] != 'climb_end' for r in rows):
        errors.append(5.0)
    return errors


def fig2_misfit(rows: Sequence[dict[str, Any]]) -> float:
    """max(errors) + mean(errors)/10: below 1.1 only when every target is met."""
    errors = np.asarray(fig2_errors(rows))
    return float(errors.max() + 0.1 * errors.mean())


@dataclass(frozen=True, kw_only=True)
class Candidate:
    """A tuning tried by the search and its misfit."""

    settings: dict[str, float]
    misfit: float


def _score(args: tuple[ClimbConfig, dict[str, float]]) -> Candidate:
    base, settings = args
    config = dataclasses.replace(base, dt_s=SCREEN_DT_S, t_max_s=10.0, **settings)
    try:
        misfit = fig2_misfit(fig2_rows(config))
    except ValueError:
        misfit = math.inf
    return Candidate(settings=settings, misfit=misfit)


def sample_settings(rng: np.random.Generator, count: int) -> list[dict[str, float]]:
    """``count`` tunings drawn uniformly (log-uniformly for the gains) within SEARCH_BOUNDS."""
    draws = []
    for _ in range(count):
        settings = {}
        for name, (lo, hi) in SEARCH_BOUNDS.items():
            if name in LOG_SCALED:
                settings[name] = float(np.exp(rng.uniform(math.log(lo), math.log(hi))))
            else:
                settings[name] = float(rng.uniform(lo, hi))
        draws.append(settings)
    return draws


def random_search(base: ClimbConfig, *, count: int, seed: int, workers: int,
                  progress: Callable[[Iterable[Candidate]], Iterable[Candidate]] = iter,
                  ) -> list[Candidate]:
    """Score ``count`` seeded random tunings (and ``base`` itself); best first."""
    rng = np.random.default_rng(seed)
    current = {name: float(getattr(base, name)) for name in SEARCH_BOUNDS}
    jobs = [(base, s) for s in [current, *sample_settings(rng, count)]]
    with ProcessPoolExecutor(max_workers=workers) as pool:
        results = list(progress(pool.map(_score, jobs)))
    return sorted(results, key=lambda c: c.misfit)


def sensitivity(base: ClimbConfig, name: str, values: Sequence[float], *,
                species: Sequence[str] = SPECIES, phi_deg: float = 10.0,
                ) -> dict[tuple[str, str], list[float]]:
    """delta_E of each (species, objective) at ``phi_deg`` as setting ``name`` takes ``values``."""
    gains: dict[tuple[str, str], list[float]] = {}
    for value in values:
        config = dataclasses.replace(base, **{name: float(value)})
        for run_config in plan(config, species=species, phi_deg=[phi_deg]):
            row = fly_in_process(run_config).row()
            gains.setdefault((row['species'], row['objective']), []).append(row['delta_E_J'])
    return gains


def refine(base: ClimbConfig, start: dict[str, float], *, max_evaluations: int,
           progress: Callable[[int, float], None] = lambda n, m: None) -> Candidate:
    """Nelder-Mead from ``start`` on the misfit (gains in log space, every setting kept
    within SEARCH_BOUNDS); returns the best tuning seen."""
    names = list(start)

    def to_unit(settings: dict[str, float]) -> np.ndarray:
        return np.array([_unit(name, settings[name]) for name in names])

    def from_unit(u: np.ndarray) -> dict[str, float]:
        return {name: _from_unit(name, float(v)) for name, v in zip(names, u)}

    best = Candidate(settings=dict(start), misfit=math.inf)
    evaluations = 0

    def objective(u: np.ndarray) -> float:
        nonlocal best, evaluations
        candidate = _score((base, from_unit(np.clip(u, 0.0, 1.0))))
        evaluations += 1
        if candidate.misfit < best.misfit:
            best = candidate
        progress(evaluations, best.misfit)
        return candidate.misfit

    minimize(objective, to_unit(start), method='Nelder-Mead',
             options={'maxfev': max_evaluations, 'initial_simplex': _simplex(to_unit(start)),
                      'xatol': 1e-3, 'fatol': 1e-3})
    return best


def _simplex(center: np.ndarray, step: float = 0.08) -> np.ndarray:
    """A start simplex of ``step`` (in unit coordinates) around ``center``, kept in [0, 1]."""
    vertices = [center]
    for i in range(len(center)):
        vertex = center.copy()
        vertex[i] += step if vertex[i] + step <= 1.0 else -step
        vertices.append(vertex)
    return np.array(vertices)


def _unit(name: str, value: float) -> float:
    lo, hi = SEARCH_BOUNDS[name]
    if name in LOG_SCALED:
        return (math.log(value) - math.log(lo)) / (math.log(hi) - math.log(lo))
    return (value - lo) / (hi - lo)


def _from_unit(name: str, u: float) -> float:
    lo, hi = SEARCH_BOUNDS[name]
    if name in LOG_SCALED:
        return math.exp(math.log(lo) + u * (math.log(hi) - math.log(lo)))
    return lo + u * (hi - lo)
