"""The paper's selection of sweep climbs, stage by stage, and the counts kept at each stage.

Stages, each applied to the climbs left by the one before: every simulated climb; net energy
gain (delta_E > 0); peak load factor below the limit over the whole climb (n_max < 3); VW_ref
below its limit where the sweep sets one (Richardson: < 15 m/s); and at least one instant that
passes the sample filter. The climbs left at the end are the kept ones, whose sampled instants
go into the dataset.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from .climb import END_REASONS
from .sweep_config import PAPER_NET_GAIN_CLIMBS, SweepConfig

Counts = dict[str, dict[str, int]]
"""Per 'species objective' (and 'total'): climbs left after each stage, then end reasons."""


def stage_names(config: SweepConfig) -> list[str]:
    """The stages this config applies, as printed."""
    sel = config.selection
    names = ['simulated', 'net_gain']
    if sel.n_max_below is not None:
        names.append(f'n_max<{sel.n_max_below:g}')
    if sel.VW_ref_below_mps is not None:
        names.append(f'VW_ref<{sel.VW_ref_below_mps:g}')
    return names + ['sampled']


def stage_masks(config: SweepConfig, arrays: Mapping[str, np.ndarray],
                VW_ref_mps: np.ndarray) -> dict[str, np.ndarray]:
    """Cumulative keep masks per stage, for one chunk's arrays and its climbs' VW_ref."""
    sel = config.selection
    keep = np.ones(len(arrays['climb_id']), dtype=bool)
    masks = {'simulated': keep.copy()}
    keep &= arrays['delta_E_J'] > 0.0
    masks['net_gain'] = keep.copy()
    if sel.n_max_below is not None:
        keep &= arrays['n_max'] < sel.n_max_below
        masks[f'n_max<{sel.n_max_below:g}'] = keep.copy()
    if sel.VW_ref_below_mps is not None:
        keep &= np.asarray(VW_ref_mps) < sel.VW_ref_below_mps
        masks[f'VW_ref<{sel.VW_ref_below_mps:g}'] = keep.copy()
    keep &= ~np.isnan(arrays['sample_t_s'][:, 0])
    masks['sampled'] = keep
    return masks


def empty_counts(config: SweepConfig) -> Counts:
    keys = [f'{s} {o}' for s, o in config.groups()] + ['total']
    return {key: dict.fromkeys([*stage_names(config), *END_REASONS], 0) for key in keys}


def add_counts(counts: Counts, group_key: str, masks: Mapping[str, np.ndarray],
               end_code: np.ndarray) -> None:
    """Add one chunk's stage masks and end codes to the running counts."""
    ends = np.bincount(np.asarray(end_code, dtype=np.int64), minlength=len(END_REASONS) + 1)
    for key in (group_key, 'total'):
        for stage, mask in masks.items():
            counts[key][stage] += int(mask.sum())
        for i, reason in enumerate(END_REASONS):
            counts[key][reason] += int(ends[i + 1])


def count_table(config: SweepConfig, counts: Counts) -> list[str]:
    """The counts as aligned lines, with the paper's figure beside them."""
    stages = stage_names(config)
    width = max(len(k) for k in counts)
    cols = [max(len(s), 9) for s in stages]
    lines = ['  '.join([' ' * width, *(s.rjust(w) for s, w in zip(stages, cols))])]
    for key, row in counts.items():
        cells = [f'{row[s]:,}'.rjust(w) for s, w in zip(stages, cols)]
        lines.append('  '.join([key.ljust(width), *cells]))
    total = counts['total']
    ends = ', '.join(f'{r} {total[r]:,}' for r in END_REASONS if total[r])
    lines.append(f'end reasons of the simulated climbs: {ends}')
    lines.append(f'kept: {total["sampled"]:,} climbs x {config.resamples} resamples; the paper '
                 f'keeps {PAPER_NET_GAIN_CLIMBS:,} net-energy-gaining climbs over its whole '
                 'dataset (both sweeps)')
    return lines
