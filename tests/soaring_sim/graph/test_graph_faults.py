"""The graph under faults: bad input, a node that dies mid-run, Ctrl-C. Each ends within 10 s
with a one-line reason, and the bag still reads back."""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from bio_compare.run_table import run_row
from graph_helpers import GRAPH_COMMAND, finish, kill_session, start_graph, wait_for_steps
from soaring_common.exit_codes import EXIT_BAD_INPUT, EXIT_INTERRUPTED, EXIT_RUN_FAILED
from soaring_sim.bags.run_bag import read_run

pytestmark = pytest.mark.graph
LONG_CLIMB = ('dt_s=0.0002', 't_max_s=30.0')
"""About 10,000 steps: long enough to still be flying when the fault is injected."""


@pytest.mark.parametrize(('setting', 'reason'), [
    ('species=DODO', "unknown species 'DODO'"),           # a name
    ('z0_m=0.001', r'z0_m \(0.001\) must be above h0_m'),  # a check across two fields
])
def test_graph_command_refuses_bad_input_in_one_line(setting: str, reason: str,
                                                     tmp_path: Path) -> None:
    """docs/commands.md's promise: bad input is refused with exit code 2 and one line, before any
    node starts. (Which values are bad is ClimbConfig's, tested in test_config.py; these are
    two representatives, to show the refusal reaches the command.)"""
    result = subprocess.run([*GRAPH_COMMAND, '--out', str(tmp_path / 'run'), '--set', setting],
                            capture_output=True, text=True, timeout=10)
    assert result.returncode == EXIT_BAD_INPUT == 2, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert re.search(reason, lines[0]), lines[0]
    assert not (tmp_path / 'run' / 'bag').exists()


@pytest.mark.parametrize('timeout', ['-5', '0', 'nan', 'soon'])
def test_a_bad_timeout_is_refused_before_any_node_starts(timeout: str, tmp_path: Path) -> None:
    result = subprocess.run([*GRAPH_COMMAND, '--out', str(tmp_path / 'run'), '--timeout-s',
                             timeout], capture_output=True, text=True, timeout=10)
    assert result.returncode == EXIT_BAD_INPUT, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith('soaring demo: argument --timeout-s: '), lines
    assert not (tmp_path / 'run').exists()


@pytest.mark.parametrize(('module', 'parameter', 'named'), [
    ('soaring_sim.nodes.dynamics_node', 'species:=DODO', 'DODO'),
    ('soaring_sim.nodes.dynamics_node', 'm_kg:=.nan', 'm_kg'),
    ('soaring_sim.nodes.dynamics_node', 'VW_ref_mps:=-1.0', 'VW_ref_mps'),
    ('soaring_sim.nodes.dynamics_node', 'z0_m:=0.0005', 'z0_m'),
    ('soaring_sim.nodes.dynamics_node', 'dt_s:=0.0', 'dt_s'),
    ('wind_sensor.sensor_node', 'objective:=lift', 'lift'),
    ('wind_sensor.sensor_node', 'noise_sigma:=-1.0', 'sigma'),
    ('esc_controller.esc_node', 'omega_radps:=0.0', 'omega_radps'),
    ('esc_controller.esc_node', 'a1:=.nan', 'a1'),
])
def test_node_refuses_bad_parameter_in_one_line(module: str, parameter: str, named: str,
                                                ros_domain: int) -> None:
    result = subprocess.run([sys.executable, '-m', module, '--ros-args', '-p', parameter],
                            capture_output=True, text=True, timeout=10)
    assert result.returncode == EXIT_BAD_INPUT
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and 'bad parameter' in lines[0] and named in lines[0], result.stderr


# The sensor and the ESC are the same relay node (soaring_common.relay): the ESC stands for both.
@pytest.mark.parametrize('victim', ['esc_controller', 'dynamics'])
def test_a_node_killed_mid_run_stops_the_graph_naming_it(victim: str, tmp_path: Path,
                                                         ros_domain: int) -> None:
    out = tmp_path / 'run'
    proc = start_graph(out, *LONG_CLIMB)
    try:
        pids = wait_for_steps(out)
        assert proc.poll() is None, 'graph ended before the fault'
        os.kill(pids[victim], signal.SIGKILL)
        code, _, stderr, waited_s = finish(proc, timeout_s=10)
    finally:
        kill_session(proc)
    assert code == EXIT_RUN_FAILED, stderr
    assert waited_s < 10
    assert f'node {victim} died' in stderr, stderr
    for name, pid in pids.items():
        assert not Path(f'/proc/{pid}').exists() or _is_zombie(pid), f'{name} still running'
    record = read_run(out / 'bag')
    assert len(record.streams['/bird/state']) > 100


def test_ctrl_c_on_the_graph_command_leaves_a_readable_bag(tmp_path: Path,
                                                           ros_domain: int) -> None:
    out = tmp_path / 'run'
    proc = start_graph(out, *LONG_CLIMB)
    try:
        wait_for_steps(out)
        os.killpg(proc.pid, signal.SIGINT)  # what a terminal's Ctrl-C does
        code, _, stderr, waited_s = finish(proc, timeout_s=10)
    finally:
        kill_session(proc)
    assert code == EXIT_INTERRUPTED, stderr
    assert waited_s < 10
    assert 'interrupted' in stderr
    record = read_run(out / 'bag')
    states = record.streams['/bird/state']
    assert len(states) > 100
    # The lockstep loop has at most one step in flight; the recorder takes all the rest.
    for topic in ('/sensor/measurement', '/esc/command', '/clock'):
        assert record.counts[topic] >= len(states) - 1, (topic, record.counts)
    # Not listed as if it had finished: the summary and the bag's row both say interrupted.
    summary = json.loads((out / 'summary.json').read_text())
    assert summary['end_reason'] == 'interrupted' and summary['interrupted'] is True, summary
    assert summary['steps'] == len(states) - 1, summary  # steps between the states kept
    row = run_row(out / 'bag')
    assert row['end_reason'] == 'interrupted' and row['interrupted'] is True, row
    assert row['species'] == 'WAN' and row['vehicle'] == 'point_mass', row


def _wait_for_stderr_line(proc: subprocess.Popen[str], text: str, timeout_s: float) -> str:
    """The first line of the command's stderr that holds ``text`` (lines before it dropped)."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        line = proc.stderr.readline()
        if text in line:
            return line
        if not line and proc.poll() is not None:
            break
    raise AssertionError(f'no stderr line with {text!r} within {timeout_s} s')


def test_ctrl_c_while_the_bag_closes_keeps_the_flights_own_end(tmp_path: Path,
                                                               ros_domain: int) -> None:
    """Ctrl-C after the climb has ended, while the recorder closes the bag (it waits 0.5 s of
    quiet after its publishers leave): summary.json, the bag's row and the vehicle's own log
    tell one story, the flight's end and that only the closing was cut short."""
    out = tmp_path / 'run'
    proc = start_graph(out)
    try:
        _wait_for_stderr_line(proc, 'closing the bag', timeout_s=60)
        os.killpg(proc.pid, signal.SIGINT)  # what a terminal's Ctrl-C does
        code, _, stderr, _ = finish(proc, timeout_s=20)
    finally:
        kill_session(proc)
    logged = re.search(r'climb ended \((\w+)\) after (\d+) steps',
                       (out / 'logs' / 'dynamics.log').read_text())
    assert logged, 'the vehicle did not log its end'
    reason, steps = logged.group(1), int(logged.group(2))
    assert code == EXIT_INTERRUPTED, stderr
    assert f'while the bag closed; the climb had ended ({reason} after {steps} steps)' in stderr
    summary = json.loads((out / 'summary.json').read_text())
    assert (summary['end_reason'], summary['interrupted'], summary['closing_cut_short']) == (
        reason, False, True), summary
    assert summary['steps'] == steps
    row = run_row(out / 'bag')
    assert (row['end_reason'], row['interrupted']) == (reason, False), row


def _is_zombie(pid: int) -> bool:
    try:
        return Path(f'/proc/{pid}/stat').read_text().split()[2] == 'Z'
    except OSError:
        return True


def test_time_is_measured_against_a_deadline() -> None:
    """The fault tests above rely on finish() timing out rather than hanging."""
    proc = subprocess.Popen([sys.executable, '-c', 'import time; time.sleep(30)'],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True)
    started = time.monotonic()
    with pytest.raises(AssertionError, match='still running'):
        finish(proc, timeout_s=0.5)
    assert time.monotonic() - started < 5
    assert proc.poll() is not None


def test_sigterm_to_the_graph_command_alone_stops_every_node(tmp_path: Path,
                                                             ros_domain: int) -> None:
    out = tmp_path / 'run'
    proc = start_graph(out, *LONG_CLIMB)
    try:
        pids = wait_for_steps(out)
        os.kill(proc.pid, signal.SIGTERM)  # the launcher only, as a service manager would
        code, _, stderr, waited_s = finish(proc, timeout_s=15)
    finally:
        kill_session(proc)
    assert code == EXIT_INTERRUPTED, stderr
    for name, pid in pids.items():
        assert not Path(f'/proc/{pid}').exists() or _is_zombie(pid), f'{name} still running'
    record = read_run(out / 'bag')
    states = record.streams['/bird/state']
    assert len(states) > 100
    for topic in ('/sensor/measurement', '/esc/command', '/clock'):
        assert record.counts[topic] >= len(states) - 1, (topic, record.counts)
