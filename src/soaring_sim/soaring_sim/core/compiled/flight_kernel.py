"""The compiled flight kernel: numba flies a batch of flights of cycles on its threads, one
flight per task, with twins of the same functions core.flights flies on numpy: the derived
quantities, the ESC law on both channels, the guidance (soaring_guidance.law.guidance_step),
the limited commands, RK4 over ``model.state_derivative`` and the end checks.

What it restates of core.flights, for one flight (tests/soaring_sim/core/test_flight_engines.py
holds the engines equal): the order of a state's bookkeeping (the guidance steps; a cycle it begins
closes the last one's ranges and opens its own at this state; the ranges and the running peaks
take the state; a flight ending here closes its open cycle), the clip of C_L and the bank after
the RK4 step, and the end codes' precedence (``kernel.end_code_of``).

Inputs and outputs are records: ``Flights`` (per flight; the guidance's numbers as the rows of
one array, in GuidanceParams' field order), the kernel's ``Settings`` and ``FlightRecords``
(written in place; ``cycle[f, i, c]``: core.flights' cycle fields in order).
"""

from __future__ import annotations

import dataclasses
import types as pytypes
from typing import Any, NamedTuple

import numba
import numpy as np
from numba.extending import overload

from esc_controller.law import lift_rate_command
from soaring_common.simtime import step_time_s
from soaring_guidance.law import GuidanceParams, guidance_step, initial_guidance
from soaring_sim.core.climb import end_checks, limited_lift_rate, limited_roll_rate, on_lift_limit
from soaring_sim.core.compiled.kernel import (
    E_ROW,
    N_ROW,
    AirframeTwin,
    GainsTwin,
    LogWindTwin,
    PlantTwin,
    derived,
    end_code_of,
    source_digest,
)
from soaring_sim.core.compiled.numba_types import inline, make_state, njit, with_cl, with_phi
from soaring_sim.core.compiled.twins import twin, twin_type
from soaring_sim.core.flights import CYCLE_RANGE_FIELDS, CYCLE_START_FIELDS, MAX_CYCLES
from soaring_sim.core.integrator import rk4_step
from soaring_sim.core.model import CL, GAMMA, PHI, PSI, VA, X, Y, Z, state_derivative

GUIDANCE_FIELDS = tuple(f.name for f in dataclasses.fields(GuidanceParams))
CYCLE_FIELDS = (*CYCLE_START_FIELDS, *CYCLE_RANGE_FIELDS)
RANGED = (Z, VA, CL, PHI)
"""The state rows whose least and largest value each cycle keeps, in CYCLE_RANGE_FIELDS
order (two fields each)."""


class Flights(NamedTuple):
    """Per flight i: its initial state ``x0[:, i]``, airframe, wind, the ESC's gains on both
    channels, the sensor's bias, the roll limits (rad, rad/s) and ``guide[:, i]``, the
    guidance's numbers (GUIDANCE_FIELDS order)."""

    x0: np.ndarray
    m_kg: np.ndarray
    S_m2: np.ndarray
    AR: np.ndarray
    CD0: np.ndarray
    oswald_e: np.ndarray
    VW_ref_mps: np.ndarray
    shear_scale_mps: np.ndarray
    omega_radps: np.ndarray
    a1: np.ndarray
    a2: np.ndarray
    dither_phase_deg: np.ndarray
    roll_omega_radps: np.ndarray
    roll_a1: np.ndarray
    roll_a2: np.ndarray
    roll_dither_phase_deg: np.ndarray
    bias: np.ndarray
    phi_max_rad: np.ndarray
    roll_rate_max_radps: np.ndarray
    guide: np.ndarray


class FlightSettings(NamedTuple):
    """Shared by the batch: the plant's limits and the objective's row of DERIVED_NAMES."""

    z_ref_m: float
    h0_m: float
    dt_s: float
    CL_min: float
    CL_max: float
    V_min_mps: float
    t_max_s: float
    z_floor_m: float
    source: int


class FlightRecords(NamedTuple):
    """Written per flight i (core.flights.FlightResult's fields of the same names);
    ``cycle[f, i, c]``: CYCLE_FIELDS[f] of cycle c."""

    end_code: np.ndarray
    steps: np.ndarray
    t_f_s: np.ndarray
    delta_E_J: np.ndarray
    E_end_J: np.ndarray
    n_max: np.ndarray
    CL_min: np.ndarray
    CL_max: np.ndarray
    limit_steps: np.ndarray
    cycles: np.ndarray
    x_end_m: np.ndarray
    y_end_m: np.ndarray
    cycle: np.ndarray


GuideTwin = twin_type(GuidanceParams)
law, limit, roll_limit, rk4, checks = (twin(lift_rate_command), twin(limited_lift_rate),
                                       twin(limited_roll_rate), twin(rk4_step), twin(end_checks))
stamp, at_limit = twin(step_time_s), twin(on_lift_limit)
guide_step, guide_start = twin(guidance_step), twin(initial_guidance)
_derivative = twin(state_derivative)


def _guide_of_source() -> str:
    """The source of ``guide_of``: GuideTwin from one column of ``guide`` (generated, so its
    arguments follow GuidanceParams' fields)."""
    args = ', '.join(f'guide[{j}, i]' for j in range(len(GUIDANCE_FIELDS)))
    return f'def guide_of(guide, i):\n    return GuideTwin({args})\n'


_scope: dict[str, Any] = {'GuideTwin': GuideTwin}
exec(_guide_of_source(), _scope)  # noqa: S102 (generated from the dataclass' own fields)
guide_of = inline(_scope['guide_of'])


def flight_rhs(xs: Any, held: Any) -> Any:
    """The vehicle's xdot under held commands, ``held`` = (lift rate, roll rate, airframe,
    wind); compiled only (an overload, as kernel.vehicle_rhs)."""
    raise NotImplementedError('flight_rhs runs in the compiled kernel only')


@overload(flight_rhs)
def _flight_rhs(xs, held):  # noqa: ANN001, ANN202
    def impl(xs, held):  # noqa: ANN001, ANN202
        return _derivative(xs, held[1], held[0], held[2], held[3])  # xp: COMPILED_MATH
    return impl


# _start_cycle and _close_cycle are calls, not inlined: inlined at two places, numba (0.6x)
# dropped the stores of the first copy.
@njit(nogil=True)
def _start_cycle(out, i, c, t, E, x):  # noqa: ANN001, ANN202
    if c < MAX_CYCLES:
        out.cycle[0, i, c] = t
        out.cycle[1, i, c] = E
        out.cycle[2, i, c] = x[X]
        out.cycle[3, i, c] = x[Y]


@njit(nogil=True)
def _close_cycle(out, i, c, ranges):  # noqa: ANN001, ANN202
    if c < MAX_CYCLES:
        for j in range(len(ranges)):
            out.cycle[4 + j, i, c] = ranges[j]


@inline
def _ranges(x):  # noqa: ANN001, ANN202
    return (x[Z], x[Z], x[VA], x[VA], x[CL], x[CL], x[PHI], x[PHI])


@inline
def _widened(r, x):  # noqa: ANN001, ANN202
    # numpy's minimum and maximum, not Python's min and max: a NaN state (a diverged flight)
    # makes the ranges NaN, as it does in core.flights
    return (np.minimum(r[0], x[Z]), np.maximum(r[1], x[Z]), np.minimum(r[2], x[VA]),
            np.maximum(r[3], x[VA]), np.minimum(r[4], x[CL]), np.maximum(r[5], x[CL]),
            np.minimum(r[6], x[PHI]), np.maximum(r[7], x[PHI]))


@njit(nogil=True)
def fly_one_flight(i, flights, s, out):  # noqa: ANN001, ANN201
    """Fly flight i of ``flights`` (a Flights) under ``s`` (FlightSettings), writing
    ``out[...][i]``."""
    f = flights
    airframe = AirframeTwin(f.m_kg[i], f.S_m2[i], f.AR[i], f.CD0[i], f.oswald_e[i])
    wind = LogWindTwin(f.VW_ref_mps[i], s.z_ref_m, s.h0_m, f.shear_scale_mps[i])
    plant = PlantTwin(airframe, wind, s.dt_s, s.CL_min, s.CL_max, s.V_min_mps, s.t_max_s,
                      f.phi_max_rad[i], f.roll_rate_max_radps[i], 0.0, s.z_floor_m)
    gains = GainsTwin(f.omega_radps[i], f.a1[i], f.a2[i], f.dither_phase_deg[i])
    roll = GainsTwin(f.roll_omega_radps[i], f.roll_a1[i], f.roll_a2[i],
                     f.roll_dither_phase_deg[i])
    guide = guide_of(f.guide, i)
    x0 = f.x0
    x = make_state((x0[0, i], x0[1, i], x0[2, i], x0[3, i], x0[4, i], x0[5, i], x0[6, i],
                    x0[7, i]))
    E0 = derived(x, airframe, wind)[E_ROW]
    memory = guide_start(x[PSI], guide)
    cycles = 0
    _start_cycle(out, i, cycles, stamp(0, s.dt_s), E0, x)
    ranges = _ranges(x)
    top, lo, hi = -np.inf, np.inf, -np.inf
    limited = 0
    code = 0
    k = 0
    while True:
        t = stamp(k, s.dt_s)
        d = derived(x, airframe, wind)
        J = d[s.source] + f.bias[i]
        u_CL = law(t, J, gains)
        memory, u_phi, _, new_cycle = guide_step(memory, x[PSI], x[PHI], x[Z], x[VA],
                                                 x[GAMMA], d[N_ROW], t, guide)
        u_phi = u_phi + law(t, J, roll)
        if new_cycle > 0.5:
            _close_cycle(out, i, cycles, ranges)
            cycles += 1
            _start_cycle(out, i, cycles, t, d[E_ROW], x)
            ranges = _ranges(x)
        ranges = _widened(ranges, x)
        top = np.maximum(top, d[N_ROW])
        lo = np.minimum(lo, x[CL])
        hi = np.maximum(hi, x[CL])
        limited += 1 if at_limit(x[CL], s.CL_min, s.CL_max) else 0
        if code != 0:
            _close_cycle(out, i, cycles, ranges)
            out.end_code[i], out.steps[i], out.t_f_s[i] = code, k, t
            out.E_end_J[i], out.delta_E_J[i] = d[E_ROW], d[E_ROW] - E0
            out.n_max[i], out.CL_min[i], out.CL_max[i] = top, lo, hi
            out.limit_steps[i], out.cycles[i] = limited, cycles
            out.x_end_m[i], out.y_end_m[i] = x[X], x[Y]
            return
        held = (limit(x, u_CL, plant), roll_limit(x, u_phi, plant), airframe, wind)
        x_next = rk4(flight_rhs, x, s.dt_s, held)
        x_next = with_cl(x_next, np.minimum(np.maximum(x_next[CL], s.CL_min), s.CL_max))
        x_next = with_phi(x_next, np.minimum(np.maximum(x_next[PHI], -plant.phi_max_rad),
                                             plant.phi_max_rad))
        code = int(end_code_of(checks(x, x_next, stamp(k + 1, s.dt_s), plant)))
        x = x_next
        k += 1


def _fly_flights(flights, s, out):  # noqa: ANN001, ANN202
    """Fly every flight of ``flights`` on numba's threads (see fly_one_flight)."""
    for i in numba.prange(flights.x0.shape[1]):
        fly_one_flight(i, flights, s, out)


def build_flight_kernel() -> Any:
    """The dispatcher of ``_fly_flights`` under a name carrying the digest of every source it
    is built from (see kernel.build_kernel)."""
    import sys

    name = f'fly_flights_{source_digest(sys.modules[__name__])}'
    kernel = pytypes.FunctionType(_fly_flights.__code__, globals(), name)
    kernel.__qualname__, kernel.__module__ = name, __name__
    return njit(kernel, parallel=True, cache=True, nogil=True)
