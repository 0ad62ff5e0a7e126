"""The batch engines' API for flights of cycles: ``core.flights.fly_flights``'s arguments and
result on the compiled kernels (numba loads only when a batch is first flown)."""

from __future__ import annotations

import dataclasses
import functools
import time
from collections.abc import Sequence
from typing import Any

import numpy as np

from soaring_sim.core.batch import roll_limit_columns, shared_settings
from soaring_sim.core.climb import initial_state
from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.derived import DERIVED_NAMES
from soaring_sim.core.flights import (
    CYCLE_RANGE_FIELDS,
    CYCLE_START_FIELDS,
    FlightResult,
    concat_results,
    empty_result,
    fly_flights,
    guidance_columns,
    take_flights,
)
from soaring_sim.core.model import LogWind
from wind_sensor.measurement import SOURCE_QUANTITY

FLIGHT_ENGINES = ('vector', 'compiled', 'numpy')
GAIN_COLUMNS = ('omega_radps', 'a1', 'a2', 'dither_phase_deg')


def fly_flights_with(engine: str, configs: Sequence[ClimbConfig], *,
                     threads: int | None = None) -> FlightResult:
    """Fly the flights of ``configs`` on ``engine`` (FLIGHT_ENGINES; a compiled one falls back
    to numpy where numba is missing, and for a batch with the cycle ESC or a wind change,
    which only the numpy engine flies)."""
    from soaring_sim.core.compiled.engine import resolve_engine

    which = resolve_engine(engine)
    numpy_only = np.array([c.seeks_cycles or c.wind_changes for c in configs], dtype=bool)
    if which == 'numpy' or numpy_only.all():
        return fly_flights(configs)
    if not numpy_only.any():
        return fly_flights_compiled(configs, which=which, threads=threads)
    # the kernels fly neither the cycle ESC nor a wind change: those fly on numpy, in order
    on_numpy, on_kernel = np.flatnonzero(numpy_only), np.flatnonzero(~numpy_only)
    parts = concat_results([fly_flights([configs[i] for i in on_numpy]),
                            fly_flights_compiled([configs[i] for i in on_kernel], which=which,
                                                 threads=threads)])
    order = np.argsort(np.concatenate([on_numpy, on_kernel]), kind='stable')
    return take_flights(parts, order)
    return fly_flights_compiled(configs, which=which, threads=threads)


def warm_up(which: str = 'compiled') -> float:
    """Compile (or load from numba's cache) flight kernel ``which`` with a one-flight batch;
    its seconds (also in engine.COMPILE_S['kernel_flights_<which>'])."""
    from soaring_sim.core.compiled.engine import _STARTING, COMPILE_S

    name = f'kernel_flights_{which}'
    with _STARTING:
        if name not in COMPILE_S:
            began = time.perf_counter()
            fly_flights_compiled([ClimbConfig(flight='cycles', dt_s=0.05, t_max_s=0.2)],
                                 which=which)
            COMPILE_S[name] = time.perf_counter() - began
    return COMPILE_S[name]


@functools.cache
def _kernel(which: str) -> Any:
    if which == 'vector':
        from soaring_sim.core.compiled.flight_lanes import build_flight_lanes as build
    else:
        from soaring_sim.core.compiled.flight_kernel import build_flight_kernel as build
    return build()


def flight_columns(configs: Sequence[ClimbConfig]) -> dict[str, np.ndarray]:
    """The per-flight columns of the kernels' Flights record."""
    frames = [c.airframe() for c in configs]
    shared = configs[0]

    def col(values: Any) -> np.ndarray:
        return np.ascontiguousarray(np.array(values, dtype=np.float64))
    cols = {name: col([getattr(a, name) for a in frames])
            for name in ('m_kg', 'S_m2', 'AR', 'CD0', 'oswald_e')}
    VW = col([c.VW_ref_mps for c in configs])
    cols['VW_ref_mps'] = VW
    cols['shear_scale_mps'] = col(LogWind(VW_ref_mps=VW, z_ref_m=shared.z_ref_m,
                                          h0_m=shared.h0_m).shear_scale_mps)
    for name in GAIN_COLUMNS:
        cols[name] = col([getattr(c, name) for c in configs])
        cols[f'roll_{name}'] = col([getattr(c, f'roll_{name}') for c in configs])
    cols['bias'] = col([c.bias for c in configs])
    cols |= {name: np.ascontiguousarray(v) for name, v in roll_limit_columns(configs).items()}
    guide = guidance_columns(configs)
    cols['guide'] = np.ascontiguousarray(np.stack([getattr(guide, f.name) for f in
                                                   dataclasses.fields(guide)]))
    cols['x0'] = np.ascontiguousarray(np.stack([initial_state(c) for c in configs], axis=1))
    return cols


def fly_flights_compiled(configs: Sequence[ClimbConfig], *, which: str = 'compiled',
                         threads: int | None = None) -> FlightResult:
    """``core.flights.fly_flights`` on compiled kernel ``which`` ('compiled' or 'vector')."""
    if not configs:
        raise ValueError('no flights to fly')
    shared = shared_settings(configs)
    if shared.flight != 'cycles':
        raise ValueError('fly_flights flies flights of cycles (flight = cycles)')
    if any(c.seeks_cycles or c.wind_changes for c in configs):
        raise ValueError('the compiled flight kernels fly neither the cycle ESC nor a wind '
                         'change: fly them on numpy (core.flights.fly_flights)')
    from soaring_sim.core.compiled.engine import _run, _run_ranges
    from soaring_sim.core.compiled.flight_kernel import (
        FlightRecords,
        Flights,
        FlightSettings,
    )

    cols = flight_columns(configs)
    flights = Flights(**{name: cols[name] for name in Flights._fields})
    settings = FlightSettings(
        z_ref_m=float(shared.z_ref_m), h0_m=float(shared.h0_m), dt_s=float(shared.dt_s),
        CL_min=float(shared.CL_min), CL_max=float(shared.CL_max),
        V_min_mps=float(shared.V_min_mps), t_max_s=float(shared.t_max_s),
        z_floor_m=float(shared.z_floor_m),
        source=DERIVED_NAMES.index(SOURCE_QUANTITY[shared.objective]))
    result = empty_result(len(configs))
    names = (*CYCLE_START_FIELDS, *CYCLE_RANGE_FIELDS)
    cycle = np.stack([result.cycle[n] for n in names])
    out = FlightRecords(**{name: getattr(result, name) for name in FlightRecords._fields
                           if name != 'cycle'}, cycle=cycle)
    run = _kernel(which)
    if which == 'vector':
        _run_ranges(run, len(configs), threads, flights, settings, out, which='flights_vector')
    else:
        import numba

        previous = numba.get_num_threads()
        if threads is not None:
            numba.set_num_threads(max(1, min(threads, numba.config.NUMBA_NUM_THREADS)))
        try:
            _run(run, 'flights', flights, settings, out)
        finally:
            numba.set_num_threads(previous)
    result.cycle = {name: cycle[j] for j, name in enumerate(names)}
    result.cycle |= _held_parameters(configs, result)
    return result


def _held_parameters(configs: Sequence[ClimbConfig], result: FlightResult
                     ) -> dict[str, np.ndarray]:
    """CYCLE_SEEKER_FIELDS of flights without a cycle ESC: their C_L0 and top bank in every
    cycle begun (NaN after)."""
    begun = ~np.isnan(result.cycle['t_start_s'])
    CL0 = np.array([c.CL0 for c in configs])[:, None]
    bank = np.radians(np.array([c.top_bank_deg for c in configs]))[:, None]
    return {name: np.where(begun, value, np.nan) for name, value in (
        ('CL_set', CL0), ('top_bank_set_rad', bank), ('CL_hat', CL0),
        ('top_bank_hat_rad', bank))}
