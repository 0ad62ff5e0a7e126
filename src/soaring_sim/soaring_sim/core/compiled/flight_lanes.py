"""The vector flight kernel: a batch's flights of cycles stepped together, a lane per flight,
as soaring_sim.core.compiled.lanes steps climbs (its layout of lane rows, its refill and
compaction, its helpers), with the twins the scalar flight kernel
(soaring_sim.core.compiled.flight_kernel) flies, compiled in the VECTOR flavor.

Each pass over the lanes has two loops:

- the step, vectorized: for every lane, at its state, the derived quantities, the sensor's J,
  the ESC law on C_L and on roll, the guidance (``soaring_guidance.law.guidance_step``), the
  cycle ranges and the running peaks, then the limited commands, RK4 over
  ``model.state_derivative`` (which takes the roll's cosine and sine of each stage's phi: the
  bank moves in a flight) and the end checks;
- the bookkeeping, scalar: a cycle begun at the state closes the last one and opens its own
  (flight_kernel's ``_start_cycle``, ``_close_cycle``), a flight ending there closes its open
  cycle and writes its results, and the lane is refilled with the next flight.

The guidance steps in the vector loop, not per lane in the bookkeeping: every state of every
lane needs it between the derived quantities and the RK4 step, so stepping it apart would split
the vector loop in two around it; and on libm it costs 82 ns a state (its selects work out
every branch: the held schedule's six sin and cos, two cos and a sin of gamma, an acos), two
thirds of this kernel's whole step of a lane (125 ns a state). In the VECTOR flavor it needs an
``np.arccos`` without a call: ``arccos`` below, fdlibm's ``__ieee754_acos`` written branch-free
as vector_math writes sin, cos and log (the guidance's twins get a flavor of their own,
FLIGHT_VECTOR: VECTOR with it).

Restated here, not generated from the flight code (tests/soaring_sim/core/test_flight_engines.py
holds the kernel equal to core.flights within equality's VECTOR_RTOL, VECTOR_ATOL): the order of
a state's bookkeeping (flight_kernel's, as its docstring lists it), the cycle ranges as selects
(reset at a state that begins a cycle, the closed ones kept for the bookkeeping), and lanes'
restatements (the step time on floats, the end code held as a float).

On one core (AMD EPYC, AVX2; 200 flights of 120 s at dt 0.01, 1.9 million states; 2026-12-22)
the numpy engine flies 0.20 million states a second, the scalar flight kernel 2.8 million, this
kernel 7.9 million (its step loop AVX2 code, four lanes to an instruction, without a call).
"""

from __future__ import annotations

import dataclasses
import sys
import types as pytypes
from typing import Any

import numpy as np
from numba.extending import overload

import soaring_guidance.law as guidance_law
import soaring_sim.core.compiled.flight_kernel as flight_kernel
import soaring_sim.core.compiled.lanes as lanes
import soaring_sim.core.compiled.vector_math as vector_math
import soaring_sim.core.flights as flights_module
from esc_controller.law import lift_rate_command
from soaring_guidance.law import guidance_step
from soaring_sim.core.climb import end_checks, limited_lift_rate, limited_roll_rate, on_lift_limit
from soaring_sim.core.compiled.flight_kernel import (
    GUIDANCE_FIELDS,
    RANGED,
    Flights,
    GuideTwin,
    _close_cycle,
    _start_cycle,
    guide_start,
)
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
from soaring_sim.core.compiled.lanes import (
    LANES,
    NARROWEST,
    _pick,
    _state,
    _step_time,
    _store_state,
)
from soaring_sim.core.compiled.numba_types import (
    choose,
    inline,
    make_state,
    njit,
    with_cl,
    with_phi,
)
from soaring_sim.core.compiled.twins import one_climb_numpy, twin
from soaring_sim.core.compiled.vector_math import (
    VECTOR,
    bits_float,
    float_bits,
    maximum,
    minimum,
    sqrt,
)
from soaring_sim.core.derived import derived_rows
from soaring_sim.core.integrator import rk4_step
from soaring_sim.core.model import CL, GAMMA, PHI, PSI, VA, X, Y, Z, state_derivative

# fdlibm's __ieee754_acos: pi/2 in two parts, pi, and its rational approximation's coefficients
PIO2_HI, PIO2_LO, PI = 1.57079632679489655800e+00, 6.12323399573676603587e-17, \
    3.14159265358979311600e+00
PS0, PS1, PS2 = 1.66666666666666657415e-01, -3.25565818622400915405e-01, \
    2.01212532134862925881e-01
PS3, PS4, PS5 = -4.00555345006794114027e-02, 7.91534994289814532176e-04, \
    3.47933107596021167570e-05
QS1, QS2, QS3 = -2.40339491173441421878e+00, 2.02094576023350569471e+00, \
    -6.88283971605453293030e-01
QS4 = 7.70381505559019352791e-02
HIGH_WORD = np.uint64(0xFFFFFFFF00000000)


@inline
def arccos(x: float) -> float:
    """np.arccos of one float, branch-free: fdlibm's three ranges (|x| < 1/2, x <= -1/2, x >=
    1/2) each worked out on the one rational approximation of z (x^2, or (1 - |x|) / 2) and the
    one of x chosen by selects; within 1 ulp of libm's on [-1, 1], NaN beyond and for NaN."""
    a = choose(x < 0.0, -x, x)
    small = a < 0.5
    z = choose(small, x * x, (1.0 - a) * 0.5)
    p = z * (PS0 + z * (PS1 + z * (PS2 + z * (PS3 + z * (PS4 + z * PS5)))))
    r = p / (1.0 + z * (QS1 + z * (QS2 + z * (QS3 + z * QS4))))
    s = sqrt(z)
    near_zero = PIO2_HI - (x - (PIO2_LO - x * r))
    negative = PI - 2.0 * (s + (r * s - PIO2_LO))
    high = bits_float(float_bits(s) & HIGH_WORD)  # s to its high 32 bits: high^2 exact
    positive = 2.0 * (high + (r * s + (z - high * high) / (s + high)))
    positive = choose(x == 1.0, 0.0, positive)  # (z - high^2) / (s + high) is 0 / 0 there
    return choose(small, near_zero, choose(x < 0.0, negative, positive))


FLIGHT_VECTOR = dataclasses.replace(VECTOR, name='vector_flights', numpy=one_climb_numpy(
    'soaring_sim_vector_flight_numpy', **{name: value for name, value in vars(VECTOR.numpy).items()
                                          if not name.startswith('__')} | {'arccos': arccos}))
"""The guidance's twins: VECTOR's, and ``np.arccos`` the one above."""

# The float lane block F (lanes' layout: row r of lane i at F[r + i], rows LANES apart): the
# state (8 rows; the step loop replaces it by the next), the flight's settings (Flights' columns
# in their order, then the guidance's numbers in GUIDANCE_FIELDS order), the guidance's memory
# (GUIDANCE_STATE), its step k (a float), the time, energy and position (x, y) at step k, its
# energy at the start, its running n and C_L range and states on a C_L limit, its end code at
# step k + 1, whether a cycle begins at step k (1.0 or 0.0), and its open cycle's ranges (after
# step k) and the ones the cycle begun at step k closes with (RANGED order, least and largest).
N_GUIDE, N_MEMORY = len(GUIDANCE_FIELDS), len(guidance_law.GUIDANCE_STATE)
N_RANGES = 2 * len(RANGED)
_SIZES = (8, *(1,) * (len(Flights._fields) - 2), N_GUIDE, N_MEMORY, *(1,) * 12, N_RANGES,
          N_RANGES)  # Flights' columns but x0 and guide: one row each
(XS, M_KG, S_M2, AR, CD0, OSWALD_E, VW_REF, SHEAR_SCALE, OMEGA, A1, A2, PHASE, ROLL_OMEGA,
 ROLL_A1, ROLL_A2, ROLL_PHASE, BIAS, PHI_MAX, ROLL_RATE_MAX, GUIDE, MEMORY, STEP, T_NOW, E_NOW,
 X_NOW, Y_NOW, E_START, N_TOP, CL_LO, CL_HI, LIMITED, CODE_NEXT, NEW_CYCLE, RANGES,
 CLOSED) = (LANES * sum(_SIZES[:j]) for j in range(len(_SIZES)))
FLOAT_ROWS = sum(_SIZES)
# rows of the integer lane block I (LANES columns): the flight (-1: empty), its end code at
# step k, the cycles it has completed
FLIGHT, CODE, CYCLES = range(3)
INT_ROWS = 3
assert RANGED == (Z, VA, CL, PHI) and N_MEMORY == 5  # _step_lanes, _memory: constant indices

v_derived, v_law, v_limit, v_roll_limit, v_rk4, v_checks, v_at_limit = (
    twin(derived_rows, VECTOR), twin(lift_rate_command, VECTOR), twin(limited_lift_rate, VECTOR),
    twin(limited_roll_rate, VECTOR), twin(rk4_step, VECTOR), twin(end_checks, VECTOR),
    twin(on_lift_limit, VECTOR))
v_guide = twin(guidance_step, FLIGHT_VECTOR)
_v_derivative = twin(state_derivative, VECTOR)


def lane_flight_rhs(xs: Any, held: Any) -> Any:
    """The vehicle's xdot under held commands, ``held`` = (lift rate, roll rate, airframe,
    wind); compiled only (see kernel.vehicle_rhs)."""
    raise NotImplementedError('lane_flight_rhs runs in the compiled kernel only')


@overload(lane_flight_rhs, inline='always')
def _lane_flight_rhs(xs, held):  # noqa: ANN001, ANN202
    def impl(xs, held):  # noqa: ANN001, ANN202
        return _v_derivative(xs, held[1], held[0], held[2], held[3])  # xp: VECTOR_MATH
    return impl


def _guide_source() -> str:
    """The source of ``_guide``: lane i's GuideTwin from its GUIDE rows (generated, as
    flight_kernel's guide_of, so that its arguments follow GuidanceParams' fields)."""
    args = ', '.join(f'F[{GUIDE + j * LANES} + i]' for j in range(N_GUIDE))
    return f'def _guide(F, i):\n    return GuideTwin({args})\n'


_scope: dict[str, Any] = {'GuideTwin': GuideTwin}
exec(_guide_source(), _scope)  # noqa: S102 (generated from the dataclass' own fields)
_guide = inline(_scope['_guide'])


@inline
def _memory(F, i):  # noqa: ANN001, ANN202
    return (F[MEMORY + i], F[MEMORY + LANES + i], F[MEMORY + 2 * LANES + i],
            F[MEMORY + 3 * LANES + i], F[MEMORY + 4 * LANES + i])


@inline
def _store_memory(F, i, m):  # noqa: ANN001, ANN202
    F[MEMORY + i], F[MEMORY + LANES + i], F[MEMORY + 2 * LANES + i] = m[0], m[1], m[2]
    F[MEMORY + 3 * LANES + i], F[MEMORY + 4 * LANES + i] = m[3], m[4]


@inline
def _airframe(F, i):  # noqa: ANN001, ANN202
    return AirframeTwin(F[M_KG + i], F[S_M2 + i], F[AR + i], F[CD0 + i], F[OSWALD_E + i])


@inline
def _wind(F, i, s):  # noqa: ANN001, ANN202
    return LogWindTwin(F[VW_REF + i], s.z_ref_m, s.h0_m, F[SHEAR_SCALE + i])


@inline
def _plant(F, i, s):  # noqa: ANN001, ANN202
    return PlantTwin(_airframe(F, i), _wind(F, i, s), s.dt_s, s.CL_min, s.CL_max, s.V_min_mps,
                     s.t_max_s, F[PHI_MAX + i], F[ROLL_RATE_MAX + i], 0.0, s.z_floor_m)


@inline
def _range(F, i, j, begins, value):  # noqa: ANN001, ANN202
    """Ranged quantity j of lane i at ``value``: its open cycle's least and largest kept as the
    ones a cycle that ``begins`` here closes with, then reset to ``value`` if it does, widened."""
    lo, hi = RANGES + 2 * j * LANES + i, RANGES + (2 * j + 1) * LANES + i
    F[CLOSED - RANGES + lo], F[CLOSED - RANGES + hi] = F[lo], F[hi]
    F[lo] = minimum(choose(begins, value, F[lo]), value)
    F[hi] = maximum(choose(begins, value, F[hi]), value)


@inline
def _ranges_of(F, row, i):  # noqa: ANN001, ANN202
    """The N_RANGES rows of F from ``row``, lane i, as a tuple (flight_kernel's ranges)."""
    return (F[row + i], F[row + LANES + i], F[row + 2 * LANES + i], F[row + 3 * LANES + i],
            F[row + 4 * LANES + i], F[row + 5 * LANES + i], F[row + 6 * LANES + i],
            F[row + 7 * LANES + i])


@njit(nogil=True)
def _step_lanes(width, F, s):  # noqa: ANN001, ANN202
    """The vectorized loop: for lanes 0..width-1, fly_one_flight's step: at the state, its
    derived quantities, the commands, the guidance and the ranges; then the next state (in
    place) and its end code."""
    for i in range(width):
        airframe, wind, plant = _airframe(F, i), _wind(F, i, s), _plant(F, i, s)
        gains = GainsTwin(F[OMEGA + i], F[A1 + i], F[A2 + i], F[PHASE + i])
        roll = GainsTwin(F[ROLL_OMEGA + i], F[ROLL_A1 + i], F[ROLL_A2 + i], F[ROLL_PHASE + i])
        t = _step_time(F[STEP + i], s.dt_s)
        x = _state(F, XS, i)
        F[T_NOW + i], F[X_NOW + i], F[Y_NOW + i] = t, x[X], x[Y]
        d = v_derived(x, airframe, wind)
        J = _pick(d, s.source) + F[BIAS + i]
        u_CL = v_law(t, J, gains)
        memory, u_phi, _, new_cycle = v_guide(_memory(F, i), x[PSI], x[PHI], x[Z], x[VA],
                                              x[GAMMA], d[N_ROW], t, _guide(F, i))
        _store_memory(F, i, memory)
        u_phi = u_phi + v_law(t, J, roll)
        begins = new_cycle > 0.5
        F[NEW_CYCLE + i] = new_cycle
        _range(F, i, 0, begins, x[Z])
        _range(F, i, 1, begins, x[VA])
        _range(F, i, 2, begins, x[CL])
        _range(F, i, 3, begins, x[PHI])
        F[E_NOW + i] = d[E_ROW]
        F[N_TOP + i] = maximum(F[N_TOP + i], d[N_ROW])
        F[CL_LO + i] = minimum(F[CL_LO + i], x[CL])
        F[CL_HI + i] = maximum(F[CL_HI + i], x[CL])
        F[LIMITED + i] += choose(v_at_limit(x[CL], s.CL_min, s.CL_max), 1.0, 0.0)
        held = (v_limit(x, u_CL, plant), v_roll_limit(x, u_phi, plant), airframe, wind)
        x_next = v_rk4(lane_flight_rhs, x, s.dt_s, held)
        x_next = with_cl(x_next, minimum(maximum(x_next[CL], s.CL_min), s.CL_max))
        x_next = with_phi(x_next, minimum(maximum(x_next[PHI], -plant.phi_max_rad),
                                          plant.phi_max_rad))
        t_next = _step_time(F[STEP + i] + 1.0, s.dt_s)
        F[CODE_NEXT + i] = end_code_of(v_checks(x, x_next, t_next, plant))
        _store_state(F, XS, i, x_next)


@njit(nogil=True)
def _load(lane, c, flights, s, F, I, out):  # noqa: ANN001, ANN202, E741
    """Put flight c into ``lane``, at its step 0 (its cycle 0 begun there)."""
    f = flights
    for j in range(8):
        F[XS + j * LANES + lane] = f.x0[j, c]
    F[M_KG + lane], F[S_M2 + lane], F[AR + lane] = f.m_kg[c], f.S_m2[c], f.AR[c]
    F[CD0 + lane], F[OSWALD_E + lane] = f.CD0[c], f.oswald_e[c]
    F[VW_REF + lane], F[SHEAR_SCALE + lane] = f.VW_ref_mps[c], f.shear_scale_mps[c]
    F[OMEGA + lane], F[A1 + lane], F[A2 + lane] = f.omega_radps[c], f.a1[c], f.a2[c]
    F[PHASE + lane], F[ROLL_OMEGA + lane] = f.dither_phase_deg[c], f.roll_omega_radps[c]
    F[ROLL_A1 + lane], F[ROLL_A2 + lane] = f.roll_a1[c], f.roll_a2[c]
    F[ROLL_PHASE + lane], F[BIAS + lane] = f.roll_dither_phase_deg[c], f.bias[c]
    F[PHI_MAX + lane], F[ROLL_RATE_MAX + lane] = f.phi_max_rad[c], f.roll_rate_max_radps[c]
    for j in range(N_GUIDE):
        F[GUIDE + j * LANES + lane] = f.guide[j, c]
    x = _state(F, XS, lane)
    E0 = derived(x, _airframe(F, lane), _wind(F, lane, s))[E_ROW]
    _store_memory(F, lane, guide_start(x[PSI], _guide(F, lane)))
    _start_cycle(out, c, 0, 0.0, E0, x)
    for j, row in enumerate(RANGED):
        F[RANGES + 2 * j * LANES + lane] = x[row]
        F[RANGES + (2 * j + 1) * LANES + lane] = x[row]
    F[E_START + lane], F[STEP + lane], F[CODE_NEXT + lane], F[LIMITED + lane] = E0, 0.0, 0.0, 0.0
    F[N_TOP + lane], F[CL_LO + lane], F[CL_HI + lane] = -np.inf, np.inf, -np.inf
    I[FLIGHT, lane], I[CODE, lane], I[CYCLES, lane] = c, 0, 0


@njit(nogil=True)
def _finish(lane, out, F, I):  # noqa: ANN001, ANN202, E741
    """Write the results of the flight ending in ``lane`` (as fly_one_flight writes them)."""
    c = I[FLIGHT, lane]
    _close_cycle(out, c, I[CYCLES, lane], _ranges_of(F, RANGES, lane))
    out.end_code[c], out.steps[c], out.t_f_s[c] = I[CODE, lane], int(F[STEP + lane]), \
        F[T_NOW + lane]
    out.E_end_J[c], out.delta_E_J[c] = F[E_NOW + lane], F[E_NOW + lane] - F[E_START + lane]
    out.n_max[c], out.CL_min[c], out.CL_max[c] = F[N_TOP + lane], F[CL_LO + lane], F[CL_HI + lane]
    out.limit_steps[c], out.cycles[c] = int(F[LIMITED + lane]), I[CYCLES, lane]
    out.x_end_m[c], out.y_end_m[c] = F[X_NOW + lane], F[Y_NOW + lane]


@njit(nogil=True)
def fly_in_lanes(first, stop, flights, s, out):  # noqa: ANN001, ANN201
    """Fly flights first..stop-1 of ``flights`` under ``s``, writing ``out`` (flight_kernel's
    records)."""
    F = np.zeros(FLOAT_ROWS * LANES)
    I = np.zeros((INT_ROWS, LANES), dtype=np.int64)  # noqa: E741
    I[FLIGHT, :] = -1
    upcoming = first
    width = 0
    while width < LANES and upcoming < stop:
        _load(width, upcoming, flights, s, F, I, out)
        upcoming += 1
        width += 1
    active = width
    while active > 0:
        _step_lanes(width, F, s)
        for lane in range(width):
            c = I[FLIGHT, lane]
            if c < 0:
                continue
            if F[NEW_CYCLE + lane] != 0.0:  # the last cycle closes before this state
                _close_cycle(out, c, I[CYCLES, lane], _ranges_of(F, CLOSED, lane))
                I[CYCLES, lane] += 1
                _start_cycle(out, c, I[CYCLES, lane], F[T_NOW + lane], F[E_NOW + lane],
                             make_state((F[X_NOW + lane], F[Y_NOW + lane], 0.0, 0.0, 0.0, 0.0,
                                         0.0, 0.0)))
            if I[CODE, lane] != 0:
                _finish(lane, out, F, I)
                if upcoming < stop:
                    _load(lane, upcoming, flights, s, F, I, out)
                    upcoming += 1
                else:
                    I[FLIGHT, lane] = -1
                    active -= 1
                continue
            F[STEP + lane] += 1.0
            I[CODE, lane] = int(F[CODE_NEXT + lane])
        if upcoming >= stop and width > NARROWEST and active <= width // 2:
            width = _compact(width, F, I)


@njit(nogil=True)
def _compact(width, F, I):  # noqa: ANN001, ANN202, E741
    """Move the flights in flight to the first lanes; the new width (at least NARROWEST)."""
    filled = 0
    for lane in range(width):
        if I[FLIGHT, lane] >= 0:
            if lane != filled:
                for row in range(FLOAT_ROWS):
                    F[row * LANES + filled] = F[row * LANES + lane]
                I[:, filled] = I[:, lane]
                I[FLIGHT, lane] = -1
            filled += 1
    return max(NARROWEST, filled)


def _fly_flight_range(first, stop, flights, s, out):  # noqa: ANN001, ANN202
    """Fly flights first..stop-1 (see fly_in_lanes); the kernel's entry point: serial, and
    without the GIL, so that threads each fly a range at once (engine._run_ranges)."""
    fly_in_lanes(first, stop, flights, s, out)


def build_flight_lanes() -> Any:
    """The dispatcher of ``_fly_flight_range`` under a name carrying the digest of every source
    it is built from (see kernel.build_kernel; here also the flights' and the guidance's
    modules, whose constants and fields the kernel freezes)."""
    digest = source_digest(vector_math, lanes, flight_kernel, flights_module, guidance_law,
                           sys.modules[__name__])
    name = f'fly_flight_lanes_{digest}'
    kernel = pytypes.FunctionType(_fly_flight_range.__code__, globals(), name)
    kernel.__qualname__, kernel.__module__ = name, __name__
    return njit(kernel, cache=True, nogil=True)
