"""The windward climb as an optimal control problem on the simulator's own model and wind.

Dynamics: ``soaring_sim.core.model.state_derivative`` on CasADi symbols (state x, y, z, V_a, gamma,
psi, phi, C_L; roll rate 0, control u = dC_L/dt). The problem, for one ``ClimbConfig``:

- initial state: the ESC climb's, ``soaring_sim.core.climb.initial_state(config)`` (C_L0 included);
- roll angle fixed at ``phi_deg`` (phi held by its bounds), C_L in ``CL_bounds`` (default the
  config's [CL_min, CL_max]; +-inf for none);
- |dC_L/dt| <= ``CL_RATE_MAX_PER_S`` (10 /s: the ESC's dither peaks at 9.3 /s for WAN at 10 deg,
  so the optimum may move C_L at least as fast as the ESC does);
- a windward climb: gamma >= 0 throughout and gamma(t_f) = 0, the top of the climb where the
  ESC climb ends (``climb_end``); gamma <= 80 deg keeps 1/cos(gamma) finite;
- load factor L/(m g) <= ``N_MAX`` (3) at every node and midpoint; z >= h0; V_a >= V_min_mps;
- final time free in [``T_F_MIN_S``, t_f_max], or fixed at t_f_max (``t_f_fixed``);
- maximise the energy gain E(t_f) - E(0), E = ``total_energy_J``, less a small rate penalty
  ``CL_RATE_WEIGHT_JS`` * integral of (dC_L/dt)^2 dt (1e-3 J s: under 0.1 J here). Without it
  the rate is not unique while C_L sits on a bound, and Hermite-Simpson lets it chatter between
  nodes and midpoints; the reported gain is the energy alone.

Initial guesses: the ESC climb (``esc_guess``: its states up to min(t_f_max, t_f_ESC), C_L
averaged over one dither period, as the raw dither would alias on the collocation grid), or a
straight line over [0, t_f_max] that needs no ESC climb (``straight_guess``). Which bounds and
guess a solve uses is its reading (``readings``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca
import numpy as np

from soaring_sim.core.climb import initial_state
from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.loop import Trajectory
from soaring_sim.core.model import (
    CL,
    GAMMA,
    N_STATES,
    PHI,
    PSI,
    VA,
    FloatArray,
    X,
    Y,
    Z,
    load_factor,
    state_derivative,
    total_energy_J,
)
from soaring_sim.optimal.casadi_math import CASADI_MATH
from soaring_sim.optimal.collocation import Guess, Ocp, Solution, solve
from soaring_sim.optimal.readings import ESC_WARM, T_F_MIN_S, Reading, get_reading
from soaring_sim.vehicles import fly_climb

CL_RATE_MAX_PER_S = 10.0
CL_RATE_WEIGHT_JS = 1e-3
N_MAX = 3.0
GAMMA_MAX_DEG = 80.0
N_INTERVALS = 60
ENERGY_SCALE_J = 100.0
X_SCALE = (50.0, 50.0, 10.0, 20.0, 1.0, 1.0, 1.0, 1.0)
"""Typical magnitudes of the state (m, m/s, rad) for the solver's scaling."""


def climb_problem(config: ClimbConfig, t_f_max_s: float,
                  CL_rate_max_per_s: float = CL_RATE_MAX_PER_S, *,
                  CL_bounds: tuple[float, float] | None = None,
                  t_f_fixed: bool = False) -> Ocp:
    """The windward climb of ``config`` with final time at most ``t_f_max_s`` (exactly
    ``t_f_max_s`` if ``t_f_fixed``), C_L within ``CL_bounds`` (default: the config's box)."""
    if not (math.isfinite(t_f_max_s) and t_f_max_s > T_F_MIN_S):
        raise ValueError(f't_f_max_s must be finite and exceed {T_F_MIN_S} s, '
                         f'got {t_f_max_s!r}')
    if not CL_rate_max_per_s > 0.0:
        raise ValueError(f'CL_rate_max_per_s must be > 0, got {CL_rate_max_per_s!r}')
    CL_lb, CL_ub = (config.CL_min, config.CL_max) if CL_bounds is None else CL_bounds
    if not CL_lb < CL_ub:
        raise ValueError(f'CL_bounds must satisfy lower < upper, got {CL_bounds!r}')
    airframe, wind = config.airframe(), config.wind()
    x0 = initial_state(config)
    phi = math.radians(config.phi_deg)
    lb = np.full(N_STATES, -np.inf)
    ub = np.full(N_STATES, np.inf)
    lb[Z], lb[VA], lb[GAMMA], ub[GAMMA] = wind.h0_m, config.V_min_mps, 0.0, math.radians(
        GAMMA_MAX_DEG)
    lb[PHI] = ub[PHI] = phi
    lb[CL], ub[CL] = CL_lb, CL_ub
    final_lb, final_ub = lb.copy(), ub.copy()
    final_lb[GAMMA] = final_ub[GAMMA] = 0.0

    def dynamics(x: ca.SX, u: ca.SX, p: ca.SX) -> ca.SX:
        return state_derivative(x, 0.0, u[0], airframe, wind, xp=CASADI_MATH)

    def energy_loss(x_first: ca.SX, x_last: ca.SX, t_f: ca.SX, p: ca.SX) -> ca.SX:
        gain = total_energy_J(x_last, airframe) - total_energy_J(x_first, airframe)
        return -gain / ENERGY_SCALE_J

    return Ocp(
        dynamics=dynamics,
        x_lb=lb, x_ub=ub, x_initial_lb=x0, x_initial_ub=x0,
        x_final_lb=final_lb, x_final_ub=final_ub,
        u_lb=[-CL_rate_max_per_s], u_ub=[CL_rate_max_per_s],
        t_f_lb_s=t_f_max_s if t_f_fixed else T_F_MIN_S, t_f_ub_s=t_f_max_s,
        mayer=energy_loss,
        lagrange=lambda x, u, p: CL_RATE_WEIGHT_JS / ENERGY_SCALE_J * u[0] ** 2,
        path=lambda x, u, p: load_factor(x, airframe), path_lb=[-np.inf], path_ub=[N_MAX],
        x_scale=X_SCALE, u_scale=[CL_rate_max_per_s], t_f_scale_s=max(1.0, t_f_max_s),
    )


def esc_guess(esc: Trajectory, t_f_max_s: float, omega_radps: float) -> Guess:
    """The ESC climb up to min(t_f_max, t_f_ESC), with C_L averaged over one dither period."""
    keep = esc.t_s <= min(t_f_max_s, esc.t_s[-1]) + 1e-12
    t, x = esc.t_s[keep], esc.x[keep].copy()
    dt = float(esc.t_s[1] - esc.t_s[0])
    width = max(1, int(round(2 * math.pi / omega_radps / dt)))
    padded = np.pad(x[:, CL], (width // 2, width - 1 - width // 2), mode='edge')
    x[:, CL] = np.convolve(padded, np.ones(width) / width, mode='valid')
    x[:, GAMMA] = np.maximum(x[:, GAMMA], 0.0)
    u = np.clip(np.gradient(x[:, CL], t), -CL_RATE_MAX_PER_S, CL_RATE_MAX_PER_S)
    return Guess(t_s=t, x=x, u=u[:, None])


def straight_guess(config: ClimbConfig, t_f_s: float) -> Guess:
    """A guess without an ESC climb: the straight line from the initial state at t = 0 to a
    plausible end state at ``t_f_s``, linearly interpolated (as GPOPS-II interpolates a guess
    given at a few points).

    End state: flown straight on at the initial airspeed V0, heading psi0 and climb angle
    gamma0 falling linearly to 0 (the required end), so x and y advance by V0 cos(gamma0)
    (cos, sin)(psi0) t_f (air-relative: the wind's drift ignored) and z by
    V0 sin(gamma0) t_f / 2; V_a, psi, phi and C_L hold their initial values; dC_L/dt = 0.
    """
    if not (math.isfinite(t_f_s) and t_f_s > 0.0):
        raise ValueError(f't_f_s must be finite and > 0, got {t_f_s!r}')
    start = initial_state(config)
    end = start.copy()
    V0, gamma0, psi0 = start[VA], start[GAMMA], start[PSI]
    end[X] += V0 * math.cos(gamma0) * math.cos(psi0) * t_f_s
    end[Y] += V0 * math.cos(gamma0) * math.sin(psi0) * t_f_s
    end[Z] += V0 * math.sin(gamma0) * t_f_s / 2.0
    end[GAMMA] = 0.0
    return Guess(t_s=np.array([0.0, t_f_s]), x=np.array([start, end]), u=np.zeros((2, 1)))


@dataclass(frozen=True, kw_only=True)
class ClimbOptimum:
    """One solved windward climb with its figures (energies in J, times in s)."""

    t_f_max_s: float
    solution: Solution
    E_J: FloatArray
    n: FloatArray
    reading: str
    """The name of the reading it was solved under (``readings.READINGS``)."""
    CL_bounds: tuple[float, float]
    """The (lower, upper) C_L bounds of the solve (+-inf for none), for the replay."""

    @property
    def delta_E_J(self) -> float:
        return float(self.E_J[-1] - self.E_J[0])

    @property
    def CL(self) -> FloatArray:
        return self.solution.x[:, CL]

    def row(self) -> dict[str, float | str | bool | int]:
        """The Fig. 2g table row (C_L to 1e-6: IPOPT stays ~1e-8 inside its bounds)."""
        s = self.solution
        return {'reading': self.reading, 't_f_max_s': self.t_f_max_s, 't_f_s': s.t_f_s,
                'solve_s': s.solve_s, 'ipopt_s': s.ipopt_s, 'delta_E_J': self.delta_E_J,
                'CL_min': round(float(self.CL.min()), 6), 'CL_max': round(float(self.CL.max()), 6),
                'n_max': float(self.n.max()), 'iterations': s.iterations,
                'status': s.status, 'success': s.success}


def solve_climb(config: ClimbConfig, t_f_max_s: float, *, esc: Trajectory | None = None,
                n_intervals: int = N_INTERVALS,
                CL_rate_max_per_s: float = CL_RATE_MAX_PER_S,
                reading: Reading | str = ESC_WARM) -> ClimbOptimum:
    """Solve the windward climb of ``config`` for one t_f_max under ``reading`` (default
    'esc-warm': warm-started from the ESC climb, flown here unless given; C_L boxed)."""
    reading = get_reading(reading)
    CL_bounds = reading.CL_bounds(config)
    problem = climb_problem(config, t_f_max_s, CL_rate_max_per_s, CL_bounds=CL_bounds,
                            t_f_fixed=reading.t_f == 'fixed')
    if reading.guess == 'esc':
        esc = fly_climb(config) if esc is None else esc
        guess = esc_guess(esc, t_f_max_s, config.omega_radps)
    else:
        guess = straight_guess(config, t_f_max_s)
    solution = solve(problem, guess, n_intervals=n_intervals)
    airframe = config.airframe()
    states = solution.x.T
    return ClimbOptimum(t_f_max_s=t_f_max_s, solution=solution,
                        E_J=np.asarray(total_energy_J(states, airframe)),
                        n=np.asarray(load_factor(states, airframe)),
                        reading=reading.name, CL_bounds=CL_bounds)
