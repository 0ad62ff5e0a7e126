"""ESC law of eq. (8)-(9): gain checks, the dither order that maximises, batch/scalar agreement."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import pytest

from esc_controller.law import (
    EscGains,
    FloatArray,
    LiftRateController,
    dither_pair,
    lift_rate_command,
)

OMEGA = 50.0
GAINS = EscGains(omega_radps=OMEGA, a1=1.0, a2=1.0)
C_STAR = 0.8
PERIOD_S = 2.0 * math.pi / OMEGA
STEPS_PER_PERIOD = 100
DT_S = PERIOD_S / STEPS_PER_PERIOD

Rate = Callable[[float, FloatArray], FloatArray]


def _integrate(rate: Rate, c0: list[float], periods: int) -> FloatArray:
    """RK4 of dc/dt = rate(t, c) over whole dither periods; rows are the samples, (n+1, len(c0))."""
    c = np.array(c0, dtype=np.float64)
    out = [c]
    for k in range(periods * STEPS_PER_PERIOD):
        t = k * DT_S
        k1 = rate(t, c)
        k2 = rate(t + 0.5 * DT_S, c + 0.5 * DT_S * k1)
        k3 = rate(t + 0.5 * DT_S, c + 0.5 * DT_S * k2)
        k4 = rate(t + DT_S, c + DT_S * k3)
        c = c + (DT_S / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        out.append(c)
    return np.array(out)


def _mean_over_last_periods(c: FloatArray, periods: int) -> FloatArray:
    """Average of each column over the last whole dither periods (dither averages out)."""
    return np.mean(c[-periods * STEPS_PER_PERIOD :], axis=0)


def _concave(c: FloatArray) -> FloatArray:
    return -((c - C_STAR) ** 2)


def _convex(c: FloatArray) -> FloatArray:
    return (c - C_STAR) ** 2


@pytest.mark.parametrize(('name', 'bad', 'need'), [
    *((name, bad, '> 0') for name in ('omega_radps',) for bad in (0.0, -1.0)),
    *((name, -1.0, '>= 0') for name in ('a1', 'a2')),
    ('dither_phase_deg', 400.0, r'in \[-360, 360\]'),
    *((name, bad, '') for name in ('omega_radps', 'a1', 'a2', 'dither_phase_deg')
      for bad in (math.nan, math.inf)),
])
def test_gains_refuse_out_of_range_or_non_finite(name: str, bad: float, need: str) -> None:
    """omega must be positive, a1 and a2 at least 0, the phase within a turn either way, all
    finite; the error names the gain and what it must be."""
    values = {'omega_radps': 20.0, 'a1': 1.0, 'a2': 0.1} | {name: bad}
    with pytest.raises(ValueError, match=rf'ESC gain {name} must be finite and {need}'):
        EscGains(**values)


def test_a1_zero_is_the_dither_alone_and_a2_zero_holds_C_L() -> None:
    """a1 = 0 leaves sqrt(omega) a2 cos(omega t) whatever J; a1 = a2 = 0 commands nothing."""
    t = np.linspace(0.0, 1.0, 7)
    dither = lift_rate_command(t, 5.0, EscGains(omega_radps=4.0, a1=0.0, a2=0.5))
    np.testing.assert_allclose(dither, 2.0 * 0.5 * np.cos(4.0 * t), rtol=1e-15)
    assert not np.any(lift_rate_command(t, 5.0, EscGains(omega_radps=4.0, a1=0.0, a2=0.0)))


def test_dither_phase_shifts_both_dithers() -> None:
    """A phase of 90 deg turns (sin, cos) into (cos, -sin); 180 deg negates both."""
    t = np.array([0.0, 0.3, 1.1])
    for phase_deg, expected in ((90.0, (np.cos(OMEGA * t), -np.sin(OMEGA * t))),
                                (180.0, (-np.sin(OMEGA * t), -np.cos(OMEGA * t)))):
        u21, u22 = dither_pair(t, OMEGA, phase_deg)
        np.testing.assert_allclose(u21, expected[0], atol=1e-14)
        np.testing.assert_allclose(u22, expected[1], atol=1e-14)


def test_dither_pair_is_sin_then_cos() -> None:
    """(u21, u22) = (sin wt, cos wt)."""
    u21, u22 = dither_pair(np.array([0.0, 0.25 * PERIOD_S]), OMEGA)
    np.testing.assert_allclose(u21, [0.0, 1.0], atol=1e-15)
    np.testing.assert_allclose(u22, [1.0, 0.0], atol=1e-15)


@pytest.mark.parametrize(('omega_t', 'J', 'expected'), [
    (0.0, -1.7, 6.0),                                  # sin 0 = 0, cos 0 = 1: 2 * 3
    (math.pi / 2, -1.7, -1.7),                         # sin = 1, cos = 0: 2 * 0.5 * J
    (math.pi, -1.7, -6.0),                             # cos = -1
    (3 * math.pi / 2, -1.7, 1.7),                      # sin = -1: -J
    (math.pi / 6, -1.7, -0.85 + 3 * math.sqrt(3)),     # sin = 1/2, cos = sqrt(3)/2
    (math.pi / 6, 4.0, 2.0 + 3 * math.sqrt(3)),
])
def test_law_formula(omega_t: float, J: float, expected: float) -> None:
    """With omega = 4 (sqrt(omega) = 2), a1 = 0.5, a2 = 3, eq. (8)-(9) reduce by hand to
    u = J sin(wt) + 6 cos(wt); values at phases where sin and cos are known exactly."""
    gains = EscGains(omega_radps=4.0, a1=0.5, a2=3.0)
    assert float(lift_rate_command(omega_t / 4.0, J, gains)) == pytest.approx(
        expected, rel=1e-14, abs=1e-14)


@pytest.mark.parametrize(('a1', 'a2'), [(1.0, 1.0), (0.5, 1.0), (2.0, 0.25)])
def test_averaged_climb_rate_is_a1_a2_on_a_quadratic_map(a1: float, a2: float) -> None:
    """Lie-bracket averaging: dc/dt ~ (a1 a2 / 2) dJ/dc, which on J = -(c - c*)^2 is
    -a1 a2 (c - c*): the period-mean distance to c* decays as exp(-a1 a2 t). The rate read from
    periods 10 and 30 of an RK4 run is that hand value within 2%."""
    gains = EscGains(omega_radps=OMEGA, a1=a1, a2=a2)
    c = _integrate(lambda t, c: lift_rate_command(t, _concave(c), gains), [0.2, 1.4],
                   periods=30)

    def distance(period: int) -> FloatArray:
        rows = c[(period - 1) * STEPS_PER_PERIOD: period * STEPS_PER_PERIOD]
        return np.abs(np.mean(rows, axis=0) - C_STAR)
    rate = np.log(distance(10) / distance(30)) / (20 * PERIOD_S)
    np.testing.assert_allclose(rate, a1 * a2, rtol=0.02)


def test_documented_pair_maximises_a_static_map() -> None:
    """dc/dt = law(t, J(c)) with J = -(c - 0.8)^2 settles at the maximiser 0.8 from both sides."""
    c = _integrate(lambda t, c: lift_rate_command(t, _concave(c), GAINS), [0.2, 1.4], periods=160)
    assert c.shape[1] == 2
    np.testing.assert_allclose(_mean_over_last_periods(c, 10), C_STAR, atol=0.01)
    start = _mean_over_last_periods(c[: 5 * STEPS_PER_PERIOD], 5)
    assert np.all(np.abs(start - C_STAR) > 0.3), 'the run must start far from the optimum'


def test_documented_pair_is_repelled_by_a_minimum() -> None:
    """The same law on J = +(c - 0.8)^2 climbs the gradient away from its minimiser."""
    c = _integrate(lambda t, c: lift_rate_command(t, _convex(c), GAINS), [0.7, 0.9], periods=30)
    distance = np.abs(_mean_over_last_periods(c, 5) - C_STAR)
    assert np.all(distance > 0.5)


def test_swapped_pair_minimises() -> None:
    """The law's own dither pair in the other order (J on u22, 1 on u21; any phase) drives
    J = +(c - 0.8)^2 to its minimiser 0.8 at the averaged rate a1 a2 of the hand calculation
    (dc/dt ~ -(a1 a2 / 2) dJ/dc = -a1 a2 (c - c*)), where the documented order is repelled."""
    sqrt_w = math.sqrt(OMEGA)

    def swapped(t: float, c: FloatArray) -> FloatArray:
        u21, u22 = dither_pair(t, OMEGA, 40.0)
        return _convex(c) * sqrt_w * GAINS.a1 * u22 + sqrt_w * GAINS.a2 * u21

    c = _integrate(swapped, [0.2, 1.4], periods=160)
    np.testing.assert_allclose(_mean_over_last_periods(c, 10), C_STAR, atol=0.01)

    def distance(period: int) -> FloatArray:
        rows = c[(period - 1) * STEPS_PER_PERIOD: period * STEPS_PER_PERIOD]
        return np.abs(np.mean(rows, axis=0) - C_STAR)
    rate = np.log(distance(10) / distance(30)) / (20 * PERIOD_S)
    np.testing.assert_allclose(rate, GAINS.a1 * GAINS.a2, rtol=0.02)


def test_batch_matches_scalar() -> None:
    """A batch of (t, J) gives, element by element, the scalar command."""
    gains = EscGains(omega_radps=20.0, a1=1.0, a2=0.1)
    rng = np.random.default_rng(3)
    t = rng.uniform(0.0, 10.0, 32)
    J = rng.normal(0.0, 2.0, 32)
    batch = lift_rate_command(t, J, gains)
    assert batch.shape == (32,)
    scalars = np.array(
        [float(lift_rate_command(float(ti), float(Ji), gains)) for ti, Ji in zip(t, J, strict=True)]
    )
    np.testing.assert_array_equal(batch, scalars)
    same_time = lift_rate_command(1.25, J, gains)
    np.testing.assert_array_equal(same_time, [lift_rate_command(1.25, Ji, gains) for Ji in J])


def test_controller_holds_the_last_finite_measurement() -> None:
    """NaN and inf become the last finite J (0 before any), counted; never a NaN command."""
    gains = EscGains(omega_radps=20.0, a1=1.0, a2=0.1)
    law = LiftRateController(gains)
    assert law.command(0.01, math.nan) == float(lift_rate_command(0.01, 0.0, gains))
    assert law.command(0.02, 0.5) == float(lift_rate_command(0.02, 0.5, gains))
    assert law.command(0.03, math.inf) == float(lift_rate_command(0.03, 0.5, gains))
    assert law.non_finite_count == 2
