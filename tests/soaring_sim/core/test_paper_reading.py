"""The reading of the paper: docs/paper-reading.md holds its table, the Fig. 2 set-up lies on
the paper's grid, and the defaults follow the reading."""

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
    PSI0_DEG,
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


def test_the_docs_page_prints_the_table_of_readings() -> None:
    page = (ROOT / 'docs' / 'paper-reading.md').read_text()
    match = re.search(r'<!-- readings:begin -->\n(.*?)<!-- readings:end -->', page, re.S)
    assert match, 'docs/paper-reading.md lacks the readings markers'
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


def test_every_default_climb_starts_in_level_flight() -> None:
    """The paper's initial conditions (C_L0, V_a0, z0, phi0, psi0, V_Wref) name no gamma0, read
    as level flight: the first state of the default climb and of each sweep's climbs has a
    flight path angle of 0 rad, so the bird starts with no climb rate (zdot = V sin(gamma))."""
    from soaring_sim.core.climb import initial_state
    from soaring_sim.core.model import GAMMA, VA
    configs = [ClimbConfig(), fig2_config('BBA', 'wdot', 5.0)]
    for name in ('pennycuick.yaml', 'richardson.yaml'):
        fixed = load_sweep_config(ROOT / 'configs' / name).fixed
        configs.append(ClimbConfig(**{k: v for k, v in fixed.items() if k == 'gamma0_deg'}))
    for config in configs:
        x0 = initial_state(config)
        assert x0[GAMMA] == 0.0 and x0[VA] * np.sin(x0[GAMMA]) == 0.0
    assert GAMMA0_DEG == ClimbConfig().gamma0_deg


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


def test_every_regime_lies_on_the_grids_and_the_default_is_the_climb_defaults() -> None:
    """Each regime's states lie on the Table 2 grid and its gains on the seeking study's log
    axes (omega 0.5 * sqrt(2)^k, a1 1e-3 * 2^k, a2 1e-2 * 2^k) or, for the dither-dominated one,
    on the earlier calibration grid; the default regime's gains are ClimbConfig's."""
    from soaring_sim.core.paper_reading import DEFAULT_REGIME, ESC_REGIMES, esc_regime
    defaults = ClimbConfig()
    assert esc_regime(DEFAULT_REGIME).gains == {
        'omega_radps': defaults.omega_radps, 'a1': defaults.a1, 'a2': defaults.a2}
    for regime in ESC_REGIMES.values():
        for species, state in regime.states.items():
            for name, value in state.items():
                assert np.isclose(_grid(*TABLE2_PENNYCUICK[name]), value).any(), (species, name)
    assert esc_regime('wdot-seeking') is esc_regime('wdot-level')  # its former name
    seeking = esc_regime('wdot-level').gains
    for name, (start, ratio) in {'omega_radps': (0.5, 2 ** 0.5), 'a1': (1e-3, 2.0),
                                 'a2': (1e-2, 2.0)}.items():
        steps = np.log(seeking[name] / start) / np.log(ratio)
        assert abs(steps - round(steps)) < 1e-6, name
    with pytest.raises(ValueError, match="unknown ESC regime 'loud'"):
        esc_regime('loud')


def test_fig2_config_takes_the_gains_and_state_of_its_regime() -> None:
    config = fig2_config('BBA', 'wdot', 15.0, regime='wdot-level')
    assert (config.omega_radps, config.a1, config.a2) == (2.0, 1.024, 0.32)
    assert (config.VW_ref_mps, config.z0_m, config.V0_mps, config.CL0) == (16.0, 2.0, 16.0, 1.0)
    assert fig2_config('BBA', regime='wdot-level', a1=0.0).a1 == 0.0  # overrides win
    assert fig2_state('WAN', 'wdot-level')['VW_ref_mps'] == 14.0


def test_the_fig2_climbs_start_straight_upwind_at_the_featured_roll() -> None:
    """The paper's windward climb heads straight upwind (psi0 = 90 deg, the wind toward -y),
    and its featured climb banks at phi = 10 deg."""
    config = fig2_config('WAN')
    assert (config.psi0_deg, config.phi_deg, PSI0_DEG) == (90.0, 10.0, 90.0)
