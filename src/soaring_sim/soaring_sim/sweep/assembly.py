"""Assembling a sweep's finished chunks into its bag, with the selection counts.

Chunk by chunk, in climb-id order: the climbs' initial conditions are looked up in the grid, the
selection stages applied (soaring_sim.sweep.selection), and the climbs and the sampled instants of
the kept ones written (soaring_sim.sweep.bag), so memory stays that of a few chunks; while the
chunks are flown (``BagAssembly.offer``) or after, from their files. The bag is built beside the
directory's and then moved into place: it derives from the chunks and is rebuilt by every run.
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


class BagAssembly:
    """``out_dir/bag`` written chunk by chunk in plan order while the chunks are flown:
    ``offer`` a chunk's arrays as they come (in any order: the ones ahead of their turn wait;
    the chunks not ``coming`` are read from their files when their turn comes), then
    ``finish`` (the chunks not offered are read from their files) or ``abort``."""

    def __init__(self, config: SweepConfig, out_dir: Path, chunks: Sequence[Chunk],
                 limit: int | None, sample: GridSample | None = None,
                 coming: Sequence[Chunk] = ()) -> None:
        self.config, self.out_dir, self.chunks = config, out_dir, list(chunks)
        self._coming = set(coming)
        self.limit, self.sample = limit, sample
        self._staging = out_dir / '.bag.partial'  # the bag is built in staging/bag (so its
        shutil.rmtree(self._staging, ignore_errors=True)  # MCAP file is bag.mcap), then moved
        self._staging.mkdir()
        self._writer = SweepBagWriter(self._staging / 'bag')
        self.counts = empty_counts(config)
        self._turn = 0
        self._waiting: dict[Chunk, dict[str, np.ndarray]] = {}

    def offer(self, chunk: Chunk, arrays: dict[str, np.ndarray]) -> None:
        """A flown chunk's arrays (as its file holds them); written once its turn comes."""
        self._waiting[chunk] = arrays
        while self._turn < len(self.chunks):
            turn = self.chunks[self._turn]
            if turn in self._waiting:
                self._write(turn, self._waiting.pop(turn))
            elif turn not in self._coming:  # flown by an earlier run
                self._write(turn, read_chunk(chunk_path(self.out_dir, self.config, turn),
                                             self.config, turn))
            else:
                break

    def _write(self, chunk: Chunk, arrays: dict[str, np.ndarray]) -> None:
        config = self.config
        species, objective = config.groups()[chunk.group]
        initial = config.setting_values(chunk.group, chunk.indices(), INITIAL_FIELDS)
        masks = stage_masks(config, arrays, initial['VW_ref_mps'])
        add_counts(self.counts, f'{species} {objective}',
                   chunk_counts(config, arrays, initial['VW_ref_mps']))
        self._writer.write(_rows(config, chunk, arrays, initial, masks['sampled']))
        self._turn += 1

    def finish(self) -> tuple[Counts, dict[str, int]]:
        """Write the chunks not yet written (from their files), close the bag and move it
        into place; the counts and messages per topic."""
        config, out_dir = self.config, self.out_dir
        for chunk in self.chunks[self._turn:]:
            self._write(chunk, self._waiting.pop(chunk, None)
                        or read_chunk(chunk_path(out_dir, config, chunk), config, chunk))
        ids = {'species': list(config.species), 'objectives': list(config.objectives)}
        self._writer.close({'config': config.as_dict(), **ids, 'end_reasons': list(END_REASONS),
                            'code_version': code_version(), 'counts': self.counts,
                            'limit': self.limit,
                            'sample': None if self.sample is None else self.sample.as_dict(),
                            'flown': describe(config.combinations(), self.limit, self.sample),
                            'grid': count_lines(config), 'combinations': config.combinations(),
                            'simulations': config.simulations(), 'stamps': STAMPS})
        bag, partial = out_dir / 'bag', self._staging / 'bag'
        if bag.exists():
            old = out_dir / '.bag.old'
            shutil.rmtree(old, ignore_errors=True)
            os.replace(bag, old)
            os.replace(partial, bag)
            shutil.rmtree(old, ignore_errors=True)
        else:
            os.replace(partial, bag)
        self._staging.rmdir()
        return self.counts, dict(self._writer.counts)

    def abort(self) -> None:
        """Drop the bag being built (the chunks stay; a later run builds it again)."""
        self._writer.abort()
        shutil.rmtree(self._staging, ignore_errors=True)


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
