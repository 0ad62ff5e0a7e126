"""The least-wind cycle asked and answered: ``CycleProblem`` (its settings, checked on
construction), ``LeastWindCycle`` (IPOPT's cycle, its figures and rows), and its re-flight.

``replay_path`` flies the cycle open loop with the project's own integrator,
``core.integrator.rk4_step`` on ``core.model.state_derivative``, from its start state, both
controls held over each step at the mean of their Hermite-Simpson interpolant (as
``optimal.replay`` flies the climb), C_L unclipped: what differs from the collocation is only
the discretisation, grown by the open-loop drift of the cycle.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from soaring_sim.core.config import CLIMB_SETTINGS
from soaring_sim.core.integrator import rk4_step
from soaring_sim.core.model import (
    CL,
    GAMMA,
    PHI,
    PSI,
    STATE_NAMES,
    VA,
    Airframe,
    FloatArray,
    LogWind,
    X,
    Y,
    Z,
    state_derivative,
)
from soaring_sim.optimal.collocation import Solution
from soaring_sim.optimal.replay import control_at

HEADING_CHANGES_DEG = (0.0, 360.0, -360.0)


@dataclass(frozen=True, kw_only=True)
class CycleProblem:
    """The settings of one least-wind cycle, checked on construction (one-line ValueErrors)."""

    airframe: Airframe
    z_ref_m: float = CLIMB_SETTINGS['z_ref_m'].default
    """Reference height of the log wind, m (the climb default, Pennycuick's 31.5)."""
    h0_m: float = CLIMB_SETTINGS['h0_m'].default
    """Roughness height, m (the climb default, 1e-3)."""
    CL_bounds: tuple[float, float] = (0.0, 1.5)
    """C_L interval (the paper's)."""
    n_max: float = 3.0
    """Largest |load factor| L / (m g) (the paper's)."""
    z_min_m: float = 1.0
    """Height floor of the lower turn, m, above h0 (why 1 m: ``cycle_ocp``)."""
    phi_max_deg: float = 80.0
    """Largest |bank|, deg."""
    roll_rate_max_degps: float = 120.0
    """Largest |dphi/dt|, deg/s."""
    CL_rate_max_per_s: float = 10.0
    """Largest |dC_L/dt|, 1/s (as ``climb_ocp``)."""
    V_min_mps: float = CLIMB_SETTINGS['V_min_mps'].default
    """Stall floor of the airspeed, m/s (the climb default, 4)."""
    gamma_max_deg: float = 80.0
    """Largest |flight path angle|, deg (keeps 1 / cos(gamma) finite)."""
    period_bounds_s: tuple[float, float] = (4.0, 30.0)
    """Bounds of the free period T, s (inactive at the optima, 7-16 s)."""
    heading_change_deg: float = 0.0
    """psi(T) - psi(0), deg: 0 (a travelling S, the default: less wind) or +-360 (a loop)."""
    CL_fixed: float | None = None
    """None: C_L free; a number in CL_bounds: C_L held there (dC_L/dt = 0)."""
    n_intervals: int = 60
    """Hermite-Simpson intervals over the period."""

    def __post_init__(self) -> None:
        _check_problem(self)

    def wind(self, VW_ref_mps: float) -> LogWind:
        """The log wind of this profile at ``VW_ref_mps`` (m/s)."""
        return LogWind(VW_ref_mps=VW_ref_mps, z_ref_m=self.z_ref_m, h0_m=self.h0_m)

    @property
    def CL_box(self) -> tuple[float, float]:
        """The C_L interval the cycle keeps to: the bounds, or the fixed value twice."""
        return self.CL_bounds if self.CL_fixed is None else (self.CL_fixed, self.CL_fixed)


def _check_problem(p: CycleProblem) -> None:
    def refuse(condition: bool, message: str) -> None:
        if not condition:
            raise ValueError(message)

    for name in ('z_ref_m', 'h0_m', 'n_max', 'roll_rate_max_degps', 'CL_rate_max_per_s',
                 'V_min_mps'):
        value = getattr(p, name)
        refuse(math.isfinite(value) and value > 0.0,
               f'{name} must be finite and > 0, got {value!r}')
    refuse(p.z_ref_m > p.h0_m, f'z_ref_m ({p.z_ref_m}) must be above h0_m ({p.h0_m})')
    refuse(math.isfinite(p.z_min_m) and p.z_min_m > p.h0_m,
           f'z_min_m ({p.z_min_m!r}) must be above h0_m ({p.h0_m}): the log wind is void below')
    lo, hi = p.CL_bounds
    refuse(lo < hi, f'CL_bounds must satisfy lower < upper, got {p.CL_bounds!r}')
    refuse(p.CL_fixed is None or (lo <= p.CL_fixed <= hi and p.CL_fixed > 0.0),
           f'CL_fixed ({p.CL_fixed!r}) must be > 0 and within CL_bounds {p.CL_bounds}')
    for name in ('phi_max_deg', 'gamma_max_deg'):
        refuse(0.0 < getattr(p, name) < 90.0,
               f'{name} must lie in (0, 90) deg, got {getattr(p, name)!r}')
    refuse(0.0 < p.period_bounds_s[0] <= p.period_bounds_s[1] < math.inf,
           f'period_bounds_s must satisfy 0 < lower <= upper < inf, got {p.period_bounds_s!r}')
    refuse(p.heading_change_deg in HEADING_CHANGES_DEG,
           f'heading_change_deg must be one of {HEADING_CHANGES_DEG}, got '
           f'{p.heading_change_deg!r}')
    refuse(p.n_intervals >= 4, f'n_intervals must be >= 4, got {p.n_intervals!r}')



@dataclass(frozen=True, kw_only=True)
class LeastWindCycle:
    """One solved cycle: its problem, IPOPT's grid (2N + 1 points: ``t_s``, ``states`` in
    ``STATE_NAMES`` order, ``controls`` dphi/dt in rad/s and dC_L/dt in 1/s), its figures.

    ``starts`` holds (the guess, VW_ref m/s or None where IPOPT failed) per start tried;
    ``wall_s`` the time of them all. ``crosswind_m`` is the displacement per cycle across the
    wind (+x), ``downwind_m`` along it (the wind blows toward -y: -y(T)).
    """

    problem: CycleProblem
    solution: Solution
    E_J: FloatArray = field(repr=False)
    n: FloatArray = field(repr=False)
    starts: tuple[tuple[str, float | None], ...] = ()
    wall_s: float = 0.0

    @property
    def VW_ref_mps(self) -> float:
        return float(self.solution.p[0])

    @property
    def period_s(self) -> float:
        return self.solution.t_f_s

    @property
    def t_s(self) -> FloatArray:
        return self.solution.t_s

    @property
    def states(self) -> FloatArray:
        return self.solution.x

    @property
    def controls(self) -> FloatArray:
        return self.solution.u

    @property
    def success(self) -> bool:
        return self.solution.success

    @property
    def crosswind_m(self) -> float:
        return float(self.states[-1, X] - self.states[0, X])

    @property
    def downwind_m(self) -> float:
        return float(self.states[0, Y] - self.states[-1, Y])

    def as_dict(self) -> dict[str, Any]:
        """The cycle's figures as one JSON-ready row (angles in deg)."""
        p, s, x = self.problem, self.solution, self.states
        return {
            'species': p.airframe.name, 'z_ref_m': p.z_ref_m, 'h0_m': p.h0_m,
            'heading_change_deg': p.heading_change_deg, 'CL_fixed': p.CL_fixed,
            'VW_ref_mps': self.VW_ref_mps, 'period_s': self.period_s,
            'E_start_J': float(self.E_J[0]), 'E_end_J': float(self.E_J[-1]),
            'crosswind_m': self.crosswind_m, 'downwind_m': self.downwind_m,
            'n_max': float(self.n.max()), 'z_min_m': float(x[:, Z].min()),
            'z_max_m': float(x[:, Z].max()), 'V_a_min_mps': float(x[:, VA].min()),
            'V_a_max_mps': float(x[:, VA].max()),
            'phi_max_deg': float(np.degrees(np.abs(x[:, PHI]).max())),
            'CL_min': float(x[:, CL].min()), 'CL_max': float(x[:, CL].max()),
            'status': s.status, 'success': s.success, 'iterations': s.iterations,
            'starts': [list(start) for start in self.starts], 'wall_s': self.wall_s,
        }

    def rows(self) -> list[dict[str, float]]:
        """The trajectory, one JSON-ready row per grid point: t_s, the state by
        ``STATE_NAMES``, u_phi_radps, u_CL_per_s and E_J."""
        return [{'t_s': float(t), **dict(zip(STATE_NAMES, map(float, x), strict=True)),
                 'u_phi_radps': float(u[0]), 'u_CL_per_s': float(u[1]), 'E_J': float(e)}
                for t, x, u, e in zip(self.t_s, self.states, self.controls, self.E_J,
                                      strict=True)]


REPLAY_DT_S = 0.005
"""Default step of the re-flight (s): the Richardson sweep's step (configs/richardson.yaml)."""
RETURN_STATES = {'z_m': Z, 'V_a_mps': VA, 'gamma_rad': GAMMA, 'phi_rad': PHI, 'C_L': CL}


def replay_path(cycle: LeastWindCycle, *, dt_s: float = REPLAY_DT_S
                ) -> tuple[FloatArray, FloatArray]:
    """(t_s (M,), x (M, 8)): one period flown open loop, the step shrunk from ``dt_s`` so that
    the period is a whole number of steps."""
    if not (math.isfinite(dt_s) and dt_s > 0.0):
        raise ValueError(f'dt_s must be finite and > 0, got {dt_s!r}')
    problem, solution = cycle.problem, cycle.solution
    airframe, wind = problem.airframe, problem.wind(cycle.VW_ref_mps)
    steps = max(1, math.ceil(cycle.period_s / dt_s - 1e-9))
    dt = cycle.period_s / steps

    def f(x: FloatArray, u: FloatArray) -> FloatArray:
        return state_derivative(x, u[0], u[1], airframe, wind)

    x = cycle.states[0].copy()
    xs = [x]
    for k in range(steps):
        t = k * dt + np.array([0.0, dt / 2, dt])
        u = [float(np.dot(control_at(solution, t, column), (1.0, 4.0, 1.0)) / 6.0)
             for column in (0, 1)]
        x = rk4_step(f, x, dt, np.array(u))
        xs.append(x)
    return np.arange(steps + 1) * dt, np.array(xs)


def replay_cycle(cycle: LeastWindCycle, *, dt_s: float = REPLAY_DT_S) -> FloatArray:
    """The state (8,) after one period flown open loop from the cycle's start (``replay_path``)."""
    return replay_path(cycle, dt_s=dt_s)[1][-1]


def return_error(cycle: LeastWindCycle, end_state: FloatArray) -> dict[str, float]:
    """``end_state`` less the cycle's start state in the periodic states (z_m, V_a_mps,
    gamma_rad, phi_rad, C_L) and in the heading less the heading change (psi_rad, wrapped to
    [-pi, pi))."""
    start = cycle.states[0]
    errors = {name: float(end_state[i] - start[i]) for name, i in RETURN_STATES.items()}
    turned = end_state[PSI] - start[PSI] - math.radians(cycle.problem.heading_change_deg)
    errors['psi_rad'] = float((turned + math.pi) % (2.0 * math.pi) - math.pi)
    return errors
