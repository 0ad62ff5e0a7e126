"""The paper's Fig. 2 study: windward climbs of WAN, BBA and GHA at fixed roll angles, sensing
edot or Wdot, all with one ESC tuning, each species from its grid state
(soaring_sim.core.paper_reading).

This module plans the runs, flies them (in this process or through the ROS 2 graph), tabulates
them, checks them against the paper's published figures and runs the step-size study.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from itertools import pairwise
from pathlib import Path
from typing import Any

from soaring_common import tables
from soaring_common.contract import STATE_TOPIC
from soaring_sim.core.ablation import ABLATION_COLUMNS
from soaring_sim.core.config import ClimbConfig, validate
from soaring_sim.core.model import FloatArray
from soaring_sim.core.paper_reading import FIG2_PHI_DEG
from soaring_sim.core.seeking_criteria import DEFAULT_FLOORS, Floors
from soaring_sim.core.summary import climb_summary_of
from soaring_sim.graph.launcher import run_graph_and_read
from soaring_sim.vehicles import fly_climb

SPECIES = ('WAN', 'BBA', 'GHA')
OBJECTIVES = ('edot', 'wdot')
PHI_DEG = FIG2_PHI_DEG
"""Roll angles flown (soaring_sim.core.paper_reading: the paper does not list those of Fig. 2)."""

PAPER_DELTA_E_J = {'WAN': (58.0, 107.0), 'BBA': (34.0, 50.0), 'GHA': (35.0, 51.0)}
"""Fig. 2 caption: range of energy gain over the roll angles shown, per species."""
PAPER_WAN_TF_S = 3.26
"""Fig. 2 caption: t_f of the WAN climb at phi = 10 deg with J_edot."""
RANGE_TOLERANCE = 0.15
OBJECTIVE_TOLERANCE = 0.10
TF_TOLERANCE = 0.10
CL_RANGE = (0.0, 1.5)
N_LIMIT = 3.0

TABLE_COLUMNS = ('species', 'objective', 'phi_deg', 't_f_s', 'delta_E_J', 'CL_min', 'CL_max',
                 'n_max', 'across_wind_m', 'upwind_m', 'end_reason')
ABLATED_COLUMNS = (*TABLE_COLUMNS[:5], *ABLATION_COLUMNS, *TABLE_COLUMNS[5:])
"""The table with each climb also flown with its dither alone and with constant C_L."""

Columns = dict[str, FloatArray]

ROUND_OFF_M = 1e-9
"""A distance smaller than this (m) is round-off and goes into the table as 0."""


def distance_m(value: float) -> float:
    """``value`` (m), or 0.0 when it is round-off (``abs(value) < ROUND_OFF_M``)."""
    return 0.0 if abs(value) < ROUND_OFF_M else float(value)


@dataclass(frozen=True, kw_only=True)
class Fig2Run:
    """One flown climb of the study: its settings, named state columns and table row."""

    config: ClimbConfig
    columns: Columns
    end_reason: str

    def row(self) -> dict[str, Any]:
        """The table row: settings that vary, then the climb summary. ``across_wind_m`` and
        ``upwind_m`` are signed, as in summary.json and the bags (x and y of the last state
        less the first; a bank to positive phi drifts to negative x), round-off as 0."""
        summary = climb_summary_of(self.columns)
        return {
            'species': self.config.species, 'objective': self.config.objective,
            'phi_deg': self.config.phi_deg, 't_f_s': summary['t_f_s'],
            'delta_E_J': summary['delta_E_J'], 'CL_min': summary['CL_min'],
            'CL_max': summary['CL_max'], 'n_max': summary['n_max'],
            'across_wind_m': distance_m(summary['across_wind_m']),
            'upwind_m': distance_m(summary['upwind_m']),
            'end_reason': self.end_reason,
        }


def plan(base: ClimbConfig, *, species: Sequence[str] = SPECIES,
         objectives: Sequence[str] = OBJECTIVES, phi_deg: Sequence[float] = PHI_DEG,
         states: Mapping[str, Mapping[str, float]] | None = None) -> list[ClimbConfig]:
    """Every (species, objective, roll angle) of the study, the rest as in ``base``; a species
    named in ``states`` starts from those settings (initial state and wind)."""
    states = states or {}
    configs = [dataclasses.replace(base, species=s, objective=o, phi_deg=float(p),
                                   **states.get(s, {}))
               for s in species for o in objectives for p in phi_deg]
    for config in configs:
        validate(config)
    return configs


def fly_in_process(config: ClimbConfig) -> Fig2Run:
    """One climb through the in-process loop."""
    trajectory = fly_climb(config)
    return Fig2Run(config=config, columns=trajectory.columns(), end_reason=trajectory.end_reason)


def graph_flyer(out_dir: Path, timeout_s: float = 300.0) -> Callable[[ClimbConfig], Fig2Run]:
    """A flyer that sends each climb through the ROS 2 graph, one bag per run in ``out_dir``."""

    def fly(config: ClimbConfig) -> Fig2Run:
        run_dir = out_dir / f'{config.species}-{config.objective}-phi{config.phi_deg:g}'
        run, record = run_graph_and_read(config, run_dir, timeout_s=timeout_s, progress=False)
        return Fig2Run(config=config, columns=record.streams[STATE_TOPIC].columns(),
                       end_reason=str(run.done.get('reason', 'unknown')))

    return fly


def fly_all(configs: Iterable[ClimbConfig], fly: Callable[[ClimbConfig], Fig2Run],
            progress: Callable[[Iterable[ClimbConfig]], Iterable[ClimbConfig]] = iter,
            ) -> list[Fig2Run]:
    """Fly each configuration in turn with ``fly``."""
    return [fly(config) for config in progress(configs)]


def write_table(rows: Sequence[dict[str, Any]], csv_path: Path, md_path: Path,
                columns: Sequence[str] = TABLE_COLUMNS) -> None:
    """The study's table as CSV and as a Markdown table (4 significant figures)."""
    tables.write_csv_and_markdown(rows, columns, csv_path, md_path)


def markdown_table(rows: Sequence[dict[str, Any]], columns: Sequence[str] = TABLE_COLUMNS) -> str:
    """A Markdown table of ``rows``; floats to 4 significant figures."""
    return tables.markdown_table(rows, columns)


@dataclass(frozen=True, kw_only=True)
class TargetCheck:
    """One published figure against what the study measured; ``by`` says, for a met target
    whose rows carry the feedback share, whether the ESC ('ESC': every row's share at the
    floor) or the dither ('dither') met it."""

    target: str
    measured: str
    met: bool
    by: str | None = None

    def line(self) -> str:
        if not self.met:
            return f'[MISSED] {self.target}: {self.measured}'
        who = {None: '', 'ESC': ' by the ESC', 'dither': ' by the dither'}[self.by]
        return f'[met{who}] {self.target}: {self.measured}'


def met_by(rows: Sequence[dict[str, Any]], floors: Floors = DEFAULT_FLOORS) -> str | None:
    """'ESC' when every row's feedback share reaches the floor, 'dither' when one does not,
    None when the rows carry no share (ablation columns)."""
    if not rows or any('feedback_share' not in r for r in rows):
        return None
    shares = [r['feedback_share'] for r in rows]
    return 'ESC' if all(math.isfinite(s) and s >= floors.share_floor for s in shares) \
        else 'dither'


def check_targets(rows: Sequence[dict[str, Any]], floors: Floors = DEFAULT_FLOORS
                  ) -> list[TargetCheck]:
    """The targets of the paper's Fig. 2 that the table can be held to (each met one said to
    be met by the ESC or by the dither when the rows carry the ablation columns)."""
    checks: list[TargetCheck] = []
    by_species: dict[str, list[dict[str, Any]]] = {}
    for row in rows:
        by_species.setdefault(row['species'], []).append(row)
    for species, species_rows in by_species.items():
        checks += _species_checks(species, species_rows, floors)
    wan = featured_wan_row(rows)
    if wan is not None:
        t_f = wan['t_f_s']
        off = t_f / PAPER_WAN_TF_S - 1.0
        checks.append(TargetCheck(
            target=f'WAN J_edot phi=10 deg t_f within {TF_TOLERANCE:.0%} of {PAPER_WAN_TF_S} s',
            measured=f'{t_f:.3f} s ({off:+.1%})', met=abs(off) <= TF_TOLERANCE,
            by=met_by([wan], floors)))
    everyone = met_by(rows, floors)
    cl_lo = min(r['CL_min'] for r in rows)
    cl_hi = max(r['CL_max'] for r in rows)
    checks.append(TargetCheck(
        target=f'{CL_RANGE[0]:g} <= C_L <= {CL_RANGE[1]:g} in every climb',
        measured=f'C_L {cl_lo:.3f}-{cl_hi:.3f}',
        met=cl_lo >= CL_RANGE[0] - 1e-12 and cl_hi <= CL_RANGE[1] + 1e-12, by=everyone))
    n_max = max(r['n_max'] for r in rows)
    checks.append(TargetCheck(target=f'load factor below {N_LIMIT:g}',
                              measured=f'n_max {n_max:.2f}', met=n_max < N_LIMIT, by=everyone))
    ends = sorted({r['end_reason'] for r in rows})
    checks.append(TargetCheck(target='every climb ends at the top of the climb (gamma = 0)',
                              measured=', '.join(ends), met=ends == ['climb_end'], by=everyone))
    return checks


def _species_checks(species: str, rows: list[dict[str, Any]],
                    floors: Floors) -> list[TargetCheck]:
    checks = []
    if species in PAPER_DELTA_E_J:
        p_lo, p_hi = PAPER_DELTA_E_J[species]
        lo, hi, off_lo, off_hi = range_offsets(species, rows)
        ends = [r for r in rows if r['delta_E_J'] in (lo, hi)]
        checks.append(TargetCheck(
            target=f'{species} delta_E range within {RANGE_TOLERANCE:.0%} of {p_lo:g}-{p_hi:g} J',
            measured=f'{lo:.1f}-{hi:.1f} J (ends {off_lo:+.1%}, {off_hi:+.1%})',
            met=abs(off_lo) <= RANGE_TOLERANCE and abs(off_hi) <= RANGE_TOLERANCE,
            by=met_by(ends, floors)))
    pairs = objective_pairs(rows)
    if pairs:
        worst = max(abs(w / e - 1.0) for e, w in pairs.values())
        checks.append(TargetCheck(
            target=f'{species} J_edot and J_Wdot gains within {OBJECTIVE_TOLERANCE:.0%} '
                   'at each roll angle',
            measured=f'largest difference {worst:.1%}', met=worst <= OBJECTIVE_TOLERANCE,
            by=met_by(rows, floors)))
    for objective in sorted({r['objective'] for r in rows}):
        ordered = by_bank(rows, objective)
        if len(ordered) < 2:
            continue
        gain = [r['delta_E_J'] for r in ordered]
        across = [abs(r['across_wind_m']) for r in ordered]  # the row's value is signed
        falls = all(b < a for a, b in pairwise(gain))
        grows = all(b > a for a, b in pairwise(across))
        checks.append(TargetCheck(
            target=f'{species} J_{objective}: delta_E falls and across-wind distance grows '
                   'with |phi|',
            measured=('delta_E ' + ' > '.join(f'{g:.1f}' for g in gain) + ' J; |across| '
                      + ' < '.join(f'{a:.1f}' for a in across) + ' m'),
            met=falls and grows, by=met_by(ordered, floors)))
    return checks


def species_errors(species: str, rows: Sequence[dict[str, Any]]) -> list[float]:
    """Each gain target of one species' rows divided by its tolerance (<= 1 means met): the
    range's two ends, J_edot against J_Wdot at each roll angle, and a penalty for any gain that
    rises with the bank."""
    errors: list[float] = []
    if species in PAPER_DELTA_E_J:
        _, _, off_lo, off_hi = range_offsets(species, rows)
        errors += [abs(off_lo) / RANGE_TOLERANCE, abs(off_hi) / RANGE_TOLERANCE]
    for edot_gain, wdot_gain in objective_pairs(rows).values():
        errors.append(abs(wdot_gain / edot_gain - 1) / OBJECTIVE_TOLERANCE
                      if edot_gain > 0 else 10.0)
    for objective in ('edot', 'wdot'):
        ordered = [r['delta_E_J'] for r in by_bank(rows, objective)]
        rises = sum(max(0.0, b - a) for a, b in pairwise(ordered))
        errors.append(rises / max(1.0, abs(ordered[0])) * 10.0 if ordered else 0.0)
    return errors


def featured_errors(rows: Sequence[dict[str, Any]]) -> list[float]:
    """The featured climb's t_f error divided by its tolerance, if that climb was flown."""
    wan = featured_wan_row(rows)
    return [] if wan is None else [abs(wan['t_f_s'] / PAPER_WAN_TF_S - 1) / TF_TOLERANCE]


def fig2_errors(rows: Sequence[dict[str, Any]]) -> list[float]:
    """Each Fig. 2 target's error divided by its tolerance (<= 1 means met)."""
    errors: list[float] = []
    for species in PAPER_DELTA_E_J:
        mine = [r for r in rows if r['species'] == species]
        if mine:
            errors += species_errors(species, mine)
    errors += featured_errors(rows)
    errors.append(max(r['n_max'] for r in rows) / N_LIMIT)
    if any(r['end_reason'] != 'climb_end' for r in rows):
        errors.append(5.0)
    return errors


def fig2_misfit(rows: Sequence[dict[str, Any]]) -> float:
    """max(errors) + mean(errors)/10: below 1.1 only when every target is met."""
    errors = fig2_errors(rows)
    return max(errors) + 0.1 * sum(errors) / len(errors)


def featured_wan_row(rows: Sequence[dict[str, Any]]) -> dict[str, Any] | None:
    """The row of the paper's featured climb (WAN, J_edot, phi = 10 deg), if flown."""
    wan = [r for r in rows if r['species'] == 'WAN' and r['objective'] == 'edot'
           and math.isclose(r['phi_deg'], 10.0)]
    return wan[0] if wan else None


def range_offsets(species: str, rows: Sequence[dict[str, Any]]
                  ) -> tuple[float, float, float, float]:
    """(lowest gain, highest gain, their relative offsets from the paper's range) of the rows
    of ``species`` (J)."""
    gains = [r['delta_E_J'] for r in rows if r['species'] == species]
    p_lo, p_hi = PAPER_DELTA_E_J[species]
    lo, hi = min(gains), max(gains)
    return lo, hi, lo / p_lo - 1.0, hi / p_hi - 1.0


def by_bank(rows: Sequence[dict[str, Any]], objective: str) -> list[dict[str, Any]]:
    """The rows of ``objective`` in order of growing |phi|."""
    return sorted((r for r in rows if r['objective'] == objective),
                  key=lambda r: abs(r['phi_deg']))


def objective_pairs(rows: Sequence[dict[str, Any]]) -> dict[float, tuple[float, float]]:
    """phi -> (delta_E with J_edot, delta_E with J_Wdot), where both were flown."""
    gains = {(r['objective'], r['phi_deg']): r['delta_E_J'] for r in rows}
    return {phi: (gains[('edot', phi)], gains[('wdot', phi)])
            for (objective, phi) in gains if objective == 'edot' and ('wdot', phi) in gains}


def step_study(configs: Sequence[ClimbConfig], *, factor: int = 10,
               progress: Callable[[Iterable[ClimbConfig]], Iterable[ClimbConfig]] = iter,
               ) -> list[dict[str, Any]]:
    """delta_E at each run's step and at a step ``factor`` times smaller (in-process)."""
    rows = []
    for config in progress(configs):
        coarse = fly_in_process(config).row()['delta_E_J']
        fine_config = dataclasses.replace(config, dt_s=config.dt_s / factor)
        fine = fly_in_process(fine_config).row()['delta_E_J']
        rows.append({'species': config.species, 'objective': config.objective,
                     'phi_deg': config.phi_deg, 'dt_s': config.dt_s,
                     'delta_E_J': coarse, 'delta_E_fine_J': fine,
                     'relative_difference': abs(coarse - fine) / abs(fine)})
    return rows
