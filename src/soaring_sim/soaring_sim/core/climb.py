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
windward climb: the end of a ``climb`` flight, a phase event the guidance senses in a
``cycles`` flight); stall: V_a fell to V_min_mps; ground_strike: z fell to h0; time_limit: t_max_s
reached (the horizon of a flight of cycles); diverged: a state became non-finite. All but
climb_end are terminal in every flight."""


@dataclass(frozen=True, kw_only=True)
class Plant:
    """Everything the vehicle step needs, precomputed once from a config: the airframe and
    wind, the step, the C_L and roll limits (rad, rad/s), the stall and time limits, and
    whether the top of the climb ends the flight (``stops_at_top``: 1.0 for a ``climb``
    flight, 0.0 for ``cycles``)."""

    airframe: Airframe
    wind: LogWind
    dt_s: float
    CL_min: float
    CL_max: float
    V_min_mps: float
    t_max_s: float
    phi_max_rad: float = math.pi / 2.0
    roll_rate_max_radps: float = math.inf
    stops_at_top: float = 1.0
    z_floor_m: float = 0.0

    @classmethod
    def from_config(cls, config: ClimbConfig) -> Plant:
        phi_max_deg, roll_rate_max_degps = config.roll_limits()
        return cls(
            airframe=config.airframe(),
            wind=config.wind(),
            dt_s=config.dt_s,
            CL_min=config.CL_min,
            CL_max=config.CL_max,
            V_min_mps=config.V_min_mps,
            t_max_s=config.t_max_s,
            phi_max_rad=math.radians(phi_max_deg),
            roll_rate_max_radps=math.radians(roll_rate_max_degps),
            stops_at_top=1.0 if config.flight == 'climb' else 0.0,
            z_floor_m=config.z_floor_m,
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


def limited_roll_rate(x: FloatArray, u_phi_radps: FloatArray | float,
                      plant: Plant) -> FloatArray:
    """The commanded roll rate within the plant's roll-rate limit, zeroed where the bank sits
    on its limit and the command pushes past it."""
    u = np.minimum(np.maximum(np.asarray(u_phi_radps, dtype=np.float64),
                              -plant.roll_rate_max_radps), plant.roll_rate_max_radps)
    blocked = ((x[PHI] >= plant.phi_max_rad) & (u > 0.0)) | \
        ((x[PHI] <= -plant.phi_max_rad) & (u < 0.0))
    return np.where(blocked, 0.0, u)


def advance(x: FloatArray, u_CL_per_s: FloatArray | float, plant: Plant,
            u_phi_radps: FloatArray | float = 0.0) -> FloatArray:
    """x_{k+1} from x_k under the held commands: the lift rate and the roll rate (0 in the
    paper's climbs).

    Each command is limited once, at x_k, and held over the step; C_L and the bank are then
    clipped to their limits, so a command that would carry them past a limit stops them there
    (with the roll rate 0 the bank stays exactly where it was). One state (8,) is stepped on
    Python floats (SCALAR_MATH, the same arithmetic), a batch (8, N) with numpy.
    """
    u_CL = limited_lift_rate(x, u_CL_per_s, plant)
    u_phi = limited_roll_rate(x, u_phi_radps, plant)
    if np.ndim(x) == 1:
        held = (float(u_phi), float(u_CL))

        def rhs(xs: FloatArray, u: tuple) -> FloatArray:  # NaN where math raises: diverged
            return on_one_state(state_derivative, xs, N_STATES, u[0], u[1], plant.airframe,
                                plant.wind)
    else:
        held = (u_phi, u_CL)

        def rhs(xs: FloatArray, u: tuple) -> FloatArray:
            return state_derivative(xs, u[0], u[1], plant.airframe, plant.wind)

    x_next = rk4_step(rhs, x, plant.dt_s, held)
    x_next[CL] = np.minimum(np.maximum(x_next[CL], plant.CL_min), plant.CL_max)  # np.clip, faster
    x_next[PHI] = np.minimum(np.maximum(x_next[PHI], -plant.phi_max_rad), plant.phi_max_rad)
    return x_next


END_CHECKS = ('time_limit', 'climb_end', 'stall', 'ground_strike', 'diverged')
"""The ends ``end_checks`` tests, in its order: lowest precedence first."""


def end_checks(x_prev: FloatArray, x: FloatArray, t_s: float, plant: Plant) -> tuple[Any, ...]:
    """Whether the climb ends at ``x`` (reached from ``x_prev``) for each reason of END_CHECKS,
    in that order (time limit, climb end, stall, ground strike, diverged). A hit is a bool for
    one state ``(8,)`` and a boolean array for a batch ``(8, N)``."""
    return (
        t_s >= plant.t_max_s - 1e-9 * plant.dt_s,
        (x_prev[GAMMA] > 0.0) & (x[GAMMA] <= 0.0) & (plant.stops_at_top > 0.5),
        x[VA] <= plant.V_min_mps,
        (x[Z] <= plant.wind.h0_m) | (x[Z] <= plant.z_floor_m),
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


def step_vehicle(x: FloatArray, u_CL_per_s: float, k: int, plant: Plant,
                 u_phi_radps: float = 0.0) -> tuple[FloatArray, str | None]:
    """Step k -> k+1 of a lockstep run: (x_{k+1}, why the flight ends there or None).

    The dynamics node and the in-process loop both step the vehicle through this one function.
    """
    x_next = advance(x, u_CL_per_s, plant, u_phi_radps)
    return x_next, end_reason(x, x_next, step_time_s(k + 1, plant.dt_s), plant)
