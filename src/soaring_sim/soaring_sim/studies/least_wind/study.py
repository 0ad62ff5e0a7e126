"""The least-wind study: a scan of VW_ref, then bisection, per species and controller, on a
batch engine; and the optimum, the periodic cycle of least VW_ref under the flights' bounds.

Each flight is ``soaring soar``'s (soar.defaults.SOAR_DEFAULTS, the controller's settings, the
species, VW_ref, the horizon). A wind *sustains* a controller when its flight does
(core.cycles.flight_summary). The controller's least wind is found in two steps: on the scan's
grid, the lowest wind that sustains; then bisection between it and the grid wind below, to
``tolerance_mps`` (a flight between that sustains moves the top of the bracket down, one that
does not its foot up). Where a controller sustains at no grid wind, it has none. The table says
too up to which grid wind it sustains: too much wind ends a flight as well.

The optimum (optimal.cycle_ocp.solve_least_wind_cycle) is solved with the flights' bounds: the
same C_L interval (C_L free in it; also held at the flights' C_L0, the best a constant C_L can
do), the height floor the flights end at (z_floor_m), the species' bank and roll-rate limits,
and the paper's load-factor bound (3; the flights' own peak is reported beside it).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from soaring_sim.core.climb import END_REASONS
from soaring_sim.core.config import ClimbConfig, config_from_mapping
from soaring_sim.core.cycles import LAST_CYCLES, flight_summary, result_rows
from soaring_sim.core.flights import FlightResult
from soaring_sim.soar.contributions import controller_config
from soaring_sim.soar.controllers import CONTROLLERS
from soaring_sim.soar.defaults import SOAR_DEFAULTS

SPECIES = ('WAN', 'BBA', 'GHA')
Fly = Callable[[Sequence[ClimbConfig]], FlightResult]
"""Flies a batch of flights of cycles (a batch engine, on Dask or here)."""
Progress = Callable[[str, int], None]
"""Told each stage's name and its flights, before it flies them."""


@dataclass(frozen=True, kw_only=True)
class Plan:
    """What the study flies: species, controllers, the scan's winds (m/s), the bisection's
    tolerance (m/s), the flights' horizon and step (s), the C_L law's regime and any further
    settings of every flight."""

    species: tuple[str, ...] = SPECIES
    controllers: tuple[str, ...] = CONTROLLERS
    winds_mps: tuple[float, ...] = tuple(float(v) for v in np.arange(8.0, 30.01, 1.0))
    tolerance_mps: float = 0.05
    horizon_s: float = float(SOAR_DEFAULTS['t_max_s'])
    dt_s: float = 0.00125
    regime: str = 'dither-dominated'
    settings: tuple[tuple[str, Any], ...] = ()

    def base(self, species: str) -> ClimbConfig:
        """The flight of ``species`` before its controller and wind."""
        return config_from_mapping(dict(SOAR_DEFAULTS) | {
            'species': species, 't_max_s': self.horizon_s, 'dt_s': self.dt_s} | dict(
                self.settings))

    def config(self, species: str, controller: str, VW_ref_mps: float) -> ClimbConfig:
        """The flight of ``species`` by ``controller`` at ``VW_ref_mps`` (NoSchedule: a held
        schedule whose reference does not cycle)."""
        base = dataclasses.replace(self.base(species), VW_ref_mps=float(VW_ref_mps))
        try:
            return controller_config(base, controller, self.regime)
        except ValueError as exc:
            if controller == 'schedule':
                raise NoSchedule(str(exc)) from None
            raise


class NoSchedule(ValueError):
    """A held schedule's reference flight completed too few cycles to hold one."""


def outcome(result: FlightResult, i: int, horizon_s: float) -> dict[str, Any]:
    """What flight ``i`` did: whether it sustains, how it ended, the cycles it completed, its
    energy per cycle over its last LAST_CYCLES complete cycles (J) and its peak load factor."""
    rows = result_rows(result, i)
    summary = flight_summary(rows, end_reason=END_REASONS[int(result.end_code[i]) - 1],
                             t_f_s=float(result.t_f_s[i]), horizon_s=horizon_s)
    last = [r['delta_E_J'] for r in rows if r['complete']][1:][-LAST_CYCLES:]
    return {'sustains': summary['sustains'], 'end_reason': summary['end_reason'],
            't_f_s': summary['t_f_s'], 'cycles': summary['cycles'],
            'dE_per_cycle_J': float(np.mean(last)) if last else math.nan,
            'mean_cycle_s': summary['mean_cycle_s'], 'n_max': float(result.n_max[i])}


def fly_rows(plan: Plan, cells: Sequence[tuple[str, str, float]], fly: Fly
             ) -> list[dict[str, Any]]:
    """Fly each (species, controller, VW_ref) of ``cells`` in one batch; a row each. A held
    schedule whose reference flight does not cycle has nothing to hold: its row is not flown
    and does not sustain (end_reason 'no_schedule')."""
    configs: dict[int, ClimbConfig] = {}
    unflown: dict[int, str] = {}
    for i, cell in enumerate(cells):
        try:
            configs[i] = plan.config(*cell)
        except NoSchedule:
            unflown[i] = 'no_schedule'
    result = fly(list(configs.values())) if configs else None
    at = {i: j for j, i in enumerate(configs)}
    rows = []
    for i, (s, c, v) in enumerate(cells):
        row = {'species': s, 'controller': c, 'VW_ref_mps': v}
        if i in at:
            row |= outcome(result, at[i], plan.horizon_s)
        else:
            row |= {'sustains': False, 'end_reason': unflown[i], 't_f_s': 0.0, 'cycles': 0,
                    'dE_per_cycle_J': math.nan, 'mean_cycle_s': math.nan, 'n_max': math.nan}
        rows.append(row)
    return rows


def least_on_grid(rows: Sequence[dict[str, Any]]) -> tuple[float | None, float | None]:
    """(the grid wind below, the lowest grid wind that sustains) of one species and
    controller's scan rows; (None, None) where none sustains. (Too much wind may end a flight
    too, by stall: the winds that sustain are a band, and the least wind is its foot.)"""
    ordered = sorted(rows, key=lambda r: r['VW_ref_mps'])
    for j, r in enumerate(ordered):
        if r['sustains']:
            return (ordered[j - 1]['VW_ref_mps'] if j else None), r['VW_ref_mps']
    return None, None


def sustained_band(rows: Sequence[dict[str, Any]]) -> tuple[float | None, float | None]:
    """The lowest and highest grid winds that sustain (None, None where none does)."""
    winds = [r['VW_ref_mps'] for r in rows if r['sustains']]
    return (min(winds), max(winds)) if winds else (None, None)


def study(plan: Plan, fly: Fly, progress: Progress | None = None) -> dict[str, Any]:
    """The scan, the bisection and the least winds: {'scan': rows, 'bisection': rows,
    'least': {(species, controller): VW_ref or None}}."""
    say = progress or (lambda stage, count: None)
    cells = [(s, c, v) for s in plan.species for c in plan.controllers for v in plan.winds_mps]
    say('scan', len(cells))
    scan = fly_rows(plan, cells, fly)
    brackets: dict[tuple[str, str], list[float | None]] = {}
    for s in plan.species:
        for c in plan.controllers:
            low, high = least_on_grid([r for r in scan if (r['species'], r['controller']) ==
                                       (s, c)])
            brackets[(s, c)] = [low, high]
    bisection: list[dict[str, Any]] = []
    rounds = 0
    while True:
        open_ = {k: (lo + hi) / 2.0 for k, (lo, hi) in brackets.items()
                 if lo is not None and hi is not None and hi - lo > plan.tolerance_mps}
        if not open_:
            break
        rounds += 1
        say(f'bisection round {rounds}', len(open_))
        flown = fly_rows(plan, [(s, c, v) for (s, c), v in open_.items()], fly)
        for r in flown:
            key = (r['species'], r['controller'])
            brackets[key][1 if r['sustains'] else 0] = r['VW_ref_mps']
        bisection += flown
    least = {k: hi for k, (lo, hi) in brackets.items()}
    return {'scan': scan, 'bisection': bisection, 'least': least}


def optimum(species: str, plan: Plan, *, CL_fixed: float | None = None) -> Any:
    """The periodic cycle of least VW_ref of ``species`` under the flights' bounds
    (a LeastWindCycle), C_L free or held at ``CL_fixed``."""
    from soaring_sim.optimal.cycle_ocp import solve_least_wind_cycle

    base = plan.base(species)
    phi_max_deg, roll_rate_max_degps = base.roll_limits()
    return solve_least_wind_cycle(
        airframe=base.airframe(), z_ref_m=base.z_ref_m, h0_m=base.h0_m,
        CL_bounds=(base.CL_min, base.CL_max), z_min_m=base.z_floor_m or 1.0,
        phi_max_deg=phi_max_deg, roll_rate_max_degps=roll_rate_max_degps,
        V_min_mps=base.V_min_mps, CL_fixed=CL_fixed)


def least_wind_table(result: dict[str, Any], optima: dict[str, dict[str, Any]],
                     plan: Plan) -> list[dict[str, Any]]:
    """One row per species and controller: its least VW_ref, the optimum's (C_L free, and
    held at the flights' C_L0), the ratios, and at its least wind its flight's peak load
    factor and mean cycle, and the highest grid wind that sustains."""
    flown = result['scan'] + result['bisection']
    rows = []
    for (s, c), least in result['least'].items():
        band = sustained_band([r for r in result['scan']
                               if (r['species'], r['controller']) == (s, c)])
        at = next((r for r in flown if (r['species'], r['controller'], r['VW_ref_mps']) ==
                   (s, c, least)), None)
        free, fixed = optima[s]['free'], optima[s]['fixed']
        rows.append({
            'species': s, 'controller': c, 'least_VW_ref_mps': least,
            'optimum_VW_ref_mps': free['VW_ref_mps'],
            'ratio': least / free['VW_ref_mps'] if least is not None else None,
            'optimum_fixed_CL_VW_ref_mps': fixed['VW_ref_mps'],
            'ratio_fixed_CL': least / fixed['VW_ref_mps'] if least is not None else None,
            'sustains_up_to_mps': band[1],
            'n_max': at['n_max'] if at else None,
            'mean_cycle_s': at['mean_cycle_s'] if at else None,
            'optimum_period_s': free['period_s']})
    return rows
