"""``soaring cycle_esc``: does an ESC seek in dynamic soaring on the cycle's time scale?

The cycle ESC (soaring_guidance.cycle_esc) seeks the held C_L and the upper turn's top bank
once per cycle, from poor starts and at every perturbation phase, against the parameters held
(a grid); then a change of the wind, and the averaging check (studies.cycle_esc.study).

Writes into --out: cycle_esc.json (the plan, the maps and every row), adaptation.csv,
cycle_esc_learning.png (energy and parameters per cycle against the grid's best),
cycle_esc_map.png (the maps with the ESC's paths) and cycle_esc_wind.png.
"""

from __future__ import annotations

import argparse
import csv
import dataclasses
import json
import sys
import time
from collections.abc import Sequence
from contextlib import ExitStack
from datetime import datetime
from pathlib import Path
from typing import Any

import numpy as np

from soaring_common.cli import OneLineParser, parse_assignments
from soaring_common.command_errors import refusing, run_command
from soaring_common.outputs import output_dir
from soaring_common.signals import interrupt_on_signals
from soaring_sim.studies.cycle_esc.study import (
    CLOSURE_TARGET,
    FEEDBACK_SHARE_FLOOR,
    TARGET_CYCLES,
    Plan,
)

QUICK = {'species': ('WAN',), 'phases_deg': (0.0, 90.0, 180.0, 270.0),
         'CL_axis': tuple(float(v) for v in np.round(np.arange(0.9, 1.501, 0.1), 3)),
         'bank_axis_deg': (45.0, 55.0, 65.0, 75.0)}
"""--quick: WAN only, four phases, a coarser grid, no wind change (about two minutes)."""


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(
        prog='soaring cycle_esc',
        description='The cycle-scale ESC: the held C_L and the upper turn\'s top bank seeked '
                    'once per cycle (perturbed, the energy each cycle gains high-passed, '
                    'demodulated and integrated), from poor starts at every perturbation phase, '
                    'against the same parameters held fixed on a grid; a step and a ramp of the '
                    'wind; the averaging check. Prints the tables, draws the figures.',
        epilog='Examples: soaring cycle_esc; soaring cycle_esc --quick --out runs/cesc-q; '
               'soaring cycle_esc --species WAN. docs/cycle-esc.md.')
    parser.add_argument('--out', type=Path, default=None,
                        help='output directory (default: runs/cycle-esc-<time>)')
    parser.add_argument('--species', nargs='+', default=None,
                        help='species (default WAN BBA GHA; the wind change is flown for the '
                             'first)')
    parser.add_argument('--set', dest='settings', action='append', default=[], metavar='KEY=VALUE',
                        help='any other setting of every flight (the cycle ESC\'s too); '
                             'repeatable')
    parser.add_argument('--quick', action='store_true',
                        help='WAN only, phases 0/90/180/270, a coarser grid, no wind change')
    parser.add_argument('--no-wind', action='store_true', help='leave out the wind change')
    where = parser.add_mutually_exclusive_group()
    where.add_argument('--no-dask', action='store_true', help='fly every batch in this process')
    where.add_argument('--scheduler', help='address of a running Dask scheduler')
    parser.add_argument('--workers', type=int, default=None,
                        help='Dask workers of the local cluster (default: one per core)')
    return parser


def plan_of(args: argparse.Namespace) -> Plan:
    """The study's Plan from the command line (ValueError, one line, on a bad one)."""
    from soaring_sim.core.species import species_name

    settings = parse_assignments(args.settings)
    for name in ('species', 'CL0', 'top_bank_deg', 'cycle_esc_phase_deg', 'flight', 't_max_s'):
        if name in settings:
            raise ValueError(f'{name} is the study\'s own; not with --set {name}=...')
    plan = Plan(settings=tuple(settings.items()))
    if args.quick:
        plan = dataclasses.replace(plan, **QUICK)
    if args.species:
        plan = dataclasses.replace(plan, species=tuple(species_name(s) for s in args.species))
    for s in plan.species:
        plan.seeking(s, plan.CL_axis[-1], plan.bank_axis_deg[-1], 0.0)  # checked before flying
    return plan


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    interrupt_on_signals()
    return run_command('soaring cycle_esc', lambda: _cycle_esc(args))


def _cycle_esc(args: argparse.Namespace) -> int:
    from soaring_sim.studies.cycle_esc.study import (
        adaptation,
        averaging_check,
        fly_grid,
        hold_ablation,
        wind_change,
    )

    with refusing(ValueError):
        plan = plan_of(args)
    out = output_dir(args.out or Path('runs') / f'cycle-esc-{datetime.now():%Y%m%d-%H%M%S}')
    started = time.perf_counter()

    def say(text: str) -> None:
        print(f'cycle_esc: {text} ({time.perf_counter() - started:.0f} s so far) ...',
              file=sys.stderr, flush=True)

    grid_count = len(plan.CL_axis) * len(plan.bank_axis_deg)
    report: dict[str, Any] = {'plan': _plan_row(plan), 'species': {}}
    with ExitStack() as stack:
        client = None
        if not args.no_dask:
            from soaring_sim.sweep.run import dask_client

            client = stack.enter_context(dask_client(scheduler=args.scheduler,
                                                     workers=args.workers))
        fly = split_flyer(client)
        for n, species in enumerate(plan.species):
            say(f'{species}: the grid, {grid_count} flights held')
            grid = fly_grid(plan, species, fly)
            say(f'{species}: adaptation from the poor starts at {len(plan.phases_deg)} phases')
            rows = adaptation(plan, species, grid, fly)
            entry = {'grid': {'CL_axis': grid.CL_axis, 'bank_axis_deg': grid.bank_axis_deg,
                              'energy_J': grid.energy_J.tolist(), 'best': grid.best},
                     'adaptation': rows}
            if n == 0:
                say(f'{species}: the hold taken away, and the averaging check')
                entry['hold_ablation'] = hold_ablation(plan, species, grid, fly)
                entry['averaging'] = averaging_check(plan, species, grid, fly)
                if not (args.quick or args.no_wind):
                    say(f'{species}: a step and a ramp of the wind')
                    entry['wind'] = wind_change(plan, species, grid, fly)
            report['species'][species] = entry
    report['summary'] = {s: summarise(e['adaptation']) for s, e in report['species'].items()}
    _write(out, report)
    say(f'done -> {out}')
    for line in report_lines(report):
        print(line)
    return 0


def split_flyer(client: Any = None) -> Any:
    """A study's Fly on the numpy flight engine (the one that flies the cycle ESC): here, or
    split into one batch per Dask worker (worker processes: numpy holds the GIL, and a
    numpy batch's cost is mostly per step, so few large batches fly fastest)."""
    from soaring_sim.core.flights import concat_results, fly_flights, take_flights

    def fly(configs: Sequence[Any]) -> Any:
        workers = len(client.scheduler_info()['workers']) if client is not None else 1
        if workers <= 1 or len(configs) < 2 * workers:
            return fly_flights(configs)
        # interleaved, so each batch holds flights of every kind (their lengths differ)
        chunks = [list(configs[i::workers]) for i in range(workers)]
        futures = [client.submit(fly_flights, chunk, pure=False) for chunk in chunks]
        try:
            parts = client.gather(futures)
        finally:
            client.cancel(futures, force=True)
        order = np.argsort(np.concatenate([np.arange(i, len(configs), workers)
                                           for i in range(workers)]), kind='stable')
        return take_flights(concat_results(parts), order)
    return fly


def summarise(rows: Sequence[dict[str, Any]]) -> list[dict[str, Any]]:
    """Per poor start, over its phases: the phases that sustain and meet the targets, the worst
    closure at TARGET_CYCLES and feedback share, the slowest cycles to the target, the final
    parameters' range, the energy lost while learning and the sign checks."""
    out = []
    for start in dict.fromkeys((r['start_CL'], r['start_bank_deg']) for r in rows):
        mine = [r for r in rows if (r['start_CL'], r['start_bank_deg']) == start]
        met = [r for r in mine if r['sustains'] and r['cycles_to_target'] is not None
               and r['cycles_to_target'] <= TARGET_CYCLES
               and r['feedback_share'] >= FEEDBACK_SHARE_FLOOR]
        to = [r['cycles_to_target'] for r in mine if r['cycles_to_target'] is not None]
        signs = [r[k] for r in mine for k in ('sign_CL_ok', 'sign_bank_ok') if r[k] is not None]
        out.append({
            'start_CL': start[0], 'start_bank_deg': start[1], 'phases': len(mine),
            'sustain': sum(r['sustains'] for r in mine), 'meet': len(met),
            'closure_at_target_min': min(r['closure_at_target'] for r in mine),
            'feedback_share_min': min(r['feedback_share'] for r in mine),
            'cycles_to_target_max': max(to) if len(to) == len(mine) else None,
            'final_CL': (min(r['final_CL'] for r in mine), max(r['final_CL'] for r in mine)),
            'final_bank_deg': (min(r['final_bank_deg'] for r in mine),
                               max(r['final_bank_deg'] for r in mine)),
            'energy_lost_learning_J_median': float(np.median(
                [r['energy_lost_learning_J'] for r in mine])),
            'limit_share_max': max(r['limit_share'] for r in mine),
            'signs_right': f'{sum(signs)}/{len(signs)}',
            'offset_max_dE_J': max(r['offset_max_dE_J'] for r in mine)})
    return out


def report_lines(report: dict[str, Any]) -> list[str]:
    """The tables as text."""
    lines = []
    for species, entry in report['species'].items():
        CL, bank, E = entry['grid']['best']
        lines.append(f'{species}: the grid\'s best held: C_L {CL:g}, top bank {bank:g} deg, '
                     f'settles at {E:.0f} J')
        lines.append(f'  {"start C_L/bank":>15} {"sustain":>7} {"meet":>5} {"closure@30":>10} '
                     f'{"feedback":>8} {"cycles to 0.9":>13} {"final C_L":>11} '
                     f'{"final bank":>11} {"lost J":>7} {"on limit":>8} {"signs":>6}')
        for r in report['summary'][species]:
            n = r['phases']
            to = r['cycles_to_target_max']
            to_text = f'<= {to}' if to is not None else 'never'
            lines.append(
                f'  {r["start_CL"]:>8g}/{r["start_bank_deg"]:<6g} {r["sustain"]:>4}/{n:<2} '
                f'{r["meet"]:>3}/{n:<1} {r["closure_at_target_min"]:>10.2f} '
                f'{r["feedback_share_min"]:>8.2f} {to_text:>13} '
                f'{r["final_CL"][0]:>5.3f}-{r["final_CL"][1]:<5.3f} '
                f'{r["final_bank_deg"][0]:>5.1f}-{r["final_bank_deg"][1]:<5.1f} '
                f'{r["energy_lost_learning_J_median"]:>7.0f} {r["limit_share_max"]:>8.3f} '
                f'{r["signs_right"]:>6}')
        if 'hold_ablation' in entry:
            h = entry['hold_ablation']
            lines.append(f'  the hold taken away (cycle_esc_hold_cycles 0): {h["sustain"]}/'
                         f'{h["flights"]} sustain, {h["meet"]}/{h["flights"]} meet the targets '
                         f'(with it: {sum(r["meet"] for r in report["summary"][species])}/'
                         f'{sum(r["phases"] for r in report["summary"][species])})')
        for r in entry.get('averaging', []):
            if r['flown']:
                lines.append(f'  averaging from {r["start_CL"]:g}/{r["start_bank_deg"]:g}, '
                             f'{r["cycles"]} cycles: C_L drift {r["CL_drift"]:+.3f} against '
                             f'{r["CL_predicted"]:+.3f} predicted, bank '
                             f'{r["bank_drift_deg"]:+.1f} against {r["bank_predicted_deg"]:+.1f} '
                             f'deg')
        if 'wind' in entry:
            w = entry['wind']
            lines.append(f'  wind {w["VW_before_mps"]:g} -> {w["VW_after_mps"]:g} m/s at '
                         f'{w["change_s"]:.0f} s; the new wind\'s best held: C_L '
                         f'{w["best_after"][0]:g}, bank {w["best_after"][1]:g} deg, '
                         f'{w["best_after"][2]:.0f} J')
            for kind, v in w['kinds'].items():
                rows = v['rows']
                ends = ', '.join(f'{r["phase_deg"]:g} deg: {r["end_reason"]} after '
                                 f'{r["cycles_after_change"]} cycles, to 0.9 '
                                 f'{r["cycles_to_target"]}' for r in rows)
                lines.append(f'    {kind}: the old best held {v["held_end_reason"]}, settles '
                             f'at {v["E_held_after_J"]:.0f} J; the ESC: {ends}')
    lines.append(f'targets: closure >= {CLOSURE_TARGET} within {TARGET_CYCLES} cycles and a '
                 f'feedback share >= {FEEDBACK_SHARE_FLOOR}, from every start at every phase')
    return lines


def _plan_row(plan: Plan) -> dict[str, Any]:
    from soaring_sim.soar.defaults import SOAR_DEFAULTS

    return {k: v for k, v in vars(plan).items() if k not in ('settings', 'tuning')} | {
        'settings': dict(plan.settings), 'tuning': dict(plan.tuning),
        'soar_defaults': SOAR_DEFAULTS}


def _write(out: Path, report: dict[str, Any]) -> None:
    from soaring_sim.soar.outputs import json_safe
    from soaring_sim.studies.cycle_esc.plot import plot_learning, plot_maps, plot_wind

    (out / 'cycle_esc.json').write_text(json.dumps(json_safe(report), indent=1) + '\n')
    flat = [{k: v for k, v in r.items() if not isinstance(v, list)}
            for e in report['species'].values() for r in e['adaptation']]
    with (out / 'adaptation.csv').open('w', newline='') as stream:
        writer = csv.DictWriter(stream, fieldnames=list(flat[0]))
        writer.writeheader()
        writer.writerows(flat)
    plot_learning(out / 'cycle_esc_learning.png', report)
    plot_maps(out / 'cycle_esc_map.png', report)
    first = next(iter(report['species'].values()))
    if 'wind' in first:
        plot_wind(out / 'cycle_esc_wind.png', first['wind'])


if __name__ == '__main__':
    sys.exit(main())
