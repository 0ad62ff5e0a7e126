"""Datasets to compare: samples with (optionally) a resample index, from a sweep bag or from
field data, under one name (``J_edot``, ``J_Wdot``, ``field``...), and their regression lines
resampling by resampling (a dataset too small for one is refused in one line naming it)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from soaring_sim.core.sample_quantities import (
    DEFAULT_GROUND_SPEED,
    DEFAULT_WIND_ALONG,
    ground_speed,
    wind_along_flight,
)
from soaring_sim.core.species import species_name
from soaring_sim.sweep.bag import read_sweep
from soaring_sim.sweep.grid_sample import GridSample, short

from .field_data import FieldSamples
from .metrics import Line, fit_line

OBJECTIVE_LABEL = {'edot': 'J_edot', 'wdot': 'J_Wdot'}


@dataclass(frozen=True, kw_only=True)
class Dataset:
    """Samples in m/s: ``V_a``, ``V_g``, ``V_wf``, ``VW_ref`` (where known), ``species`` (str),
    and ``resample`` (all 0 for field data, which are not resampled)."""

    name: str
    columns: dict[str, np.ndarray]

    @property
    def resamples(self) -> list[int]:
        return sorted(set(self.columns['resample'].tolist()))

    def resample(self, r: int) -> dict[str, np.ndarray]:
        """The samples of resampling ``r``."""
        keep = self.columns['resample'] == r
        return {k: v[keep] for k, v in self.columns.items()}

    def mean(self, name: str) -> float:
        """The mean of column ``name``: each resampling's mean, averaged over the resamplings
        (the one mean of a dataset, whether it is compared or the reference; field data have
        one resampling, so theirs is the mean of every sample)."""
        return float(np.mean([np.mean(self.resample(r)[name]) for r in self.resamples]))

    def of_species(self, species: str) -> Dataset:
        keep = self.columns['species'] == species
        return Dataset(name=f'{self.name} {species}',
                       columns={k: v[keep] for k, v in self.columns.items()})

    def __len__(self) -> int:
        return len(self.columns['resample'])


def sweep_datasets(bag: Path, *, ground_speed_as: str = DEFAULT_GROUND_SPEED,
                   wind_along_as: str = DEFAULT_WIND_ALONG) -> list[Dataset]:
    """One dataset per objective of a sweep bag (its data points), with V_g and V_wf in m/s
    recomputed from the stored velocity, heading and reference wind by the definitions named
    (soaring_sim.core.sample_quantities: ``'horizontal'`` or ``'3d'`` ground speed, wind along the
    ``'track'`` or the ``'heading'``; the defaults are Richardson et al.'s, as stored);
    ValueError, naming the dataset and its climbs, for an objective of the sweep with no
    data point (no climb kept)."""
    record = read_sweep(bag)
    s = dict(record.samples)
    s['V_g'] = ground_speed(s, ground_speed_as)
    s['V_wf'] = wind_along_flight(s, wind_along_as)
    objectives = record.objectives('samples')
    species = np.array([species_name(s) for s in record.species('samples').tolist()],
                       dtype=object)
    out = []
    flown = sorted(set(record.meta.get('objectives', [])) | set(objectives.tolist()))
    for objective in flown:
        keep = objectives == objective
        if not keep.any():
            raise ValueError(_nothing_kept(bag, record.meta, objective))
        out.append(Dataset(name=OBJECTIVE_LABEL.get(objective, objective), columns={
            'V_a': s['V_a'][keep], 'V_g': s['V_g'][keep], 'V_wf': s['V_wf'][keep],
            'VW_ref': s['VW_ref_mps'][keep], 'species': species[keep],
            'resample': s['resample'][keep]}))
    return out


def _nothing_kept(bag: Path, meta: dict, objective: str) -> str:
    """The refusal of an objective without data points: its simulated and kept climbs."""
    rows = [row for key, row in meta.get('counts', {}).items()
            if key != 'total' and key.rsplit(' ', 1)[-1] == objective]
    simulated = sum(int(row.get('simulated', 0)) for row in rows)
    kept = sum(int(row.get('sampled', 0)) for row in rows)
    part = short(meta.get('limit'), GridSample.from_dict(meta.get('sample')))
    hint = f'; the sweep flew the {part}: fly more of the grid (--sample N)' if part else ''
    return (f'{OBJECTIVE_LABEL.get(objective, objective)}: no sampled instants (0 data points, '
            f'{kept:,} of its {simulated:,} simulated climbs kept){hint}')


Columns = dict[str, np.ndarray]


def resampled_lines(dataset: Dataset, x_name: str, x: Callable[[Columns], np.ndarray],
                    y: Callable[[Columns], np.ndarray]) -> list[Line]:
    """The least-squares line of ``y`` on ``x`` (functions of a resampling's columns; ``x_name``
    names x) of each resampling of ``dataset``; ValueError in one line naming the dataset and
    the count when one has fewer than 2 distinct x values, e.g. "J_edot: 4 data points with 1
    distinct V_wf; a regression line needs at least 2"."""
    resamples = dataset.resamples
    if not resamples:
        raise ValueError(f'{dataset.name}: 0 data points; a regression line needs at least 2 '
                         f'distinct {x_name}')
    lines = []
    for r in resamples:
        columns = dataset.resample(r)
        xs, ys = np.asarray(x(columns), dtype=np.float64), np.asarray(y(columns), np.float64)
        distinct = len(np.unique(xs))
        if distinct < 2:
            n = len(xs)
            where = (f' in resampling {r} (the dataset: {len(dataset):,} over '
                     f'{len(resamples)} resamplings)' if len(resamples) > 1 else '')
            raise ValueError(f'{dataset.name}: {n:,} data point{"s" if n != 1 else ""} with '
                             f'{distinct} distinct {x_name}{where}; a regression line needs at '
                             'least 2')
        lines.append(fit_line(xs, ys))
    return lines


def field_dataset(samples: FieldSamples, name: str = 'field') -> Dataset:
    """Field samples as a dataset of one resampling."""
    n = len(samples)
    columns = dict(samples.columns)
    columns['species'] = np.array([species_name(s) if s else '' for s in
                                   columns.get('species', [''] * n)], dtype=object)
    columns['resample'] = np.zeros(n, dtype=np.int64)
    return Dataset(name=name, columns=columns)
