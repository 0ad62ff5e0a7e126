"""Part of a sweep's grid: the first N combinations of each species-objective (``--limit``) or a
spread of them, a uniform random sample (``--sample``).

Combination c of a grid unravels in C order, the last axis fastest (soaring_sim.sweep.config):
the first N combinations share the first axes' values (on the Richardson grid the first 19,440
all have VW_ref = 3 m/s, the first 1,215 also z0 = 0.5 m: of the 1,000 climbs of ``--limit 500``
946 strike the surface and none is kept), so ``--limit`` is a prefix of the grid, not a look at
it. ``GridSample`` draws N of
the combinations uniformly without replacement with a stated seed (numpy's default_rng), sorted,
and flies the same combinations in every species-objective, so the objectives' datasets differ
by the objective alone, as in the full sweep. A random draw rather than an even stride: a
stride through a C-order grid aliases with the axes' lengths (on the Richardson grid a stride
that is a multiple of 3 flies one CL0, of 27 one psi0 as well), while a uniform draw gives
every climb the same chance, so a count over the sample times combinations / N estimates the
whole grid's without bias.

A sampled climb keeps its global id (group * combinations + c), so it is the same climb, with
the same sampled instants, as in the full sweep.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

DEFAULT_SEED = 0


def sample_indices(combinations: int, size: int, seed: int) -> np.ndarray:
    """``size`` distinct combination indices of ``combinations`` (all when fewer), sorted:
    uniform without replacement, ``numpy.random.default_rng(seed)``."""
    rng = np.random.default_rng(seed)
    return np.sort(rng.choice(combinations, min(size, combinations), replace=False))


@dataclass(frozen=True)
class GridSample:
    """``climbs`` combinations of each species-objective drawn uniformly without replacement
    with ``seed``, the same ones in every species-objective (module docstring)."""

    climbs: int
    seed: int = DEFAULT_SEED

    def __post_init__(self) -> None:
        if self.climbs < 1 or self.seed < 0:
            raise ValueError(f'a grid sample needs climbs >= 1 and seed >= 0, got {self}')

    def combos(self, combinations: int) -> np.ndarray:
        """The sample's combination indices (int64, sorted) of a grid of ``combinations``."""
        return sample_indices(combinations, self.climbs, self.seed).astype(np.int64)

    def as_dict(self) -> dict[str, int]:
        return {'climbs': self.climbs, 'seed': self.seed}

    @classmethod
    def from_dict(cls, data: Mapping[str, Any] | None) -> GridSample | None:
        return None if data is None else cls(int(data['climbs']), int(data['seed']))


def subset_size(combinations: int, limit: int | None = None,
                sample: GridSample | None = None) -> int:
    """Combinations flown per species-objective."""
    n = sample.climbs if sample is not None else limit
    return combinations if n is None else min(n, combinations)


def covers_grid(combinations: int, limit: int | None = None,
                sample: GridSample | None = None) -> bool:
    """Whether the run flies every combination: no ``limit`` nor ``sample``, or one at least
    the grid's size."""
    return subset_size(combinations, limit, sample) >= combinations


def whole_grid_line(combinations: int, limit: int | None = None,
                    sample: GridSample | None = None) -> str | None:
    """What the command says when ``--sample`` or ``--limit`` asks for the whole grid or more
    (None otherwise): that it flies the whole grid."""
    if (limit is None and sample is None) or not covers_grid(combinations, limit, sample):
        return None
    option, n = ('--sample', sample.climbs) if sample is not None else ('--limit', limit)
    return (f'{option} {n:,} is at least the grid\'s {combinations:,} combinations per '
            'species-objective: flying the whole grid')


def describe(combinations: int, limit: int | None = None,
             sample: GridSample | None = None) -> str | None:
    """What part of the grid a run flies, as printed (None: the whole grid, also when
    ``limit`` or ``sample`` asks for all of it or more)."""
    n = subset_size(combinations, limit, sample)
    if n >= combinations:
        return None
    if sample is not None:
        return (f'a sample of {n:,} of the {combinations:,} combinations per '
                f'species-objective (uniform without replacement, seed {sample.seed}, the '
                'same in every species-objective)')
    if limit is not None:
        return (f'the first {n:,} of the {combinations:,} combinations per species-objective '
                'in grid order (not a spread of the grid)')
    return None


def short(limit: int | None = None, sample: GridSample | None = None) -> str | None:
    """A few words for a sweep's name in a table (None: the whole grid)."""
    if sample is not None:
        return f'sample of {sample.climbs:,} per species-objective, seed {sample.seed}'
    if limit is not None:
        return f'first {limit:,} per species-objective'
    return None


def scale(combinations: int, limit: int | None = None,
          sample: GridSample | None = None) -> float | None:
    """combinations / sample size for a sample smaller than the grid (its counts times this
    estimate the whole grid's), else None."""
    n = subset_size(combinations, limit, sample)
    return combinations / n if sample is not None and n < combinations else None
