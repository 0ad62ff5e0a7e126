"""Benchmark of the collocation machinery: the least wind gradient for a closed soaring loop.

The published problem of Zhao (2004, Optim. Control Appl. Meth. 25) as posed by Darby, Hager &
Rao (2011, GPOPS, LGR pseudospectral) and by the yapss examples (clockwise loop), in US units
(ft, s, slug). It is the benchmark's own model, not the albatross model of
``soaring_sim.core.model``: wind W = beta h along +x (out of the north), altitude h up,
heading psi from +y toward +x:

    xdot = V cos(gamma) sin(psi) + W          ydot = V cos(gamma) cos(psi)      hdot = V sin(gamma)
    Vdot = -D/m - g sin(gamma) - Wdot cos(gamma) sin(psi)
    gammadot = (L cos(phi) - m g cos(gamma) + m Wdot sin(gamma) sin(psi)) / (m V)
    psidot = (L sin(phi) - m Wdot cos(psi)) / (m V cos(gamma)),        Wdot = beta hdot,

L = q S C_L, D = q S (C_D0 + K C_L^2), q = rho V^2 / 2. Controls C_L in [0, 1.5] and the bank
angle phi (loosely within +-75 deg); load factor L/(m g) in [-2, 5]; start and end at the
origin; V and gamma periodic, psi(t_f) = psi(0) + 360 deg; t_f in [10, 30] s; minimise beta.
The loose state boxes are those of the yapss example, inactive at the optimum. The published
optimum is beta = 0.0635869566 1/s (yapss, to 1e-5).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca
import numpy as np

from soaring_sim.optimal.collocation import Guess, Ocp, Solution, solve

BETA_PUBLISHED_PER_S = 0.0635869566
M_SLUG = 5.6
S_FT2 = 45.09703
CD0 = 0.00873
K_INDUCED = 0.045
G_FTPS2 = 32.2
RHO_SLUGPFT3 = 0.002378
CL_MAX = 1.5
N_MIN, N_MAX = -2.0, 5.0
T_F_MIN_S, T_F_MAX_S = 10.0, 30.0
X, Y, H, V, GAMMA, PSI = range(6)


def dynamics(x: ca.SX, u: ca.SX, p: ca.SX) -> ca.SX:
    """The benchmark's equations of motion: state (x, y, h, V, gamma, psi), controls (C_L, phi),
    parameter beta."""
    v, gamma, psi = x[V], x[GAMMA], x[PSI]
    cl, phi, beta = u[0], u[1], p[0]
    q_s = 0.5 * RHO_SLUGPFT3 * v**2 * S_FT2
    lift, drag = q_s * cl, q_s * (CD0 + K_INDUCED * cl**2)
    hdot = v * ca.sin(gamma)
    wdot = beta * hdot
    cos_g, sin_g, cos_p, sin_p = ca.cos(gamma), ca.sin(gamma), ca.cos(psi), ca.sin(psi)
    return ca.vertcat(
        v * cos_g * sin_p + beta * x[H],
        v * cos_g * cos_p,
        hdot,
        -drag / M_SLUG - G_FTPS2 * sin_g - wdot * cos_g * sin_p,
        (lift * ca.cos(phi) - M_SLUG * G_FTPS2 * cos_g + M_SLUG * wdot * sin_g * sin_p)
        / (M_SLUG * v),
        (lift * ca.sin(phi) - M_SLUG * wdot * cos_p) / (M_SLUG * v * cos_g),
    )


def load_factor(x: ca.SX, u: ca.SX, p: ca.SX) -> ca.SX:
    """L / (m g)."""
    return 0.5 * RHO_SLUGPFT3 * S_FT2 * u[0] * x[V] ** 2 / (M_SLUG * G_FTPS2)


def problem() -> Ocp:
    """The benchmark as an ``Ocp`` (scales as in the yapss example)."""
    deg = math.radians(1.0)
    origin_lb = [0.0, 0.0, 0.0, 10.0, -75 * deg, -225 * deg]
    origin_ub = [0.0, 0.0, 0.0, 350.0, 75 * deg, 225 * deg]
    return Ocp(
        dynamics=dynamics,
        x_lb=[-1500.0, -1000.0, 0.0, 10.0, -75 * deg, -225 * deg],
        x_ub=[1500.0, 1000.0, 1000.0, 350.0, 75 * deg, 225 * deg],
        x_initial_lb=origin_lb, x_initial_ub=origin_ub,
        x_final_lb=origin_lb, x_final_ub=origin_ub,
        u_lb=[0.0, -75 * deg], u_ub=[CL_MAX, 75 * deg],
        p_lb=[0.0], p_ub=[1.0],
        t_f_lb_s=T_F_MIN_S, t_f_ub_s=T_F_MAX_S,
        mayer=lambda x0, xf, t_f, p: p[0] / 0.1,
        path=load_factor, path_lb=[N_MIN], path_ub=[N_MAX],
        boundary=lambda x0, xf, t_f, p: ca.vertcat(xf[V] - x0[V], xf[GAMMA] - x0[GAMMA],
                                                   xf[PSI] - x0[PSI]),
        boundary_lb=[0.0, 0.0, 2 * math.pi], boundary_ub=[0.0, 0.0, 2 * math.pi],
        x_scale=[1000.0, 1000.0, 1000.0, 200.0, 1.0, 6.0], u_scale=[1.0, 1.0], p_scale=[0.1],
        t_f_scale_s=30.0,
    )


def initial_guess(t_f_s: float = 24.0, samples: int = 50) -> Guess:
    """The yapss example's guess: a tilted ellipse at 150 ft/s, gamma 0, psi turning 360 deg,
    C_L 0.5, bank 45 deg, beta 0.08 1/s (deliberately not consistent)."""
    t = np.linspace(0.0, t_f_s, samples)
    turn = 2 * np.pi * t / t_f_s
    x = 600.0 * (np.cos(turn) - 1.0)
    states = np.column_stack([x, -200.0 * np.sin(turn), -0.7 * x, np.full_like(t, 150.0),
                              np.zeros_like(t), turn])
    controls = np.column_stack([np.full_like(t, 0.5), np.full_like(t, math.radians(45.0))])
    return Guess(t_s=t, x=states, u=controls, p=[0.08])


@dataclass(frozen=True, kw_only=True)
class BenchmarkResult:
    """The solved loop and its least wind gradient beta against the published value."""

    solution: Solution
    beta_per_s: float

    @property
    def relative_error(self) -> float:
        return self.beta_per_s / BETA_PUBLISHED_PER_S - 1.0

    def line(self) -> str:
        s = self.solution
        return (f'Zhao/Darby loop: beta {self.beta_per_s:.10f} 1/s (published '
                f'{BETA_PUBLISHED_PER_S}, error {self.relative_error:+.3%}), t_f {s.t_f_s:.3f} s, '
                f'IPOPT {s.status} in {s.iterations} iterations, {s.solve_s:.2f} s')


def solve_benchmark(n_intervals: int = 50) -> BenchmarkResult:
    """Solve the benchmark on ``n_intervals`` Hermite-Simpson intervals."""
    solution = solve(problem(), initial_guess(), n_intervals=n_intervals)
    return BenchmarkResult(solution=solution, beta_per_s=float(solution.p[0]))
