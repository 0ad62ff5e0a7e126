"""The compiled kernel: numba flies a batch of climbs on its threads, one climb per task.

``fly_one_climb`` steps one climb with twins (soaring_sim.core.compiled.twins) of the model's
own functions: ``derived.derived_rows``, ``esc_controller.law.lift_rate_command``,
``climb.limited_lift_rate``, ``integrator.rk4_step`` over ``model.state_derivative``,
``climb.end_checks``, ``simtime.step_time_s``, ``batch.instant_key`` and the sample filters.
What it restates of the numpy engine, for one climb (tests/soaring_sim/core/test_compiled.py
holds the two engines equal):

- ``batch.fly_batch``'s loop: the running peak load factor and C_L range, and at the end the
  energy gain, time, reason and step count;
- ``climb.advance``'s clip of C_L to [CL_min, CL_max] after the RK4 step;
- ``climb.end_codes``' precedence: of the ``end_checks`` hits the last in END_CHECKS order
  wins (the codes are taken from END_CHECKS and END_REASONS);
- ``batch._draw``'s bookkeeping: per resample, the largest key so far among all candidate
  instants and among the passing ones, and whose instant the sample order keeps (the
  components kept are batch.DRAWN_STATE's).

The kernel's inputs and outputs are three records: ``Climbs`` (per climb), ``Settings`` (shared
by the batch) and ``Results`` (written in place). It is compiled with ``cache=True`` under a
name carrying a hash of every source it is built from (numba keys its cache by this file only),
so an edit of the physics compiles afresh (about 20 s; loading the cache about 0.4 s).
"""

from __future__ import annotations

import hashlib
import importlib.util
import inspect
import math
import types as pytypes
from pathlib import Path
from typing import Any, NamedTuple

import numba
import numpy as np
from numba.extending import overload

import soaring_sim.core.compiled.twins as twins
from esc_controller.averaging import demodulated_in_phase, demodulation_step
from esc_controller.law import EscGains, lift_rate_command
from soaring_common.simtime import step_time_s
from soaring_sim.core.batch import (
    DRAWN_STATE,
    airspeed_floor_instants,
    all_instants,
    instant_key,
    upwind_instants,
)
from soaring_sim.core.climb import (
    END_CHECKS,
    END_REASONS,
    Plant,
    end_checks,
    limited_lift_rate,
    on_lift_limit,
)
from soaring_sim.core.compiled.numba_types import choose, inline, make_state, njit, with_cl
from soaring_sim.core.compiled.twins import twin, twin_type
from soaring_sim.core.derived import DERIVED_NAMES, derived_rows
from soaring_sim.core.integrator import rk4_step
from soaring_sim.core.model import CL, Airframe, LogWind, state_derivative


class Climbs(NamedTuple):
    """Per climb i: the initial state ``x0[:, i]`` (8, N), the id keying its draws, its
    airframe, wind, ESC gains, sensor bias and sample floor (arrays of N)."""

    x0: np.ndarray
    ids: np.ndarray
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
    bias: np.ndarray
    sample_floor_mps: np.ndarray


class Settings(NamedTuple):
    """Shared by the batch: the plant's limits (Plant's fields), the objective's row of
    DERIVED_NAMES, the sample filter (FILTER_CODES) and the draws (SampleSpec's)."""

    z_ref_m: float
    h0_m: float
    dt_s: float
    CL_min: float
    CL_max: float
    V_min_mps: float
    t_max_s: float
    z_floor_m: float
    source: int
    filter_code: int
    resamples: int
    seed: int
    every_steps: int
    filter_first: bool


class Results(NamedTuple):
    """Written per climb i (BatchResult's fields of the same names); ``drawn[:, i, r]``: the
    time and DRAWN_STATE components of resample r's instant."""

    delta_E_J: np.ndarray
    n_max: np.ndarray
    CL_min: np.ndarray
    CL_max: np.ndarray
    t_f_s: np.ndarray
    end_code: np.ndarray
    steps: np.ndarray
    any_passing: np.ndarray
    drawn_passing: np.ndarray
    drawn: np.ndarray
    limit_steps: np.ndarray
    J_in_phase: np.ndarray


CLIMB_ROLL = (math.pi / 2.0, math.inf, 1.0)
"""A climb's Plant beyond the Plant a climb's settings make: the roll limits (a climb holds its
bank: unused) and the top of the climb as its end (stops_at_top); the floor is the settings'."""
ALL, UPWIND, FLOOR = range(3)
FILTER_CODES = {all_instants: ALL, upwind_instants: UPWIND, airspeed_floor_instants: FLOOR}
"""The sample filters the kernel knows (all_instants is every instant: no call)."""
CHECK_CODES = tuple(END_REASONS.index(name) + 1 for name in END_CHECKS)
DRAWN_INDEX = tuple(index for _, index in DRAWN_STATE)
E_ROW, N_ROW = DERIVED_NAMES.index('E'), DERIVED_NAMES.index('n')

derived, law, limit, rk4, checks = (twin(derived_rows), twin(lift_rate_command),
                                    twin(limited_lift_rate), twin(rk4_step), twin(end_checks))
stamp, key = twin(step_time_s), twin(instant_key)
at_limit, demodulate_step, in_phase = (twin(on_lift_limit), twin(demodulation_step),
                                       twin(demodulated_in_phase))
upwind, floor_ok = twin(upwind_instants), twin(airspeed_floor_instants)
AirframeTwin = twin_type(Airframe, skip=('name',))
LogWindTwin = twin_type(LogWind)
PlantTwin = twin_type(Plant)
GainsTwin = twin_type(EscGains)
_derivative = twin(state_derivative)


def vehicle_rhs(xs: Any, held: Any) -> Any:
    """The vehicle's xdot under a held lift-rate command (roll rate 0), as ``climb.advance``
    steps it, ``held`` = (command, airframe, wind); compiled only (an overload: a dispatcher
    passed to ``rk4_step`` as a value would keep the kernel out of numba's cache)."""
    raise NotImplementedError('vehicle_rhs runs in the compiled kernel only')


@overload(vehicle_rhs)
def _vehicle_rhs(xs, held):  # noqa: ANN001, ANN202
    def impl(xs, held):  # noqa: ANN001, ANN202
        return _derivative(xs, 0.0, held[0], held[1], held[2])  # xp: COMPILED_MATH
    return impl


@njit(nogil=True)
def passes_filter(x, plant, floor_mps, filter_code):  # noqa: ANN001, ANN201
    """Whether the instant of state ``x`` passes the sample filter ``filter_code``."""
    if filter_code == ALL:
        return True
    if filter_code == UPWIND:
        return upwind(x, 0.0, plant, floor_mps)
    return floor_ok(x, 0.0, plant, floor_mps)


@inline
def offer_instant(c, k, x, passes, s, climbs, out, best_any, best_passing, row):  # noqa: ANN001, ANN201
    """``batch._draw`` for climb c's instant at step k (state ``x``, passing the filter or
    not): offered to every resample as the draw among all candidates and among the passing
    ones; row ``row`` of ``best_any``/``best_passing`` (., R) holds the climb's largest keys so
    far (a row index, not a row: a view would be an allocation per draw)."""
    out.any_passing[c] |= passes
    for r in range(s.resamples):
        kr = key(np.uint64(s.seed), climbs.ids[c], np.uint64(k), np.uint64(r + 1))
        take = False
        if kr > best_any[row, r]:
            best_any[row, r] = kr
            out.drawn_passing[c, r] = passes
            take = not s.filter_first
        if passes and kr > best_passing[row, r]:
            best_passing[row, r] = kr
            take = take or s.filter_first
        if take:
            out.drawn[0, c, r] = stamp(k, s.dt_s)
            for j in range(len(DRAWN_INDEX)):
                out.drawn[1 + j, c, r] = x[DRAWN_INDEX[j]]


@njit(nogil=True)  # no parfor pass here: it trips on the inlined tuples
def fly_one_climb(i, climbs, s, out):  # noqa: ANN001, ANN201
    """Fly climb i of ``climbs`` (a Climbs) under ``s`` (Settings), writing ``out[...][i]``."""
    airframe = AirframeTwin(climbs.m_kg[i], climbs.S_m2[i], climbs.AR[i], climbs.CD0[i],
                            climbs.oswald_e[i])
    wind = LogWindTwin(climbs.VW_ref_mps[i], s.z_ref_m, s.h0_m, climbs.shear_scale_mps[i])
    plant = PlantTwin(airframe, wind, s.dt_s, s.CL_min, s.CL_max, s.V_min_mps, s.t_max_s,
                      *CLIMB_ROLL, s.z_floor_m)
    gains = GainsTwin(climbs.omega_radps[i], climbs.a1[i], climbs.a2[i],
                      climbs.dither_phase_deg[i])
    x0 = climbs.x0
    x = make_state((x0[0, i], x0[1, i], x0[2, i], x0[3, i], x0[4, i], x0[5, i], x0[6, i],
                    x0[7, i]))
    E0 = derived(x, airframe, wind)[E_ROW]
    best_any = np.zeros((1, s.resamples), dtype=np.uint64)
    best_passing = np.zeros((1, s.resamples), dtype=np.uint64)
    lo, hi, top = np.inf, -np.inf, -np.inf
    limited = 0
    sums = (0.0, 0.0, 0.0, 0.0)
    code = 0
    k = 0
    while True:
        d = derived(x, airframe, wind)
        top = np.maximum(top, d[N_ROW])
        lo = np.minimum(lo, x[CL])
        hi = np.maximum(hi, x[CL])
        limited += 1 if at_limit(x[CL], s.CL_min, s.CL_max) else 0
        if s.resamples and (k % s.every_steps == 0 or code != 0):  # batch._draw, one climb
            passes = passes_filter(x, plant, climbs.sample_floor_mps[i], s.filter_code)
            offer_instant(i, k, x, passes, s, climbs, out, best_any, best_passing, 0)
        if code != 0:
            out.delta_E_J[i] = d[E_ROW] - E0
            out.t_f_s[i] = stamp(k, s.dt_s)
            out.end_code[i] = code
            out.steps[i] = k
            out.n_max[i], out.CL_min[i], out.CL_max[i] = top, lo, hi
            out.limit_steps[i] = limited
            out.J_in_phase[i] = in_phase(sums, out.t_f_s[i])
            return
        t_now, t_next = stamp(k, s.dt_s), stamp(k + 1, s.dt_s)
        J = d[s.source] + climbs.bias[i]
        u = law(t_now, J, gains)
        sums = demodulate_step(sums, J, t_now, t_next, s.dt_s, gains.omega_radps,
                               gains.dither_phase_deg)
        x_next = rk4(vehicle_rhs, x, s.dt_s, (limit(x, u, plant), airframe, wind))
        x_next = with_cl(x_next, np.minimum(np.maximum(x_next[CL], s.CL_min), s.CL_max))
        code = int(end_code_of(checks(x, x_next, t_next, plant)))
        x = x_next
        k += 1


assert len(CHECK_CODES) == 5  # end_code_of indexes the hits with constants


@inline
def end_code_of(hit):  # noqa: ANN001, ANN201
    """``climb.end_codes`` for one climb, as a float (the vector kernel keeps it in a float
    row): of the ``end_checks`` hits the last in END_CHECKS order wins; 0 for none. Selects
    on constant indices: a tuple indexed by a variable compiles to a switch whose default
    raises IndexError, a branch with a call that keeps LLVM from vectorizing a lane loop."""
    code = choose(hit[0], float(CHECK_CODES[0]), 0.0)
    code = choose(hit[1], float(CHECK_CODES[1]), code)
    code = choose(hit[2], float(CHECK_CODES[2]), code)
    code = choose(hit[3], float(CHECK_CODES[3]), code)
    return choose(hit[4], float(CHECK_CODES[4]), code)


def _fly_climbs(climbs, s, out):  # noqa: ANN001, ANN202
    """Fly every climb of ``climbs`` on numba's threads (see fly_one_climb)."""
    for i in numba.prange(climbs.x0.shape[1]):
        fly_one_climb(i, climbs, s, out)


def twinnable_sources() -> list[str]:
    """The source of every module a twin may be compiled from, in a fixed order: soaring_sim's
    core and every module of the other packages of twins.OWN_PACKAGES but their nodes. This is
    what a kernel's name hashes, whatever its process has imported or twinned so far (a hash of
    the twins built so far named a kernel after its process's history, and a child compiling it
    named it otherwise)."""
    sources = []
    for package in twins.OWN_PACKAGES:
        root = Path(next(iter(importlib.util.find_spec(package).submodule_search_locations)))
        paths = sorted((root / 'core').rglob('*.py')) if package == 'soaring_sim' else [
            p for p in sorted(root.rglob('*.py')) if not p.name.endswith('_node.py')]
        sources += [f'{p.relative_to(root.parent).as_posix()}\n{p.read_text()}' for p in paths]
    return sources


def source_digest(*modules: pytypes.ModuleType) -> str:
    """A hash of every source a kernel may be compiled from (``twinnable_sources``: the
    modules of this package that shape the code among them) and of ``modules``."""
    sources = twinnable_sources() + [inspect.getsource(module) for module in modules]
    return hashlib.sha256('\n'.join(sources).encode()).hexdigest()[:16]


def build_kernel() -> Any:
    """The dispatcher of ``_fly_climbs`` under the name ``fly_climbs_<source_digest()>`` (a
    module-level function, not a closure: numba keys a closure's cache entry by its pickled
    cells, which differ from process to process); numba compiles or loads it on first call."""
    name = f'fly_climbs_{source_digest()}'
    kernel = pytypes.FunctionType(_fly_climbs.__code__, globals(), name)
    kernel.__qualname__, kernel.__module__ = name, __name__
    return njit(kernel, parallel=True, cache=True, nogil=True)
