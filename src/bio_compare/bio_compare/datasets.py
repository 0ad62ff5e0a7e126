"""Datasets to compare: samples with (optionally) a resample index, from a sweep bag or from
field data, under one name (``J_edot``, ``J_Wdot``, ``field``...)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from soaring_sim.core.sample_quantities import (
    DEFAULT_GROUND_SPEED,
    DEFAULT_WIND_ALONG,
    ground_speed,
    wind_along_flight,
)
from soaring_sim.sweep.bag import read_sweep

from .field_data import FieldSamples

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
    ``'track'`` or the ``'heading'``; the defaults are Richardson et al.'s, as stored)."""
    record = read_sweep(bag)
    s = dict(record.samples)
    s['V_g'] = ground_speed(s, ground_speed_as)
    s['V_wf'] = wind_along_flight(s, wind_along_as)
    if not len(s.get('resample', [])):
        raise ValueError(f'{bag} holds no sampled instants (no climb was kept)')
    objectives = record.objectives('samples')
    species = record.species('samples')
    out = []
    for objective in sorted(set(objectives.tolist())):
        keep = objectives == objective
        out.append(Dataset(name=OBJECTIVE_LABEL.get(objective, objective), columns={
            'V_a': s['V_a'][keep], 'V_g': s['V_g'][keep], 'V_wf': s['V_wf'][keep],
            'VW_ref': s['VW_ref_mps'][keep], 'species': species[keep].astype(object),
            'resample': s['resample'][keep]}))
    return out


def field_dataset(samples: FieldSamples, name: str = 'field') -> Dataset:
    """Field samples as a dataset of one resampling."""
    n = len(samples)
    columns = dict(samples.columns)
    columns.setdefault('species', np.full(n, '', dtype=object))
    columns['resample'] = np.zeros(n, dtype=np.int64)
    return Dataset(name=name, columns=columns)
