"""``soaring soar``: dynamic soaring, cycle after cycle, through the ROS 2 graph.

The five processes (dynamics, sensor, ESC, guidance, recorder) fly until ground strike, stall
or the horizon (600 s of flight by default). Writes into --out: bag/ (rosbag2, MCAP: every step
on every loop topic), cycles.csv (a row per cycle), summary.json, soar.png, params.yaml and
logs/. ``--in-process`` flies the same flight without DDS (no bag).
"""

from __future__ import annotations

import argparse
import sys
import time
from datetime import datetime
from pathlib import Path
from typing import Any

from soaring_common.cli import (
    OneLineParser,
    parse_assignments,
    positive_float,
    refuse_set_of_options,
)
from soaring_common.command_errors import CommandEnd, failing, refusing, run_command
from soaring_common.outputs import output_dir
from soaring_common.params import EXIT_BAD_INPUT, EXIT_INTERRUPTED
from soaring_common.signals import interrupt_on_signals
from soaring_guidance.law import SHAPES
from soaring_sim.core.config import ClimbConfig, config_from_mapping
from soaring_sim.core.cycles import flight_summary
from soaring_sim.core.paper_reading import DEFAULT_REGIME, REGIME_NAMES
from soaring_sim.core.version import code_version
from soaring_sim.graph.command import _read_settings_file, lost_messages
from soaring_sim.soar.controllers import CONTROLLERS
from soaring_sim.soar.defaults import SOAR_DEFAULTS
from soaring_sim.vehicles import VEHICLES, check_vehicle

EXIT_GRAPH_FAILED = 3
DEFAULT_TIMEOUT_S = 7200.0


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(
        prog='soaring soar',
        description='Fly dynamic soaring, cycle after cycle (windward climb, upper turn, '
                    'leeward descent, lower turn), through the ROS 2 graph: dynamics, sensor, '
                    'ESC, guidance and recorder as separate processes, until ground strike, '
                    'stall or the horizon; record it to one MCAP bag, a row per cycle to '
                    'cycles.csv, and summarise it.',
        epilog='Defaults over the climb\'s (soaring_sim.soar.defaults): '
               + ', '.join(f'{k}={v}' for k, v in SOAR_DEFAULTS.items())
               + '. Any setting of ClimbConfig (the guidance\'s too) can be given with --set, '
                 'e.g. --set VW_ref_mps=14 --set t_max_s=120. Examples: soaring soar; '
                 'soaring soar --in-process --controller esc; soaring soar --set t_max_s=60 '
                 '--out runs/soar-60. docs/cycles.md.')
    parser.add_argument('--out', type=Path, default=None,
                        help='output directory (default: runs/soar-<species>-<controller>-'
                             '<time>)')
    parser.add_argument('--species', help='WAN (=WAN_a), WAN_a, BBA, GHA or WAN_b (default WAN)')
    parser.add_argument('--vehicle', choices=VEHICLES, help='what flies (default point_mass)')
    parser.add_argument('--controller', choices=CONTROLLERS, default='constant',
                        help='what commands C_L and adds to the roll (soaring_sim.soar.'
                             'controllers; default constant: C_L held at C_L0)')
    parser.add_argument('--regime', choices=REGIME_NAMES, default=DEFAULT_REGIME,
                        help='the C_L law\'s gains for the esc, dither and both controllers')
    parser.add_argument('--shape', choices=SHAPES,
                        help='travelling (default), periodic or loitering (the paper\'s Fig. 1)')
    parser.add_argument('--set', dest='settings', action='append', default=[], metavar='KEY=VALUE',
                        help='any other setting; repeatable')
    parser.add_argument('--params-file', type=Path,
                        help='YAML of settings: a flat mapping or a ROS parameters file')
    parser.add_argument('--in-process', action='store_true',
                        help='fly the same cores in this process instead of the graph (no bag)')
    parser.add_argument('--no-contributions', action='store_true',
                        help='skip flying the controller\'s ablations on the batch engine')
    parser.add_argument('--no-pin', action='store_true',
                        help='let the OS place the nodes (default: the loop\'s nodes on one CPU, '
                             'the recorder on the others)')
    parser.add_argument('--timeout-s', type=positive_float, default=DEFAULT_TIMEOUT_S,
                        help=f'give up on a graph run after this wall time, s (default '
                             f'{DEFAULT_TIMEOUT_S:g})')
    return parser


def soar_settings(args: argparse.Namespace) -> dict[str, Any]:
    """The settings of the flight: SOAR_DEFAULTS, the controller's, then --params-file, then
    --set and the named options (a setting given both with --set and its option is refused)."""
    from soaring_sim.soar.controllers import controller_settings

    values = dict(SOAR_DEFAULTS) | controller_settings(args.controller, args.regime)
    if args.params_file is not None:
        values |= _read_settings_file(args.params_file)
    assignments = parse_assignments(args.settings)
    named = {key: value for key, value in (('species', args.species), ('vehicle', args.vehicle),
                                           ('shape', args.shape)) if value is not None}
    refuse_set_of_options(assignments, {key: f'--{key}' for key in named})
    if assignments.get('flight', 'cycles') != 'cycles':
        raise ValueError('soar flies flights of cycles: flight=cycles (soaring demo flies '
                         'the climb)')
    return values | assignments | named


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    interrupt_on_signals()
    return run_command('soaring soar', lambda: _soar(args))


def _soar(args: argparse.Namespace) -> int:
    from soaring_sim.soar.contributions import controller_config

    with refusing(ValueError):
        config = config_from_mapping(soar_settings(args))
        check_vehicle(config)
        if args.controller == 'schedule':
            print('soaring soar: flying the held schedule\'s reference flight in process ...',
                  file=sys.stderr, flush=True)
            config = controller_config(config, 'schedule', args.regime)
    out = args.out or Path('runs') / (f'soar-{config.species}-{args.controller}-'
                                      f'{datetime.now():%Y%m%d-%H%M%S}')
    output_dir(out)
    if (out / 'bag').exists():
        raise CommandEnd(EXIT_BAD_INPUT, f'{out / "bag"} already exists; choose another --out')
    from soaring_sim.bags.run_bag import BagError
    from soaring_sim.graph.launcher import GraphInterrupted
    from soaring_sim.graph.supervisor import GraphError

    try:
        with failing(GraphError, prefix='graph failed: ', code=EXIT_GRAPH_FAILED), \
                failing(BagError, code=EXIT_GRAPH_FAILED):
            flight, wall_s, extra = (_fly_in_process(config) if args.in_process else
                                     _fly_graph(config, out, args))
    except GraphInterrupted as exc:
        kept = _write_interrupted(config, out, exc.run, args)
        raise CommandEnd(EXIT_INTERRUPTED, f'interrupted; bag kept at {exc.run.bag} ({kept})'
                         ) from exc
    summary = _write_outputs(config, out, flight, wall_s, extra, args)
    _print_summary(config, out, summary, args)
    return 0


def _fly_in_process(config: ClimbConfig):
    from soaring_sim.soar.record import from_trajectory
    from soaring_sim.vehicles import fly_climb

    print(f'soaring soar: flying in process ({config.t_max_s:g} s of flight at dt '
          f'{config.dt_s:g} s) ...', file=sys.stderr, flush=True)
    started = time.perf_counter()
    flight = from_trajectory(fly_climb(config))
    return flight, time.perf_counter() - started, {'mode': 'in-process'}


def _fly_graph(config: ClimbConfig, out: Path, args: argparse.Namespace):
    from soaring_sim.graph.launcher import run_graph_and_read
    from soaring_sim.soar.record import from_bag_record

    run, record = run_graph_and_read(config, out, timeout_s=args.timeout_s,
                                     pin_cpus=not args.no_pin)
    flight = from_bag_record(record)
    extra: dict[str, Any] = {'mode': f"{run.done.get('mode', config.mode)} graph",
                             'bag': str(run.bag), 'message_counts': record.counts,
                             'cpus': run.placement.describe() if run.placement else 'not pinned'}
    lost = lost_messages(record.counts, run.done.get('steps'))
    if lost:
        extra['messages_lost'] = lost
        print('soaring soar: warning: the bag lacks messages the vehicle published: '
              + ', '.join(f'{topic} {n}' for topic, n in lost.items()), file=sys.stderr)
    return flight, float(run.done.get('wall_s', float('nan'))), extra


def _write_interrupted(config: ClimbConfig, out: Path, run: Any,
                       args: argparse.Namespace) -> str:
    """What an interrupted flight's bag holds, written as a finished one's outputs are (the
    cycles flown so far); what was kept, in words."""
    from soaring_sim.bags.run_bag import BagError, read_run
    from soaring_sim.soar.record import from_bag_record

    try:
        flight = from_bag_record(read_run(run.bag))
    except (BagError, ValueError):
        return 'nothing readable in it'
    if len(flight) < 2:
        return f'{len(flight)} states'
    extra = {'mode': f'{config.mode} graph', 'bag': str(run.bag), 'interrupted': True}
    summary = _write_outputs(config, out, flight, float(run.done.get('wall_s', float('nan'))),
                             extra, args, contributions=False)
    return (f'{len(flight)} states, {summary["cycles"]} cycles complete: cycles.csv, '
            'summary.json and soar.png')


def _write_outputs(config: ClimbConfig, out: Path, flight: Any, wall_s: float,
                   extra: dict[str, Any], args: argparse.Namespace, *,
                   contributions: bool = True) -> dict[str, Any]:
    from soaring_sim.soar.figure import plot_flight
    from soaring_sim.soar.outputs import write_cycles_csv, write_summary

    print(f'soaring soar: writing {out}/cycles.csv, summary.json and soar.png ...',
          file=sys.stderr, flush=True)
    rows = flight.rows()
    t_f = float(flight.columns['t'][-1])
    summary = {'species': config.species, 'vehicle': config.vehicle,
               'controller': args.controller, 'regime': args.regime, 'shape': config.shape,
               'VW_ref_mps': config.VW_ref_mps, 'horizon_s': config.t_max_s}
    summary |= flight_summary(rows, end_reason=flight.end_reason, t_f_s=t_f,
                              horizon_s=config.t_max_s)
    summary |= {'steps': len(flight) - 1, 'wall_s': wall_s,
                'rtf': t_f / wall_s if wall_s > 0 else float('nan'), 'dt_s': config.dt_s,
                'code_version': code_version()} | extra
    if contributions and not args.no_contributions:
        summary['contributions'] = _contributions(config, args)
    out.mkdir(parents=True, exist_ok=True)
    write_cycles_csv(out / 'cycles.csv', rows)
    write_summary(out / 'summary.json', summary)
    plot_flight(out / 'soar.png', flight,
                title=f'{config.species}, {args.controller}, {config.shape}, VW_ref '
                      f'{config.VW_ref_mps:g} m/s: {summary["end_reason"]} at {t_f:.1f} s')
    return summary


def _contributions(config: ClimbConfig, args: argparse.Namespace) -> list[dict[str, Any]]:
    from soaring_sim.soar.contributions import contributions

    if config.vehicle != 'point_mass':
        return []
    print('soaring soar: flying the controller and its ablations on the batch engine (a first '
          'run compiles its kernel: about a minute) ...', file=sys.stderr, flush=True)
    base = config if args.controller != 'schedule' else config_from_mapping(
        soar_settings(args))
    return contributions(base, args.controller, args.regime)


def _print_summary(config: ClimbConfig, out: Path, summary: dict[str, Any],
                   args: argparse.Namespace) -> None:
    from soaring_sim.soar.contributions import contribution_lines

    print(f'{config.species} ({config.vehicle}) {args.controller} {config.shape} at VW_ref '
          f'{config.VW_ref_mps:g} m/s -> {out}')
    keys = ('end_reason', 't_f_s', 'held_horizon', 'cycles', 'mean_cycle_s',
            'delta_E_per_cycle_J', 'delta_E_last_cycles_J', 'sustains', 'steps', 'wall_s',
            'rtf', 'mode', 'message_counts', 'messages_lost')
    width = max(map(len, keys))
    for key in keys:
        if key in summary:
            value = summary[key]
            text = f'{value:.4g}' if isinstance(value, float) else str(value)
            print(f'  {key:<{width}}  {text}')
    if summary.get('contributions'):
        print('what each part contributes (the same settings on the batch engine):')
        for line in contribution_lines(summary['contributions']):
            print(f'  {line}')


if __name__ == '__main__':
    sys.exit(main())
