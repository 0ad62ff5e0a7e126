"""The cycle-scale ESC on maps whose answer is known: a quadratic of known maximum, against the
averaged recursion worked out by hand (the washout's in-phase gain at the perturbation's
frequency included), at every phase and with a constant added to J."""

from __future__ import annotations

import cmath
import math

import numpy as np
import pytest

from soaring_guidance.cycle_esc import (
    CYCLE_ESC_SETTINGS,
    CYCLE_ESC_STATE,
    CycleSeeker,
    cycle_esc_params,
    cycle_esc_step,
    initial_cycle_esc,
    lift_rate_to_target,
)

THETA_STAR, CURVATURE = 1.05, 400.0
"""The static map J(C_L) = -CURVATURE (C_L - THETA_STAR)^2 (J/kg a cycle)."""


def settings(**over: object) -> dict[str, object]:
    return {name: s.default for name, s in CYCLE_ESC_SETTINGS.items()} | {
        'cycle_esc': 'CL0'} | over


def fly_static_map(p, CL0: float, cycles: int, offset: float = 0.0) -> list[float]:
    """The C_L estimate after each cycle on the static map (each cycle gains J(C_L flown))."""
    memory = initial_cycle_esc(CL0, 1.0, 0.0, p)
    e, t = 0.0, 0.0
    hats = []
    for _ in range(cycles):
        CL = memory[CYCLE_ESC_STATE.index('CL')]
        e += -CURVATURE * (CL - THETA_STAR) ** 2 + offset
        t += 7.0
        memory = cycle_esc_step(memory, e, t, 1.0, p)
        hats.append(float(memory[CYCLE_ESC_STATE.index('CL_hat')]))
    return hats


def averaged_rate(gain: float, amplitude: float, period: float, washout: float) -> float:
    """The averaged recursion by hand: the estimate's error shrinks each cycle by the share
    gain amplitude Re(H) CURVATURE, H the washout's transfer (1 - z^-1) / (1 - (1 - h) z^-1)
    at z = exp(i 2 pi / period) (the demodulated in-phase part of a perturbation a sin(w k):
    a Re(H) / 2 of J' per cycle, and J' = -2 CURVATURE (theta - THETA_STAR))."""
    z_inv = cmath.exp(-2j * math.pi / period)
    in_phase = ((1.0 - z_inv) / (1.0 - (1.0 - washout) * z_inv)).real
    return gain * amplitude * in_phase * CURVATURE


@pytest.mark.parametrize('phase_deg', [0.0, 45.0, 90.0, 135.0, 180.0, 225.0, 270.0, 315.0])
def test_the_drift_on_a_static_map_is_the_averaged_one_at_every_phase(phase_deg: float) -> None:
    gain, amplitude, period, washout = 0.002, 0.02, 4.0, 0.5
    p = cycle_esc_params(settings(cycle_esc_CL_gain=gain, cycle_esc_CL_amplitude=amplitude,
                                  cycle_esc_CL_period_cycles=period, cycle_esc_washout=washout,
                                  cycle_esc_phase_deg=phase_deg),
                         CL_min=0.0, CL_max=1.5, phi_max_deg=75.0)
    start, cycles = 1.4, 90
    flown = np.array(fly_static_map(p, start, cycles)) - THETA_STAR
    # the error's shrink per cycle over twenty whole periods (after the start's transient);
    # averaging holds as the gain goes to 0: at this gain the phases' spread is 4%
    measured = 1.0 - (flown[89] / flown[9]) ** (1.0 / 80.0)
    expected = averaged_rate(gain, amplitude, period, washout)
    assert abs(measured - expected) <= 0.05 * expected, (measured, expected)
    assert abs(flown[-1]) < 0.25 * abs(start - THETA_STAR)  # it seeks the maximum


def test_a_constant_added_to_J_changes_nothing() -> None:
    p = cycle_esc_params(settings(), CL_min=0.0, CL_max=1.5, phi_max_deg=75.0)
    plain = fly_static_map(p, 0.8, 30)
    offset = fly_static_map(p, 0.8, 30, offset=250.0)
    np.testing.assert_allclose(offset, plain, rtol=0, atol=1e-9)


def test_the_estimates_stay_inside_their_bounds() -> None:
    p = cycle_esc_params(settings(cycle_esc_CL_gain=1.0), CL_min=1.0, CL_max=1.5,
                         phi_max_deg=75.0)
    hats = fly_static_map(p, 1.2, 30)
    assert min(hats) >= 1.0 + 0.03 - 1e-12 and max(hats) <= 1.5 - 0.03 + 1e-12


def test_the_one_state_seeker_equals_the_array_law() -> None:
    """CycleSeeker (the node's) and cycle_esc_step on arrays (the batch engine's) agree."""
    p = cycle_esc_params(settings(cycle_esc='CL0+top_bank', cycle_esc_phase_deg=90.0),
                         CL_min=0.0, CL_max=1.5, phi_max_deg=75.0)
    seeker = CycleSeeker(p, 1.3, math.radians(70.0), 9.81 * 1.6 + 200.0)
    memory = initial_cycle_esc(np.array([1.3]), np.array([math.radians(70.0)]),
                               np.array([9.81 * 1.6 + 200.0]), p)
    rng = np.random.default_rng(4)
    for k in range(20):
        z, V = 1.6 + rng.uniform(0, 1), 20.0 + rng.uniform(-2, 2)
        seeker.observe(7.0 * (k + 1), z, V, True)
        memory = cycle_esc_step(memory, np.array([9.81 * z + 0.5 * V * V]),
                                np.array([7.0 * (k + 1)]), np.array([1.0]), p)
    assert seeker.CL == float(memory[CYCLE_ESC_STATE.index('CL')][0])
    assert seeker.top_bank_rad == float(memory[CYCLE_ESC_STATE.index('bank')][0])


def test_the_held_C_L_is_tracked_within_the_rate_limit() -> None:
    p = cycle_esc_params(settings(), CL_min=0.0, CL_max=1.5, phi_max_deg=75.0)
    assert lift_rate_to_target(1.2, 1.1, p) == pytest.approx(0.5)  # 5/s x 0.1 = 0.5, at limit
    assert lift_rate_to_target(1.2, 1.19, p) == pytest.approx(0.05)
    off = cycle_esc_params(settings(cycle_esc='top_bank'), CL_min=0.0, CL_max=1.5,
                           phi_max_deg=75.0)
    assert lift_rate_to_target(1.2, 1.1, off) == 0.0


def test_an_amplitude_wider_than_the_range_is_refused() -> None:
    with pytest.raises(ValueError, match='cycle_esc_CL_amplitude'):
        cycle_esc_params(settings(cycle_esc_CL_amplitude=0.3), CL_min=1.0, CL_max=1.5,
                         phi_max_deg=75.0)
