"""The periodic dynamic-soaring cycle of least wind on the project's own model.

Zhao (2004)'s minimum-shear problem (``zhao_benchmark`` solves it for Zhao's glider), posed on
``soaring_sim.core.model.state_derivative`` (on CasADi symbols) in the log wind
``core.model.LogWind``: the least VW_ref for which a cycle exists that repeats itself.

- State (x, y, z, V_a, gamma, psi, phi, C_L), controls u = (dphi/dt, dC_L/dt), the decision
  parameter VW_ref (m/s), the period T free in ``period_bounds_s``.
- Periodic: z, V_a, gamma, phi, C_L at T equal their values at 0 (so the energy repeats too);
  psi(T) - psi(0) = ``heading_change_deg``; x(0) = y(0) = 0, the position free at T.
- psi(0) = 0 (across the wind, toward +x) fixes the cycle's phase, which a shift in time leaves
  periodic. No cycle is lost: a loop's heading passes every angle, and an S that gains energy
  faces upwind and downwind, so its heading crosses 0 or 180 deg, and the model's mirror symmetry
  (x -> -x, psi -> 180 deg - psi, phi -> -phi) maps 180 to 0 (and a +360 loop to a -360 one).
- C_L in ``CL_bounds``, or fixed at ``CL_fixed`` with dC_L/dt = 0 (the roll-only cycle);
  |n| <= ``n_max`` at every node and midpoint; z >= ``z_min_m``; V_a >= ``V_min_mps``;
  |gamma|, |phi|, |dphi/dt|, |dC_L/dt| within their bounds (``cycle_result.CycleProblem``).
- Minimise VW_ref plus ``RATE_WEIGHT`` times the integral of (dphi/dt)^2 + (dC_L/dt)^2, which
  keeps the rates unique where a bound holds a state (it moves VW_ref by 4e-5 m/s for WAN); the
  reported VW_ref is the parameter alone. 60 intervals put VW_ref within 3e-4 m/s of 120's.

While the bird stays above h0 the dynamics see the wind only through its shear scale
VW_ref / ln(z_ref / h0) (the wind speed moves the position alone), so two profiles share one
optimal cycle, at VW_ref in the ratio of their ln(z_ref / h0) (Richardson's to Pennycuick's:
0.5609).

Why ``z_min_m`` = 1 m: the log law's shear VW_ref / (z ln(z_ref / h0)) grows without bound toward
the surface, so without a floor the lower turn would skim ever closer to h0 and the least wind
fall with it, an artefact of the profile. One metre is about how far a banked bird's lower
wingtip reaches below its body (a semi-span of 1.1-1.5 m times sin 70 deg, the bank of the
lower turn): the lowest floor at which a wingtip stays near the sea, optimistic rather than a
safe clearance. The floor is always reached and sets the answer: WAN needs 8.36, 9.61, 11.90,
15.25, 22.57 m/s with floors of 0.3, 0.5, 1, 2, 5 m.

Guess: ``cycle_guess``'s analytic S or loop over each of ``GUESS_PERIODS_S``; the least
successful VW_ref wins. Measured (60 intervals, defaults, Pennycuick's profile; 0.35-0.6 s a
start on the shared 2-core machine, up to 2 s under load), VW_ref_min m/s (period s): the S,
WAN 11.903 (8.44), BBA 12.261 (7.64), GHA 12.075 (7.62), its heading swinging 137-139 deg;
C_L fixed at 1: 12.430, 12.840, 12.641; loops: 12.330, 12.651, 12.465. The S needs the least
wind for every species, so it is the default. Both starts converged for every species, profile,
shape and C_L (at C_L fixed at 0.6 only the 8 s start did); the S is the same from guessed
periods of 5-24 s, swings of 30-110 deg and heights of 3-16 m. With +-360 deg at fixed C_L a
second cycle exists, the loop with an S added (about twice the period, phi on its bound: BBA's
14.6 s at 13.10 m/s against the pure loop's 13.37), which a start finds or not by its guess.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Any

import casadi as ca
import numpy as np
from scipy.optimize import minimize_scalar

from soaring_sim.core.model import (
    CL,
    GAMMA,
    N_STATES,
    PHI,
    PSI,
    VA,
    Airframe,
    LogWind,
    X,
    Y,
    Z,
    load_factor,
    state_derivative,
    total_energy_J,
)
from soaring_sim.core.species import get_airframe
from soaring_sim.optimal.casadi_math import CASADI_MATH
from soaring_sim.optimal.collocation import Guess, Ocp, solve
from soaring_sim.optimal.cycle_guess import cycle_guess
from soaring_sim.optimal.cycle_result import CycleProblem, LeastWindCycle

PERIODIC = (Z, VA, GAMMA, PHI, CL)
RATE_WEIGHT = 1e-4
"""Weight of the rate regularisation: m/s of VW_ref per unit of the integral of
(dphi/dt)^2 + (dC_L/dt)^2 (rad^2/s and 1/s)."""
X_SCALE = (100.0, 100.0, 10.0, 20.0, 1.0, 3.0, 1.0, 1.0)
"""Typical magnitudes of the state (m, m/s, rad) for the solver's scaling."""
GUESS_PERIODS_S = (8.0, 12.0)
GUESS_HEIGHT_GAIN_M = 8.0
GUESS_CLEARANCE_M = 0.5


@dataclass(frozen=True, kw_only=True)
class _SymbolicLogWind(LogWind):
    """A ``LogWind`` whose VW_ref is a CasADi symbol: the shear scale is the unit wind's times
    VW_ref (the profile is linear in VW_ref), not numpy's on a symbol."""

    def __post_init__(self) -> None:
        unit = LogWind(VW_ref_mps=1.0, z_ref_m=self.z_ref_m, h0_m=self.h0_m)
        object.__setattr__(self, 'shear_scale_mps', self.VW_ref_mps * unit.shear_scale_mps)


def cycle_ocp(problem: CycleProblem) -> Ocp:
    """The collocation problem of ``problem`` (module docstring), parameter p = (VW_ref,)."""
    airframe, deg = problem.airframe, math.radians(1.0)
    lb, ub = np.full(N_STATES, -np.inf), np.full(N_STATES, np.inf)
    lb[Z], lb[VA] = problem.z_min_m, problem.V_min_mps
    lb[GAMMA], ub[GAMMA] = -problem.gamma_max_deg * deg, problem.gamma_max_deg * deg
    lb[PHI], ub[PHI] = -problem.phi_max_deg * deg, problem.phi_max_deg * deg
    lb[CL], ub[CL] = problem.CL_box
    first_lb, first_ub = lb.copy(), ub.copy()
    first_lb[[X, Y, PSI]] = first_ub[[X, Y, PSI]] = 0.0
    CL_rate = 0.0 if problem.CL_fixed is not None else problem.CL_rate_max_per_s
    roll_rate = problem.roll_rate_max_degps * deg
    # with C_L fixed its periodicity holds by itself: kept, it would make a dependent constraint
    ends = [i for i in PERIODIC if not (i == CL and problem.CL_fixed is not None)] + [PSI]
    turn = [0.0] * (len(ends) - 1) + [math.radians(problem.heading_change_deg)]

    def wind(VW_ref: ca.SX) -> LogWind:
        return _SymbolicLogWind(VW_ref_mps=VW_ref, z_ref_m=problem.z_ref_m, h0_m=problem.h0_m)

    return Ocp(
        dynamics=lambda x, u, p: state_derivative(x, u[0], u[1], airframe, wind(p[0]),
                                                  xp=CASADI_MATH),
        x_lb=lb, x_ub=ub, x_initial_lb=first_lb, x_initial_ub=first_ub,
        u_lb=[-roll_rate, -CL_rate], u_ub=[roll_rate, CL_rate], p_lb=[0.0], p_ub=[np.inf],
        t_f_lb_s=problem.period_bounds_s[0], t_f_ub_s=problem.period_bounds_s[1],
        mayer=lambda x_first, x_last, t_f, p: p[0],
        lagrange=lambda x, u, p: RATE_WEIGHT * (u[0] ** 2 + u[1] ** 2),
        path=lambda x, u, p: load_factor(x, airframe),
        path_lb=[-problem.n_max], path_ub=[problem.n_max],
        boundary=lambda x0, xT, t_f, p: ca.vertcat(*[xT[i] - x0[i] for i in ends]),
        boundary_lb=turn, boundary_ub=turn,
        x_scale=X_SCALE, u_scale=[roll_rate, max(CL_rate, 1.0)], p_scale=[5.0],
        t_f_scale_s=10.0,
    )


def analytic_guess(problem: CycleProblem, period_s: float) -> Guess:
    """``cycle_guess``'s cycle for ``problem`` over ``period_s`` (held within the bounds)."""
    return cycle_guess(problem.airframe, problem.wind(0.0),
                       heading_change_deg=problem.heading_change_deg,
                       period_s=float(np.clip(period_s, *problem.period_bounds_s)),
                       z_low_m=problem.z_min_m + GUESS_CLEARANCE_M,
                       height_gain_m=GUESS_HEIGHT_GAIN_M, CL_bounds=problem.CL_box,
                       phi_max_deg=problem.phi_max_deg, CL_fixed=problem.CL_fixed)


def warm_guess(cycle: LeastWindCycle) -> Guess:
    """A solved cycle as the guess of a neighbouring problem."""
    return Guess(t_s=cycle.t_s, x=cycle.states, u=cycle.controls, p=[cycle.VW_ref_mps])


def solve_cycle_problem(problem: CycleProblem, guesses: list[tuple[str, Guess]]
                        ) -> LeastWindCycle:
    """Solve ``problem`` from each (label, guess); the successful least VW_ref wins (else the
    least of the failures, its status saying so)."""
    started = time.perf_counter()
    ocp = cycle_ocp(problem)
    solutions = [(label, solve(ocp, guess, n_intervals=problem.n_intervals))
                 for label, guess in guesses]
    best = min((s for _, s in solutions), key=lambda s: (not s.success, float(s.p[0])))
    states = best.x.T
    return LeastWindCycle(
        problem=problem, solution=best,
        E_J=np.asarray(total_energy_J(states, problem.airframe)),
        n=np.asarray(load_factor(states, problem.airframe)),
        starts=tuple((label, float(s.p[0]) if s.success else None) for label, s in solutions),
        wall_s=time.perf_counter() - started)


def solve_least_wind_cycle(*, airframe: Airframe | str = 'WAN',
                           guess_periods_s: tuple[float, ...] = GUESS_PERIODS_S,
                           warm_start: LeastWindCycle | None = None,
                           **settings: Any) -> LeastWindCycle:
    """The periodic cycle of least VW_ref for ``airframe`` (an ``Airframe`` or a species name,
    default WAN), with ``settings`` the keyword fields of ``CycleProblem`` (defaults and units
    there), solved from the analytic guess over each of ``guess_periods_s`` (s) and from
    ``warm_start`` if given (a solved cycle of a neighbouring problem; ``guess_periods_s=()``
    with it solves from it alone)."""
    if isinstance(airframe, str):
        airframe = get_airframe(airframe)
    problem = CycleProblem(airframe=airframe, **settings)
    guesses = [(f'analytic {T:g} s', analytic_guess(problem, float(T))) for T in guess_periods_s]
    if warm_start is not None:
        guesses.append((f'warm {warm_start.period_s:.3g} s', warm_guess(warm_start)))
    if not guesses:
        raise ValueError('no guess: guess_periods_s is empty and no warm_start is given')
    return solve_cycle_problem(problem, guesses)


def best_fixed_CL_cycle(*, CL_search: tuple[float, float] = (0.5, 1.5),
                        CL_tolerance: float = 0.005, **options: Any) -> LeastWindCycle:
    """The roll-only cycle at the fixed C_L that needs the least wind: a bounded scalar search
    over C_L in ``CL_search`` (to ``CL_tolerance``) of ``solve_least_wind_cycle(CL_fixed=...)``
    (``options`` its other keywords), each solve also warm-started from the nearest C_L solved.
    A local search: where cycles of two shapes compete, it may miss the other's minimum."""
    solved: dict[float, LeastWindCycle] = {}

    def least_wind(CL_value: float) -> float:
        nearest = solved[min(solved, key=lambda c: abs(c - CL_value))] if solved else None
        cycle = solve_least_wind_cycle(CL_fixed=float(CL_value), warm_start=nearest, **options)
        solved[float(CL_value)] = cycle
        return cycle.VW_ref_mps if cycle.success else math.inf

    minimize_scalar(least_wind, bounds=CL_search, method='bounded',
                    options={'xatol': CL_tolerance})
    return min(solved.values(), key=lambda c: (not c.success, c.VW_ref_mps))
