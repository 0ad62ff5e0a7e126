"""The cycle-scale ESC study: does an ESC seek in dynamic soaring once the cycle is the episode?

Every flight is ``soaring soar``'s (soar.defaults.SOAR_DEFAULTS, C_L held: no C_L law) on the
numpy flight engine, the cycle ESC (soaring_guidance.cycle_esc) seeking the held C_L and the
upper turn's top bank. What is measured, per species:

- **the map**: the two parameters held fixed from the start on a grid; a cell's value is the
  energy its flight settles at (the mean energy at the start of its last LAST_CYCLES cycles,
  J), where it sustains. A settled cycle gains 0 J, whatever its parameters: what the
  parameters change is the energy level the cycle holds, so the level is the map, and the
  energy a cycle gains (the ESC's objective) is its gradient's messenger (a better parameter
  gains energy until the level settles higher);
- **the poor starts**: each parameter at an edge of the range where held flights sustain, on
  both sides of the best where that side sustains, and combinations;
- **adaptation**, per poor start and perturbation phase: the ESC's energy per cycle against the
  start held and the grid's best held; the gap closure per cycle
  (E_ESC - E_start) / (E_best - E_start), E_start and E_best the held flights' settled levels;
  the cycles until it stays at or above CLOSURE_TARGET; the energy lost while learning (the
  sum over the first TARGET_CYCLES cycles of the best held flight's energy less the ESC's);
  the feedback's share (the ESC against its perturbation alone, gains 0, as a share of the
  gap); the states on a C_L limit; the sign of the estimates' first move against the map's
  finite difference at the start; and the same with a constant added to J (the washout must
  remove it);
- **a changing wind**: VW_ref stepped (and ramped) mid-flight; the ESC from the old wind's best
  against that best held, the new wind's best held as the target;
- **averaging**: the ESC's first drift against the one its perturbation alone predicts
  (gain times the demodulated J of the open-loop flight, per cycle).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from soaring_guidance.cycle_esc import washout_in_phase
from soaring_sim.core.config import ClimbConfig, config_from_mapping
from soaring_sim.core.cycles import LAST_CYCLES
from soaring_sim.core.flights import FlightResult
from soaring_sim.soar.controllers import controller_settings
from soaring_sim.soar.defaults import SOAR_DEFAULTS

SPECIES_WIND_MPS = {'WAN': 15.0, 'BBA': 17.0, 'GHA': 17.0}
"""The wind each species is studied at: WAN's soar default; BBA and GHA at about 1.1 times
their least wind with C_L held (docs/cycles.md), as WAN's default is."""
PHASES_DEG = tuple(float(p) for p in range(0, 360, 45))
CLOSURE_TARGET = 0.9
"""Within 5% of the best's energy per cycle, read as the issue does: a gap closure of 0.9."""
TARGET_CYCLES = 30
FEEDBACK_SHARE_FLOOR = 0.25
Fly = Callable[[Sequence[ClimbConfig]], FlightResult]
Progress = Callable[[str, int], None]

CYCLE_ESC_TUNING: dict[str, Any] = {'cycle_esc': 'CL0+top_bank'}
"""The study's cycle ESC: both parameters, the settings' defaults (soaring soar
--controller cycle-esc flies the same)."""


@dataclass(frozen=True, kw_only=True)
class Plan:
    """What the study flies: species, horizon and step (s), the grid's axes, the phases, the
    wind change and any further settings of every flight."""

    species: tuple[str, ...] = ('WAN', 'BBA', 'GHA')
    horizon_s: float = 420.0
    dt_s: float = 0.01
    CL_axis: tuple[float, ...] = tuple(float(v) for v in np.round(np.arange(0.8, 1.501, 0.05),
                                                                   3))
    bank_axis_deg: tuple[float, ...] = tuple(float(v) for v in range(45, 76, 5))
    phases_deg: tuple[float, ...] = PHASES_DEG
    wind_step_mps: float = 4.0
    wind_change_cycle: int = 30
    wind_ramp_s: float = 120.0
    tuning: tuple[tuple[str, Any], ...] = tuple(CYCLE_ESC_TUNING.items())
    settings: tuple[tuple[str, Any], ...] = ()

    def base(self, species: str, **over: Any) -> dict[str, Any]:
        """The settings of ``species``'s flights before their parameters."""
        return (dict(SOAR_DEFAULTS) | controller_settings('constant') | {
            'species': species, 'VW_ref_mps': SPECIES_WIND_MPS.get(species, 15.0),
            't_max_s': self.horizon_s, 'dt_s': self.dt_s} | dict(self.settings) | over)

    def held(self, species: str, CL0: float, bank_deg: float, **over: Any) -> ClimbConfig:
        """A flight with the two parameters held fixed."""
        return config_from_mapping(self.base(species, **over) | {
            'CL0': float(CL0), 'top_bank_deg': float(bank_deg)})

    def seeking(self, species: str, CL0: float, bank_deg: float, phase_deg: float,
                **over: Any) -> ClimbConfig:
        """The cycle ESC from (CL0, bank) at perturbation phase ``phase_deg``."""
        return config_from_mapping(self.base(species, **over) | dict(self.tuning) | {
            'CL0': float(CL0), 'top_bank_deg': float(bank_deg),
            'cycle_esc_phase_deg': float(phase_deg)} | over)


def settled_energy(result: FlightResult, i: int) -> float:
    """The energy flight ``i`` settles at (mean at the start of its last LAST_CYCLES cycles,
    J), NaN unless it held its horizon."""
    if result.end_reasons()[i] != 'time_limit':
        return math.nan
    n = int(result.cycles[i])
    return float(np.nanmean(result.cycle['E_start_J'][i, max(n - LAST_CYCLES + 1, 0):n + 1]))


@dataclass(frozen=True, kw_only=True)
class GridMap:
    """The held flights' settled energy (J; NaN where a flight does not sustain) on the grid
    CL_axis x bank_axis_deg, and its best cell."""

    CL_axis: tuple[float, ...]
    bank_axis_deg: tuple[float, ...]
    energy_J: np.ndarray

    @property
    def best(self) -> tuple[float, float, float]:
        """(C_L, bank in deg, settled energy in J) of the best cell."""
        j, k = np.unravel_index(np.nanargmax(self.energy_J), self.energy_J.shape)
        return self.CL_axis[j], self.bank_axis_deg[k], float(self.energy_J[j, k])

    def at(self, CL0: float, bank_deg: float) -> float:
        return float(self.energy_J[self.CL_axis.index(CL0), self.bank_axis_deg.index(bank_deg)])

    def gradient_sign(self, CL0: float, bank_deg: float) -> tuple[float, float]:
        """The signs of the map's finite differences at a cell (central where both sides
        sustain, else one-sided; 0 where neither does), per parameter."""
        E = self.energy_J
        j, k = self.CL_axis.index(CL0), self.bank_axis_deg.index(bank_deg)

        def side(a: float, b: float) -> float:
            return float(np.sign(b - a)) if np.isfinite(a) and np.isfinite(b) else 0.0

        def along(values: np.ndarray, i: int) -> float:
            lo = values[i - 1] if i > 0 else math.nan
            hi = values[i + 1] if i + 1 < len(values) else math.nan
            if np.isfinite(lo) and np.isfinite(hi):
                return side(lo, hi)
            return side(values[i], hi) if np.isfinite(hi) else side(lo, values[i])
        return along(E[:, k], j), along(E[j, :], k)


def fly_grid(plan: Plan, species: str, fly: Fly) -> GridMap:
    """The map of ``species``: every grid cell held fixed."""
    cells = [(c, b) for c in plan.CL_axis for b in plan.bank_axis_deg]
    result = fly([plan.held(species, c, b) for c, b in cells])
    energy = np.array([settled_energy(result, i) for i in range(len(cells))])
    return GridMap(CL_axis=plan.CL_axis, bank_axis_deg=plan.bank_axis_deg,
                   energy_J=energy.reshape(len(plan.CL_axis), len(plan.bank_axis_deg)))


def poor_starts(grid: GridMap) -> list[tuple[float, float]]:
    """Each parameter at an edge of the range where held flights sustain (at the other's best
    value, on each side of the best where that side sustains), and the corners of that range
    that sustain; in a stable order, without repeats."""
    CL_best, bank_best, _ = grid.best
    E = grid.energy_J
    ok = np.isfinite(E)
    k_best = grid.bank_axis_deg.index(bank_best)
    j_best = grid.CL_axis.index(CL_best)
    CL_ok = [grid.CL_axis[j] for j in np.flatnonzero(ok[:, k_best])]
    bank_ok = [grid.bank_axis_deg[k] for k in np.flatnonzero(ok[j_best, :])]
    starts = [(c, bank_best) for c in (min(CL_ok), max(CL_ok)) if c != CL_best]
    starts += [(CL_best, b) for b in (min(bank_ok), max(bank_ok)) if b != bank_best]
    edges_CL = [grid.CL_axis[j] for j in np.flatnonzero(ok.any(axis=1))]
    for c in (min(edges_CL), max(edges_CL)):
        if c == CL_best:
            continue
        row = [grid.bank_axis_deg[k] for k in np.flatnonzero(ok[grid.CL_axis.index(c), :])]
        starts += [(c, min(row)), (c, max(row))]
    unique: list[tuple[float, float]] = []
    for s in starts:
        if s not in unique and np.isfinite(grid.at(*s)):
            unique.append(s)
    return unique


def closure(E_J: np.ndarray, E_start_J: float, E_best_J: float) -> np.ndarray:
    """The gap closed per cycle: (E - E_start) / (E_best - E_start)."""
    return (np.asarray(E_J) - E_start_J) / (E_best_J - E_start_J)


def cycles_to(closures: np.ndarray, target: float = CLOSURE_TARGET) -> int | None:
    """The first cycle from which the closure stays at or above ``target`` to the flight's end
    (None if it never does, or ends below it)."""
    c = np.asarray(closures)
    below = np.flatnonzero(~(c >= target))
    if not len(c) or (len(below) and below[-1] == len(c) - 1):
        return None
    return int(below[-1] + 1) if len(below) else 0


def energy_by_cycle(result: FlightResult, i: int) -> np.ndarray:
    """The energy at the start of each cycle begun (J)."""
    n = int(result.cycles[i])
    return result.cycle['E_start_J'][i, :n + 1].copy()


def adaptation(plan: Plan, species: str, grid: GridMap, fly: Fly) -> list[dict[str, Any]]:
    """A row per poor start and phase (module docstring), with the held and perturbation-alone
    flights and the offset probe flown in the same batch."""
    starts = poor_starts(grid)
    CL_best, bank_best, E_best = grid.best
    offset = {'cycle_esc_J_offset': 100.0}
    alone = {'cycle_esc_CL_gain': 0.0, 'cycle_esc_bank_gain_deg': 0.0}
    configs = [plan.held(species, CL_best, bank_best)]
    cases = []
    for s in starts:
        configs.append(plan.held(species, *s))
        for ph in plan.phases_deg:
            cases.append((s, ph))
            configs += [plan.seeking(species, *s, ph), plan.seeking(species, *s, ph, **alone),
                        plan.seeking(species, *s, ph, **offset)]
    result = fly(configs)
    best_E = energy_by_cycle(result, 0)
    rows = []
    for s, ph in cases:
        held_i = 1 + starts.index(s) * (1 + 3 * len(plan.phases_deg))
        esc_i = held_i + 1 + 3 * plan.phases_deg.index(ph)
        E_start = settled_energy(result, held_i)
        E = energy_by_cycle(result, esc_i)
        E_alone = energy_by_cycle(result, esc_i + 1)
        E_offset = energy_by_cycle(result, esc_i + 2)
        c = closure(E, E_start, E_best)
        at = min(TARGET_CYCLES, len(E) - 1)
        alone_at = E_alone[at] if at < len(E_alone) else math.nan
        CL_hat = result.cycle['CL_hat'][esc_i]
        bank_hat = np.degrees(result.cycle['top_bank_hat_rad'][esc_i])
        first = min(10, int(result.cycles[esc_i]))
        moves = (float(np.sign(CL_hat[first] - CL_hat[0])),
                 float(np.sign(bank_hat[first] - bank_hat[0])))
        fd = grid.gradient_sign(*s)
        k_last = int(result.cycles[esc_i])
        deficit = best_E[:at + 1] - E[:at + 1] if len(best_E) > at else np.array([math.nan])
        rows.append({
            'species': species, 'start_CL': s[0], 'start_bank_deg': s[1], 'phase_deg': ph,
            'end_reason': result.end_reasons()[esc_i], 'cycles': k_last,
            'sustains': result.end_reasons()[esc_i] == 'time_limit',
            'E_start_held_J': E_start, 'E_best_held_J': E_best,
            'closure_at_target': float(c[at]) if len(c) > at else math.nan,
            'closure_final': float(np.mean(c[-LAST_CYCLES:])) if len(c) else math.nan,
            'cycles_to_target': cycles_to(c),
            'energy_lost_learning_J': float(np.sum(deficit)),
            'feedback_share': float((E[at] - alone_at) / (E_best - E_start))
            if len(E) > at else math.nan,
            'alone_sustains': result.end_reasons()[esc_i + 1] == 'time_limit',
            'final_CL': float(CL_hat[k_last]), 'final_bank_deg': float(bank_hat[k_last]),
            'limit_share': float(result.limit_steps[esc_i] / max(result.steps[esc_i], 1)),
            'sign_CL_ok': bool(moves[0] == fd[0]) if fd[0] else None,
            'sign_bank_ok': bool(moves[1] == fd[1]) if fd[1] else None,
            'offset_max_dE_J': float(np.max(np.abs(E_offset[:len(E)] - E[:len(E_offset)])))
            if len(E_offset) and len(E) else math.nan,
            'energy_J': E.tolist(), 'CL_hat': CL_hat[:k_last + 1].tolist(),
            'bank_hat_deg': bank_hat[:k_last + 1].tolist(),
            'best_energy_J': best_E.tolist(),
        })
    return rows


def wind_change(plan: Plan, species: str, grid: GridMap, fly: Fly) -> dict[str, Any]:
    """VW_ref stepped, and ramped over plan.wind_ramp_s, by plan.wind_step_mps at about cycle
    plan.wind_change_cycle: the ESC from the old wind's best (each phase) against that best
    held through the change; the target is the new wind's grid best held from the start."""
    CL_best, bank_best, _ = grid.best
    VW = plan.base(species)['VW_ref_mps']
    after = VW + plan.wind_step_mps
    new = fly_grid(dataclasses.replace(plan, settings=plan.settings + (
        ('VW_ref_mps', after),)), species, fly)
    probe = fly([plan.held(species, CL_best, bank_best)])
    change_s = float(probe.cycle['t_start_s'][0, plan.wind_change_cycle])
    horizon = change_s + plan.horizon_s
    out: dict[str, Any] = {'VW_before_mps': VW, 'VW_after_mps': after, 'change_s': change_s,
                           'best_after': new.best, 'best_before': grid.best, 'kinds': {}}
    for kind, ramp in (('step', 0.0), ('ramp', plan.wind_ramp_s)):
        over = {'VW_change_s': change_s, 'VW_after_mps': after, 'VW_ramp_s': ramp,
                't_max_s': horizon}
        configs = [plan.held(species, CL_best, bank_best, **over)] + [
            plan.seeking(species, CL_best, bank_best, ph, **over) for ph in plan.phases_deg]
        result = fly(configs)
        E_held = energy_by_cycle(result, 0)
        E_start = settled_energy(result, 0)
        E_best = new.best[2]
        rows = []
        for j, ph in enumerate(plan.phases_deg, start=1):
            E = energy_by_cycle(result, j)
            t = result.cycle['t_start_s'][j, :len(E)]
            after_change = np.flatnonzero(t >= change_s + ramp)
            c = closure(E[after_change], E_start, E_best) if len(after_change) else np.array([])
            k_last = int(result.cycles[j])
            rows.append({
                'phase_deg': ph, 'end_reason': result.end_reasons()[j],
                'cycles_after_change': len(after_change),
                'cycles_to_target': cycles_to(c),
                'closure_final': float(np.mean(c[-LAST_CYCLES:])) if len(c) else math.nan,
                'final_CL': float(result.cycle['CL_hat'][j, k_last]),
                'final_bank_deg': float(np.degrees(result.cycle['top_bank_hat_rad'][j,
                                                                                      k_last])),
                'held_lost_J': float(np.sum(E[after_change[:TARGET_CYCLES]]
                                            - E_held[after_change[:TARGET_CYCLES]]))
                if len(E_held) > (after_change[:TARGET_CYCLES].max(initial=0)) else math.nan,
                'energy_J': E.tolist(), 'held_energy_J': E_held.tolist(),
                'change_cycle': int(after_change[0]) if len(after_change) else None})
        out['kinds'][kind] = {'E_held_after_J': E_start, 'E_best_after_J': E_best,
                              'held_end_reason': result.end_reasons()[0], 'rows': rows}
    return out


def averaging_check(plan: Plan, species: str, grid: GridMap, fly: Fly,
                    cycles: int = 12) -> list[dict[str, Any]]:
    """Per poor start (phase 0): the ESC's drift of each estimate over its first ``cycles``
    seeking cycles, against the drift averaging predicts from the perturbation alone (the same
    flight with the gains 0): each gain times the demodulated, washed-out J of that open-loop
    flight, summed over the same cycles. On a static map the two agree (tests); how far they
    differ here is how far the cycle map is from static at this time scale."""
    alone = {'cycle_esc_CL_gain': 0.0, 'cycle_esc_bank_gain_deg': 0.0}
    starts = poor_starts(grid)
    configs = []
    for s in starts:
        configs += [plan.seeking(species, *s, 0.0), plan.seeking(species, *s, 0.0, **alone)]
    result = fly(configs)
    rows = []
    for n, s in enumerate(starts):
        esc, open_loop = 2 * n, 2 * n + 1
        p = configs[esc].cycle_esc_params()
        m = configs[open_loop].airframe().m_kg
        E = energy_by_cycle(result, open_loop)
        hold = max(int(p.hold), 1)
        last = hold + cycles
        if len(E) <= last + 1 or len(energy_by_cycle(result, esc)) <= last + 1:
            rows.append({'start_CL': s[0], 'start_bank_deg': s[1], 'flown': False})
            continue
        J = np.diff(E) / m  # J of cycle k: its specific energy gained
        eta = J[hold]
        demod_CL = demod_bank = 0.0
        for k in range(hold + 1, last):
            hp = J[k] - eta
            eta += p.washout * (J[k] - eta)
            demod_CL += hp * math.sin(p.CL_omega * k + p.phase)
            demod_bank += hp * math.sin(p.bank_omega * k + p.phase)
        CL_hat = result.cycle['CL_hat'][esc]
        bank_hat = np.degrees(result.cycle['top_bank_hat_rad'][esc])
        rows.append({
            'start_CL': s[0], 'start_bank_deg': s[1], 'flown': True, 'cycles': cycles,
            'CL_drift': float(CL_hat[last] - CL_hat[hold]),
            'CL_predicted': float(p.CL_gain * demod_CL),
            'bank_drift_deg': float(bank_hat[last] - bank_hat[hold]),
            'bank_predicted_deg': math.degrees(p.bank_gain * demod_bank),
            'washout_in_phase_CL': washout_in_phase(2 * math.pi / p.CL_omega, p.washout)})
    return rows


def hold_ablation(plan: Plan, species: str, grid: GridMap, fly: Fly) -> dict[str, Any]:
    """The adaptation's ESC flights with the start's hold taken away (cycle_esc_hold_cycles
    0: the perturbation and the seeking from the first cycle): how many sustain and meet the
    targets (closure within TARGET_CYCLES, the feedback share not flown here)."""
    starts = poor_starts(grid)
    _, _, E_best = grid.best
    configs = [plan.held(species, *s) for s in starts]
    cases = [(s, ph) for s in starts for ph in plan.phases_deg]
    configs += [plan.seeking(species, *s, ph, cycle_esc_hold_cycles=0) for s, ph in cases]
    result = fly(configs)
    sustain = meet = 0
    for n, (s, _) in enumerate(cases):
        i = len(starts) + n
        ok = result.end_reasons()[i] == 'time_limit'
        to = cycles_to(closure(energy_by_cycle(result, i),
                               settled_energy(result, starts.index(s)), E_best))
        sustain += ok
        meet += bool(ok and to is not None and to <= TARGET_CYCLES)
    return {'flights': len(cases), 'sustain': sustain, 'meet': meet}
