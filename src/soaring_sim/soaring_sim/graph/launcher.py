"""Start the nodes of a run as separate OS processes, supervise them, and stop them cleanly.

There is no ``ros2 launch`` in a pip install, so this module is the launcher. Which nodes a run
needs is data (soaring_common.node_set: the paper's four for a climb; the guidance too for a
flight of cycles): the recorder first, then the controllers, the vehicle last, all given one
parameters file. If a node dies, the others are stopped within seconds and the failure names
it; on Ctrl-C every node is interrupted, and the recorder closes its bag.
"""

from __future__ import annotations

import json
import os
import signal
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from soaring_common.contract import MEASUREMENT_TOPIC, STATE_TOPIC
from soaring_common.node_set import NODES, RECORDER, VEHICLE, nodes_of, readers_of
from soaring_sim.core.config import ClimbConfig
from soaring_sim.graph.cpus import CpuPlacement, split_cpus
from soaring_sim.graph.supervisor import GraphError, Supervisor

DONE_PREFIX = 'dynamics: done '
PROGRESS_PREFIX = 'dynamics: progress '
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
    """One ROS parameters file for every node (``/**`` matches them all), the vehicle's roll
    limits resolved (the guidance flies within the vehicle's own)."""
    phi_max_deg, roll_rate_max_degps = config.roll_limits()
    params = config.as_dict() | {'phi_max_deg': phi_max_deg,
                                 'roll_rate_max_degps': roll_rate_max_degps} | extra
    path.write_text(yaml.safe_dump({'/**': {'ros__parameters': params}}, sort_keys=False))
    return path


def node_command(name: str, params_file: Path, remaps: list[str] | None = None) -> list[str]:
    """argv that starts node ``name`` in this interpreter with the parameters file."""
    ros_args = ['--ros-args', '--params-file', str(params_file), *(remaps or [])]
    return [sys.executable, '-m', NODES[name].module, *ros_args]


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
    nodes = nodes_of(config.flight)
    controllers = [n for n in nodes if n.name not in (RECORDER, VEHICLE)]
    params = write_params_file(config, out_dir / 'params.yaml',
                               {'bag_path': str(bag), 'required_state_subscribers':
                                readers_of(STATE_TOPIC, config.flight)} | (node_params or {}))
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
        say(f'waiting for {_listing(controllers)} (until the recorder sees them) ...')
        for node in controllers:
            sup.start(node.name, node_command(node.name, params), cpus=cpus_of(node.name))
        # The vehicle starts only once the recorder has discovered the controllers, so that no
        # stream of the run can be missing from the bag however short the run is.
        for topic in (t for n in controllers for t in n.publishes):
            sup.wait_for_line('recorder', f'publisher seen on {topic}', READY_TIMEOUT_S)
        sup.start(VEHICLE, node_command(VEHICLE, params), cpus=cpus_of(VEHICLE))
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
        sup.wait_all(timeout_s, lead='dynamics', lead_done=lead_done,
                     while_waiting=_progress_reporter(sup, config, say))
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
        sup.stop([n for n in (VEHICLE, *(c.name for c in controllers), RECORDER)
                  if n in sup.procs])
        raise
    return GraphRun(bag=bag, exit_codes=sup.codes(), done=_done(sup.log_text('dynamics')),
                    placement=placement)


ROLE_WORDS = {'sensor': 'the sensor', 'esc': 'the ESC', 'guidance': 'the guidance'}


def _listing(nodes: list[Any]) -> str:
    """'the sensor and the ESC', 'the sensor, the ESC and the guidance'."""
    words = [ROLE_WORDS.get(n.role, n.name) for n in nodes]
    return words[0] if len(words) == 1 else ', '.join(words[:-1]) + ' and ' + words[-1]


PROGRESS_EVERY_S = 30.0
"""A long flight's progress is said at most this often (wall time)."""


def _progress_reporter(sup: Supervisor, config: ClimbConfig,
                       say: Callable[[str], None]) -> Callable[[], None]:
    """What the launcher does while the vehicle flies: every PROGRESS_EVERY_S, the vehicle's
    last progress line as 'flying: 120 of 600 s simulated (20%), real-time factor 0.6, about 8
    min left'."""
    began = time.monotonic()
    last = [began]

    def report() -> None:
        now = time.monotonic()
        if now - last[0] < PROGRESS_EVERY_S:
            return
        last[0] = now
        lines = [ln for ln in sup.log_text(VEHICLE).splitlines()
                 if ln.startswith(PROGRESS_PREFIX)]
        if not lines:
            return
        t_s = float(json.loads(lines[-1][len(PROGRESS_PREFIX):])['t_s'])
        rtf = t_s / max(now - began, 1e-9)
        left = (config.t_max_s - t_s) / rtf if rtf > 0 else float('inf')
        say(f'flying: {t_s:.0f} of {config.t_max_s:g} s simulated '
            f'({t_s / config.t_max_s:.0%}), real-time factor {rtf:.2f}, about '
            f'{_duration(left)} left')
    return report


def _duration(seconds: float) -> str:
    return f'{seconds / 60:.0f} min' if seconds >= 90 else f'{seconds:.0f} s'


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
