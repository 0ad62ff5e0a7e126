"""The cycle-ESC study's numbers against flights set up by hand and flown in process (the
in-process loop, not the batch engine the study flies), and its small rules on hand-made
cases."""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest

from soaring_sim.core.config import config_from_mapping
from soaring_sim.core.flights import fly_flights
from soaring_sim.core.loop import fly_point_mass
from soaring_sim.studies.cycle_esc.study import (
    GridMap,
    Plan,
    adaptation,
    closure,
    cycles_to,
    poor_starts,
)

HAND = {'flight': 'cycles', 'species': 'WAN', 'VW_ref_mps': 15.0, 'z_floor_m': 1.0,
        'z0_m': 1.6, 'V0_mps': 20.0, 'psi0_deg': 0.0, 'phi_deg': 0.0, 'a1': 0.0, 'a2': 0.0,
        't_max_s': 60.0, 'dt_s': 0.01}
"""soaring soar's flight, typed here: C_L held, 60 s at dt 10 ms."""


def test_closure_and_cycles_to_the_target_on_a_hand_made_curve() -> None:
    E = np.array([100.0, 120.0, 190.0, 185.0, 200.0, 195.0])
    c = closure(E, 100.0, 200.0)
    np.testing.assert_allclose(c, [0.0, 0.2, 0.9, 0.85, 1.0, 0.95])
    assert cycles_to(c) == 4  # 0.85 at cycle 3 breaks the first run
    assert cycles_to(np.array([0.95, 0.5])) is None  # ends below
    assert cycles_to(np.array([0.95, 0.99])) == 0


def test_poor_starts_are_the_edges_of_the_range_that_sustains() -> None:
    nan = math.nan
    grid = GridMap(CL_axis=(1.1, 1.3, 1.5), bank_axis_deg=(55.0, 65.0, 75.0),
                   energy_J=np.array([[nan, 2100.0, 2000.0],
                                      [1800.0, 1900.0, 1850.0],
                                      [1600.0, 1700.0, 1650.0]]))
    assert grid.best == (1.1, 65.0, 2100.0)
    # C_L: only the upper edge (1.1 is the best); bank at C_L 1.1: 75 (55 does not sustain);
    # the corners of the highest C_L row
    assert poor_starts(grid) == [(1.5, 65.0), (1.1, 75.0), (1.5, 55.0), (1.5, 75.0)]
    assert grid.gradient_sign(1.3, 65.0) == (-1.0, 1.0)


@pytest.fixture(scope='module')
def study_rows() -> tuple[Plan, list[dict]]:
    nan = math.nan
    grid = GridMap(CL_axis=(1.3, 1.5), bank_axis_deg=(65.0, 70.0),
                   energy_J=np.array([[2000.0, 1990.0], [1700.0, nan]]))
    plan = Plan(species=('WAN',), horizon_s=60.0, dt_s=0.01, phases_deg=(90.0,))
    return plan, adaptation(plan, 'WAN', grid, fly_flights)


def settled(trajectory) -> float:
    """The mean energy at the last ten cycle starts, by hand from the trajectory."""
    cycle = trajectory.guidance['cycle']
    starts = np.flatnonzero(np.r_[True, np.diff(cycle) != 0])
    return float(np.mean(trajectory.column('E')[starts][-10:]))


def energy_at_cycle_starts(trajectory) -> np.ndarray:
    cycle = trajectory.guidance['cycle']
    return trajectory.column('E')[np.flatnonzero(np.r_[True, np.diff(cycle) != 0])]


def test_the_ablation_columns_equal_flights_set_by_hand(study_rows) -> None:
    plan, rows = study_rows
    row = next(r for r in rows if (r['start_CL'], r['start_bank_deg']) == (1.5, 65.0))
    held = fly_point_mass(config_from_mapping(HAND | {'CL0': 1.5, 'top_bank_deg': 65.0}))
    best = fly_point_mass(config_from_mapping(HAND | {'CL0': 1.3, 'top_bank_deg': 65.0}))
    seeking = {'cycle_esc': 'CL0+top_bank', 'cycle_esc_phase_deg': 90.0, 'CL0': 1.5,
               'top_bank_deg': 65.0}
    esc = fly_point_mass(config_from_mapping(HAND | seeking))
    alone = fly_point_mass(config_from_mapping(HAND | seeking | {
        'cycle_esc_CL_gain': 0.0, 'cycle_esc_bank_gain_deg': 0.0}))
    assert row['E_start_held_J'] == pytest.approx(settled(held), rel=1e-9)
    # E_best is the grid's (typed above), the best held flight's own curve is the deficit's
    E, E_alone = energy_at_cycle_starts(esc), energy_at_cycle_starts(alone)
    np.testing.assert_allclose(row['energy_J'], E, rtol=1e-9)
    at = min(30, len(E) - 1)
    assert row['feedback_share'] == pytest.approx(
        (E[at] - E_alone[at]) / (2000.0 - settled(held)), rel=1e-9)
    deficit = energy_at_cycle_starts(best)[:at + 1] - E[:at + 1]
    assert row['energy_lost_learning_J'] == pytest.approx(float(np.sum(deficit)), rel=1e-9)
    # the seeker moved: its C_L estimate left the start after the hold
    assert row['CL_hat'][0] == pytest.approx(1.46) and row['CL_hat'][-1] != row['CL_hat'][0]


def test_a_setting_the_study_owns_is_refused_in_one_line() -> None:
    result = subprocess.run([sys.executable, '-m', 'soaring_sim.studies.cycle_esc.command',
                             '--set', 'CL0=1.2', '--no-dask'], capture_output=True, text=True,
                            timeout=60)
    assert result.returncode == 2
    assert result.stderr.strip().count('\n') == 0 and 'CL0' in result.stderr
