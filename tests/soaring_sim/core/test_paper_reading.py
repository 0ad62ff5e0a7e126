"""The reading of the paper: the README holds its table, the Fig. 2 set-up lies on the paper's
grid, and the defaults follow the reading."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.paper_reading import (
    FIG2_PHI_DEG,
    FIG2_STATES,
    GAMMA0_DEG,
    READINGS,
    TABLE2_PENNYCUICK_STATES,
    fig2_config,
    fig2_state,
    readings_markdown,
)
from soaring_sim.studies.fig2.study import PHI_DEG
from soaring_sim.sweep.config import load_sweep_config

ROOT = Path(__file__).resolve().parents[3]
TABLE2_PENNYCUICK = {'VW_ref_mps': (2, 16, 2), 'z0_m': (0.5, 8, 0.5), 'V0_mps': (12, 20, 2),
                     'CL0': (0.5, 1.0, 0.25)}
"""Supplement Table 2, left half (min, max, d), typed from the paper."""


def _grid(lo: float, hi: float, d: float) -> np.ndarray:
    return lo + d * np.arange(1 + round((hi - lo) / d))


def test_the_readme_prints_the_table_of_readings() -> None:
    readme = (ROOT / 'README.md').read_text()
    match = re.search(r'<!-- readings:begin -->\n(.*?)<!-- readings:end -->', readme, re.S)
    assert match, 'README lacks the readings markers'
    assert match.group(1) == readings_markdown()
    assert len(READINGS) >= 10 and all(r.words and r.default and r.effect for r in READINGS)


def test_the_fig2_states_lie_on_the_paper_grid() -> None:
    for name, (lo, hi, d) in TABLE2_PENNYCUICK.items():
        assert np.allclose(TABLE2_PENNYCUICK_STATES[name], _grid(lo, hi, d))
        for species, state in FIG2_STATES.items():
            assert np.isclose(_grid(lo, hi, d), state[name]).any(), (species, name)


def test_the_grid_is_the_one_the_pennycuick_sweep_flies() -> None:
    sweep = load_sweep_config(ROOT / 'configs' / 'pennycuick.yaml')
    axes = {axis.name: axis.values() for axis in sweep.axes}
    for name, values in TABLE2_PENNYCUICK_STATES.items():
        assert np.allclose(axes[name], values)


def test_gamma0_is_level_flight_in_every_default() -> None:
    assert GAMMA0_DEG == 0.0
    assert ClimbConfig().gamma0_deg == 0.0
    for name in ('pennycuick.yaml', 'richardson.yaml'):
        assert load_sweep_config(ROOT / 'configs' / name).fixed['gamma0_deg'] == 0.0


def test_the_defaults_are_the_featured_fig2_climb() -> None:
    defaults = ClimbConfig()
    assert (defaults.species, defaults.objective, defaults.phi_deg) == ('WAN', 'edot', 10.0)
    assert {k: getattr(defaults, k) for k in FIG2_STATES['WAN']} == FIG2_STATES['WAN']
    assert 10.0 in FIG2_PHI_DEG and 0.0 in FIG2_PHI_DEG and PHI_DEG == FIG2_PHI_DEG


@pytest.mark.parametrize('species', ['WAN', 'BBA', 'GHA'])
def test_fig2_config_starts_each_species_from_its_state(species: str) -> None:
    config = fig2_config(species, 'wdot', 20.0)
    assert (config.species, config.objective, config.phi_deg) == (species, 'wdot', 20.0)
    assert {k: getattr(config, k) for k in FIG2_STATES[species]} == FIG2_STATES[species]


def test_fig2_state_follows_the_aliases_and_is_empty_elsewhere() -> None:
    assert fig2_state('WAN_a') == fig2_state('WAN(a)') == FIG2_STATES['WAN']
    assert fig2_state('WAN_b') == {} and fig2_state('no such bird') == {}
