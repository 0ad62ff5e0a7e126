"""The longitudinal modes of a JSBSim aircraft are named by their eigenvectors, not by their
speed: a hand-built Jacobian whose alpha-and-q mode is the slower one, an overdamped short
period, and JSBSim's minisgs, whose short period was once reported slower than its phugoid."""

from __future__ import annotations

import math

import numpy as np
import pytest

from soaring_sim.jsbsim.modes import longitudinal_modes, named_modes

U_FPS = 50.0
"""The hand-built systems fly at u = 50 ft/s, w = 0: alpha = w / u, dV / V = du / u."""


def _blocks(speed_block: np.ndarray, alpha_block: np.ndarray) -> np.ndarray:
    """A Jacobian in (u, w, q, theta): ``speed_block`` acts on (u, theta), ``alpha_block`` on
    (w, q); nothing couples the two."""
    jacobian = np.zeros((4, 4))
    jacobian[np.ix_([0, 3], [0, 3])] = speed_block
    jacobian[np.ix_([1, 2], [1, 2])] = alpha_block
    return jacobian


def _pair(sigma: float, omega_d: float) -> np.ndarray:
    """A 2 x 2 block with eigenvalues sigma +- i omega_d."""
    return np.array([[sigma, omega_d], [-omega_d, sigma]])


def test_the_mode_of_alpha_and_q_is_the_short_period_even_when_slower() -> None:
    """Eigenvalues typed here: -0.5 +- 1i on (w, q), -0.1 +- 3i on (u, theta)."""
    short, phugoid = named_modes(_blocks(_pair(-0.1, 3.0), _pair(-0.5, 1.0)), U_FPS, 0.0)
    assert short.omega_radps == pytest.approx(math.sqrt(0.25 + 1.0), rel=1e-9)
    assert short.zeta == pytest.approx(0.5 / math.sqrt(1.25), rel=1e-9)
    assert phugoid.omega_radps == pytest.approx(math.sqrt(0.01 + 9.0), rel=1e-9)
    assert (short.alpha_share, phugoid.alpha_share) == (pytest.approx(1.0), pytest.approx(0.0))


def test_an_overdamped_short_period_says_so() -> None:
    """Real eigenvalues -2 and -8 on (w, q) (eigenvectors (1, 1) and (1, -1)): w0 = 4 rad/s,
    zeta = 10 / 8, time constants 0.125 and 0.5 s; no period."""
    short, _ = named_modes(_blocks(_pair(-0.05, 0.8), np.array([[-5.0, 3.0], [3.0, -5.0]])),
                           U_FPS, 0.0)
    assert (short.omega_radps, short.zeta) == (pytest.approx(4.0), pytest.approx(1.25))
    assert short.text() == ('short period: 4.00 rad/s, damping 1.250 (overdamped, no period: '
                            'time constants 0.125 and 0.500 s)')


def test_minisgs_short_period_moves_alpha_and_is_faster_than_its_phugoid() -> None:
    """JSBSim's model glider at C_L 0.8: its short period (7.5 rad/s, damping 0.97) is the
    alpha-and-q mode, its phugoid (1.6 rad/s) the airspeed-and-pitch one."""
    short, phugoid = longitudinal_modes('minisgs', 0.8)
    assert short.alpha_share > 0.5 > phugoid.alpha_share
    assert short.omega_radps > 3.0 * phugoid.omega_radps
    assert 0.5 < short.zeta < 1.2 and 0.0 < phugoid.zeta < 0.2
