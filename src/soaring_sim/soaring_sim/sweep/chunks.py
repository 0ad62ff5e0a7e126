"""Chunks of a sweep: the plan, flying one with the batch engine, and its file.

A chunk is one species-objective and a contiguous range of its combination indices, or, in a
sweep of a grid sample (soaring_sim.sweep.grid_sample), a contiguous range of the sample's sorted
combination indices; its climbs keep their global ids (see soaring_sim.sweep.config), so a
climb's result and its sampled instants do not depend on the chunking, the sample, the worker
or the order. A finished chunk is the file ``DIR/chunks/<name>.npz``, written to a temporary
name and then renamed (``os.replace``), so a file that exists is whole; ``DIR/sweep.json`` names
the config the chunks belong to and the grid sample, if any.
"""

from __future__ import annotations

import json
import os
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from soaring_sim.core.batch import (
    SAMPLE_FIELDS,
    SampleSpec,
    airspeed_floor_instants,
    all_instants,
    upwind_instants,
)
from soaring_sim.core.compiled import KERNELS, fly_batch_with, fly_grid_compiled, resolve_engine
from soaring_sim.core.version import code_version
from soaring_sim.sweep.config import SweepConfig
from soaring_sim.sweep.grid_sample import GridSample

FILTERS = {'all': all_instants, 'upwind': upwind_instants,
           'airspeed_floor': airspeed_floor_instants}
CLIMB_ARRAYS = ('climb_id', 'delta_E_J', 'n_max', 't_f_s', 'end_code', 'steps', 'any_passing')
"""What a chunk file holds per climb, beside ``drawn_passing`` and the ``sample_<field>``
arrays of shape (n, resamples) (see batch.BatchResult: ``any_passing`` and ``drawn_passing``
give both draw orders' data points, whichever order filled the samples)."""
MANIFEST = 'sweep.json'
FLYING_S = 'flying_s'
"""A chunk file's seconds of flying: the batch engine's call, its inputs built and its results
out, on the worker that flew it (a 0-d array)."""


class SweepError(Exception):
    """A sweep directory that cannot be used; the message is one line."""


@dataclass(frozen=True)
class Chunk:
    """Combinations start..stop-1 of group ``group`` (index into SweepConfig.groups()); in a
    sampled sweep, ``combos`` holds the combination indices and start..stop are their places
    in the sample."""

    group: int
    start: int
    stop: int
    combos: tuple[int, ...] | None = field(default=None, repr=False)

    def __len__(self) -> int:
        return self.stop - self.start

    def indices(self) -> np.ndarray:
        """The chunk's combination indices (int64)."""
        if self.combos is None:
            return np.arange(self.start, self.stop, dtype=np.int64)
        return np.asarray(self.combos, dtype=np.int64)

    def name(self, config: SweepConfig) -> str:
        species, objective = config.groups()[self.group]
        sampled = '' if self.combos is None else 'sample-'
        return f'{species}-{objective}-{sampled}{self.start:07d}-{self.stop:07d}'


def plan_chunks(config: SweepConfig, limit: int | None = None,
                sample: GridSample | None = None) -> list[Chunk]:
    """Every chunk of the sweep, group by group; with ``limit``, only the first ``limit``
    combinations of each group (the chunks before the cut are those of the full sweep); with
    ``sample``, the sample's combinations of each group (the same in every group), in chunks
    of ``chunk_size`` of them. ValueError for both."""
    size = config.chunk_size
    groups = range(len(config.groups()))
    if sample is not None:
        if limit is not None:
            raise ValueError('a sweep takes either a limit or a grid sample, not both')
        combos = sample.combos(config.combinations()).tolist()
        return [Chunk(g, start, min(start + size, len(combos)),
                      tuple(combos[start:start + size]))
                for g in groups for start in range(0, len(combos), size)]
    total = config.combinations() if limit is None else min(limit, config.combinations())
    return [Chunk(g, start, min(start + size, total))
            for g in groups for start in range(0, total, size)]


def climb_ids(config: SweepConfig, chunk: Chunk) -> np.ndarray:
    """Global ids of a chunk's climbs."""
    return chunk.group * config.combinations() + chunk.indices()


DEFAULT_ENGINE = 'vector'
"""The batch engine chunks fly on: 'vector' (soaring_sim.core.compiled.lanes: numba, a lane per
climb; equal to the reference within soaring_sim.core.compiled.equality's tolerances),
'compiled' (numba, a climb at a time: bit for bit where numpy's math is libm) or 'numpy'
(soaring_sim.core.batch, the reference); numpy where numba is missing."""


def fly_chunk(config: SweepConfig, chunk: Chunk,
              engine: str = DEFAULT_ENGINE) -> dict[str, np.ndarray]:
    """Fly one chunk with the batch ``engine`` on one thread; the arrays a chunk file holds."""
    species, _ = config.groups()[chunk.group]
    ids = climb_ids(config, chunk)
    spec = SampleSpec(resamples=config.resamples, seed=config.sample_seed,
                      every_steps=config.every_steps, keep=FILTERS[config.selection.sample_filter],
                      order=config.sample_order)
    floor = np.full(len(ids), config.floor_mps(species))
    engine = resolve_engine(engine)
    began = time.perf_counter()
    if engine in KERNELS:  # the kernel's columns straight from the grid: no config per climb
        result = fly_grid_compiled(config.base_config(chunk.group),
                                   config.axis_values(chunk.indices()), climb_ids=ids,
                                   samples=spec, sample_floor_mps=floor, threads=1, which=engine)
    else:
        result = fly_batch_with(engine, config.climb_configs_at(chunk.group, chunk.indices()),
                                climb_ids=ids, samples=spec, sample_floor_mps=floor)
    flying_s = time.perf_counter() - began
    out = {'climb_id': ids} | {name: getattr(result, name) for name in CLIMB_ARRAYS[1:]}
    out[FLYING_S] = np.array(flying_s)
    out['drawn_passing'] = result.drawn_passing
    return out | {f'sample_{name}': result.samples[name] for name in SAMPLE_FIELDS}


def chunk_path(out_dir: Path, config: SweepConfig, chunk: Chunk) -> Path:
    return out_dir / 'chunks' / f'{chunk.name(config)}.npz'


def write_chunk(path: Path, arrays: dict[str, np.ndarray]) -> None:
    """Write a chunk file atomically: readers see the whole file or none."""
    path.parent.mkdir(parents=True, exist_ok=True)
    partial = path.with_name(f'.{path.stem}.{os.getpid()}.partial.npz')
    with open(partial, 'wb') as f:
        np.savez(f, **arrays)
        f.flush()
        os.fsync(f.fileno())
    os.replace(partial, path)


def read_chunk(path: Path, config: SweepConfig, chunk: Chunk) -> dict[str, np.ndarray]:
    """A chunk file's arrays, checked against the chunk it should hold."""
    try:
        with np.load(path) as data:
            arrays = {name: data[name] for name in data.files}
    except (OSError, ValueError, EOFError) as exc:
        raise SweepError(f'cannot read chunk {path}: {exc}') from None
    ids = arrays.get('climb_id')
    if ids is None or not np.array_equal(ids, climb_ids(config, chunk)):
        raise SweepError(f'chunk {path} does not hold the climbs of {chunk.name(config)}')
    return arrays


def prepare_dir(out_dir: Path, config: SweepConfig, sample: GridSample | None = None) -> None:
    """Create ``out_dir`` or check that its chunks belong to this config and this grid sample
    (None: the grid in order, whole or a ``limit``'s prefix) (SweepError)."""
    manifest = out_dir / MANIFEST
    settings = config.as_dict()
    wanted = None if sample is None else sample.as_dict()
    if manifest.exists():
        try:
            stored = json.loads(manifest.read_text())
        except (OSError, json.JSONDecodeError) as exc:
            raise SweepError(f'cannot read {manifest}: {exc}') from None
        if stored.get('config') != json.loads(json.dumps(settings)):
            raise SweepError(f'{out_dir} holds chunks of another sweep config; '
                             'choose another --out')
        if stored.get('sample') != wanted:
            raise SweepError(f'{out_dir} holds chunks of {_flown(stored.get("sample"))}, not of '
                             f'{_flown(wanted)}; choose another --out')
        return
    (out_dir / 'chunks').mkdir(parents=True, exist_ok=True)
    partial = manifest.with_name(f'.{MANIFEST}.partial')
    partial.write_text(json.dumps({'config': settings, 'sample': wanted,
                                   'code_version': code_version()}, indent=2) + '\n')
    os.replace(partial, manifest)


def _flown(sample: dict[str, int] | None) -> str:
    if sample is None:
        return 'the grid in order (a whole or --limit sweep)'
    return f'a sample of {sample["climbs"]:,} climbs per species-objective (seed {sample["seed"]})'


def missing_chunks(out_dir: Path, config: SweepConfig, chunks: Sequence[Chunk]) -> list[Chunk]:
    """The chunks with no finished file yet."""
    return [c for c in chunks if not chunk_path(out_dir, config, c).exists()]
