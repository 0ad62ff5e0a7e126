"""The Fig. 2g study: optimal windward climbs for several t_f_max beside the ESC climb.

For one config (WAN at phi = 10 deg by default) the ESC climb is flown once (``fly_climb``,
timed), and the optimal climb is solved for t_f_max = 1 s, 2 s, the ESC's t_f and 6 s under
each chosen reading (``readings``). The species comparison solves each species at
t_f_max = its own ESC t_f.

Every ESC climb is judged three ways (``core.ablation``): the same config is also flown in
process with the dither alone (a1 = 0) and with constant C_L (a1 = a2 = 0). The ESC row and
each species row carry those gains (J), the feedback share and the ESC's gain over constant
C_L (J); every optimum's row its gain over constant C_L (J), the species rows as gap_constant_J.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from soaring_common import tables
from soaring_sim.core.ablation import THREE_WAY_COLUMNS, Ablation, ablate_flown
from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.loop import Trajectory
from soaring_sim.core.model import FloatArray, total_energy_J
from soaring_sim.optimal.climb_ocp import N_INTERVALS, ClimbOptimum, solve_climb
from soaring_sim.optimal.readings import DEFAULT_READING
from soaring_sim.optimal.replay import replay
from soaring_sim.vehicles import fly_climb

FIXED_T_F_MAX_S = (1.0, 2.0, 6.0)
SPECIES = ('WAN', 'BBA', 'GHA')
TABLE_COLUMNS = ('reading', 't_f_max_s', 't_f_s', 'solve_s', 'delta_E_J', 'vs_ESC_pct',
                 'delta_E_replay_J', 'CL_min', 'CL_max', 'n_max', 'iterations', 'status',
                 *THREE_WAY_COLUMNS)
"""The ESC row fills every THREE_WAY_COLUMNS column; an optimum's row only
gain_over_constant_J (its delta_E less the constant-C_L climb's), the rest blank."""
GAP_COLUMNS = ('species', 'reading', 't_f_ESC_s', 'delta_E_ESC_J', *THREE_WAY_COLUMNS,
               'delta_E_opt_J', 'gap_J', 'gap_pct', 'gap_constant_J', 't_f_opt_s', 'solve_s',
               'status')
"""gap_J = delta_E_opt - delta_E_ESC; gap_constant_J = delta_E_opt - delta_E_constant (J)."""
Progress = Callable[[str], None]
ConfigFor = Callable[[str], ClimbConfig]
"""species name -> the config of that species' climb."""


@dataclass(frozen=True, kw_only=True)
class EscClimb:
    """The ESC climb of one config, with its wall time (s) in this process and its gain beside
    the same config flown with the dither alone and with constant C_L."""

    trajectory: Trajectory
    E_J: FloatArray
    wall_s: float
    ablation: Ablation

    @property
    def t_f_s(self) -> float:
        return float(self.trajectory.t_s[-1])

    @property
    def delta_E_J(self) -> float:
        return float(self.E_J[-1] - self.E_J[0])

    def row(self) -> dict[str, Any]:
        CL = self.trajectory.x[:, -1]
        return {'reading': 'ESC', 't_f_max_s': 'ESC', 't_f_s': self.t_f_s,
                'solve_s': self.wall_s, 'delta_E_J': self.delta_E_J, 'vs_ESC_pct': 0.0,
                'delta_E_replay_J': self.delta_E_J,
                'CL_min': float(CL.min()), 'CL_max': float(CL.max()),
                'n_max': float(self.trajectory.column('n').max()), 'iterations': 0,
                'status': self.trajectory.end_reason, **self.ablation.three_way()}


def fly_esc(config: ClimbConfig) -> EscClimb:
    """Fly and time the ESC climb, then fly (untimed) its dither alone and constant C_L."""
    started = time.perf_counter()
    trajectory = fly_climb(config)
    wall_s = time.perf_counter() - started
    E = np.asarray(total_energy_J(trajectory.x.T, config.airframe()))
    return EscClimb(trajectory=trajectory, E_J=E, wall_s=wall_s,
                    ablation=ablate_flown(config, float(E[-1] - E[0])))


def t_f_max_plan(esc_t_f_s: float, fixed: Sequence[float] = FIXED_T_F_MAX_S) -> list[float]:
    """The fixed bounds and the ESC's t_f, in increasing order."""
    return sorted({*map(float, fixed), esc_t_f_s})


def percent_of(value: float, reference: float) -> float:
    """100 (value - reference) / |reference|, NaN for a zero reference."""
    return 100.0 * (value - reference) / abs(reference) if reference else math.nan


def optimum_row(config: ClimbConfig, optimum: ClimbOptimum, esc_delta_E_J: float = math.nan,
                constant_delta_E_J: float = math.nan) -> dict[str, Any]:
    """The table row of one optimum, with its gain flown open loop through the simulator (C_L
    within the solve's own bounds), its gain relative to the ESC's (%) and its gain over the
    constant-C_L climb's ``constant_delta_E_J`` (J; the other THREE_WAY_COLUMNS blank)."""
    _, x = replay(config, optimum.solution, optimum.CL_bounds)
    E = total_energy_J(x.T, config.airframe())
    return optimum.row() | {'delta_E_replay_J': float(E[-1] - E[0]),
                            'vs_ESC_pct': percent_of(optimum.delta_E_J, esc_delta_E_J),
                            **dict.fromkeys(THREE_WAY_COLUMNS, ''),
                            'gain_over_constant_J': optimum.delta_E_J - constant_delta_E_J}


@dataclass(frozen=True, kw_only=True)
class Fig2gStudy:
    """The ESC climb of one config and its optima per reading (in the order run)."""

    config: ClimbConfig
    esc: EscClimb
    optima: dict[str, list[ClimbOptimum]]
    rows: list[dict[str, Any]]


def run_study(config: ClimbConfig, *, readings: Sequence[str] = (DEFAULT_READING,),
              fixed_t_f_max_s: Sequence[float] = FIXED_T_F_MAX_S,
              n_intervals: int = N_INTERVALS, progress: Progress = print,
              solved: Callable[[], None] = lambda: None) -> Fig2gStudy:
    """Fly the ESC climb, then solve the optimum for each reading and t_f_max of the plan
    (``progress`` takes a line per climb and solve, ``solved`` is called after each solve)."""
    esc = fly_esc(config)
    progress(f'ESC climb: t_f {esc.t_f_s:.4g} s, delta_E {esc.delta_E_J:.4g} J '
             f'({esc.trajectory.end_reason}, {esc.wall_s:.3f} s wall); '
             f'{esc.ablation.line()}')
    optima: dict[str, list[ClimbOptimum]] = {}
    rows = []
    for reading in readings:
        optima[reading] = []
        for t_f_max in t_f_max_plan(esc.t_f_s, fixed_t_f_max_s):
            optimum = solve_climb(config, t_f_max, esc=esc.trajectory, n_intervals=n_intervals,
                                  reading=reading)
            optima[reading].append(optimum)
            rows.append(optimum_row(config, optimum, esc.delta_E_J,
                                    esc.ablation.constant_J))
            progress(_line(optimum))
            solved()
    return Fig2gStudy(config=config, esc=esc, optima=optima, rows=rows + [esc.row()])


def species_gaps(config_for: ConfigFor, species: Sequence[str] = SPECIES, *,
                 readings: Sequence[str] = (DEFAULT_READING,), n_intervals: int = N_INTERVALS,
                 progress: Progress = print,
                 solved: Callable[[], None] = lambda: None) -> list[dict[str, Any]]:
    """Per species and reading: the optimal gain at t_f_max = that species' ESC t_f against
    the ESC gain (J and %) and against constant C_L (J), with the ESC climb's three-way
    columns (THREE_WAY_COLUMNS); ``progress`` takes a line per solve, ``solved`` is called
    after each."""
    rows = []
    for name in species:
        config = config_for(name)
        esc = fly_esc(config)
        for reading in readings:
            optimum = solve_climb(config, esc.t_f_s, esc=esc.trajectory,
                                  n_intervals=n_intervals, reading=reading)
            s = optimum.solution
            gap = optimum.delta_E_J - esc.delta_E_J
            rows.append({'species': name, 'reading': reading, 't_f_ESC_s': esc.t_f_s,
                         'delta_E_ESC_J': esc.delta_E_J, **esc.ablation.three_way(),
                         'delta_E_opt_J': optimum.delta_E_J,
                         'gap_J': gap, 'gap_pct': percent_of(optimum.delta_E_J, esc.delta_E_J),
                         'gap_constant_J': optimum.delta_E_J - esc.ablation.constant_J,
                         't_f_opt_s': s.t_f_s, 'solve_s': s.solve_s, 'status': s.status,
                         'success': s.success})
            progress(f'{name} [{reading}]: ESC {esc.delta_E_J:.4g} J in {esc.t_f_s:.4g} s, '
                     f'optimum {optimum.delta_E_J:.4g} J in {s.t_f_s:.4g} s (gap {gap:+.4g} J, '
                     f'{rows[-1]["gap_pct"]:+.3g}%), IPOPT {s.status}')
            solved()
    return rows


def three_way_lines(study: Fig2gStudy, gaps: Sequence[dict[str, Any]]) -> list[str]:
    """One line per ESC climb flown: the study's, then each species' of ``gaps`` (once, with
    each reading's optimum against constant C_L): ESC, dither alone and constant C_L gains."""
    c = study.config
    lines = [f'{c.species} phi {c.phi_deg:g} deg (t_f_max study): '
             f'{study.esc.ablation.line()}']
    for name in dict.fromkeys(row['species'] for row in gaps):
        mine = [row for row in gaps if row['species'] == name]
        first = mine[0]
        ablation = Ablation(esc_J=first['delta_E_ESC_J'], dither_J=first['delta_E_dither_J'],
                            constant_J=first['delta_E_constant_J'])
        optima = '; '.join(f'optimum [{row["reading"]}] {row["delta_E_opt_J"]:.1f} J, '
                           f'{row["gap_constant_J"]:+.1f} J over constant C_L' for row in mine)
        lines.append(f'{name} (t_f_max = t_f_ESC): {ablation.line()}; {optima}')
    return lines


markdown_table = tables.markdown_table
"""A Markdown table of ``rows``, floats to 4 significant figures (soaring_common.tables)."""


def write_table(rows: Sequence[dict[str, Any]], columns: Sequence[str], csv_path: Path,
                md_path: Path) -> None:
    """``rows`` as CSV (keys outside ``columns`` left out) and as a Markdown table (4
    significant figures)."""
    tables.write_csv_and_markdown(rows, columns, csv_path, md_path, extrasaction='ignore')


def _line(optimum: ClimbOptimum) -> str:
    s = optimum.solution
    verdict = s.status if s.success else f'FAILED ({s.status})'
    return (f'[{optimum.reading}] t_f_max {optimum.t_f_max_s:.4g} s: t_f {s.t_f_s:.4g} s, '
            f'delta_E {optimum.delta_E_J:.4g} J, C_L {optimum.CL.min():.3f} to '
            f'{optimum.CL.max():.3f}, n_max {optimum.n.max():.3g}, {s.solve_s:.2f} s, '
            f'IPOPT {verdict}')
