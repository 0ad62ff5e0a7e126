"""Fly a collocation optimum open loop through the simulator's own step, as a check.

The optimal dC_L/dt is the Hermite-Simpson control (quadratic through node, midpoint, node on
each interval); each step of ``soaring_sim.core.climb.advance`` (RK4, command held, C_L limits)
holds its mean over the step (Simpson's rule), so C_L follows the collocation exactly and what
differs is the discretisation of the rest of the state and the open-loop drift.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from soaring_sim.core.climb import Plant, advance
from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.model import FloatArray
from soaring_sim.optimal.collocation import Solution


def control_at(solution: Solution, t_s: FloatArray | float, column: int = 0) -> FloatArray:
    """The Hermite-Simpson control at times ``t_s`` (quadratic on each interval)."""
    t = np.clip(np.asarray(t_s, dtype=float), 0.0, solution.t_f_s)
    n_intervals = (len(solution.t_s) - 1) // 2
    h = solution.t_f_s / n_intervals
    k = np.minimum((t // h).astype(int), n_intervals - 1)
    s = t / h - k  # 0 .. 1 within interval k
    u = solution.u[:, column]
    u0, um, u1 = u[2 * k], u[2 * k + 1], u[2 * k + 2]
    return u0 * (1 - s) * (1 - 2 * s) + um * 4 * s * (1 - s) + u1 * s * (2 * s - 1)


def replay(config: ClimbConfig, solution: Solution,
           CL_bounds: tuple[float, float] | None = None) -> tuple[FloatArray, FloatArray]:
    """(t_s, x (M, 8)): the optimal lift-rate history flown from the optimum's initial state with
    the simulator's step, shrunk from ``config.dt_s`` so that t_f is a whole number of steps.

    The step clips C_L to ``CL_bounds`` (the solve's; default the config's [CL_min, CL_max]),
    so an optimum posed without a C_L box is flown without one too."""
    steps = max(1, math.ceil(solution.t_f_s / config.dt_s - 1e-9))
    plant = dataclasses.replace(Plant.from_config(config), dt_s=solution.t_f_s / steps)
    if CL_bounds is not None:
        plant = dataclasses.replace(plant, CL_min=CL_bounds[0], CL_max=CL_bounds[1])
    dt = plant.dt_s
    x = solution.x[0].copy()
    xs = [x]
    for k in range(steps):
        t0 = k * dt
        u = control_at(solution, [t0, t0 + dt / 2, t0 + dt])
        x = advance(x, (u[0] + 4 * u[1] + u[2]) / 6, plant)
        xs.append(x)
    return np.arange(steps + 1) * dt, np.array(xs)
