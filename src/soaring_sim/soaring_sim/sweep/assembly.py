"""Assembling a sweep's finished chunks into its bag, with the selection counts.

Chunk by chunk, in climb-id order: the climbs' initial conditions are looked up in the grid, the
selection stages applied (soaring_sim.sweep.selection), and the climbs and the sampled instants of
the kept ones written (soaring_sim.sweep.bag), so memory stays that of one chunk. The bag is
built beside the directory's and then moved into place: it derives from the chunks and is
rebuilt by every run.
"""

from __future__ import annotations

import os
import shutil
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from soaring_sim.core.batch import SAMPLE_FIELDS
from soaring_sim.core.climb import END_REASONS
from soaring_sim.core.version import code_version
from soaring_sim.sweep.bag import (
    CLIMB_FIELDS,
    CLIMB_TOPIC,
    INITIAL_FIELDS,
    SAMPLE_TOPIC,
    SweepBagWriter,
    climb_stamps_ns,
    sample_stamps_ns,
)
from soaring_sim.sweep.bag import SAMPLE_FIELDS as BAG_SAMPLE_FIELDS
from soaring_sim.sweep.chunks import Chunk, chunk_path, read_chunk
from soaring_sim.sweep.config import SweepConfig
from soaring_sim.sweep.grid_counts import count_lines
from soaring_sim.sweep.grid_sample import GridSample, describe
from soaring_sim.sweep.selection import Counts, add_counts, chunk_counts, empty_counts, stage_masks

STAMPS = 'climb id in us; resample r of a climb at +(r + 1) ns'


def write_bag(config: SweepConfig, out_dir: Path, chunks: Sequence[Chunk],
              limit: int | None, sample: GridSample | None = None
              ) -> tuple[Counts, dict[str, int]]:
    """Assemble the finished ``chunks`` (of the grid, its first ``limit`` combinations or a
    grid ``sample``, as in custom_data) into ``out_dir/bag``; the counts and messages per
    topic."""
    staging = out_dir / '.bag.partial'  # the bag is built in staging/bag (so its MCAP file
    shutil.rmtree(staging, ignore_errors=True)  # is bag.mcap), then moved into place
    staging.mkdir()
    partial = staging / 'bag'
    writer = SweepBagWriter(partial)
    counts = empty_counts(config)
    groups = config.groups()
    for chunk in chunks:
        arrays = read_chunk(chunk_path(out_dir, config, chunk), config, chunk)
        species, objective = groups[chunk.group]
        initial = config.setting_values(chunk.group, chunk.indices(), INITIAL_FIELDS)
        masks = stage_masks(config, arrays, initial['VW_ref_mps'])
        add_counts(counts, f'{species} {objective}',
                   chunk_counts(config, arrays, initial['VW_ref_mps']))
        writer.write(_rows(config, chunk, arrays, initial, masks['sampled']))
    ids = {'species': list(config.species), 'objectives': list(config.objectives)}
    writer.close({'config': config.as_dict(), **ids, 'end_reasons': list(END_REASONS),
                  'code_version': code_version(), 'counts': counts, 'limit': limit,
                  'sample': None if sample is None else sample.as_dict(),
                  'flown': describe(config.combinations(), limit, sample),
                  'grid': count_lines(config), 'combinations': config.combinations(),
                  'simulations': config.simulations(), 'stamps': STAMPS})
    bag = out_dir / 'bag'
    if bag.exists():
        old = out_dir / '.bag.old'
        shutil.rmtree(old, ignore_errors=True)
        os.replace(bag, old)
        os.replace(partial, bag)
        shutil.rmtree(old, ignore_errors=True)
    else:
        os.replace(partial, bag)
    staging.rmdir()
    return counts, dict(writer.counts)


def _rows(config: SweepConfig, chunk: Chunk, arrays: dict[str, np.ndarray],
          initial: dict[str, np.ndarray],
          kept: np.ndarray) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """The two topics' (stamps, values) of one chunk: every climb, and every data point of
    the ``kept`` climbs (a resample whose instant was drawn and passed the filter)."""
    n = len(chunk)
    species, objective = config.groups()[chunk.group]
    index = {'species': np.full(n, config.species.index(species), dtype=np.float64),
             'objective': np.full(n, config.objectives.index(objective), dtype=np.float64)}
    climb = arrays | initial | index
    climb_values = np.column_stack([climb[name] for name in CLIMB_FIELDS])
    ids = arrays['climb_id']
    points = kept[:, None] & ~np.isnan(arrays['sample_t_s'])
    rep, r = np.nonzero(points)  # climb-major, resamples in order
    sample = {name: arrays[f'sample_{name}'][rep, r] for name in SAMPLE_FIELDS}
    sample |= {'climb_id': ids[rep], 'resample': r, 'species': index['species'][rep],
               'objective': index['objective'][rep], 'VW_ref_mps': initial['VW_ref_mps'][rep]}
    sample_values = np.column_stack([np.asarray(sample[name], dtype=np.float64)
                                     for name in BAG_SAMPLE_FIELDS])
    return {CLIMB_TOPIC: (climb_stamps_ns(ids), climb_values),
            SAMPLE_TOPIC: (sample_stamps_ns(ids[rep], r), sample_values)}
