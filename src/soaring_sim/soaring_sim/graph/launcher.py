"""Start the four nodes of a run as separate OS processes, supervise them, and stop them cleanly.

There is no ``ros2 launch`` in a pip install, so this module is the launcher: the recorder first,
then sensor, ESC and dynamics, all given one parameters file. If a node dies, the others are
stopped within seconds and the failure names it; on Ctrl-C every node is interrupted, and the
recorder closes its bag.
"""

from __future__ import annotations

import json
import os
import signal
import sys
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from soaring_common.contract import COMMAND_TOPIC, MEASUREMENT_TOPIC, STATE_TOPIC
from soaring_sim.core.config import ClimbConfig
from soaring_sim.graph.cpus import CpuPlacement, split_cpus
from soaring_sim.graph.supervisor import GraphError, Supervisor

NODE_MODULES = {
    'recorder': 'soaring_sim.nodes.recorder_node',
    'wind_sensor': 'wind_sensor.sensor_node',
    'esc_controller': 'esc_controller.esc_node',
    'dynamics': 'soaring_sim.nodes.dynamics_node',
}
"""Start order: the recorder must be listening before the vehicle starts."""
DONE_PREFIX = 'dynamics: done '
READY_TIMEOUT_S = 20.0
RECORDER_NICENESS = 5
RECORDER_NICENESS_REALTIME = 19
"""In real time the recorder only has to keep up on average (its queue is deep), so it takes
the CPU only when the loop does not need it."""
RECORDER_DRAIN_S = 3.0
"""How long the recorder may take to finish by itself once its publishers have gone."""


@dataclass(kw_only=True)
class GraphRun:
    """Outcome of one graph run."""

    bag: Path
    exit_codes: dict[str, int | None]
    done: dict[str, Any] = field(default_factory=dict)
    """What the dynamics node reported at the end (reason, steps, wall_s, and in real time its
    missed deadlines, stale steps and command latencies)."""
    interrupted: bool = False
    placement: CpuPlacement | None = None
    """CPUs the nodes were pinned to, or None."""

    @property
    def flight_ended(self) -> bool:
        """Whether the vehicle flew its climb to its own end (it said so: ``done``), even in a
        run interrupted afterwards, while the recorder closed the bag."""
        return bool(self.done.get('reason'))


def ros_environment(base: dict[str, str] | None = None) -> dict[str, str]:
    """The environment for the nodes: DDS discovery kept on loopback unless the user chose."""
    env = dict(os.environ if base is None else base)
    env.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    env['PYTHONUNBUFFERED'] = '1'
    prefix = sys.prefix
    paths = [p for p in env.get('AMENT_PREFIX_PATH', '').split(os.pathsep) if p]
    if prefix not in paths:
        env['AMENT_PREFIX_PATH'] = os.pathsep.join([prefix, *paths])
    return env


def write_params_file(config: ClimbConfig, path: Path, extra: dict[str, Any]) -> Path:
    """One ROS parameters file for every node (``/**`` matches them all)."""
    params = config.as_dict() | extra
    path.write_text(yaml.safe_dump({'/**': {'ros__parameters': params}}, sort_keys=False))
    return path


def node_command(name: str, params_file: Path, remaps: list[str] | None = None) -> list[str]:
    """argv that starts node ``name`` in this interpreter with the parameters file."""
    ros_args = ['--ros-args', '--params-file', str(params_file), *(remaps or [])]
    return [sys.executable, '-m', NODE_MODULES[name], *ros_args]


def run_graph(config: ClimbConfig, out_dir: Path, *, timeout_s: float = 600.0,
              progress: bool = True, node_params: dict[str, Any] | None = None,
              pin_cpus: bool = True) -> GraphRun:
    """Fly ``config`` through the ROS 2 graph, recording to ``out_dir/bag``.

    ``node_params`` are further ROS parameters for the nodes (e.g. the dynamics node's
    ``run_for_s``); a node ignores those it does not declare. ``progress``: name each stage on
    stderr as it starts, one line each ('graph: starting the recorder ...', 'waiting for the
    sensor and the ESC ...', 'flying ...', 'flown (...); closing the bag ...'; off for a study
    flying many climbs). ``pin_cpus``: in lockstep, the
    loop's nodes on one CPU and the recorder on the others (``soaring_sim.graph.cpus``), where
    there are two or more. Real time is left to the OS: pinned, its 500 Hz benchmark missed
    more deadlines (0.76% against 0.02%), the vehicle's off-loop work then competing with the
    sensor and ESC.
    """
    placement = split_cpus() if pin_cpus and config.mode == 'lockstep' else None

    def cpus_of(name: str) -> frozenset[int] | None:
        return placement.of(name) if placement else None

    out_dir.mkdir(parents=True, exist_ok=True)
    log_dir = out_dir / 'logs'
    log_dir.mkdir(exist_ok=True)
    bag = out_dir / 'bag'
    if bag.exists():
        raise GraphError(f'{bag} already exists; choose another --out')
    params = write_params_file(config, out_dir / 'params.yaml',
                               {'bag_path': str(bag), 'required_state_subscribers': 2}
                               | (node_params or {}))
    sup = Supervisor(log_dir, ros_environment())
    say = _sayer(progress)
    try:
        # The recorder is off the lockstep critical path and its QoS buffers what it has not
        # taken yet, so it yields the CPU to the loop on a 2-core machine.
        say(f'starting the recorder ({bag}) ...')
        niceness = RECORDER_NICENESS_REALTIME if config.mode == 'realtime' else RECORDER_NICENESS
        sup.start('recorder', node_command('recorder', params), niceness=niceness,
                  cpus=cpus_of('recorder'))
        sup.wait_for_line('recorder', 'recorder: ready', READY_TIMEOUT_S)
        say('waiting for the sensor and the ESC (until the recorder sees them) ...')
        for name in ('wind_sensor', 'esc_controller'):
            sup.start(name, node_command(name, params), cpus=cpus_of(name))
        # The vehicle starts only once the recorder has discovered the sensor and the ESC, so
        # that no stream of the run can be missing from the bag however short the run is.
        for topic in (MEASUREMENT_TOPIC, COMMAND_TOPIC):
            sup.wait_for_line('recorder', f'publisher seen on {topic}', READY_TIMEOUT_S)
        sup.start('dynamics', node_command('dynamics', params), cpus=cpus_of('dynamics'))
        partial = log_dir / 'pids.json.part'  # renamed into place, so readers never see half
        partial.write_text(json.dumps({n: p.pid for n, p in sup.procs.items()}))
        partial.replace(log_dir / 'pids.json')
        vehicle = '' if config.vehicle == 'point_mass' else f' ({config.vehicle})'
        say(f'flying {config.species}{vehicle} J_{config.objective} phi={config.phi_deg:g} deg '
            f'({config.mode}; {len(sup.procs)} nodes, logs and pids.json in {log_dir}'
            + (f'; {placement.describe()}) ...' if placement else ') ...'))
        closing: list[str] = []

        def lead_done() -> None:
            closing.append(_flown(sup.log_text('dynamics')))
            say(f'{closing[0]}; closing the bag ...')
        sup.wait_all(timeout_s, lead='dynamics', lead_done=lead_done)
        if not closing:  # the recorder had closed the bag by the time the vehicle was seen done
            say(_flown(sup.log_text('dynamics')))
    except KeyboardInterrupt:
        for sig in (signal.SIGINT, signal.SIGTERM):  # a second signal must not cut the close
            signal.signal(sig, signal.SIG_IGN)
        say('interrupted; stopping nodes and closing the bag')
        # A terminal's Ctrl-C reaches every node; they are signalled only if it did not. The
        # recorder goes last, so that it takes every message the others published.
        sup.stop([n for n in sup.procs if n != 'recorder'], wait_first_s=1.0)
        if 'recorder' in sup.procs:
            sup.stop(['recorder'], wait_first_s=RECORDER_DRAIN_S)
        return GraphRun(bag=bag, exit_codes=sup.codes(), interrupted=True, placement=placement,
                        done=_done(sup.log_text('dynamics')) if 'dynamics' in sup.procs else {})
    except GraphError:
        sup.stop([n for n in ('dynamics', 'wind_sensor', 'esc_controller', 'recorder')
                  if n in sup.procs])
        raise
    return GraphRun(bag=bag, exit_codes=sup.codes(), done=_done(sup.log_text('dynamics')),
                    placement=placement)


def _sayer(progress: bool) -> Callable[[str], None]:
    """``text -> 'graph: text'`` on stderr, one line, when ``progress``; else nothing."""
    if not progress:
        return lambda _text: None
    return lambda text: print(f'graph: {text}', file=sys.stderr, flush=True)


def _done(dynamics_log: str) -> dict[str, Any]:
    """What the dynamics node reported at the end (its last ``DONE_PREFIX`` line), or {}."""
    lines = [ln for ln in dynamics_log.splitlines() if ln.startswith(DONE_PREFIX)]
    return json.loads(lines[-1][len(DONE_PREFIX):]) if lines else {}


def _flown(dynamics_log: str) -> str:
    """'flown (reason, t_f s simulated in wall s)' from the dynamics node's done line."""
    try:
        done = _done(dynamics_log)
        return (f'flown ({done["reason"]}, {done["t_f_s"]:.3g} s simulated in '
                f'{done["wall_s"]:.3g} s)')
    except (ValueError, KeyError, TypeError):
        return 'flown'


class GraphInterrupted(KeyboardInterrupt):
    """A graph run was interrupted; ``args[0]`` is its (partial) bag, ``run`` the run (whose
    ``flight_ended`` says whether only the closing of the bag was cut short)."""

    def __init__(self, run: GraphRun) -> None:
        super().__init__(run.bag)
        self.run = run


def run_graph_and_read(config: ClimbConfig, out_dir: Path, *, measurements: bool = False,
                       **run_options: Any) -> tuple[GraphRun, Any]:
    """Fly ``config`` through the graph (``run_graph`` with ``run_options``) and read its bag
    back: the run and its ``soaring_sim.bags.run_bag.RunRecord``, which holds 2 or more states on
    /bird/state (and, with ``measurements``, a /wind/measurement stream).

    Raises GraphInterrupted (a KeyboardInterrupt) when the run was interrupted, and
    soaring_sim.bags.run_bag.BagError when the bag lacks those streams.
    """
    from soaring_sim.bags.run_bag import (  # rosbags loads only once a run has been flown
        BagError,
        read_run,
    )

    run = run_graph(config, out_dir, **run_options)
    if run.interrupted:
        raise GraphInterrupted(run)
    _sayer(run_options.get('progress', True))(f'reading the bag ({run.bag}) ...')
    record = read_run(run.bag)
    states = record.streams.get(STATE_TOPIC)
    if measurements:
        if states is None or len(states) < 2 or record.streams.get(MEASUREMENT_TOPIC) is None:
            raise BagError(f'bag {run.bag} holds fewer than 2 states or no measurements')
    elif states is None or len(states) < 2:
        raise BagError(f'bag {run.bag} holds fewer than 2 states')
    return run, record
