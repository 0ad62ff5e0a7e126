"""The small sweep the comparison tests read (its bag: the ``sweep_bag`` fixture of
tests/conftest.py), and the command under test."""

from __future__ import annotations

import sys

COMPARE = [sys.executable, '-m', 'bio_compare.compare_cli']
SMALL = {
    'name': 'small', 'species': ['WAN_b'], 'objectives': ['edot', 'wdot'],
    'axes': {'VW_ref_mps': {'min': 7, 'max': 13, 'step': 2},
             'z0_m': {'min': 0.5, 'max': 1.0, 'step': 0.5},
             'V0_mps': {'min': 16, 'max': 18, 'step': 2},
             'phi_deg': {'min': -22.5, 'max': 22.5, 'step': 22.5},
             'psi0_deg': {'min': 67.5, 'max': 112.5, 'step': 22.5},
             'CL0': {'min': 0.75, 'max': 0.75, 'step': 0.25}},
    'fixed': {'z_ref_m': 10.0, 'h0_m': 0.03, 'dt_s': 0.01},
    'selection': {'n_max_below': 3.0, 'VW_ref_below_mps': 15.0, 'sample_filter': 'upwind'},
    'samples': {'resamples': 10, 'seed': 0, 'every_steps': 1},
    'chunk_size': 50,
}
