"""The ESC law held to eq. (8)-(9) as printed, at random times, measurements and tunings."""

from __future__ import annotations

import math

import numpy as np
import pytest

from esc_controller.law import EscGains, LiftRateController, lift_rate_command


def _paper_u2(t: float, J: float, omega: float, a1: float, a2: float, theta_deg: float) -> float:
    """u2 = b21(J) sqrt(omega) a1 u21 + b22 sqrt(omega) a2 u22 with b21 = J, b22 = 1 and the
    dither pair (u21, u22) = (sin, cos)(omega t + theta)."""
    phase = omega * t + math.radians(theta_deg)
    return J * math.sqrt(omega) * a1 * math.sin(phase) + 1.0 * math.sqrt(omega) * a2 * math.cos(
        phase)


def test_law_equals_eq9_at_random_points() -> None:
    """Scalar, batch and per-measurement controller commands equal the typed law."""
    rng = np.random.default_rng(9)
    for _ in range(200):
        omega, a1, a2 = rng.uniform(0.5, 60.0), rng.uniform(0.0, 3.0), rng.uniform(0.0, 3.0)
        theta = rng.uniform(-360.0, 360.0)
        gains = EscGains(omega_radps=omega, a1=a1, a2=a2, dither_phase_deg=theta)
        t, J = rng.uniform(0.0, 30.0, 5), rng.normal(0.0, 3.0, 5)
        expected = [_paper_u2(ti, Ji, omega, a1, a2, theta) for ti, Ji in zip(t, J, strict=True)]
        np.testing.assert_allclose(lift_rate_command(t, J, gains), expected, rtol=1e-9,
                                   atol=1e-12)
        law = LiftRateController(gains)
        np.testing.assert_allclose([law.command(float(ti), float(Ji)) for ti, Ji in
                                    zip(t, J, strict=True)], expected, rtol=1e-9, atol=1e-12)


def test_the_law_is_linear_in_J_with_slope_the_weighted_dither() -> None:
    """du2/dJ = sqrt(omega) a1 sin(omega t + theta) (b21 = J), and J = 0 leaves the plain
    dither sqrt(omega) a2 cos(omega t + theta) (b22 = 1)."""
    gains = EscGains(omega_radps=9.0, a1=0.4, a2=2.0, dither_phase_deg=30.0)
    t = 0.7
    phase = 9.0 * t + math.pi / 6
    at_0 = float(lift_rate_command(t, 0.0, gains))
    slope = float(lift_rate_command(t, 1.0, gains)) - at_0
    assert math.isclose(at_0, 3.0 * 2.0 * math.cos(phase), rel_tol=1e-12)
    assert math.isclose(slope, 3.0 * 0.4 * math.sin(phase), rel_tol=1e-9)


def test_the_default_gains_are_the_documented_universal_tuning() -> None:
    """docs/fig2.md and docs/seeking.md: omega 10 rad/s, a1 0.05, a2 1, phase 0 (typed here)."""
    from esc_controller.law import DEFAULT_GAINS

    gains = DEFAULT_GAINS
    assert (gains.omega_radps, gains.a1, gains.a2, gains.dither_phase_deg) == (10.0, 0.05, 1.0,
                                                                               0.0)


@pytest.mark.parametrize('gains, accepted', [
    ({'a1': 0.0, 'a2': 0.0}, True),            # both ends closed at 0: C_L held
    ({'dither_phase_deg': -360.0}, True),      # the phase range is closed at both ends
    ({'dither_phase_deg': 360.0}, True),
    ({'omega_radps': 0.0}, False),             # open at 0: a dither needs a frequency
    ({'a1': -1e-12}, False),
    ({'a2': -1e-12}, False),
    ({'dither_phase_deg': -360.001}, False),
    ({'dither_phase_deg': 360.001}, False),
    ({'a1': float('inf')}, False),
])
def test_the_gain_ranges_hold_at_their_edges(gains: dict[str, float], accepted: bool) -> None:
    from esc_controller.law import EscGains

    values = {'omega_radps': 10.0, 'a1': 0.05, 'a2': 1.0} | gains
    if accepted:
        EscGains(**values)
    else:
        with pytest.raises(ValueError, match='ESC gain'):
            EscGains(**values)
