"""Point-mass model of eq. (1)-(7): batch/scalar agreement, wind law, energy rate, forces."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import pytest

from soaring_sim.core.integrator import rk4_step
from soaring_sim.core.model import (
    CL,
    GAMMA,
    N_STATES,
    PHI,
    PSI,
    VA,
    Airframe,
    FloatArray,
    LogWind,
    Z,
    energy_rate_mps,
    ground_speed_mps,
    lift_drag_N,
    load_factor,
    specific_energy_m,
    state_derivative,
)
from soaring_sim.core.species import SPECIES

WAN_A: Airframe = SPECIES['WAN_a']
PENNYCUICK_WIND = LogWind(VW_ref_mps=10.0, z_ref_m=31.5, h0_m=1e-3)


def _random_states(n: int, seed: int = 7) -> FloatArray:
    """A batch (8, n) of plausible flight states spread over the envelope."""
    rng = np.random.default_rng(seed)
    x = np.empty((N_STATES, n))
    x[0] = rng.uniform(-50.0, 50.0, n)
    x[1] = rng.uniform(-50.0, 50.0, n)
    x[Z] = rng.uniform(0.5, 40.0, n)
    x[VA] = rng.uniform(6.0, 25.0, n)
    x[GAMMA] = rng.uniform(-0.8, 0.8, n)
    x[PSI] = rng.uniform(-math.pi, math.pi, n)
    x[PHI] = rng.uniform(-0.6, 0.6, n)
    x[CL] = rng.uniform(0.0, 1.5, n)
    return x


def _state(
    z_m: float, va_mps: float, gamma_deg: float, psi_deg: float, phi_deg: float, cl: float
) -> FloatArray:
    """One state (8,) at the origin with the given height, speed, angles (deg) and C_L."""
    x = np.zeros(N_STATES)
    x[Z], x[VA], x[CL] = z_m, va_mps, cl
    x[GAMMA], x[PSI], x[PHI] = map(math.radians, (gamma_deg, psi_deg, phi_deg))
    return x


def test_state_derivative_batch_matches_scalar() -> None:
    """Each column of the batch derivative equals the derivative of that column alone."""
    xs = _random_states(16)
    u_phi = np.linspace(-0.2, 0.2, 16)
    u_cl = np.linspace(-1.0, 1.0, 16)
    batch = state_derivative(xs, u_phi, u_cl, WAN_A, PENNYCUICK_WIND)
    assert batch.shape == xs.shape
    for j in range(xs.shape[1]):
        scalar = state_derivative(xs[:, j], u_phi[j], u_cl[j], WAN_A, PENNYCUICK_WIND)
        assert scalar.shape == (N_STATES,)
        np.testing.assert_array_equal(batch[:, j], scalar)


@pytest.mark.parametrize(
    'quantity',
    [
        lambda x: energy_rate_mps(x, WAN_A, PENNYCUICK_WIND),
        lambda x: load_factor(x, WAN_A),
        lambda x: ground_speed_mps(x, PENNYCUICK_WIND),
    ],
    ids=['energy_rate_mps', 'load_factor', 'ground_speed_mps'],
)
def test_derived_batch_matches_scalar(quantity: Callable[[FloatArray], FloatArray]) -> None:
    """edot, n and V_g of a batch equal those of each state taken alone."""
    xs = _random_states(16)
    batch = np.asarray(quantity(xs))
    assert batch.shape == (xs.shape[1],)
    scalars = np.array([float(quantity(xs[:, j])) for j in range(xs.shape[1])])
    np.testing.assert_array_equal(batch, scalars)


def test_log_wind_anchors() -> None:
    """W(z_ref) = VW_ref, W(h0) = 0, and heights below h0 are clipped to h0."""
    wind = PENNYCUICK_WIND
    assert float(wind.speed_mps(wind.z_ref_m)) == pytest.approx(wind.VW_ref_mps, rel=1e-14)
    assert float(wind.speed_mps(wind.h0_m)) == 0.0
    assert float(wind.speed_mps(0.5 * wind.h0_m)) == 0.0
    richardson = LogWind(VW_ref_mps=7.0, z_ref_m=10.0, h0_m=0.03)
    assert float(richardson.speed_mps(10.0)) == pytest.approx(7.0, rel=1e-14)


def test_wind_rate_is_chain_rule_of_wind_speed() -> None:
    """Wdot(z, zdot) = dW/dz zdot, checked against a central difference of W."""
    wind = PENNYCUICK_WIND
    z, zdot, h = 3.0, 2.5, 1e-5
    dW_dz = (float(wind.speed_mps(z + h)) - float(wind.speed_mps(z - h))) / (2.0 * h)
    assert float(wind.rate_mps2(z, zdot)) == pytest.approx(dW_dz * zdot, rel=1e-8)


def test_energy_rate_matches_numerical_derivative_of_specific_energy() -> None:
    """edot of eq. (7) equals d/dt of e = z + V^2/(2g) along an RK4 trajectory without input."""
    dt = 1e-3
    x = _state(z_m=3.0, va_mps=16.0, gamma_deg=15.0, psi_deg=90.0, phi_deg=10.0, cl=0.8)

    def rhs(xs: FloatArray, held: None) -> FloatArray:
        return state_derivative(xs, 0.0, 0.0, WAN_A, PENNYCUICK_WIND)

    states = [x]
    for _ in range(800):
        states.append(rk4_step(rhs, states[-1], dt))
    traj = np.array(states).T
    assert np.all(traj[Z] > 1.0), 'trajectory must stay well above the ground'
    e = specific_energy_m(traj)
    numerical = (e[2:] - e[:-2]) / (2.0 * dt)
    formula = energy_rate_mps(traj[:, 1:-1], WAN_A, PENNYCUICK_WIND)
    scale = float(np.max(np.abs(formula)))
    assert scale > 0.1, 'the case must exercise a non-trivial energy rate'
    np.testing.assert_allclose(numerical, formula, rtol=1e-5, atol=1e-5 * scale)


def test_energy_rate_is_drag_loss_in_calm_air_and_gains_climbing_upwind() -> None:
    """Without wind, edot is the drag loss -D V/(m g); climbing upwind in shear adds to it."""
    calm = LogWind(VW_ref_mps=0.0, z_ref_m=31.5, h0_m=1e-3)
    x = _state(z_m=5.0, va_mps=12.0, gamma_deg=20.0, psi_deg=90.0, phi_deg=0.0, cl=0.6)
    _, drag = lift_drag_N(x, WAN_A)
    expected = -float(drag) * 12.0 / (WAN_A.m_kg * 9.81)
    assert float(energy_rate_mps(x, WAN_A, calm)) == pytest.approx(expected, rel=1e-14)
    assert float(energy_rate_mps(x, WAN_A, PENNYCUICK_WIND)) > expected


def test_lift_drag_and_load_factor_hand_computed() -> None:
    """WAN_a at V = 10 m/s, C_L = 1: q S = 0.5*1.24*100*0.611 = 37.882 N."""
    x = _state(z_m=10.0, va_mps=10.0, gamma_deg=0.0, psi_deg=0.0, phi_deg=0.0, cl=1.0)
    lift, drag = lift_drag_N(x, WAN_A)
    # D = 37.882 (0.02 + 1/(pi 15 0.9)) = 37.882 * 0.0435785...
    assert float(lift) == pytest.approx(37.882, rel=1e-12)
    assert float(drag) == pytest.approx(1.650841119, rel=1e-9)
    assert float(load_factor(x, WAN_A)) == pytest.approx(37.882 / (8.73 * 9.81), rel=1e-12)
    assert WAN_A.k_induced == pytest.approx(1.0 / (math.pi * 15.0 * 0.9), rel=1e-15)


def test_state_derivative_hand_computed_level_flight_in_calm_air() -> None:
    """Level flight along x in calm air: Vdot = -D/m, gammadot = (L - m g)/(m V)."""
    calm = LogWind(VW_ref_mps=0.0, z_ref_m=31.5, h0_m=1e-3)
    x = _state(z_m=10.0, va_mps=10.0, gamma_deg=0.0, psi_deg=0.0, phi_deg=0.0, cl=1.0)
    dx = state_derivative(x, 0.3, -0.4, WAN_A, calm)
    m = 8.73
    assert dx[0] == pytest.approx(10.0, rel=1e-15)
    assert dx[1] == pytest.approx(0.0, abs=1e-15)
    assert dx[Z] == pytest.approx(0.0, abs=1e-15)
    assert dx[VA] == pytest.approx(-1.650841119 / m, rel=1e-9)
    assert dx[GAMMA] == pytest.approx((37.882 - m * 9.81) / (m * 10.0), rel=1e-12)
    assert dx[PSI] == pytest.approx(0.0, abs=1e-15)
    assert (dx[PHI], dx[CL]) == (0.3, -0.4)


def test_scalar_math_gives_the_numpy_results() -> None:
    """Same IEEE arithmetic; only sin/cos/log may differ in the last bit (math's libm against
    numpy's own vector loops on some CPUs), hence a tolerance of a few ulp."""
    from soaring_sim.core.derived import derived_quantities, derived_rows
    from soaring_sim.core.model import SCALAR_MATH
    airframe, wind = WAN_A, LogWind(VW_ref_mps=8.0, z_ref_m=10.0, h0_m=0.03)
    rng = np.random.default_rng(11)
    lows = np.array([-50, -50, 0.5, 6, -1.2, -3, -0.8, 0.0])
    highs = np.array([50, 50, 30, 30, 1.2, 3, 0.8, 1.5])
    batch = rng.uniform(lows[:, None], highs[:, None], (N_STATES, 200))
    dx_batch = state_derivative(batch, 0.0, 0.7, airframe, wind)
    derived_batch = np.stack(derived_rows(batch, airframe, wind))
    for i in range(batch.shape[1]):
        x = batch[:, i]
        dx = np.array(state_derivative(x.tolist(), 0.0, 0.7, airframe, wind, xp=SCALAR_MATH))
        np.testing.assert_allclose(dx, dx_batch[:, i], rtol=1e-14, atol=1e-300)
        np.testing.assert_allclose(derived_quantities(x, airframe, wind), derived_batch[:, i],
                                   rtol=1e-14, atol=1e-300)
