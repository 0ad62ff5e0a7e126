"""Many flights of cycles at once, on numpy: the batch engine of dynamic soaring.

A flight (``flight = 'cycles'``) is flown as the graph flies it: at each state the sensor
measures J, the ESC answers with the lift rate, the guidance (soaring_guidance.law) with the
roll rate (the roll ESC adds its own when it acts), and the vehicle steps with both held
(``climb.advance``); the flight ends only at a terminal end or its horizon t_max_s. The guidance
steps at every state, the last one included, as its node answers every state.

What is kept of each flight (``FlightResult``): its end, duration, energy gain, peak load
factor, C_L range and states on a C_L limit, the cycles it completed, and per cycle begun
(index c: cycle c, which begins where the guidance's lower turn ends, cycle 0 at the start):
the time, energy and position at its start and, over its states, the least and largest height,
airspeed, C_L and bank (core.cycles turns these into the per-cycle table). Up to
``MAX_CYCLES`` cycles are kept per flight; later ones are counted only.

The compiled kernels fly the same flights (soaring_sim.core.compiled); this engine is their
reference.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from esc_controller.law import GAIN_SETTINGS, EscGains, lift_rate_command
from soaring_common.simtime import step_time_s
from soaring_guidance.cycle_esc import (
    CYCLE_ESC_STATE,
    CycleEscParams,
    cycle_esc_step,
    initial_cycle_esc,
    lift_rate_to_target,
    specific_energy,
)
from soaring_guidance.law import GuidanceParams, guidance_step, initial_guidance
from soaring_sim.core.batch import _plant, roll_limit_columns, shared_settings
from soaring_sim.core.climb import END_REASONS, advance, end_codes, initial_state, on_lift_limit
from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.derived import DERIVED_NAMES, derived_quantities
from soaring_sim.core.model import CL, GAMMA, PHI, PSI, VA, FloatArray, LogWind, X, Y, Z
from soaring_sim.core.wind_change import VW_at
from wind_sensor.measurement import SOURCE_QUANTITY

MAX_CYCLES = 256
"""Cycles kept per flight (a 600 s flight of 8-10 s cycles has under 80)."""
CYCLE_START_FIELDS = ('t_start_s', 'E_start_J', 'x_start_m', 'y_start_m')
CYCLE_SEEKER_FIELDS = ('CL_set', 'top_bank_set_rad', 'CL_hat', 'top_bank_hat_rad')
CYCLE_RANGE_FIELDS = ('z_min_m', 'z_max_m', 'V_min_mps', 'V_max_mps', 'CL_min', 'CL_max',
                      'phi_min_rad', 'phi_max_rad')
"""Per cycle: its start (time, energy, position) and its least and largest height, airspeed,
C_L and bank, over its states; and the held C_L and top bank it flies, with the cycle ESC's
estimates of them (CYCLE_SEEKER_FIELDS: its C_L0 and top_bank_deg without one)."""
RANGE_ROWS = ((Z, 'z'), (VA, 'V'), (CL, 'CL'), (PHI, 'phi'))
_CL, _BANK = CYCLE_ESC_STATE.index('CL'), CYCLE_ESC_STATE.index('bank')


@dataclass(kw_only=True)
class FlightResult:
    """Per flight i: how and when it ended, its energy gain and peak load factor, its C_L range
    and states on a C_L limit, the cycles completed and where it ended (m); ``cycle[field]``
    (N, MAX_CYCLES) per cycle begun (NaN where none)."""

    end_code: np.ndarray
    steps: np.ndarray
    t_f_s: FloatArray
    delta_E_J: FloatArray
    E_end_J: FloatArray
    n_max: FloatArray
    CL_min: FloatArray
    CL_max: FloatArray
    limit_steps: np.ndarray
    cycles: np.ndarray
    x_end_m: FloatArray
    y_end_m: FloatArray
    cycle: dict[str, FloatArray] = field(default_factory=dict)

    def end_reasons(self) -> list[str]:
        return [END_REASONS[c - 1] for c in self.end_code]

    def __len__(self) -> int:
        return len(self.end_code)


def empty_result(count: int) -> FlightResult:
    """A result for ``count`` flights, to be filled."""
    nan = np.full(count, np.nan)
    return FlightResult(
        end_code=np.zeros(count, dtype=np.int64), steps=np.zeros(count, dtype=np.int64),
        t_f_s=nan.copy(), delta_E_J=nan.copy(), E_end_J=nan.copy(), n_max=np.full(count, -np.inf),
        CL_min=np.full(count, np.inf), CL_max=np.full(count, -np.inf),
        limit_steps=np.zeros(count, dtype=np.int64), cycles=np.zeros(count, dtype=np.int64),
        x_end_m=nan.copy(), y_end_m=nan.copy(),
        cycle={name: np.full((count, MAX_CYCLES), np.nan)
               for name in (*CYCLE_START_FIELDS, *CYCLE_RANGE_FIELDS, *CYCLE_SEEKER_FIELDS)})


def concat_results(results: Sequence[FlightResult]) -> FlightResult:
    """The flights of ``results`` as one result, in order (batches flown apart: a study's
    chunks on Dask)."""
    first = results[0]
    arrays = {f.name: np.concatenate([getattr(r, f.name) for r in results])
              for f in dataclasses.fields(FlightResult) if f.name != 'cycle'}
    return FlightResult(**arrays, cycle={name: np.concatenate([r.cycle[name] for r in results])
                                         for name in first.cycle})


def take_flights(result: FlightResult, order: np.ndarray) -> FlightResult:
    """The flights of ``result`` taken in ``order`` (indices)."""
    arrays = {f.name: getattr(result, f.name)[order]
              for f in dataclasses.fields(FlightResult) if f.name != 'cycle'}
    return FlightResult(**arrays, cycle={name: v[order] for name, v in result.cycle.items()})


def _stacked(params: Sequence[Any]) -> Any:
    """One frozen dataclass of per-flight numbers (GuidanceParams, CycleEscParams ...) whose
    fields are arrays of ``params``' values, one per flight."""
    kind = type(params[0])
    return kind(**{f.name: np.array([getattr(p, f.name) for p in params])
                   for f in dataclasses.fields(kind)})


def _take(p: Any, index: np.ndarray) -> Any:
    """The flights ``index`` of a _stacked dataclass."""
    return type(p)(**{f.name: getattr(p, f.name)[index] for f in dataclasses.fields(p)})


def guidance_columns(configs: Sequence[ClimbConfig]) -> GuidanceParams:
    """The guidance's numbers of each flight, as arrays (one value per flight)."""
    return _stacked([c.guidance() for c in configs])


def cycle_esc_columns(configs: Sequence[ClimbConfig]) -> CycleEscParams:
    """The cycle ESC's numbers of each flight, as arrays (one value per flight)."""
    return _stacked([c.cycle_esc_params() for c in configs])


def _gains(configs: Sequence[ClimbConfig], prefix: str = '') -> dict[str, np.ndarray]:
    return {name: np.array([getattr(c, prefix + name) for c in configs], dtype=np.float64)
            for name in GAIN_SETTINGS}


def fly_flights(configs: Sequence[ClimbConfig]) -> FlightResult:
    """Fly every flight of cycles of ``configs`` (they share batch.SHARED_FIELDS) on numpy."""
    if not configs:
        raise ValueError('no flights to fly')
    shared = shared_settings(configs)
    if shared.flight != 'cycles':
        raise ValueError('fly_flights flies flights of cycles (flight = cycles)')
    count = len(configs)
    frames = [c.airframe() for c in configs]
    per = {'m_kg': np.array([a.m_kg for a in frames]), 'S_m2': np.array([a.S_m2 for a in frames]),
           'AR': np.array([a.AR for a in frames]),
           'VW_ref_mps': np.array([c.VW_ref_mps for c in configs]),
           'bias': np.array([c.bias for c in configs], dtype=np.float64),
           **roll_limit_columns(configs)}
    gains, roll = _gains(configs), _gains(configs, 'roll_')
    guide = guidance_columns(configs)
    seek = cycle_esc_columns(configs)
    winds = {name: np.array([getattr(c, name) for c in configs], dtype=np.float64)
             for name in ('VW_change_s', 'VW_after_mps', 'VW_ramp_s')}
    wind_changes = bool((winds['VW_change_s'] > 0.0).any())
    seeking = any(c.seeks_cycles for c in configs)
    source = DERIVED_NAMES.index(SOURCE_QUANTITY[shared.objective])
    x = np.stack([initial_state(c) for c in configs], axis=1)
    active = np.arange(count)
    plant = _plant(shared, per, active)
    memory = initial_guidance(x[PSI], guide)
    seeker = initial_cycle_esc(x[CL], guide.top_bank.copy(), specific_energy(x[Z], x[VA]), seek)
    out = empty_result(count)
    E_row = DERIVED_NAMES.index('E')
    E0 = derived_quantities(x, plant.airframe, plant.wind)[E_row]
    _start_cycle(out, active, np.zeros(count, dtype=np.int64), 0.0, E0, x, seeker)
    ranges = _ranges_at(x)
    codes = np.zeros(count, dtype=np.int8)
    k = 0
    while True:
        t_s = step_time_s(k, shared.dt_s)
        if wind_changes:  # each step flies the wind of its start (core.wind_change)
            plant = dataclasses.replace(plant, wind=LogWind(
                VW_ref_mps=VW_at(t_s, per['VW_ref_mps'][active], *(
                    winds[n][active] for n in ('VW_change_s', 'VW_after_mps', 'VW_ramp_s'))),
                z_ref_m=plant.wind.z_ref_m, h0_m=plant.wind.h0_m))
        d = derived_quantities(x, plant.airframe, plant.wind)
        n = d[DERIVED_NAMES.index('n')]
        # the controllers answer the state: the sensor, the ESC, the guidance, the roll ESC
        J = d[source] + per['bias'][active]
        u_CL = lift_rate_command(t_s, J, EscGains(**{k_: v[active] for k_, v in gains.items()}))
        memory, u_phi, _, new_cycle = guidance_step(
            memory, x[PSI], x[PHI], x[Z], x[VA], x[GAMMA], n, t_s, _take(guide, active))
        u_phi = u_phi + lift_rate_command(t_s, J, EscGains(**{k_: v[active]
                                                            for k_, v in roll.items()}))
        # the cycle ESC: at a new cycle its estimates step and the cycle's parameters are set
        # (a batch with no cycle ESC skips it: its parameters would stay the starts' anyway)
        if seeking:
            seeks = _take(seek, active)
            seeker = cycle_esc_step(seeker, specific_energy(x[Z], x[VA]), t_s, new_cycle,
                                    seeks)
            guide.top_bank[active] = np.where(seeks.seek_bank > 0.5, seeker[_BANK],
                                              guide.top_bank[active])
            u_CL = u_CL + np.where(seeks.seek_CL > 0.5, lift_rate_to_target(
                seeker[_CL], x[CL], seeks), 0.0)
        begun = new_cycle > 0.5
        if begun.any():  # the cycle closes before this state, the next begins at it
            _close_cycles(out, active[begun], ranges, begun)
            out.cycles[active[begun]] += 1
            _start_cycle(out, active[begun], out.cycles[active[begun]], t_s, d[E_row, begun],
                         x[:, begun], tuple(m[begun] for m in seeker))
            ranges = _reset(ranges, x, begun)
        ranges = _widen(ranges, x)
        out.n_max[active] = np.maximum(out.n_max[active], n)
        out.CL_min[active] = np.minimum(out.CL_min[active], x[CL])
        out.CL_max[active] = np.maximum(out.CL_max[active], x[CL])
        out.limit_steps[active] += on_lift_limit(x[CL], shared.CL_min, shared.CL_max)
        finishing = codes != 0
        if finishing.any():
            done = active[finishing]
            _close_cycles(out, done, ranges, finishing)
            out.end_code[done] = codes[finishing]
            out.steps[done] = k
            out.t_f_s[done] = t_s
            out.E_end_J[done] = d[E_row, finishing]
            out.delta_E_J[done] = d[E_row, finishing] - E0[done]
            out.x_end_m[done], out.y_end_m[done] = x[X, finishing], x[Y, finishing]
            keep = ~finishing
            active, x, codes = active[keep], x[:, keep], codes[keep]
            u_CL, u_phi = u_CL[keep], u_phi[keep]
            memory = tuple(m[keep] for m in memory)
            seeker = tuple(m[keep] for m in seeker)
            ranges = {name: v[keep] for name, v in ranges.items()}
            if not len(active):
                return out
            plant = _plant(shared, per, active)
        x_next = advance(x, u_CL, plant, u_phi)
        codes = end_codes(x, x_next, step_time_s(k + 1, shared.dt_s), plant)
        x = x_next
        k += 1


def _ranges_at(x: FloatArray) -> dict[str, FloatArray]:
    """The least and largest height, airspeed, C_L and bank of cycles begun at ``x``."""
    out = {}
    for row, name in RANGE_ROWS:
        out[f'{name}_min'], out[f'{name}_max'] = x[row].copy(), x[row].copy()
    return out


def _reset(ranges: dict[str, FloatArray], x: FloatArray, where: np.ndarray
           ) -> dict[str, FloatArray]:
    fresh = _ranges_at(x)
    return {name: np.where(where, fresh[name], v) for name, v in ranges.items()}


def _widen(ranges: dict[str, FloatArray], x: FloatArray) -> dict[str, FloatArray]:
    out = {}
    for row, name in RANGE_ROWS:
        out[f'{name}_min'] = np.minimum(ranges[f'{name}_min'], x[row])
        out[f'{name}_max'] = np.maximum(ranges[f'{name}_max'], x[row])
    return out


def _start_cycle(out: FlightResult, flights: np.ndarray, index: np.ndarray, t_s: float,
                 E_J: FloatArray, x: FloatArray, seeker: tuple) -> None:
    keep = index < MAX_CYCLES
    rows, cols = flights[keep], index[keep]
    out.cycle['t_start_s'][rows, cols] = t_s
    out.cycle['E_start_J'][rows, cols] = np.asarray(E_J)[keep]
    out.cycle['x_start_m'][rows, cols] = x[X, keep]
    out.cycle['y_start_m'][rows, cols] = x[Y, keep]
    for name, field_name in (('CL', 'CL_set'), ('bank', 'top_bank_set_rad'),
                             ('CL_hat', 'CL_hat'), ('bank_hat', 'top_bank_hat_rad')):
        out.cycle[field_name][rows, cols] = seeker[CYCLE_ESC_STATE.index(name)][keep]


def _close_cycles(out: FlightResult, flights: np.ndarray, ranges: dict[str, FloatArray],
                  where: np.ndarray) -> None:
    """Write the ranges of the open cycle of ``flights`` (the ``where`` of the active)."""
    index = out.cycles[flights]
    keep = index < MAX_CYCLES
    rows, cols = flights[keep], index[keep]
    names = dict(zip(('z_min', 'z_max', 'V_min', 'V_max', 'CL_min', 'CL_max', 'phi_min',
                      'phi_max'), CYCLE_RANGE_FIELDS, strict=True))
    for name, field_name in names.items():
        out.cycle[field_name][rows, cols] = ranges[name][where][keep]
