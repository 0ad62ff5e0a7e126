"""The paper's selection of sweep climbs, stage by stage, and the counts kept at each stage.

The paper builds its dataset as "(iii) Simulate all possible combinations and extract the
trajectories resulting in net energy gain; (iv) For each complete trajectory, select one random
instant (through uniform sampling) as a data point", keeps "only the trajectories characterized
by a load factor less then three", and then isolates data points (Richardson: VW_ref < 15 m/s,
0 < psi < 180 deg and dy/dt > 0; Pennycuick: the airspeed floors).

Stages, each applied to the climbs left by the one before: every simulated climb; net energy
gain (delta_E > 0); complete, i.e. ended at the top of the climb ('climb_end'; with
``selection.complete_only``, the default: a stall, ground strike, time limit or divergence is
counted, not kept); peak load factor below the limit over the whole climb (n_max < 3); VW_ref
below its limit where the sweep sets one (Richardson: < 15 m/s); and at least one data point
(sampled). A data point is a resample's instant that passes the sample filter: drawn among all
candidates and then filtered (``samples.order: draw_then_filter``, the paper's order), or drawn
among the passing ones (``filter_then_draw``). The climbs left at the end are the kept ones.

Every chunk also counts the other readings (complete or any end, either draw order), from the
end codes and the two orders' passing flags the batch engine tracks in one pass, so one run of a
sweep gives every reading's counts. "Trajectories" are the climbs left after net gain,
completeness and n_max < 3: the stage compared with the paper's 10,691 "net-energy-gaining DS
maneuvers" (the VW_ref and sample filters isolate data points, not trajectories).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from soaring_sim.core.batch import SAMPLE_ORDERS
from soaring_sim.core.climb import END_REASONS
from soaring_sim.sweep.config import PAPER_NET_GAIN_CLIMBS, SweepConfig

Counts = dict[str, dict[str, int]]
"""Per 'species objective' (and 'total'): climbs left after each stage of the config's reading,
'points' (its data points over all resamples), the end reasons of the simulated climbs and
('net_gain <reason>') of the net-gain ones, and per reading ``variant_name(...)``: '<reading>
trajectories', '<reading> VW_ref' (after the VW_ref cut; = trajectories without one), '<reading>
sampled' and '<reading> points'."""
VARIANTS: tuple[tuple[bool, str], ...] = tuple(
    (complete, order) for complete in (True, False) for order in SAMPLE_ORDERS)
"""Every reading: (complete climbs only, draw order)."""
VARIANT_STAGES = ('trajectories', 'VW_ref', 'sampled', 'points')
FILTER_TEXT = {'all': 'no filter', 'upwind': 'the upwind filter (0 < psi < 180 deg, dy/dt > 0)',
               'airspeed_floor': 'the airspeed floor of the species'}
COMPLETE = END_REASONS.index('climb_end') + 1
"""The end code of a complete climb (the top of the climb)."""


def variant_name(complete_only: bool, order: str) -> str:
    """'complete/<order>' or 'any_end/<order>'."""
    return f'{"complete" if complete_only else "any_end"}/{order}'


def config_variant(config: SweepConfig) -> str:
    """The reading ``config`` applies."""
    return variant_name(config.selection.complete_only, config.sample_order)


def stage_names(config: SweepConfig) -> list[str]:
    """The stages this config applies, as printed."""
    sel = config.selection
    names = ['simulated', 'net_gain']
    if sel.complete_only:
        names.append('complete')
    if sel.n_max_below is not None:
        names.append(f'n_max<{sel.n_max_below:g}')
    if sel.VW_ref_below_mps is not None:
        names.append(f'VW_ref<{sel.VW_ref_below_mps:g}')
    return names + ['sampled']


def data_points(arrays: Mapping[str, np.ndarray], order: str) -> np.ndarray:
    """Data points per climb over its resamples (0 to resamples) in draw ``order``: the
    resamples whose instant drawn among all candidates passes (draw_then_filter), or every
    resample of a climb with a passing candidate (filter_then_draw)."""
    drawn = np.asarray(arrays['drawn_passing'], dtype=bool)
    if order == 'draw_then_filter':
        return drawn.sum(axis=1)
    if order == 'filter_then_draw':
        return np.asarray(arrays['any_passing'], dtype=bool) * drawn.shape[1]
    raise ValueError(f'unknown sample order {order!r}')


def stage_masks(config: SweepConfig, arrays: Mapping[str, np.ndarray], VW_ref_mps: np.ndarray,
                *, complete_only: bool | None = None,
                order: str | None = None) -> dict[str, np.ndarray]:
    """Cumulative keep masks per stage (``stage_names``), for one chunk's arrays and its climbs'
    VW_ref; ``complete_only`` and ``order`` default to the config's (another reading's masks
    keep the config's stage names, with 'complete' absent when it is off)."""
    sel = config.selection
    complete_only = sel.complete_only if complete_only is None else complete_only
    order = config.sample_order if order is None else order
    keep = np.ones(len(arrays['climb_id']), dtype=bool)
    masks = {'simulated': keep.copy()}
    keep &= arrays['delta_E_J'] > 0.0
    masks['net_gain'] = keep.copy()
    if complete_only:
        keep &= np.asarray(arrays['end_code']) == COMPLETE
        masks['complete'] = keep.copy()
    if sel.n_max_below is not None:
        keep &= arrays['n_max'] < sel.n_max_below
        masks[f'n_max<{sel.n_max_below:g}'] = keep.copy()
    masks['trajectories'] = keep.copy()
    if sel.VW_ref_below_mps is not None:
        keep &= np.asarray(VW_ref_mps) < sel.VW_ref_below_mps
        masks[f'VW_ref<{sel.VW_ref_below_mps:g}'] = keep.copy()
    masks['VW_ref'] = keep.copy()
    keep &= data_points(arrays, order) > 0
    masks['sampled'] = keep
    return masks


def chunk_counts(config: SweepConfig, arrays: Mapping[str, np.ndarray],
                 VW_ref_mps: np.ndarray) -> dict[str, int]:
    """One chunk's counts (the keys of a Counts row)."""
    masks = stage_masks(config, arrays, VW_ref_mps)
    row = {stage: int(masks[stage].sum()) for stage in stage_names(config)}
    row['points'] = int(data_points(arrays, config.sample_order)[masks['sampled']].sum())
    codes = np.asarray(arrays['end_code'], dtype=np.int64)
    ends = np.bincount(codes, minlength=len(END_REASONS) + 1)
    gain_ends = np.bincount(codes[masks['net_gain']], minlength=len(END_REASONS) + 1)
    for i, reason in enumerate(END_REASONS):
        row[reason] = int(ends[i + 1])
        row[f'net_gain {reason}'] = int(gain_ends[i + 1])
    for complete_only, order in VARIANTS:
        name = variant_name(complete_only, order)
        other = stage_masks(config, arrays, VW_ref_mps, complete_only=complete_only,
                            order=order)
        for stage in VARIANT_STAGES[:-1]:
            row[f'{name} {stage}'] = int(other[stage].sum())
        row[f'{name} points'] = int(data_points(arrays, order)[other['sampled']].sum())
    return row


def empty_counts(config: SweepConfig) -> Counts:
    keys = [f'{s} {o}' for s, o in config.groups()] + ['total']
    return {key: {} for key in keys}


def add_counts(counts: Counts, group_key: str, row: Mapping[str, int]) -> None:
    """Add one chunk's counts (``chunk_counts``) to its group's and the total."""
    for key in (group_key, 'total'):
        for name, value in row.items():
            counts[key][name] = counts[key].get(name, 0) + int(value)


def _description(config: SweepConfig) -> str:
    which = 'complete climbs only' if config.selection.complete_only else 'climbs of any end'
    if config.sample_order == 'draw_then_filter':
        draw = 'one instant drawn per resample among all candidates, then'
    else:
        draw = 'one instant drawn per resample among those passing'
    return f'{which}; {draw} {FILTER_TEXT[config.selection.sample_filter]}'


def count_table(config: SweepConfig, counts: Counts, *, flown: str | None = None,
                scale: float | None = None) -> list[str]:
    """The counts as aligned lines: the stages of the config's reading per group, the end
    reasons, every reading's totals, and this sweep against the paper's 10,691. ``flown``:
    what part of the grid the counts are of (grid_sample.describe; None: all of it), said
    first and against the paper; ``scale``: a grid sample's combinations / sample size, by
    which its counts against the paper are also given as estimates over the whole grid."""
    stages = stage_names(config)
    heads = [*stages, 'points/resample']
    width = max(len(k) for k in counts)
    cols = [max(len(s), 9) for s in heads]
    lines = [] if flown is None else [f'these counts are of {flown}, not of the whole grid']
    lines += [f'climbs left after each stage ({_description(config)}):',
             '  '.join([' ' * width, *(s.rjust(w) for s, w in zip(heads, cols))])]
    for key, row in counts.items():
        cells = [f'{row.get(s, 0):,}' for s in stages]
        cells.append(f'{row.get("points", 0) / config.resamples:,.1f}')
        lines.append('  '.join([key.ljust(width), *(c.rjust(w) for c, w in zip(cells, cols))]))
    total = counts['total']
    for label, prefix in (('simulated', ''), ('net-gain', 'net_gain ')):
        ends = ', '.join(f'{r} {total.get(prefix + r, 0):,}' for r in END_REASONS
                         if total.get(prefix + r, 0)) or 'none'
        lines.append(f'end reasons of the {label} climbs: {ends}')
    lines.append('every reading, in total (trajectories: net gain, complete if so, n_max below '
                 'the limit; * this config):')
    lines += reading_table([total], [config.resamples], config_variant(config),
                           vw_ref=config.selection.VW_ref_below_mps is not None)
    chosen = config_variant(config)
    alone = ('this sweep alone' if flown is None else
             f'this sample alone ("about": times {scale:.1f}, its estimate over the whole grid)'
             if scale is not None else 'this part of the grid alone (not scaled)')
    lines.append(
        f'the paper: {PAPER_NET_GAIN_CLIMBS:,} net-energy-gaining DS maneuvers over both '
        f'sweeps; {alone}: trajectories '
        f'{_against(total.get(f"{chosen} trajectories", 0), scale)}, kept (sampled) '
        f'{_against(total.get("sampled", 0), scale)}; --with-sweep DIR adds another sweep')
    return lines


def _against(count: int, scale: float | None) -> str:
    """A count and its ratio to the paper's figure, with a sample's estimate over the grid."""
    if scale is None:
        return f'{count:,} ({_ratio(count)})'
    estimate = round(count * scale)
    return f'{count:,} ({_ratio(count)}), about {estimate:,} over the grid ({_ratio(estimate)})'


def reading_table(totals: Sequence[Mapping[str, int]], resamples: Sequence[int], chosen: str, *,
                  vw_ref: bool = True) -> list[str]:
    """Every reading's trajectories, VW_ref-cut climbs (if ``vw_ref``), kept climbs and data
    points per resample, summed over the sweeps' ``totals`` (each with its resamples), with
    the ratios to the paper's 10,691."""
    heads = ['trajectories', 'x 10,691', *(['VW_ref cut'] if vw_ref else []), 'sampled',
             'x 10,691', 'points/resample']
    name_w = max(len(variant_name(c, o)) for c, o in VARIANTS) + 2
    lines = ['  '.join([' ' * name_w, *(h.rjust(max(len(h), 9)) for h in heads)])]
    for complete_only, order in VARIANTS:
        name = variant_name(complete_only, order)
        trajectories = sum(t[f'{name} trajectories'] for t in totals)
        sampled = sum(t[f'{name} sampled'] for t in totals)
        points = sum(t[f'{name} points'] / r for t, r in zip(totals, resamples))
        cells = [f'{trajectories:,}', f'{trajectories / PAPER_NET_GAIN_CLIMBS:.3f}']
        if vw_ref:
            cells.append(f'{sum(t[f"{name} VW_ref"] for t in totals):,}')
        cells += [f'{sampled:,}', f'{sampled / PAPER_NET_GAIN_CLIMBS:.3f}', f'{points:,.1f}']
        mark = '*' if name == chosen else ' '
        lines.append('  '.join([f'{mark} {name}'.ljust(name_w),
                                *(c.rjust(max(len(h), 9)) for c, h in zip(cells, heads))]))
    return lines


def combined_table(parts: Sequence[tuple[str, Mapping[str, int], int]],
                   chosen: str) -> list[str]:
    """Every reading over several sweeps, each given as (name, its 'total' counts, its
    resamples), against the paper's 10,691 (ValueError if a sweep lacks a reading's counts)."""
    for name, total, _ in parts:
        missing = [f'{variant_name(c, o)} {s}' for c, o in VARIANTS for s in VARIANT_STAGES
                   if f'{variant_name(c, o)} {s}' not in total]
        if missing:
            raise ValueError(f'the counts of {name} lack {missing[0]!r} (written by another '
                             'code version: run that sweep again)')
    names = ' + '.join(name for name, _, _ in parts)
    return [f'both sweeps together ({names}) against the paper\'s {PAPER_NET_GAIN_CLIMBS:,} '
            'net-energy-gaining DS maneuvers (* this config\'s reading):',
            *reading_table([t for _, t, _ in parts], [r for _, _, r in parts], chosen)]


def _ratio(count: int) -> str:
    return f'{count / PAPER_NET_GAIN_CLIMBS:.3f} x {PAPER_NET_GAIN_CLIMBS:,}'
