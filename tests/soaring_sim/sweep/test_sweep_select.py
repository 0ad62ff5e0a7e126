"""The selection stages and every reading's counts, on a synthetic chunk counted by hand."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from soaring_sim.sweep.config import sweep_config_from_mapping
from soaring_sim.sweep.selection import (
    add_counts,
    chunk_counts,
    combined_table,
    count_table,
    empty_counts,
    stage_masks,
)

CONFIG: dict[str, Any] = {
    'name': 'synthetic', 'species': ['BBA'], 'objectives': ['edot'],
    'axes': {'VW_ref_mps': {'min': 4, 'max': 12, 'step': 4}}, 'fixed': {'dt_s': 0.01},
    'selection': {'n_max_below': 3.0, 'VW_ref_below_mps': 15.0, 'sample_filter': 'upwind'},
    'samples': {'resamples': 3},
}
T, F = True, False
# climb: gains energy, n_max, end code (1 climb_end, 2 stall, 3 ground_strike), VW_ref, some
# candidate passes the filter, the instant drawn among all candidates passes (per resample)
CLIMBS = [
    (T, 2.0, 1, 10.0, T, [T, T, T]),  # 0: kept by every reading, 3 data points
    (T, 2.0, 1, 10.0, T, [T, F, F]),  # 1: draw then filter keeps 1 data point, the other 3
    (T, 2.0, 1, 10.0, T, [F, F, F]),  # 2: has a passing instant that no draw hits
    (T, 2.0, 3, 10.0, T, [T, T, F]),  # 3: a ground strike: kept only reading any end
    (T, 4.0, 1, 10.0, T, [T, T, T]),  # 4: n_max above 3
    (F, 2.0, 1, 10.0, T, [T, T, T]),  # 5: loses energy
    (T, 2.0, 1, 16.0, T, [T, T, T]),  # 6: a trajectory, but above the VW_ref cut
    (T, 2.0, 2, 10.0, F, [F, F, F]),  # 7: a stall with no passing instant
]
ARRAYS = {
    'climb_id': np.arange(len(CLIMBS)),
    'delta_E_J': np.array([5.0 if c[0] else -5.0 for c in CLIMBS]),
    'n_max': np.array([c[1] for c in CLIMBS]),
    'end_code': np.array([c[2] for c in CLIMBS], dtype=np.int8),
    'any_passing': np.array([c[4] for c in CLIMBS]),
    'drawn_passing': np.array([c[5] for c in CLIMBS]),
}
VW_REF = np.array([c[3] for c in CLIMBS])
# by hand: (trajectories, after the VW_ref cut, sampled, data points) of each reading
BY_HAND = {
    'complete/draw_then_filter': (4, 3, 2, 4),   # climbs 0 1 2 6; 0 1 2; 0 1; 3 + 1
    'complete/filter_then_draw': (4, 3, 3, 9),   # ...; 0 1 2; 3 x 3
    'any_end/draw_then_filter': (6, 5, 3, 6),    # 0 1 2 3 6 7; 0 1 2 3 7; 0 1 3; 3 + 1 + 2
    'any_end/filter_then_draw': (6, 5, 4, 12),   # ...; 0 1 2 3; 4 x 3
}


def _config(**changes: Any):
    data = {**CONFIG, 'selection': {**CONFIG['selection'], **changes.get('selection', {})},
            'samples': {**CONFIG['samples'], **changes.get('samples', {})}}
    return sweep_config_from_mapping(data)


def test_the_stages_of_the_paper_reading_count_what_hand_counting_gives() -> None:
    row = chunk_counts(_config(), ARRAYS, VW_REF)
    assert {k: row[k] for k in ('simulated', 'net_gain', 'complete', 'n_max<3', 'VW_ref<15',
                                'sampled', 'points')} == {
        'simulated': 8, 'net_gain': 7, 'complete': 5, 'n_max<3': 4, 'VW_ref<15': 3,
        'sampled': 2, 'points': 4}
    assert (row['climb_end'], row['stall'], row['ground_strike']) == (6, 1, 1)
    assert (row['net_gain climb_end'], row['net_gain stall'],
            row['net_gain ground_strike']) == (5, 1, 1)


def test_every_reading_is_counted_in_the_same_pass() -> None:
    row = chunk_counts(_config(), ARRAYS, VW_REF)
    for reading, expected in BY_HAND.items():
        got = tuple(row[f'{reading} {s}'] for s in ('trajectories', 'VW_ref', 'sampled',
                                                      'points'))
        assert got == expected, reading


@pytest.mark.parametrize(('complete_only', 'order'), [
    (True, 'filter_then_draw'), (False, 'draw_then_filter'), (False, 'filter_then_draw')])
def test_another_config_reading_keeps_what_this_one_counted_for_it(complete_only: bool,
                                                                   order: str) -> None:
    config = _config(selection={'complete_only': complete_only}, samples={'order': order})
    row = chunk_counts(config, ARRAYS, VW_REF)
    reading = f'{"complete" if complete_only else "any_end"}/{order}'
    assert (row['sampled'], row['points']) == BY_HAND[reading][2:]
    assert ('complete' in row) == complete_only
    masks = stage_masks(config, ARRAYS, VW_REF)
    assert int(masks['sampled'].sum()) == BY_HAND[reading][2]


def test_the_table_prints_every_reading_and_the_ratio_to_the_paper() -> None:
    config = _config()
    counts = empty_counts(config)
    for _ in range(2):  # two chunks of the same climbs
        add_counts(counts, 'BBA edot', chunk_counts(config, ARRAYS, VW_REF))
    assert counts['total']['sampled'] == 4 and counts['BBA edot']['points'] == 8
    text = '\n'.join(count_table(config, counts))
    assert 'complete climbs only; one instant drawn per resample among all candidates' in text
    assert '* complete/draw_then_filter' in text and '  any_end/filter_then_draw' in text
    assert 'end reasons of the net-gain climbs: climb_end 10, stall 2, ground_strike 2' in text
    assert 'trajectories 8 (0.001 x 10,691)' in text and 'points/resample' in text
    both = '\n'.join(combined_table([('a', counts['total'], 3), ('b', counts['total'], 3)],
                                    'complete/draw_then_filter'))
    assert 'both sweeps together (a + b)' in both
    line = next(ln for ln in both.splitlines() if ln.startswith('* complete/draw_then_filter'))
    assert line.split()[2:] == ['16', '0.001', '12', '8', '0.001', '5.3']  # 2 sweeps x 2 chunks
    with pytest.raises(ValueError, match=r"the counts of old lack 'complete/draw_then_filter"):
        combined_table([('old', {'sampled': 3}, 3)], '')
