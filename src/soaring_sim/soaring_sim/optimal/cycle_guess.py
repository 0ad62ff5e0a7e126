"""The analytic first guess of the least-wind cycle: a closed loop or an S-shaped cycle.

One cycle is parametrised by its phase theta = 2 pi t / T. The heading is psi = theta (a loop
turning +360 deg), -theta (-360 deg) or psi_amp sin(theta) (an S: no net turn), so psi(0) = 0
as the problem pins it. The height follows the heading, zdot of the sign of sin(psi): the bird
climbs while it faces upwind (sin psi > 0, the wind blowing toward -y) and descends while it
faces downwind, the four phases of dynamic soaring (windward climb, upper turn, leeward descent,
lower turn), between ``z_low_m`` and ``z_low_m + height_gain_m``. The airspeed is constant: the
speed of level flight at the cruise C_L (the best lift-to-drag C_L sqrt(C_D0 / k), or the fixed
C_L), raised until the top C_L carries the load factor 1 / cos(phi) of the steepest bank; the
bank is the coordinated one of the turn rate, tan(phi) = V psidot / g, and C_L carries its load
factor. Such a cycle is no solution (it ignores the trade of height for speed), only near one.

Its wind is the energy-neutral one: the VW_ref at which the wind's work over the guessed path
balances the drag's, both from ``core.model.energy_rate_mps`` (eq. 7). The positions are the
ground track of the guessed path in that wind.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import cumulative_trapezoid

from soaring_sim.core.model import (
    CL,
    G_MPS2,
    GAMMA,
    N_STATES,
    PHI,
    PSI,
    RHO_KGPM3,
    VA,
    Airframe,
    FloatArray,
    LogWind,
    X,
    Y,
    Z,
    energy_rate_mps,
    ground_velocity_rows,
)
from soaring_sim.optimal.collocation import Guess

S_AMPLITUDE_DEG = 70.0
"""Heading swing of the S-shaped guess either side of across-wind (deg)."""
SAMPLES = 241
FIXED_POINT_ROUNDS = 20


def cruise_speed_mps(airframe: Airframe, CL_cruise: float) -> float:
    """Airspeed of level flight at ``CL_cruise`` (m/s)."""
    return math.sqrt(2.0 * airframe.m_kg * G_MPS2 / (RHO_KGPM3 * airframe.S_m2 * CL_cruise))


def best_glide_CL(airframe: Airframe) -> float:
    """The C_L of the best lift-to-drag ratio, sqrt(C_D0 / k)."""
    return math.sqrt(airframe.CD0 / airframe.k_induced)


def _periodic_rate(values: FloatArray, dt_s: float) -> FloatArray:
    """Central differences of a periodic sampled signal (first and last sample the same)."""
    inner = values[:-1]
    rate = (np.roll(inner, -1) - np.roll(inner, 1)) / (2.0 * dt_s)
    return np.append(rate, rate[0])


def cycle_guess(airframe: Airframe, wind: LogWind, *, heading_change_deg: float,
                period_s: float, z_low_m: float, height_gain_m: float,
                CL_bounds: tuple[float, float], phi_max_deg: float,
                CL_fixed: float | None = None) -> Guess:
    """The analytic cycle (module docstring) over ``period_s``, with the energy-neutral VW_ref
    as its parameter; ``wind`` gives only the profile's z_ref_m and h0_m."""
    t = np.linspace(0.0, period_s, SAMPLES)
    theta = 2.0 * math.pi * t / period_s
    if heading_change_deg == 0.0:
        psi = math.radians(S_AMPLITUDE_DEG) * np.sin(theta)
        psidot = math.radians(S_AMPLITUDE_DEG) * np.cos(theta) * 2.0 * math.pi / period_s
    else:
        turn = math.copysign(1.0, heading_change_deg)
        psi, psidot = turn * theta, np.full_like(t, turn * 2.0 * math.pi / period_s)
    # zdot of the sign of sin(psi): z = z_low + A (1 - cos(theta)) / 2, mirrored for -360 deg
    sense = -1.0 if heading_change_deg < 0.0 else 1.0
    z = z_low_m + height_gain_m * (1.0 - sense * np.cos(theta)) / 2.0
    zdot = height_gain_m * sense * np.sin(theta) * math.pi / period_s
    CL_cruise = float(np.clip(best_glide_CL(airframe) if CL_fixed is None else CL_fixed,
                              *CL_bounds))
    phi_max = 0.9 * math.radians(phi_max_deg)
    V = cruise_speed_mps(airframe, CL_cruise)
    for _ in range(FIXED_POINT_ROUNDS):  # the bank grows with V: iterate to the speed it needs
        phi_peak = min(math.atan(V * float(np.abs(psidot).max()) / G_MPS2), phi_max)
        V = cruise_speed_mps(airframe, CL_bounds[1] * math.cos(phi_peak))
        V = max(V, cruise_speed_mps(airframe, CL_cruise))
    phi = np.clip(np.arctan(V * psidot / G_MPS2), -phi_max, phi_max)
    if CL_fixed is None:
        level_CL = CL_cruise * (cruise_speed_mps(airframe, CL_cruise) / V) ** 2
        CL_t = np.clip(level_CL / np.cos(phi), *CL_bounds)
    else:
        CL_t = np.full_like(t, CL_fixed)
    x = np.zeros((SAMPLES, N_STATES))
    x[:, Z], x[:, VA], x[:, PSI], x[:, PHI], x[:, CL] = z, V, psi, phi, CL_t
    x[:, GAMMA] = np.arcsin(np.clip(zdot / V, -0.9, 0.9))
    VW_ref = energy_neutral_wind_mps(x, t, airframe, wind)
    vx, vy, _ = ground_velocity_rows(x.T, _with_speed(wind, VW_ref))
    x[:, X] = cumulative_trapezoid(vx, t, initial=0.0)
    x[:, Y] = cumulative_trapezoid(vy, t, initial=0.0)
    dt = period_s / (SAMPLES - 1)
    u = np.column_stack([_periodic_rate(phi, dt), _periodic_rate(CL_t, dt)])
    return Guess(t_s=t, x=x, u=u, p=[VW_ref])


def energy_neutral_wind_mps(x: FloatArray, t_s: FloatArray, airframe: Airframe,
                            wind: LogWind) -> float:
    """The VW_ref at which the wind's work over the sampled path (rows of ``x`` at ``t_s``)
    balances the drag's: edot (eq. 7) is affine in VW_ref, so two evaluations give it."""
    calm = np.trapezoid(energy_rate_mps(x.T, airframe, _with_speed(wind, 0.0)), t_s)
    unit = np.trapezoid(energy_rate_mps(x.T, airframe, _with_speed(wind, 1.0)), t_s) - calm
    if not unit > 0.0:
        raise ValueError('the guessed cycle gains no energy from the wind')
    return float(-calm / unit)


def _with_speed(wind: LogWind, VW_ref_mps: float) -> LogWind:
    return LogWind(VW_ref_mps=VW_ref_mps, z_ref_m=wind.z_ref_m, h0_m=wind.h0_m)

