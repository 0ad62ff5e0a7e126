"""The periodic cycle of least wind: re-flown open loop, its energy, physics it must obey, and
bad input refused.

Tolerance of the re-flight: each periodic state back within 1e-3 of its own excursion over the
cycle (z: 2-2.5 cm of 20-24 m; V_a: 1.4-1.6 cm/s; C_L: 8e-4). The gap is Hermite-Simpson's
discretisation on 60 intervals, not the integrator's (the same at a 1 ms step) nor a wrong
cycle: measured 0.3-2.9e-4 of the excursion on these cycles, 8-16 times smaller on 120
intervals; the same controls flown in 2% less wind miss by several times the tolerance. (A
cycle that holds a state on its bound, such as GHA's 14.7 s loop at fixed C_L with phi on
80 deg, converges at second order and misses by 2e-3 on 60 intervals, 5e-4 on 120.)
"""

from __future__ import annotations

import dataclasses
import functools
import json
import math

import numpy as np
import pytest

from soaring_sim.core.model import (
    CL,
    G_MPS2,
    GAMMA,
    PHI,
    PSI,
    VA,
    X,
    Y,
    Z,
    energy_rate_mps,
    lift_drag_N,
)
from soaring_sim.optimal.cycle_ocp import best_fixed_CL_cycle, solve_least_wind_cycle
from soaring_sim.optimal.cycle_result import (
    CycleProblem,
    LeastWindCycle,
    replay_path,
    return_error,
)

RICHARDSON = {'z_ref_m': 10.0, 'h0_m': 0.03}
CASES = {
    'WAN S, Pennycuick (the defaults)': {'airframe': 'WAN'},
    'GHA loop, Richardson': {'airframe': 'GHA', 'heading_change_deg': 360.0, **RICHARDSON},
    'BBA S, C_L fixed at 1': {'airframe': 'BBA', 'CL_fixed': 1.0},
}
RETURN_TOLERANCE = 1e-3
"""Of each state's excursion over the cycle (module docstring)."""
ENERGY_TOLERANCE = 1e-3
"""Of the drag's work over the cycle: measured 1-5e-4 on these cycles."""
STATE_OF = {'z_m': Z, 'V_a_mps': VA, 'gamma_rad': GAMMA, 'phi_rad': PHI, 'C_L': CL,
            'psi_rad': PSI}


@functools.cache
def cycle(**settings: object) -> LeastWindCycle:
    solved = solve_least_wind_cycle(**settings)
    assert solved.success, solved.as_dict()
    return solved


@functools.cache
def flown(name: str) -> tuple[LeastWindCycle, np.ndarray, np.ndarray]:
    solved = cycle(**CASES[name])
    t, x = replay_path(solved)
    return solved, t, x


def relative_return_errors(solved: LeastWindCycle, end_state: np.ndarray) -> dict[str, float]:
    errors = return_error(solved, end_state)
    return {name: abs(error) / max(float(np.ptp(solved.states[:, STATE_OF[name]])), 1e-12)
            for name, error in errors.items()}


def energy_J(x: np.ndarray, m_kg: float) -> np.ndarray:
    """By hand: m g (z + V_a^2 / (2 g))."""
    return m_kg * G_MPS2 * (x[:, Z] + x[:, VA] ** 2 / (2.0 * G_MPS2))


@pytest.mark.parametrize('name', CASES)
def test_the_optimum_keeps_its_bounds_and_ends(name: str) -> None:
    solved = cycle(**CASES[name])
    p, x = solved.problem, solved.states
    assert solved.n.max() <= p.n_max + 1e-6 and x[:, Z].min() >= p.z_min_m - 1e-6
    assert x[:, VA].min() >= p.V_min_mps - 1e-6
    assert np.abs(x[:, PHI]).max() <= math.radians(p.phi_max_deg) + 1e-6
    assert p.CL_box[0] - 1e-6 <= x[:, CL].min() and x[:, CL].max() <= p.CL_box[1] + 1e-6
    np.testing.assert_allclose(x[0, [X, Y, PSI]], 0.0, atol=1e-9)
    np.testing.assert_allclose(x[-1, [Z, VA, GAMMA, PHI, CL]], x[0, [Z, VA, GAMMA, PHI, CL]],
                               atol=1e-7)
    assert x[-1, PSI] - x[0, PSI] == pytest.approx(math.radians(p.heading_change_deg), abs=1e-7)
    assert p.period_bounds_s[0] <= solved.period_s <= p.period_bounds_s[1]


@pytest.mark.parametrize('name', CASES)
def test_the_optimum_reflown_open_loop_returns_to_its_start(name: str) -> None:
    solved, _, x = flown(name)
    errors = relative_return_errors(solved, x[-1])
    assert max(errors.values()) < RETURN_TOLERANCE, errors


def test_the_return_tolerance_catches_a_cycle_flown_in_too_little_wind() -> None:
    solved, _, _ = flown('WAN S, Pennycuick (the defaults)')
    weaker = dataclasses.replace(solved, solution=dataclasses.replace(
        solved.solution, p=solved.solution.p * 0.98))
    t, x = replay_path(weaker)
    assert max(relative_return_errors(solved, x[-1]).values()) > 2 * RETURN_TOLERANCE
    E = energy_J(x, solved.problem.airframe.m_kg)
    _, drag_N = lift_drag_N(x.T, solved.problem.airframe)
    assert E[0] - E[-1] > 2 * ENERGY_TOLERANCE * np.trapezoid(drag_N * x[:, VA], t)


@pytest.mark.parametrize('name', CASES)
def test_the_wind_supplies_the_drag_work_and_the_energy_repeats(name: str) -> None:
    """Over the re-flown cycle (not the collocation): E(T) = E(0), and the wind's work (the
    shear term of eq. 7) equals the drag's, each within 1e-3 of the drag's work."""
    solved, t, x = flown(name)
    airframe = solved.problem.airframe
    mg = airframe.m_kg * G_MPS2
    _, drag_N = lift_drag_N(x.T, airframe)
    drag_work_J = np.trapezoid(drag_N * x[:, VA], t)
    windy = energy_rate_mps(x.T, airframe, solved.problem.wind(solved.VW_ref_mps))
    calm = energy_rate_mps(x.T, airframe, solved.problem.wind(0.0))
    wind_work_J = mg * np.trapezoid(windy - calm, t)
    E = energy_J(x, airframe.m_kg)
    assert abs(E[-1] - E[0]) < ENERGY_TOLERANCE * drag_work_J
    assert wind_work_J == pytest.approx(drag_work_J, rel=ENERGY_TOLERANCE)
    assert solved.E_J[-1] == pytest.approx(solved.E_J[0], abs=1e-6)
    assert solved.E_J[0] == pytest.approx(energy_J(solved.states[:1], airframe.m_kg)[0])


def test_the_two_wind_profiles_need_winds_in_the_ratio_of_their_logs() -> None:
    """Above h0 the model sees only the shear scale VW_ref / ln(z_ref / h0): one cycle, at
    winds in the ratio ln(10 / 0.03) / ln(31.5 / 1e-3) = 0.5609."""
    pennycuick, richardson = cycle(airframe='WAN'), cycle(airframe='WAN', **RICHARDSON)
    ratio = math.log(10.0 / 0.03) / math.log(31.5 / 1e-3)
    assert richardson.VW_ref_mps / pennycuick.VW_ref_mps == pytest.approx(ratio, rel=1e-4)
    assert richardson.period_s == pytest.approx(pennycuick.period_s, rel=1e-3)
    np.testing.assert_allclose(richardson.states[:, Z], pennycuick.states[:, Z], atol=1e-2)


def test_mirrored_loops_need_the_same_wind() -> None:
    """x -> -x, psi -> 180 deg - psi, phi -> -phi maps the model into itself and a left loop
    onto a right one (their grids differ in phase: discretisation apart, 2e-4)."""
    left = cycle(airframe='WAN', heading_change_deg=360.0)
    right = cycle(airframe='WAN', heading_change_deg=-360.0)
    assert left.VW_ref_mps == pytest.approx(right.VW_ref_mps, rel=2e-4)
    assert left.crosswind_m == pytest.approx(-right.crosswind_m, rel=1e-2)
    assert left.downwind_m == pytest.approx(right.downwind_m, rel=1e-2)


def test_holding_CL_cannot_need_less_wind_than_CL_free() -> None:
    """Every cycle at a fixed C_L is a cycle of the free problem."""
    free = cycle(airframe='WAN')
    at_one = cycle(airframe='WAN', CL_fixed=1.0)
    best = best_fixed_CL_cycle(airframe='WAN', guess_periods_s=(8.0,), CL_tolerance=0.02)
    assert free.VW_ref_mps <= best.VW_ref_mps <= at_one.VW_ref_mps + 1e-6
    assert free.VW_ref_mps < at_one.VW_ref_mps
    np.testing.assert_allclose(at_one.states[:, CL], 1.0, atol=1e-12)
    np.testing.assert_allclose(at_one.controls[:, 1], 0.0, atol=1e-12)
    assert 0.5 <= best.problem.CL_fixed <= 1.5


def test_a_wing_of_lower_aspect_ratio_needs_more_wind() -> None:
    """WAN_b loads its wing as WAN_a does (140.1 and 140.2 N/m^2) on an aspect ratio of 12.56
    instead of 15: more induced drag at every state, so more wind."""
    assert cycle(airframe='WAN_b').VW_ref_mps > cycle(airframe='WAN').VW_ref_mps


def test_the_figures_are_the_trajectory_s() -> None:
    solved = cycle(airframe='WAN')
    row = json.loads(json.dumps(solved.as_dict()))
    rows = solved.rows()
    assert row['VW_ref_mps'] == solved.VW_ref_mps and row['species'] == 'WAN_a'
    assert row['z_min_m'] == pytest.approx(1.0, abs=1e-6)  # the lower turn skims the floor
    assert row['E_end_J'] == pytest.approx(row['E_start_J'], abs=1e-6)
    assert len(rows) == 2 * solved.problem.n_intervals + 1
    assert rows[-1]['x'] == pytest.approx(row['crosswind_m'])
    assert rows[-1]['y'] == pytest.approx(-row['downwind_m'])
    assert rows[7]['E_J'] == pytest.approx(
        energy_J(np.array([[rows[7][k] for k in ('x', 'y', 'z', 'V_a', 'gamma', 'psi', 'phi',
                                                 'C_L')]]), solved.problem.airframe.m_kg)[0])


@pytest.mark.parametrize(('settings', 'message'), [
    ({'z_min_m': 5e-4}, r'z_min_m \(0.0005\) must be above h0_m \(0.001\)'),
    ({'z_min_m': 0.02, **RICHARDSON}, r'z_min_m \(0.02\) must be above h0_m \(0.03\)'),
    ({'CL_fixed': 1.6}, r'CL_fixed \(1.6\) must be > 0 and within CL_bounds'),
    ({'CL_fixed': 0.0}, r'CL_fixed \(0.0\) must be > 0'),
    ({'CL_bounds': (1.0, 1.0)}, 'CL_bounds must satisfy lower < upper'),
    ({'heading_change_deg': 180.0}, 'heading_change_deg must be one of'),
    ({'n_max': 0.0}, 'n_max must be finite and > 0'),
    ({'h0_m': 40.0}, r'z_ref_m \(31.5\) must be above h0_m \(40.0\)'),
    ({'phi_max_deg': 90.0}, r'phi_max_deg must lie in \(0, 90\)'),
    ({'period_bounds_s': (10.0, 5.0)}, 'period_bounds_s must satisfy'),
    ({'roll_rate_max_degps': math.nan}, 'roll_rate_max_degps must be finite'),
    ({'n_intervals': 2}, 'n_intervals must be >= 4'),
    ({'airframe': 'ALBATROSS'}, "unknown species 'ALBATROSS'"),
    ({'guess_periods_s': ()}, 'no guess: guess_periods_s is empty'),
])
def test_bad_settings_are_refused_in_one_line(settings: dict, message: str) -> None:
    with pytest.raises(ValueError, match=message) as refused:
        solve_least_wind_cycle(**settings)
    assert '\n' not in str(refused.value)


def test_a_bad_replay_step_is_refused() -> None:
    with pytest.raises(ValueError, match='dt_s must be finite and > 0'):
        replay_path(cycle(airframe='WAN'), dt_s=0.0)
    with pytest.raises(ValueError, match='CL_fixed'):
        CycleProblem(airframe=cycle(airframe='WAN').problem.airframe, CL_fixed=-1.0)
