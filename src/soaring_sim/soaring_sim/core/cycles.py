"""The cycles of a flight, one row each, and the flight's summary over them.

A cycle begins where the guidance's lower turn ends (cycle 0 at the start of the flight) and
lasts until the next begins; the last one is open when the flight ends. Its row
(CYCLE_COLUMNS): the cycle, whether it is complete, its start and end time (s), the energy at
its start and gained over it (J: at the next cycle's start less at its own; the open one to the
flight's end),
its least and largest height (m), airspeed (m/s), C_L and bank (deg), and how far it carried the
bird across the wind (x, m) and upwind (y, m: the wind blows toward -y).

The same rows come from two sources, worked out apart: a batch engine's FlightResult
(``result_rows``) and a flown trajectory's columns, in process or read from a bag
(``trajectory_rows``: a state belongs to the cycle the guidance counts at it).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from soaring_sim.core.flights import MAX_CYCLES, FlightResult

CYCLE_COLUMNS = ('cycle', 'complete', 't_start_s', 't_end_s', 'duration_s', 'E_start_J',
                 'delta_E_J', 'z_min_m', 'z_max_m', 'V_min_mps', 'V_max_mps', 'CL_min', 'CL_max',
                 'phi_min_deg', 'phi_max_deg', 'across_wind_m', 'upwind_m')
LAST_CYCLES = 10
"""A flight sustains soaring when it holds its horizon and loses no energy over its last this
many complete cycles (issue 33's definition)."""
SUSTAIN_SHARE = 1e-3
"""'Loses no energy' within this share of the energy at the start of those cycles: a flight
that has settled into its limit cycle gains 0 J a cycle, up to where within a step each cycle's
boundary falls (about a joule)."""


def result_rows(result: FlightResult, i: int) -> list[dict[str, Any]]:
    """The cycles of flight ``i`` of a batch engine's result."""
    c = result.cycle
    begun = min(int(result.cycles[i]) + 1, MAX_CYCLES)
    rows = []
    for k in range(begun):
        complete = k + 1 < begun or (k + 1 == MAX_CYCLES and k < result.cycles[i])
        nxt = k + 1 < begun
        end_t = c['t_start_s'][i, k + 1] if nxt else result.t_f_s[i]
        end_E = c['E_start_J'][i, k + 1] if nxt else result.E_end_J[i]
        end_x = c['x_start_m'][i, k + 1] if nxt else result.x_end_m[i]
        end_y = c['y_start_m'][i, k + 1] if nxt else result.y_end_m[i]
        rows.append(_row(k, complete, c['t_start_s'][i, k], end_t, c['E_start_J'][i, k],
                         end_E - c['E_start_J'][i, k],
                         {name: c[name][i, k] for name in c}, end_x - c['x_start_m'][i, k],
                         end_y - c['y_start_m'][i, k]))
    return rows


def trajectory_rows(columns: Mapping[str, np.ndarray], cycle: np.ndarray
                    ) -> list[dict[str, Any]]:
    """The cycles of a flown flight: ``columns`` its /bird/state columns by name (``t``, ``x``,
    ``y``, ``z``, ``V_a``, ``C_L``, ``phi``, ``E``: core.loop.Trajectory.columns or a bag's) and
    ``cycle`` the guidance's count at each state."""
    cycle = np.asarray(cycle)
    starts = np.flatnonzero(np.r_[True, np.diff(cycle) != 0])
    t, E, x, y = (np.asarray(columns[k]) for k in ('t', 'E', 'x', 'y'))
    rows = []
    for j, first in enumerate(starts):
        last = starts[j + 1] if j + 1 < len(starts) else len(t) - 1
        span = slice(first, (starts[j + 1] if j + 1 < len(starts) else len(t)))
        ranges = {}
        for name, field_name, scale in (('z', 'z', 1.0), ('V_a', 'V', 1.0), ('C_L', 'CL', 1.0),
                                        ('phi', 'phi', 1.0)):
            values = np.asarray(columns[name])[span] * scale
            ranges[f'{field_name}_min'], ranges[f'{field_name}_max'] = values.min(), values.max()
        rows.append(_row(int(cycle[first]), j + 1 < len(starts), t[first], t[last], E[first],
                         E[last] - E[first], _named(ranges), x[last] - x[first],
                         y[last] - y[first]))
    return rows


def _named(ranges: dict[str, float]) -> dict[str, float]:
    """Ranges keyed as FlightResult.cycle is."""
    names = {'z_min': 'z_min_m', 'z_max': 'z_max_m', 'V_min': 'V_min_mps', 'V_max': 'V_max_mps',
             'CL_min': 'CL_min', 'CL_max': 'CL_max', 'phi_min': 'phi_min_rad',
             'phi_max': 'phi_max_rad'}
    return {names[k]: v for k, v in ranges.items()}


def _row(cycle: int, complete: bool, t_start: float, t_end: float, E_start: float,
         delta_E: float, ranges: Mapping[str, float], across: float, upwind: float
         ) -> dict[str, Any]:
    return {'cycle': cycle, 'complete': bool(complete), 't_start_s': float(t_start),
            't_end_s': float(t_end), 'duration_s': float(t_end - t_start),
            'E_start_J': float(E_start), 'delta_E_J': float(delta_E),
            'z_min_m': float(ranges['z_min_m']),
            'z_max_m': float(ranges['z_max_m']), 'V_min_mps': float(ranges['V_min_mps']),
            'V_max_mps': float(ranges['V_max_mps']), 'CL_min': float(ranges['CL_min']),
            'CL_max': float(ranges['CL_max']),
            'phi_min_deg': math.degrees(float(ranges['phi_min_rad'])),
            'phi_max_deg': math.degrees(float(ranges['phi_max_rad'])),
            'across_wind_m': float(across), 'upwind_m': float(upwind)}


def flight_summary(rows: list[dict[str, Any]], *, end_reason: str, t_f_s: float,
                   horizon_s: float) -> dict[str, Any]:
    """What a flight did over its cycles: how it ended, the cycles completed, the energy per
    complete cycle (mean over all and over the last LAST_CYCLES), the mean cycle, and whether it
    sustains soaring (held its horizon, and its last LAST_CYCLES complete cycles lost no energy:
    their sum at least -SUSTAIN_SHARE of the energy at their start)."""
    complete = [r for r in rows if r['complete']]
    gains = [r['delta_E_J'] for r in complete]
    last = gains[-LAST_CYCLES:]
    held = end_reason == 'time_limit' and t_f_s >= horizon_s - 1e-9
    mean = float(np.mean(gains)) if gains else math.nan
    return {'end_reason': end_reason, 't_f_s': t_f_s, 'held_horizon': held,
            'cycles': len(complete), 'delta_E_per_cycle_J': mean,
            'delta_E_last_cycles_J': float(np.sum(last)) if last else math.nan,
            'last_cycles': len(last),
            'mean_cycle_s': float(np.mean([r['duration_s'] for r in complete])) if complete
            else math.nan,
            'sustains': bool(held and len(last) >= LAST_CYCLES and float(np.sum(last)) >= (
                -SUSTAIN_SHARE * abs(complete[-LAST_CYCLES]['E_start_J'])))}
