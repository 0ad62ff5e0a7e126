"""The vector kernel: a batch's climbs stepped together, a lane per climb, so that LLVM turns
each step into AVX2 code that works four climbs to an instruction.

``fly_in_lanes`` keeps LANES climbs in flight as columns of lane arrays (structure of arrays:
``F[ROW + lane]``, ``I[row, lane]``). Each pass over the lanes has two loops:

- the step, vectorized: for every lane, the derived quantities of its state, the ESC law, the
  limited command, the RK4 step, the end checks and the sample filter: the same twins of the
  model's own source as the scalar kernel (soaring_sim.core.compiled.kernel), compiled in the
  VECTOR flavor
  (soaring_sim.core.compiled.vector_math: branch-free polynomial sin, cos and log, everything
  inlined, so the loop has no call and no branch LLVM cannot turn into a select);
- the bookkeeping, scalar: the draws of the due instants (the scalar kernel's own
  ``offer_instant``), the end of a finished climb (its
  results written as the scalar kernel writes them), and the lane refilled with the next climb;
  lanes left empty at the end are compacted, so the last long climbs do not drag a wide pass.

Restated here, not generated from the model (tests/soaring_sim/core/test_vector_kernel.py
holds the kernel equal to the numpy engine within tolerance):

- the roll angle's cosine and sine, taken once per climb with libm (``math.cos``/``math.sin``)
  and handed to ``model.rolled_state_derivative``: the roll rate is 0 in these climbs, so every
  RK4 stage has the climb's phi (state_derivative takes them of the stage's phi, the same value);
- the step times ``simtime.step_time_s(k)``, worked out on floats (``_step_time``: the same
  rounding to the nanosecond, bit for bit, without the integer AVX2 cannot convert four at a
  time), so the step loop takes them itself.

Its results equal the numpy engine's within soaring_sim.core.compiled.equality's tolerances,
not bit for bit: its sin, cos and log are within a couple of ulp of libm's, not equal.
"""

from __future__ import annotations

import math
import types as pytypes
from typing import Any

import numpy as np
from numba.extending import overload

import soaring_sim.core.compiled.vector_math as vector_math
from esc_controller.averaging import demodulated_in_phase, demodulation_step
from esc_controller.law import lift_rate_command
from soaring_common.simtime import NS_PER_S
from soaring_sim.core.batch import airspeed_floor_instants, upwind_instants
from soaring_sim.core.climb import end_checks, limited_lift_rate, on_lift_limit
from soaring_sim.core.compiled.kernel import (
    ALL,
    CLIMB_ROLL,
    DRAWN_INDEX,
    E_ROW,
    N_ROW,
    UPWIND,
    AirframeTwin,
    GainsTwin,
    LogWindTwin,
    PlantTwin,
    derived,
    end_code_of,
    offer_instant,
    source_digest,
)
from soaring_sim.core.compiled.numba_types import (
    choose,
    inline,
    make_state,
    njit,
    state_rows,
    with_cl,
)
from soaring_sim.core.compiled.twins import twin
from soaring_sim.core.compiled.vector_math import VECTOR, maximum, minimum
from soaring_sim.core.derived import DERIVED_NAMES, derived_rows
from soaring_sim.core.integrator import rk4_step
from soaring_sim.core.model import CL, GAMMA, PHI, PSI, VA, Z, rolled_state_derivative

LANES = 16
"""Climbs in flight together (four AVX2 vectors of four doubles)."""
NARROWEST = 4
"""The width a pass is compacted down to when only a few climbs are left."""

# The float lane block F is one flat array of rows of LANES: lane i of a row starts at
# F[ROW + i], ROW a multiple of LANES known when compiling, so LLVM sees every access of the
# step loop at a constant distance from the others and can prove that four lanes at a time do
# not overlap (with the row length a run-time value it cannot, and does not vectorize).
# Rows: the state (8 rows from X; the step loop replaces it by the next state), the drawn
# components of the state it stepped from (4 rows from DRAWN, in DRAWN_INDEX order), the
# climb's settings, its step k (a float: exact below 2^53), the time of step k, its energy at
# step k and at the start, its running n and C_L range, its end code at step k + 1, whether the
# state at step k passes the sample filter (1.0 or 0.0), its sensor bias, how many of its states
# had C_L on a limit, and the four running sums of its demodulation (averaging's).
(X, DRAWN, M_KG, S_M2, AR, CD0, OSWALD_E, VW_REF, SHEAR_SCALE, OMEGA, A1, A2, PHASE, COS_PHI,
 SIN_PHI, FLOOR, STEP, T_NOW, E_NOW, E_START, N_TOP, CL_LO, CL_HI, CODE_NEXT, PASSES, BIAS,
 LIMITED, SUMS) = (LANES * row for row in (0, 8, *range(12, 38)))
FLOAT_ROWS = 41
# rows of the integer lane block I (LANES columns): the climb (-1: empty), steps to its next
# draw, its end code at step k
CLIMB, DUE, CODE = range(3)
INT_ROWS = 3
assert DRAWN_INDEX == (VA, GAMMA, PSI, Z)

v_derived, v_law, v_limit, v_rk4, v_checks = (
    twin(derived_rows, VECTOR), twin(lift_rate_command, VECTOR), twin(limited_lift_rate, VECTOR),
    twin(rk4_step, VECTOR), twin(end_checks, VECTOR))
v_upwind, v_floor_ok = twin(upwind_instants, VECTOR), twin(airspeed_floor_instants, VECTOR)
v_at_limit, v_demodulate = twin(on_lift_limit, VECTOR), twin(demodulation_step, VECTOR)
in_phase = twin(demodulated_in_phase)
_v_rolled_derivative = twin(rolled_state_derivative, VECTOR)


def rolled_vehicle_rhs(xs: Any, held: Any) -> Any:
    """The vehicle's xdot under a held lift-rate command (roll rate 0), ``held`` = (command,
    airframe, wind, cos phi, sin phi); compiled only (see kernel.vehicle_rhs)."""
    raise NotImplementedError('rolled_vehicle_rhs runs in the compiled kernel only')


@overload(rolled_vehicle_rhs, inline='always')
def _rolled_vehicle_rhs(xs, held):  # noqa: ANN001, ANN202
    def impl(xs, held):  # noqa: ANN001, ANN202
        return _v_rolled_derivative(xs, held[3], held[4], 0.0, held[0], held[1], held[2])
    return impl


@inline
def _state(F, row, i):  # noqa: ANN001, ANN202
    """The State in the 8 rows of F from ``row``, lane i."""
    return make_state((F[row + i], F[row + LANES + i], F[row + 2 * LANES + i],
                       F[row + 3 * LANES + i], F[row + 4 * LANES + i], F[row + 5 * LANES + i],
                       F[row + 6 * LANES + i], F[row + 7 * LANES + i]))


@inline
def _store_state(F, row, i, x):  # noqa: ANN001, ANN202
    r = state_rows(x)  # constant indices: a tuple indexed by a variable is a branch (below)
    F[row + i], F[row + LANES + i], F[row + 2 * LANES + i], F[row + 3 * LANES + i] = \
        r[0], r[1], r[2], r[3]
    F[row + 4 * LANES + i], F[row + 5 * LANES + i], F[row + 6 * LANES + i], \
        F[row + 7 * LANES + i] = r[4], r[5], r[6], r[7]


@inline
def _airframe(F, i):  # noqa: ANN001, ANN202
    return AirframeTwin(F[M_KG + i], F[S_M2 + i], F[AR + i], F[CD0 + i], F[OSWALD_E + i])


@inline
def _wind(F, i, s):  # noqa: ANN001, ANN202
    return LogWindTwin(F[VW_REF + i], s.z_ref_m, s.h0_m, F[SHEAR_SCALE + i])


@inline
def _plant(F, i, s):  # noqa: ANN001, ANN202
    return PlantTwin(_airframe(F, i), _wind(F, i, s), s.dt_s, s.CL_min, s.CL_max, s.V_min_mps,
                     s.t_max_s, *CLIMB_ROLL, s.z_floor_m)


@inline
def _step_time(k, dt_s):  # noqa: ANN001, ANN202
    """simtime.step_time_s of a step held as a float: round(k dt 1e9) / 1e9, the rounding
    half to even as Python's round, on floats (exact: integers below 2^53), so it vectorizes."""
    return np.rint(k * dt_s * NS_PER_S) / NS_PER_S


@njit(nogil=True)
def _step_lanes(width, F, s):  # noqa: ANN001, ANN202
    """The vectorized loop: for lanes 0..width-1, the derived quantities at the state (E and
    the running n, C_L range), the command, the next state (in place) and its end code."""
    for i in range(width):
        airframe, wind, plant = _airframe(F, i), _wind(F, i, s), _plant(F, i, s)
        gains = GainsTwin(F[OMEGA + i], F[A1 + i], F[A2 + i], F[PHASE + i])
        t_now = _step_time(F[STEP + i], s.dt_s)
        F[T_NOW + i] = t_now
        x = _state(F, X, i)
        F[DRAWN + i], F[DRAWN + LANES + i] = x[VA], x[GAMMA]
        F[DRAWN + 2 * LANES + i], F[DRAWN + 3 * LANES + i] = x[PSI], x[Z]
        d = v_derived(x, airframe, wind)
        F[PASSES + i] = _passes(x, plant, F[FLOOR + i], s.filter_code)
        F[E_NOW + i] = d[E_ROW]
        F[N_TOP + i] = maximum(F[N_TOP + i], d[N_ROW])
        F[CL_LO + i] = minimum(F[CL_LO + i], x[CL])
        F[CL_HI + i] = maximum(F[CL_HI + i], x[CL])
        F[LIMITED + i] += choose(v_at_limit(x[CL], s.CL_min, s.CL_max), 1.0, 0.0)
        J = _pick(d, s.source) + F[BIAS + i]
        u = v_law(t_now, J, gains)
        held = (v_limit(x, u, plant), airframe, wind, F[COS_PHI + i], F[SIN_PHI + i])
        x_next = v_rk4(rolled_vehicle_rhs, x, s.dt_s, held)
        x_next = with_cl(x_next, minimum(maximum(x_next[CL], s.CL_min), s.CL_max))
        t_next = _step_time(F[STEP + i] + 1.0, s.dt_s)
        _sum_step(F, i, F[CODE_NEXT + i] == 0.0, J, t_now, t_next, s.dt_s)
        F[CODE_NEXT + i] = end_code_of(v_checks(x, x_next, t_next, plant))
        _store_state(F, X, i, x_next)


@inline
def _sum_step(F, i, live, J, t_now, t_next, dt_s):  # noqa: ANN001, ANN202
    """Lane i's demodulation sums advanced by the command of a ``live`` step (not by the pass
    over a state that ends its climb: the scalar kernel gives that state no command)."""
    old = (F[SUMS + i], F[SUMS + LANES + i], F[SUMS + 2 * LANES + i], F[SUMS + 3 * LANES + i])
    new = v_demodulate(old, J, t_now, t_next, dt_s, F[OMEGA + i], F[PHASE + i])
    F[SUMS + i] = choose(live, new[0], old[0])
    F[SUMS + LANES + i] = choose(live, new[1], old[1])
    F[SUMS + 2 * LANES + i] = choose(live, new[2], old[2])
    F[SUMS + 3 * LANES + i] = choose(live, new[3], old[3])


@inline
def _drawn_state(F, lane):  # noqa: ANN001, ANN202
    """A State holding the drawn components of the state the last pass stepped from (the
    others 0: offer_instant reads DRAWN_INDEX only)."""
    return make_state((0.0, 0.0, F[DRAWN + 3 * LANES + lane], F[DRAWN + lane],
                       F[DRAWN + LANES + lane], F[DRAWN + 2 * LANES + lane], 0.0, 0.0))


# A tuple indexed by a variable compiles to a switch whose default raises IndexError: a branch
# with a call, which keeps LLVM from vectorizing the loop. This indexes with constants.
assert len(DERIVED_NAMES) == 6


@inline
def _pick(d, row):  # noqa: ANN001, ANN202
    """``d[row]`` of the 6 derived quantities, by selects."""
    value = d[0]
    value = choose(row == 1, d[1], value)
    value = choose(row == 2, d[2], value)
    value = choose(row == 3, d[3], value)
    value = choose(row == 4, d[4], value)
    return choose(row == 5, d[5], value)


@inline
def _passes(x, plant, floor_mps, filter_code):  # noqa: ANN001, ANN202
    """kernel.passes_filter by selects, as 1.0 or 0.0."""
    upwind = choose(v_upwind(x, 0.0, plant, floor_mps), 1.0, 0.0)
    floor = choose(v_floor_ok(x, 0.0, plant, floor_mps), 1.0, 0.0)
    return choose(filter_code == ALL, 1.0, choose(filter_code == UPWIND, upwind, floor))


@njit(nogil=True)
def _load(lane, c, climbs, s, F, I, best_any, best_passing):  # noqa: ANN001, ANN202, E741
    """Put climb c into ``lane``, at its step 0."""
    for j in range(8):
        F[X + j * LANES + lane] = climbs.x0[j, c]
    F[M_KG + lane], F[S_M2 + lane], F[AR + lane] = climbs.m_kg[c], climbs.S_m2[c], climbs.AR[c]
    F[CD0 + lane], F[OSWALD_E + lane] = climbs.CD0[c], climbs.oswald_e[c]
    F[VW_REF + lane], F[SHEAR_SCALE + lane] = climbs.VW_ref_mps[c], climbs.shear_scale_mps[c]
    F[OMEGA + lane], F[A1 + lane], F[A2 + lane] = climbs.omega_radps[c], climbs.a1[c], climbs.a2[c]
    F[PHASE + lane], F[FLOOR + lane] = climbs.dither_phase_deg[c], climbs.sample_floor_mps[c]
    F[COS_PHI + lane] = math.cos(climbs.x0[PHI, c])
    F[SIN_PHI + lane] = math.sin(climbs.x0[PHI, c])
    F[BIAS + lane] = climbs.bias[c]
    F[STEP + lane], F[CODE_NEXT + lane], F[LIMITED + lane] = 0.0, 0.0, 0.0
    for j in range(4):
        F[SUMS + j * LANES + lane] = 0.0
    F[E_START + lane] = derived(_state(F, X, lane), _airframe(F, lane), _wind(F, lane, s))[E_ROW]
    F[N_TOP + lane], F[CL_LO + lane], F[CL_HI + lane] = -np.inf, np.inf, -np.inf
    I[CLIMB, lane], I[DUE, lane], I[CODE, lane] = c, 0, 0
    best_any[lane, :] = 0
    best_passing[lane, :] = 0


@njit(nogil=True)
def _move(src, dst, F, I, best_any, best_passing):  # noqa: ANN001, ANN202, E741
    """Move the climb of lane ``src`` to lane ``dst``."""
    for row in range(FLOAT_ROWS):
        F[row * LANES + dst] = F[row * LANES + src]
    I[:, dst] = I[:, src]
    best_any[dst, :] = best_any[src, :]
    best_passing[dst, :] = best_passing[src, :]


@njit(nogil=True)
def _finish(lane, out, F, I):  # noqa: ANN001, ANN202, E741
    """Write the results of the climb ending in ``lane`` (as fly_one_climb writes them)."""
    c = I[CLIMB, lane]
    out.delta_E_J[c] = F[E_NOW + lane] - F[E_START + lane]
    out.t_f_s[c] = F[T_NOW + lane]
    out.end_code[c] = I[CODE, lane]
    out.steps[c] = int(F[STEP + lane])
    out.n_max[c], out.CL_min[c], out.CL_max[c] = F[N_TOP + lane], F[CL_LO + lane], F[CL_HI + lane]
    out.limit_steps[c] = int(F[LIMITED + lane])
    sums = (F[SUMS + lane], F[SUMS + LANES + lane], F[SUMS + 2 * LANES + lane],
            F[SUMS + 3 * LANES + lane])
    out.J_in_phase[c] = in_phase(sums, F[T_NOW + lane])


@njit(nogil=True)
def fly_in_lanes(first, stop, climbs, s, out):  # noqa: ANN001, ANN201
    """Fly climbs first..stop-1 of ``climbs`` under ``s``, writing ``out`` (kernel's records)."""
    F = np.zeros(FLOAT_ROWS * LANES)
    I = np.zeros((INT_ROWS, LANES), dtype=np.int64)  # noqa: E741
    I[CLIMB, :] = -1
    best_any = np.zeros((LANES, s.resamples), dtype=np.uint64)
    best_passing = np.zeros((LANES, s.resamples), dtype=np.uint64)
    upcoming = first
    width = 0
    while width < LANES and upcoming < stop:
        _load(width, upcoming, climbs, s, F, I, best_any, best_passing)
        upcoming += 1
        width += 1
    active = width
    while active > 0:
        _step_lanes(width, F, s)
        for lane in range(width):
            c = I[CLIMB, lane]
            if c < 0:
                continue
            code = I[CODE, lane]
            if s.resamples and (I[DUE, lane] == 0 or code != 0):
                offer_instant(c, int(F[STEP + lane]), _drawn_state(F, lane),
                              F[PASSES + lane] != 0.0, s, climbs, out, best_any, best_passing,
                              lane)
            if code != 0:
                _finish(lane, out, F, I)
                if upcoming < stop:
                    _load(lane, upcoming, climbs, s, F, I, best_any, best_passing)
                    upcoming += 1
                else:
                    I[CLIMB, lane] = -1
                    active -= 1
                continue
            F[STEP + lane] += 1.0
            I[CODE, lane] = int(F[CODE_NEXT + lane])
            I[DUE, lane] = I[DUE, lane] - 1 if I[DUE, lane] > 0 else s.every_steps - 1
        if upcoming >= stop and width > NARROWEST and active <= width // 2:
            width = _compact(width, F, I, best_any, best_passing)


@njit(nogil=True)
def _compact(width, F, I, best_any, best_passing):  # noqa: ANN001, ANN202, E741
    """Move the climbs in flight to the first lanes; the new width (at least NARROWEST)."""
    filled = 0
    for lane in range(width):
        if I[CLIMB, lane] >= 0:
            if lane != filled:
                _move(lane, filled, F, I, best_any, best_passing)
                I[CLIMB, lane] = -1
            filled += 1
    return max(NARROWEST, filled)


def _fly_climb_range(first, stop, climbs, s, out):  # noqa: ANN001, ANN202
    """Fly climbs first..stop-1 (see fly_in_lanes); the kernel's entry point: serial, and
    without the GIL, so that threads each fly a range at once (engine._fly_columns)."""
    fly_in_lanes(first, stop, climbs, s, out)


def build_lane_kernel() -> Any:
    """The dispatcher of ``_fly_climb_range`` under a name carrying the digest of every source
    it is built from (see kernel.build_kernel)."""
    import sys

    name = f'fly_lanes_{source_digest(vector_math, sys.modules[__name__])}'
    kernel = pytypes.FunctionType(_fly_climb_range.__code__, globals(), name)
    kernel.__qualname__, kernel.__module__ = name, __name__
    return njit(kernel, cache=True, nogil=True)
