"""The real-time mode end to end: the graph stepping on the wall clock, its figures in
summary.json, a killed ESC named, the vehicle flying laps and on a held command, bad rates
refused."""

from __future__ import annotations

import json
import math
import os
import re
import signal
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest

from conftest import claimed_domain
from graph_helpers import GRAPH_COMMAND, finish, kill_session, start_graph, wait_for_steps
from soaring_sim.bags.run_bag import read_run
from soaring_sim.graph.launcher import DONE_PREFIX
from soaring_sim.nodes.dynamics_node import STOPPED_PREFIX

pytestmark = pytest.mark.graph
RATE_HZ = 200
PERIOD_NS = 1_000_000_000 // RATE_HZ
SHORT_RUN_S = 1.5
RUN_FOR_S = 1.6
REALTIME = ('mode=realtime', f'rate_hz={RATE_HZ}')
COUNTS = ('missed_deadlines', 'stale_steps', 'commands_received')
LATENCIES = ('latency_ms_p50', 'latency_ms_p99', 'latency_ms_max')


@pytest.fixture(scope='module')
def realtime_out(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Path]:
    """A 1.5 s climb (ended by its time limit) flown in real time at 200 Hz."""
    out = tmp_path_factory.mktemp('realtime') / 'run'
    argv = [*GRAPH_COMMAND, '--out', str(out)]
    for item in (*REALTIME, f't_max_s={SHORT_RUN_S}'):
        argv += ['--set', item]
    with claimed_domain():
        result = subprocess.run(argv, capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stderr
    assert 'latency_ms_p99' in result.stdout  # the printed summary reports the figures
    yield out


def test_summary_reports_the_real_time_figures(realtime_out: Path) -> None:
    summary = json.loads((realtime_out / 'summary.json').read_text())
    assert summary['mode'] == 'realtime graph'
    assert summary['end_reason'] == 'time_limit'
    assert summary['rate_hz'] == RATE_HZ and summary['dt_s'] == 1 / RATE_HZ
    assert summary['steps'] == round(SHORT_RUN_S * RATE_HZ)
    assert SHORT_RUN_S * 0.9 < summary['wall_s'] < SHORT_RUN_S * 1.5  # on the wall clock
    for key in COUNTS:
        assert isinstance(summary[key], int) and summary[key] >= 0, key
    assert summary['commands_received'] <= summary['steps'] + 1
    assert summary['stale_steps'] <= summary['steps']
    latencies = [summary[key] for key in LATENCIES]
    assert all(math.isfinite(v) and v > 0.0 for v in latencies), latencies
    assert latencies == sorted(latencies)


def test_bag_states_are_one_period_apart(realtime_out: Path) -> None:
    record = read_run(realtime_out / 'bag')
    states = record.streams['/bird/state']
    summary = json.loads((realtime_out / 'summary.json').read_text())
    assert len(states) == summary['steps'] + 1
    assert np.all(np.diff(states.stamp_ns) == PERIOD_NS)
    assert record.counts['/esc/command'] == summary['commands_received']


def test_graph_command_names_the_esc_killed_mid_run(tmp_path: Path, ros_domain: int) -> None:
    """The launcher stops the graph within moments of a node's death (so the vehicle flies on
    for only a few ticks here; the next test shows it flying on by itself)."""
    out = tmp_path / 'run'
    proc = start_graph(out, *REALTIME)  # the default climb: about 2.8 s
    try:
        pids = wait_for_steps(out)
        assert proc.poll() is None, 'graph ended before the fault'
        os.kill(pids['esc_controller'], signal.SIGKILL)
        code, _, stderr, waited_s = finish(proc, timeout_s=10)
    finally:
        kill_session(proc)
    assert code != 0 and waited_s < 10
    assert 'node esc_controller died' in stderr, stderr
    figures = _reported(out / 'logs' / 'dynamics.log', STOPPED_PREFIX)
    assert figures['steps'] > 100 and figures['commands_received'] <= figures['steps'] + 1
    states = read_run(out / 'bag').streams['/bird/state'].stamp_ns
    assert np.all(np.diff(states) == PERIOD_NS)


def test_vehicle_flies_laps_and_on_the_held_command_once_the_esc_is_killed(
        tmp_path: Path, ros_domain: int) -> None:
    """Sensor, ESC and vehicle by hand (no recorder): laps of a 0.5 s climb, cut at run_for_s;
    the ESC is killed after about 0.6 s and the vehicle flies on to the end by itself."""
    relays = {name: subprocess.Popen([sys.executable, '-m', module], stdout=subprocess.DEVNULL,
                                     stderr=subprocess.DEVNULL, start_new_session=True)
              for name, module in (('sensor', 'wind_sensor.sensor_node'),
                                   ('esc', 'esc_controller.esc_node'))}
    log = tmp_path / 'dynamics.log'
    with open(log, 'wb') as sink:
        vehicle = subprocess.Popen(
            [sys.executable, '-m', 'soaring_sim.nodes.dynamics_node', '--ros-args',
             '-p', 'mode:=realtime', '-p', f'rate_hz:={RATE_HZ}.0', '-p', 't_max_s:=0.5',
             '-p', f'run_for_s:={RUN_FOR_S}'],
            stdout=sink, stderr=subprocess.STDOUT, start_new_session=True)
    try:
        _wait_for_text(log, 'stepping', timeout_s=20)
        time.sleep(0.6)
        relays['esc'].kill()
        code = vehicle.wait(timeout=20)
    finally:
        for proc in (vehicle, *relays.values()):
            kill_session(proc)
    assert code == 0, log.read_text()
    done = _reported(log, DONE_PREFIX)
    steps = round(RUN_FOR_S * RATE_HZ)
    assert done['steps'] == steps and done['t_f_s'] == pytest.approx(RUN_FOR_S)
    assert done['laps'] >= 3, done  # 0.5 s laps; on a held command a lap may end sooner
    assert done['stale_steps'] >= 100 and done['commands_received'] < steps - 100, done
    assert 0.9 * RUN_FOR_S < done['wall_s'] - done['first_step_s'] < 1.5 * RUN_FOR_S + 0.5


def _reported(log: Path, prefix: str) -> dict:
    """The JSON of the dynamics node's last ``prefix`` line in ``log``."""
    lines = [ln for ln in log.read_text().splitlines() if ln.startswith(prefix)]
    assert lines, log.read_text()
    return json.loads(lines[-1][len(prefix):])


def _wait_for_text(path: Path, text: str, timeout_s: float) -> None:
    deadline = time.monotonic() + timeout_s
    while text not in (path.read_text() if path.exists() else ''):
        assert time.monotonic() < deadline, f'{text!r} not in {path} after {timeout_s} s'
        time.sleep(0.02)


@pytest.mark.parametrize('rate', ['0', '2000', 'nan'])
def test_graph_command_refuses_a_bad_rate_in_one_line(rate: str, tmp_path: Path) -> None:
    result = subprocess.run([*GRAPH_COMMAND, '--out', str(tmp_path / 'run'), '--set',
                             'mode=realtime', '--set', f'rate_hz={rate}'],
                            capture_output=True, text=True, timeout=20)
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and re.search('rate_hz must', lines[0]), result.stderr


@pytest.mark.parametrize('parameter', ['rate_hz:=0.0', 'rate_hz:=2000.0', 'rate_hz:=.nan',
                                       'run_for_s:=-1.0'])
def test_dynamics_node_refuses_a_bad_rate_in_one_line(parameter: str, ros_domain: int) -> None:
    result = subprocess.run([sys.executable, '-m', 'soaring_sim.nodes.dynamics_node', '--ros-args',
                             '-p', 'mode:=realtime', '-p', parameter],
                            capture_output=True, text=True, timeout=20)
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    name = parameter.partition(':')[0]
    assert len(lines) == 1 and 'bad parameter' in lines[0] and name in lines[0], result.stderr
