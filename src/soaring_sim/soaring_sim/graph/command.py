"""``soaring demo``: fly one windward climb through the ROS 2 graph, record it, and summarise it.

Writes into --out: bag/ (rosbag2, MCAP), summary.json, climb.png, params.yaml and logs/.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from datetime import datetime
from pathlib import Path
from typing import Any

import yaml

from soaring_common.cli import (
    OneLineParser,
    add_setting_options,
    parse_assignments,
    positive_float,
    refuse_set_of_options,
)
from soaring_common.command_errors import CommandEnd, failing, refusing, run_command
from soaring_common.contract import CLOCK_TOPIC, ODOM_TOPIC, STATE_TOPIC
from soaring_common.outputs import output_dir
from soaring_common.params import EXIT_BAD_INPUT, EXIT_INTERRUPTED
from soaring_common.signals import interrupt_on_signals
from soaring_sim.core.config import ClimbConfig, config_from_mapping
from soaring_sim.core.paper_reading import (
    DEFAULT_REGIME,
    REGIME_NAMES,
    esc_regime,
    fig2_state,
)
from soaring_sim.core.summary import climb_summary_of, format_summary
from soaring_sim.core.version import code_version
from soaring_sim.graph.launcher import GraphInterrupted, GraphRun, run_graph_and_read
from soaring_sim.graph.supervisor import GraphError
from soaring_sim.jsbsim.climb_setup import climb_setup
from soaring_sim.nodes.realtime_clock import REALTIME_TARGET_SETTINGS, realtime_misses
from soaring_sim.vehicles import VEHICLES, check_vehicle, fly_climb

EXIT_GRAPH_FAILED = 3
INITIAL_STATE_FIELDS = ('VW_ref_mps', 'z0_m', 'V0_mps', 'gamma0_deg', 'psi0_deg', 'CL0')
REALTIME_FIELDS = ('dt_s', 'rate_hz', 'missed_deadlines', 'stale_steps', 'commands_received',
                   'lateness_ms_max', 'latency_ms_p50', 'latency_ms_p99', 'latency_ms_max')
"""What a real-time run's dynamics node reports that summary.json passes on (see
soaring_sim.nodes.realtime_clock); dt_s replaces the configured one, which real time ignores."""


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(
        prog='soaring demo',
        description='Fly one ESC windward climb through the ROS 2 graph (dynamics, sensor, ESC '
                    'and recorder as separate processes, lockstep or, with --set mode=realtime, '
                    'on the wall clock at rate_hz), record it to an MCAP rosbag2 bag and '
                    'summarise it.',
        epilog='Any setting of soaring_sim.core.config.ClimbConfig can be given with --set, e.g. '
               '--set VW_ref_mps=8 --set dt_s=0.001. DDS discovery stays on loopback unless '
               'ROS_AUTOMATIC_DISCOVERY_RANGE is set.')
    parser.add_argument('--out', type=Path, default=None,
                        help='output directory (default: runs/<species>-<objective>-<time>)')
    parser.add_argument('--species', help='WAN (=WAN_a), WAN_a, BBA, GHA or WAN_b (default WAN)')
    parser.add_argument('--vehicle', choices=VEHICLES,
                        help='what flies the climb (default point_mass); a JSBSim aircraft starts '
                             'from its own climb set-up (soaring_sim.jsbsim.climb_setup)')
    parser.add_argument('--objective', choices=('edot', 'wdot'), help='J measured (default edot)')
    parser.add_argument('--phi-deg', type=float, help='fixed roll angle in deg (default 10)')
    parser.add_argument('--regime', choices=REGIME_NAMES, default=DEFAULT_REGIME,
                        help='the ESC tuning (soaring_sim.core.paper_reading.ESC_REGIMES); '
                             '--set overrides its gains')
    parser.add_argument('--fig2-start', action='store_true',
                        help='start from the species\' Fig. 2 grid state in the regime '
                             '(VW_ref, z0, V0, C_L0) instead of the settings\' defaults '
                             f'({start_text(ClimbConfig())}), as ./scripts/fig2 does; '
                             'without it every species starts as dynamics_node does by hand; '
                             '--set overrides')
    parser.add_argument('--set', dest='settings', action='append', default=[], metavar='KEY=VALUE',
                        help='any other climb setting; repeatable')
    parser.add_argument('--params-file', type=Path,
                        help='YAML of settings: a flat mapping or a ROS parameters file')
    parser.add_argument('--in-process', action='store_true',
                        help='fly the same cores in this process instead of the graph (no bag)')
    parser.add_argument('--no-pin', action='store_true',
                        help='let the OS place the nodes (default in lockstep: dynamics, sensor '
                             'and ESC on one CPU, the recorder on the others)')
    parser.add_argument('--timeout-s', type=positive_float, default=600.0,
                        help='give up on a graph run after this wall time, s (default 600)')
    add_setting_options(parser, REALTIME_TARGET_SETTINGS.values(), 'real time: ')
    return parser


def settings_from_args(args: argparse.Namespace) -> dict[str, Any]:
    """Merge --params-file, then --set and the named options (which win over the file; a
    setting given both with --set and with its option is refused,
    soaring_common.cli.refuse_set_of_options), over the starting point: the regime's gains,
    then a JSBSim vehicle's climb set-up (soaring_sim.jsbsim.climb_setup), and with
    ``--fig2-start`` the species' Fig. 2 grid state in the regime
    (soaring_sim.core.paper_reading.fig2_state). Without it a species starts from the
    settings' defaults, as it does by every other door (dynamics_node, fly_climb)."""
    values: dict[str, Any] = {}
    if args.params_file is not None:
        values |= _read_settings_file(args.params_file)
    assignments = parse_assignments(args.settings)
    named = {key: value for key, value in (('species', args.species), ('vehicle', args.vehicle),
                                           ('objective', args.objective),
                                           ('phi_deg', args.phi_deg)) if value is not None}
    refuse_set_of_options(assignments, {key: f'--{key.replace("_", "-")}' for key in named})
    values |= assignments | named
    regime = getattr(args, 'regime', DEFAULT_REGIME)
    gains = esc_regime(regime).gains
    vehicle = str(values.get('vehicle', 'point_mass'))
    if vehicle != 'point_mass':
        return gains | climb_setup(vehicle) | values
    start = (fig2_state(str(values.get('species', 'WAN')), regime)
             if getattr(args, 'fig2_start', False) else {})
    return gains | start | values


def _read_settings_file(path: Path) -> dict[str, Any]:
    try:
        data = yaml.safe_load(path.read_text())
    except OSError as exc:
        raise ValueError(f'cannot read {path}: {exc.strerror}') from None
    except yaml.YAMLError as exc:
        raise ValueError(f'{path} is not YAML: {str(exc).splitlines()[0]}') from None
    if isinstance(data, dict) and len(data) == 1:
        inner = next(iter(data.values()))
        if isinstance(inner, dict) and 'ros__parameters' in inner:
            data = inner['ros__parameters']
    if not isinstance(data, dict):
        raise ValueError(f'{path} must hold a mapping of settings')
    return data


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    interrupt_on_signals()
    return run_command('soaring demo', lambda: _demo(args))


def _demo(args: argparse.Namespace) -> int:
    """Fly, record and summarise the climb of ``args``; raises CommandEnd on bad input, a
    failed graph or an interruption (soaring_common.command_errors)."""
    with refusing(ValueError):
        config = config_from_mapping(settings_from_args(args))
        check_vehicle(config)  # JSBSim missing or no such aircraft: refused before any node
    # rosbags and matplotlib load only once the settings are known to be good, so that bad
    # input is refused in well under a second, even on a loaded machine.
    from soaring_sim.bags.run_bag import BagError

    name = config.species if config.vehicle == 'point_mass' else config.vehicle.replace(':', '-')
    out = args.out or Path('runs') / f'{name}-{config.objective}-{datetime.now():%Y%m%d-%H%M%S}'
    output_dir(out)
    if (out / 'bag').exists():
        raise CommandEnd(EXIT_BAD_INPUT, f'{out / "bag"} already exists; choose another --out')
    try:
        with failing(GraphError, prefix='graph failed: ', code=EXIT_GRAPH_FAILED), \
                failing(BagError, code=EXIT_GRAPH_FAILED):
            if args.in_process:
                columns, wall_s, extra = _fly_in_process(config)
            else:
                columns, wall_s, extra = _fly_graph(
                    config, out, args.timeout_s, pin_cpus=not args.no_pin,
                    targets={name: getattr(args, name) for name in REALTIME_TARGET_SETTINGS})
    except _Interrupted as exc:
        kept = _write_interrupted(config, out, exc.run)
        done = exc.run.done
        when = (f' while the bag closed; the climb had ended ({done["reason"]} after '
                f'{done.get("steps")} steps)' if exc.run.flight_ended else '')
        raise CommandEnd(EXIT_INTERRUPTED,
                         f'interrupted{when}; bag kept at {exc} ({kept})') from exc
    summary = _write_outputs(config, out, columns, wall_s, extra)
    print(f'{config.species} ({config.vehicle}) {config.objective} phi={config.phi_deg:g} deg '
          f'-> {out}')
    print(f'start: {start_text(config)}')
    print(format_summary(summary))
    return 0


_Interrupted = GraphInterrupted
VEHICLE_TOPICS = (CLOCK_TOPIC, STATE_TOPIC, ODOM_TOPIC)


def _fly_graph(config: ClimbConfig, out: Path, timeout_s: float, *, pin_cpus: bool = True,
               targets: dict[str, float] | None = None):
    targets = targets or {n: s.default for n, s in REALTIME_TARGET_SETTINGS.items()}
    run, record = run_graph_and_read(config, out, timeout_s=timeout_s, pin_cpus=pin_cpus)
    columns = record.streams[STATE_TOPIC].columns()
    wall_s = float(run.done.get('wall_s', float('nan')))
    extra = {'mode': f"{run.done.get('mode', config.mode)} graph",
             'end_reason': run.done.get('reason'), 'interrupted': False,
             'closing_cut_short': False, 'bag': str(run.bag),
             'message_counts': record.counts,
             'cpus': run.placement.describe() if run.placement else 'not pinned'}
    lost = lost_messages(record.counts, run.done.get('steps'))
    if lost and config.mode == 'lockstep':
        extra['messages_lost'] = lost
        print('soaring demo: warning: the bag lacks messages the vehicle published: '
              + ', '.join(f'{topic} {n}' for topic, n in lost.items()), file=sys.stderr)
    if config.mode == 'realtime':
        extra |= {key: run.done.get(key) for key in REALTIME_FIELDS}
        misses = realtime_misses(run.done, **targets)
        extra |= {'realtime_targets': targets, 'realtime_missed_targets': misses}
        if misses:
            print(f'soaring demo: warning: the real-time run {"; ".join(misses)}',
                  file=sys.stderr)
    return columns, wall_s, extra


def lost_messages(counts: dict[str, int], steps: int | None) -> dict[str, int]:
    """topic -> messages missing from a finished lockstep run's bag: the vehicle publishes
    /clock, its state and its odometry once at the start and once per step."""
    if steps is None:
        return {}
    expected = int(steps) + 1
    return {topic: expected - counts.get(topic, 0) for topic in VEHICLE_TOPICS
            if counts.get(topic, 0) < expected}


def _write_interrupted(config: ClimbConfig, out: Path, run: GraphRun) -> str:
    """summary.json (and climb.png when there are 2 or more states) of an interrupted run;
    what was kept, in words. One truth with the bag's /run/end (run_table): a climb the vehicle
    flew to its end before the interruption keeps its end_reason, is not ``interrupted``, and
    is ``closing_cut_short`` (Ctrl-C while the recorder closed the bag); else end_reason
    'interrupted'."""
    from soaring_sim.bags.run_bag import BagError, read_run

    bag = run.bag
    extra: dict[str, Any] = {'mode': f'{config.mode} graph', 'end_reason': 'interrupted',
                             'interrupted': True, 'closing_cut_short': False, 'bag': str(bag)}
    if run.flight_ended:
        extra |= {'end_reason': run.done['reason'], 'interrupted': False,
                  'closing_cut_short': True}
    try:
        record = read_run(bag)
        stream = record.streams.get(STATE_TOPIC)
    except BagError:
        record, stream = None, None
    if stream is None or len(stream) < 2:
        out.mkdir(parents=True, exist_ok=True)
        summary = run_identity(config) | {
            'steps': 0, 'initial_state': initial_state_of(config), 'code_version': code_version(),
            'message_counts': record.counts if record else {}} | extra
        (out / 'summary.json').write_text(json.dumps(summary, indent=2) + '\n')
        return 'no states: summary.json only'
    if run.flight_ended:
        lost = lost_messages(record.counts, run.done.get('steps'))
        extra |= {'messages_lost': lost} if lost else {}
    _write_outputs(config, out, stream.columns(), float(run.done.get('wall_s', float('nan'))),
                   extra | {'message_counts': record.counts})
    return f'{len(stream)} states: summary.json and climb.png'


def start_text(config: ClimbConfig) -> str:
    """The start flown, one line: 'VW_ref 10 m/s, z0 1.5 m, V0 20 m/s, ...'."""
    return (f'VW_ref {config.VW_ref_mps:g} m/s, z0 {config.z0_m:g} m, V0 {config.V0_mps:g} m/s, '
            f'gamma0 {config.gamma0_deg:g} deg, psi0 {config.psi0_deg:g} deg, C_L0 {config.CL0:g}')


def run_identity(config: ClimbConfig) -> dict[str, Any]:
    """What summary.json first says of a run: species, vehicle, objective, phi_deg."""
    return {'species': config.species, 'vehicle': config.vehicle,
            'objective': config.objective, 'phi_deg': config.phi_deg}


def initial_state_of(config: ClimbConfig) -> dict[str, float]:
    """The start a climb flies from (the wind too), as summary.json shows it."""
    return {name: getattr(config, name) for name in INITIAL_STATE_FIELDS}


def _fly_in_process(config: ClimbConfig):
    started = time.perf_counter()
    trajectory = fly_climb(config)
    wall_s = time.perf_counter() - started
    return trajectory.columns(), wall_s, {'mode': 'in-process', 'end_reason': trajectory.end_reason}


def _write_outputs(config: ClimbConfig, out: Path, c: dict[str, Any], wall_s: float,
                   extra: dict[str, Any]) -> dict[str, Any]:
    from soaring_sim.graph.climb_figure import plot_climb

    print(f'graph: writing {out}/summary.json and climb.png ...', file=sys.stderr, flush=True)
    out.mkdir(parents=True, exist_ok=True)
    climb = climb_summary_of(c)
    summary = run_identity(config) | {'initial_state': initial_state_of(config)} | climb | {
        'wall_s': wall_s, 'rtf': climb['t_f_s'] / wall_s if wall_s > 0 else float('nan'),
        'dt_s': config.dt_s, 'code_version': code_version()} | extra
    (out / 'summary.json').write_text(json.dumps(summary, indent=2) + '\n')
    plot_climb(out / 'climb.png',
               title=f'{config.species} ({config.vehicle}), J_{config.objective}, '
                     f'phi = {config.phi_deg:g} deg',
               t_s=c['t'], x_m=c['x'], y_m=c['y'], z_m=c['z'], E_J=c['E'], C_L=c['C_L'])
    return summary


if __name__ == '__main__':
    sys.exit(main())
