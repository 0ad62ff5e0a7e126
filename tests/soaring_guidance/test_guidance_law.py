"""The guidance law's phase switches and banks on hand-worked states (every number worked out
here from the law's written rules, not taken from its code)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from soaring_guidance.law import (
    CLIMB,
    DESCENT,
    LOWER,
    UPPER,
    Guide,
    default_settings,
    guidance_params,
    guidance_step,
    initial_guidance,
)

G = 9.81
D = math.radians


def params(**changes):
    settings = default_settings() | {
        'pullup_heading_deg': 18.0, 'pullup_bank_deg': 39.0, 'lower_turn_height_m': 1.25,
        'level_height_m': 4.0, 'top_height_m': 13.0, 'top_bank_deg': 70.0,
        'gamma_gain_per_s': 2.3, 'skim_time_s': 1.0, 'roll_gain_per_s': 9.0,
        'pullout_lead_s': 1.4, 'pullout_arc_share': 1.2, 'upper_turn_max_deg': 150.0} | changes
    return guidance_params(settings, phi_max_deg=75.0, roll_rate_max_degps=90.0)


def step(memory, *, psi_deg, phi_deg, z, V, gamma_deg, n, t=0.0, p=None):
    """One step on floats; (memory, u_phi, target, new_cycle) as floats."""
    p = p or params()
    out, u, target, new = guidance_step(memory, D(psi_deg), D(phi_deg), z, V, D(gamma_deg), n,
                                        t, p)
    return tuple(float(v) for v in out), float(u), float(target), float(new)


def memory(phase, *, cycle=0.0, low=1.0, psi_start_deg=0.0, turn_target_deg=0.0):
    return (float(phase), cycle, low, D(psi_start_deg), D(turn_target_deg))


def test_a_flight_begins_with_a_lower_turn_toward_the_pullup_heading() -> None:
    m = tuple(float(v) for v in initial_guidance(D(0.0), params()))
    assert m[0] == LOWER and m[1] == 0.0 and m[2] == 1.0
    assert m[4] == pytest.approx(D(18.0))  # 18 deg to turn, toward the wind
    past = tuple(float(v) for v in initial_guidance(D(30.0), params()))
    assert past[4] == 0.0  # 12 deg past it: done at once (no turn of 348 deg)


def test_the_skim_banks_for_level_flight_and_the_roll_rate_tracks_it() -> None:
    # at the skim height, level: gamma_target = 0, cos(bank) = cos(0) / n = 1 / 2.2
    m, u, target, new = step(memory(LOWER, turn_target_deg=18.0), psi_deg=10.0, phi_deg=60.0,
                             z=1.25, V=20.0, gamma_deg=0.0, n=2.2)
    bank = math.acos(1.0 / 2.2)
    assert m[0] == LOWER and new == 0.0
    assert target == pytest.approx(bank, rel=1e-12)  # 62.96 deg, turning toward the wind (+)
    assert u == pytest.approx(9.0 * (bank - D(60.0)), rel=1e-12)  # 0.465 rad/s, under 90 deg/s


def test_the_lower_turn_ends_at_its_heading_once_the_descent_is_arrested() -> None:
    start = memory(LOWER, turn_target_deg=18.0)
    still = step(start, psi_deg=18.5, phi_deg=60.0, z=1.25, V=20.0, gamma_deg=-3.0, n=2.2)
    assert still[0][0] == LOWER and still[3] == 0.0  # sinking at 3 deg: not yet
    m, _, target, new = step(start, psi_deg=18.5, phi_deg=60.0, z=1.25, V=20.0,
                             gamma_deg=-1.0, n=2.2)
    assert m[0] == CLIMB and new == 1.0 and m[1] == 1.0  # a new cycle
    assert target == pytest.approx(D(39.0))  # the climb rolls out from 39 deg at the skim


def test_the_climb_rolls_out_with_height_and_the_upper_turn_banks_the_other_way() -> None:
    climb = memory(CLIMB, cycle=1.0)
    half = step(climb, psi_deg=40.0, phi_deg=20.0, z=(1.25 + 4.0) / 2, V=19.0, gamma_deg=20.0,
                n=2.0)
    assert half[0][0] == CLIMB and half[2] == pytest.approx(D(19.5))  # half of 39 deg
    level = step(climb, psi_deg=60.0, phi_deg=0.0, z=4.0, V=18.0, gamma_deg=25.0, n=1.8)
    assert level[0][0] == UPPER and level[2] == pytest.approx(0.0, abs=1e-15)
    assert level[0][3] == pytest.approx(D(60.0))  # the upper turn's start heading
    up = step(level[0], psi_deg=55.0, phi_deg=-20.0, z=8.5, V=15.0, gamma_deg=30.0, n=1.2)
    assert up[0][0] == UPPER and up[2] == pytest.approx(-D(35.0))  # half of 70, away (-)
    top = step(level[0], psi_deg=30.0, phi_deg=-60.0, z=20.0, V=9.0, gamma_deg=0.0, n=0.4)
    assert top[2] == pytest.approx(-D(70.0))  # above the top height: 70 deg


def test_the_upper_turn_ends_below_the_level_height_or_after_its_largest_turn() -> None:
    upper = memory(UPPER, cycle=1.0, psi_start_deg=60.0)
    # 3.9 m, sinking at 2 deg, 15 m/s, n 1: its height in 1.4 s, 3.9 + 1.4 * 15 sin(-2 deg),
    # is 3.17 m, and the lift is no more than 0.2 above cos(gamma): no arc; above 1.25 m
    m, _, target, _ = step(upper, psi_deg=-40.0, phi_deg=-10.0, z=3.9, V=15.0,
                           gamma_deg=-2.0, n=1.0)
    assert m[0] == DESCENT
    assert target == pytest.approx(D(39.0) * (1.0 - (3.9 - 1.25) / (4.0 - 1.25)))  # +1.42 deg
    circled = step(upper, psi_deg=60.0 - 151.0, phi_deg=-70.0, z=10.0, V=12.0, gamma_deg=5.0,
                   n=0.8)
    assert circled[0][0] == DESCENT  # turned 151 deg > 150: no circling aloft
    kept = step(upper, psi_deg=60.0 - 149.0, phi_deg=-70.0, z=10.0, V=12.0, gamma_deg=5.0,
                n=0.8)
    assert kept[0][0] == UPPER


def test_the_pullout_begins_when_its_arc_would_reach_the_skim_height() -> None:
    upper = memory(UPPER, cycle=1.0, psi_start_deg=60.0)
    # 15 m, V 18, gamma -30 deg, n 1.5: in 1.4 s at dz/dt = -9 m/s it is at 2.4 m, and a
    # wings-level arc of radius 18^2 / (g (1.5 - cos 30 deg)) loses 18^2 (1 - cos 30 deg) /
    # (g (1.5 - cos 30 deg)) = 6.98 m, 1.2 times that 8.38 m: 2.4 - 8.38 <= 1.25, pull out
    arc = 18.0 ** 2 * (1 - math.cos(D(30.0))) / (G * (1.5 - math.cos(D(30.0))))
    assert arc == pytest.approx(6.979, abs=1e-3)
    m, _, _, new = step(upper, psi_deg=-60.0, phi_deg=-40.0, z=15.0, V=18.0, gamma_deg=-30.0,
                        n=1.5)
    assert m[0] == LOWER and new == 0.0
    assert m[3] == pytest.approx(D(-60.0)) and m[4] == pytest.approx(D(78.0))  # to +18 deg
    no_arc = step(upper, psi_deg=-60.0, phi_deg=-40.0, z=15.0, V=18.0, gamma_deg=-30.0, n=1.5,
                  p=params(pullout_arc_share=0.0))
    assert no_arc[0][0] == UPPER  # 2.4 m > 1.25 m without the arc


def test_loitering_flips_the_sense_each_cycle_and_mirrors_the_pullup_heading() -> None:
    p = params(shape='loitering')
    m, _, _, new = step(memory(LOWER, turn_target_deg=18.0), psi_deg=18.5, phi_deg=60.0,
                        z=1.25, V=20.0, gamma_deg=0.0, n=2.2, p=p)
    assert new == 1.0 and m[2] == -1.0  # the next cycle turns the other way
    # its lower turn (sense -1) ends at 180 - 18 = 162 deg: from 200 deg, 38 deg to turn
    m2, _, _, _ = step((float(DESCENT), 1.0, -1.0, 0.0, 0.0), psi_deg=200.0, phi_deg=-20.0,
                       z=1.3, V=20.0, gamma_deg=-10.0, n=2.0, p=p)
    assert m2[0] == LOWER and m2[4] == pytest.approx(D(38.0))


def test_the_held_schedule_banks_by_the_clock() -> None:
    p = params(schedule_period_s=8.0, schedule_bank_c0_deg=5.0, schedule_bank_c1_deg=40.0,
               schedule_bank_s2_deg=-10.0)
    t = 3.0  # 5 + 40 cos(2 pi 3/8) - 10 sin(4 pi 3/8)
    expected = D(5.0 + 40.0 * math.cos(2 * math.pi * t / 8) - 10.0 * math.sin(4 * math.pi * t / 8))
    _, _, target, _ = step(memory(CLIMB, cycle=1.0), psi_deg=40.0, phi_deg=0.0, z=3.0, V=19.0,
                           gamma_deg=15.0, n=2.0, t=t, p=p)
    assert target == pytest.approx(expected, rel=1e-12)


def test_the_bank_and_roll_rate_stay_within_the_vehicles_limits() -> None:
    p = params(top_bank_deg=89.0)
    _, u, target, _ = step(memory(UPPER, psi_start_deg=60.0), psi_deg=50.0, phi_deg=70.0, z=20.0,
                           V=9.0, gamma_deg=0.0, n=0.4, p=p)
    assert target == pytest.approx(-D(75.0))  # the vehicle's 75 deg, not 89
    assert u == pytest.approx(-D(90.0))  # 9 (-75 - 70) deg/s is beyond 90 deg/s


def test_one_state_at_a_time_the_guide_flies_the_law_on_arrays() -> None:
    """Guide (the law on Python floats) and guidance_step on arrays agree step for step."""
    p = params()
    rng = np.random.default_rng(3)
    n_states = 400
    psi = np.cumsum(rng.normal(0.0, 0.05, n_states))
    z = 1.25 + 10.0 * (1.0 + np.sin(np.linspace(0.0, 12.0, n_states)))
    gamma = np.gradient(z) * 0.3
    guide = Guide(p, float(psi[0]))
    m = initial_guidance(np.array([psi[0]]), p)
    for k in range(n_states):
        u, target = guide.command(0.01 * k, psi[k], 0.1, z[k], 18.0, gamma[k], 1.5)
        m, u_arr, t_arr, _ = guidance_step(m, np.array([psi[k]]), np.array([0.1]),
                                           np.array([z[k]]), np.array([18.0]),
                                           np.array([gamma[k]]), np.array([1.5]), 0.01 * k, p)
        assert (u, target, guide.phase) == (float(u_arr[0]), float(t_arr[0]), int(m[0][0]))
