"""climb_summary and format_summary on hand-made streams."""

from __future__ import annotations

import json

import numpy as np
import pytest

from soaring_sim.core.summary import climb_summary, climb_summary_of, format_summary


def _summary() -> dict[str, object]:
    """A four-state stream starting at t = 1 s with known answers."""
    return climb_summary(
        t_s=np.array([1.0, 1.5, 2.0, 3.25]),
        E_J=np.array([1000.0, 990.0, 1010.0, 1042.5]),
        C_L=np.array([0.5, 1.2, 0.1, 0.9]),
        n=np.array([1.0, 2.5, 0.8, 1.1]),
        x_m=np.array([2.0, 3.0, 5.0, 8.0]),
        y_m=np.array([10.0, 20.0, 35.0, 41.0]),
    )


def test_climb_summary_values() -> None:
    """Duration and gains are last minus first; extremes are over the whole stream."""
    assert _summary() == {
        't_f_s': 2.25,
        'delta_E_J': 42.5,
        'CL_min': 0.1,
        'CL_max': 1.2,
        'n_max': 2.5,
        'steps': 3,
        'across_wind_m': 6.0,
        'upwind_m': 31.0,
    }


def test_climb_summary_survives_json_and_reads_named_columns() -> None:
    """The summary goes through JSON unchanged (numpy scalars would not: np.int64 is refused)
    with the hand values above, and climb_summary_of the same streams by /bird/state name
    (float32 columns, as a bag may hold them) gives the same numbers."""
    hand = {'t_f_s': 2.25, 'delta_E_J': 42.5, 'CL_min': 0.1, 'CL_max': 1.2, 'n_max': 2.5,
            'steps': 3, 'across_wind_m': 6.0, 'upwind_m': 31.0}
    assert json.loads(json.dumps(_summary())) == hand
    columns = {'t': [1.0, 1.5, 2.0, 3.25], 'E': [1000.0, 990.0, 1010.0, 1042.5],
               'C_L': [0.5, 1.2, 0.1, 0.9], 'n': [1.0, 2.5, 0.8, 1.1], 'x': [2.0, 3.0, 5.0, 8.0],
               'y': [10.0, 20.0, 35.0, 41.0]}
    of_columns = climb_summary_of({k: np.array(v, dtype=np.float32) for k, v in
                                   columns.items()})
    assert json.loads(json.dumps(of_columns)).keys() == hand.keys()
    for key, value in hand.items():
        assert of_columns[key] == pytest.approx(value, rel=1e-6), key


def test_climb_summary_single_state() -> None:
    """A stream of one state has zero duration, gain and steps."""
    one = np.array([4.0])
    summary = climb_summary(t_s=one, E_J=one, C_L=one, n=one, x_m=one, y_m=one)
    assert (summary['t_f_s'], summary['delta_E_J'], summary['steps']) == (0.0, 0.0, 0)


def test_format_summary_lines() -> None:
    """One aligned line per key, floats to 4 significant digits."""
    lines = format_summary(_summary()).splitlines()
    assert len(lines) == 8
    assert lines[0].split() == ['t_f_s', '2.25']
    assert lines[5].split() == ['steps', '3']
    assert len({line.index(line.split()[1]) for line in lines}) == 1
    assert format_summary({'a': 1.234567}) == '  a  1.235'
