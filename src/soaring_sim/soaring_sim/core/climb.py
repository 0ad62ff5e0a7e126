"""One step of a windward climb: the step the dynamics node takes (the loop: core.loop).

Step k of a lockstep run, in the graph and here alike:
  1. the vehicle reports state x_k at t_k = k dt (with edot and Wdot computed from it);
  2. the sensor measures J_k from x_k;
  3. the ESC answers with u_k = dC_L/dt at t_k;
  4. the vehicle integrates one RK4 step with u_k held, giving x_{k+1}, then checks the end.
The final state is also measured and answered, so every stream has one message per state.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from soaring_common.simtime import step_time_s
from soaring_sim.core.config import ClimbConfig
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
    on_one_state,
    state_derivative,
)

END_REASONS = ('climb_end', 'stall', 'ground_strike', 'time_limit', 'diverged')
"""climb_end: the flight path angle has come back down to 0 after climbing (the top of the
windward climb); stall: V_a fell to V_min_mps; ground_strike: z fell to h0; time_limit: t_max_s
reached; diverged: a state became non-finite."""


@dataclass(frozen=True, kw_only=True)
class Plant:
    """Everything the vehicle step needs, precomputed once from a config."""

    airframe: Airframe
    wind: LogWind
    dt_s: float
    CL_min: float
    CL_max: float
    V_min_mps: float
    t_max_s: float

    @classmethod
    def from_config(cls, config: ClimbConfig) -> Plant:
        return cls(
            airframe=config.airframe(),
            wind=config.wind(),
            dt_s=config.dt_s,
            CL_min=config.CL_min,
            CL_max=config.CL_max,
            V_min_mps=config.V_min_mps,
            t_max_s=config.t_max_s,
        )


def initial_state(config: ClimbConfig) -> FloatArray:
    """x_0 at (0, 0, z0) with the configured speed, angles and C_L."""
    x = np.zeros(N_STATES)
    x[Z] = config.z0_m
    x[VA] = config.V0_mps
    x[GAMMA] = math.radians(config.gamma0_deg)
    x[PSI] = math.radians(config.psi0_deg)
    x[PHI] = math.radians(config.phi_deg)
    x[CL] = config.CL0
    return x


def limited_lift_rate(x: FloatArray, u_CL_per_s: FloatArray | float, plant: Plant) -> FloatArray:
    """The commanded dC_L/dt, zeroed where C_L sits on a limit and the command pushes past it."""
    return lift_rate_within_limits(x[CL], u_CL_per_s, plant)


def on_lift_limit(C_L: FloatArray | float, CL_min: float, CL_max: float) -> FloatArray:
    """Whether ``C_L`` sits on a limit of [CL_min, CL_max] (the time a climb spends there is
    time its controller does not steer)."""
    return (C_L <= CL_min) | (C_L >= CL_max)


def lift_rate_within_limits(C_L: FloatArray | float, u_CL_per_s: FloatArray | float,
                            plant: Plant) -> FloatArray:
    """dC_L/dt zeroed where ``C_L`` sits on a limit of ``plant`` and the command pushes past it
    (the point mass's C_L, or a JSBSim aircraft's C_L target)."""
    u = np.asarray(u_CL_per_s, dtype=np.float64)
    blocked = ((C_L >= plant.CL_max) & (u > 0.0)) | ((C_L <= plant.CL_min) & (u < 0.0))
    return np.where(blocked, 0.0, u)


def advance(x: FloatArray, u_CL_per_s: FloatArray | float, plant: Plant) -> FloatArray:
    """x_{k+1} from x_k under a held lift-rate command (roll rate 0, as in the paper).

    The command is limited once, at x_k, and held over the step; C_L is then clipped to its
    limits, so a command that would carry C_L past a limit stops it there. One state (8,) is
    stepped on Python floats (SCALAR_MATH, the same arithmetic), a batch (8, N) with numpy.
    """
    u_CL = limited_lift_rate(x, u_CL_per_s, plant)
    if np.ndim(x) == 1:
        u_CL = float(u_CL)

        def rhs(xs: FloatArray, u: float) -> FloatArray:  # NaN where math raises: diverged
            return on_one_state(state_derivative, xs, N_STATES, 0.0, u, plant.airframe,
                                plant.wind)
    else:
        def rhs(xs: FloatArray, u: FloatArray) -> FloatArray:
            return state_derivative(xs, 0.0, u, plant.airframe, plant.wind)

    x_next = rk4_step(rhs, x, plant.dt_s, u_CL)
    x_next[CL] = np.minimum(np.maximum(x_next[CL], plant.CL_min), plant.CL_max)  # np.clip, faster
    return x_next


END_CHECKS = ('time_limit', 'climb_end', 'stall', 'ground_strike', 'diverged')
"""The ends ``end_checks`` tests, in its order: lowest precedence first."""


def end_checks(x_prev: FloatArray, x: FloatArray, t_s: float, plant: Plant) -> tuple[Any, ...]:
    """Whether the climb ends at ``x`` (reached from ``x_prev``) for each reason of END_CHECKS,
    in that order (time limit, climb end, stall, ground strike, diverged). A hit is a bool for
    one state ``(8,)`` and a boolean array for a batch ``(8, N)``."""
    return (
        t_s >= plant.t_max_s - 1e-9 * plant.dt_s,
        (x_prev[GAMMA] > 0.0) & (x[GAMMA] <= 0.0),
        x[VA] <= plant.V_min_mps,
        x[Z] <= plant.wind.h0_m,
        ~all_finite(x),
    )


def all_finite(x: FloatArray) -> Any:
    """Whether every component of each state is finite: a bool for one state (8,), a boolean
    array for a batch (8, N) (the compiled engine has its own for its one state)."""
    return np.isfinite(x).all(axis=0)


def end_codes(x_prev: FloatArray, x: FloatArray, t_s: float, plant: Plant) -> np.ndarray:
    """Why each climb ends at ``x`` (reached from ``x_prev``): 1 + index in END_REASONS, or 0
    to go on; the checks of ``end_checks``, later ones taking precedence."""
    codes = np.zeros(np.shape(x)[1:], dtype=np.int8)
    for name, hit in zip(END_CHECKS, end_checks(x_prev, x, t_s, plant), strict=True):
        codes = np.where(hit, END_REASONS.index(name) + 1, codes).astype(np.int8)
    return codes


def end_reason(x_prev: FloatArray, x: FloatArray, t_s: float, plant: Plant) -> str | None:
    """Why the climb ends at state ``x`` (reached from ``x_prev``), or None to go on: the
    ``end_checks`` hit of highest precedence."""
    for name, hit in reversed(tuple(zip(END_CHECKS, end_checks(x_prev, x, t_s, plant),
                                        strict=True))):
        if hit:
            return name
    return None


def step_vehicle(x: FloatArray, u_CL_per_s: float, k: int,
                 plant: Plant) -> tuple[FloatArray, str | None]:
    """Step k -> k+1 of a lockstep run: (x_{k+1}, why the climb ends there or None).

    The dynamics node and the in-process loop both step the vehicle through this one function.
    """
    x_next = advance(x, u_CL_per_s, plant)
    return x_next, end_reason(x, x_next, step_time_s(k + 1, plant.dt_s), plant)
