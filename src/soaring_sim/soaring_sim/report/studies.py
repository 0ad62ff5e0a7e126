"""The studies the report reads: each a ``soaring`` verb with its full and quick arguments,
and how its output folder becomes the data the claims read (soaring_sim.report.claims)."""

from __future__ import annotations

import json
import re
import statistics
from pathlib import Path
from typing import Any

from soaring_sim.report.runs import Study


def _json(name: str):
    def load(folder: Path) -> Any:
        return json.loads((folder / name).read_text())
    return load


def bench_sweep_data(folder: Path) -> dict[str, Any]:
    """What ``bench_sweep --keep`` printed and kept: the per-climb time of both full sweeps
    and what they would take for the paper's dataset (parsed from its lines), and each
    sweep's summary.json."""
    text = (folder / 'stdout.txt').read_text()
    both = re.search(r'both sweeps: ([\d,]+) climbs in ([\d.]+) s \(([\d.e+-]+) s per climb\)',
                     text)
    faster = re.search(r'here ([\d,]+) times faster per climb', text)
    dataset = re.search(r'684,288 climbs at this rate: about ([\d,.]+) s', text)
    if not (both and faster and dataset):
        raise ValueError(f'{folder}/stdout.txt does not hold the full sweeps\' lines')
    return {'stdout': {'climbs': int(both[1].replace(',', '')), 'wall_s': float(both[2]),
                       's_per_climb': float(both[3]),
                       'times_faster': int(faster[1].replace(',', '')),
                       'paper_dataset_s': float(dataset[1].replace(',', ''))},
            **{config: json.loads((folder / config / 'summary.json').read_text())
               for config in ('pennycuick', 'richardson')}}


def bench_optimal_data(folder: Path) -> dict[str, Any]:
    """What ``bench_optimal`` printed: every solve's wall time, their median, and one ESC
    climb's in process."""
    text = (folder / 'stdout.txt').read_text()
    solves = [float(m[1]) for m in re.finditer(
        r'^\S+(?: \(ESC\))?\s+([\d.]+)\s+[\d.]+\s+\d+\s+-?[\d.]+\s+\S+$', text, re.M)]
    esc = re.search(r'^ESC fly_climb\s+([\d.]+)', text, re.M)
    if not solves or esc is None:
        raise ValueError(f'{folder}/stdout.txt does not hold bench_optimal\'s table')
    return {'solve_s': solves, 'median_solve_s': statistics.median(solves),
            'esc_fly_climb_s': float(esc[1])}


STUDIES: tuple[Study, ...] = (
    Study(name='fig2', verb='fig2', full=(), quick=('--no-step-study', '--no-adaptation'),
          reduced='no step study, no adaptation test', reads='fig2_report.json',
          load=_json('fig2_report.json')),
    Study(name='fig2g', verb='fig2g', full=(), quick=('--no-species',),
          reduced='the featured climb only (no per-species gaps)', reads='fig2g_report.json',
          load=_json('fig2g_report.json')),
    Study(name='seeking', verb='seeking', full=(), quick=('--quick',),
          reduced='a coarse grid of 240 tunings', reads='seeking.json',
          load=_json('seeking.json')),
    Study(name='bench_sweep', verb='bench_sweep', full=('--no-cold-compile',),
          quick=('--no-cold-compile', '--climbs', '1000'),
          reduced='the engine comparison on 1,000 climbs (the full sweeps are whole)',
          reads='stdout.txt', load=bench_sweep_data, out_flag='--keep'),
    Study(name='bench_optimal', verb='bench_optimal', full=(), quick=('--repeats', '1'),
          reduced='one solve per t_f bound', reads='stdout.txt', load=bench_optimal_data,
          out_flag=None),
    Study(name='least_wind', verb='least_wind',
          full=('--controllers', 'constant', 'esc', 'dither', 'roll-esc'),
          quick=('--quick', '--controllers', 'constant', 'esc', 'dither', 'roll-esc'),
          reduced='winds 10-22 by 2, 300 s flights at dt 10 ms, bisection to 0.25 m/s',
          reads='least_wind.json', load=_json('least_wind.json')),
    Study(name='cycle_esc', verb='cycle_esc', full=(), quick=('--quick',),
          reduced='WAN only, four phases, a coarser grid, no wind change',
          reads='cycle_esc.json', load=_json('cycle_esc.json')),
)
