"""Robustness of the climb to one sensor fault: plan the runs (fault values x seeds), fly them
(in this process or through the ROS 2 graph), tabulate every run, summarise per fault value and
plot delta_E against the fault value.

Every run is judged three ways (``core.ablation``): beside its ESC gain, the same config (the
same fault, value and seed) flown with the dither alone (a1 = 0) and with constant C_L
(a1 = a2 = 0). Those two are always flown in this process by ``fly_climb``, also in a graph
study (the row's ``ablation_mode`` says so); the faults still act on what is measured, though
with constant C_L nothing measured is used, and with the dither alone J is not.
"""

from __future__ import annotations

import dataclasses
import math
from collections import Counter
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from soaring_common import tables
from soaring_common.contract import MEASUREMENT_TOPIC, STATE_TOPIC
from soaring_sim.core.ablation import THREE_WAY_COLUMNS, ablate_flown
from soaring_sim.core.config import ClimbConfig, validate
from soaring_sim.core.fly_many import fly_each
from soaring_sim.core.summary import climb_summary_of
from soaring_sim.graph.launcher import run_graph_and_read
from soaring_sim.vehicles import fly_climb
from wind_sensor.faults import FAULT_NAMES

FAULTS = FAULT_NAMES
J_UNITS = {'edot': 'm/s', 'wdot': 'm/s^2'}
RUN_COLUMNS = ('fault', 'value', 'seed', 'delta_E_J', 't_f_s', 'end_reason', 'n_max', 'CL_min',
               'CL_max', 'steps', 'dropped', 'mode', *THREE_WAY_COLUMNS, 'ablation_mode')
ABLATION_MODE = 'in-process'
"""How the dither-alone and constant-C_L climbs of every run are flown (``fly_climb``)."""
THREE_WAY_MEANS = {'delta_E_dither_J': 'delta_E_dither_mean_J',
                   'delta_E_constant_J': 'delta_E_constant_mean_J',
                   'feedback_share': 'feedback_share_mean',
                   'gain_over_constant_J': 'gain_over_constant_mean_J'}
"""Run column -> its per-value mean in the summary."""
SUMMARY_COLUMNS = ('value', 'runs', 'delta_E_mean_J', 'delta_E_std_J', 'delta_E_min_J',
                   'delta_E_max_J', *THREE_WAY_MEANS.values(), 't_f_mean_s', 'n_max',
                   'end_reasons')

MIN_SPAN_FRACTION = 0.1
"""The y axis of plot_robustness spans at least this fraction of the largest |delta_E| shown."""
MIN_SPAN_J = 1.0
"""... and at least this many joules."""

FaultValue = float | int


@dataclass(frozen=True, kw_only=True)
class Case:
    """One run of the study: the fault value, the seed and the full settings."""

    fault: str
    value: FaultValue
    seed: int
    config: ClimbConfig

    def label(self) -> str:
        """A name for the run's directory."""
        return f'{self.fault}-{self.value:g}-seed{self.seed}'


@dataclass(frozen=True, kw_only=True)
class Flight:
    """What a flyer returns: the state columns, the measured J and why the climb ended."""

    columns: dict[str, np.ndarray]
    J: np.ndarray
    end_reason: str


def finite_mean(values: Sequence[Any]) -> float:
    """The mean of the finite numbers among ``values`` (NaN when there are none)."""
    finite = [float(v) for v in values if isinstance(v, int | float) and math.isfinite(v)]
    return sum(finite) / len(finite) if finite else math.nan


def check_fault(fault: str) -> str:
    """``fault`` if it is one of FAULTS, else ValueError naming the choices."""
    if fault not in FAULTS:
        raise ValueError(f'unknown fault {fault!r} (choose {", ".join(FAULTS)})')
    return fault


def fault_values(fault: str, values: Sequence[float] = (),
                 span: tuple[float, float, int] | None = None) -> list[FaultValue]:
    """The sorted distinct values of ``values`` and of ``span`` = (min, max, count), evenly
    spaced; delay_steps values must be whole numbers (a span is rounded to whole steps)."""
    check_fault(fault)
    chosen = [float(v) for v in values]
    if span is not None:
        low, high, count = span
        if count < 1:
            raise ValueError(f'--range COUNT must be >= 1, got {count}')
        if not low <= high:
            raise ValueError(f'--range min ({low:g}) must not exceed max ({high:g})')
        grid = np.linspace(low, high, count)
        chosen += [float(v) for v in (np.round(grid) if fault == 'delay_steps' else grid)]
    if not chosen:
        raise ValueError('no fault values: give --values and/or --range')
    bad = [v for v in chosen if not math.isfinite(v)]
    if bad:
        raise ValueError(f'{fault} values must be finite, got {bad[0]!r}')
    if fault == 'delay_steps':
        if any(v != round(v) for v in chosen):
            raise ValueError(f'delay_steps values must be whole numbers, got '
                             f'{next(v for v in chosen if v != round(v))!r}')
        return sorted({int(v) for v in chosen})
    return sorted(set(chosen))


def plan(base: ClimbConfig, fault: str, values: Sequence[FaultValue],
         seeds: Sequence[int]) -> list[Case]:
    """Every (value, seed) pair, the rest as in ``base``; each config validated."""
    check_fault(fault)
    if not seeds:
        raise ValueError('no seeds given')
    if len(set(seeds)) != len(seeds):
        raise ValueError(f'seeds repeat: {list(seeds)}')
    cases = []
    for value in values:
        for seed in seeds:
            config = validate(dataclasses.replace(base, **{fault: value, 'seed': seed}))
            cases.append(Case(fault=fault, value=value, seed=seed, config=config))
    return cases


def fly_in_process(case: Case) -> Flight:
    """One run through the in-process loop."""
    trajectory = fly_climb(case.config)
    return Flight(columns=trajectory.columns(), J=trajectory.J,
                  end_reason=trajectory.end_reason)


def graph_flyer(out_dir: Path, timeout_s: float = 300.0) -> Callable[[Case], Flight]:
    """A flyer sending each run through the ROS 2 graph, one bag per run under ``out_dir``."""

    def fly(case: Case) -> Flight:
        run, record = run_graph_and_read(case.config, out_dir / case.label(), measurements=True,
                                         timeout_s=timeout_s, progress=False)
        return Flight(columns=record.streams[STATE_TOPIC].columns(),
                      J=record.streams[MEASUREMENT_TOPIC].position[:, 0],
                      end_reason=str(run.done.get('reason', 'unknown')))

    return fly


def run_row(case: Case, flight: Flight, mode: str) -> dict[str, Any]:
    """The CSV row of one run, with the same config flown in process with the dither alone and
    with constant C_L (THREE_WAY_COLUMNS; energy gains in J)."""
    summary = climb_summary_of(flight.columns)
    ablation = ablate_flown(case.config, summary['delta_E_J'],
                            fly=partial(fly_each, fly_climb=fly_climb))  # any vehicle
    return {'fault': case.fault, 'value': case.value, 'seed': case.seed,
            'delta_E_J': summary['delta_E_J'], 't_f_s': summary['t_f_s'],
            'end_reason': flight.end_reason, 'n_max': summary['n_max'],
            'CL_min': summary['CL_min'], 'CL_max': summary['CL_max'],
            'steps': summary['steps'], 'dropped': int(np.count_nonzero(np.isnan(flight.J))),
            'mode': mode, **ablation.three_way(), 'ablation_mode': ABLATION_MODE}


def fly_all(cases: Iterable[Case], fly: Callable[[Case], Flight], mode: str,
            progress: Callable[[Iterable[Case]], Iterable[Case]] = iter) -> list[dict[str, Any]]:
    """Fly every case in turn (``fly``), then its dither alone and constant C_L in process;
    one row each."""
    return [run_row(case, fly(case), mode) for case in progress(cases)]


def summarise(rows: Sequence[dict[str, Any]]) -> list[dict[str, Any]]:
    """Per fault value: run count, delta_E mean, std (ddof 1), min, max, the means of the
    dither-alone and constant-C_L gains (J), of the feedback share and of the gain over
    constant C_L (J), mean t_f, largest n and end reasons. Statistics are over the finite
    values only (a row without a three-way column counts as NaN there)."""
    table = []
    for value in sorted({row['value'] for row in rows}):
        mine = [row for row in rows if row['value'] == value]
        gains = np.array([row['delta_E_J'] for row in mine], dtype=float)
        gains = gains[np.isfinite(gains)]
        ends = Counter(row['end_reason'] for row in mine)
        table.append({
            'value': value, 'runs': len(mine),
            'delta_E_mean_J': float(np.mean(gains)) if gains.size else math.nan,
            'delta_E_std_J': float(np.std(gains, ddof=1)) if gains.size > 1 else 0.0,
            'delta_E_min_J': float(np.min(gains)) if gains.size else math.nan,
            'delta_E_max_J': float(np.max(gains)) if gains.size else math.nan,
            **{mean: finite_mean([row.get(name, math.nan) for row in mine])
               for name, mean in THREE_WAY_MEANS.items()},
            't_f_mean_s': float(np.mean([row['t_f_s'] for row in mine])),
            'n_max': float(np.max([row['n_max'] for row in mine])),
            'end_reasons': ' '.join(f'{name}:{count}' for name, count in sorted(ends.items())),
        })
    return table


write_csv = tables.write_csv
"""``rows`` as CSV with a header of ``columns`` (soaring_common.tables)."""


def format_table(table: Sequence[dict[str, Any]], fault: str) -> str:
    """The per-value summary as a Markdown table (floats to 4 significant figures)."""
    header = [fault if c == 'value' else c for c in SUMMARY_COLUMNS]
    return tables.markdown_table(table, SUMMARY_COLUMNS, header)


def fault_axis_label(fault: str, config: ClimbConfig) -> str:
    """The x-axis label of ``fault`` with its unit."""
    unit = J_UNITS.get(config.objective, 'units of J')
    return {
        'noise_sigma': f'noise_sigma ({unit})',
        'bias': f'bias ({unit})',
        'delay_steps': f'delay_steps (steps of {config.dt_s * 1e3:g} ms)',
        'dropout_prob': 'dropout_prob',
        'quant_step': f'quant_step ({unit})',
    }[fault]


def honest_ylim(values: Sequence[float], fraction: float = MIN_SPAN_FRACTION,
                least_J: float = MIN_SPAN_J) -> tuple[float, float] | None:
    """(low, high) of a delta_E axis that shows ``values`` (J): their range with 5% on each
    side, widened about its middle to at least ``fraction`` of the largest |value| and to at
    least ``least_J``, so that an effect small beside the gain looks small; None when no value
    is finite."""
    finite = np.asarray(values, dtype=float)
    finite = finite[np.isfinite(finite)]
    if not finite.size:
        return None
    pad = 0.05 * float(np.ptp(finite))
    low, high = float(np.min(finite)) - pad, float(np.max(finite)) + pad
    span = max(high - low, fraction * float(np.max(np.abs(finite))), least_J)
    middle = 0.5 * (low + high)
    return middle - 0.5 * span, middle + 0.5 * span


def plot_robustness(rows: Sequence[dict[str, Any]], path: Path, *, fault: str,
                    config: ClimbConfig, mode: str) -> Path:
    """delta_E against the fault value: each seed a dot, the mean a line with std error bars,
    the min-max spread a band; the means of the same runs with the dither alone and with
    constant C_L as two more lines. The y axis (``honest_ylim``) spans every value drawn and
    at least MIN_SPAN_FRACTION (10%) of the largest |delta_E| drawn, and at least MIN_SPAN_J,
    so that a fault that moves the gain by a fraction of a joule looks as small as it is."""
    table = summarise(rows)
    x = np.array([row['value'] for row in table], dtype=float)
    mean = np.array([row['delta_E_mean_J'] for row in table])
    std = np.array([row['delta_E_std_J'] for row in table])
    fig = Figure(figsize=(7.0, 4.5), constrained_layout=True)
    ax = fig.subplots()
    ax.fill_between(x, [row['delta_E_min_J'] for row in table],
                    [row['delta_E_max_J'] for row in table], color='tab:blue', alpha=0.18,
                    label='min-max over seeds')
    ax.errorbar(x, mean, yerr=std, color='tab:blue',
                marker='o', capsize=4, label='mean +- std')
    ax.scatter([row['value'] for row in rows], [row['delta_E_J'] for row in rows], s=14,
               color='black', alpha=0.6, zorder=3, label='one seed')
    shown = [*mean + std, *mean - std, *(row['delta_E_J'] for row in rows)]
    for key, color, marker, label in (
            ('delta_E_dither_mean_J', 'tab:orange', 's', 'dither alone ($a_1$ = 0), mean'),
            ('delta_E_constant_mean_J', 'tab:green', '^',
             'constant $C_L$ ($a_1 = a_2$ = 0), mean')):
        line = [row[key] for row in table]
        shown += line
        ax.plot(x, line, color=color, marker=marker, ls='--', lw=1.2,
                label=f'{label}, {ABLATION_MODE}')
    limits = honest_ylim(shown)
    if limits is not None:
        ax.set_ylim(*limits)
    seeds = len({row['seed'] for row in rows})
    ax.set_xlabel(fault_axis_label(fault, config))
    ax.set_ylabel(r'$\Delta E$ (J)')
    ax.set_title(f'{config.species}, J_{config.objective}, phi = {config.phi_deg:g} deg: '
                 f'energy gain against {fault} ({seeds} seed{"s" if seeds != 1 else ""}, '
                 f'{mode})\n'
                 f'(the y axis spans at least {MIN_SPAN_FRACTION:.0%} of the largest gain '
                 f'and {MIN_SPAN_J:g} J)', fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.savefig(path, dpi=120)
    return path
