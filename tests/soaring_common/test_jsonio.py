"""Reports as strict JSON: what the json module would write as NaN or Infinity becomes null."""

from __future__ import annotations

import json
import math

import numpy as np

from soaring_common.jsonio import dumps, strict


def test_non_finite_numbers_become_null_and_numpy_values_plain() -> None:
    report = {'ratio': -math.inf, 'share': np.float64('nan'), 'n': np.int64(3),
              'rows': [(1.5, math.inf)], 'array': np.array([0.5, np.nan])}
    assert strict(report) == {'ratio': None, 'share': None, 'n': 3, 'rows': [[1.5, None]],
                              'array': [0.5, None]}
    text = dumps(report)
    assert 'NaN' not in text and 'Infinity' not in text and text.endswith('\n')
    assert json.loads(text)['n'] == 3
