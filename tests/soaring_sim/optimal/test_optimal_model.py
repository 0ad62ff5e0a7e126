"""The model on CasADi symbols gives the numpy model's values (soaring_sim.optimal.casadi_math)."""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pytest

from soaring_sim.core.model import (
    CL,
    GAMMA,
    N_STATES,
    PHI,
    PSI,
    VA,
    LogWind,
    Z,
    load_factor,
    state_derivative,
    total_energy_J,
    wind_rate_mps2,
)
from soaring_sim.core.species import SPECIES
from soaring_sim.optimal.casadi_math import CASADI_MATH

WAN_A = SPECIES['WAN_a']
WIND = LogWind(VW_ref_mps=8.266, z_ref_m=31.5, h0_m=1e-3)


def _random_states(n: int, seed: int = 3) -> np.ndarray:
    rng = np.random.default_rng(seed)
    x = np.empty((n, N_STATES))
    x[:, 0], x[:, 1] = rng.uniform(-50.0, 50.0, (2, n))
    x[:, Z] = rng.uniform(1e-4, 40.0, n)  # includes heights below h0, where the law is clipped
    x[:, VA] = rng.uniform(5.0, 25.0, n)
    x[:, GAMMA] = rng.uniform(-0.8, 0.8, n)
    x[:, PSI] = rng.uniform(-math.pi, math.pi, n)
    x[:, PHI] = rng.uniform(-0.6, 0.6, n)
    x[:, CL] = rng.uniform(0.0, 1.5, n)
    return x


def _symbolic() -> ca.Function:
    x, u_phi, u_cl = ca.SX.sym('x', N_STATES), ca.SX.sym('u_phi'), ca.SX.sym('u_cl')
    rows = [state_derivative(x, u_phi, u_cl, WAN_A, WIND, xp=CASADI_MATH),
            WIND.speed_mps(x[Z], CASADI_MATH), wind_rate_mps2(x, WIND, CASADI_MATH),
            load_factor(x, WAN_A), total_energy_J(x, WAN_A)]
    return ca.Function('model', [x, u_phi, u_cl], [ca.vertcat(*rows)])


@pytest.mark.parametrize('seed', [3, 4, 5])
def test_casadi_model_matches_numpy_to_1e12(seed: int) -> None:
    f = _symbolic()
    rng = np.random.default_rng(seed + 100)
    for x in _random_states(8, seed):
        u_phi, u_cl = rng.uniform(-1.0, 1.0, 2)
        symbolic = np.asarray(f(x, u_phi, u_cl), dtype=float).ravel()
        numeric = np.concatenate([state_derivative(x, u_phi, u_cl, WAN_A, WIND),
                                  [WIND.speed_mps(x[Z]), wind_rate_mps2(x, WIND),
                                   load_factor(x, WAN_A), total_energy_J(x, WAN_A)]])
        np.testing.assert_allclose(symbolic, numeric, rtol=1e-12, atol=1e-300)


def test_numpy_namespace_is_the_default_and_keeps_batches() -> None:
    x = _random_states(5).T
    dx = state_derivative(x, 0.0, 0.2, WAN_A, WIND)
    assert dx.shape == x.shape and dx.dtype == np.float64
    np.testing.assert_array_equal(dx[PHI], 0.0)
    np.testing.assert_array_equal(dx[CL], 0.2)
    for i in range(x.shape[1]):
        np.testing.assert_array_equal(dx[:, i], state_derivative(x[:, i], 0.0, 0.2, WAN_A, WIND))
