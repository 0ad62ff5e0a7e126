"""A sweep small enough for a test: 2 species x 2 objectives x 54 grid points, chunks of 40."""

from __future__ import annotations

from typing import Any

TINY_SWEEP: dict[str, Any] = {
    'name': 'tiny', 'species': ['BBA', 'WAN_a'], 'objectives': ['edot', 'wdot'],
    'axes': {'VW_ref_mps': {'min': 4, 'max': 12, 'step': 4},
             'z0_m': {'min': 0.5, 'max': 2.5, 'step': 1.0},
             'psi0_deg': {'min': 45, 'max': 135, 'step': 45},
             'CL0': {'min': 0.5, 'max': 1.0, 'step': 0.25}},
    'fixed': {'z_ref_m': 31.5, 'h0_m': 1.0e-3, 'dt_s': 0.01, 'V0_mps': 16.0},
    'selection': {'n_max_below': 2.0, 'VW_ref_below_mps': 10.0,
                  'sample_filter': 'airspeed_floor',
                  'airspeed_floor_mps': {'BBA': 18.0, 'WAN': 8.98}},  # BBA: above V0
    'samples': {'resamples': 3, 'seed': 5, 'every_steps': 1},
    'chunk_size': 40,
}
"""The YAML layout of a sweep config (soaring_sim.sweep.config), as a mapping."""
