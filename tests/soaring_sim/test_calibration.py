"""The calibration: Fig. 2 misfit, the seeded search, refinement and sensitivity sweeps."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from soaring_sim.calibration import (
    SEARCH_BOUNDS,
    _from_unit,
    _unit,
    fig2_errors,
    fig2_misfit,
    random_search,
    sample_settings,
    sensitivity,
)
from soaring_sim.config import ClimbConfig


def _rows(scale: float, t_f_s: float = 3.26) -> list[dict[str, object]]:
    """Rows whose gains span each species' published range times ``scale``."""
    paper = {'WAN': (58.0, 107.0), 'BBA': (34.0, 50.0), 'GHA': (35.0, 51.0)}
    rows = []
    for species, (lo, hi) in paper.items():
        for objective in ('edot', 'wdot'):
            for phi, gain in ((0.0, hi), (10.0, (lo + hi) / 2), (20.0, lo)):
                rows.append({'species': species, 'objective': objective, 'phi_deg': phi,
                             't_f_s': t_f_s, 'delta_E_J': gain * scale, 'CL_min': 0.5,
                             'CL_max': 1.4, 'n_max': 2.0, 'across_wind_m': phi,
                             'upwind_m': 30.0, 'end_reason': 'climb_end'})
    return rows


def test_misfit_is_below_the_met_threshold_only_when_every_target_is_met() -> None:
    assert max(fig2_errors(_rows(1.0))) <= 1.0
    assert fig2_misfit(_rows(1.0)) < 1.1
    assert fig2_misfit(_rows(1.3)) > 1.1          # every gain 30% high: range target missed
    assert fig2_misfit(_rows(1.0, t_f_s=2.0)) > 1.1  # WAN climb 39% short


def test_unit_coordinates_round_trip_within_the_bounds() -> None:
    for name, (lo, hi) in SEARCH_BOUNDS.items():
        for value in (lo, (lo + hi) / 2, hi):
            assert _from_unit(name, _unit(name, value)) == pytest.approx(value)
        assert _unit(name, lo) == pytest.approx(0.0) and _unit(name, hi) == pytest.approx(1.0)


def test_search_draws_are_seeded_and_inside_the_bounds() -> None:
    a = sample_settings(np.random.default_rng(7), 50)
    b = sample_settings(np.random.default_rng(7), 50)
    assert a == b
    for settings in a:
        for name, value in settings.items():
            lo, hi = SEARCH_BOUNDS[name]
            assert lo <= value <= hi


def test_random_search_ranks_the_defaults_among_its_candidates() -> None:
    ranked = random_search(ClimbConfig(), count=1, seed=3, workers=1)
    assert len(ranked) == 2
    assert ranked[0].misfit <= ranked[1].misfit
    defaults = {name: float(getattr(ClimbConfig(), name)) for name in SEARCH_BOUNDS}
    assert defaults in [c.settings for c in ranked]


def test_sensitivity_flies_each_value_for_each_species_and_objective() -> None:
    base = dataclasses.replace(ClimbConfig(), dt_s=0.01)
    gains = sensitivity(base, 'a2', [0.05, 0.2], species=['BBA'])
    assert set(gains) == {('BBA', 'edot'), ('BBA', 'wdot')}
    assert all(len(series) == 2 and all(g > 0 for g in series) for series in gains.values())
