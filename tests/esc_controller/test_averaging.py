"""The averaged law against the law flown: drift on a static map and behind a first-order lag,
the level term, and the demodulation that reads the gradient a dither sees."""

from __future__ import annotations

import math

import numpy as np
import pytest

from esc_controller.averaging import (
    averaged_lift_rate,
    demodulate,
    demodulated_in_phase,
    demodulation_step,
    dither_amplitude,
    dither_peak_rate,
    lag_in_phase_gain,
    level_offset,
    trajectory_in_phase,
)
from esc_controller.law import EscGains, lift_rate_command

OMEGA = 50.0
PERIOD_S = 2.0 * math.pi / OMEGA
STEPS_PER_PERIOD = 200
DT_S = PERIOD_S / STEPS_PER_PERIOD
C_STAR = 0.8
CURVATURE = 1.5
"""J(c) = -CURVATURE (c - C_STAR)^2: dJ/dc = -2 CURVATURE (c - C_STAR)."""


def _J(c: np.ndarray) -> np.ndarray:
    return -CURVATURE * (c - C_STAR) ** 2


def _fly(gains: EscGains, c0: float, periods: int, tau_s: float = 0.0) -> np.ndarray:
    """RK4 of dc/dt = law(t, J_seen), J_seen = J(c) or, with tau_s > 0, J(c) through the lag
    dJ_seen/dt = (J(c) - J_seen) / tau (started at J(c0)); rows (c, J_seen) per step."""
    def rate(t: float, s: np.ndarray) -> np.ndarray:
        seen = s[1] if tau_s > 0.0 else _J(s[0])
        lag = (_J(s[0]) - s[1]) / tau_s if tau_s > 0.0 else 0.0
        return np.array([float(lift_rate_command(t, seen, gains)), lag])

    s = np.array([c0, _J(np.float64(c0))])
    rows = [s]
    for k in range(periods * STEPS_PER_PERIOD):
        t = k * DT_S
        k1 = rate(t, s)
        k2 = rate(t + 0.5 * DT_S, s + 0.5 * DT_S * k1)
        k3 = rate(t + 0.5 * DT_S, s + 0.5 * DT_S * k2)
        k4 = rate(t + DT_S, s + DT_S * k3)
        s = s + (DT_S / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        rows.append(s)
    return np.array(rows)


def _decay_rate(c: np.ndarray, first: int, last: int) -> float:
    """The rate (1/s) at which the period-mean distance to C_STAR shrinks from period ``first``
    to period ``last``."""
    def distance(period: int) -> float:
        return abs(float(np.mean(c[(period - 1) * STEPS_PER_PERIOD:period * STEPS_PER_PERIOD]))
                   - C_STAR)
    return math.log(distance(first) / distance(last)) / ((last - first) * PERIOD_S)


@pytest.mark.parametrize(('a1', 'a2', 'c0'), [(1.0, 1.0, 0.2), (0.5, 2.0, 1.4), (2.0, 0.5, 0.3)])
def test_drift_on_a_static_map_is_the_averaged_prediction(a1: float, a2: float,
                                                          c0: float) -> None:
    """Averaged: dc/dt = (a1 a2 / 2) dJ/dc = -a1 a2 CURVATURE (c - c*), so the distance to c*
    decays at a1 a2 CURVATURE (hand value); the flown law matches within 5%."""
    c = _fly(EscGains(omega_radps=OMEGA, a1=a1, a2=a2), c0, periods=25)[:, 0]
    predicted = a1 * a2 * CURVATURE
    assert _decay_rate(c, 5, 25) == pytest.approx(predicted, rel=0.05)
    gradient = -2.0 * CURVATURE * (0.5 - C_STAR)
    assert float(averaged_lift_rate(gradient, a1, a2)) == pytest.approx(
        a1 * a2 * CURVATURE * (C_STAR - 0.5), rel=1e-12)


@pytest.mark.parametrize('omega_tau', [0.5, 1.0])
def test_drift_behind_a_first_order_lag_is_the_in_phase_share(omega_tau: float) -> None:
    """J seen through 1 / (1 + tau s): the dither sees Re H(j omega) = 1 / (1 + (omega tau)^2)
    of the gradient in phase (0.8 and 0.5 here), so the decay rate is that times
    a1 a2 CURVATURE; the flown law matches within 5%. (The averaging is first order in
    1 / sqrt(omega): at omega tau = 2, where only 0.2 is in phase, omega = 50 is 12% off and
    omega = 200 9%.)"""
    tau_s = omega_tau / OMEGA
    c = _fly(EscGains(omega_radps=OMEGA, a1=1.0, a2=1.0), 0.2, periods=60, tau_s=tau_s)[:, 0]
    share = 1.0 / (1.0 + omega_tau ** 2)
    assert _decay_rate(c, 10, 60) == pytest.approx(CURVATURE * share, rel=0.05)
    assert float(lag_in_phase_gain(OMEGA, tau_s)) == pytest.approx(share, rel=1e-12)


def test_level_term_offsets_the_mean_by_a1_J_over_sqrt_omega() -> None:
    """A constant J = 2 (no gradient): the J-weighted dither integrates to
    a1 J (1 - cos(omega t)) / sqrt(omega), mean a1 J / sqrt(omega) = 0.3 * 2 / 5 by hand; with the
    dither phase at 90 deg the mean offset is 0 (cos 90 deg)."""
    omega = 25.0
    t = np.arange(0.0, 10 * 2 * math.pi / omega, 1e-4)
    for phase_deg, expected in ((0.0, 0.3 * 2.0 / 5.0), (90.0, 0.0)):
        gains = EscGains(omega_radps=omega, a1=0.3, a2=0.0, dither_phase_deg=phase_deg)
        rate = lift_rate_command(t, 2.0, gains)
        c = np.concatenate([[0.0], np.cumsum(0.5 * (rate[1:] + rate[:-1]) * np.diff(t))])
        assert float(np.mean(c)) == pytest.approx(expected, abs=2e-4)
        assert float(level_offset(2.0, 0.3, omega, phase_deg)) == pytest.approx(expected,
                                                                                abs=1e-15)


def test_dither_amplitude_and_peak_rate_of_the_flown_dither() -> None:
    """The dither alone (a1 = 0) flown: C_L swings by a2 / sqrt(omega) at peak rate
    sqrt(omega) a2 (omega 9, a2 0.6: 0.2 and 1.8 by hand)."""
    gains = EscGains(omega_radps=9.0, a1=0.0, a2=0.6)
    t = np.arange(0.0, 2 * math.pi / 9.0, 1e-5)
    rate = lift_rate_command(t, 0.0, gains)
    c = np.concatenate([[0.0], np.cumsum(0.5 * (rate[1:] + rate[:-1]) * np.diff(t))])
    assert (c.max() - c.min()) / 2 == pytest.approx(0.2, rel=1e-6)
    assert np.abs(rate).max() == pytest.approx(1.8, rel=1e-9)
    assert float(dither_amplitude(9.0, 0.6)) == pytest.approx(0.2, rel=1e-15)
    assert float(dither_peak_rate(9.0, 0.6)) == pytest.approx(1.8, rel=1e-15)


def test_demodulate_recovers_in_phase_and_quadrature_parts() -> None:
    """y = 0.7 + 1.3 sin(wt + th) - 0.4 cos(wt + th) + a 5w harmonic, over 3.4 periods: the
    whole 3 periods give (1.3, -0.4); a level and a harmonic add nothing."""
    omega, phase_deg = 4.0, 30.0
    t = np.linspace(0.0, 3.4 * 2 * math.pi / omega, 20001)
    p = omega * t + math.radians(phase_deg)
    y = 0.7 + 1.3 * np.sin(p) - 0.4 * np.cos(p) + 0.2 * np.sin(5 * p)
    in_phase, quadrature = demodulate(t, y, omega, phase_deg)
    assert in_phase == pytest.approx(1.3, abs=1e-4)
    assert quadrature == pytest.approx(-0.4, abs=1e-4)


@pytest.mark.parametrize('phase_deg', [0.0, 135.0, 270.0])
def test_the_running_demodulation_recovers_the_in_phase_part_over_whole_periods(
        phase_deg: float) -> None:
    """J = 3 + 0.4 sin(wt + theta) - 0.7 cos(wt + theta) sampled every 1 ms for 3.3 periods:
    the running sums (the batch engines') over the 3 whole periods give I = 0.4 to the
    sampling's O(dt) (the level and the quadrature part average away over whole periods), and
    equal ``demodulate`` (trapezoids, a second implementation) to 1e-3."""
    omega, dt = 5.0, 1e-3
    t = np.arange(0.0, 3.3 * 2 * math.pi / omega, dt)
    phase = omega * t + math.radians(phase_deg)
    J = 3.0 + 0.4 * np.sin(phase) - 0.7 * np.cos(phase)
    seen = trajectory_in_phase(t, J, dt, omega, phase_deg)
    assert seen == pytest.approx(0.4, abs=0.02)
    assert seen == pytest.approx(demodulate(t, J, omega, phase_deg)[0], abs=1e-3 * 3.0)


def test_a_climb_shorter_than_a_period_is_demodulated_over_all_of_it() -> None:
    """0.3 of a period: no whole period, so 2 / T times the sum of J sin over every step (by
    hand, the rectangle rule the ESC's sampled command follows); a dropped (NaN) J is held at
    the last finite one, as the ESC holds it."""
    omega, dt = 2.0, 0.01
    t = np.arange(0.0, 0.3 * 2 * math.pi / omega, dt)
    J = 1.0 + t
    J[5] = math.nan
    held = J.copy()
    held[5] = held[4]
    by_hand = 2.0 / t[-1] * sum(held[k] * math.sin(omega * t[k]) * dt for k in range(len(t) - 1))
    assert trajectory_in_phase(t, J, dt, omega, 0.0) == pytest.approx(by_hand, rel=1e-12)


def test_the_running_sums_count_whole_periods_as_they_pass() -> None:
    """omega 2 pi rad/s (a 1 s period) stepped at 0.25 s: the sums at the ends of periods 1
    and 2 are kept with their times; half a period later the totals run on."""
    sums = (0.0, 0.0, 0.0, 0.0)
    t = np.arange(0.0, 2.75, 0.25)
    for k in range(len(t) - 1):
        sums = demodulation_step(sums, 1.0, t[k], t[k + 1], 0.25, 2 * math.pi, 90.0)
    total, whole, whole_s, periods = (float(v) for v in sums)
    assert (periods, whole_s) == (2.0, 2.0)
    # sin(2 pi t + 90 deg) = cos(2 pi t) at t = 0, .25, .5, .75 sums to 0 over a period
    assert whole == pytest.approx(0.0, abs=1e-12)
    assert total == pytest.approx(0.25 * (1.0 + 0.0), abs=1e-12)  # t = 2, 2.25 after them
    assert float(demodulated_in_phase(sums, 2.5)) == pytest.approx(0.0, abs=1e-12)
